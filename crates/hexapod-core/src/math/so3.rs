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

    #[test]
    fn euler_rates_report_the_pitch_singularity() {
        let rpy = Vector3::new(0.1, std::f64::consts::FRAC_PI_2, 0.0);
        let err = euler_rates_from_angular_velocity(&rpy, &Vector3::x()).unwrap_err();
        assert!(err.to_string().contains("pitch"));
        assert!(euler_rate_matrix(&rpy).determinant().abs() < 1e-12);
    }
}
