//! Shared helpers for the property tests: the shipped model and random motions
//! inside its workspace.
#![allow(dead_code)] // each test binary uses its own subset of these helpers

use std::sync::OnceLock;

use hexapod_core::kinematics::inverse_position;
use hexapod_core::{Model, Pose, TaskVector};
use nalgebra::Vector3;
use proptest::prelude::*;
use proptest::test_runner::{FileFailurePersistence, RngSeed};

/// The flight-simulator model shipped in `models/`.
pub fn flight_sim() -> Model {
    Model::load(model_path("flight-sim-6-3.toml")).expect("the shipped model is valid")
}

/// Path of a file in the workspace's `models/` folder.
pub fn model_path(name: &str) -> String {
    format!("{}/../../models/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// Poses in the reachable workspace of the flight simulator: within ±0.15 m
/// and ±0.25 rad of home, with every leg at least 1 cm inside its stroke.
pub fn pose() -> impl Strategy<Value = Pose> {
    (
        prop::array::uniform3(-0.15..0.15f64),
        prop::array::uniform3(-0.25..0.25f64),
    )
        .prop_map(|(p, r)| {
            Pose::from_rpy(
                Vector3::new(p[0], p[1], 1.0 + p[2]),
                Vector3::new(r[0], r[1], r[2]),
            )
        })
        .prop_filter("every leg 1 cm inside its stroke", reachable)
}

fn shared_model() -> &'static Model {
    static MODEL: OnceLock<Model> = OnceLock::new();
    MODEL.get_or_init(flight_sim)
}

/// Whether every leg of `x` is at least 1 cm inside its stroke.
pub fn reachable(x: &Pose) -> bool {
    let model = shared_model();
    let mut data = model.make_data();
    let q = *inverse_position(model, &mut data, x);
    model
        .legs()
        .iter()
        .enumerate()
        .all(|(i, leg)| q[i] > leg.stroke.min_m + 0.01 && q[i] < leg.stroke.max_m - 0.01)
}

/// Task-space vectors with linear parts up to `lin` and angular parts up to `ang`.
pub fn task_vector(lin: f64, ang: f64) -> impl Strategy<Value = TaskVector> {
    (
        prop::array::uniform3(-lin..lin),
        prop::array::uniform3(-ang..ang),
    )
        .prop_map(|(l, a)| TaskVector::new(l[0], l[1], l[2], a[0], a[1], a[2]))
}

/// proptest settings with a fixed seed, so every run sees the same cases.
pub fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(20_261_214),
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        ..ProptestConfig::default()
    }
}

/// Largest entry of `a − b` relative to the largest entry of `b` (at least 1).
pub fn rel_err(a: &TaskVector, b: &TaskVector) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
}
