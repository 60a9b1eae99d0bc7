//! `[sensors]`: encoders, the rate estimate and the pose estimate.

use hexapod_core::Model;
use serde::Deserialize;

use crate::scenario::error::Ck;
use crate::scenario::ScenarioError;
use crate::sensor::{PoseEstimate, SensorSpec, VelocityEstimate};

/// The filtered rate estimate's cut-off when `velocity_cutoff_hz` is not
/// given [Hz]: a tenth of the 1 kHz control rate.
const DEFAULT_VELOCITY_CUTOFF_HZ: f64 = 100.0;

/// `[sensors]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorsFile {
    /// Encoder resolution [m]; 0: none.
    pub encoder_resolution_m: f64,
    /// Encoder noise standard deviation [m].
    pub encoder_noise_m: f64,
    /// `"ideal"`, `"difference"` or `"filtered"`.
    pub velocity: String,
    /// Cut-off of the filtered estimate [Hz]; only with `"filtered"`,
    /// none: [`DEFAULT_VELOCITY_CUTOFF_HZ`].
    pub velocity_cutoff_hz: Option<f64>,
    /// `"ideal"` or `"forward-kinematics"`.
    pub pose: String,
}

impl Default for SensorsFile {
    fn default() -> Self {
        SensorsFile {
            // ideal sensors: the plant's true joint positions, rates and pose
            encoder_resolution_m: 0.0,
            encoder_noise_m: 0.0,
            velocity: "ideal".to_string(),
            velocity_cutoff_hz: None,
            pose: "ideal".to_string(),
        }
    }
}

impl SensorsFile {
    /// What the sensors give the controller; an encoder must resolve the
    /// `model`'s strokes.
    pub(in crate::scenario) fn check(
        &self,
        ck: &Ck,
        model: &Model,
    ) -> Result<SensorSpec, ScenarioError> {
        let shortest_m = model.shortest_stroke().1.stroke_m();
        let resolution_m =
            ck.non_negative("sensors.encoder_resolution_m", self.encoder_resolution_m)?;
        let noise_m = ck.non_negative("sensors.encoder_noise_m", self.encoder_noise_m)?;
        for (key, value) in [
            ("sensors.encoder_resolution_m", resolution_m),
            ("sensors.encoder_noise_m", noise_m),
        ] {
            if value >= shortest_m {
                return Err(ck.invalid(
                    key,
                    value,
                    &format!("a value below the shortest stroke, {shortest_m} m"),
                ));
            }
        }
        let velocity = match self.velocity.as_str() {
            "ideal" => VelocityEstimate::Ideal,
            "difference" => VelocityEstimate::Difference,
            "filtered" => VelocityEstimate::Filtered {
                cutoff_hz: ck.positive(
                    "sensors.velocity_cutoff_hz",
                    self.velocity_cutoff_hz
                        .unwrap_or(DEFAULT_VELOCITY_CUTOFF_HZ),
                )?,
            },
            other => {
                return Err(ck.invalid(
                    "sensors.velocity",
                    format!("\"{other}\""),
                    "\"ideal\", \"difference\" or \"filtered\"",
                ))
            }
        };
        if !matches!(velocity, VelocityEstimate::Filtered { .. })
            && self.velocity_cutoff_hz.is_some()
        {
            return Err(ck.invalid(
                "sensors.velocity_cutoff_hz",
                "given",
                "only with velocity = \"filtered\"",
            ));
        }
        let pose = match self.pose.as_str() {
            "ideal" => PoseEstimate::Ideal,
            "forward-kinematics" => PoseEstimate::ForwardKinematics,
            other => {
                return Err(ck.invalid(
                    "sensors.pose",
                    format!("\"{other}\""),
                    "\"ideal\" or \"forward-kinematics\"",
                ))
            }
        };
        Ok(SensorSpec {
            resolution_m,
            noise_m,
            velocity,
            pose,
        })
    }
}
