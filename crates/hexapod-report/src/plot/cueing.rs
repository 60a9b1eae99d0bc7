//! A cueing run: the perceived specific force and rate, vehicle and
//! platform.

use std::path::Path;

use hexapod_sim::{MemorySink, Summary};

use super::{grid, Panel};
use crate::ReportError;

/// A cueing run: what the pilot perceives of the specific force per axis
/// and of the angular velocity per axis, in the vehicle and on the platform
/// (the vestibular model's outputs, head frame), and how long each of the
/// law's steps took (the MPC's solve against its 10 ms period).
pub fn cueing(_sink: &MemorySink, path: &Path, summary: &Summary) -> Result<bool, ReportError> {
    let Some(c) = &summary.cueing_series else {
        return Ok(false);
    };
    let force = |i: usize, p: &[hexapod_cueing::perception::Perceived]| {
        p.iter().map(|x| x.force_m_s2[i]).collect::<Vec<f64>>()
    };
    let rate = |i: usize, p: &[hexapod_cueing::perception::Perceived]| {
        p.iter().map(|x| x.rate_rad_s[i]).collect::<Vec<f64>>()
    };
    let mut panels: Vec<Panel> = Vec::new();
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        panels.push((
            format!("perceived specific force, {axis}"),
            "f [m/s²]".to_string(),
            vec![
                ("vehicle".to_string(), force(i, &c.vehicle)),
                ("platform".to_string(), force(i, &c.platform)),
            ],
        ));
    }
    for (i, axis) in ["roll", "pitch", "yaw"].iter().enumerate() {
        panels.push((
            format!("perceived rate, {axis}"),
            "ω [rad/s]".to_string(),
            vec![
                ("vehicle".to_string(), rate(i, &c.vehicle)),
                ("platform".to_string(), rate(i, &c.platform)),
            ],
        ));
    }
    panels.push((
        "the law's step time".to_string(),
        "t [ms]".to_string(),
        vec![(
            "step".to_string(),
            c.law_step_time_s.iter().map(|t| t * 1e3).collect(),
        )],
    ));
    grid(
        path,
        &format!(
            "{}: what the pilot perceives in the vehicle and on the platform",
            summary.scenario
        ),
        &panels,
        &c.time_s,
    )?;
    Ok(true)
}
