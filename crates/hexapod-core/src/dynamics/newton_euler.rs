//! Derivation 1: Newton-Euler on every body, projected onto the platform
//! twist through the body Jacobians (the principle of virtual work).
//!
//! The platform's Newton force and Euler torque at its centre of mass give
//! `[f; r_c × f + n_c]` about the {P} origin. Each leg's bodies give a force
//! `fᵢ` at its platform joint (`crate::leg`), which reaches the twist through
//! `Jₐᵢᵀ = [E; [rᵢ]×]`: `[fᵢ; rᵢ × fᵢ]`.

use nalgebra::Vector3;

use crate::data::Data;
use crate::kinematics::{inverse_acceleration, inverse_velocity};
use crate::leg;
use crate::model::Model;
use crate::pose::{split, stack, TaskVector};

/// The generalized force `M(x)·ẍ + h(x, ẋ)` [N, N·m] that the motion
/// `(twist, accel)` needs at the pose of the last position kinematics.
///
/// Runs the velocity and acceleration kinematics, writes
/// `data.generalized_force` and returns it.
pub fn generalized_force<'d>(
    model: &Model,
    data: &'d mut Data,
    twist: &TaskVector,
    accel: &TaskVector,
) -> &'d TaskVector {
    inverse_velocity(model, data, twist);
    inverse_acceleration(model, data, twist, accel);
    let g = model.gravity_b_m_s2();
    let (_, omega) = split(twist);
    let (a, alpha) = split(accel);

    // platform: Newton and Euler at the centre of mass, moved to the {P} origin
    let body = model.platform();
    let r = &data.rotation_bp;
    let r_c = r * body.com_m;
    let inertia_c = r * body.inertia_com_kg_m2 * r.transpose();
    let acc_c = a + alpha.cross(&r_c) + omega.cross(&omega.cross(&r_c));
    let f = (acc_c - g) * body.mass_kg;
    let n_c = inertia_c * alpha + omega.cross(&(inertia_c * omega));
    let mut force = f;
    let mut moment = r_c.cross(&f) + n_c;

    // legs: joint force fᵢ through Jₐᵢᵀ
    for (i, spec) in model.legs().iter().enumerate() {
        let ld = &data.legs[i];
        let fi: Vector3<f64> =
            leg::joint_force_newton_euler(&spec.kind, ld, data.qd_m_s[i], data.qdd_m_s2[i], g);
        force += fi;
        moment += ld.arm_b_m.cross(&fi);
    }
    data.generalized_force = stack(&force, &moment);
    &data.generalized_force
}
