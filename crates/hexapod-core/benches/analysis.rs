//! Design analysis on every shipped model, from home: travel along one axis
//! and along all six, the worst-case forces over an acceleration box (and
//! with a box of twists), the constant-orientation volume to 1e-4 (all
//! pieces, and the piece that holds home), the largest cube and tilt cone,
//! the orientation workspace, and the force envelope over 10⁶ feasible
//! positions (all cores).

#![allow(missing_docs)] // criterion_group! generates an undocumented pub fn

use criterion::{criterion_group, criterion_main, Criterion};
use hexapod_core::analysis::region::{largest_cube, largest_tilt_cone, orientation_workspace};
use hexapod_core::analysis::sizing::{envelope, force_bounds, peak_forces};
use hexapod_core::analysis::travel::{travel, Axis};
use hexapod_core::analysis::volume::{connected_volume, feasible_bounds, volume};
use hexapod_core::analysis::{home_sign, limit_at};
use hexapod_core::{Pose, TaskVector};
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
        let twists = TaskVector::new(0.5, 0.5, 0.5, 0.5, 0.5, 0.5);
        c.bench_function(&format!("force_bounds_velocity_box/{name}"), |b| {
            b.iter(|| {
                black_box(force_bounds(
                    &model,
                    &mut data,
                    &home,
                    (&TaskVector::zeros(), &twists),
                    (&TaskVector::zeros(), &half),
                ))
            })
        });
    }
}

/// The slower analyses, ten samples each.
fn slow(c: &mut Criterion) {
    let mut group = c.benchmark_group("workspace");
    group.sample_size(10);
    for (model, _, _) in machines::machines() {
        let name = model.name().to_string();
        let mut data = model.make_data();
        let home = *model.home();
        group.bench_function(format!("volume_1e-4/{name}"), |b| {
            b.iter(|| black_box(volume(&model, &mut data, &home.rotation, 1e-4)))
        });
        group.bench_function(format!("connected_volume_1e-4/{name}"), |b| {
            b.iter(|| black_box(connected_volume(&model, &mut data, &home, 1e-4)))
        });
        group.bench_function(format!("largest_cube/{name}"), |b| {
            b.iter(|| black_box(largest_cube(&model, &mut data, &home, 25)))
        });
        group.bench_function(format!("largest_tilt_cone/{name}"), |b| {
            b.iter(|| black_box(largest_tilt_cone(&model, &mut data, &home)))
        });
        let torsions: Vec<f64> = (-3..=3).map(|k| (10.0 * k as f64).to_radians()).collect();
        group.bench_function(format!("orientation_workspace_7x72/{name}"), |b| {
            b.iter(|| {
                black_box(orientation_workspace(
                    &model, &mut data, &home, &torsions, 72,
                ))
            })
        });
        // about 10⁶ feasible positions of a grid over the feasible box
        let bx = feasible_bounds(&model, &mut data, &home.rotation, 48).unwrap();
        let sign = home_sign(&model, &mut data);
        let feasible =
            |d: &mut hexapod_core::Data, p: &Pose| limit_at(&model, d, p, sign).is_none();
        let mut poses = Vec::new();
        let mut n = 40;
        loop {
            poses.clear();
            for k in 0..n * n * n {
                let f = |i: usize, a: usize| {
                    (i as f64 + 0.5) / n as f64 * (bx.max[a] - bx.min[a]) + bx.min[a]
                };
                let p = Pose {
                    position_m: nalgebra::Vector3::new(
                        f(k % n, 0),
                        f((k / n) % n, 1),
                        f(k / (n * n), 2),
                    ),
                    rotation: home.rotation,
                };
                if feasible(&mut data, &p) {
                    poses.push(p);
                }
            }
            if poses.len() >= 1_000_000 {
                poses.truncate(1_000_000);
                break;
            }
            n = (n as f64 * (1e6 / poses.len().max(1) as f64).cbrt() * 1.02).ceil() as usize;
        }
        let half = TaskVector::new(5.0, 5.0, 5.0, 10.0, 10.0, 10.0);
        let threads = std::thread::available_parallelism().map_or(1, |c| c.get());
        let always = |_: &mut hexapod_core::Data, _: &Pose| true;
        group.bench_function(format!("envelope_1e6_feasible/{name}"), |b| {
            b.iter(|| {
                black_box(envelope(
                    &model,
                    &poses,
                    &half,
                    threads,
                    &always,
                    &std::sync::atomic::AtomicBool::new(false),
                ))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench, slow);
criterion_main!(benches);
