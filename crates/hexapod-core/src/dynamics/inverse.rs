//! Inverse dynamics: motion → actuator forces.

use super::{friction_forces, newton_euler, FrictionMode};
use crate::data::Data;
use crate::kinematics::inverse_position;
use crate::model::Model;
use crate::pose::{Pose, TaskVector};

/// The actuator forces `F = J⁻ᵀ(M·ẍ + h − W) + f(q̇)` [N] (positive extending)
/// that make the platform move with `twist = [v; ω]` and `accel = [a; α]` at
/// `pose` under the external wrench `wrench` [N, N·m], all in {B}.
///
/// Runs the full inverse kinematics, writes `data.generalized_force`,
/// `data.friction_forces_n` and `data.leg_forces_n`, and returns the forces.
/// At a singular pose, where `Jᵀ` cannot be inverted, the forces are NaN.
pub fn inverse<'d>(
    model: &Model,
    data: &'d mut Data,
    pose: &Pose,
    twist: &TaskVector,
    accel: &TaskVector,
    wrench: &TaskVector,
    friction: FrictionMode,
) -> &'d TaskVector {
    inverse_position(model, data, pose);
    let q = *newton_euler::generalized_force(model, data, twist, accel);
    friction_forces(model, data, friction);

    // Jᵀ (F − f) = Q − W
    let rhs = q - wrench;
    data.leg_forces_n = match data.jacobian.transpose().lu().solve(&rhs) {
        Some(net) => net + data.friction_forces_n,
        None => TaskVector::repeat(f64::NAN),
    };
    &data.leg_forces_n
}
