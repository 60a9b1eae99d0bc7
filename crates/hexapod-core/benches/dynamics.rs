//! Per-call cost of inverse and forward dynamics, the regressor and both
//! derivations on every shipped model (each includes the kinematics it needs).

#![allow(missing_docs)] // criterion_group! generates an undocumented pub fn

use criterion::{criterion_group, criterion_main, Criterion};
use hexapod_core::dynamics::{self, lagrange, newton_euler, regressor, FrictionMode};
use hexapod_core::{kinematics, TaskVector};
use std::hint::black_box;

#[path = "support/machines.rs"]
mod machines;

fn bench(c: &mut Criterion) {
    for (model, offset, xd) in machines::machines() {
        let name = model.name().to_string();
        let mut data = model.make_data();
        let pose = model.home().perturbed(&offset);
        let xdd = xd * 5.0;
        let w = TaskVector::new(100.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let f =
            *dynamics::static_forces(&model, &mut data, &pose).unwrap() + TaskVector::repeat(20.0);

        c.bench_function(&format!("inverse_dynamics/{name}"), |b| {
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
                .unwrap()
            })
        });
        c.bench_function(&format!("forward_dynamics/{name}"), |b| {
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
                .unwrap()
            })
        });
        c.bench_function(&format!("regressor/{name}"), |b| {
            b.iter(|| {
                kinematics::inverse_position(&model, &mut data, black_box(&pose)).unwrap();
                regressor::regressor(&model, &mut data, black_box(&xd), black_box(&xdd))[(0, 0)]
            })
        });
        c.bench_function(&format!("newton_euler_generalized_force/{name}"), |b| {
            b.iter(|| {
                kinematics::inverse_position(&model, &mut data, black_box(&pose)).unwrap();
                *newton_euler::generalized_force(&model, &mut data, black_box(&xd), black_box(&xdd))
            })
        });
        c.bench_function(&format!("lagrange_cross_check/{name}"), |b| {
            b.iter(|| {
                kinematics::inverse_position(&model, &mut data, black_box(&pose)).unwrap();
                lagrange::generalized_force(&model, &mut data, black_box(&xd), black_box(&xdd))
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
