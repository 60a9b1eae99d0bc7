//! One `step` of every controller of `scenarios/comparison-sine.toml` at a
//! state on Wu & Gu's sine: the per-tick cost of each law.

#![allow(missing_docs)] // criterion_group! generates an undocumented pub fn

use criterion::{criterion_group, criterion_main, Criterion};
use hexapod_control::{ControlInput, Measurement, Reference};
use hexapod_sim::Scenario;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/");
    let mut entries = Scenario::load(format!("{dir}comparison-sine.toml"))
        .unwrap()
        .controllers;
    let id = Scenario::load(format!("{dir}wu-gu-identification.toml")).unwrap();
    entries.extend(
        id.controllers
            .into_iter()
            .filter(|e| e.label.starts_with("ours")),
    );
    let s = Scenario::load(format!("{dir}comparison-sine.toml")).unwrap();
    let model = &s.model;
    let mut data = model.make_data();
    let (x, xd, xdd) = s.trajectory.evaluate(0.37);
    let reference = Reference::from_coordinates(model, &mut data, 0.37, &x, &xd, &xdd).unwrap();
    let (x, xd, xdd) = s.trajectory.evaluate(0.3705);
    let reference_mid =
        Reference::from_coordinates(model, &mut data, 0.3705, &x, &xd, &xdd).unwrap();
    // the platform slightly off the reference
    let pose = reference
        .pose
        .perturbed(&hexapod_core::TaskVector::repeat(2e-4));
    let twist = reference.twist * 0.99;
    hexapod_core::kinematics::inverse_position(model, &mut data, &pose).unwrap();
    let rates = *hexapod_core::kinematics::inverse_velocity(model, &mut data, &twist);
    let measured = Measurement {
        q_m: data.q_m,
        qd_m_s: rates,
        pose,
        twist,
    };
    let mut group = c.benchmark_group("controller_step");
    for entry in &entries {
        let mut controller = entry.build(model);
        let mut tick = 0u64;
        group.bench_function(entry.label.as_str(), |b| {
            b.iter(|| {
                tick += 1;
                let input = ControlInput {
                    time_s: 0.37 + tick as f64 * 1e-9,
                    period_s: 1e-3,
                    measured: black_box(&measured),
                    reference: &reference,
                    reference_mid: &reference_mid,
                    reference_ahead: &reference,
                };
                controller.step(&input)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
