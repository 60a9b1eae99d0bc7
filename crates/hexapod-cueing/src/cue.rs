//! The cue: the platform's motion a law asks for at one instant, and the
//! pilot-eye-point transform between the head and the {P} origin. Every
//! law gives cues, the safety layer edits them and the judging reads them.

use hexapod_core::math::so3::{euler_rate_matrix, euler_rate_matrix_derivative};
use nalgebra::{Rotation3, Vector3, Vector6};

/// The platform's motion the washout asks for at one instant: the {P}
/// origin's displacement from home and the attitude, with their rates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Cue {
    /// Displacement from home in {B} [m].
    pub position_m: Vector3<f64>,
    /// Its velocity [m/s].
    pub velocity_m_s: Vector3<f64>,
    /// Its acceleration [m/s²].
    pub acceleration_m_s2: Vector3<f64>,
    /// Roll, pitch, yaw [rad] (Z-Y-X), relative to home.
    pub rpy_rad: Vector3<f64>,
    /// Their rates [rad/s].
    pub rpy_rate_rad_s: Vector3<f64>,
    /// Their accelerations [rad/s²] (the rate-limited tilt's taken as 0).
    pub rpy_accel_rad_s2: Vector3<f64>,
    /// The tilt coordination's roll and pitch rates [rad/s].
    pub tilt_rate_rad_s: [f64; 2],
}

impl Cue {
    /// The cue of a platform at `pose` from home (x, y, z, roll, pitch,
    /// yaw) moving at `velocity` with `accel` over the next step, its tilt
    /// rates its roll and pitch rates (the MPC's and the clairvoyant
    /// reference's plans are made of these).
    pub fn from_motion(pose: &Vector6<f64>, velocity: &Vector6<f64>, accel: &Vector6<f64>) -> Self {
        Self {
            position_m: pose.fixed_rows::<3>(0).into(),
            velocity_m_s: velocity.fixed_rows::<3>(0).into(),
            acceleration_m_s2: accel.fixed_rows::<3>(0).into(),
            rpy_rad: pose.fixed_rows::<3>(3).into(),
            rpy_rate_rad_s: velocity.fixed_rows::<3>(3).into(),
            rpy_accel_rad_s2: accel.fixed_rows::<3>(3).into(),
            tilt_rate_rad_s: [velocity[3], velocity[4]],
        }
    }
}

/// The head's position relative to the {P} origin rotated into {B}, and
/// its velocity and acceleration relative to the origin's, for `cue`'s
/// attitude and rates (`ω = E·θ̇`, `α = E·θ̈ + Ė·θ̇`).
pub fn head_offset(cue: &Cue, head_m: &Vector3<f64>) -> [Vector3<f64>; 3] {
    let (roll, pitch, yaw) = (cue.rpy_rad.x, cue.rpy_rad.y, cue.rpy_rad.z);
    let r = Rotation3::from_euler_angles(roll, pitch, yaw) * head_m;
    let e = euler_rate_matrix(&cue.rpy_rad);
    let omega = e * cue.rpy_rate_rad_s;
    let alpha = e * cue.rpy_accel_rad_s2
        + euler_rate_matrix_derivative(&cue.rpy_rad, &cue.rpy_rate_rad_s) * cue.rpy_rate_rad_s;
    [
        r,
        omega.cross(&r),
        alpha.cross(&r) + omega.cross(&omega.cross(&r)),
    ]
}

/// The pilot-eye-point transform: `cue` made for the head at `head_m` (in
/// {P}) becomes the {P} origin's motion that moves the head so.
pub(crate) fn to_origin(cue: &mut Cue, head_m: &Vector3<f64>) {
    let [r, v, a] = head_offset(cue, head_m);
    cue.position_m -= r - head_m;
    cue.velocity_m_s -= v;
    cue.acceleration_m_s2 -= a;
}
