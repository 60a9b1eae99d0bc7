//! Design analysis: travel along one axis and along all six from home, and
//! the worst-case forces over an acceleration box, on every shipped model.

#![allow(missing_docs)] // criterion_group! generates an undocumented pub fn

use criterion::{criterion_group, criterion_main, Criterion};
use hexapod_core::analysis::sizing::peak_forces;
use hexapod_core::analysis::travel::{travel, Axis};
use hexapod_core::TaskVector;
use std::hint::black_box;

#[path = "support/machines.rs"]
mod machines;

fn bench(c: &mut Criterion) {
    for (model, _, _) in machines::machines() {
        let name = model.name().to_string();
        let mut data = model.make_data();
        let home = *model.home();
        c.bench_function(&format!("travel_x/{name}"), |b| {
            b.iter(|| black_box(travel(&model, &mut data, &home, Axis::X)))
        });
        c.bench_function(&format!("travel_all_six/{name}"), |b| {
            b.iter(|| {
                for axis in Axis::ALL {
                    black_box(travel(&model, &mut data, &home, axis));
                }
            })
        });
        let half = TaskVector::new(5.0, 5.0, 5.0, 10.0, 10.0, 10.0);
        c.bench_function(&format!("peak_forces/{name}"), |b| {
            b.iter(|| {
                black_box(peak_forces(
                    &model,
                    &mut data,
                    &home,
                    &TaskVector::zeros(),
                    &TaskVector::zeros(),
                    &half,
                ))
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
