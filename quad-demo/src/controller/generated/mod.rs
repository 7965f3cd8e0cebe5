//! The shipped fuzzy PD rule files as code: each module is what `fuzzy codegen FILE --lang
//! rust` writes (f64), committed, so the controller flies without the engine. The test
//! `tests/generated.rs` regenerates every module and fails when one differs from its file
//! (`QUAD_DEMO_REGENERATE=1` rewrites them), and flies the paper's helix with each, which
//! must give the engine's RMSE.
//!
//! | module | rule file | type reduction |
//! | --- | --- | --- |
//! | [`t1_fpd`] | `controllers/t1_fpd.fz` | (type-1) |
//! | [`it2_fpd_bmm`] | `controllers/it2_fpd.fz` | BMM(0.3), the file's own |
//! | [`it2_fpd_km`] | `controllers/it2_fpd.fz` | Karnik-Mendel (`--reducer km`) |

use anyhow::Context;

use crate::controller::fuzzy::{fuzzy_pid, FuzzyGainSet};
use crate::controller::{Axes, AxisController, PidSet};

#[rustfmt::skip]
pub mod t1_fpd;
#[rustfmt::skip]
pub mod it2_fpd_bmm;
#[rustfmt::skip]
pub mod it2_fpd_km;

/// A generated surface `U = f(E, dE)`.
pub type Surface = fn(f64, f64) -> f64;

/// The T1 fuzzy PD's surface, generated.
#[must_use]
pub fn t1_fpd_surface(e: f64, de: f64) -> f64 {
    t1_fpd::eval(&[e, de])[0]
}

/// The IT2 fuzzy PD's surface with BMM, generated.
#[must_use]
pub fn it2_fpd_bmm_surface(e: f64, de: f64) -> f64 {
    it2_fpd_bmm::eval(&[e, de])[0]
}

/// The IT2 fuzzy PD's surface with Karnik-Mendel, generated.
#[must_use]
pub fn it2_fpd_km_surface(e: f64, de: f64) -> f64 {
    it2_fpd_km::eval(&[e, de])[0]
}

/// Six fuzzy axes on a generated `surface`, built as
/// [`FuzzyController::axes`](crate::controller::fuzzy::FuzzyController::axes) builds them
/// on a plan.
///
/// # Errors
/// As [`FuzzyController::axes`](crate::controller::fuzzy::FuzzyController::axes).
pub fn axes(
    surface: Surface,
    gains: &FuzzyGainSet,
    limits: &PidSet,
    dt: f64,
) -> anyhow::Result<Axes> {
    let tau_d = limits.tau_d;
    let axis = |name: &str, g, l| -> anyhow::Result<AxisController> {
        Ok(AxisController::Generated(
            fuzzy_pid(surface, g, l, tau_d, dt).with_context(|| format!("fuzzy axis {name}"))?,
        ))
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
