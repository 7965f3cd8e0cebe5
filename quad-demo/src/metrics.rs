//! Flight metrics: position RMSE (Table 3's index), over the whole run and after the initial
//! transient, and divergence detection.

use nalgebra::Vector3;

use crate::model::{idx, StateVector};
use crate::sim::{Flight, Recorder, Sample};

/// Start of the "after transient" RMSE window (s).
pub const TRANSIENT_END: f64 = 5.0;

/// Why a flight was declared diverged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DivergenceKind {
    /// A state component became NaN or infinite.
    NonFinite,
    /// `|position|` exceeded the bound (m).
    OutOfBounds {
        /// The bound that was exceeded (m).
        bound: f64,
    },
}

/// A divergence and when it was detected.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Divergence {
    /// Time of the first offending sample (s).
    pub t: f64,
    /// What went wrong.
    pub kind: DivergenceKind,
}

/// Summary of one flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    /// RMSE of `(e_x, e_y, e_z)` over all recorded samples (m), as in Table 3.
    pub rmse: Vector3<f64>,
    /// RMSE over samples with `t >= TRANSIENT_END` (m); NaN if there are none.
    pub rmse_after_transient: Vector3<f64>,
    /// Largest `|e|` per axis over samples with `t >= TRANSIENT_END` (m); NaN if none.
    pub max_error_after_transient: Vector3<f64>,
    /// Set if the flight diverged; the RMSEs then cover only the samples before it and
    /// should not be compared with those of complete flights.
    pub diverged: Option<Divergence>,
}

/// Running sums of the squared position errors, over the whole run and over
/// `t >= TRANSIENT_END`: the RMSEs of [`metrics`] without storing the flight.
///
/// The sums are taken in sample order with the same operations as [`position_rmse`], so
/// the results are bit-identical to it (tested).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RmseAccumulator {
    /// Sum of squared errors per axis, all samples.
    sum: Vector3<f64>,
    /// Samples added to `sum`.
    n_samples: usize,
    /// Sum of squared errors per axis, samples with `t >= TRANSIENT_END`.
    sum_after: Vector3<f64>,
    /// Samples added to `sum_after`.
    n_samples_after: usize,
}

/// Check one state: NaN/infinite components, or `|position| > bound`.
#[must_use]
pub fn check_state(state: &StateVector, bound: f64) -> Option<DivergenceKind> {
    if state.iter().any(|v| !v.is_finite()) {
        Some(DivergenceKind::NonFinite)
    } else if state.fixed_rows::<3>(idx::X).norm() > bound {
        Some(DivergenceKind::OutOfBounds { bound })
    } else {
        None
    }
}

/// Per-axis position RMSE over the samples with `t >= t_from` (m); NaN if there are none.
#[must_use]
pub fn position_rmse(flight: &Flight, t_from: f64) -> Vector3<f64> {
    let mut sum = Vector3::zeros();
    let mut n_samples = 0usize;
    for (error, _) in position_errors(flight).filter(|(_, t)| *t >= t_from) {
        sum += error.component_mul(&error);
        n_samples += 1;
    }
    (sum / n_samples as f64).map(f64::sqrt)
}

/// Per-axis largest absolute position error over samples with `t >= t_from` (m).
#[must_use]
pub fn max_position_error(flight: &Flight, t_from: f64) -> Vector3<f64> {
    let mut max: Option<Vector3<f64>> = None;
    for (error, _) in position_errors(flight).filter(|(_, t)| *t >= t_from) {
        let abs = error.abs();
        max = Some(max.map_or(abs, |m| m.sup(&abs)));
    }
    max.unwrap_or_else(|| Vector3::repeat(f64::NAN))
}

/// Metrics of a flight.
#[must_use]
pub fn metrics(flight: &Flight) -> Metrics {
    Metrics {
        rmse: position_rmse(flight, f64::NEG_INFINITY),
        rmse_after_transient: position_rmse(flight, TRANSIENT_END),
        max_error_after_transient: max_position_error(flight, TRANSIENT_END),
        diverged: flight.diverged,
    }
}

/// `(reference - position, t)` per recorded sample.
fn position_errors(flight: &Flight) -> impl Iterator<Item = (Vector3<f64>, f64)> + '_ {
    flight
        .state
        .iter()
        .zip(&flight.reference)
        .zip(&flight.t)
        .map(|((state, reference), t)| {
            (
                reference.position - state.fixed_rows::<3>(idx::X).into_owned(),
                *t,
            )
        })
}

impl Default for RmseAccumulator {
    fn default() -> Self {
        Self::new()
    }
}

impl RmseAccumulator {
    /// No samples yet.
    #[must_use]
    pub fn new() -> Self {
        Self {
            sum: Vector3::zeros(),
            n_samples: 0,
            sum_after: Vector3::zeros(),
            n_samples_after: 0,
        }
    }

    /// Add the error of one sample taken at `t`.
    #[inline]
    pub fn add(&mut self, error: &Vector3<f64>, t: f64) {
        let squared = error.component_mul(error);
        self.sum += squared;
        self.n_samples += 1;
        if t >= TRANSIENT_END {
            self.sum_after += squared;
            self.n_samples_after += 1;
        }
    }

    /// RMSE per axis over all samples (m); NaN if there are none.
    #[must_use]
    pub fn rmse(&self) -> Vector3<f64> {
        (self.sum / self.n_samples as f64).map(f64::sqrt)
    }

    /// RMSE per axis over the samples with `t >= TRANSIENT_END` (m); NaN if none.
    #[must_use]
    pub fn rmse_after_transient(&self) -> Vector3<f64> {
        (self.sum_after / self.n_samples_after as f64).map(f64::sqrt)
    }
}

impl Recorder for RmseAccumulator {
    #[inline]
    fn record(&mut self, sample: &Sample<'_>) {
        let error = sample.reference.position - sample.state.fixed_rows::<3>(idx::X).into_owned();
        self.add(&error, sample.t);
    }
}

impl Metrics {
    /// Whether the flight completed without diverging.
    #[must_use]
    pub fn completed(&self) -> bool {
        self.diverged.is_none()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_state_flags() {
        let mut s = StateVector::zeros();
        assert_eq!(check_state(&s, 10.0), None);
        s[idx::Y] = 11.0;
        assert_eq!(
            check_state(&s, 10.0),
            Some(DivergenceKind::OutOfBounds { bound: 10.0 })
        );
        s[idx::DPSI] = f64::NAN;
        assert_eq!(check_state(&s, 10.0), Some(DivergenceKind::NonFinite));
    }
}
