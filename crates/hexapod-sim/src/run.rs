//! The simulation loop: sensors → reference → controller → actuators → RK4
//! substeps, at the control rate, with the controller's output held between
//! ticks. A run stops with a [`StopReason`] — and keeps everything recorded so
//! far — when a joint leaves its range, a leg cannot follow the platform (a
//! PUS link at its serial singularity), forward kinematics fails, the
//! controller's model has no forces to give, a value stops being finite
//! (checked after the controller and after every integration step) or a
//! scenario limit is passed.

use std::fmt;
use std::time::Instant;

use hexapod_control::{ControlError, ControlInput, Controller, Reference};
use hexapod_core::dynamics::{self, DynamicsError, FrictionMode};
use hexapod_core::kinematics::FkError;
use hexapod_core::math::wrap_angle;
use hexapod_core::{IkError, Pose, TaskVector};
use nalgebra::{Vector3, Vector6};

use crate::integrator::rk4_step;
use crate::plant::PlantState;
use crate::record::Sink;
use crate::scenario::Scenario;
use crate::sensor::Sensors;

/// Why a run ended before its duration.
#[derive(Debug, Clone, PartialEq)]
pub enum StopReason {
    /// A joint's true coordinate left its range (a leg its stroke, a slider its rail).
    JointOutOfRange {
        /// The leg, 0-based.
        leg: usize,
        /// Its coordinate [m].
        q_m: f64,
        /// The range [m].
        range_m: [f64; 2],
        /// When [s].
        time_s: f64,
    },
    /// A leg of the plant cannot follow the platform: a PUS link reached the
    /// model's margin to its serial singularity, or could no longer reach.
    LegUnreachable {
        /// The leg and why.
        error: IkError,
        /// When [s].
        time_s: f64,
    },
    /// The reference leaves the poses the controller's model can reach.
    ReferenceUnreachable {
        /// The leg and why.
        error: IkError,
        /// When [s].
        time_s: f64,
    },
    /// The controller's model had no forces to give at the measured state.
    ControllerFailed {
        /// Why.
        error: ControlError,
        /// When [s].
        time_s: f64,
    },
    /// The plant's dynamics failed (a state no physical motion reaches).
    PlantFailed {
        /// Why.
        error: DynamicsError,
        /// When [s].
        time_s: f64,
    },
    /// Forward kinematics of the measured coordinates gave no pose.
    ForwardKinematicsFailed {
        /// The solver's reason.
        error: FkError,
        /// When [s].
        time_s: f64,
    },
    /// A quantity stopped being finite.
    NonFinite {
        /// Which: "controller output" or "plant state".
        quantity: &'static str,
        /// When [s].
        time_s: f64,
    },
    /// A limit of the scenario's `[limits]` was passed.
    LimitExceeded {
        /// The limit's key.
        limit: &'static str,
        /// The value reached.
        value: f64,
        /// The limit.
        bound: f64,
        /// When [s].
        time_s: f64,
    },
    /// The sink could not take a row (disk full, say).
    RecordingFailed {
        /// What the sink said.
        message: String,
        /// When [s].
        time_s: f64,
    },
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StopReason::JointOutOfRange {
                leg,
                q_m,
                range_m,
                time_s,
            } => {
                write!(
                    f,
                    "leg {} left its range [{}, {}] m at t = {time_s:.4} s (q = {q_m:.4} m)",
                    leg + 1,
                    range_m[0],
                    range_m[1]
                )
            }
            StopReason::LegUnreachable { error, time_s } => {
                write!(f, "{error} at t = {time_s:.4} s")
            }
            StopReason::ReferenceUnreachable { error, time_s } => {
                write!(
                    f,
                    "the reference is unreachable at t = {time_s:.4} s: {error}"
                )
            }
            StopReason::ControllerFailed { error, time_s } => {
                write!(f, "the controller failed at t = {time_s:.4} s: {error}")
            }
            StopReason::PlantFailed { error, time_s } => {
                write!(
                    f,
                    "the plant's dynamics failed at t = {time_s:.4} s: {error}"
                )
            }
            StopReason::ForwardKinematicsFailed { error, time_s } => {
                write!(f, "forward kinematics failed at t = {time_s:.4} s: {error}")
            }
            StopReason::NonFinite { quantity, time_s } => {
                write!(
                    f,
                    "the {quantity} stopped being finite at t = {time_s:.4} s"
                )
            }
            StopReason::LimitExceeded {
                limit,
                value,
                bound,
                time_s,
            } => {
                write!(
                    f,
                    "limit {limit} = {bound} passed at t = {time_s:.4} s (value {value:.6})"
                )
            }
            StopReason::RecordingFailed { message, time_s } => {
                write!(f, "recording failed at t = {time_s:.4} s: {message}")
            }
        }
    }
}

/// Where the wall time of a run went [s].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timing {
    /// Sensor models, forward kinematics included.
    pub sensors_s: f64,
    /// Reference trajectory and its inverse kinematics.
    pub reference_s: f64,
    /// Controller steps.
    pub controller_s: f64,
    /// Plant dynamics and integration.
    pub dynamics_s: f64,
    /// Handing rows to the sink (not part of the loop's wall time).
    pub recording_s: f64,
}

/// RMS and maximum of one error signal.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ErrorStats {
    sum_sq: f64,
    /// Largest magnitude.
    pub max: f64,
    count: usize,
}

impl ErrorStats {
    #[inline]
    fn add(&mut self, e: f64) {
        self.sum_sq += e * e;
        self.max = self.max.max(e.abs());
        self.count += 1;
    }

    /// Root mean square.
    pub fn rms(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            (self.sum_sq / self.count as f64).sqrt()
        }
    }
}

/// Tracking statistics over the recorded ticks (true state against reference).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Tracking {
    /// Norm of the position error [m].
    pub position_m: ErrorStats,
    /// Angle of the orientation error [rad].
    pub orientation_rad: ErrorStats,
    /// Per pose coordinate `[x, y, z, roll, pitch, yaw]` [m, rad].
    pub per_axis: [ErrorStats; 6],
}

/// The result of a run.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// Why it stopped early, or `None` when it ran its course.
    pub stop: Option<StopReason>,
    /// Name the controller gives itself.
    pub controller: String,
    /// Control ticks run.
    pub ticks: usize,
    /// Simulated time covered [s].
    pub simulated_s: f64,
    /// Wall time of the loop without recording [s].
    pub wall_time_s: f64,
    /// Where the time went.
    pub timing: Timing,
    /// Tracking errors.
    pub tracking: Tracking,
    /// Largest commanded force magnitude [N].
    pub peak_force_n: f64,
    /// Time during which some leg's command exceeded its force limit [s].
    pub saturation_time_s: f64,
    /// Total variation of the commanded forces, summed over the legs, per second [N/s].
    pub chattering_per_s: f64,
    /// Plant state at the start.
    pub initial_state: PlantState,
    /// Plant state at the end (or where it stopped).
    pub final_state: PlantState,
    /// Names of the recorded columns.
    pub columns: Vec<String>,
}

/// The commanded wrench `Jᵀ·F` on the platform, per axis of {B}, as columns
/// name it (force about the {P} origin) — the "control action per axis".
pub const WRENCH: [&str; 6] = ["fx_n", "fy_n", "fz_n", "mx_n_m", "my_n_m", "mz_n_m"];

/// Names of the pose coordinates, with units, as they appear in columns.
pub const AXES: [&str; 6] = ["x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"];

fn coordinates(pose: &Pose) -> Vector6<f64> {
    let r = pose.rpy_rad();
    let p = pose.position_m;
    Vector6::new(p.x, p.y, p.z, r.x, r.y, r.z)
}

/// Seconds since `clock`, which moves to now.
#[inline]
fn lap(clock: &mut Instant) -> f64 {
    let now = Instant::now();
    let dt = (now - *clock).as_secs_f64();
    *clock = now;
    dt
}

fn finite_state(s: &PlantState) -> bool {
    s.pose.position_m.iter().all(|x| x.is_finite())
        && s.pose.rotation.coords.iter().all(|x| x.is_finite())
        && s.twist.iter().all(|x| x.is_finite())
        && s.drive_n.iter().all(|x| x.is_finite())
}

/// Column names of a run whose controller exposes `signals`.
pub fn columns(signals: &[String]) -> Vec<String> {
    let mut c = vec!["time_s".to_string()];
    c.extend(AXES.iter().map(|a| format!("ref_{a}")));
    c.extend(AXES.iter().map(|a| a.to_string()));
    c.extend(AXES.iter().map(|a| format!("err_{a}")));
    c.extend((1..=6).map(|i| format!("q_leg{i}_m")));
    c.extend((1..=6).map(|i| format!("force_cmd_leg{i}_n")));
    c.extend((1..=6).map(|i| format!("force_leg{i}_n")));
    c.extend(WRENCH.iter().map(|w| format!("wrench_cmd_{w}")));
    c.extend(signals.iter().cloned());
    c
}

/// Run `scenario` with `controller`, handing every tick's row to `sink`.
/// `progress(done, total)` is called about a hundred times.
pub fn run(
    scenario: &Scenario,
    controller: &mut dyn Controller,
    sink: &mut dyn Sink,
    progress: &mut dyn FnMut(usize, usize),
) -> Outcome {
    let period = scenario.period_s();
    let h = period / scenario.substeps as f64;
    let ticks = scenario.ticks();
    let model = &scenario.model;
    let mut plant = scenario.plant();
    let mut ref_data = model.make_data();
    let mut sensors = Sensors::new(scenario.sensors, model, scenario.seed);
    let lag = plant.actuator.lag_s > 0.0;
    controller.reset();

    // initial state: on the reference (plus the offset), drives holding it
    // (the scenario's validation checked that the start is reachable)
    let (x0, v0, a0) = scenario.trajectory.evaluate(0.0);
    let start = Reference::from_coordinates(
        model,
        &mut ref_data,
        0.0,
        &(x0 + scenario.initial_offset),
        &v0,
        &a0,
    )
    .expect("validated scenarios start where every leg reaches");
    let twist0 = if scenario.initial_at_rest {
        TaskVector::zeros()
    } else {
        start.twist
    };
    let accel0 = if scenario.initial_at_rest {
        TaskVector::zeros()
    } else {
        start.accel
    };
    let drive0 = {
        let true_model = plant.model().clone();
        let mut d = true_model.make_data();
        *dynamics::inverse(
            &true_model,
            &mut d,
            &start.pose,
            &twist0,
            &accel0,
            &TaskVector::zeros(),
            FrictionMode::Excluded,
        )
        .expect("validated scenarios start at a state with forces")
    };
    let mut state = PlantState {
        pose: start.pose,
        twist: twist0,
        drive_n: drive0,
    };
    let initial_state = state;

    let signal_names = controller.signal_names();
    let columns = columns(&signal_names);
    let mut row = vec![0.0; columns.len()];
    let mut signals = vec![0.0; signal_names.len()];
    let mut timing = Timing::default();
    let mut stop = sink
        .begin(&columns)
        .err()
        .map(|e| StopReason::RecordingFailed {
            message: e.to_string(),
            time_s: 0.0,
        });
    let mut tracking = Tracking::default();
    let (mut peak, mut saturated_ticks, mut variation) = (0.0_f64, 0usize, 0.0_f64);
    let mut previous_cmd: Option<Vector6<f64>> = None;
    let mut done = 0;
    let report_every = (ticks / 100).max(1);
    let loop_start = Instant::now();
    // true joint coordinates and rates of the current state, kept from the range check
    let (mut q, mut qd) = plant
        .joints(&state)
        .expect("validated scenarios start where every leg reaches");

    for k in 0..ticks {
        if stop.is_some() {
            break;
        }
        let t = k as f64 * period;
        if plant.advance_to(t) {
            match plant.joints(&state) {
                Ok(j) => (q, qd) = j,
                Err(error) => {
                    stop = Some(StopReason::LegUnreachable { error, time_s: t });
                    break;
                }
            }
        }

        // sensors (each phase is timed from the previous phase's end)
        let mut clock = Instant::now();
        let measured = match sensors.measure(&state.pose, &state.twist, &q, &qd, period) {
            Ok(m) => m,
            Err(error) => {
                stop = Some(StopReason::ForwardKinematicsFailed { error, time_s: t });
                break;
            }
        };
        timing.sensors_s += lap(&mut clock);

        // reference now and at the middle of the hold
        let mid = t + 0.5 * period;
        let (x, xd, xdd) = scenario.trajectory.evaluate(t);
        let reference = Reference::from_coordinates(model, &mut ref_data, t, &x, &xd, &xdd)
            .map_err(|error| (error, t));
        let (x, xd, xdd) = scenario.trajectory.evaluate(mid);
        let reference_mid = Reference::from_coordinates(model, &mut ref_data, mid, &x, &xd, &xdd)
            .map_err(|error| (error, mid));
        let (reference, reference_mid) = match (reference, reference_mid) {
            (Ok(r), Ok(m)) => (r, m),
            (Err((error, time_s)), _) | (_, Err((error, time_s))) => {
                stop = Some(StopReason::ReferenceUnreachable { error, time_s });
                break;
            }
        };
        timing.reference_s += lap(&mut clock);

        // controller (chokepoint 1: its output must be finite)
        let input = ControlInput {
            time_s: t,
            period_s: period,
            measured: &measured,
            reference: &reference,
            reference_mid: &reference_mid,
        };
        let command = match controller.step(&input) {
            Ok(c) => c,
            Err(error) => {
                stop = Some(StopReason::ControllerFailed { error, time_s: t });
                break;
            }
        };
        controller.signals(&mut signals);
        timing.controller_s += lap(&mut clock);
        if !command.iter().all(|f| f.is_finite()) {
            stop = Some(StopReason::NonFinite {
                quantity: "controller output",
                time_s: t,
            });
            break;
        }
        let (target, clamped) = plant.actuator.saturate(&command);
        saturated_ticks += clamped as usize;
        peak = peak.max(command.amax());
        if let Some(prev) = previous_cmd {
            variation += (command - prev).abs().sum();
        }
        previous_cmd = Some(command);

        // tracking errors of the true state
        let actual = coordinates(&state.pose);
        let mut err = reference.coordinates - actual;
        for e in err.iter_mut().skip(3) {
            *e = wrap_angle(*e);
        }
        let pos_err = Vector3::new(err[0], err[1], err[2]).norm();
        let rot_err = reference.pose.rotation.angle_to(&state.pose.rotation);
        tracking.position_m.add(pos_err);
        tracking.orientation_rad.add(rot_err);
        for (i, s) in tracking.per_axis.iter_mut().enumerate() {
            s.add(err[i]);
        }

        // record the tick (the error bookkeeping above counts as recording)
        row[0] = t;
        for i in 0..6 {
            row[1 + i] = reference.coordinates[i];
            row[7 + i] = actual[i];
            row[13 + i] = err[i];
            row[19 + i] = q[i];
            row[25 + i] = command[i];
            row[31 + i] = if lag { state.drive_n[i] } else { target[i] };
        }
        // the plant's kinematics are those of `state` (from `legs` above)
        let wrench = plant.jacobian().transpose() * command;
        row[37..43].copy_from_slice(wrench.as_slice());
        row[43..].copy_from_slice(&signals);
        if let Err(e) = sink.record(&row) {
            stop = Some(StopReason::RecordingFailed {
                message: e.to_string(),
                time_s: t,
            });
        }
        timing.recording_s += lap(&mut clock);
        done = k + 1;

        // scenario limits
        let limits = &scenario.limits;
        let checks = [
            ("max_position_error_m", limits.max_position_error_m, pos_err),
            (
                "max_orientation_error_rad",
                limits.max_orientation_error_rad,
                rot_err,
            ),
            ("max_force_n", limits.max_force_n, command.amax()),
        ];
        for (limit, bound, value) in checks {
            if let Some(bound) = bound {
                if value > bound && stop.is_none() {
                    stop = Some(StopReason::LimitExceeded {
                        limit,
                        value,
                        bound,
                        time_s: t,
                    });
                }
            }
        }
        if stop.is_some() {
            break;
        }

        // plant: RK4 substeps with the command held (chokepoint 2 after each)
        for s in 0..scenario.substeps {
            let ts = t + s as f64 * h;
            state = match rk4_step(&mut plant, &state, ts, h, &target) {
                Ok(next) => next,
                Err(DynamicsError::Kinematics(error)) => {
                    stop = Some(StopReason::LegUnreachable { error, time_s: ts });
                    break;
                }
                Err(error) => {
                    stop = Some(StopReason::PlantFailed { error, time_s: ts });
                    break;
                }
            };
            if !lag {
                state.drive_n = target;
            }
            if !finite_state(&state) {
                stop = Some(StopReason::NonFinite {
                    quantity: "plant state",
                    time_s: ts + h,
                });
                break;
            }
            match plant.joints(&state) {
                Ok(j) => (q, qd) = j,
                Err(error) => {
                    stop = Some(StopReason::LegUnreachable {
                        error,
                        time_s: ts + h,
                    });
                    break;
                }
            }
            let legs = plant.model().legs();
            if let Some(leg) = (0..6).find(|&i| !legs[i].range.contains(q[i])) {
                let range = legs[leg].range;
                stop = Some(StopReason::JointOutOfRange {
                    leg,
                    q_m: q[leg],
                    range_m: [range.min_m, range.max_m],
                    time_s: ts + h,
                });
                break;
            }
        }
        timing.dynamics_s += lap(&mut clock);
        if k % report_every == 0 {
            progress(k, ticks);
        }
    }
    let total = loop_start.elapsed().as_secs_f64();
    if let Err(e) = sink.finish() {
        stop.get_or_insert(StopReason::RecordingFailed {
            message: e.to_string(),
            time_s: done as f64 * period,
        });
    }
    progress(done, ticks);
    let simulated_s = done as f64 * period;
    Outcome {
        stop,
        controller: controller.name().to_string(),
        ticks: done,
        simulated_s,
        wall_time_s: total - timing.recording_s,
        timing,
        tracking,
        peak_force_n: peak,
        saturation_time_s: saturated_ticks as f64 * period,
        chattering_per_s: if simulated_s > 0.0 {
            variation / simulated_s
        } else {
            0.0
        },
        initial_state,
        final_state: state,
        columns,
    }
}
