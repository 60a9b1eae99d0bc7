//! The machines every benchmark runs on: the shipped models, each with a
//! representative displacement from home and a brisk twist.

use hexapod_core::{Model, TaskVector};

/// The shipped models with a representative displacement from home and a
/// brisk twist for each [m, rad; m/s, rad/s].
pub fn machines() -> Vec<(Model, TaskVector, TaskVector)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models");
    [
        ("flight-sim-6-3", 1.0, 0.3),
        ("hexaslide", 0.4, 0.1),
        ("hexaglide", 1.0, 0.3),
    ]
    .iter()
    .map(|(name, scale, speed)| {
        let model = Model::load(format!("{dir}/{name}.toml")).unwrap();
        let offset = TaskVector::new(0.03, -0.02, 0.05, 0.05, -0.04, 0.1) * *scale;
        let twist = TaskVector::new(1.0, -0.7, 0.3, 1.7, -1.3, 1.0) * *speed;
        (model, offset, twist)
    })
    .collect()
}
