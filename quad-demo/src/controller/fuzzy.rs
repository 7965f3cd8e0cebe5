//! The fuzzy axis controllers of the study, built on the engine from rule files: the
//! paper's type-1 and interval type-2 fuzzy PD (eqs 17-27, Table 2) and the IT2 fuzzy PID
//! variant with a PD and a PI branch.
//!
//! A [`FuzzyController`] is one compiled rule file (`quad-demo/controllers/*.fz`, or a
//! user's file in any format the toolkit reads: `.fz`, `.fis`, `.fll`, `.t2fis`, `.json`,
//! by extension). [`FuzzyController::axis`] puts it in a [`fuzzy_control::FuzzyPid`] with
//! the axis's scaling (`E = k_e e`, `dE = k_d Δe`, `u = k_0 U`, eqs 17-18, 22); each axis
//! gets its own engine scratch, sharing the compiled plan.
//!
//! The fuzzy PID follows the structure of Qiao & Mizumoto (1996, "PID type fuzzy
//! controller and parameters adaptive method", Fuzzy Sets and Systems 78) used for IT2 by
//! Kumbasar & Hagras (2014, "Big Bang-Big Crunch optimization based interval type-2 fuzzy
//! PID cascade controller design strategy", Information Sciences 282): one fuzzy PD
//! surface whose output `U` feeds a PD-type branch `k_0 U` and a PI-type branch
//! `k_i ∑ U dt`. A fuzzy PD alone has no integral action, so it cannot remove a steady
//! error caused by a constant disturbance (wind, a mass error); the PI branch can.

use std::path::Path;
use std::sync::Arc;

use anyhow::{anyhow, Context};
use fuzzy_control::{FuzzyGains, FuzzyPid, Limits, PlanSurface};
use fuzzy_core::{Plan, Scratch, SystemType, TypeReducer};
use fuzzy_dsl::formats::Format;
use serde::{Deserialize, Serialize};

use crate::controller::axis::check_gain;
use crate::controller::{Axes, AxisController, PidGains, PidSet};

/// The paper's IT2 fuzzy PD (alpha = 0.3, BMM beta = 0.3, Table 2 as printed).
pub const IT2_FPD: &str = include_str!("../../controllers/it2_fpd.fz");
/// The IT2 fuzzy PD with Table 2's odd entry (E = NB, dE = PS) corrected to NS.
pub const IT2_FPD_CORRECTED: &str = include_str!("../../controllers/it2_fpd_corrected.fz");
/// The type-1 fuzzy PD (the IT2 rule base without footprint of uncertainty).
pub const T1_FPD: &str = include_str!("../../controllers/t1_fpd.fz");
/// The type-1 fuzzy PD with Table 2 corrected.
pub const T1_FPD_CORRECTED: &str = include_str!("../../controllers/t1_fpd_corrected.fz");
/// The rule base of the IT2 fuzzy PID variant (the IT2-FPD rules, its own file).
pub const IT2_FPID: &str = include_str!("../../controllers/it2_fpid.fz");

/// A compiled two-input, one-output fuzzy controller (inputs `E`, `dE`; output `U`).
///
/// Cheap to clone: the plan is shared.
#[derive(Debug, Clone)]
pub struct FuzzyController {
    /// Where it came from (a file name), for messages and tables.
    name: String,
    /// The file's text and format, kept so that constants can be overridden later.
    source: Arc<str>,
    format: Format,
    /// Two inputs (`E`, `dE`, in that order), one output; immutable once built.
    plan: Arc<Plan>,
}

/// Scaling factors of one fuzzy axis (Fig. 5, eqs 17-18), plus the PI branch gain of the
/// fuzzy PID (zero for the paper's fuzzy PD).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuzzyAxisGains {
    /// Input scaling of the error, `E = k_e e`.
    pub ke: f64,
    /// Input scaling of the per-step difference, `dE = k_d Δe` (depends on `dt`).
    pub kd: f64,
    /// Output scaling of the PD branch, `u = k_0 U` (positive).
    pub k0: f64,
    /// Gain of the PI branch, `k_i ∑ U dt` (per second); 0 for a fuzzy PD.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub ki: f64,
}

/// Fuzzy gains of the six axes of the cascade.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuzzyGainSet {
    /// Outer loop, x.
    pub x: FuzzyAxisGains,
    /// Outer loop, y.
    pub y: FuzzyAxisGains,
    /// Outer loop, z.
    pub z: FuzzyAxisGains,
    /// Inner loop, roll.
    pub roll: FuzzyAxisGains,
    /// Inner loop, pitch.
    pub pitch: FuzzyAxisGains,
    /// Inner loop, yaw.
    pub yaw: FuzzyAxisGains,
}

#[allow(clippy::trivially_copy_pass_by_ref)] // serde's skip_serializing_if passes a reference
fn is_zero(value: &f64) -> bool {
    *value == 0.0
}

impl FuzzyController {
    /// Parse, lower and compile a `.fz` rule file's text; `overrides` replace `let`
    /// constants (e.g. `[("alpha", 0.5)]`).
    ///
    /// # Errors
    /// The rendered diagnostics of the file, a compile error, or a system that is not
    /// two inputs and one output.
    pub fn from_source(
        source: &str,
        file_name: &str,
        overrides: &[(&str, f64)],
    ) -> anyhow::Result<Self> {
        Self::from_text(source, Format::Fz, file_name, overrides)
    }

    /// Read and compile a controller in `format`; `overrides` replace `let` constants of
    /// a `.fz` file (other formats have none and refuse them).
    ///
    /// # Errors
    /// The rendered diagnostics of the file (each starting `error:`), a compile error, or
    /// a system that is not two inputs and one output.
    pub fn from_text(
        source: &str,
        format: Format,
        file_name: &str,
        overrides: &[(&str, f64)],
    ) -> anyhow::Result<Self> {
        let system = format
            .read(source, file_name, overrides)
            .map_err(|error| anyhow!("{error}"))?;
        let plan = system
            .compile()
            .with_context(|| format!("cannot compile '{file_name}'"))?;
        if plan.n_inputs() != 2 || plan.n_outputs() != 1 {
            return Err(anyhow!(
                "'{file_name}': a fuzzy PD needs two inputs (E, dE) and one output, found {} and {}",
                plan.n_inputs(),
                plan.n_outputs()
            ));
        }
        Ok(Self {
            name: file_name.to_string(),
            source: Arc::from(source),
            format,
            plan: Arc::new(plan),
        })
    }

    /// Read and compile a controller file, its format chosen by extension (`.fz`, `.fis`,
    /// `.fll`, `.fcl`, `.t2fis`, `.json`, as `fuzzy_dsl::formats::load_path`).
    ///
    /// # Errors
    /// When the extension is none of those, the file cannot be read, or as
    /// [`FuzzyController::from_text`].
    pub fn from_file(path: &Path, overrides: &[(&str, f64)]) -> anyhow::Result<Self> {
        let format = Format::from_path(path).ok_or_else(|| {
            anyhow!(
                "'{}': unknown controller format (expected .fz, .fis, .fll, .fcl, .t2fis or .json)",
                path.display()
            )
        })?;
        let source = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read '{}'", path.display()))?;
        Self::from_text(&source, format, &path.display().to_string(), overrides)
    }

    /// One of the shipped files (see the constants of this module), by its text.
    ///
    /// # Panics
    /// Never for the shipped constants: they are compiled by the unit tests.
    #[must_use]
    pub fn builtin(source: &'static str, name: &str) -> Self {
        Self::from_source(source, name, &[]).expect("shipped controllers compile (unit tested)")
    }

    /// The same controller with another IT2 type reducer (no effect on a type-1 system).
    #[must_use]
    pub fn with_reducer(&self, reducer: TypeReducer) -> Self {
        let mut plan = (*self.plan).clone();
        plan.set_reducer(reducer);
        Self {
            name: self.name.clone(),
            source: Arc::clone(&self.source),
            format: self.format,
            plan: Arc::new(plan),
        }
    }

    /// The same file rebuilt with `let` constants overridden (e.g. `alpha`, `beta`); the
    /// type reducer is the file's.
    ///
    /// # Errors
    /// When a name is no constant of the file, the file is not `.fz`, or the result is
    /// invalid.
    pub fn with_overrides(&self, overrides: &[(&str, f64)]) -> anyhow::Result<Self> {
        Self::from_text(&self.source, self.format, &self.name, overrides)
    }

    /// The rule file's text.
    #[must_use]
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The file it came from.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The compiled plan.
    #[must_use]
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// Type-1 or interval type-2.
    #[must_use]
    pub fn kind(&self) -> SystemType {
        self.plan.kind()
    }

    /// `U(E, dE)` at one point (allocates a scratch: for figures and tests, not loops).
    #[must_use]
    pub fn eval(&self, e: f64, de: f64) -> f64 {
        let mut scratch = Scratch::new(&self.plan);
        let mut out = [0.0];
        self.plan.eval(&[e, de], &mut scratch, &mut out);
        out[0]
    }

    /// One axis: a fuzzy PD, or a fuzzy PID when `gains.ki != 0`, sampled every `dt` (s),
    /// with inputs clamped to the universe `[-1, 1]`, the difference filtered with time
    /// constant `tau_d` (s), and the output limit and integral limit of `limits` (the same
    /// limits as the PID axis it replaces, so only the control law differs).
    ///
    /// # Errors
    /// When a gain is not finite, a limit negative or NaN, `tau_d` negative or `dt` not
    /// positive.
    pub fn axis(
        &self,
        gains: &FuzzyAxisGains,
        limits: &PidGains,
        tau_d: f64,
        dt: f64,
    ) -> anyhow::Result<AxisController> {
        let surface = PlanSurface::new(Arc::clone(&self.plan))?;
        let controller = fuzzy_pid(surface, gains, limits, tau_d, dt)?;
        Ok(AxisController::Fuzzy(controller))
    }

    /// Six fuzzy axes with the given gains; limits, filter time constant `limits.tau_d`
    /// and structure as the PID set `limits`; `dt` the control period (s).
    ///
    /// # Errors
    /// As [`FuzzyController::axis`], naming the axis.
    pub fn axes(&self, gains: &FuzzyGainSet, limits: &PidSet, dt: f64) -> anyhow::Result<Axes> {
        let tau_d = limits.tau_d;
        let axis = |name: &str, g: &FuzzyAxisGains, l: &PidGains| {
            self.axis(g, l, tau_d, dt)
                .with_context(|| format!("fuzzy axis {name}"))
        };
        Ok(Axes {
            x: axis("x", &gains.x, &limits.x)?,
            y: axis("y", &gains.y, &limits.y)?,
            z: axis("z", &gains.z, &limits.z)?,
            roll: axis("roll", &gains.roll, &limits.roll)?,
            pitch: axis("pitch", &gains.pitch, &limits.pitch)?,
            yaw: axis("yaw", &gains.yaw, &limits.yaw)?,
        })
    }
}

/// A fuzzy PD or PID on `surface` as [`FuzzyController::axis`] builds it: inputs clamped
/// to `[-1, 1]`, the difference filtered with `tau_d`, the output and integral limits of
/// `limits`.
///
/// # Errors
/// As [`FuzzyController::axis`].
pub(crate) fn fuzzy_pid<S: fuzzy_control::Surface>(
    surface: S,
    gains: &FuzzyAxisGains,
    limits: &PidGains,
    tau_d: f64,
    dt: f64,
) -> anyhow::Result<FuzzyPid<S>> {
    Ok(FuzzyPid::builder(
        surface,
        FuzzyGains::pid(gains.ke, gains.kd, gains.k0, gains.ki),
    )
    .sample_time(dt)
    .derivative_filter(tau_d)
    .input_limits(Limits::symmetric(1.0)?)
    .output_limits(limits.output_limits()?)
    .integral_limit(limits.integral_bound())
    .build()?)
}

impl FuzzyAxisGains {
    /// Scaling with the small-signal gains of a PID axis, for a surface of unit slope at
    /// the origin (`U ≈ E + dE`, as Table 2's diagonal pattern gives the type-1 system):
    /// `k_0 k_e = k_p`, `k_0 k_d = k_d^{PID} / dt`, `k_i` as given. `ke` picks the error at
    /// which `E` reaches the edge of the universe (`1 / ke`).
    #[must_use]
    pub fn matching_pid(pid: &PidGains, ke: f64, dt: f64, ki: f64) -> Self {
        let k0 = pid.kp / ke;
        Self {
            ke,
            kd: pid.kd / (dt * k0),
            k0,
            ki,
        }
    }

    /// Check the gains before flying: finite, `ke`, `kd` and `ki` zero or more, `k0`
    /// positive (eq 18's output scaling; a zero `k0` would turn the PD branch off and a
    /// negative one the feedback around).
    ///
    /// # Errors
    /// The first offending gain, by its name in the gain files.
    pub fn validate(&self) -> anyhow::Result<()> {
        check_gain("ke", self.ke)?;
        check_gain("kd", self.kd)?;
        check_gain("k0", self.k0)?;
        anyhow::ensure!(self.k0 > 0.0, "k0 must be positive, got {}", self.k0);
        check_gain("ki", self.ki)
    }
}

impl FuzzyGainSet {
    /// Check every axis ([`FuzzyAxisGains::validate`]).
    ///
    /// # Errors
    /// Naming the axis and the gain, e.g. `pitch.k0 must be positive, got 0`.
    pub fn validate(&self) -> anyhow::Result<()> {
        for (name, gains) in ["x", "y", "z", "roll", "pitch", "yaw"]
            .into_iter()
            .zip(self.as_array())
        {
            gains
                .validate()
                .map_err(|error| anyhow!("{name}.{error}"))?;
        }
        Ok(())
    }

    /// The axes as an array, in the order x, y, z, roll, pitch, yaw.
    #[must_use]
    pub fn as_array(&self) -> [FuzzyAxisGains; 6] {
        [self.x, self.y, self.z, self.roll, self.pitch, self.yaw]
    }

    /// The inverse of [`FuzzyGainSet::as_array`].
    #[must_use]
    pub fn from_array(axes: [FuzzyAxisGains; 6]) -> Self {
        let [x, y, z, roll, pitch, yaw] = axes;
        Self {
            x,
            y,
            z,
            roll,
            pitch,
            yaw,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_files_compile_with_the_expected_kinds() {
        for (source, kind) in [
            (IT2_FPD, SystemType::Interval2),
            (IT2_FPD_CORRECTED, SystemType::Interval2),
            (IT2_FPID, SystemType::Interval2),
            (T1_FPD, SystemType::Type1),
            (T1_FPD_CORRECTED, SystemType::Type1),
        ] {
            let c = FuzzyController::from_source(source, "shipped.fz", &[]).unwrap();
            assert_eq!(c.kind(), kind);
            assert_eq!(c.plan().n_rules(), 25);
        }
    }

    #[test]
    fn surfaces_are_odd_and_type1_is_bilinear_in_the_linear_region() {
        let t1 = FuzzyController::builtin(T1_FPD, "t1_fpd.fz");
        let it2 = FuzzyController::builtin(IT2_FPD, "it2_fpd.fz");
        assert!(t1.eval(0.0, 0.0).abs() < 1e-12);
        assert!(it2.eval(0.0, 0.0).abs() < 1e-12);
        // Inside [-0.5, 0.5]^2 the printed table is the diagonal pattern: U = E + dE for
        // the type-1 system (the triangles form a partition there).
        assert!((t1.eval(0.2, 0.1) - 0.3).abs() < 1e-12);
        assert!((t1.eval(0.3, -0.1) - 0.2).abs() < 1e-12);
        // The IT2 system is odd there, U(-E, -dE) = -U(E, dE), as its sets and the
        // diagonal table are symmetric, but not linear: the lower sets (ZE at height
        // alpha, the others at 1 - alpha) weight the outer consequents more, so BMM
        // overshoots E + dE.
        for (e, de) in [(0.3, -0.1), (0.3, 0.2), (0.1, 0.05), (-0.45, 0.2)] {
            let (u, mirrored) = (it2.eval(e, de), it2.eval(-e, -de));
            assert!(u.abs() > 1e-3, "({e}, {de}): {u}");
            assert!(
                (u + mirrored).abs() < 1e-12,
                "({e}, {de}): {u} vs {mirrored}"
            );
        }
        let u = it2.eval(0.3, -0.1);
        assert!(u > 0.2 + 1e-3, "IT2 steeper than E + dE: {u}");
        // The odd entry: E = NB, dE = PS gives PS as printed, NS corrected; so the printed
        // table breaks the oddness at that corner and the corrected one keeps it.
        let corrected = FuzzyController::builtin(T1_FPD_CORRECTED, "t1_fpd_corrected.fz");
        assert!((t1.eval(-1.0, 0.5) - 0.5).abs() < 1e-12);
        assert!((corrected.eval(-1.0, 0.5) + 0.5).abs() < 1e-12);
        assert!((t1.eval(-1.0, 0.5) + t1.eval(1.0, -0.5)).abs() > 0.5);
        assert!((corrected.eval(-1.0, 0.5) + corrected.eval(1.0, -0.5)).abs() < 1e-12);
    }

    #[test]
    fn km_and_bmm_differ() {
        let bmm = FuzzyController::builtin(IT2_FPD, "it2_fpd.fz");
        let km = bmm.with_reducer(TypeReducer::KarnikMendel);
        let (a, b) = (bmm.eval(0.3, 0.2), km.eval(0.3, 0.2));
        assert!(
            a.is_finite() && b.is_finite() && (a - b).abs() > 1e-6,
            "{a} {b}"
        );
    }

    #[test]
    fn alpha_override_changes_the_surface() {
        let a = FuzzyController::from_source(IT2_FPD, "it2_fpd.fz", &[("alpha", 0.3)]).unwrap();
        let b = FuzzyController::from_source(IT2_FPD, "it2_fpd.fz", &[("alpha", 0.9)]).unwrap();
        assert!((a.eval(0.2, 0.1) - b.eval(0.2, 0.1)).abs() > 1e-6);
        assert!(FuzzyController::from_source(IT2_FPD, "it2_fpd.fz", &[("gamma", 1.0)]).is_err());
    }

    #[test]
    fn axes_fly_the_plan_with_the_pid_limits_and_reject_bad_gains() {
        let t1 = FuzzyController::builtin(T1_FPD, "t1_fpd.fz");
        let limits = PidGains {
            output_limit: Some(0.5),
            ..PidGains::default()
        };
        let gains = FuzzyAxisGains {
            ke: 2.0,
            kd: 0.0,
            k0: 1.0,
            ki: 0.0,
        };
        let mut axis = t1.axis(&gains, &limits, 0.0, 0.01).unwrap();
        // E = 0.2 lies in the linear region: u = k0 U = 0.2.
        assert!((axis.update(0.1) - 0.2).abs() < 1e-12);
        // E clamped to 1, U = 1, then the output limit.
        assert_eq!(axis.update(10.0), 0.5);
        let mut pid = t1
            .axis(
                &FuzzyAxisGains { ki: 1.0, ..gains },
                &PidGains::default(),
                0.0,
                0.01,
            )
            .unwrap();
        let mut u = 0.0;
        for _ in 0..100 {
            u = pid.update(0.1);
        }
        // After 1 s at U = 0.2: u = k0 U + ki ∑ U dt = 0.2 + 0.2.
        assert!((u - 0.4).abs() < 1e-9, "{u}");
        let bad = FuzzyAxisGains { k0: 0.0, ..gains };
        let set = FuzzyGainSet {
            pitch: bad,
            ..FuzzyGainSet::from_array([gains; 6])
        };
        assert_eq!(
            set.validate().unwrap_err().to_string(),
            "pitch.k0 must be positive, got 0"
        );
        let nan = FuzzyAxisGains {
            ke: f64::NAN,
            ..gains
        };
        assert!(nan
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("ke must be a finite"));
        assert!(t1.axis(&nan, &limits, 0.0, 0.01).is_err());
    }

    #[test]
    fn reads_every_format_by_extension() {
        let dir = tempfile::tempdir().unwrap();
        let mut system = fuzzy_dsl::load_str(T1_FPD, "t1_fpd.fz", &[]).unwrap();
        // MATLAB's .fis states no other no-fire policy than mid-range; the T1 FPD fires
        // everywhere on its universe, so that changes no value here.
        system.output_mut(fuzzy_core::OutputId(0)).unwrap().no_fire = fuzzy_core::NoFire::MidRange;
        let t1 = FuzzyController::builtin(T1_FPD, "t1_fpd.fz");
        for ext in ["fis", "json", "fz"] {
            let path = dir.path().join(format!("t1.{ext}"));
            let text = Format::from_extension(ext).unwrap().write(&system).unwrap();
            std::fs::write(&path, text).unwrap();
            let read = FuzzyController::from_file(&path, &[]).unwrap();
            assert_eq!(read.plan().n_rules(), 25, "{ext}");
            for (e, de) in [(0.2, 0.1), (-0.7, 0.3), (0.95, -0.9)] {
                let (a, b) = (read.eval(e, de), t1.eval(e, de));
                assert!((a - b).abs() < 1e-12, "{ext} at ({e}, {de}): {a} vs {b}");
            }
        }
        // .fll and .t2fis: two-input, one-output systems of the conformance corpus (the
        // second an IT2 fuzzy PID), each the same as the toolkit's own reader gives.
        let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/conformance");
        for file in [
            "fuzzylite/takagi-sugeno/matlab/fpeaks.fll",
            "t2tb/3_2_ControlSystemsExample_IT2_FPID.t2fis",
        ] {
            let path = corpus.join(file);
            let read = FuzzyController::from_file(&path, &[]).unwrap();
            let system = fuzzy_dsl::formats::load_path(&path, &[]).unwrap().system;
            let (lo_e, hi_e) = system.inputs()[0].range();
            let (lo_de, hi_de) = system.inputs()[1].range();
            let plan = system.compile().unwrap();
            let mut scratch = Scratch::new(&plan);
            for t in [0.1, 0.45, 0.8] {
                let (e, de) = (
                    lo_e + t * (hi_e - lo_e),
                    lo_de + (1.0 - t) * (hi_de - lo_de),
                );
                let mut out = [0.0];
                plan.eval(&[e, de], &mut scratch, &mut out);
                let got = read.eval(e, de);
                assert!(got.is_finite(), "{file}");
                assert_eq!(got.to_bits(), out[0].to_bits(), "{file} at ({e}, {de})");
            }
        }
        let bad = dir.path().join("bad.fis");
        std::fs::write(&bad, "not a fis file").unwrap();
        let message = format!("{:#}", FuzzyController::from_file(&bad, &[]).unwrap_err());
        assert!(message.starts_with("error: "), "{message}");
        assert_eq!(message.matches("error:").count(), 1, "{message}");
        let unknown = FuzzyController::from_file(Path::new("x.txt"), &[]).unwrap_err();
        assert!(unknown.to_string().contains("unknown controller format"));
    }

    #[test]
    fn matching_pid_gains() {
        let pid = PidGains {
            kp: 12.0,
            kd: 6.0,
            ..PidGains::default()
        };
        let g = FuzzyAxisGains::matching_pid(&pid, 0.5, 0.01, 0.0);
        assert!((g.k0 * g.ke - 12.0).abs() < 1e-12);
        assert!((g.k0 * g.kd * 0.01 - 6.0).abs() < 1e-12);
    }
}
