//! Each causal cueing law at 100 Hz on two shipped signals, the whole run
//! (the lateral step's 20 s, the 1 Hz sine's 10 s), the law made afresh
//! for each: its cost per step is the run's time over its steps (named in
//! the bench). The MPC's is what the 2 ms target is about
//! (`docs/motion-cueing.md`); the washouts' are the floor.

#![allow(missing_docs)] // criterion_group! generates an undocumented pub fn

use criterion::{criterion_group, criterion_main, Criterion};
use hexapod_cueing::law::CueingLaw;
use hexapod_cueing::mpc::{MpcCueing, MpcParams};
use hexapod_cueing::optimal::{OptimalParams, OptimalWashout};
use hexapod_cueing::washout::{ClassicalWashout, WashoutParams};
use hexapod_sim::Scenario;
use std::hint::black_box;

const H_S: f64 = 0.01;

/// A law made fresh for each run.
type Make<'a> = &'a dyn Fn() -> Box<dyn CueingLaw>;

fn bench(c: &mut Criterion) {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/");
    let mut group = c.benchmark_group("cueing");
    group.sample_size(10);
    for name in ["cueing-lateral-step", "cueing-sine-1hz"] {
        let s = Scenario::load(format!("{dir}{name}.toml")).unwrap();
        let signal = s.cueings[0].signal.clone();
        let steps = (s.duration_s / H_S).ceil() as usize;
        let inputs: Vec<_> = (0..steps).map(|k| signal.at(k as f64 * H_S)).collect();
        let model = &s.model;
        let laws: [(&str, Make); 3] = [
            ("classical_washout", &|| {
                Box::new(ClassicalWashout::new(WashoutParams::default(), H_S))
            }),
            ("optimal_washout", &|| {
                Box::new(OptimalWashout::new(OptimalParams::default(), H_S).unwrap())
            }),
            ("mpc", &|| {
                Box::new(
                    MpcCueing::new(model, MpcParams::default(), WashoutParams::default(), H_S)
                        .unwrap(),
                )
            }),
        ];
        for (law, make) in laws {
            group.bench_function(format!("{law}_{name}_{steps}_steps"), |b| {
                b.iter(|| {
                    let mut law = make();
                    for m in &inputs {
                        black_box(law.cue(&m.force_m_s2, &m.rate_rad_s));
                    }
                })
            });
        }
    }
    group.finish();
}

/// The safety layer alone, over the optimal washout's cues made before:
/// on the shipped 1 m/s² step (every cue passes: the cost of checking one)
/// and on that step scaled to 100 m/s² (1901 of 2001 cues governed).
fn safety(c: &mut Criterion) {
    use hexapod_cueing::safety::{SafetyLayer, SAFETY_MARGIN_M};
    use hexapod_cueing::signal::Signal;
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/");
    let s = Scenario::load(format!("{dir}cueing-step-1.toml")).unwrap();
    let model = &s.model;
    let mut group = c.benchmark_group("safety");
    group.sample_size(10);
    for amplitude in [1.0, 100.0] {
        let signal = Signal::Step {
            axis: 0,
            amplitude_m_s2: amplitude,
            at_s: 1.0,
        };
        let steps = (s.duration_s / H_S).ceil() as usize + 1;
        let mut law = OptimalWashout::new(OptimalParams::default(), H_S).unwrap();
        let cues: Vec<_> = (0..steps)
            .map(|k| {
                let m = signal.at(k as f64 * H_S);
                law.cue(&m.force_m_s2, &m.rate_rad_s)
            })
            .collect();
        group.bench_function(format!("step_{amplitude}_m_s2_{steps}_cues"), |b| {
            b.iter(|| {
                let mut layer = SafetyLayer::new(model, SAFETY_MARGIN_M, H_S).unwrap();
                let mut data = model.make_data();
                for cue in &cues {
                    black_box(layer.apply(model, &mut data, cue));
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench, safety);
criterion_main!(benches);
