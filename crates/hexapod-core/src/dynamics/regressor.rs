//! The dynamics in linear-in-parameters form `Y(x, ẋ, ẍ)·p = M·ẍ + h + Jᵀf(q̇)`.
//!
//! Layout of `p` ([`PARAMETERS`] = 58 entries):
//!
//! | index | parameter |
//! | --- | --- |
//! | 0 | platform mass `m` [kg] |
//! | 1..4 | platform first moment `m·c` in {P} [kg·m] |
//! | 4..10 | platform inertia about the {P} origin in {P}: `Ixx, Iyy, Izz, Ixy, Ixz, Iyz` [kg·m²] |
//! | 10 + 6i + k | parameter `k` of leg `i` (`crate::leg::parameter_names`) |
//! | 46 + 2i | Coulomb friction of leg `i` [N] |
//! | 47 + 2i | viscous friction of leg `i` [N·s/m] |
//!
//! Controllers pick subsets: Wu & Gu's `[m, Ixx, Iyy, Izz, m·r_z, m·r_z²]`
//! (inertia about the centre of mass) maps onto columns 0, 4, 5, 6 and 3 by
//! `Ixx_o = Ixx + m·r_z²`, `Iyy_o = Iyy + m·r_z²`, `Izz_o = Izz`
//! ([`wu_gu_payload_regressor`]), and their `f_b1..f_b6` are the Coulomb columns.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use crate::data::Data;
use crate::kinematics::{inverse_acceleration, inverse_velocity};
use crate::leg::{self, LEG_PARAMETERS};
use crate::math::so3::skew;
use crate::model::inertia::RIGID_BODY_PARAMETERS;
use crate::model::leg::sign;
use crate::model::{Model, LEGS};
use crate::pose::{split, TaskVector};

/// Length of the parameter vector.
pub const PARAMETERS: usize = RIGID_BODY_PARAMETERS + LEGS * LEG_PARAMETERS + 2 * LEGS;
/// Index of the platform mass.
pub const PLATFORM_MASS: usize = 0;
/// Index of the first of the three platform first moments.
pub const PLATFORM_FIRST_MOMENT: usize = 1;
/// Index of the first of the six platform inertia entries.
pub const PLATFORM_INERTIA: usize = 4;

/// Index of inertial parameter `k` of leg `leg` (both 0-based).
pub const fn leg_parameter(leg: usize, k: usize) -> usize {
    RIGID_BODY_PARAMETERS + LEG_PARAMETERS * leg + k
}

/// Index of the Coulomb friction of leg `leg` (0-based).
pub const fn coulomb(leg: usize) -> usize {
    RIGID_BODY_PARAMETERS + LEG_PARAMETERS * LEGS + 2 * leg
}

/// Index of the viscous friction of leg `leg` (0-based).
pub const fn viscous(leg: usize) -> usize {
    coulomb(leg) + 1
}

/// The parameter vector of a model, laid out as in this module's table.
pub fn parameters(model: &Model) -> SVector<f64, PARAMETERS> {
    let mut p = SVector::<f64, PARAMETERS>::zeros();
    for (k, x) in model.platform().parameters().iter().enumerate() {
        p[k] = *x;
    }
    for (i, spec) in model.legs().iter().enumerate() {
        for (k, x) in leg::parameters(spec).iter().enumerate() {
            p[leg_parameter(i, k)] = *x;
        }
        p[coulomb(i)] = spec.friction.coulomb_n;
        p[viscous(i)] = spec.friction.viscous_n_s_m;
    }
    p
}

/// Names of the parameters, in layout order, with their units; legs 1-based.
pub fn parameter_names(model: &Model) -> Vec<String> {
    let mut names: Vec<String> = [
        "platform_mass_kg",
        "platform_first_moment_x_kg_m",
        "platform_first_moment_y_kg_m",
        "platform_first_moment_z_kg_m",
        "platform_ixx_kg_m2",
        "platform_iyy_kg_m2",
        "platform_izz_kg_m2",
        "platform_ixy_kg_m2",
        "platform_ixz_kg_m2",
        "platform_iyz_kg_m2",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for (i, spec) in model.legs().iter().enumerate() {
        for name in leg::parameter_names(spec) {
            names.push(format!("leg{}_{name}", i + 1));
        }
    }
    for i in 0..LEGS {
        names.push(format!("leg{}_coulomb_n", i + 1));
        names.push(format!("leg{}_viscous_n_s_m", i + 1));
    }
    names
}

/// `I·w = L(w)·[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` for a symmetric tensor `I`.
#[inline]
fn inertia_map(w: &Vector3<f64>) -> SMatrix<f64, 3, 6> {
    SMatrix::<f64, 3, 6>::new(
        w.x, 0.0, 0.0, w.y, w.z, 0.0, //
        0.0, w.y, 0.0, w.x, 0.0, w.z, //
        0.0, 0.0, w.z, 0.0, w.x, w.y,
    )
}

/// The regressor `Y(x, ẋ, ẍ)` at the pose of the last position kinematics.
///
/// Runs the velocity and acceleration kinematics, writes `data.regressor` and
/// returns it. The friction columns use `sgn(q̇)` and `q̇` of each leg.
pub fn regressor<'d>(
    model: &Model,
    data: &'d mut Data,
    twist: &TaskVector,
    accel: &TaskVector,
) -> &'d SMatrix<f64, 6, PARAMETERS> {
    inverse_velocity(model, data, twist);
    inverse_acceleration(model, data, twist, accel);
    let g = model.gravity_b_m_s2();
    let r = data.rotation_bp;
    let (_, omega) = split(twist);
    let (a, alpha) = split(accel);
    let y = &mut data.regressor;
    y.fill(0.0);

    // platform mass: force m(a − g)
    let rel = a - g;
    y.fixed_view_mut::<3, 1>(0, PLATFORM_MASS).copy_from(&rel);

    // platform first moment h = R·(m c): force (α× + ω×ω×) h, moment h × (a − g)
    let w = skew(&omega);
    let force_h: Matrix3<f64> = (skew(&alpha) + w * w) * r;
    let moment_h: Matrix3<f64> = -skew(&rel) * r;
    y.fixed_view_mut::<3, 3>(0, PLATFORM_FIRST_MOMENT)
        .copy_from(&force_h);
    y.fixed_view_mut::<3, 3>(3, PLATFORM_FIRST_MOMENT)
        .copy_from(&moment_h);

    // platform inertia about the origin: moment R (I α_b + Ω × I Ω)
    let rt = r.transpose();
    let (wb, alpha_b) = (rt * omega, rt * alpha);
    let moment_i = r * (inertia_map(&alpha_b) + skew(&wb) * inertia_map(&wb));
    y.fixed_view_mut::<3, 6>(3, PLATFORM_INERTIA)
        .copy_from(&moment_i);

    // legs: joint-force regressor through Jₐᵢᵀ, then the friction columns
    for (i, spec) in model.legs().iter().enumerate() {
        let ld = &data.legs[i];
        let yi = leg::joint_regressor(spec, ld, data.accelerations_m_s2[i], g);
        let col = leg_parameter(i, 0);
        y.fixed_view_mut::<3, LEG_PARAMETERS>(0, col).copy_from(&yi);
        y.fixed_view_mut::<3, LEG_PARAMETERS>(3, col)
            .copy_from(&(skew(&ld.arm_b_m) * yi));
        let qd = data.rates_m_s[i];
        let jrow = data.jacobian.row(i).transpose();
        y.fixed_view_mut::<6, 1>(0, coulomb(i))
            .copy_from(&(jrow * sign(qd)));
        y.fixed_view_mut::<6, 1>(0, viscous(i))
            .copy_from(&(jrow * qd));
    }
    &data.regressor
}

/// Wu & Gu's payload regressor `Y_a` (their eq. 5), columns for
/// `p_a = [m, Ixx, Iyy, Izz, m·r_z, m·r_z²]` with the platform's centre of mass
/// on the z axis of {P} and inertia about the centre of mass, from the full
/// regressor in `data.regressor`: `Y_a·p_a` equals the platform part of `Y·p`
/// for such a platform.
pub fn wu_gu_payload_regressor(data: &Data) -> SMatrix<f64, 6, 6> {
    let y = &data.regressor;
    let mut ya = SMatrix::<f64, 6, 6>::zeros();
    let ixx = PLATFORM_INERTIA;
    let (iyy, izz) = (ixx + 1, ixx + 2);
    ya.set_column(0, &y.column(PLATFORM_MASS));
    ya.set_column(1, &y.column(ixx));
    ya.set_column(2, &y.column(iyy));
    ya.set_column(3, &y.column(izz));
    ya.set_column(4, &y.column(PLATFORM_FIRST_MOMENT + 2));
    // m·r_z² enters only through the parallel-axis shift of Ixx and Iyy
    ya.set_column(5, &(y.column(ixx) + y.column(iyy)));
    ya
}
