//! The dynamics in Slotine–Li form,
//!
//! ```text
//! M(x)·ẍ + C(x, ẋ)·ẋ + G(x) = Jᵀ(F − f(q̇)) + W,    Ṁ − 2C skew-symmetric,
//! ```
//!
//! which is what adaptive laws proved by `V = ½ sᵀ M s + …` need: evaluated at a
//! reference, `M Ẍ_r + C(x, ẋ) Ẋ_r + G` leaves `M ṡ + C s` in the closed loop, and
//! `sᵀ(½Ṁ − C)s = 0` cancels the `½ sᵀṀ s` of `V̇`. `C` is not unique; this one
//! is built body by body so that the skew property holds for each part.
//!
//! The platform, with `h = R·(m c)`, `I_o` its inertia about the {P} origin in
//! {B} and the twist `[v; ω]`: `M_p = [mE, −[h]×; [h]×, I_o]` and, with
//! `Ṁ_p = [0, −[ω×h]×; [ω×h]×, [ω]×I_o − I_o[ω]×]`,
//!
//! ```text
//! (1) C_p = ½Ṁ_p + S_p = [0, −[ω×h]×;  0, ½([ω]×I_o − I_o[ω]× − [I_o ω]×)],
//!     S_p = −½[0, [ω×h]×; [ω×h]×, [I_o ω]×]   (skew),
//! ```
//!
//! so that `C_p ẋ = [ω×(ω×h); ω×(I_o ω)]`, the platform's velocity terms. Each
//! leg is a Lagrangian system in the coordinates `aᵢ` of its platform joint with
//! inertia `M_l(aᵢ)` and Christoffel form `Γ(ȧᵢ, ·) = C_l(aᵢ, ȧᵢ)`
//! (`leg::christoffel`), reached through `ȧᵢ = Jₐᵢ ẋ`, `Jₐᵢ = [E, −[rᵢ]×]`:
//!
//! ```text
//! (2) C = C_p + Σᵢ Jₐᵢᵀ (M_l J̇ₐᵢ + C_l Jₐᵢ),   J̇ₐᵢ y = y_ω × (ω × rᵢ)
//! ```
//!
//! Then `Ṁ − 2C = (Ṁ_p − 2C_p) + Σᵢ [J̇ₐᵢᵀM_lJₐᵢ − JₐᵢᵀM_lJ̇ₐᵢ + Jₐᵢᵀ(Ṁ_l − 2C_l)Jₐᵢ]`,
//! a sum of skew-symmetric matrices.

use nalgebra::{Matrix6, Vector3};

use crate::data::Data;
use crate::kinematics::inverse_velocity;
use crate::leg;
use crate::model::Model;
use crate::pose::{split, stack, TaskVector};

/// The platform's first moment `h = R·(m c)` and inertia `I_o` about the {P}
/// origin, in {B}, at the pose of the last position kinematics.
fn platform_in_base(model: &Model, data: &Data) -> (Vector3<f64>, nalgebra::Matrix3<f64>) {
    let body = model.platform();
    let r = &data.rotation_bp;
    (
        r * body.first_moment_kg_m(),
        r * body.inertia_origin_kg_m2() * r.transpose(),
    )
}

/// `C(x, ẋ)·y` with the velocity kinematics of `ẋ` already in `data`, eqs. (1)–(2).
fn coriolis_times(model: &Model, data: &Data, omega: &Vector3<f64>, y: &TaskVector) -> TaskVector {
    let (yv, yw) = split(y);
    let (h, i_o) = platform_in_base(model, data);

    // platform, eq. (1)
    let mut force = yw.cross(&omega.cross(&h));
    let mut moment =
        (omega.cross(&(i_o * yw)) - i_o * omega.cross(&yw) - (i_o * omega).cross(&yw)) * 0.5;

    // legs, eq. (2): M_l J̇ₐ y + Γ(ȧ, Jₐ y) through Jₐᵀ
    for (i, spec) in model.legs().iter().enumerate() {
        let ld = &data.legs[i];
        let r = ld.arm_b_m;
        let jy = yv + yw.cross(&r);
        let jdy = yw.cross(&omega.cross(&r));
        let f = leg::effective_inertia(&spec.kind, ld) * jdy
            + leg::christoffel(&spec.kind, ld, data.qd_m_s[i], &jy);
        force += f;
        moment += r.cross(&f);
    }
    stack(&force, &moment)
}

/// `C(x, ẋ)·y` [N, N·m] at the pose of the last position kinematics with
/// `twist = ẋ`; runs the velocity kinematics. `y` is any task-space velocity.
pub fn coriolis(model: &Model, data: &mut Data, twist: &TaskVector, y: &TaskVector) -> TaskVector {
    inverse_velocity(model, data, twist);
    let (_, omega) = split(twist);
    coriolis_times(model, data, &omega, y)
}

/// The matrix `C(x, ẋ)` [kg/s, kg·m/s, kg·m²/s] of eqs. (1)–(2) at the pose of
/// the last position kinematics with `twist = ẋ`; runs the velocity kinematics.
pub fn coriolis_matrix(model: &Model, data: &mut Data, twist: &TaskVector) -> Matrix6<f64> {
    inverse_velocity(model, data, twist);
    let (_, omega) = split(twist);
    let mut c = Matrix6::zeros();
    for j in 0..6 {
        let e = TaskVector::from_fn(|r, _| if r == j { 1.0 } else { 0.0 });
        c.set_column(j, &coriolis_times(model, data, &omega, &e));
    }
    c
}

/// The gravity terms `G(x)` [N, N·m] at the pose of the last position
/// kinematics: what holds every body up, about the {P} origin.
pub fn gravity(model: &Model, data: &Data) -> TaskVector {
    let g = model.gravity_b_m_s2();
    let (h, _) = platform_in_base(model, data);
    let mut force = -g * model.platform().mass_kg;
    let mut moment = -h.cross(g);
    for (i, spec) in model.legs().iter().enumerate() {
        let ld = &data.legs[i];
        let f = leg::gravity_force(&spec.kind, ld, g);
        force += f;
        moment += ld.arm_b_m.cross(&f);
    }
    stack(&force, &moment)
}

/// `M(x)·Ẍ_r + C(x, ẋ)·Ẋ_r + G(x)` [N, N·m] at the pose of the last position
/// kinematics, moving with `twist = ẋ`, for a reference velocity `ref_twist`
/// `= Ẋ_r` and acceleration `ref_accel = Ẍ_r`: the generalized force of an
/// adaptive law in Slotine–Li form (friction and wrench excluded). With
/// `Ẋ_r = ẋ` and `Ẍ_r = ẍ` it is `M ẍ + h`. Runs the velocity kinematics.
pub fn slotine_li(
    model: &Model,
    data: &mut Data,
    twist: &TaskVector,
    ref_twist: &TaskVector,
    ref_accel: &TaskVector,
) -> TaskVector {
    inverse_velocity(model, data, twist);
    let (_, omega) = split(twist);
    let (vr, wr) = split(ref_twist);
    let (ar, alr) = split(ref_accel);
    let g = model.gravity_b_m_s2();
    let (h, i_o) = platform_in_base(model, data);
    let m = model.platform().mass_kg;

    // platform: M_p Ẍ_r + C_p Ẋ_r + G_p, eq. (1)
    let mut force = (ar - g) * m + alr.cross(&h) + wr.cross(&omega.cross(&h));
    let mut moment = h.cross(&(ar - g))
        + i_o * alr
        + (omega.cross(&(i_o * wr)) - i_o * omega.cross(&wr) - (i_o * omega).cross(&wr)) * 0.5;

    // legs: M_l (Jₐ Ẍ_r + J̇ₐ Ẋ_r) + Γ(ȧ, Jₐ Ẋ_r) + G_l through Jₐᵀ, eq. (2)
    for (i, spec) in model.legs().iter().enumerate() {
        let ld = &data.legs[i];
        let r = ld.arm_b_m;
        let joint_rate = vr + wr.cross(&r);
        let joint_accel = ar + alr.cross(&r) + wr.cross(&omega.cross(&r));
        let f = leg::effective_inertia(&spec.kind, ld) * joint_accel
            + leg::christoffel(&spec.kind, ld, data.qd_m_s[i], &joint_rate)
            + leg::gravity_force(&spec.kind, ld, g);
        force += f;
        moment += r.cross(&f);
    }
    stack(&force, &moment)
}
