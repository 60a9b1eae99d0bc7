//! The hot paths allocate nothing, on every shipped model: a counting global
//! allocator watches IK with the Jacobian, warm-started FK, both dynamics,
//! both derivations, the regressor, the momentum form and the energy terms
//! after a warm-up call.

mod common;

use hexapod_core::dynamics::{self, lagrange, momentum, newton_euler, regressor, FrictionMode};
use hexapod_core::kinematics::{self, FkOptions};
use hexapod_core::TaskVector;

#[path = "support/counting_allocator.rs"]
mod counting_allocator;

use counting_allocator::{count, SERIAL};

#[test]
fn hot_paths_allocate_nothing() {
    let _serial = SERIAL.lock().unwrap();
    for (k, m) in common::machines().iter().enumerate() {
        let model = &m.model;
        let mut data = model.make_data();
        let pose = model.home().perturbed(&common::scaled(
            k,
            &TaskVector::new(0.03, -0.02, 0.05, 0.05, -0.04, 0.1),
            1.0,
        ));
        let near = pose.perturbed(&TaskVector::repeat(1e-4));
        let xd = common::scaled(k, &TaskVector::new(0.1, -0.2, 0.05, 0.3, -0.1, 0.2), 1.0);
        let xdd = common::scaled(k, &TaskVector::new(1.0, 0.5, -0.3, 2.0, -1.0, 0.5), 1.0);
        let w = TaskVector::new(500.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let f = TaskVector::repeat(150.0);
        let options = FkOptions::default();
        let q = *kinematics::inverse_position(model, &mut data, &pose).unwrap();

        let mut all = || {
            kinematics::inverse(model, &mut data, &pose, &xd, &xdd).unwrap();
            kinematics::forward(model, &mut data, &q, &near, &options).unwrap();
            dynamics::inverse(
                model,
                &mut data,
                &pose,
                &xd,
                &xdd,
                &w,
                FrictionMode::Included,
            )
            .unwrap();
            dynamics::forward(model, &mut data, &pose, &xd, &f, &w, FrictionMode::Included)
                .unwrap();
            newton_euler::generalized_force(model, &mut data, &xd, &xdd);
            lagrange::generalized_force(model, &mut data, &xd, &xdd);
            regressor::regressor(model, &mut data, &xd, &xdd);
            momentum::momentum(model, &mut data, &xd);
            dynamics::kinetic_energy(model, &mut data, &xd);
            dynamics::potential_energy(model, &data);
            dynamics::power(model, &mut data, &xd, &f, &w, FrictionMode::Included);
            kinematics::condition_number(model, &data);
        };
        all(); // warm-up
        assert_eq!(count(&mut all), 0, "{}", model.name());
    }
    // the counter does see allocations
    assert!(count(|| drop(std::hint::black_box(vec![1u8; 16]))) >= 1);
}
