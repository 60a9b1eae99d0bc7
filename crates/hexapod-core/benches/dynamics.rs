//! Per-call cost of inverse and forward dynamics and of the regressor on the
//! flight-simulator model (each includes the kinematics it needs).

#![allow(missing_docs)] // criterion_group! generates an undocumented pub fn

use criterion::{criterion_group, criterion_main, Criterion};
use hexapod_core::dynamics::{self, lagrange, newton_euler, regressor, FrictionMode};
use hexapod_core::kinematics;
use hexapod_core::{Model, Pose, TaskVector};
use nalgebra::Vector3;
use std::hint::black_box;

fn model() -> Model {
    Model::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/flight-sim-6-3.toml"
    ))
    .unwrap()
}

fn bench(c: &mut Criterion) {
    let model = model();
    let mut data = model.make_data();
    let pose = Pose::from_rpy(
        Vector3::new(0.03, -0.02, 1.05),
        Vector3::new(0.05, -0.04, 0.1),
    );
    let xd = TaskVector::new(0.3, -0.2, 0.1, 0.5, -0.4, 0.3);
    let xdd = TaskVector::new(2.0, 1.0, -0.5, 3.0, -2.0, 1.0);
    let w = TaskVector::new(500.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let f = TaskVector::repeat(150.0);

    c.bench_function("inverse_dynamics", |b| {
        b.iter(|| {
            *dynamics::inverse(
                &model,
                &mut data,
                black_box(&pose),
                black_box(&xd),
                black_box(&xdd),
                &w,
                FrictionMode::Included,
            )
        })
    });
    c.bench_function("forward_dynamics", |b| {
        b.iter(|| {
            *dynamics::forward(
                &model,
                &mut data,
                black_box(&pose),
                black_box(&xd),
                black_box(&f),
                &w,
                FrictionMode::Included,
            )
        })
    });
    c.bench_function("regressor", |b| {
        b.iter(|| {
            kinematics::inverse_position(&model, &mut data, black_box(&pose));
            regressor::regressor(&model, &mut data, black_box(&xd), black_box(&xdd))[(0, 0)]
        })
    });
    c.bench_function("newton_euler_generalized_force", |b| {
        b.iter(|| {
            kinematics::inverse_position(&model, &mut data, black_box(&pose));
            *newton_euler::generalized_force(&model, &mut data, black_box(&xd), black_box(&xdd))
        })
    });
    c.bench_function("lagrange_cross_check", |b| {
        b.iter(|| {
            kinematics::inverse_position(&model, &mut data, black_box(&pose));
            lagrange::generalized_force(&model, &mut data, black_box(&xd), black_box(&xdd))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
