//! Inverse dynamics: motion → actuator forces.

use super::{friction_forces, newton_euler, DynamicsError, FrictionMode};
use crate::data::Data;
use crate::kinematics::inverse_position;
use crate::model::Model;
use crate::pose::{Pose, TaskVector};

/// The actuator forces `F = J⁻ᵀ(M·ẍ + h − W) + f(q̇)` [N] (positive extending)
/// that make the platform move with `twist = [v; ω]` and `accel = [a; α]` at
/// `pose` under the external wrench `wrench` [N, N·m], all in {B}.
///
/// Runs the full inverse kinematics, writes `data.generalized_force`,
/// `data.friction_forces_n` and `data.leg_forces_n`, and returns the forces;
/// fails where a leg cannot reach `pose`, at a parallel singularity (`Jᵀ`
/// cannot be inverted) and where the forces overflow.
pub fn inverse<'d>(
    model: &Model,
    data: &'d mut Data,
    pose: &Pose,
    twist: &TaskVector,
    accel: &TaskVector,
    wrench: &TaskVector,
    friction: FrictionMode,
) -> Result<&'d TaskVector, DynamicsError> {
    inverse_position(model, data, pose)?;
    let q = *newton_euler::generalized_force(model, data, twist, accel);
    friction_forces(model, data, friction);

    // Jᵀ (F − f) = Q − W
    let rhs = q - wrench;
    let net = data
        .jacobian
        .transpose()
        .lu()
        .solve(&rhs)
        .ok_or(DynamicsError::SingularJacobian)?;
    data.leg_forces_n = net + data.friction_forces_n;
    if !data.leg_forces_n.iter().all(|x| x.is_finite()) {
        return Err(DynamicsError::Overflow);
    }
    Ok(&data.leg_forces_n)
}

/// The actuator forces [N] that hold the platform at rest at `pose`: gravity
/// alone, no friction (statics). Writes what [`inverse`] writes.
pub fn static_forces<'d>(
    model: &Model,
    data: &'d mut Data,
    pose: &Pose,
) -> Result<&'d TaskVector, DynamicsError> {
    let zero = TaskVector::zeros();
    inverse(
        model,
        data,
        pose,
        &zero,
        &zero,
        &zero,
        FrictionMode::Excluded,
    )
}
