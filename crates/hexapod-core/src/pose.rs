//! The platform pose and the stacking of task-space vectors.
//!
//! Task-space velocities, accelerations and wrenches are `Vector6` stacked as
//! `[linear; angular]`, all in {B}: the twist is `[v; ω]` with `v` the velocity
//! of the {P} origin [m/s] and `ω` the angular velocity of {P} [rad/s]; its
//! derivative is `[a; α]` [m/s², rad/s²]; a wrench is `[force; moment about the
//! {P} origin]` [N, N·m]. See `docs/conventions.md`.

use nalgebra::{Matrix3, UnitQuaternion, Vector3, Vector6};

use crate::math::so3;

/// Task-space vector `[linear; angular]` in {B} (twist, its derivative, or a wrench).
pub type TaskVector = Vector6<f64>;

/// Pose of the platform frame {P} in the base frame {B}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Position of the {P} origin in {B} [m].
    pub position_m: Vector3<f64>,
    /// Rotation of {P} in {B}: maps {P} coordinates to {B} coordinates.
    pub rotation: UnitQuaternion<f64>,
}

impl Pose {
    /// A pose from a position [m] and Z-Y-X Euler angles `[roll, pitch, yaw]` [rad].
    pub fn from_rpy(position_m: Vector3<f64>, rpy_rad: Vector3<f64>) -> Self {
        Self {
            position_m,
            rotation: so3::rotation_from_rpy(&rpy_rad),
        }
    }

    /// Z-Y-X Euler angles `[roll, pitch, yaw]` [rad] of the rotation.
    pub fn rpy_rad(&self) -> Vector3<f64> {
        so3::rpy_from_rotation(&self.rotation)
    }

    /// The rotation matrix `r_bp`.
    pub fn rotation_matrix(&self) -> Matrix3<f64> {
        self.rotation.to_rotation_matrix().into_inner()
    }

    /// This pose moved by the small displacement `delta = [δp; δθ]` in {B}:
    /// `p + δp`, `exp(δθ) · R` (the rotation applied on the {B} side).
    pub fn perturbed(&self, delta: &TaskVector) -> Self {
        Self {
            position_m: self.position_m + delta.fixed_rows::<3>(0),
            rotation: so3::exp(&delta.fixed_rows::<3>(3).into_owned()) * self.rotation,
        }
    }

    /// The pose coordinates `[x, y, z, roll, pitch, yaw]` [m, rad] (Z-Y-X Euler angles).
    pub fn coordinates(&self) -> TaskVector {
        let r = self.rpy_rad();
        let p = self.position_m;
        TaskVector::new(p.x, p.y, p.z, r.x, r.y, r.z)
    }

    /// The pose of coordinates `x = [x, y, z, roll, pitch, yaw]` [m, rad].
    pub fn from_coordinates(x: &TaskVector) -> Self {
        Self::from_rpy(
            Vector3::new(x[0], x[1], x[2]),
            Vector3::new(x[3], x[4], x[5]),
        )
    }

    /// The displacement `[p_o − p; log(R_o·Rᵀ)]` in {B} [m, rad] that takes this
    /// pose to `other` (the rotation applied on the {B} side, as in
    /// [`Pose::perturbed`]: `self.perturbed(&self.displacement_to(other)) = other`).
    pub fn displacement_to(&self, other: &Pose) -> TaskVector {
        let dp = other.position_m - self.position_m;
        let dr = (other.rotation * self.rotation.inverse()).scaled_axis();
        TaskVector::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
    }

    /// Distance to another pose: position [m] and rotation angle [rad].
    pub fn distance(&self, other: &Pose) -> (f64, f64) {
        (
            (self.position_m - other.position_m).norm(),
            self.rotation.angle_to(&other.rotation),
        )
    }
}

/// Split a task vector into its linear and angular parts.
#[inline]
pub fn split(x: &TaskVector) -> (Vector3<f64>, Vector3<f64>) {
    (
        x.fixed_rows::<3>(0).into_owned(),
        x.fixed_rows::<3>(3).into_owned(),
    )
}

/// Stack linear and angular parts into a task vector.
#[inline]
pub fn stack(linear: &Vector3<f64>, angular: &Vector3<f64>) -> TaskVector {
    Vector6::new(
        linear.x, linear.y, linear.z, angular.x, angular.y, angular.z,
    )
}

/// The pose, the twist `[v; ω]` and its rate `[a; α]` in {B} of pose
/// coordinates `x = [p; rpy]` moving at `xd` with `xdd` [m, rad, and per
/// second, per second²]: `ω = E(rpy)·rpy'`, `α = E·rpy'' + Ė·rpy'`
/// (`math::so3`).
pub fn motion_from_coordinates(
    x: &TaskVector,
    xd: &TaskVector,
    xdd: &TaskVector,
) -> (Pose, TaskVector, TaskVector) {
    let (p, rpy) = split(x);
    let (v, rpy_rate) = split(xd);
    let (a, rpy_acc) = split(xdd);
    let e = so3::euler_rate_matrix(&rpy);
    let omega = e * rpy_rate;
    let alpha = e * rpy_acc + so3::euler_rate_matrix_derivative(&rpy, &rpy_rate) * rpy_rate;
    (Pose::from_rpy(p, rpy), stack(&v, &omega), stack(&a, &alpha))
}
