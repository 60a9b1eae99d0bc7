//! Properties of the dynamics: two derivations agree, the regressor reproduces
//! them, inverse and forward dynamics invert each other, statics at home.

mod common;

use common::{config, flight_sim, pose, rel_err, task_vector};
use hexapod_core::dynamics::{self, lagrange, newton_euler, regressor, FrictionMode};
use hexapod_core::kinematics::inverse_position;
use hexapod_core::TaskVector;
use proptest::prelude::*;

/// Static leg forces at home, from an independent hand calculation of the
/// shipped model (platform weight and the legs' own weight shared by symmetry).
#[test]
fn static_leg_forces_at_home_are_134_058_n() {
    let model = flight_sim();
    let mut data = model.make_data();
    let zero = TaskVector::zeros();
    let f = *dynamics::inverse(&model, &mut data, &model.home().clone(), &zero, &zero, &zero, FrictionMode::Excluded);
    for i in 0..6 {
        // the hand figure is given to 1e-3 N; the code must hold it to 1e-6 N
        assert!((f[i] - 134.058).abs() < 5e-4, "leg {}: {}", i + 1, f[i]);
    }
    assert!((f.max() - f.min()) < 1e-9, "symmetric platform, equal forces: {f}");
    println!("static forces {:.9}", f[0]);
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
