//! The `summary.json` of a run: serde structs with units in the key names.
//! Controllers of later work add their own keys through `extra`.

use std::collections::BTreeMap;

use serde::Serialize;

use hexapod_control::adaptive_sliding::{
    payload_parameters, ESTIMATE_SIGNALS, PAPER_TABLE_1, PAYLOAD_NAMES, SLIDING_SIGNALS,
};

use crate::record::MemorySink;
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

/// One identified parameter beside its true value and the paper's.
#[derive(Debug, Clone, Serialize)]
pub struct ParameterReport {
    /// Name (`m`, `Ixx`, `Iyy`, `Izz`, `m_rz`, `m_rz2` for Wu & Gu's payload).
    pub name: String,
    /// The plant's value at the end of the run.
    #[serde(rename = "true")]
    pub truth: f64,
    /// The controller's estimate at the end of the run.
    pub estimate: f64,
    /// The paper's identified value, where it gives one.
    pub paper: Option<f64>,
}

/// Eigenvalues, ascending, of the information matrix `∫Y_aᵀY_a dt` of Wu &
/// Gu's payload regressor along the scenario's reference, at 1 ms.
fn information_eigenvalues(scenario: &Scenario) -> [f64; 6] {
    use hexapod_core::dynamics::regressor;
    let model = &scenario.model;
    let mut data = model.make_data();
    let mut info = nalgebra::Matrix6::<f64>::zeros();
    let dt = 1e-3;
    let steps = (scenario.duration_s / dt).round() as usize;
    for k in 0..steps {
        let t = k as f64 * dt;
        let (x, xd, xdd) = scenario.trajectory.evaluate(t);
        // the reference's own kinematics are those the regressor needs
        let Ok(r) =
            hexapod_control::Reference::from_coordinates(model, &mut data, t, &x, &xd, &xdd)
        else {
            continue; // validation checked every millisecond of it
        };
        regressor::regressor(model, &mut data, &r.twist, &r.accel);
        let ya = regressor::wu_gu_payload_regressor(&data);
        info += ya.transpose() * ya * dt;
    }
    let mut e: Vec<f64> = info.symmetric_eigenvalues().iter().copied().collect();
    e.sort_by(f64::total_cmp);
    [e[0], e[1], e[2], e[3], e[4], e[5]]
}

fn rms_max(v: &[f64]) -> (f64, f64) {
    if v.is_empty() {
        return (0.0, 0.0);
    }
    let rms = (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    (rms, v.iter().fold(0.0_f64, |m, x| m.max(x.abs())))
}

fn axis(s: &ErrorStats) -> AxisErrors {
    AxisErrors {
        rms_error: s.rms(),
        max_error: s.max,
    }
}

impl Summary {
    /// Add the keys that depend on the scenario and the controller, from the
    /// recorded run in `sink`: `"parameters"` for adaptive controllers,
    /// `"regulation"` (settling time, final errors) for runs that start
    /// displaced, `"after_disturbance"` for scenarios with external wrenches.
    pub fn add_extras(&mut self, scenario: &Scenario, entry: &ControllerEntry, sink: &MemorySink) {
        let col = |name: &str| sink.column(name).unwrap_or_default();
        let t = col("time_s");
        let position: Vec<f64> = {
            let (x, y, z) = (col("err_x_m"), col("err_y_m"), col("err_z_m"));
            (0..t.len())
                .map(|k| (x[k] * x[k] + y[k] * y[k] + z[k] * z[k]).sqrt())
                .collect()
        };

        if let crate::scenario::ControllerSpec::AdaptiveSliding(..) = entry.spec {
            let truth = payload_parameters(
                scenario
                    .plant_phases
                    .last()
                    .expect("a plant has a phase")
                    .1
                    .platform(),
            );
            let names = ESTIMATE_SIGNALS;
            let list: Vec<ParameterReport> = PAYLOAD_NAMES
                .iter()
                .zip(names)
                .enumerate()
                .map(|(k, (name, column))| ParameterReport {
                    name: name.to_string(),
                    truth: truth[k],
                    estimate: col(column).last().copied().unwrap_or(f64::NAN),
                    paper: PAPER_TABLE_1[k],
                })
                .collect();
            self.extra.insert(
                "parameters".into(),
                serde_json::to_value(list).expect("plain numbers serialize"),
            );

            // how fast: when every parameter of Table 1 is first within 1 % of
            // the truth, and from when on it stays there to the end of the run
            let series: Vec<Vec<f64>> = names[..5].iter().map(|c| col(c)).collect();
            let n = t.len().min(series[0].len());
            let inside =
                |k: usize| (0..5).all(|p| (series[p][k] - truth[p]).abs() <= 0.01 * truth[p].abs());
            let first = (0..n).find(|&k| inside(k)).map(|k| t[k]);
            let stays = match (0..n).rev().find(|&k| !inside(k)) {
                None if n > 0 => Some(t[0]),
                Some(k) if k + 1 < n => Some(t[k + 1]),
                _ => None,
            };
            self.extra.insert(
                "parameters_within_1_percent".into(),
                serde_json::json!({ "first_s": first, "from_s_to_the_end": stays }),
            );

            // the two obstacles of the paper's identification, measured on this run
            if let crate::scenario::ControllerSpec::AdaptiveSliding(gains, _) = &entry.spec {
                let eig = information_eigenvalues(scenario);
                let s_cols: Vec<Vec<f64>> = SLIDING_SIGNALS.iter().map(|c| col(c)).collect();
                let inside = (0..n)
                    .filter(|&k| s_cols.iter().all(|c| c[k].abs() <= gains.boundary_layer))
                    .count();
                self.extra.insert(
                    "identification_obstacles".into(),
                    serde_json::json!({
                        "information_eigenvalues": eig,
                        "information_eigenvalue_ratio": eig[0] / eig[5],
                        "ticks_inside_boundary_layer": inside as f64 / n.max(1) as f64,
                        "layer_gain_times_period_over_mass": hexapod_control::adaptive_sliding::layer_gain_product(
                            &scenario.model, gains, scenario.period_s()),
                    }),
                );
            }
        }

        if scenario.initial_offset.amax() > 0.0 && !position.is_empty() {
            // settled: position and orientation errors below 2 % of where they started
            let orientation: Vec<f64> = {
                let (a, b, c) = (
                    col("err_roll_rad"),
                    col("err_pitch_rad"),
                    col("err_yaw_rad"),
                );
                (0..t.len())
                    .map(|k| (a[k] * a[k] + b[k] * b[k] + c[k] * c[k]).sqrt())
                    .collect()
            };
            let (p0, o0) = (position[0], orientation[0]);
            let unsettled = (0..t.len())
                .rev()
                .find(|&k| position[k] > 0.02 * p0 || orientation[k] > 0.02 * o0);
            let settling = match unsettled {
                None => Some(0.0),
                Some(k) if k + 1 < t.len() => Some(t[k + 1]),
                Some(_) => None,
            };
            self.extra.insert(
                "regulation".into(),
                serde_json::json!({
                    "settling_time_s": settling,
                    "settling_band": "2 % of the initial position and orientation errors",
                    "final_position_error_m": position.last(),
                    "final_orientation_error_rad": orientation.last(),
                }),
            );
        }

        if let Some(start) = scenario.wrenches.iter().map(|w| w.start_s).reduce(f64::min) {
            let from = t.iter().position(|&x| x >= start).unwrap_or(t.len());
            let ex = col("err_x_m");
            let (rms_x, max_x) = rms_max(&ex[from.min(ex.len())..]);
            let (rms_p, max_p) = rms_max(&position[from..]);
            self.extra.insert(
                "after_disturbance".into(),
                serde_json::json!({
                    "start_s": start,
                    "rms_x_error_m": rms_x,
                    "max_x_error_m": max_x,
                    "rms_position_error_m": rms_p,
                    "max_position_error_m": max_p,
                }),
            );
        }
    }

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
