//! `[initial]`: where the plant starts, relative to the reference.

use nalgebra::Vector6;
use serde::Deserialize;

use crate::scenario::error::Ck;
use crate::scenario::ScenarioError;

/// `[initial]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialFile {
    /// Displacement from the reference at t = 0 `[x, y, z, roll, pitch, yaw]`
    /// [m, rad]; default zero (the plant starts on the reference).
    pub offset: [f64; 6],
    /// Start at rest instead of with the reference's velocity; default false.
    pub at_rest: bool,
}

impl InitialFile {
    /// The initial displacement [m, rad] in pose coordinates.
    pub(in crate::scenario) fn check(&self, ck: &Ck) -> Result<Vector6<f64>, ScenarioError> {
        ck.vector6("initial.offset", self.offset)
    }
}
