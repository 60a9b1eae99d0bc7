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
