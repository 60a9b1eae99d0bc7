//! Kinetic and potential energy, and the power that flows in, for the power
//! balance `d(T + V)/dt = F·q̇ − f(q̇)·q̇ + W·ẋ`.

use super::{friction_forces, FrictionMode};
use crate::data::Data;
use crate::kinematics::inverse_velocity;
use crate::leg;
use crate::model::Model;
use crate::pose::{split, TaskVector};

/// Kinetic energy [J] of every moving body at the pose of the last position
/// kinematics with `twist = [v; ω]`; runs the velocity kinematics.
pub fn kinetic_energy(model: &Model, data: &mut Data, twist: &TaskVector) -> f64 {
    inverse_velocity(model, data, twist);
    let (v, omega) = split(twist);
    let body = model.platform();
    let r = &data.rotation_bp;
    let r_c = r * body.com_m;
    let inertia_c = r * body.inertia_com_kg_m2 * r.transpose();
    let v_c = v + omega.cross(&r_c);
    let platform = 0.5 * body.mass_kg * v_c.norm_squared() + 0.5 * omega.dot(&(inertia_c * omega));
    let legs: f64 = model
        .legs()
        .iter()
        .enumerate()
        .map(|(i, spec)| leg::kinetic_energy(&spec.kind, &data.legs[i], data.qd_m_s[i]))
        .sum();
    platform + legs
}

/// Potential energy [J] in gravity of every moving body at the pose of the
/// last position kinematics, zero at the {B} origin.
pub fn potential_energy(model: &Model, data: &Data) -> f64 {
    let g = model.gravity_b_m_s2();
    let body = model.platform();
    let com = data.pose.position_m + data.rotation_bp * body.com_m;
    let platform = -body.mass_kg * g.dot(&com);
    let legs: f64 = model
        .legs()
        .iter()
        .enumerate()
        .map(|(i, spec)| leg::potential_energy(&spec.kind, &data.legs[i], g))
        .sum();
    platform + legs
}

/// Power flowing into the mechanism [W].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Power {
    /// Actuator power `F·q̇` [W].
    pub actuator_w: f64,
    /// Power lost to friction `f(q̇)·q̇` [W] (never negative).
    pub friction_w: f64,
    /// Power of the external wrench `W·ẋ` [W].
    pub external_w: f64,
}

impl Power {
    /// Net power into the mechanism [W]: the rate of change of `T + V`.
    pub fn net_w(&self) -> f64 {
        self.actuator_w - self.friction_w + self.external_w
    }
}

/// The power terms at the pose of the last position kinematics; runs the
/// velocity kinematics and writes `data.friction_forces_n`.
pub fn power(
    model: &Model,
    data: &mut Data,
    twist: &TaskVector,
    forces_n: &TaskVector,
    wrench: &TaskVector,
    friction: FrictionMode,
) -> Power {
    inverse_velocity(model, data, twist);
    friction_forces(model, data, friction);
    Power {
        actuator_w: forces_n.dot(&data.qd_m_s),
        friction_w: data.friction_forces_n.dot(&data.qd_m_s),
        external_w: wrench.dot(twist),
    }
}
