//! Helpers shared by the controller tests.
#![allow(dead_code)] // each test binary uses its own subset

use hexapod_control::Measurement;
use hexapod_core::kinematics::{inverse_position, inverse_velocity};
use hexapod_core::{Model, Pose, TaskVector};

/// The flight-simulator model shipped in `models/`.
pub fn flight_sim() -> Model {
    Model::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/flight-sim-6-3.toml"
    ))
    .unwrap()
}

/// The HexaSlide model shipped in `models/`.
pub fn hexaslide() -> Model {
    Model::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/hexaslide.toml"
    ))
    .unwrap()
}

/// The Hexaglide model (lumped bars) shipped in `models/`.
pub fn hexaglide() -> Model {
    Model::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/hexaglide.toml"
    ))
    .unwrap()
}

/// What ideal sensors give of the state `pose`, `twist`.
pub fn measure(model: &Model, pose: Pose, twist: TaskVector) -> Measurement {
    let mut data = model.make_data();
    let q = *inverse_position(model, &mut data, &pose).unwrap();
    let qd = *inverse_velocity(model, &mut data, &twist);
    Measurement {
        q_m: q,
        qd_m_s: qd,
        pose,
        twist,
    }
}
