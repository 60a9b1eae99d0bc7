//! The `summary.json` of a run: serde structs with units in the key names.
//! Controllers of later work add their own keys through `extra`.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::run::{ErrorStats, Outcome};
use crate::scenario::{ControllerEntry, Scenario};

/// Errors of one pose coordinate.
#[derive(Debug, Clone, Serialize)]
pub struct AxisErrors {
    /// RMS of the error [m or rad, as the axis name says].
    pub rms_error: f64,
    /// Largest error magnitude.
    pub max_error: f64,
}

/// Tracking figures of a run.
#[derive(Debug, Clone, Serialize)]
pub struct TrackingSummary {
    /// RMS of the position error norm [m].
    pub rms_position_error_m: f64,
    /// Largest position error norm [m].
    pub max_position_error_m: f64,
    /// RMS of the orientation error angle [rad].
    pub rms_orientation_error_rad: f64,
    /// Largest orientation error angle [rad].
    pub max_orientation_error_rad: f64,
    /// Per pose coordinate: `x_m`, `y_m`, `z_m`, `roll_rad`, `pitch_rad`, `yaw_rad`.
    pub per_axis: BTreeMap<String, AxisErrors>,
}

/// Where the wall time went.
#[derive(Debug, Clone, Serialize)]
pub struct TimingSummary {
    /// Plant dynamics and RK4 [s].
    pub dynamics_s: f64,
    /// Controller steps [s].
    pub controller_s: f64,
    /// Sensors and forward kinematics [s].
    pub sensors_s: f64,
    /// Reference and its inverse kinematics [s].
    pub reference_s: f64,
    /// Handing rows to the sinks (outside `wall_time_s`) [s].
    pub recording_s: f64,
    /// RK4 steps per second of wall time.
    pub steps_per_second: f64,
    /// Simulated time per wall time [-].
    pub real_time_factor: f64,
}

/// The whole `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Scenario description.
    pub description: String,
    /// The run's label: the controller's name unless the scenario names it.
    pub controller: String,
    /// The scenario's controller kind.
    pub controller_kind: String,
    /// The model's name.
    pub model: String,
    /// Simulated time covered [s] (less than asked when the run stopped).
    pub duration_s: f64,
    /// Simulated time asked for [s].
    pub requested_duration_s: f64,
    /// Wall time of the simulation loop, recording excluded [s].
    pub wall_time_s: f64,
    /// `null`, or why the run stopped early.
    pub stopped: Option<String>,
    /// Tracking figures.
    pub tracking: TrackingSummary,
    /// Largest commanded force magnitude [N].
    pub peak_force_n: f64,
    /// Time with some command beyond its force limit [s].
    pub saturation_time_s: f64,
    /// Total variation of the commanded forces, summed over legs, per second [N/s].
    pub chattering_per_s: f64,
    /// Control rate [Hz].
    pub control_hz: f64,
    /// RK4 step [s].
    pub integration_step_s: f64,
    /// Seed of the sensor noise.
    pub seed: u64,
    /// Where the time went.
    pub timing: TimingSummary,
    /// Keys added by particular controllers or scenarios.
    #[serde(flatten)]
    pub extra: BTreeMap<String, serde_json::Value>,
}

fn axis(s: &ErrorStats) -> AxisErrors {
    AxisErrors {
        rms_error: s.rms(),
        max_error: s.max,
    }
}

impl Summary {
    /// The summary of `outcome`, the run of `entry` in `scenario`.
    pub fn new(scenario: &Scenario, entry: &ControllerEntry, outcome: &Outcome) -> Self {
        let t = &outcome.tracking;
        let per_axis = crate::run::AXES
            .iter()
            .zip(t.per_axis.iter())
            .map(|(name, s)| (name.to_string(), axis(s)))
            .collect();
        let steps = (outcome.ticks * scenario.substeps) as f64;
        let wall = outcome.wall_time_s.max(1e-12);
        Self {
            scenario: scenario.name.clone(),
            description: scenario.description.clone(),
            controller: entry.label.clone(),
            controller_kind: entry.spec.kind().to_string(),
            model: scenario.model.name().to_string(),
            duration_s: outcome.simulated_s,
            requested_duration_s: scenario.duration_s,
            wall_time_s: outcome.wall_time_s,
            stopped: outcome.stop.as_ref().map(|s| s.to_string()),
            tracking: TrackingSummary {
                rms_position_error_m: t.position_m.rms(),
                max_position_error_m: t.position_m.max,
                rms_orientation_error_rad: t.orientation_rad.rms(),
                max_orientation_error_rad: t.orientation_rad.max,
                per_axis,
            },
            peak_force_n: outcome.peak_force_n,
            saturation_time_s: outcome.saturation_time_s,
            chattering_per_s: outcome.chattering_per_s,
            control_hz: scenario.control_hz,
            integration_step_s: scenario.period_s() / scenario.substeps as f64,
            seed: scenario.seed,
            timing: TimingSummary {
                dynamics_s: outcome.timing.dynamics_s,
                controller_s: outcome.timing.controller_s,
                sensors_s: outcome.timing.sensors_s,
                reference_s: outcome.timing.reference_s,
                recording_s: outcome.timing.recording_s,
                steps_per_second: steps / wall,
                real_time_factor: outcome.simulated_s / wall,
            },
            extra: BTreeMap::new(),
        }
    }
}
