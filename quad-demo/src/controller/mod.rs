//! The paper's two-loop cascade (Fig. 4, eqs 23-24): an outer loop on x, y, z giving the
//! virtual accelerations `u_x, u_y, u_z`, an attitude inversion giving `phi_d, theta_d`
//! and the thrust `u1`, and an inner loop on roll, pitch and yaw giving `u2, u3, u4`.
//!
//! Each of the six axes is an [`AxisController`], PID or fuzzy PD, so the three families
//! of the paper run through the same code.
//!
//! Units: `u_x, u_y` are desired horizontal accelerations (m/s^2) and `u_z` the desired
//! vertical specific thrust (m/s^2), the z axis output plus `g`; `u1 = m u_z / (c(phi)
//! c(theta))` (eq 23). The fuzzy altitude law of eq 26, `u1 = U + m g`, is the hover form
//! of the same thing with `m` absorbed in the output scaling; we keep eq 23's tilt
//! compensation for every family so that only the axis controllers differ.

mod axis;
pub mod fuzzy;
mod gains;
pub mod generated;

pub use axis::{AxisController, FuzzyAxis, GeneratedAxis, PidGains};
pub use gains::GainsFile;

use anyhow::Context;
use nalgebra::Vector3;
use serde::Deserialize;

use crate::model::{idx, Inputs, Params, StateVector};
use crate::trajectory::Reference;

/// How the desired roll and pitch are computed from `(u_x, u_y, u_z)` and `psi_d`.
///
/// With thrust along the body z axis, eq 3 reads `[x'', y'', z'' + g] = (u1/m) R e_3`,
/// and solving it for the angles gives exactly
/// `phi_d = asin((u_x s(psi) - u_y c(psi)) / n)` and
/// `theta_d = atan2(u_x c(psi) + u_y s(psi), u_z)`, with `n = |(u_x, u_y, u_z)|`.
///
/// Eq 24 as printed has that `phi_d` (with `u_1` in `n` where `u_z` is meant), but divides
/// the pitch numerator by `n` as well: `theta_d = atan((..) / n)`. Since the numerator is
/// `n c(phi) s(theta)`, eq 24 actually returns `atan(c(phi_d) s(theta_exact))`: right to
/// first order, under-tilting beyond that and never beyond 45 degrees. So eq 24 holds up
/// near hover only; it is a saturating approximation, not the inversion.
///
/// Default: [`AttitudeInversion::Eq24`]. On the paper's helix both it and the exact
/// inversion converge with the gains of `gains.toml`, but the 2 m initial x error makes
/// the outer loop ask for large tilts, and there eq 24's under-tilt acts as a soft
/// saturation. Over a grid of 81 PID gain sets (inner kp 7/14/28, kd 0.5/1/2; outer kp
/// 4/8/16, kd 3/6/10; no outer output limit) the exact inversion lost the vehicle in
/// 29 runs with the 35 degree tilt bound and 42 without any guard, eq 24 in 19 and 18
/// (40 s helix flights, `tau_d = 0.01`; lost = diverged or tilt beyond 1.2 rad).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AttitudeInversion {
    /// The exact inversion above. It realises exactly the commanded acceleration; with
    /// `u_z > 0` (ensured by [`CascadeConfig::min_vertical`]) pitch stays below 90
    /// degrees, and [`CascadeConfig::max_tilt`] bounds both angles.
    Exact,
    /// Eq 24 as printed, reading its `u_1` as `u_z` so that the units agree. Default.
    #[default]
    Eq24,
    /// Eq 24 literally: `n = sqrt(u_x^2 + u_y^2 + u_1^2)` with `u_1` the thrust in newtons
    /// from eq 23, mixing N with m/s^2 (with Table 1, `u_1 ≈ 0.65 u_z`, so it tilts more).
    Eq24Literal,
}

/// Options of the cascade. Deserializable; missing fields take the defaults.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CascadeConfig {
    /// Roll/pitch inversion (eq 24 or exact).
    pub inversion: AttitudeInversion,
    /// Bound on `|phi_d|` and `|theta_d|` (rad). `None`: only what the inversion implies.
    /// The paper states `-pi/2 < phi, theta < pi/2` (Section 2.1) and no tighter limit.
    pub max_tilt: Option<f64>,
    /// Lower bound on `u_z` (m/s^2), keeping commanded thrust upward; eq 23 and the exact
    /// inversion are singular at `u_z = 0`. Not in the paper.
    pub min_vertical: f64,
    /// Lower bound on `c(phi) c(theta)` in eq 23, which otherwise divides by zero at 90
    /// degrees of tilt. Not in the paper.
    pub min_tilt_cos: f64,
    /// Upper bound on the thrust `u1`, as a multiple of the nominal weight `m g`. With a
    /// rotor speed limit, a thrust command at the limit leaves no differential thrust for
    /// the attitude loop (eq 6's plain clamp has no torque priority), and a tilted vehicle
    /// whose eq 23 asks for ever more thrust can tumble. `None`: unlimited. Not in the
    /// paper.
    pub max_thrust_ratio: Option<f64>,
    /// Add the reference acceleration to `(u_x, u_y, u_z)`. The paper does not; off by
    /// default.
    pub feedforward: bool,
}

/// PID gains of all six axes and the shared derivative filter time constant, as stored in
/// `quad-demo/gains.toml`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PidSet {
    /// Derivative filter time constant `tau_d` (s), shared by all axes (and by the fuzzy
    /// PD's difference filter).
    pub tau_d: f64,
    /// Outer loop, x: error (m) to `u_x` (m/s^2).
    pub x: PidGains,
    /// Outer loop, y: error (m) to `u_y` (m/s^2).
    pub y: PidGains,
    /// Outer loop, z: error (m) to `u_z - g` (m/s^2).
    pub z: PidGains,
    /// Inner loop, roll: error (rad) to `u2` (N).
    pub roll: PidGains,
    /// Inner loop, pitch: error (rad) to `u3` (N).
    pub pitch: PidGains,
    /// Inner loop, yaw: error (rad) to `u4` (N m).
    pub yaw: PidGains,
}

/// One controller per axis.
#[derive(Debug)]
pub struct Axes {
    /// Outer loop, x.
    pub x: AxisController,
    /// Outer loop, y.
    pub y: AxisController,
    /// Outer loop, z.
    pub z: AxisController,
    /// Inner loop, roll.
    pub roll: AxisController,
    /// Inner loop, pitch.
    pub pitch: AxisController,
    /// Inner loop, yaw.
    pub yaw: AxisController,
}

/// The cascade: six axis controllers plus the nominal parameters eq 23 needs.
#[derive(Debug)]
pub struct Cascade {
    /// The axis controllers; replace one to mix families (e.g. a fuzzy inner loop).
    pub axes: Axes,
    /// Options.
    pub config: CascadeConfig,
    /// Mass the controller believes in (kg), for eq 23.
    pub nominal_mass: f64,
    /// Gravity the controller believes in (m/s^2).
    pub nominal_g: f64,
}

/// What one [`Cascade::update`] computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// Commanded inputs `(u1, u2, u3, u4)`, before rotor saturation.
    pub inputs: Inputs,
    /// Outer-loop outputs `(u_x, u_y, u_z)` after limits (m/s^2).
    pub virtual_accel: Vector3<f64>,
    /// Desired roll from the inversion (rad).
    pub phi_d: f64,
    /// Desired pitch from the inversion (rad).
    pub theta_d: f64,
}

impl Default for CascadeConfig {
    fn default() -> Self {
        Self {
            inversion: AttitudeInversion::Eq24,
            max_tilt: Some(35f64.to_radians()),
            min_vertical: 0.5,
            // Defaults kept as before the thrust cap existed so that gain files written
            // earlier fly unchanged; the shipped gains.toml sets 0.5 and 1.7.
            min_tilt_cos: 0.3,
            max_thrust_ratio: None,
            feedforward: false,
        }
    }
}

impl PidSet {
    /// Build six PID axes from these gains, sampled every `dt` (s).
    ///
    /// # Errors
    /// When a gain is not finite, a limit is negative or NaN, `tau_d` is negative or `dt`
    /// not positive.
    pub fn axes(&self, dt: f64) -> anyhow::Result<Axes> {
        let pid = |name: &str, g: &PidGains| {
            g.controller(self.tau_d, dt)
                .map(AxisController::Pid)
                .with_context(|| format!("pid.{name}"))
        };
        Ok(Axes {
            x: pid("x", &self.x)?,
            y: pid("y", &self.y)?,
            z: pid("z", &self.z)?,
            roll: pid("roll", &self.roll)?,
            pitch: pid("pitch", &self.pitch)?,
            yaw: pid("yaw", &self.yaw)?,
        })
    }

    /// The axes with their names in `gains.toml`, in the order x, y, z, roll, pitch, yaw.
    #[must_use]
    pub fn named(&self) -> [(&'static str, &PidGains); 6] {
        [
            ("x", &self.x),
            ("y", &self.y),
            ("z", &self.z),
            ("roll", &self.roll),
            ("pitch", &self.pitch),
            ("yaw", &self.yaw),
        ]
    }

    /// Check every gain and limit before flying ([`PidGains::validate`]) and the filter
    /// time constant.
    ///
    /// # Errors
    /// Naming the axis and the field, e.g. `pid.roll.kp must be a finite number, got NaN`.
    pub fn validate(&self) -> anyhow::Result<()> {
        anyhow::ensure!(
            self.tau_d.is_finite() && self.tau_d >= 0.0,
            "pid.tau_d must be a non-negative number of seconds, got {}",
            self.tau_d
        );
        for (name, gains) in self.named() {
            gains
                .validate()
                .map_err(|error| anyhow::anyhow!("pid.{name}.{error}"))?;
        }
        Ok(())
    }
}

impl Axes {
    /// The sample time (s) the six axes share.
    ///
    /// # Panics
    /// When the axes were built for different sample times (a programming error).
    #[must_use]
    pub fn sample_time(&self) -> f64 {
        let dt = self.x.sample_time();
        for axis in [&self.y, &self.z, &self.roll, &self.pitch, &self.yaw] {
            assert_eq!(
                axis.sample_time(),
                dt,
                "the axes of a cascade share a sample time"
            );
        }
        dt
    }

    /// Reset every axis.
    pub fn reset(&mut self) {
        for axis in [
            &mut self.x,
            &mut self.y,
            &mut self.z,
            &mut self.roll,
            &mut self.pitch,
            &mut self.yaw,
        ] {
            axis.reset();
        }
    }
}

/// Desired `(phi_d, theta_d)` from virtual accelerations `a = (u_x, u_y, u_z)`, yaw
/// reference `psi_d` and, for [`AttitudeInversion::Eq24Literal`], the thrust `u1` (N).
///
/// Arguments outside the arcsine's domain cannot occur for the exact and `Eq24` forms
/// (`|numerator| <= n`); for the literal form the argument is clamped to `[-1, 1]`.
#[must_use]
pub fn desired_attitude(
    inversion: AttitudeInversion,
    a: &Vector3<f64>,
    psi_d: f64,
    u1: f64,
) -> (f64, f64) {
    let (s, c) = psi_d.sin_cos();
    let roll_num = a[0] * s - a[1] * c;
    let pitch_num = a[0] * c + a[1] * s;
    let horizontal = a[0] * a[0] + a[1] * a[1];
    match inversion {
        AttitudeInversion::Exact => {
            let n = (horizontal + a[2] * a[2]).sqrt();
            (safe_asin(roll_num, n), pitch_num.atan2(a[2]))
        }
        AttitudeInversion::Eq24 => {
            let n = (horizontal + a[2] * a[2]).sqrt();
            (safe_asin(roll_num, n), (pitch_num / n).atan())
        }
        AttitudeInversion::Eq24Literal => {
            let n = (horizontal + u1 * u1).sqrt();
            (safe_asin(roll_num, n), (pitch_num / n).atan())
        }
    }
}

/// `asin(num / den)` with the ratio clamped to `[-1, 1]`, and 0 for `den = 0` (no
/// acceleration commanded: level). NaN stays NaN.
#[inline]
fn safe_asin(num: f64, den: f64) -> f64 {
    if den == 0.0 {
        0.0
    } else {
        (num / den).clamp(-1.0, 1.0).asin()
    }
}

/// Wrap an angle to `(-pi, pi]`, so that the yaw error takes the short way round.
#[must_use]
#[inline]
pub fn wrap_angle(angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let wrapped = (angle + PI).rem_euclid(TAU) - PI;
    if wrapped == -PI {
        PI
    } else {
        wrapped
    }
}

impl Cascade {
    /// A cascade with the given axes, options and nominal (controller-side) parameters.
    #[must_use]
    pub fn new(axes: Axes, config: CascadeConfig, nominal: &Params) -> Self {
        Self {
            axes,
            config,
            nominal_mass: nominal.mass,
            nominal_g: nominal.g,
        }
    }

    /// A PID cascade from a gain set, sampled every `dt` (s).
    ///
    /// # Errors
    /// As [`PidSet::axes`].
    pub fn pid(
        gains: &PidSet,
        config: CascadeConfig,
        nominal: &Params,
        dt: f64,
    ) -> anyhow::Result<Self> {
        Ok(Self::new(gains.axes(dt)?, config, nominal))
    }

    /// The controllers' sample time (s): the period at which [`Cascade::update`] must be
    /// called.
    #[must_use]
    pub fn sample_time(&self) -> f64 {
        self.axes.sample_time()
    }

    /// One control step, one sample time after the previous one: `measured` state
    /// (possibly noisy) and `reference`.
    ///
    /// Only positions and angles of `measured` are used: like the paper's PD laws, the
    /// controllers differentiate errors themselves (eq 22).
    pub fn update(&mut self, measured: &StateVector, reference: &Reference) -> Command {
        let cfg = &self.config;
        let (phi, theta, psi) = (measured[idx::PHI], measured[idx::THETA], measured[idx::PSI]);

        // Outer loop (Fig. 4): position errors e = chi_d - chi (Section 2.2).
        let mut a = Vector3::new(
            self.axes.x.update(reference.position[0] - measured[idx::X]),
            self.axes.y.update(reference.position[1] - measured[idx::Y]),
            self.axes.z.update(reference.position[2] - measured[idx::Z]) + self.nominal_g,
        );
        if cfg.feedforward {
            a += reference.acceleration;
        }
        a[2] = a[2].max(cfg.min_vertical);

        // Eq 23: u1 = m u_z / (c(phi) c(theta)), with the measured attitude.
        let tilt_cos = (phi.cos() * theta.cos()).max(cfg.min_tilt_cos);
        let u1_max = cfg.max_thrust_ratio.map_or(f64::INFINITY, |ratio| {
            ratio.abs() * self.nominal_mass * self.nominal_g
        });
        let u1 = (self.nominal_mass * a[2] / tilt_cos).min(u1_max);

        // Eq 24 or the exact inversion, then the tilt bound.
        let (mut phi_d, mut theta_d) = desired_attitude(cfg.inversion, &a, reference.psi, u1);
        if let Some(max_tilt) = cfg.max_tilt {
            let max_tilt = max_tilt.abs();
            phi_d = phi_d.clamp(-max_tilt, max_tilt);
            theta_d = theta_d.clamp(-max_tilt, max_tilt);
        }

        // Inner loop: attitude errors (Section 2.2), u2..u4 (eq 23 / eq 25).
        let u2 = self.axes.roll.update(phi_d - phi);
        let u3 = self.axes.pitch.update(theta_d - theta);
        let u4 = self.axes.yaw.update(wrap_angle(reference.psi - psi));

        Command {
            inputs: Inputs::new(u1, u2, u3, u4),
            virtual_accel: a,
            phi_d,
            theta_d,
        }
    }

    /// Reset all axis controllers.
    pub fn reset(&mut self) {
        self.axes.reset();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rotation;

    #[test]
    fn exact_inversion_reproduces_acceleration_direction() {
        let a = Vector3::new(1.3, -2.1, 9.0);
        for psi in [0.0, 0.4, -1.2, 2.8] {
            let (phi, theta) = desired_attitude(AttitudeInversion::Exact, &a, psi, 0.0);
            let axis = rotation(phi, theta, psi).column(2).into_owned();
            assert!((axis * a.norm() - a).abs().max() < 1e-12, "psi {psi}");
        }
    }

    #[test]
    fn eq24_agrees_to_first_order_and_under_tilts() {
        let psi = 0.3;
        let small = Vector3::new(0.05, 0.03, 9.8);
        let (pe, te) = desired_attitude(AttitudeInversion::Exact, &small, psi, 0.0);
        let (p24, t24) = desired_attitude(AttitudeInversion::Eq24, &small, psi, 0.0);
        assert!((pe - p24).abs() < 1e-12);
        assert!((te - t24).abs() < 1e-6);
        let large = Vector3::new(8.0, 0.0, 9.8);
        let (_, te) = desired_attitude(AttitudeInversion::Exact, &large, 0.0, 0.0);
        let (_, t24) = desired_attitude(AttitudeInversion::Eq24, &large, 0.0, 0.0);
        assert!(t24 < te - 0.1, "{t24} vs {te}");
        let huge = Vector3::new(1e6, 0.0, 9.8);
        let (_, t24) = desired_attitude(AttitudeInversion::Eq24, &huge, 0.0, 0.0);
        assert!(t24 <= std::f64::consts::FRAC_PI_4);
    }

    #[test]
    fn signs_follow_eq_3() {
        // Positive x acceleration needs positive pitch; positive y needs negative roll.
        let (phi, theta) = desired_attitude(
            AttitudeInversion::Exact,
            &Vector3::new(1.0, 0.0, 9.8),
            0.0,
            0.0,
        );
        assert!(theta > 0.0 && phi.abs() < 1e-12);
        let (phi, _) = desired_attitude(
            AttitudeInversion::Exact,
            &Vector3::new(0.0, 1.0, 9.8),
            0.0,
            0.0,
        );
        assert!(phi < 0.0);
    }

    #[test]
    fn wrap_angle_range() {
        use std::f64::consts::PI;
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert!((wrap_angle(0.1) - 0.1).abs() < 1e-15);
    }

    #[test]
    fn hover_command_at_rest() {
        let params = Params::default();
        let gains = PidSet {
            tau_d: 0.0,
            z: PidGains {
                kp: 1.0,
                ..PidGains::default()
            },
            ..PidSet::default()
        };
        let mut cascade = Cascade::pid(&gains, CascadeConfig::default(), &params, 0.01).unwrap();
        let command = cascade.update(
            &StateVector::zeros(),
            &Reference::hold(Vector3::zeros(), 0.0),
        );
        assert!((command.inputs[0] - params.weight()).abs() < 1e-12);
        assert_eq!(
            command.inputs.fixed_rows::<3>(1).into_owned(),
            Vector3::zeros()
        );
    }
}
