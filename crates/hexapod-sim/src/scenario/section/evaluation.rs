//! `[evaluation]`: the part of the run that the joint-space and
//! forward-kinematics figures measure.

use serde::Deserialize;

use crate::scenario::error::Ck;
use crate::scenario::ScenarioError;

/// `[evaluation]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EvaluationFile {
    /// Start of the measured window [s]; default 0.
    pub from_s: f64,
    /// Its end (excluded) [s]; none: the end of the run.
    pub to_s: Option<f64>,
}

impl EvaluationFile {
    /// The window `[from, to)` [s] inside a run of `duration_s`.
    pub(in crate::scenario) fn check(
        &self,
        ck: &Ck,
        duration_s: f64,
    ) -> Result<(f64, f64), ScenarioError> {
        let from_s = ck.non_negative("evaluation.from_s", self.from_s)?;
        let to_s = ck.positive("evaluation.to_s", self.to_s.unwrap_or(duration_s))?;
        if from_s >= to_s || to_s > duration_s {
            return Err(ck.invalid(
                "evaluation",
                format!("[{from_s}, {to_s}) s"),
                &format!("a window with from_s < to_s ≤ duration_s = {duration_s} s"),
            ));
        }
        Ok((from_s, to_s))
    }
}
