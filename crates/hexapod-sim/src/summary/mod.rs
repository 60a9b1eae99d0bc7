//! The `summary.json` of a run: serde structs with units in the key names,
//! read by field. Beside the figures every run has, typed optional groups
//! hold those that depend on the scenario (settling, disturbance
//! rejection, a payload switch, faults, cueing) and on what the controller
//! estimates (its parameters against the truth and the paper); the
//! controller's own figures (`Controller::figures`) are the one map.

use std::collections::BTreeMap;

use hexapod_control::{Controller, Estimate, RunRecord};
use hexapod_core::Model;
use nalgebra::Vector6;
use serde::Serialize;

mod cueing;
mod figures;

pub use figures::{
    AfterDisturbance, CueingFigures, CueingSeries, FaultsFigure, ParameterReport, PayloadSwitch,
    Regulation, Settling, TripFigures,
};

use crate::joint_figures;
use crate::record::MemorySink;
use crate::run::{ErrorStats, Outcome};
use crate::scenario::{ControllerEntry, Scenario};
use crate::sensor::PoseEstimate;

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
    /// Whether the report compares this scenario's runs side by side.
    pub comparison: bool,
    /// Where the time went.
    pub timing: TimingSummary,
    /// The controller's estimates against the truth and the paper, for a
    /// controller that estimates.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parameters: Option<Vec<ParameterReport>>,
    /// When every identifiable estimate was first, and stayed, within 1 %
    /// of its truth.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parameters_within_1_percent: Option<Settling>,
    /// Where the plant's payload changes: when the estimates found it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub payload_switch: Option<PayloadSwitch>,
    /// Joint-space tracking over the evaluation window.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joint_tracking: Option<joint_figures::JointTracking>,
    /// The path by forward kinematics of the readings, for sensors that
    /// give the pose that way.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fk_path: Option<joint_figures::FkPath>,
    /// Settling from a displaced start.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub regulation: Option<Regulation>,
    /// Injected faults and the supervisor's answer.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub faults: Option<FaultsFigure>,
    /// Tracking from the start of the first external wrench.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub after_disturbance: Option<AfterDisturbance>,
    /// A cueing run's perception figures.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cueing: Option<CueingFigures>,
    /// The controller's own figures (`Controller::figures`), under the keys
    /// it gives: the one open part of the summary, since a controller is a
    /// plug-in the simulator does not know.
    #[serde(flatten)]
    pub controller_figures: BTreeMap<String, serde_json::Value>,
    /// Why and when the supervisor took the drives (for the faults' figures).
    #[serde(skip)]
    pub trip: Option<crate::supervisor::Trip>,
    /// A cueing run's perceptions, for the report's plot.
    #[serde(skip)]
    pub cueing_series: Option<CueingSeries>,
    /// What the run's cueing law did (its figures and the reference it made).
    #[serde(skip)]
    pub cueing_log: Option<crate::reference::CueingLog>,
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

/// A finished run as a controller's summary figures see it.
pub struct Recorded<'a> {
    /// The scenario run.
    pub scenario: &'a Scenario,
    /// Its recorded rows.
    pub sink: &'a MemorySink,
    /// The reference the run followed where the scenario's trajectory is
    /// not it (a cueing law's, made in the loop).
    pub reference: Option<&'a crate::trajectory::Trajectory>,
}

impl RunRecord for Recorded<'_> {
    fn column(&self, name: &str) -> Option<Vec<f64>> {
        self.sink.column(name)
    }

    fn period_s(&self) -> f64 {
        self.scenario.period_s()
    }

    fn duration_s(&self) -> f64 {
        self.sink.rows() as f64 * self.scenario.period_s()
    }

    fn reference(&self, t_s: f64) -> (Vector6<f64>, Vector6<f64>, Vector6<f64>) {
        self.reference
            .unwrap_or(&self.scenario.trajectory)
            .evaluate(t_s)
    }

    fn plant_at(&self, t_s: f64) -> &Model {
        plant_at(self.scenario, t_s)
    }

    fn drive_lag_s(&self) -> f64 {
        self.scenario.actuator.lag_s
    }

    fn window_s(&self) -> (f64, f64) {
        self.scenario.evaluation_s
    }
}

/// The plant's true model at `t_s` [s].
fn plant_at(scenario: &Scenario, t_s: f64) -> &Model {
    let phases = &scenario.plant_phases;
    let k = phases.iter().rposition(|(at, _)| *at <= t_s).unwrap_or(0);
    &phases[k].1
}

/// From when on (a time [s]) every identifiable estimate with a truth stays
/// within `tolerance` of it, over the ticks `from..` of `t`; `None` if not at
/// the end. Also the first time they all are.
fn settle_times(
    t: &[f64],
    estimates: &[Estimate],
    series: &[Vec<f64>],
    from: usize,
    tolerance: f64,
) -> (Option<f64>, Option<f64>) {
    let scored: Vec<usize> = (0..estimates.len())
        .filter(|&k| estimates[k].identifiable && estimates[k].truth.is_some())
        .collect();
    let n = series.iter().map(Vec::len).min().unwrap_or(0).min(t.len());
    if scored.is_empty() || from >= n {
        return (None, None);
    }
    let inside = |i: usize| {
        scored.iter().all(|&k| {
            let truth = estimates[k].truth.unwrap_or(f64::NAN);
            (series[k][i] - truth).abs() <= tolerance * truth.abs()
        })
    };
    let first = (from..n).find(|&i| inside(i)).map(|i| t[i]);
    let stays = match (from..n).rev().find(|&i| !inside(i)) {
        None => Some(t[from]),
        Some(i) if i + 1 < n => Some(t[i + 1]),
        _ => None,
    };
    (first, stays)
}

impl Summary {
    /// Add the keys that depend on the scenario and on what `controller`
    /// (the run's, after it) exposes, from the recorded run in `sink`:
    /// `"parameters"` and when they settled for controllers that estimate,
    /// `"payload_switch"` where the plant changes, the controller's own
    /// figures, `"regulation"` (settling time, final errors) for runs that
    /// start displaced, `"after_disturbance"` for scenarios with external
    /// wrenches, `"cueing"` for a run whose reference `entry`'s law made.
    pub fn add_extras(
        &mut self,
        scenario: &Scenario,
        entry: &ControllerEntry,
        controller: &dyn Controller,
        sink: &MemorySink,
    ) {
        let col = |name: &str| sink.column(name).unwrap_or_default();
        let t = col("time_s");
        let position: Vec<f64> = {
            let (x, y, z) = (col("err_x_m"), col("err_y_m"), col("err_z_m"));
            (0..t.len())
                .map(|k| (x[k] * x[k] + y[k] * y[k] + z[k] * z[k]).sqrt())
                .collect()
        };
        let law_reference = self.cueing_log.as_ref().map(|l| l.trajectory());
        let record = Recorded {
            scenario,
            sink,
            reference: law_reference.as_ref(),
        };
        let end_s = t.last().copied().unwrap_or(0.0);

        // the controller's estimates against the truth at the end
        let estimates = controller.estimates(plant_at(scenario, end_s));
        if !estimates.is_empty() {
            let series: Vec<Vec<f64>> = estimates.iter().map(|e| col(&e.column)).collect();
            let list: Vec<ParameterReport> = estimates
                .iter()
                .zip(&series)
                .map(|(e, s)| ParameterReport {
                    name: e.name.clone(),
                    truth: e.truth,
                    estimate: s.last().copied().unwrap_or(f64::NAN),
                    paper: e.paper,
                    paper_true: e.paper_true,
                    unit: e.unit.clone(),
                    column: e.column.clone(),
                    identifiable: e.identifiable,
                    group: e.group.clone(),
                    adapting_fraction: e.adapting_column.as_ref().map(|c| {
                        let (from, to) = scenario.evaluation_s;
                        let on = col(c);
                        let rows: Vec<usize> = (0..t.len())
                            .filter(|&k| t[k] >= from && t[k] < to)
                            .collect();
                        let active = rows.iter().filter(|&&k| on.get(k) == Some(&1.0)).count();
                        active as f64 / rows.len().max(1) as f64
                    }),
                })
                .collect();
            self.parameters = Some(list);
            // how fast: every identifiable one first within 1 % of the
            // truth, and from when on it stays there to the end of the run
            if estimates
                .iter()
                .any(|e| e.identifiable && e.truth.is_some())
            {
                let (first, stays) = settle_times(&t, &estimates, &series, 0, 0.01);
                self.parameters_within_1_percent = Some(Settling {
                    first_s: first,
                    from_s_to_the_end: stays,
                });
            }

            // a change of the plant: from when after it every identifiable
            // estimate stays within 1 % of the new truth
            if let Some((at_s, model)) = scenario.plant_phases.get(1) {
                let after = controller.estimates(model);
                let from = t.iter().position(|&x| x >= *at_s).unwrap_or(t.len());
                let (_, stays) = settle_times(&t, &after, &series, from, 0.01);
                self.payload_switch = Some(PayloadSwitch {
                    at_s: *at_s,
                    reidentified_after_s: stays.map(|s| s - at_s),
                    note: (*at_s >= end_s).then_some("the run ended before the payload changed"),
                });
            }
        }

        // joint space and the pose the controller was given, over the window
        self.joint_tracking = joint_figures::joint_tracking(sink, scenario.evaluation_s);
        if scenario.sensors.pose == PoseEstimate::ForwardKinematics {
            self.fk_path = joint_figures::fk_path(sink, scenario.evaluation_s);
        }

        // what the controller says of itself
        for (key, value) in controller.figures(&record) {
            self.controller_figures.insert(key, value);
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
            self.regulation = Some(Regulation {
                settling_time_s: settling,
                settling_band: "2 % of the initial position and orientation errors",
                final_position_error_m: position.last().copied(),
                final_orientation_error_rad: orientation.last().copied(),
            });
        }

        if !scenario.faults.is_empty() || scenario.supervisor.is_some() {
            self.faults = Some(self.faults_figure(scenario, sink));
        }

        if let Some(start) = scenario.wrenches.iter().map(|w| w.start_s).reduce(f64::min) {
            let from = t.iter().position(|&x| x >= start);
            self.after_disturbance = Some(match from {
                // nothing to say of a disturbance the run never reached
                None => AfterDisturbance {
                    start_s: start,
                    rms_x_error_m: None,
                    max_x_error_m: None,
                    rms_position_error_m: None,
                    max_position_error_m: None,
                    note: Some("the run ended before the disturbance started"),
                },
                Some(from) => {
                    let ex = col("err_x_m");
                    let (rms_x, max_x) = rms_max(&ex[from.min(ex.len())..]);
                    let (rms_p, max_p) = rms_max(&position[from..]);
                    AfterDisturbance {
                        start_s: start,
                        rms_x_error_m: Some(rms_x),
                        max_x_error_m: Some(max_x),
                        rms_position_error_m: Some(rms_p),
                        max_position_error_m: Some(max_p),
                        note: None,
                    }
                }
            });
        }
        if let (Some(c), Some(log)) = (&entry.cueing, &self.cueing_log) {
            let (figures, series) = cueing::cueing_figures(scenario, c, log, sink);
            self.cueing = Some(figures);
            self.cueing_series = Some(series);
        }
    }

    /// `"faults"`: what was injected, whether and why the supervisor tripped,
    /// and how far the platform went: the largest travel of a joint after
    /// the trip, the least margin of any joint to its range over the run,
    /// and from when after the trip every joint stays below 1 mm/s.
    fn faults_figure(&self, scenario: &Scenario, sink: &MemorySink) -> FaultsFigure {
        let t = sink.column("time_s").unwrap_or_default();
        let q: Vec<Vec<f64>> = (1..=6)
            .map(|i| {
                sink.joint(hexapod_core::JointColumn::Position, i)
                    .unwrap_or_default()
            })
            .collect();
        let n = t.len();
        let mut margin = f64::INFINITY;
        for (i, qi) in q.iter().enumerate() {
            let r = scenario.model.legs()[i].range;
            for &x in qi {
                margin = margin.min((x - r.min_m).min(r.max_m - x));
            }
        }
        let mut list: Vec<String> = scenario.faults.iter().map(|f| f.describe()).collect();
        for (at_s, m) in scenario.plant_phases.iter().skip(1) {
            let p = m.platform();
            list.push(format!(
                "payload: the platform becomes {:.1} kg, centre of mass at [{:.3}, {:.3}, {:.3}] m, from {at_s:.3} s",
                p.mass_kg, p.com_m.x, p.com_m.y, p.com_m.z
            ));
        }
        let reaction = scenario.supervisor.map(|s| match s.reaction {
            crate::supervisor::Reaction::Hold => "hold",
            crate::supervisor::Reaction::Home => "home",
            crate::supervisor::Reaction::Cut => "cut",
        });
        let mut value = FaultsFigure {
            injected: list,
            supervisor: reaction,
            tripped: self.trip.is_some(),
            min_margin_to_range_m: margin.is_finite().then_some(margin),
            trip: None,
        };
        if let Some(trip) = &self.trip {
            let from = t.partition_point(|&x| x < trip.time_s).min(n);
            let travel = q
                .iter()
                .filter(|qi| from < qi.len())
                .map(|qi| {
                    qi[from..]
                        .iter()
                        .fold(0.0_f64, |m, x| m.max((x - qi[from]).abs()))
                })
                .fold(0.0_f64, f64::max);
            // from when on every joint moves slower than 1 mm/s
            let period = scenario.period_s();
            let moving = |k: usize| {
                q.iter()
                    .any(|qi| ((qi[k] - qi[k - 1]) / period).abs() >= 1e-3)
            };
            let rest = match (from.max(1)..n).rev().find(|&k| moving(k)) {
                None => Some(0.0),
                Some(k) if k + 1 < n => Some(t[k + 1] - trip.time_s),
                Some(_) => None,
            };
            value.trip = Some(TripFigures {
                tripped_at_s: trip.time_s,
                reason: trip.reason.clone(),
                travel_after_trip_m: travel,
                at_rest_after_s: rest,
            });
        }
        value
    }

    /// Every group of figures beyond the ones every run has, as
    /// `summary.json` holds them, under its key: for displays that show
    /// whatever a run has (the report's figure list). Code that wants a
    /// figure reads its field.
    pub fn figure_groups(&self) -> Vec<(String, serde_json::Value)> {
        fn group<T: Serialize>(key: &str, v: &Option<T>) -> Option<(String, serde_json::Value)> {
            v.as_ref().map(|v| {
                (
                    key.to_string(),
                    serde_json::to_value(v).expect("plain numbers serialize"),
                )
            })
        }
        let mut out: Vec<(String, serde_json::Value)> = [
            group("after_disturbance", &self.after_disturbance),
            group("cueing", &self.cueing),
            group("faults", &self.faults),
            group("fk_path", &self.fk_path),
            group("joint_tracking", &self.joint_tracking),
            group("parameters", &self.parameters),
            group(
                "parameters_within_1_percent",
                &self.parameters_within_1_percent,
            ),
            group("payload_switch", &self.payload_switch),
            group("regulation", &self.regulation),
        ]
        .into_iter()
        .flatten()
        .collect();
        out.extend(self.controller_figures.clone());
        out.sort_by(|a, b| a.0.cmp(&b.0));
        out
    }

    /// The summary of `outcome`, the run of `entry` in `scenario`.
    pub fn new(scenario: &Scenario, entry: &ControllerEntry, outcome: &Outcome) -> Self {
        let t = &outcome.tracking;
        let per_axis = crate::columns::AXES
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
            controller_kind: entry.kind().to_string(),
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
            comparison: scenario.comparison,
            timing: TimingSummary {
                dynamics_s: outcome.timing.dynamics_s,
                controller_s: outcome.timing.controller_s,
                sensors_s: outcome.timing.sensors_s,
                reference_s: outcome.timing.reference_s,
                recording_s: outcome.timing.recording_s,
                steps_per_second: steps / wall,
                real_time_factor: outcome.simulated_s / wall,
            },
            parameters: None,
            parameters_within_1_percent: None,
            payload_switch: None,
            joint_tracking: None,
            fk_path: None,
            regulation: None,
            faults: None,
            after_disturbance: None,
            cueing: None,
            controller_figures: BTreeMap::new(),
            trip: outcome.trip.clone(),
            cueing_series: None,
            cueing_log: outcome.cueing.clone(),
        }
    }
}
