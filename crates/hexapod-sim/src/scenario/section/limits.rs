//! `[limits]`: errors and forces that stop a run.

use serde::Deserialize;

use crate::scenario::error::Ck;
use crate::scenario::{Limits, ScenarioError};

/// `[limits]`: each none, no limit.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LimitsFile {
    /// Stop when the position error exceeds this [m].
    pub max_position_error_m: Option<f64>,
    /// Stop when the orientation error exceeds this [rad].
    pub max_orientation_error_rad: Option<f64>,
    /// Stop when a commanded force exceeds this [N].
    pub max_force_n: Option<f64>,
}

impl LimitsFile {
    /// The limits, each positive where given.
    pub(in crate::scenario) fn check(&self, ck: &Ck) -> Result<Limits, ScenarioError> {
        let positive = |key: &str, v: Option<f64>| {
            v.map(|x| ck.positive(&format!("limits.{key}"), x))
                .transpose()
        };
        Ok(Limits {
            max_position_error_m: positive("max_position_error_m", self.max_position_error_m)?,
            max_orientation_error_rad: positive(
                "max_orientation_error_rad",
                self.max_orientation_error_rad,
            )?,
            max_force_n: positive("max_force_n", self.max_force_n)?,
        })
    }
}
