//! Properties of the dynamics on every shipped model: two derivations agree,
//! the regressor reproduces them, inverse and forward dynamics invert each
//! other, the mass matrix is the acceleration derivative of the generalized
//! force, and statics at home agree with hand statics.

mod common;

use common::{config, machine_pose, machines, rel_err, scaled, shipped, task_vector};
use hexapod_core::dynamics::{self, lagrange, newton_euler, regressor, FrictionMode};
use hexapod_core::kinematics::inverse_position;
use hexapod_core::{LegKind, Model, TaskVector};
use nalgebra::{Matrix6, Vector3, Vector6};
use proptest::prelude::*;

/// Static forces at home by the engine (inverse dynamics at rest).
fn static_forces(model: &Model) -> TaskVector {
    let mut data = model.make_data();
    *dynamics::static_forces(model, &mut data, model.home()).unwrap()
}

/// Static leg forces at home: 134.058 N per leg, checked against a hand
/// calculation from statics alone. Each leg is in moment balance about its base
/// joint, which fixes the part across the leg of the force `f` it exerts on the
/// platform, `P⊥f = (k/l)·P⊥g` with `k = m₁c₁ + m₂(l − c₂)`; the platform's
/// vertical force balance then fixes the axial part `a` (equal on every leg by
/// the platform's three-fold mirror symmetry), and the upper body's axial
/// balance gives the actuator force `F = a + m₂·g₀·u_z`. Agreement to 1e-9 N
/// leaves only round-off.
#[test]
fn static_leg_forces_at_home_are_134_058_n() {
    let f = static_forces(&common::flight_sim());

    // hand statics with the shipped model's figures
    let g0 = 9.81;
    let (m, m1, c1, m2, c2) = (45.2, 6.0, 0.30, 3.0, 0.25);
    let leg = Vector3::new(
        0.6 * (-60f64).to_radians().cos() - (-10f64).to_radians().cos(),
        0.6 * (-60f64).to_radians().sin() - (-10f64).to_radians().sin(),
        1.0,
    );
    let l = leg.norm();
    let uz = leg.z / l;
    let k = m1 * c1 + m2 * (l - c2);
    let axial = (m * g0 + 6.0 * (k / l) * g0 * (1.0 - uz * uz)) / (6.0 * uz);
    let expected = axial + m2 * g0 * uz;

    assert!((expected - 134.058).abs() < 5e-4, "hand figure {expected}");
    for i in 0..6 {
        assert!(
            (f[i] - expected).abs() < 1e-9,
            "leg {}: {} vs {expected}",
            i + 1,
            f[i]
        );
    }
}

/// Static slider forces of a PUS machine at home from statics alone, by
/// hand, independent of the engine's Jacobian, virtual work and regressor:
///
/// - each slider joint from Kim et al.'s eq. (7), `q = a·d ± √k`;
/// - each link in moment balance about its slider joint (the universal joint
///   takes no moment the link could balance, since the link has no axial
///   inertia): the platform's force on it is `F = t u − (β/l) P⊥γ`, with an
///   unknown axial part `t` (`β` its first moment, `γ` gravity);
/// - the platform in force and moment balance under `−Fᵢ` and its weight:
///   six equations for the six `t` (columns `[u; r × u]`);
/// - the slider in balance along its rail: the drive's force on it is
///   `−a·(F + (m_s + m_l) γ)`.
fn pus_hand_statics(model: &Model) -> [f64; 6] {
    let g = *model.gravity_b_m_s2();
    let home = model.home();
    let r_bp = home.rotation_matrix();
    let platform = model.platform();
    let mut columns = Matrix6::zeros();
    let mut known = Vector6::zeros();
    let mut axes = [Vector3::zeros(); 6];
    let mut rest = [Vector3::zeros(); 6];
    for (i, leg) in model.legs().iter().enumerate() {
        let LegKind::Pus(p) = &leg.kind else {
            panic!("a PUS machine")
        };
        let r = r_bp * leg.platform_joint_p_m;
        let joint = home.position_m + r;
        let (a, l) = (p.rail.direction_b, p.link_length_m);
        let d = joint - p.rail.start_b_m;
        let k = a.dot(&d).powi(2) - d.dot(&d) + l * l;
        let q = a.dot(&d) + p.branch * k.sqrt();
        let u = (d - a * q) / l;
        let beta = p.link.mass_kg * p.link.com_from_slider_joint_m;
        let transverse = -(g - u * u.dot(&g)) * (beta / l);
        axes[i] = u;
        rest[i] = transverse;
        // platform balance: Σ −(tᵢ uᵢ + transverseᵢ) + m g = 0, moments likewise
        columns.fixed_view_mut::<3, 1>(0, i).copy_from(&u);
        columns.fixed_view_mut::<3, 1>(3, i).copy_from(&r.cross(&u));
        let fk = known.fixed_rows::<3>(0) - transverse;
        let mk = known.fixed_rows::<3>(3) - r.cross(&transverse);
        known.fixed_rows_mut::<3>(0).copy_from(&fk);
        known.fixed_rows_mut::<3>(3).copy_from(&mk);
    }
    let r_c = r_bp * platform.com_m;
    let weight = g * platform.mass_kg;
    let fk = known.fixed_rows::<3>(0) + weight;
    let mk = known.fixed_rows::<3>(3) + r_c.cross(&weight);
    known.fixed_rows_mut::<3>(0).copy_from(&fk);
    known.fixed_rows_mut::<3>(3).copy_from(&mk);
    let t = columns.lu().solve(&known).expect("home is not singular");
    std::array::from_fn(|i| {
        let LegKind::Pus(p) = &model.legs()[i].kind else {
            unreachable!()
        };
        let f_on_link = axes[i] * t[i] + rest[i];
        -p.rail
            .direction_b
            .dot(&(f_on_link + g * (p.slider_mass_kg + p.link.mass_kg)))
    })
}

/// HexaSlide at home: 51.8911356 N on every slider, by hand statics and by
/// the engine, to 1e-6 N (round-off is ~1e-12 N).
#[test]
fn hexaslide_static_slider_forces_at_home_are_51_891_n() {
    let model = shipped("hexaslide.toml");
    let hand = pus_hand_statics(model);
    let engine = static_forces(model);
    for i in 0..6 {
        assert!(
            (hand[i] - 51.8911356).abs() < 1e-6,
            "leg {}: {}",
            i + 1,
            hand[i]
        );
        assert!((engine[i] - hand[i]).abs() < 1e-9, "leg {}", i + 1);
    }
}

/// Hexaglide at home, lumped and rigid bars alike (statics sees only a bar's
/// mass and first moment): 206.405827, −206.405827, 31.073574, −31.073574,
/// 193.184878, −193.184878 N for legs 1..6, along +x.
#[test]
fn hexaglide_static_slider_forces_at_home() {
    let expected = [
        206.405827,
        -206.405827,
        31.073574,
        -31.073574,
        193.184878,
        -193.184878,
    ];
    for name in ["hexaglide.toml", "hexaglide-rigid.toml"] {
        let model = shipped(name);
        let hand = pus_hand_statics(model);
        let engine = static_forces(model);
        for i in 0..6 {
            assert!(
                (hand[i] - expected[i]).abs() < 1e-6,
                "{name} leg {}: {}",
                i + 1,
                hand[i]
            );
            assert!((engine[i] - hand[i]).abs() < 1e-9, "{name} leg {}", i + 1);
        }
    }
}

proptest! {
    #![proptest_config(config(512))]

    /// Both derivations are exact; the bound covers round-off in sums of
    /// terms up to ~1e4 N.
    #[test]
    fn newton_euler_equals_lagrange((k, x) in machine_pose(), u in task_vector(1.0, 1.0), w in task_vector(1.0, 1.0)) {
        let model = &machines()[k].model;
        let (xd, xdd) = (scaled(k, &u, 1.0), scaled(k, &w, 10.0));
        let mut data = model.make_data();
        inverse_position(model, &mut data, &x).unwrap();
        let ne = *newton_euler::generalized_force(model, &mut data, &xd, &xdd);
        let la = lagrange::generalized_force(model, &mut data, &xd, &xdd);
        prop_assert!(rel_err(&la, &ne) < 1e-9, "{}: NE {ne} LA {la}", model.name());
    }

    /// The regressor is the same equations in another arrangement, friction
    /// (Coulomb, Stribeck, viscous) included.
    #[test]
    fn regressor_times_params_equals_inverse_dynamics((k, x) in machine_pose(), u in task_vector(1.0, 1.0), w in task_vector(1.0, 1.0)) {
        let model = &machines()[k].model;
        let (xd, xdd) = (scaled(k, &u, 1.0), scaled(k, &w, 10.0));
        let mut data = model.make_data();
        let zero = TaskVector::zeros();
        let f = *dynamics::inverse(model, &mut data, &x, &xd, &xdd, &zero, FrictionMode::Included).unwrap();
        let jtf = data.jacobian.transpose() * f;
        let yp = *regressor::regressor(model, &mut data, &xd, &xdd) * regressor::parameters(model);
        prop_assert!(rel_err(&yp, &jtf) < 1e-9, "{}: Yp {yp} JtF {jtf}", model.name());
        // the columns past the model's layout are zero
        let n = model.layout().len();
        prop_assert!(data.regressor.columns(n, regressor::MAX_PARAMETERS - n).amax() == 0.0);
    }

    /// Forward dynamics of inverse-dynamics forces gives back the acceleration.
    #[test]
    fn forward_inverts_inverse_dynamics((k, x) in machine_pose(), u in task_vector(1.0, 1.0), v in task_vector(1.0, 1.0), w in task_vector(500.0, 200.0)) {
        let model = &machines()[k].model;
        let (xd, xdd) = (scaled(k, &u, 1.0), scaled(k, &v, 10.0));
        let mut data = model.make_data();
        let f = *dynamics::inverse(model, &mut data, &x, &xd, &xdd, &w, FrictionMode::Included).unwrap();
        let acc = *dynamics::forward(model, &mut data, &x, &xd, &f, &w, FrictionMode::Included).unwrap();
        prop_assert!(rel_err(&acc, &xdd) < 1e-9, "{}: {acc} vs {xdd}", model.name());
    }

    /// The generalized force is affine in ẍ with slope M: the mass matrix
    /// built from the legs' effective inertias equals the differences of
    /// Newton-Euler at unit accelerations (exact up to round-off), and it is
    /// symmetric positive definite.
    #[test]
    fn mass_matrix_is_the_acceleration_derivative_of_newton_euler((k, x) in machine_pose(), u in task_vector(1.0, 1.0)) {
        let model = &machines()[k].model;
        let xd = scaled(k, &u, 1.0);
        let mut data = model.make_data();
        inverse_position(model, &mut data, &x).unwrap();
        let q0 = *newton_euler::generalized_force(model, &mut data, &xd, &TaskVector::zeros());
        let mut columns = Matrix6::zeros();
        for j in 0..6 {
            let e = TaskVector::from_fn(|r, _| if r == j { 1.0 } else { 0.0 });
            let qj = *newton_euler::generalized_force(model, &mut data, &xd, &e);
            columns.set_column(j, &(qj - q0));
        }
        let mm = *dynamics::mass_matrix(model, &mut data);
        let scale = mm.amax();
        prop_assert!((columns - mm).amax() < 1e-10 * scale, "{}: {columns} vs {mm}", model.name());
        prop_assert!((mm - mm.transpose()).amax() < 1e-12 * scale);
        prop_assert!(mm.cholesky().is_some());
    }
}

/// Wu & Gu's payload vector `[m, Ixx, Iyy, Izz, m·r_z, m·r_z²]` (inertia about
/// the centre of mass) is expressible in the regressor: `Y_a·p_a` equals the
/// platform columns of `Y·p`. Their `m·r_z²` column is the sum of the `Ixx`
/// and `Iyy` columns, which is why it cannot be identified apart from them.
#[test]
fn wu_gu_payload_parameters_are_expressible() {
    let model = common::flight_sim();
    let mut data = model.make_data();
    let x = hexapod_core::Pose::from_rpy(
        Vector3::new(0.05, -0.02, 1.04),
        Vector3::new(0.1, -0.15, 0.2),
    );
    let xd = TaskVector::new(0.2, -0.1, 0.3, 0.5, -0.4, 0.6);
    let xdd = TaskVector::new(1.5, -2.0, 0.7, 3.0, 2.0, -1.0);
    inverse_position(&model, &mut data, &x).unwrap();
    regressor::regressor(&model, &mut data, &xd, &xdd);
    let ya = regressor::wu_gu_payload_regressor(&data);
    let (m, rz) = (45.2, 0.25);
    let pa = Vector6::new(m, 11.9, 12.6, 11.3, m * rz, m * rz * rz);
    let p = regressor::parameters(&model);
    let platform = data.regressor.columns(0, 10) * p.rows(0, 10);
    assert!(
        rel_err(&(ya * pa), &platform) < 1e-12,
        "{} vs {platform}",
        ya * pa
    );
    let dependent = ya.column(5) - ya.column(1) - ya.column(2);
    assert!(dependent.amax() < 1e-12);
}

/// Each kind declares its own block: the flight simulator's layout has six
/// parameters per leg (64 in all), the PUS machines five (58), named by kind.
#[test]
fn parameter_layout_follows_the_kinds_of_leg() {
    for (name, len, first_leg_name) in [
        ("flight-sim-6-3.toml", 64, "leg1_upper_mass_kg"),
        ("hexaslide.toml", 58, "leg1_slider_mass_kg"),
    ] {
        let model = shipped(name);
        let names = regressor::parameter_names(model);
        assert_eq!(model.layout().len(), len, "{name}");
        assert_eq!(names.len(), len);
        assert_eq!(names[10], first_leg_name);
        assert_eq!(names[model.layout().coulomb(0)], "leg1_coulomb_n");
        assert_eq!(names[model.layout().viscous(5)], "leg6_viscous_n_s_m");
    }
    // the HexaSlide's Stribeck excess is fs − fc = 30 N
    let model = shipped("hexaslide.toml");
    let p = regressor::parameters(model);
    assert!((p[model.layout().stribeck(2)] - 30.0).abs() < 1e-12);
}

/// A payload change gives a new validated model whose static forces grow by
/// the added weight shared over the legs.
#[test]
fn heavier_payload_raises_static_forces_by_its_weight() {
    let model = common::flight_sim();
    let mut heavy = *model.platform();
    heavy.mass_kg += 60.0;
    let heavier = model.with_platform(heavy).unwrap();
    let f0 = static_forces(&model);
    let f1 = static_forces(&heavier);
    // a centred weight splits equally; each leg carries weight/6 along z
    let mut d0 = model.make_data();
    inverse_position(&model, &mut d0, model.home()).unwrap();
    let uz = d0.legs[0].axis_b.z;
    let expected = 60.0 * 9.81 / (6.0 * uz);
    assert!(((f1 - f0).amax() - expected).abs() < 1e-9);
    assert!(((f1 - f0).amin() - expected).abs() < 1e-9);
    let bad = hexapod_core::model::RigidInertia {
        mass_kg: -1.0,
        ..heavy
    };
    assert!(model
        .with_platform(bad)
        .unwrap_err()
        .to_string()
        .contains("platform.mass_kg"));
}

/// A pose a leg cannot reach and a wrench the legs cannot hold are typed
/// errors of the dynamics, not NaN forces.
#[test]
fn dynamics_failures_are_typed() {
    use hexapod_core::DynamicsError;
    let model = shipped("hexaslide.toml");
    let mut data = model.make_data();
    let zero = TaskVector::zeros();
    let far = hexapod_core::Pose::from_rpy(Vector3::new(0.0, 0.0, 1.5), Vector3::zeros());
    let err = dynamics::static_forces(model, &mut data, &far).unwrap_err();
    assert!(matches!(err, DynamicsError::Kinematics(_)), "{err:?}");
    let huge = TaskVector::repeat(1e308);
    let err = dynamics::forward(
        model,
        &mut data,
        model.home(),
        &zero,
        &huge,
        &huge,
        FrictionMode::Excluded,
    )
    .unwrap_err();
    assert!(matches!(err, DynamicsError::Overflow), "{err:?}");
}

proptest! {
    #![proptest_config(config(256))]

    /// `d/dt Π + Ñ` along a motion equals the Newton-Euler generalized force:
    /// central differences of `Π` along x(t) = x ⊕ (tẋ + ½t²ẍ), whose twist is
    /// ẋ + tẍ, with h = 1e-5 (truncation ~h², round-off ~1e-16/h ≈ 1e-11 of Π).
    #[test]
    fn momentum_form_matches_newton_euler((k, x) in machine_pose(), u in task_vector(1.0, 1.0), w in task_vector(1.0, 1.0)) {
        use hexapod_core::dynamics::momentum;
        let model = &machines()[k].model;
        let (xd, xdd) = (scaled(k, &u, 1.0), scaled(k, &w, 10.0));
        let mut data = model.make_data();
        let h = 1e-5;
        let mut pi_at = |t: f64| {
            inverse_position(model, &mut data, &x.perturbed(&(xd * t + xdd * (0.5 * t * t)))).unwrap();
            momentum::momentum(model, &mut data, &(xd + xdd * t)).momentum
        };
        let dpi = (pi_at(h) - pi_at(-h)) / (2.0 * h);
        inverse_position(model, &mut data, &x).unwrap();
        let rest = momentum::momentum(model, &mut data, &xd).rest;
        let q = *newton_euler::generalized_force(model, &mut data, &xd, &xdd);
        prop_assert!(rel_err(&(dpi + rest), &q) < 1e-6, "{}: {} vs {q}", model.name(), dpi + rest);
        // and Π is M·ẋ
        hexapod_core::dynamics::mass_matrix(model, &mut data);
        let pi = momentum::momentum(model, &mut data, &xd).momentum;
        prop_assert!(rel_err(&pi, &(data.mass_matrix * xd)) < 1e-12);
    }
}
