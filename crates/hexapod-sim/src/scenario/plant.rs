//! `[plant]` and `[sensors]`: the plant's payload phases and what the
//! sensors give.

use hexapod_core::model::RigidInertia;
use hexapod_core::Model;
use nalgebra::{Matrix3, Vector3};

use super::error::Ck;
use super::file::ScenarioFile;
use super::ScenarioError;
use crate::sensor::{PoseEstimate, SensorSpec, VelocityEstimate};

/// `[[plant.payload]]`: the plant's true model from time 0 and from each
/// payload's `at_s` on, in increasing order.
pub(super) fn payloads(
    ck: &Ck,
    file: &ScenarioFile,
    model: &Model,
) -> Result<Vec<(f64, Model)>, ScenarioError> {
    let mut phases = vec![(0.0, model.clone())];
    let mut last_t = -1.0;
    for (k, p) in file.plant.payload.iter().enumerate() {
        let key = format!("plant.payload[{k}]");
        let at = ck.non_negative(&format!("{key}.at_s"), p.at_s)?;
        if at <= last_t {
            return Err(ck.invalid(&format!("{key}.at_s"), at, "times in increasing order"));
        }
        last_t = at;
        let base = model.platform();
        let inertia = match p.inertia_kg_m2 {
            Some(d) => {
                let d = ck.array(&format!("{key}.inertia_kg_m2"), d)?;
                Matrix3::from_diagonal(&Vector3::from(d))
            }
            None => base.inertia_com_kg_m2,
        } * ck.positive(
            &format!("{key}.inertia_scale"),
            p.inertia_scale.unwrap_or(1.0),
        )?;
        let body = RigidInertia {
            mass_kg: p.mass_kg.unwrap_or(base.mass_kg),
            com_m: match p.com_m {
                Some(c) => Vector3::from(ck.array(&format!("{key}.com_m"), c)?),
                None => base.com_m,
            },
            inertia_com_kg_m2: inertia,
        };
        let true_model = model
            .with_platform(body)
            .map_err(|e| ck.invalid(&key, "a platform", &format!("a physical platform ({e})")))?;
        if at == 0.0 {
            phases[0] = (0.0, true_model);
        } else {
            phases.push((at, true_model));
        }
    }
    Ok(phases)
}

/// `[sensors]`: encoders, the rate estimate and the pose estimate.
pub(super) fn sensors(ck: &Ck, file: &ScenarioFile) -> Result<SensorSpec, ScenarioError> {
    let s = &file.sensors;
    let velocity = match s.velocity.as_deref().unwrap_or("ideal") {
        "ideal" => VelocityEstimate::Ideal,
        "difference" => VelocityEstimate::Difference,
        "filtered" => VelocityEstimate::Filtered {
            cutoff_hz: ck.positive(
                "sensors.velocity_cutoff_hz",
                s.velocity_cutoff_hz.unwrap_or(100.0),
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
    if !matches!(velocity, VelocityEstimate::Filtered { .. }) && s.velocity_cutoff_hz.is_some() {
        return Err(ck.invalid(
            "sensors.velocity_cutoff_hz",
            "given",
            "only with velocity = \"filtered\"",
        ));
    }
    let pose = match s.pose.as_deref().unwrap_or("ideal") {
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
        resolution_m: ck.non_negative(
            "sensors.encoder_resolution_m",
            s.encoder_resolution_m.unwrap_or(0.0),
        )?,
        noise_m: ck.non_negative("sensors.encoder_noise_m", s.encoder_noise_m.unwrap_or(0.0))?,
        velocity,
        pose,
    })
}
