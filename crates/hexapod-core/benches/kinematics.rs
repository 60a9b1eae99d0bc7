//! Per-call cost of inverse kinematics (with the Jacobian) and warm-started
//! forward kinematics on the flight-simulator model.

#![allow(missing_docs)] // criterion_group! generates an undocumented pub fn

use criterion::{criterion_group, criterion_main, Criterion};
use hexapod_core::kinematics::{self, FkOptions};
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

    c.bench_function("ik_with_jacobian", |b| {
        b.iter(|| *kinematics::inverse_position(&model, &mut data, black_box(&pose)))
    });

    // warm start: the previous control tick's pose, 1 ms earlier along a brisk motion
    let q = *kinematics::inverse_position(&model, &mut data, &pose);
    let previous = pose.perturbed(&(xd * -1e-3));
    let options = FkOptions {
        tolerance_m: 1e-12,
        max_iterations: 30,
    };
    c.bench_function("fk_warm_start_1e-12", |b| {
        b.iter(|| {
            kinematics::forward(
                &model,
                &mut data,
                black_box(&q),
                black_box(&previous),
                &options,
            )
            .unwrap()
        })
    });
    let sol = kinematics::forward(&model, &mut data, &q, &previous, &options).unwrap();
    println!(
        "fk warm start: {} iterations, residual {:.1e} m",
        sol.iterations, sol.residual_m
    );

    c.bench_function("fk_cold_start_1e-12", |b| {
        b.iter(|| {
            kinematics::forward(&model, &mut data, black_box(&q), model.home(), &options).unwrap()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
