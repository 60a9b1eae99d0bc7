//! Per-call cost of inverse kinematics (with the Jacobian) and of forward
//! kinematics, warm- and cold-started, on every shipped model.

#![allow(missing_docs)] // criterion_group! generates an undocumented pub fn

use criterion::{criterion_group, criterion_main, Criterion};
use hexapod_core::kinematics::{self, FkOptions};
use std::hint::black_box;

#[path = "support/machines.rs"]
mod machines;

fn bench(c: &mut Criterion) {
    for (model, offset, xd) in machines::machines() {
        let name = model.name().to_string();
        let mut data = model.make_data();
        let pose = model.home().perturbed(&offset);

        c.bench_function(&format!("ik_with_jacobian/{name}"), |b| {
            b.iter(|| *kinematics::inverse_position(&model, &mut data, black_box(&pose)).unwrap())
        });

        // warm start: the previous control tick's pose, 1 ms earlier along a brisk motion
        let q = *kinematics::inverse_position(&model, &mut data, &pose).unwrap();
        let previous = pose.perturbed(&(xd * -1e-3));
        let options = FkOptions {
            tolerance_m: 1e-12,
            max_iterations: 30,
        };
        c.bench_function(&format!("fk_warm_start_1e-12/{name}"), |b| {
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
            "{name}: fk warm start: {} iterations, residual {:.1e} m",
            sol.iterations, sol.residual_m
        );

        c.bench_function(&format!("fk_cold_start_1e-12/{name}"), |b| {
            b.iter(|| {
                kinematics::forward(&model, &mut data, black_box(&q), model.home(), &options)
                    .unwrap()
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
