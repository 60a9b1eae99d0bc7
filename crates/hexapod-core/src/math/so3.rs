//! Rotations: the skew matrix, Z-Y-X Euler angles and the map between
//! Euler-angle rates and angular velocity (see `docs/conventions.md`).
//!
//! Euler angles are `[roll, pitch, yaw]` in radians with
//! `R = Rz(yaw) · Ry(pitch) · Rx(roll)`, the convention of Wu & Gu, eq. (1).
//! Angular velocities are those of {P} in {B}, expressed in {B}.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

/// Below this |cos(pitch)| the Euler-rate map is reported singular (pitch
/// within about 0.06° of ±90°).
pub const EULER_SINGULARITY_COS: f64 = 1e-6;

/// The skew-symmetric matrix of `v`: `skew(v) · w = v × w`.
#[inline]
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Rotation `R = Rz(yaw) · Ry(pitch) · Rx(roll)` from `rpy = [roll, pitch, yaw]` [rad].
pub fn rotation_from_rpy(rpy: &Vector3<f64>) -> UnitQuaternion<f64> {
    // nalgebra applies roll first, then pitch, then yaw about the fixed axes,
    // which is exactly Rz·Ry·Rx; a test checks this against the explicit product.
    UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z)
}

/// `[roll, pitch, yaw]` [rad] of a rotation, pitch in [-π/2, π/2].
pub fn rpy_from_rotation(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (roll, pitch, yaw) = q.euler_angles();
    Vector3::new(roll, pitch, yaw)
}

/// The rotation about the unit axis of `theta` by `|theta|` [rad] (exponential map).
#[inline]
pub fn exp(theta: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_scaled_axis(*theta)
}

/// The matrix `E(rpy)` with `ω = E · [roll', pitch', yaw']ᵀ` (ω of {P} in {B}, in {B}).
///
/// Derived from `R = Rz(ψ)Ry(θ)Rx(φ)`: `ω = ẑ ψ̇ + Rz(ψ) ŷ θ̇ + Rz(ψ)Ry(θ) x̂ φ̇`.
/// Its determinant is `cos(pitch)`: it is singular at pitch = ±90°.
pub fn euler_rate_matrix(rpy: &Vector3<f64>) -> Matrix3<f64> {
    let (sp, cp) = rpy.y.sin_cos();
    let (sy, cy) = rpy.z.sin_cos();
    Matrix3::new(cp * cy, -sy, 0.0, cp * sy, cy, 0.0, -sp, 0.0, 1.0)
}

/// The time derivative `Ė` of [`euler_rate_matrix`] along the Euler rates
/// `rpy_rate` [rad/s], so that `α = E · η̈ + Ė · η̇`.
pub fn euler_rate_matrix_derivative(rpy: &Vector3<f64>, rpy_rate: &Vector3<f64>) -> Matrix3<f64> {
    let (sp, cp) = rpy.y.sin_cos();
    let (sy, cy) = rpy.z.sin_cos();
    let (dp, dy) = (rpy_rate.y, rpy_rate.z);
    Matrix3::new(
        -sp * cy * dp - cp * sy * dy,
        -cy * dy,
        0.0,
        -sp * sy * dp + cp * cy * dy,
        -sy * dy,
        0.0,
        -cp * dp,
        0.0,
        0.0,
    )
}

/// The inverse of the left Jacobian of SO(3) at `theta` [rad]: for a
/// rotation `E = exp([θ]×)` moving with `Ė Eᵀ = [w]×`, `θ̇ = J_l⁻¹(θ)·w`.
///
/// ```text
/// J_l⁻¹(θ) = E − ½[θ]× + (1/|θ|² − (1 + cos|θ|)/(2|θ| sin|θ|))·[θ]×²
/// ```
///
/// (the last factor by its series `1/12 + |θ|²/720` below 1e-4 rad).
pub fn left_jacobian_inverse(theta: &Vector3<f64>) -> Matrix3<f64> {
    let angle = theta.norm();
    let k = skew(theta);
    let c = if angle < 1e-4 {
        1.0 / 12.0 + angle * angle / 720.0
    } else {
        1.0 / (angle * angle) - (1.0 + angle.cos()) / (2.0 * angle * angle.sin())
    };
    Matrix3::identity() - k * 0.5 + k * k * c
}

/// The Euler-angle rate map is singular at this attitude (pitch at ±90°).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("Euler-angle rates are undefined at pitch {pitch_rad} rad (|cos pitch| < {EULER_SINGULARITY_COS})")]
pub struct EulerSingularity {
    /// The pitch angle at which the map was asked for [rad].
    pub pitch_rad: f64,
}

/// Euler-angle rates `[roll', pitch', yaw']` [rad/s] from the angular velocity
/// `omega_bp_b` [rad/s], or the singularity when pitch is at ±90°.
pub fn euler_rates_from_angular_velocity(
    rpy: &Vector3<f64>,
    omega_bp_b: &Vector3<f64>,
) -> Result<Vector3<f64>, EulerSingularity> {
    let (sp, cp) = rpy.y.sin_cos();
    if cp.abs() < EULER_SINGULARITY_COS {
        return Err(EulerSingularity { pitch_rad: rpy.y });
    }
    let (sy, cy) = rpy.z.sin_cos();
    // closed-form inverse of E: rows solve for roll', pitch', yaw' in turn
    let roll_rate = (cy * omega_bp_b.x + sy * omega_bp_b.y) / cp;
    let pitch_rate = -sy * omega_bp_b.x + cy * omega_bp_b.y;
    let yaw_rate = omega_bp_b.z + sp * roll_rate;
    Ok(Vector3::new(roll_rate, pitch_rate, yaw_rate))
}

/// The explicit product `Rz(yaw) · Ry(pitch) · Rx(roll)`; the reference that
/// [`rotation_from_rpy`] is tested against.
pub fn rotation_matrix_zyx(rpy: &Vector3<f64>) -> Matrix3<f64> {
    let rx = Rotation3::from_axis_angle(&Vector3::x_axis(), rpy.x);
    let ry = Rotation3::from_axis_angle(&Vector3::y_axis(), rpy.y);
    let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), rpy.z);
    (rz * ry * rx).into_inner()
}

/// A convention of Euler angles `η = [η₁, η₂, η₃]` [rad] for laws written in
/// pose coordinates: hexapod's Z-Y-X (`R = Rz(η₃)·Ry(η₂)·Rx(η₁)`, roll, pitch,
/// yaw; Wu & Gu's eq. 1) or X-Y-Z (`R = Rx(η₁)·Ry(η₂)·Rz(η₃)`, the convention of
/// Iqbal & Bhatti's appendix). Both are singular where `cos η₂ = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Euler {
    /// `R = Rz(η₃)·Ry(η₂)·Rx(η₁)`.
    Zyx,
    /// `R = Rx(η₁)·Ry(η₂)·Rz(η₃)`.
    Xyz,
}

impl Euler {
    /// The rotation of angles `eta` [rad].
    pub fn rotation(self, eta: &Vector3<f64>) -> UnitQuaternion<f64> {
        match self {
            Euler::Zyx => rotation_from_rpy(eta),
            Euler::Xyz => {
                let rx = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), eta.x);
                let ry = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), eta.y);
                let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), eta.z);
                rx * ry * rz
            }
        }
    }

    /// The angles [rad] of a rotation, `η₂` in [−π/2, π/2].
    pub fn angles(self, q: &UnitQuaternion<f64>) -> Vector3<f64> {
        match self {
            Euler::Zyx => rpy_from_rotation(q),
            Euler::Xyz => {
                // R = [[cβcγ, −cβsγ, sβ], [·, ·, −sαcβ], [·, ·, cαcβ]]
                let r = q.to_rotation_matrix().into_inner();
                Vector3::new(
                    (-r[(1, 2)]).atan2(r[(2, 2)]),
                    r[(0, 2)].clamp(-1.0, 1.0).asin(),
                    (-r[(0, 1)]).atan2(r[(0, 0)]),
                )
            }
        }
    }

    /// The matrix `E(η)` with `ω = E·η̇` (ω of {P} in {B}, in {B}).
    pub fn rate_matrix(self, eta: &Vector3<f64>) -> Matrix3<f64> {
        match self {
            Euler::Zyx => euler_rate_matrix(eta),
            Euler::Xyz => {
                // ω = x̂ α̇ + Rx(α) ŷ β̇ + Rx(α)Ry(β) ẑ γ̇
                let (sa, ca) = eta.x.sin_cos();
                let (sb, cb) = eta.y.sin_cos();
                Matrix3::new(1.0, 0.0, sb, 0.0, ca, -sa * cb, 0.0, sa, ca * cb)
            }
        }
    }

    /// The time derivative `Ė` along the rates `rates` [rad/s].
    pub fn rate_matrix_derivative(self, eta: &Vector3<f64>, rates: &Vector3<f64>) -> Matrix3<f64> {
        match self {
            Euler::Zyx => euler_rate_matrix_derivative(eta, rates),
            Euler::Xyz => {
                let (sa, ca) = eta.x.sin_cos();
                let (sb, cb) = eta.y.sin_cos();
                let (da, db) = (rates.x, rates.y);
                Matrix3::new(
                    0.0,
                    0.0,
                    cb * db,
                    0.0,
                    -sa * da,
                    -ca * cb * da + sa * sb * db,
                    0.0,
                    ca * da,
                    -sa * cb * da - ca * sb * db,
                )
            }
        }
    }

    /// The rates `η̇` [rad/s] of the angular velocity `omega_bp_b` [rad/s], or
    /// the singularity where `cos η₂` vanishes.
    pub fn rates_from_angular_velocity(
        self,
        eta: &Vector3<f64>,
        omega_bp_b: &Vector3<f64>,
    ) -> Result<Vector3<f64>, EulerSingularity> {
        match self {
            Euler::Zyx => euler_rates_from_angular_velocity(eta, omega_bp_b),
            Euler::Xyz => {
                let (sa, ca) = eta.x.sin_cos();
                let (sb, cb) = eta.y.sin_cos();
                if cb.abs() < EULER_SINGULARITY_COS {
                    return Err(EulerSingularity { pitch_rad: eta.y });
                }
                let w = omega_bp_b;
                let gamma_rate = (-sa * w.y + ca * w.z) / cb;
                Ok(Vector3::new(
                    w.x - sb * gamma_rate,
                    ca * w.y + sa * w.z,
                    gamma_rate,
                ))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-off only: both sides are a handful of products of sines.
    const TOL: f64 = 1e-14;

    #[test]
    fn rotation_from_rpy_is_rz_ry_rx() {
        let rpy = Vector3::new(0.3, -0.7, 2.1);
        let q = rotation_from_rpy(&rpy);
        let diff = q.to_rotation_matrix().into_inner() - rotation_matrix_zyx(&rpy);
        assert!(diff.amax() < TOL, "{diff}");
        assert!((rpy_from_rotation(&q) - rpy).amax() < TOL);
    }

    #[test]
    fn euler_rate_matrix_matches_differentiated_rotation() {
        // ω from Ṙ Rᵀ by central differences along a straight line in rpy
        let rpy = Vector3::new(0.2, 0.4, -0.9);
        let rate = Vector3::new(0.7, -1.1, 0.5);
        let h = 1e-6;
        let rp = rotation_matrix_zyx(&(rpy + rate * h));
        let rm = rotation_matrix_zyx(&(rpy - rate * h));
        let r = rotation_matrix_zyx(&rpy);
        let w = (rp - rm) / (2.0 * h) * r.transpose();
        let omega_fd = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
        let omega = euler_rate_matrix(&rpy) * rate;
        // central difference error ~ h² · |R'''| ≈ 1e-12, round-off ~ eps/h ≈ 1e-10
        assert!((omega - omega_fd).amax() < 1e-9);
        let back = euler_rates_from_angular_velocity(&rpy, &omega).unwrap();
        assert!((back - rate).amax() < TOL);
    }

    #[test]
    fn euler_rate_matrix_derivative_matches_central_differences() {
        let rpy = Vector3::new(-0.3, 0.5, 1.2);
        let rate = Vector3::new(0.4, 0.9, -0.6);
        let h = 1e-6;
        let fd = (euler_rate_matrix(&(rpy + rate * h)) - euler_rate_matrix(&(rpy - rate * h)))
            / (2.0 * h);
        assert!((fd - euler_rate_matrix_derivative(&rpy, &rate)).amax() < 1e-9);
    }

    /// The X-Y-Z convention: its rotation is the product `Rx·Ry·Rz`, its
    /// angles invert it, and its rate matrix, derivative and inverse match
    /// differences as the Z-Y-X ones do (same tolerances).
    #[test]
    fn xyz_convention_is_consistent() {
        let eta = Vector3::new(0.3, -0.6, 1.1);
        let rate = Vector3::new(0.5, -0.8, 0.4);
        let rx = Rotation3::from_axis_angle(&Vector3::x_axis(), eta.x);
        let ry = Rotation3::from_axis_angle(&Vector3::y_axis(), eta.y);
        let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), eta.z);
        let q = Euler::Xyz.rotation(&eta);
        assert!((q.to_rotation_matrix().into_inner() - (rx * ry * rz).into_inner()).amax() < TOL);
        assert!((Euler::Xyz.angles(&q) - eta).amax() < TOL);
        let h = 1e-6;
        let mat = |e: &Vector3<f64>| Euler::Xyz.rotation(e).to_rotation_matrix().into_inner();
        let w =
            (mat(&(eta + rate * h)) - mat(&(eta - rate * h))) / (2.0 * h) * mat(&eta).transpose();
        let omega_fd = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
        let omega = Euler::Xyz.rate_matrix(&eta) * rate;
        assert!((omega - omega_fd).amax() < 1e-9);
        let back = Euler::Xyz
            .rates_from_angular_velocity(&eta, &omega)
            .unwrap();
        assert!((back - rate).amax() < TOL);
        let fd = (Euler::Xyz.rate_matrix(&(eta + rate * h))
            - Euler::Xyz.rate_matrix(&(eta - rate * h)))
            / (2.0 * h);
        assert!((fd - Euler::Xyz.rate_matrix_derivative(&eta, &rate)).amax() < 1e-9);
        let singular = Vector3::new(0.2, std::f64::consts::FRAC_PI_2, 0.1);
        assert!(Euler::Xyz
            .rates_from_angular_velocity(&singular, &Vector3::x())
            .is_err());
    }

    /// `d/dt log(E)` by central differences along `E(t) = exp(t[w]×)·exp([θ]×)`
    /// (so `Ė Eᵀ = [w]×`) against `J_l⁻¹(θ)·w`, at a large and a tiny angle.
    #[test]
    fn left_jacobian_inverse_gives_the_rate_of_the_logarithm() {
        let w = Vector3::new(0.3, -0.5, 0.7);
        for theta in [
            Vector3::new(0.4, -0.9, 1.3),
            Vector3::new(2e-5, -1e-5, 3e-5),
        ] {
            let h = 1e-6;
            let log_at = |t: f64| (exp(&(w * t)) * exp(&theta)).scaled_axis();
            let fd = (log_at(h) - log_at(-h)) / (2.0 * h);
            let analytic = left_jacobian_inverse(&theta) * w;
            assert!((fd - analytic).amax() < 1e-8, "{fd} vs {analytic}");
        }
    }

    #[test]
    fn euler_rates_report_the_pitch_singularity() {
        let rpy = Vector3::new(0.1, std::f64::consts::FRAC_PI_2, 0.0);
        let err = euler_rates_from_angular_velocity(&rpy, &Vector3::x()).unwrap_err();
        assert!(err.to_string().contains("pitch"));
        assert!(euler_rate_matrix(&rpy).determinant().abs() < 1e-12);
    }
}
