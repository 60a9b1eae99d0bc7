//! Ten seconds of the flight simulator under computed torque at 1 kHz on Wu &
//! Gu's sine (`scenarios/flight-sim-computed-torque-sine.toml`), recorded to
//! memory: the simulator's speed figure.

#![allow(missing_docs)] // criterion_group! generates an undocumented pub fn

use criterion::{criterion_group, criterion_main, Criterion};
use hexapod_sim::{run, MemorySink, Scenario};

fn bench(c: &mut Criterion) {
    let s = Scenario::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/flight-sim-computed-torque-sine.toml"
    ))
    .unwrap();
    let mut group = c.benchmark_group("simulate");
    group.sample_size(20);
    group.bench_function("computed_torque_sine_10s", |b| {
        b.iter(|| {
            let mut ctl = s.controller().build(&s.model);
            let mut sink = MemorySink::with_capacity(s.ticks());
            run(&s, ctl.as_mut(), &mut sink, &mut |_, _| {}).ticks
        })
    });
    group.finish();

    // one more run to show where the time goes
    let mut ctl = s.controller().build(&s.model);
    let mut sink = MemorySink::with_capacity(s.ticks());
    let out = run(&s, ctl.as_mut(), &mut sink, &mut |_, _| {});
    let steps = (out.ticks * s.substeps) as f64;
    println!(
        "loop {:.4} s, {:.0} RK4 steps/s; dynamics {:.4} s, controller {:.4} s, reference {:.4} s, sensors {:.4} s, recording {:.4} s",
        out.wall_time_s,
        steps / out.wall_time_s,
        out.timing.dynamics_s,
        out.timing.controller_s,
        out.timing.reference_s,
        out.timing.sensors_s,
        out.timing.recording_s
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
