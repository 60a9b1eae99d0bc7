//! Inverse kinematics: pose → actuated coordinates; twist → rates; twist rate
//! → accelerations. Analytic throughout (no finite differences).

use crate::data::Data;
use crate::leg::{self, LegError};
use crate::model::Model;
use crate::pose::{split, Pose, TaskVector};

/// Why a pose has no inverse kinematics: the leg that cannot reach it, and why.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("leg {}: {error}", leg + 1)]
pub struct IkError {
    /// The leg, 0-based.
    pub leg: usize,
    /// What stops it.
    pub error: LegError,
}

/// Position kinematics at `pose`: platform joints, links, the actuated
/// coordinates `q` and the Jacobian.
///
/// Writes `data.pose`, `data.rotation_bp`, the position fields of `data.legs`,
/// `data.q_m` [m] and `data.jacobian`; returns `q`, or the first leg that
/// cannot reach the pose (no real root, or the serial singularity of a PUS
/// leg), in which case `data` holds a partial result and no Jacobian.
pub fn inverse_position<'d>(
    model: &Model,
    data: &'d mut Data,
    pose: &Pose,
) -> Result<&'d TaskVector, IkError> {
    debug_assert!(data.belongs_to(model));
    data.pose = *pose;
    data.rotation_bp = pose.rotation.to_rotation_matrix().into_inner();
    for (i, spec) in model.legs().iter().enumerate() {
        // platform joint in {B}, then the leg's own kinematics
        let ld = &mut data.legs[i];
        ld.arm_b_m = data.rotation_bp * spec.platform_joint_p_m;
        ld.joint_b_m = pose.position_m + ld.arm_b_m;
        data.q_m[i] = leg::position(&spec.kind, ld).map_err(|error| IkError { leg: i, error })?;
    }
    super::jacobian(model, data);
    Ok(&data.q_m)
}

/// Velocity kinematics for the twist `twist = [v; ω]` [m/s, rad/s] in {B}, at
/// the pose of the last successful [`inverse_position`].
///
/// Writes the joint velocities and link rates of `data.legs` and
/// `data.qd_m_s` [m/s]; returns the rates.
pub fn inverse_velocity<'d>(
    model: &Model,
    data: &'d mut Data,
    twist: &TaskVector,
) -> &'d TaskVector {
    debug_assert!(data.belongs_to(model));
    let (v, omega) = split(twist);
    for (i, spec) in model.legs().iter().enumerate() {
        // velocity of the platform joint, ȧ = v + ω × r
        let ld = &mut data.legs[i];
        ld.joint_velocity_b_m_s = v + omega.cross(&ld.arm_b_m);
        data.qd_m_s[i] = leg::velocity(&spec.kind, ld);
    }
    &data.qd_m_s
}

/// Acceleration kinematics for `accel = [a; α]` [m/s², rad/s²] in {B}, at the
/// pose and twist of the last [`inverse_position`] and [`inverse_velocity`].
///
/// Writes the joint accelerations and link accelerations of `data.legs` and
/// `data.qdd_m_s2` [m/s²]; returns them.
pub fn inverse_acceleration<'d>(
    model: &Model,
    data: &'d mut Data,
    twist: &TaskVector,
    accel: &TaskVector,
) -> &'d TaskVector {
    debug_assert!(data.belongs_to(model));
    let (_, omega) = split(twist);
    let (a, alpha) = split(accel);
    for (i, spec) in model.legs().iter().enumerate() {
        // ä = a + α × r + ω × (ω × r)
        let ld = &mut data.legs[i];
        let r = ld.arm_b_m;
        ld.joint_acceleration_b_m_s2 = a + alpha.cross(&r) + omega.cross(&omega.cross(&r));
        data.qdd_m_s2[i] = leg::acceleration(&spec.kind, ld, data.qd_m_s[i]);
    }
    &data.qdd_m_s2
}

/// All three stages at once: position, velocity and acceleration kinematics.
pub fn inverse(
    model: &Model,
    data: &mut Data,
    pose: &Pose,
    twist: &TaskVector,
    accel: &TaskVector,
) -> Result<(), IkError> {
    inverse_position(model, data, pose)?;
    inverse_velocity(model, data, twist);
    inverse_acceleration(model, data, twist, accel);
    Ok(())
}

/// The first leg whose coordinate in `data.q_m` is outside its range, with
/// that coordinate [m].
pub fn out_of_range(model: &Model, data: &Data) -> Option<(usize, f64)> {
    first_out_of_range(model, &data.q_m)
}

/// The first leg whose coordinate in `q_m` [m] is outside its range (NaN
/// included), with that coordinate.
pub fn first_out_of_range(model: &Model, q_m: &TaskVector) -> Option<(usize, f64)> {
    model
        .legs()
        .iter()
        .enumerate()
        .find(|(i, leg)| !leg.range.contains(q_m[*i]))
        .map(|(i, _)| (i, q_m[i]))
}
