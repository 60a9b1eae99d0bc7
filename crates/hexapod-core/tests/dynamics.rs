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
