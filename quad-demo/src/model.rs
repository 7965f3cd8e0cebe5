//! The 12-state nonlinear quadrotor plant of the paper (eqs 1-6, Table 1) and its RK4 step.
//!
//! Every reading of a garbled or ambiguous equation is written next to the code that
//! implements it, citing the equation. In short:
//! - eq 1: the rotation matrix is the ZYX product `Rz(psi) Ry(theta) Rx(phi)`, not the
//!   printed sum; the printed entry (2, 2) is also garbled and the standard one is used.
//! - eq 2: the standard Euler-rate to body-rate relation (`p = phi' - s(theta) psi'`, ...).
//! - eq 4: the left-hand sides are the Euler-angle accelerations, with body rates from
//!   eq 2 in the gyroscopic and drag terms (the paper's near-hover model, kept as is).
//!   The drag brackets are the expansions of `p^2`, `q^2` and `r^2`.
//! - eq 6: rotor mixing, inverted exactly and clamped to the rotor speed range.

use nalgebra::{Matrix3, SVector, Vector3, Vector4};
use serde::Deserialize;

/// Plant state, ordered `[x, y, z, phi, theta, psi, x', y', z', phi', theta', psi']`.
///
/// Positions in m (earth frame, z up), Euler angles in rad, then their time derivatives.
pub type StateVector = SVector<f64, 12>;

/// Indices into a [`StateVector`].
pub mod idx {
    /// x position (m).
    pub const X: usize = 0;
    /// y position (m).
    pub const Y: usize = 1;
    /// z position, up (m).
    pub const Z: usize = 2;
    /// Roll angle phi (rad).
    pub const PHI: usize = 3;
    /// Pitch angle theta (rad).
    pub const THETA: usize = 4;
    /// Yaw angle psi (rad).
    pub const PSI: usize = 5;
    /// x velocity (m/s).
    pub const DX: usize = 6;
    /// y velocity (m/s).
    pub const DY: usize = 7;
    /// z velocity (m/s).
    pub const DZ: usize = 8;
    /// Roll rate phi' (rad/s).
    pub const DPHI: usize = 9;
    /// Pitch rate theta' (rad/s).
    pub const DTHETA: usize = 10;
    /// Yaw rate psi' (rad/s).
    pub const DPSI: usize = 11;
}

/// How the aerodynamic drag torque of eq 4 is signed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RotationalDrag {
    /// As printed in eq 4: `-tau_x p^2` (and `q^2`, `r^2`). It opposes positive rates only
    /// and pushes negative ones; with Table 1's small `tau` the effect is tiny.
    #[default]
    Printed,
    /// The physical reading `-tau_x p |p|`, always opposing the rotation.
    Signed,
}

/// Physical parameters of the plant (Table 1, with its symbols restored as in the paper's
/// README), plus modelling options. Deserializable; missing fields take Table 1 values.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// Moment of inertia about body x (kg m^2).
    pub ix: f64,
    /// Moment of inertia about body y (kg m^2).
    pub iy: f64,
    /// Moment of inertia about body z (kg m^2).
    pub iz: f64,
    /// Rotor inertia `J_r` (kg m^2).
    pub jr: f64,
    /// Translational friction coefficient `k_x` (N s/m), eq 3.
    pub kx: f64,
    /// Translational friction coefficient `k_y` (N s/m), eq 3.
    pub ky: f64,
    /// Translational friction coefficient `k_z` (N s/m), eq 3.
    pub kz: f64,
    /// Rotational drag coefficient `tau_x`, eq 4.
    pub tau_x: f64,
    /// Rotational drag coefficient `tau_y`, eq 4.
    pub tau_y: f64,
    /// Rotational drag coefficient `tau_z`, eq 4.
    pub tau_z: f64,
    /// Thrust coefficient (the paper's vartheta), eq 6: thrust = `thrust_coeff * v^2`.
    pub thrust_coeff: f64,
    /// Rotor drag (yaw moment) coefficient (the paper's varsigma), eq 6.
    pub drag_coeff: f64,
    /// Total mass (kg).
    pub mass: f64,
    /// Gravitational acceleration (m/s^2).
    pub g: f64,
    /// Half span `l`: arm from the centre to a rotor (m).
    pub arm: f64,
    /// Maximum rotor speed (rad/s). `None` means unlimited, as the paper prints no limit;
    /// squared speeds are still clamped at zero. See [`Params::max_speed_for_thrust_ratio`].
    pub max_rotor_speed: Option<f64>,
    /// Sign convention of the eq 4 drag torques.
    pub rotational_drag: RotationalDrag,
    /// Whether the yaw equation keeps the printed gyroscopic term `J_r Omega_r p` (eq 4,
    /// third line). Rotor gyroscopic torque `J_r Omega_r (omega x e_z)` has no z
    /// component, so the printed term is probably a copy of the pitch line; it is kept by
    /// default to reproduce the paper. At zero roll/pitch rate it vanishes either way.
    pub yaw_gyroscopic: bool,
}

/// Control inputs `(u1, u2, u3, u4)` of eqs 3-6.
///
/// `u1` is the total thrust (N); `u2`, `u3` are differential thrusts (N) that eq 4
/// multiplies by the arm `l` to give roll and pitch torques; `u4` is the yaw torque (N m).
pub type Inputs = Vector4<f64>;

/// Rotor speeds `(v1, v2, v3, v4)` (rad/s, non-negative; spin directions are in eq 6's signs).
pub type RotorSpeeds = Vector4<f64>;

/// The plant: parameters plus the derivative function and integrator.
#[derive(Debug, Clone, PartialEq)]
pub struct Quadrotor {
    /// Physical parameters used for the simulation.
    pub params: Params,
}

/// What one [`Quadrotor::step`] actually applied after rotor saturation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Applied {
    /// The inputs realised by the clamped rotor speeds (eq 6 applied forward).
    pub inputs: Inputs,
    /// Rotor speeds held over the step.
    pub rotor_speeds: RotorSpeeds,
}

impl Default for Params {
    /// Table 1 values.
    fn default() -> Self {
        Self {
            ix: 0.0075,
            iy: 0.0075,
            iz: 0.013,
            jr: 6e-5,
            kx: 5.567e-4,
            ky: 5.567e-4,
            kz: 6.354e-4,
            tau_x: 5.567e-4,
            tau_y: 5.567e-4,
            tau_z: 6.354e-4,
            thrust_coeff: 3.13e-5,
            drag_coeff: 7.5e-7,
            mass: 0.65,
            g: 9.806,
            arm: 0.23,
            max_rotor_speed: None,
            rotational_drag: RotationalDrag::Printed,
            yaw_gyroscopic: true,
        }
    }
}

impl Params {
    /// Weight `m g` (N): the hover thrust.
    #[must_use]
    #[inline]
    pub fn weight(&self) -> f64 {
        self.mass * self.g
    }

    /// Rotor speed (rad/s) at which the four rotors together lift `ratio` times the weight:
    /// `4 thrust_coeff v^2 = ratio m g`. With Table 1 and `ratio = 2`, about 319 rad/s.
    #[must_use]
    pub fn max_speed_for_thrust_ratio(&self, ratio: f64) -> f64 {
        (ratio * self.weight() / (4.0 * self.thrust_coeff)).sqrt()
    }

    /// These parameters with the rotor speed limited to a thrust-to-weight ratio of 2.
    #[must_use]
    pub fn with_thrust_ratio_two(mut self) -> Self {
        self.max_rotor_speed = Some(self.max_speed_for_thrust_ratio(2.0));
        self
    }

    /// Hover rotor speed (rad/s): each rotor carries a quarter of the weight.
    #[must_use]
    pub fn hover_rotor_speed(&self) -> f64 {
        self.max_speed_for_thrust_ratio(1.0)
    }

    /// Rotor mixing eq 6: squared rotor speeds to inputs.
    ///
    /// `u1 = b (w1 + w2 + w3 + w4)`, `u2 = b (w4 - w2)`, `u3 = b (w3 - w1)`,
    /// `u4 = d (w1 - w2 + w3 - w4)` with `w_i = v_i^2`, `b` the thrust and `d` the drag
    /// coefficient.
    #[must_use]
    pub fn mix(&self, squared_speeds: &Vector4<f64>) -> Inputs {
        let b = self.thrust_coeff;
        let d = self.drag_coeff;
        let w = squared_speeds;
        Vector4::new(
            b * (w[0] + w[1] + w[2] + w[3]),
            b * (w[3] - w[1]),
            b * (w[2] - w[0]),
            d * (w[0] - w[1] + w[2] - w[3]),
        )
    }

    /// Exact inverse of eq 6, without clamping: inputs to squared rotor speeds (may be
    /// negative or above the limit). See [`Params::allocate`] for the clamped version.
    #[must_use]
    pub fn unmix(&self, inputs: &Inputs) -> Vector4<f64> {
        let sum = inputs[0] / self.thrust_coeff; // w1 + w2 + w3 + w4
        let roll = inputs[1] / self.thrust_coeff; // w4 - w2
        let pitch = inputs[2] / self.thrust_coeff; // w3 - w1
        let yaw = inputs[3] / self.drag_coeff; // (w1 + w3) - (w2 + w4)
        let odd = 0.5 * (sum + yaw); // w1 + w3
        let even = 0.5 * (sum - yaw); // w2 + w4
        Vector4::new(
            0.5 * (odd - pitch),
            0.5 * (even - roll),
            0.5 * (odd + pitch),
            0.5 * (even + roll),
        )
    }

    /// Control allocation: inputs to rotor speeds, each squared speed clamped to
    /// `[0, max_rotor_speed^2]` (upper bound only when a limit is set), and the inputs
    /// those speeds actually produce. Saturation is per rotor and does not try to preserve
    /// any priority (thrust versus torque), as a plain mixer would.
    #[must_use]
    pub fn allocate(&self, inputs: &Inputs) -> Applied {
        let upper = self.max_rotor_speed.map_or(f64::INFINITY, |v| v * v);
        // `max`/`min` map a NaN squared speed to a bound, so a NaN command cannot reach
        // the plant through the rotors; divergence is detected on the state instead.
        let squared = self.unmix(inputs).map(|w| w.max(0.0).min(upper));
        Applied {
            inputs: self.mix(&squared),
            rotor_speeds: squared.map(f64::sqrt),
        }
    }
}

/// Rotation matrix from body to earth frame, eq 1.
///
/// Eq 1 prints `R = Rx(phi) + Ry(theta) + Rz(psi)`; the matrix printed under it is the
/// ZYX product `Rz(psi) Ry(theta) Rx(phi)`, which is used here. The printed entry (2, 2),
/// `s(phi)s(theta)c(psi) + c(phi)s(psi)`, is garbled too: the product gives
/// `s(phi)s(theta)s(psi) + c(phi)c(psi)`.
#[must_use]
pub fn rotation(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    Matrix3::new(
        ct * cp,
        sf * st * cp - cf * sp,
        cf * st * cp + sf * sp,
        ct * sp,
        sf * st * sp + cf * cp,
        cf * st * sp - sf * cp,
        -st,
        sf * ct,
        cf * ct,
    )
}

/// Body rates `(p, q, r)` from Euler angles and Euler rates, eq 2.
///
/// Eq 2 is garbled (it multiplies the angles rather than their rates and flips a sign);
/// the standard ZYX relation is used: `p = phi' - s(theta) psi'`,
/// `q = c(phi) theta' + s(phi) c(theta) psi'`, `r = -s(phi) theta' + c(phi) c(theta) psi'`.
#[must_use]
pub fn body_rates(phi: f64, theta: f64, euler_rates: &Vector3<f64>) -> Vector3<f64> {
    body_rates_of(&Angles::new(phi, theta, 0.0), euler_rates)
}

/// Sines and cosines of the Euler angles, computed once per derivative evaluation and
/// shared by eq 1 and eq 2 (each `sin_cos` is a libm call; the state derivative is
/// evaluated four times per RK4 step).
#[derive(Debug, Clone, Copy)]
struct Angles {
    sf: f64,
    cf: f64,
    st: f64,
    ct: f64,
    sp: f64,
    cp: f64,
}

impl Angles {
    #[inline]
    fn new(phi: f64, theta: f64, psi: f64) -> Self {
        let (sf, cf) = phi.sin_cos();
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = psi.sin_cos();
        Self {
            sf,
            cf,
            st,
            ct,
            sp,
            cp,
        }
    }
}

/// The third column of [`rotation`] (the body z axis in the earth frame), with the same
/// expressions, so the result is bit-identical to `rotation(..).column(2)`.
#[inline]
fn thrust_axis(a: &Angles) -> Vector3<f64> {
    Vector3::new(
        a.cf * a.st * a.cp + a.sf * a.sp,
        a.cf * a.st * a.sp - a.sf * a.cp,
        a.cf * a.ct,
    )
}

/// [`body_rates`] from precomputed sines and cosines (psi unused).
#[inline]
fn body_rates_of(a: &Angles, euler_rates: &Vector3<f64>) -> Vector3<f64> {
    let (sf, cf, st, ct) = (a.sf, a.cf, a.st, a.ct);
    let (dphi, dtheta, dpsi) = (euler_rates[0], euler_rates[1], euler_rates[2]);
    Vector3::new(
        dphi - st * dpsi,
        cf * dtheta + sf * ct * dpsi,
        -sf * dtheta + cf * ct * dpsi,
    )
}

impl Quadrotor {
    /// A plant with the given parameters.
    #[must_use]
    pub fn new(params: Params) -> Self {
        Self { params }
    }

    /// State derivative for inputs `u`, rotor speeds `rotor_speeds` (for the gyroscopic
    /// term) and an external earth-frame force `wind` (N) added to eq 3.
    ///
    /// NaN in the state or inputs gives NaN out.
    #[must_use]
    pub fn derivative(
        &self,
        state: &StateVector,
        u: &Inputs,
        rotor_speeds: &RotorSpeeds,
        wind: &Vector3<f64>,
    ) -> StateVector {
        let p = &self.params;
        let (phi, theta, psi) = (state[idx::PHI], state[idx::THETA], state[idx::PSI]);
        let velocity = state.fixed_rows::<3>(idx::DX).into_owned();
        let euler_rates = state.fixed_rows::<3>(idx::DPHI).into_owned();

        // Eq 3 (and eq 5): the thrust acts along the body z axis, the third column of eq 1,
        // whose x and y entries are eq 5's u_x and u_y. Friction is linear in velocity,
        // `-k ẋ / m`; eq 3 writes the z friction inside the bracket as `-(k_z/u1) ż`,
        // which multiplied out is the same `-k_z ż / m` and does not need `u1 != 0`.
        let angles = Angles::new(phi, theta, psi);
        let thrust_axis = thrust_axis(&angles);
        let acceleration = thrust_axis * (u[0] / p.mass)
            - Vector3::new(p.kx * velocity[0], p.ky * velocity[1], p.kz * velocity[2]) / p.mass
            - Vector3::new(0.0, 0.0, p.g)
            + wind / p.mass;

        // Eq 4, with body rates from eq 2 in the coupling terms. Omega_r = v1 - v2 + v3 - v4
        // (text under eq 5).
        let rates = body_rates_of(&angles, &euler_rates);
        let (bp, bq, br) = (rates[0], rates[1], rates[2]);
        let omega_r = rotor_speeds[0] - rotor_speeds[1] + rotor_speeds[2] - rotor_speeds[3];
        // The drag brackets of eq 4 expand p^2, q^2 and r^2 from eq 2: the pitch and yaw
        // lines match q^2 and r^2 term by term (with `phi' psi'` printed for
        // `theta' psi'`); the roll line `phi'^2 - 2 phi' psi' s(theta)` lost the final
        // `psi'^2 s(theta)^2` of p^2.
        let drag = |w: f64| match p.rotational_drag {
            RotationalDrag::Printed => w * w,
            RotationalDrag::Signed => w * w.abs(),
        };
        let yaw_gyro = if p.yaw_gyroscopic {
            p.jr * omega_r * bp
        } else {
            0.0
        };
        let ddphi = ((p.iy - p.iz) * bq * br - p.jr * omega_r * bq + p.arm * u[1]
            - p.tau_x * drag(bp))
            / p.ix;
        let ddtheta = ((p.iz - p.ix) * bp * br + p.jr * omega_r * bp + p.arm * u[2]
            - p.tau_y * drag(bq))
            / p.iy;
        // Eq 4's yaw line: no arm factor, u4 is already a torque (eq 6's drag row).
        let ddpsi = ((p.ix - p.iy) * bp * bq + yaw_gyro + u[3] - p.tau_z * drag(br)) / p.iz;

        let mut derivative = StateVector::zeros();
        derivative.fixed_rows_mut::<3>(idx::X).copy_from(&velocity);
        derivative
            .fixed_rows_mut::<3>(idx::PHI)
            .copy_from(&euler_rates);
        derivative
            .fixed_rows_mut::<3>(idx::DX)
            .copy_from(&acceleration);
        derivative[idx::DPHI] = ddphi;
        derivative[idx::DTHETA] = ddtheta;
        derivative[idx::DPSI] = ddpsi;
        derivative
    }

    /// Advance `state` by `dt` with the commanded inputs held constant (zero-order hold),
    /// using `substeps` classical RK4 steps of `dt / substeps` (at least one).
    ///
    /// The command goes through [`Params::allocate`] once: rotor speeds are held over the
    /// whole step, so `Omega_r` is constant within it. Returns what was actually applied.
    pub fn step(
        &self,
        state: &mut StateVector,
        command: &Inputs,
        wind: &Vector3<f64>,
        dt: f64,
        substeps: usize,
    ) -> Applied {
        let applied = self.params.allocate(command);
        let n = substeps.max(1);
        let h = dt / n as f64;
        let f = |x: &StateVector| self.derivative(x, &applied.inputs, &applied.rotor_speeds, wind);
        for _ in 0..n {
            let k1 = f(state);
            let k2 = f(&(*state + k1 * (h / 2.0)));
            let k3 = f(&(*state + k2 * (h / 2.0)));
            let k4 = f(&(*state + k3 * h));
            *state += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
        applied
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    #[test]
    fn rotation_matches_zyx_product() {
        let (phi, theta, psi) = (0.3, -0.4, 1.1);
        let expected = Rotation3::from_euler_angles(phi, theta, psi).into_inner();
        assert!((rotation(phi, theta, psi) - expected).abs().max() < 1e-12);
    }

    #[test]
    fn body_rates_match_angular_velocity_of_rotation() {
        // omega_body = R^T dR/dt, checked by finite differences.
        let angles = Vector3::new(0.2, -0.3, 0.7);
        let rates = Vector3::new(0.5, -0.8, 1.3);
        let h = 1e-6;
        let r0 = rotation(angles[0], angles[1], angles[2]);
        let a1 = angles + rates * h;
        let r1 = rotation(a1[0], a1[1], a1[2]);
        let skew = r0.transpose() * (r1 - r0) / h;
        let omega = Vector3::new(skew[(2, 1)], skew[(0, 2)], skew[(1, 0)]);
        let got = body_rates(angles[0], angles[1], &rates);
        assert!((omega - got).abs().max() < 1e-5, "{omega} vs {got}");
    }

    #[test]
    fn shared_sines_give_the_same_axis_bit_for_bit() {
        for (phi, theta, psi) in [(0.3, -0.4, 1.1), (-1.2, 0.7, -2.9), (1e-9, 0.0, 3.0)] {
            let axis = thrust_axis(&Angles::new(phi, theta, psi));
            assert_eq!(axis, rotation(phi, theta, psi).column(2).into_owned());
        }
    }

    #[test]
    fn thrust_ratio_two_speed() {
        let p = Params::default();
        let v = p.max_speed_for_thrust_ratio(2.0);
        assert!((4.0 * p.thrust_coeff * v * v - 2.0 * p.weight()).abs() < 1e-9);
        assert!((v - 319.1).abs() < 0.5, "{v}");
    }

    #[test]
    fn allocation_clamps_and_reports_applied() {
        let p = Params::default().with_thrust_ratio_two();
        let applied = p.allocate(&Inputs::new(10.0 * p.weight(), 0.0, 0.0, 0.0));
        assert!((applied.inputs[0] - 2.0 * p.weight()).abs() < 1e-9);
        let applied = p.allocate(&Inputs::new(-1.0, 0.0, 0.0, 0.0));
        assert_eq!(applied.inputs, Inputs::zeros());
        assert_eq!(applied.rotor_speeds, RotorSpeeds::zeros());
    }
}
