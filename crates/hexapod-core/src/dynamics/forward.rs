//! Forward dynamics: state and actuator forces → accelerations.

use nalgebra::{Matrix3, Matrix6};

use super::{friction_forces, newton_euler, DynamicsError, FrictionMode};
use crate::data::Data;
use crate::kinematics::inverse_position;
use crate::leg;
use crate::math::so3::skew;
use crate::model::Model;
use crate::pose::{Pose, TaskVector};

/// The task-space mass matrix `M(x)` at the pose of the last position
/// kinematics, written to `data.mass_matrix`.
///
/// The platform's spatial inertia about its origin, `[mE, −m[r_c]×; m[r_c]×, I_o]`,
/// plus each leg's effective inertia `Mᵢ` (3×3) through `Jₐᵢ = [E, −[rᵢ]×]`.
/// The lower-left block is the transpose of the upper-right one (`M` is
/// symmetric because every `Mᵢ` is).
pub fn mass_matrix<'d>(model: &Model, data: &'d mut Data) -> &'d Matrix6<f64> {
    debug_assert!(data.belongs_to(model));
    let body = model.platform();
    let r = &data.rotation_bp;
    let m = body.mass_kg;
    let mrc = skew(&(r * body.com_m)) * m;
    let i_o = r * body.inertia_origin_kg_m2() * r.transpose();

    // legs: Jₐᵢᵀ Mᵢ Jₐᵢ = [Mᵢ, −Mᵢ[rᵢ]×; [rᵢ]×Mᵢ, −[rᵢ]×Mᵢ[rᵢ]×], summed in 3×3 blocks
    let mut top_left = Matrix3::identity() * m;
    let mut top_right = -mrc;
    let mut bottom_right = i_o;
    for (i, spec) in model.legs().iter().enumerate() {
        let ld = &data.legs[i];
        let mi = leg::effective_inertia(&spec.kind, ld);
        let s = skew(&ld.arm_b_m);
        let mis = mi * s;
        top_left += mi;
        top_right -= mis;
        bottom_right -= s * mis;
    }
    let mm = &mut data.mass_matrix;
    mm.fixed_view_mut::<3, 3>(0, 0).copy_from(&top_left);
    mm.fixed_view_mut::<3, 3>(0, 3).copy_from(&top_right);
    mm.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&top_right.transpose());
    mm.fixed_view_mut::<3, 3>(3, 3).copy_from(&bottom_right);
    &data.mass_matrix
}

/// The task-space acceleration `ẍ = M⁻¹(Jᵀ(F − f(q̇)) + W − h)` [m/s², rad/s²]
/// at `pose` with `twist = [v; ω]`, actuator forces `forces_n` [N] and external
/// wrench `wrench` [N, N·m], all in {B}.
///
/// Writes `data.mass_matrix`, `data.bias`, `data.friction_forces_n` and
/// `data.acceleration`, and returns the acceleration; fails where a leg
/// cannot reach `pose`, or where `M` is not positive definite or the result
/// not finite (which only inputs beyond floating point give).
pub fn forward<'d>(
    model: &Model,
    data: &'d mut Data,
    pose: &Pose,
    twist: &TaskVector,
    forces_n: &TaskVector,
    wrench: &TaskVector,
    friction: FrictionMode,
) -> Result<&'d TaskVector, DynamicsError> {
    inverse_position(model, data, pose)?;
    forward_at_current_pose(model, data, twist, forces_n, wrench, friction)
}

/// [`forward`] at the pose of the last position kinematics, for callers that
/// have already run them (a simulator that needs the leg rates first).
pub fn forward_at_current_pose<'d>(
    model: &Model,
    data: &'d mut Data,
    twist: &TaskVector,
    forces_n: &TaskVector,
    wrench: &TaskVector,
    friction: FrictionMode,
) -> Result<&'d TaskVector, DynamicsError> {
    // bias h(x, ẋ): the generalized force at zero acceleration
    data.bias = *newton_euler::generalized_force(model, data, twist, &TaskVector::zeros());
    friction_forces(model, data, friction);
    mass_matrix(model, data);

    let rhs = data.jacobian.transpose() * (forces_n - data.friction_forces_n) + wrench - data.bias;
    let chol = data
        .mass_matrix
        .cholesky()
        .ok_or(DynamicsError::MassMatrix)?;
    data.acceleration = chol.solve(&rhs);
    if !data.acceleration.iter().all(|x| x.is_finite()) {
        return Err(DynamicsError::Overflow);
    }
    Ok(&data.acceleration)
}
