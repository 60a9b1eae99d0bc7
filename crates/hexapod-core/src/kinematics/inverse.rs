//! Inverse kinematics: pose → actuator coordinates; twist → rates; twist rate
//! → accelerations. Analytic throughout (no finite differences).

use crate::data::Data;
use crate::leg;
use crate::model::Model;
use crate::pose::{split, Pose, TaskVector};

/// Position kinematics at `pose`: platform joints, leg vectors, lengths, unit
/// vectors and the Jacobian.
///
/// Writes `data.pose`, `data.rotation_bp`, the position fields of `data.legs`,
/// `data.lengths_m` [m] and `data.jacobian`; returns the lengths.
pub fn inverse_position<'d>(model: &Model, data: &'d mut Data, pose: &Pose) -> &'d TaskVector {
    debug_assert!(data.belongs_to(model));
    data.pose = *pose;
    data.rotation_bp = pose.rotation.to_rotation_matrix().into_inner();
    for (i, spec) in model.legs().iter().enumerate() {
        // platform joint in {B}, then the leg's own kinematics
        let ld = &mut data.legs[i];
        ld.arm_b_m = data.rotation_bp * spec.platform_joint_p_m;
        ld.joint_b_m = pose.position_m + ld.arm_b_m;
        data.lengths_m[i] = leg::position(spec, ld);
    }
    super::jacobian(model, data);
    &data.lengths_m
}

/// Velocity kinematics for the twist `twist = [v; ω]` [m/s, rad/s] in {B}, at
/// the pose of the last [`inverse_position`].
///
/// Writes the joint velocities and axis rates of `data.legs` and
/// `data.rates_m_s` [m/s]; returns the rates.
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
        data.rates_m_s[i] = leg::velocity(spec, ld);
    }
    &data.rates_m_s
}

/// Acceleration kinematics for `accel = [a; α]` [m/s², rad/s²] in {B}, at the
/// pose and twist of the last [`inverse_position`] and [`inverse_velocity`].
///
/// Writes the joint accelerations and axis accelerations of `data.legs` and
/// `data.accelerations_m_s2` [m/s²]; returns them.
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
        data.accelerations_m_s2[i] = leg::acceleration(spec, ld, data.rates_m_s[i]);
    }
    &data.accelerations_m_s2
}

/// All three stages at once: position, velocity and acceleration kinematics.
pub fn inverse(
    model: &Model,
    data: &mut Data,
    pose: &Pose,
    twist: &TaskVector,
    accel: &TaskVector,
) {
    inverse_position(model, data, pose);
    inverse_velocity(model, data, twist);
    inverse_acceleration(model, data, twist, accel);
}
