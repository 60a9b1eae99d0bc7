//! The dynamics in linear-in-parameters form `Y(x, ẋ, ẍ)·p = M·ẍ + h + Jᵀf(q̇)`.
//!
//! The layout of `p` is built when the model is validated from the blocks each
//! kind of leg declares (`model::layout`): the platform's ten parameters, then
//! each leg's block, then three friction parameters per leg. Controllers pick
//! subsets: Wu & Gu's `[m, Ixx, Iyy, Izz, m·r_z, m·r_z²]` (inertia about the
//! centre of mass) maps onto columns 0, 4, 5, 6 and 3 by `Ixx_o = Ixx + m·r_z²`,
//! `Iyy_o = Iyy + m·r_z²`, `Izz_o = Izz` ([`wu_gu_payload_regressor`]), and
//! their `f_b1..f_b6` are the Coulomb columns.

use nalgebra::{Matrix3, SMatrix, SVector};

use crate::data::Data;
use crate::kinematics::{inverse_acceleration, inverse_velocity};
use crate::leg;
use crate::math::inertia_map;
use crate::math::so3::skew;
use crate::model::inertia::RIGID_BODY_PARAMETERS;
use crate::model::{Model, LEGS};
use crate::pose::{split, TaskVector};

pub use crate::model::layout::{
    ParameterLayout, MAX_PARAMETERS, PLATFORM_FIRST_MOMENT, PLATFORM_INERTIA, PLATFORM_MASS,
};

/// The parameter vector of a model, laid out as `model.layout()` says (zero
/// past its length).
pub fn parameters(model: &Model) -> SVector<f64, MAX_PARAMETERS> {
    let layout = model.layout();
    let mut p = SVector::<f64, MAX_PARAMETERS>::zeros();
    for (k, x) in model.platform().parameters().iter().enumerate() {
        p[k] = *x;
    }
    for (i, spec) in model.legs().iter().enumerate() {
        for (k, x) in leg::parameters(&spec.kind).iter().enumerate() {
            p[layout.leg(i, k)] = *x;
        }
        let f = &spec.friction;
        p[layout.coulomb(i)] = f.coulomb_n;
        p[layout.stribeck(i)] = f.static_n - f.coulomb_n;
        p[layout.viscous(i)] = f.viscous_n_s_m;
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
        for name in leg::parameter_names(&spec.kind) {
            names.push(format!("leg{}_{name}", i + 1));
        }
    }
    for i in 0..LEGS {
        names.push(format!("leg{}_coulomb_n", i + 1));
        names.push(format!("leg{}_stribeck_excess_n", i + 1));
        names.push(format!("leg{}_viscous_n_s_m", i + 1));
    }
    names
}

/// The regressor `Y(x, ẋ, ẍ)` at the pose of the last position kinematics.
///
/// Runs the velocity and acceleration kinematics, writes `data.regressor` and
/// returns it. The friction columns of each leg are `Jᵢᵀ` times `σ(q̇)`,
/// `σ(q̇)·exp(−(q̇/vs)²)` and `q̇` (`model::JointFriction`).
pub fn regressor<'d>(
    model: &Model,
    data: &'d mut Data,
    twist: &TaskVector,
    accel: &TaskVector,
) -> &'d SMatrix<f64, 6, MAX_PARAMETERS> {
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
    let layout = model.layout();
    for (i, spec) in model.legs().iter().enumerate() {
        let ld = &data.legs[i];
        let yi = leg::joint_regressor(&spec.kind, ld, data.qdd_m_s2[i], g);
        let moment = skew(&ld.arm_b_m) * yi;
        for k in 0..layout.leg_len(i) {
            let col = layout.leg(i, k);
            y.fixed_view_mut::<3, 1>(0, col).copy_from(&yi.column(k));
            y.fixed_view_mut::<3, 1>(3, col)
                .copy_from(&moment.column(k));
        }
        let qd = data.qd_m_s[i];
        let f = &spec.friction;
        let sigma = f.sigma(qd);
        let jrow = data.jacobian.row(i).transpose();
        y.fixed_view_mut::<6, 1>(0, layout.coulomb(i))
            .copy_from(&(jrow * sigma));
        y.fixed_view_mut::<6, 1>(0, layout.stribeck(i))
            .copy_from(&(jrow * (sigma * f.stribeck_shape(qd))));
        y.fixed_view_mut::<6, 1>(0, layout.viscous(i))
            .copy_from(&(jrow * qd));
    }
    &data.regressor
}

/// The regressor of the actuator forces, `F = J⁻ᵀ·Y(x, ẋ, ẍ)·p` [N per unit
/// parameter]: what each drive pushes per unit of each parameter (the joint
/// space form of Honegger, Codourey & Burdet's eq. (14); the friction columns
/// are then plain `σ(q̇ᵢ)`, `σ·exp(−(q̇ᵢ/vs)²)` and `q̇ᵢ` on row `i`).
///
/// Runs [`regressor`] at the pose of the last position kinematics (so its
/// Jacobian is the pose's), then solves `Jᵀ·F = Y` column by column; fails at
/// a parallel singularity. Allocates nothing.
pub fn actuator_regressor(
    model: &Model,
    data: &mut Data,
    twist: &TaskVector,
    accel: &TaskVector,
) -> Result<SMatrix<f64, 6, MAX_PARAMETERS>, crate::dynamics::DynamicsError> {
    let y = *regressor(model, data, twist, accel);
    let lu = data.jacobian.transpose().lu();
    let mut out = SMatrix::<f64, 6, MAX_PARAMETERS>::zeros();
    for k in 0..model.layout().len() {
        let col = lu
            .solve(&y.column(k).into_owned())
            .ok_or(crate::dynamics::DynamicsError::SingularJacobian)?;
        out.set_column(k, &col);
    }
    Ok(out)
}

/// The platform's ten columns of the dynamics in Slotine–Li form
/// (`dynamics::coriolis`): `Y_p·θ_p = M_p Ẍ_r + C_p(x, ẋ) Ẋ_r + G_p` with `θ_p`
/// the platform's ten parameters in this module's order, at the pose of the
/// last position kinematics, moving with `twist = ẋ`, for the reference
/// velocity `ref_twist = Ẋ_r` and acceleration `ref_accel = Ẍ_r`. Allocates
/// nothing and needs no velocity kinematics.
///
/// ```text
/// mass:          force Ẍ_r,v − g
/// first moment:  force ([α_r]× + [ω_r]×[ω]×)·R,   moment −[a_r − g]×·R
/// inertia:       moment R·(L(A_r) + ½([Ω]× L(Ω_r) − L(Ω × Ω_r) + [Ω_r]× L(Ω)))
/// ```
///
/// (body-frame `Ω = Rᵀω`, `Ω_r = Rᵀω_r`, `A_r = Rᵀα_r`, `L` = `math::inertia_map`).
pub fn platform_slotine_li_regressor(
    model: &Model,
    data: &Data,
    twist: &TaskVector,
    ref_twist: &TaskVector,
    ref_accel: &TaskVector,
) -> SMatrix<f64, 6, RIGID_BODY_PARAMETERS> {
    let g = model.gravity_b_m_s2();
    let r = data.rotation_bp;
    let rt = r.transpose();
    let (_, omega) = split(twist);
    let (_, wr) = split(ref_twist);
    let (ar, alr) = split(ref_accel);
    let mut y = SMatrix::<f64, 6, RIGID_BODY_PARAMETERS>::zeros();

    // mass: force m(a_r − g)
    let rel = ar - g;
    y.fixed_view_mut::<3, 1>(0, PLATFORM_MASS).copy_from(&rel);

    // first moment h = R·(m c)
    let force_h: Matrix3<f64> = (skew(&alr) + skew(&wr) * skew(&omega)) * r;
    y.fixed_view_mut::<3, 3>(0, PLATFORM_FIRST_MOMENT)
        .copy_from(&force_h);
    y.fixed_view_mut::<3, 3>(3, PLATFORM_FIRST_MOMENT)
        .copy_from(&(-skew(&rel) * r));

    // inertia about the origin, in the body frame
    let (wb, wrb, alb) = (rt * omega, rt * wr, rt * alr);
    let moment_i = r
        * (inertia_map(&alb)
            + (skew(&wb) * inertia_map(&wrb) - inertia_map(&wb.cross(&wrb))
                + skew(&wrb) * inertia_map(&wb))
                * 0.5);
    y.fixed_view_mut::<3, 6>(3, PLATFORM_INERTIA)
        .copy_from(&moment_i);
    y
}

/// Wu & Gu's payload columns `Y_a` (their eq. 5) for
/// `p_a = [m, Ixx, Iyy, Izz, m·r_z, m·r_z²]` with the platform's centre of mass
/// on the z axis of {P} and inertia about the centre of mass, from the ten
/// platform columns of any regressor (`columns`: 6 × 10 in this module's
/// order): `Y_a·p_a` equals `columns·θ_p` for such a platform.
pub fn wu_gu_payload_columns(
    columns: &SMatrix<f64, 6, RIGID_BODY_PARAMETERS>,
) -> SMatrix<f64, 6, 6> {
    let y = columns;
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

/// Wu & Gu's payload regressor `Y_a` from the full regressor in
/// `data.regressor` (`M ẍ + h` read: [`wu_gu_payload_columns`] of its platform
/// columns).
pub fn wu_gu_payload_regressor(data: &Data) -> SMatrix<f64, 6, 6> {
    wu_gu_payload_columns(
        &data
            .regressor
            .fixed_columns::<RIGID_BODY_PARAMETERS>(0)
            .into_owned(),
    )
}
