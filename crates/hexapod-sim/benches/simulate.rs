//! Ten seconds of each machine under computed torque at 1 kHz, recorded to
//! memory: the flight simulator on Wu & Gu's sine (one RK4 step per tick),
//! the HexaSlide on its circle (ten substeps), the Hexaglide on its sines
//! (four); and the whole 25 s of Kim, Kim & Ryu's HexaSlide experiment under
//! the protected law, with 4 µm encoders, differenced rates and forward
//! kinematics of the readings every tick; and the 50 s of Honegger, Codourey
//! & Burdet's step-wise learning on both Hexaglides. The simulator's speed figures: per
//! run, and per RK4 step of the plant with the tick's controller, sensors and
//! reference shared among its substeps.

#![allow(missing_docs)] // criterion_group! generates an undocumented pub fn

use criterion::{criterion_group, criterion_main, Criterion};
use hexapod_sim::{run, MemorySink, Scenario};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("simulate");
    group.sample_size(20);
    for (name, label, controller) in [
        (
            "flight-sim-computed-torque-sine",
            "computed_torque_sine_10s",
            None,
        ),
        (
            "hexaslide-computed-torque-circle",
            "hexaslide_computed_torque_circle_10s",
            None,
        ),
        (
            "hexaglide-computed-torque-sine",
            "hexaglide_computed_torque_sine_10s",
            None,
        ),
        (
            "kim-hexaslide-circle",
            "kim_hexaslide_circle_protected_25s",
            Some("protected"),
        ),
        (
            "honegger-hexaglide-learning",
            "honegger_hexaglide_learning_13_parameters_50s",
            Some("13 parameters"),
        ),
        (
            "honegger-hexaglide-learning-rigid",
            "honegger_hexaglide_learning_rigid_14_parameters_50s",
            Some("14 parameters"),
        ),
    ] {
        let s = Scenario::load(format!(
            "{}/../../scenarios/{name}.toml",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap();
        let entry = match controller {
            Some(l) => s.controllers.iter().find(|e| e.label == l).unwrap(),
            None => s.controller(),
        };
        group.bench_function(label, |b| {
            b.iter(|| {
                let mut ctl = entry.build(&s.model);
                let mut sink = MemorySink::with_capacity(s.ticks());
                run(&s, entry, ctl.as_mut(), &mut sink, &mut |_, _| {}).ticks
            })
        });

        // one more run to show where the time goes
        let mut ctl = entry.build(&s.model);
        let mut sink = MemorySink::with_capacity(s.ticks());
        let out = run(&s, entry, ctl.as_mut(), &mut sink, &mut |_, _| {});
        let steps = (out.ticks * s.substeps) as f64;
        println!(
            "{name}: loop {:.4} s, {:.0} RK4 steps/s ({:.2} µs a step, the tick's work shared); \
             dynamics {:.4} s, controller {:.4} s, reference {:.4} s, sensors {:.4} s, recording {:.4} s",
            out.wall_time_s,
            steps / out.wall_time_s,
            out.wall_time_s / steps * 1e6,
            out.timing.dynamics_s,
            out.timing.controller_s,
            out.timing.reference_s,
            out.timing.sensors_s,
            out.timing.recording_s
        );
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
