//! Derivation 2, the cross-check: from kinetic and potential energy.
//!
//! The platform follows the Euler-Poincaré (Kirchhoff) equations, obtained
//! from its Lagrangian in body coordinates: with the body twist
//! `(V, Ω) = (Rᵀv, Rᵀω)` and `T = ½ m|V + Ω × c|² + ½ Ωᵀ I_c Ω`, the momenta are
//! `P = ∂T/∂V = m V − m c × Ω` and `L = ∂T/∂Ω = m c × V + I_o Ω`, and
//!
//! ```text
//! (1) Ṗ + Ω × P = F,    L̇ + Ω × L + V × P = N     (body frame, N about the origin)
//! (2) V̇ = Rᵀa − Ω × V,  Ω̇ = Rᵀα
//! ```
//!
//! with `F, N` the applied wrench, gravity being `(m Rᵀg, m c × Rᵀg)`. Each leg
//! is a Lagrangian system in the Cartesian coordinates of its platform joint
//! (`crate::leg::joint_force_lagrange`). No body acceleration is formed here.

use nalgebra::Vector3;

use crate::data::Data;
use crate::kinematics::{inverse_acceleration, inverse_velocity};
use crate::leg;
use crate::model::Model;
use crate::pose::{split, stack, TaskVector};

/// The generalized force `M(x)·ẍ + h(x, ẋ)` [N, N·m] from the energies, at the
/// pose of the last position kinematics. Runs the velocity and acceleration
/// kinematics; returns the result without storing it.
pub fn generalized_force(
    model: &Model,
    data: &mut Data,
    twist: &TaskVector,
    accel: &TaskVector,
) -> TaskVector {
    inverse_velocity(model, data, twist);
    inverse_acceleration(model, data, twist, accel);
    let g = model.gravity_b_m_s2();
    let r = data.rotation_bp;
    let rt = r.transpose();
    let (v, omega) = split(twist);
    let (a, alpha) = split(accel);

    // body-frame twist and its rate, eq. (2)
    let body = model.platform();
    let m = body.mass_kg;
    let h = body.first_moment_kg_m();
    let i_o = body.inertia_origin_kg_m2();
    let vb = rt * v;
    let wb = rt * omega;
    let vb_dot = rt * a - wb.cross(&vb);
    let wb_dot = rt * alpha;

    // momenta and their rates
    let p = vb * m - h.cross(&wb);
    let l = h.cross(&vb) + i_o * wb;
    let p_dot = vb_dot * m - h.cross(&wb_dot);
    let l_dot = h.cross(&vb_dot) + i_o * wb_dot;

    // eq. (1), less gravity, rotated to {B}
    let gb = rt * g;
    let force_b = p_dot + wb.cross(&p) - gb * m;
    let moment_b = l_dot + wb.cross(&l) + vb.cross(&p) - h.cross(&gb);
    let mut force = r * force_b;
    let mut moment = r * moment_b;

    // legs: Lagrangian joint forces through Jₐᵢᵀ
    for (i, spec) in model.legs().iter().enumerate() {
        let ld = &data.legs[i];
        let fi: Vector3<f64> =
            leg::joint_force_lagrange(&spec.kind, ld, data.qd_m_s[i], data.qdd_m_s2[i], g);
        force += fi;
        moment += ld.arm_b_m.cross(&fi);
    }
    stack(&force, &moment)
}
