//! Properties of the dynamics: two derivations agree, the regressor reproduces
//! them, inverse and forward dynamics invert each other, statics at home.

mod common;

use common::{config, flight_sim, pose, rel_err, task_vector};
use hexapod_core::dynamics::{self, lagrange, newton_euler, regressor, FrictionMode};
use hexapod_core::kinematics::inverse_position;
use hexapod_core::TaskVector;
use proptest::prelude::*;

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
    let model = flight_sim();
    let mut data = model.make_data();
    let zero = TaskVector::zeros();
    let home = *model.home();
    let f = *dynamics::inverse(
        &model,
        &mut data,
        &home,
        &zero,
        &zero,
        &zero,
        FrictionMode::Excluded,
    );

    // hand statics with the shipped model's figures
    let g0 = 9.81;
    let (m, m1, c1, m2, c2) = (45.2, 6.0, 0.30, 3.0, 0.25);
    let leg = nalgebra::Vector3::new(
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

proptest! {
    #![proptest_config(config(256))]

    /// Both derivations are exact; the bound covers round-off in sums of
    /// terms up to ~1e4 N.
    #[test]
    fn newton_euler_equals_lagrange(x in pose(), xd in task_vector(1.0, 2.0), xdd in task_vector(10.0, 20.0)) {
        let model = flight_sim();
        let mut data = model.make_data();
        inverse_position(&model, &mut data, &x);
        let ne = *newton_euler::generalized_force(&model, &mut data, &xd, &xdd);
        let la = lagrange::generalized_force(&model, &mut data, &xd, &xdd);
        prop_assert!(rel_err(&la, &ne) < 1e-9, "NE {ne} LA {la}");
    }

    /// The regressor is the same equations in another arrangement.
    #[test]
    fn regressor_times_params_equals_inverse_dynamics(x in pose(), xd in task_vector(1.0, 2.0), xdd in task_vector(10.0, 20.0)) {
        let model = flight_sim();
        let mut data = model.make_data();
        let zero = TaskVector::zeros();
        let f = *dynamics::inverse(&model, &mut data, &x, &xd, &xdd, &zero, FrictionMode::Included);
        let jtf = data.jacobian.transpose() * f;
        let yp = *regressor::regressor(&model, &mut data, &xd, &xdd) * regressor::parameters(&model);
        prop_assert!(rel_err(&yp, &jtf) < 1e-9, "Yp {yp} JtF {jtf}");
    }

    /// Forward dynamics of inverse-dynamics forces gives back the acceleration.
    #[test]
    fn forward_inverts_inverse_dynamics(x in pose(), xd in task_vector(1.0, 2.0), xdd in task_vector(10.0, 20.0), w in task_vector(500.0, 200.0)) {
        let model = flight_sim();
        let mut data = model.make_data();
        let f = *dynamics::inverse(&model, &mut data, &x, &xd, &xdd, &w, FrictionMode::Included);
        let acc = *dynamics::forward(&model, &mut data, &x, &xd, &f, &w, FrictionMode::Included);
        prop_assert!(rel_err(&acc, &xdd) < 1e-9, "{acc} vs {xdd}");
    }
}

/// Wu & Gu's payload vector `[m, Ixx, Iyy, Izz, m·r_z, m·r_z²]` (inertia about
/// the centre of mass) is expressible in the regressor: `Y_a·p_a` equals the
/// platform columns of `Y·p`. Their `m·r_z²` column is the sum of the `Ixx`
/// and `Iyy` columns, which is why it cannot be identified apart from them.
#[test]
fn wu_gu_payload_parameters_are_expressible() {
    let model = flight_sim();
    let mut data = model.make_data();
    let x = hexapod_core::Pose::from_rpy(
        nalgebra::Vector3::new(0.05, -0.02, 1.04),
        nalgebra::Vector3::new(0.1, -0.15, 0.2),
    );
    let xd = TaskVector::new(0.2, -0.1, 0.3, 0.5, -0.4, 0.6);
    let xdd = TaskVector::new(1.5, -2.0, 0.7, 3.0, 2.0, -1.0);
    inverse_position(&model, &mut data, &x);
    regressor::regressor(&model, &mut data, &xd, &xdd);
    let ya = regressor::wu_gu_payload_regressor(&data);
    let (m, rz) = (45.2, 0.25);
    let pa = nalgebra::Vector6::new(m, 11.9, 12.6, 11.3, m * rz, m * rz * rz);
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

/// A payload change gives a new validated model whose static forces grow by
/// the added weight shared over the legs.
#[test]
fn heavier_payload_raises_static_forces_by_its_weight() {
    let model = flight_sim();
    let mut heavy = *model.platform();
    heavy.mass_kg += 60.0;
    let heavier = model.with_platform(heavy).unwrap();
    let zero = TaskVector::zeros();
    let home = *model.home();
    let mut d0 = model.make_data();
    let mut d1 = heavier.make_data();
    let f0 = *dynamics::inverse(
        &model,
        &mut d0,
        &home,
        &zero,
        &zero,
        &zero,
        FrictionMode::Excluded,
    );
    let f1 = *dynamics::inverse(
        &heavier,
        &mut d1,
        &home,
        &zero,
        &zero,
        &zero,
        FrictionMode::Excluded,
    );
    // a centred weight splits equally; each leg carries weight/6 along z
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

proptest! {
    #![proptest_config(config(128))]

    /// `d/dt Π + Ñ` along a motion equals the Newton-Euler generalized force:
    /// central differences of `Π` along x(t) = x ⊕ (tẋ + ½t²ẍ), whose twist is
    /// ẋ + tẍ, with h = 1e-5 (truncation ~h², round-off ~1e-16/h ≈ 1e-11 of Π).
    #[test]
    fn momentum_form_matches_newton_euler(x in pose(), xd in task_vector(1.0, 2.0), xdd in task_vector(10.0, 20.0)) {
        use hexapod_core::dynamics::momentum;
        let model = flight_sim();
        let mut data = model.make_data();
        let h = 1e-5;
        let mut pi_at = |t: f64| {
            inverse_position(&model, &mut data, &x.perturbed(&(xd * t + xdd * (0.5 * t * t))));
            momentum::momentum(&model, &mut data, &(xd + xdd * t)).momentum
        };
        let dpi = (pi_at(h) - pi_at(-h)) / (2.0 * h);
        inverse_position(&model, &mut data, &x);
        let rest = momentum::momentum(&model, &mut data, &xd).rest;
        let q = *newton_euler::generalized_force(&model, &mut data, &xd, &xdd);
        prop_assert!(rel_err(&(dpi + rest), &q) < 1e-6, "{} vs {q}", dpi + rest);
        // and Π is M·ẋ
        hexapod_core::dynamics::mass_matrix(&model, &mut data);
        let pi = momentum::momentum(&model, &mut data, &xd).momentum;
        prop_assert!(rel_err(&pi, &(data.mass_matrix * xd)) < 1e-12);
    }
}
