//! Shared helpers for the property tests: the shipped models and random
//! motions inside their workspaces.
#![allow(dead_code)] // each test binary uses its own subset of these helpers

use std::sync::OnceLock;

use hexapod_core::kinematics::inverse_position;
use hexapod_core::{Model, Pose, TaskVector};
use nalgebra::Vector3;
use proptest::prelude::*;
use proptest::test_runner::{FileFailurePersistence, RngSeed};

/// A shipped model and how far from home its property tests go.
pub struct Machine {
    /// The model.
    pub model: Model,
    /// Largest translation from home per axis [m].
    pub reach_m: f64,
    /// Largest Euler angle from home per axis [rad].
    pub reach_rad: f64,
    /// Scale of the test velocities [m/s] (angular ones are this ×2 rad/s per m/s).
    pub speed_m_s: f64,
}

/// The models shipped in `models/`: the flight simulator (UPS), the
/// HexaSlide and both Hexaglides (PUS).
pub const SHIPPED: [&str; 4] = [
    "flight-sim-6-3.toml",
    "hexaslide.toml",
    "hexaglide.toml",
    "hexaglide-rigid.toml",
];

/// Every shipped model, loaded once per test binary.
pub fn machines() -> &'static [Machine] {
    static MACHINES: OnceLock<Vec<Machine>> = OnceLock::new();
    MACHINES.get_or_init(|| {
        SHIPPED
            .iter()
            .map(|name| {
                let model = Model::load(model_path(name)).expect("the shipped models are valid");
                let (reach_m, reach_rad, speed_m_s) = match *name {
                    "flight-sim-6-3.toml" => (0.15, 0.25, 1.0),
                    "hexaslide.toml" => (0.08, 0.15, 0.3),
                    _ => (0.15, 0.15, 1.0),
                };
                Machine {
                    model,
                    reach_m,
                    reach_rad,
                    speed_m_s,
                }
            })
            .collect()
    })
}

/// The flight-simulator model shipped in `models/`.
pub fn flight_sim() -> Model {
    machines()[0].model.clone()
}

/// A shipped model by file name.
pub fn shipped(name: &str) -> &'static Model {
    let k = SHIPPED
        .iter()
        .position(|n| *n == name)
        .expect("a shipped model");
    &machines()[k].model
}

/// Path of a file in the workspace's `models/` folder.
pub fn model_path(name: &str) -> String {
    format!("{}/../../models/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// A machine (its index in [`machines`]) and a pose in its reachable
/// workspace: within its reach of home, every leg able to get there with a
/// margin (1 cm inside its range, 3° beyond a PUS leg's singularity margin).
pub fn machine_pose() -> impl Strategy<Value = (usize, Pose)> {
    (
        0..SHIPPED.len(),
        prop::array::uniform3(-1.0..1.0f64),
        prop::array::uniform3(-1.0..1.0f64),
    )
        .prop_map(|(k, p, r)| {
            let m = &machines()[k];
            let home = m.model.home();
            let rpy = home.rpy_rad() + Vector3::from(r) * m.reach_rad;
            (
                k,
                Pose::from_rpy(home.position_m + Vector3::from(p) * m.reach_m, rpy),
            )
        })
        .prop_filter("every leg reaches with a margin", |(k, x)| {
            reachable(&machines()[*k].model, x)
        })
}

/// Whether every leg reaches `x` 1 cm inside its range and, for a PUS leg,
/// 3° further from the serial singularity than the model's margin.
pub fn reachable(model: &Model, x: &Pose) -> bool {
    let mut data = model.make_data();
    let Ok(q) = inverse_position(model, &mut data, x).copied() else {
        return false;
    };
    model.legs().iter().enumerate().all(|(i, leg)| {
        let margin_ok = match &leg.kind {
            hexapod_core::LegKind::Pus(p) => {
                data.legs[i].transmission.abs()
                    > (p.singularity_margin_rad + 3f64.to_radians()).sin()
            }
            hexapod_core::LegKind::Ups(_) => true,
        };
        margin_ok && q[i] > leg.range.min_m + 0.01 && q[i] < leg.range.max_m - 0.01
    })
}

/// Task-space vectors with linear parts up to `lin` and angular parts up to `ang`.
pub fn task_vector(lin: f64, ang: f64) -> impl Strategy<Value = TaskVector> {
    (
        prop::array::uniform3(-lin..lin),
        prop::array::uniform3(-ang..ang),
    )
        .prop_map(|(l, a)| TaskVector::new(l[0], l[1], l[2], a[0], a[1], a[2]))
}

/// Unit task-space vectors scaled per machine: `[v; ω]` up to `speed_m_s`
/// and `2·speed_m_s` rad/s, times `scale`.
pub fn scaled(k: usize, unit: &TaskVector, scale: f64) -> TaskVector {
    let s = machines()[k].speed_m_s * scale;
    TaskVector::new(
        unit[0] * s,
        unit[1] * s,
        unit[2] * s,
        unit[3] * 2.0 * s,
        unit[4] * 2.0 * s,
        unit[5] * 2.0 * s,
    )
}

/// proptest settings with a fixed seed, so every run sees the same cases.
pub fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(20_261_214),
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        max_global_rejects: 100_000,
        ..ProptestConfig::default()
    }
}

/// Largest entry of `a − b` relative to the largest entry of `b` (at least 1).
pub fn rel_err(a: &TaskVector, b: &TaskVector) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
}
