//! The simulation loop: sensors → reference → controller → actuators → RK4
//! substeps, at the control rate, with the controller's output held between
//! ticks. A run stops with a [`StopReason`] — and keeps everything recorded so
//! far — when a joint leaves its range, a leg cannot follow the platform (a
//! PUS link at its serial singularity), forward kinematics fails, the
//! controller's model has no forces to give, a value stops being finite
//! (checked after the controller and after every integration step) or a
//! scenario limit is passed.

use std::sync::atomic::AtomicBool;
use std::time::Instant;

use hexapod_control::{ControlInput, Controller, Measurement, Reference};
use hexapod_core::dynamics::{self, DynamicsError, FrictionMode};
use hexapod_core::kinematics::first_out_of_range;
use hexapod_core::math::wrap_angle;
use hexapod_core::{Data, TaskVector};
use nalgebra::{Vector3, Vector6};

use crate::columns::{Columns, Tick};
use crate::fault::Faults;
use crate::integrator::rk4_step;
use crate::plant::{Plant, PlantState};
use crate::record::Sink;
use crate::scenario::Scenario;
use crate::sensor::Sensors;
use crate::supervisor::Supervisor;

pub use crate::stop::StopReason;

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
    /// Why and when the supervisor took the drives, if it did.
    pub trip: Option<crate::supervisor::Trip>,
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

/// Run `scenario` with `controller`, handing every tick's row to `sink`.
/// `progress(done, total)` is called about a hundred times.
pub fn run(
    scenario: &Scenario,
    controller: &mut dyn Controller,
    sink: &mut dyn Sink,
    progress: &mut dyn FnMut(usize, usize),
) -> Outcome {
    run_until(
        scenario,
        controller,
        sink,
        progress,
        &AtomicBool::new(false),
    )
}

/// [`run`], stopping at the next tick once `stop` is set (a Ctrl-C handler
/// sets it) with [`StopReason::Interrupted`]; what was recorded is kept.
pub fn run_until(
    scenario: &Scenario,
    controller: &mut dyn Controller,
    sink: &mut dyn Sink,
    progress: &mut dyn FnMut(usize, usize),
    stop_flag: &AtomicBool,
) -> Outcome {
    controller.reset();
    let ticks = scenario.ticks();
    let mut run = Loop::start(
        scenario,
        &controller.signal_names(),
        controller.lookahead_s(),
    );
    let mut stop = sink
        .begin(run.columns.names())
        .err()
        .map(|e| StopReason::RecordingFailed {
            message: e.to_string(),
            time_s: 0.0,
        });
    let report_every = (ticks / 100).max(1);
    let loop_start = Instant::now();
    if stop.is_none() {
        for k in 0..ticks {
            if stop_flag.load(std::sync::atomic::Ordering::Relaxed) {
                stop = Some(StopReason::Interrupted {
                    time_s: k as f64 * scenario.period_s(),
                });
                break;
            }
            if let Err(reason) = run.tick(k, controller, sink) {
                stop = Some(reason);
                break;
            }
            if k % report_every == 0 {
                progress(k, ticks);
            }
        }
    }
    let total = loop_start.elapsed().as_secs_f64();
    let period = scenario.period_s();
    if let Err(e) = sink.finish() {
        stop.get_or_insert(StopReason::RecordingFailed {
            message: e.to_string(),
            time_s: run.recorded as f64 * period,
        });
    }
    progress(run.recorded, ticks);
    run.outcome(stop, controller.name(), total)
}

/// The loop's state between ticks: the plant, the sensors, the reference's
/// scratch, the row being recorded and the running statistics.
struct Loop<'s> {
    scenario: &'s Scenario,
    plant: Plant,
    sensors: Sensors,
    ref_data: Data,
    state: PlantState,
    initial_state: PlantState,
    /// True `q` and `q̇` of `state` [m, m/s], kept from the range check.
    q: Vector6<f64>,
    qd: Vector6<f64>,
    columns: Columns,
    row: Vec<f64>,
    signals: Vec<f64>,
    timing: Timing,
    tracking: Tracking,
    peak_n: f64,
    saturated_ticks: usize,
    variation_n: f64,
    previous_command: Option<Vector6<f64>>,
    /// Ticks recorded.
    recorded: usize,
    /// How far ahead the controller wants the reference [s].
    lookahead_s: f64,
    /// The scenario's drive faults and command delay (the encoder faults
    /// live in the sensors).
    faults: Faults,
    /// The supervisor, if the scenario has one.
    supervisor: Option<Supervisor>,
}

impl<'s> Loop<'s> {
    /// The initial state: on the reference (plus the offset), the drives
    /// holding it. Scenario validation checked that this start is reachable.
    fn start(scenario: &'s Scenario, signal_names: &[String], lookahead_s: f64) -> Self {
        let model = &scenario.model;
        let plant = scenario.plant();
        let mut ref_data = model.make_data();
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
        let (twist, accel) = if scenario.initial_at_rest {
            (TaskVector::zeros(), TaskVector::zeros())
        } else {
            (start.twist, start.accel)
        };
        let drive_n = {
            let true_model = plant.model();
            let mut d = true_model.make_data();
            *dynamics::inverse(
                true_model,
                &mut d,
                &start.pose,
                &twist,
                &accel,
                &TaskVector::zeros(),
                FrictionMode::Excluded,
            )
            .expect("validated scenarios start at a state with forces")
        };
        let state = PlantState {
            pose: start.pose,
            twist,
            drive_n,
        };
        let mut plant = plant;
        let (q, qd) = plant
            .joints(&state)
            .expect("validated scenarios start where every leg reaches");
        let columns = Columns::new(signal_names);
        Self {
            scenario,
            sensors: Sensors::with_faults(
                scenario.sensors,
                model,
                scenario.seed,
                Faults::new(&scenario.faults, scenario.period_s(), scenario.seed),
            ),
            faults: Faults::new(&scenario.faults, scenario.period_s(), scenario.seed),
            supervisor: scenario.supervisor.map(|spec| Supervisor::new(spec, model)),
            plant,
            ref_data,
            state,
            initial_state: state,
            q,
            qd,
            row: vec![0.0; columns.names().len()],
            signals: vec![0.0; signal_names.len()],
            columns,
            timing: Timing::default(),
            tracking: Tracking::default(),
            peak_n: 0.0,
            saturated_ticks: 0,
            variation_n: 0.0,
            previous_command: None,
            recorded: 0,
            lookahead_s,
        }
    }

    /// One control tick `k`: sensors, reference, controller, recording,
    /// limits, then the plant's substeps with the command held. Each phase is
    /// timed from the previous phase's end.
    fn tick(
        &mut self,
        k: usize,
        controller: &mut dyn Controller,
        sink: &mut dyn Sink,
    ) -> Result<(), StopReason> {
        let t = k as f64 * self.scenario.period_s();
        self.payload_phase(t)?;
        let mut clock = Instant::now();
        let measured = self.measure(t)?;
        self.timing.sensors_s += lap(&mut clock);
        let (reference, reference_mid, reference_ahead) = self.references(t)?;
        self.timing.reference_s += lap(&mut clock);
        let references = [reference, reference_mid, reference_ahead];
        let (command, target) = self.control(controller, t, &measured, &references)?;
        self.timing.controller_s += lap(&mut clock);
        let errors = self.record(t, &references[0], &measured, &command, &target, sink);
        self.timing.recording_s += lap(&mut clock);
        let (position_error, rotation_error) = errors?;
        self.check_limits(t, position_error, rotation_error, &command)?;
        let integrated = self.integrate(t, &target);
        self.timing.dynamics_s += lap(&mut clock);
        integrated
    }

    /// Move the plant to the payload phase of `t_s` [s], with fresh kinematics on a change.
    fn payload_phase(&mut self, t_s: f64) -> Result<(), StopReason> {
        if self.plant.advance_to(t_s) {
            (self.q, self.qd) = self
                .plant
                .joints(&self.state)
                .map_err(|error| StopReason::LegUnreachable { error, time_s: t_s })?;
        }
        Ok(())
    }

    /// What the sensors give of the true state. With a supervisor it watches
    /// the readings first, and a failure of forward kinematics is its
    /// watchdog's to answer (the measurement then holds the last good pose).
    fn measure(&mut self, t_s: f64) -> Result<Measurement, StopReason> {
        let s = &self.state;
        let period = self.scenario.period_s();
        let result = self
            .sensors
            .measure_at(t_s, &s.pose, &s.twist, &self.q, &self.qd, period);
        let Some(sup) = self.supervisor.as_mut() else {
            return result
                .map_err(|error| StopReason::ForwardKinematicsFailed { error, time_s: t_s });
        };
        let (q_m, rates) = *self.sensors.readings();
        sup.watch(t_s, period, &q_m, &rates, result.as_ref().ok());
        match result {
            Ok(m) => Ok(m),
            Err(error) if sup.trip().is_none() => {
                Err(StopReason::ForwardKinematicsFailed { error, time_s: t_s })
            }
            Err(_) => Ok(Measurement {
                q_m,
                qd_m_s: rates,
                pose: *self.sensors.last_pose(),
                twist: TaskVector::zeros(),
            }),
        }
    }

    /// The reference now, at the middle of the hold and as far ahead as the
    /// controller asks (now again when it asks for nothing).
    fn references(&mut self, t_s: f64) -> Result<(Reference, Reference, Reference), StopReason> {
        let model = &self.scenario.model;
        let trajectory = &self.scenario.trajectory;
        let lookahead = self.lookahead_s;
        let mut at = |time_s: f64| {
            let (x, xd, xdd) = trajectory.evaluate(time_s);
            Reference::from_coordinates(model, &mut self.ref_data, time_s, &x, &xd, &xdd)
                .map_err(|error| StopReason::ReferenceUnreachable { error, time_s })
        };
        let now = at(t_s)?;
        let mid = at(t_s + 0.5 * self.scenario.period_s())?;
        let ahead = if lookahead > 0.0 {
            at(t_s + lookahead)?
        } else {
            now
        };
        Ok((now, mid, ahead))
    }

    /// The controller's command (chokepoint 1: it must be finite) and the
    /// drive target it gives after the force limits.
    fn control(
        &mut self,
        controller: &mut dyn Controller,
        t_s: f64,
        measured: &Measurement,
        [reference, reference_mid, reference_ahead]: &[Reference; 3],
    ) -> Result<(Vector6<f64>, Vector6<f64>), StopReason> {
        let input = ControlInput {
            time_s: t_s,
            period_s: self.scenario.period_s(),
            measured,
            reference,
            reference_mid,
            reference_ahead,
        };
        let period = self.scenario.period_s();
        if let Some(sup) = self.supervisor.as_mut() {
            sup.follow(t_s, &measured.q_m, &reference.q_m);
        }
        let command = match self.supervisor.as_mut() {
            // tripped, the supervisor has the drives: the controller rests
            Some(sup) if sup.trip().is_some() => sup.command(
                t_s,
                period,
                &measured.q_m,
                &measured.qd_m_s,
                &Vector6::zeros(),
            ),
            supervised => {
                let command = controller
                    .step(&input)
                    .map_err(|error| StopReason::ControllerFailed { error, time_s: t_s })?;
                controller.signals(&mut self.signals);
                match supervised {
                    Some(sup) => {
                        sup.command(t_s, period, &measured.q_m, &measured.qd_m_s, &command)
                    }
                    None => command,
                }
            }
        };
        if !command.iter().all(|f| f.is_finite()) {
            return Err(StopReason::NonFinite {
                quantity: "controller output",
                time_s: t_s,
            });
        }
        // what reaches the drives: late if commands are delayed, clamped to
        // the drives' limits, cut by a failing drive
        let arriving = self.faults.delayed(t_s, &command);
        let (mut target, clamped) = self.plant.actuator.saturate(&arriving);
        self.faults.drives(t_s, &mut target);
        self.saturated_ticks += clamped as usize;
        self.peak_n = self.peak_n.max(command.amax());
        if let Some(previous) = self.previous_command {
            self.variation_n += (command - previous).abs().sum();
        }
        self.previous_command = Some(command);
        Ok((command, target))
    }

    /// The tracking statistics of the true state and the tick's row; returns
    /// the position and rotation errors [m, rad].
    fn record(
        &mut self,
        t_s: f64,
        reference: &Reference,
        measured: &Measurement,
        command: &Vector6<f64>,
        target: &Vector6<f64>,
        sink: &mut dyn Sink,
    ) -> Result<(f64, f64), StopReason> {
        let actual = self.state.pose.coordinates();
        let measured = measured.pose.coordinates();
        let mut error = reference.coordinates - actual;
        for e in error.iter_mut().skip(3) {
            *e = wrap_angle(*e);
        }
        let position_error = Vector3::new(error[0], error[1], error[2]).norm();
        let rotation_error = reference.pose.rotation.angle_to(&self.state.pose.rotation);
        self.tracking.position_m.add(position_error);
        self.tracking.orientation_rad.add(rotation_error);
        for (i, s) in self.tracking.per_axis.iter_mut().enumerate() {
            s.add(error[i]);
        }
        let applied = if self.plant.actuator.lag_s > 0.0 {
            self.state.drive_n
        } else {
            *target
        };
        // the plant's kinematics are those of `state` (from `joints` before)
        let wrench = self.plant.jacobian().transpose() * command;
        let tick = Tick {
            time_s: t_s,
            reference: &reference.coordinates,
            actual: &actual,
            error: &error,
            q_m: &self.q,
            q_ref_m: &reference.q_m,
            qd_ref_m_s: &reference.qd_m_s,
            measured: &measured,
            command_n: command,
            applied_n: &applied,
            wrench: &wrench,
            signals: &self.signals,
        };
        self.columns.fill(&tick, &mut self.row);
        sink.record(&self.row)
            .map_err(|e| StopReason::RecordingFailed {
                message: e.to_string(),
                time_s: t_s,
            })?;
        self.recorded += 1;
        Ok((position_error, rotation_error))
    }

    /// The scenario's `[limits]`.
    fn check_limits(
        &self,
        t_s: f64,
        position_error: f64,
        rotation_error: f64,
        command: &Vector6<f64>,
    ) -> Result<(), StopReason> {
        let limits = &self.scenario.limits;
        let checks = [
            (
                "max_position_error_m",
                limits.max_position_error_m,
                position_error,
            ),
            (
                "max_orientation_error_rad",
                limits.max_orientation_error_rad,
                rotation_error,
            ),
            ("max_force_n", limits.max_force_n, command.amax()),
        ];
        for (limit, bound, value) in checks {
            if let Some(bound) = bound {
                if value > bound {
                    return Err(StopReason::LimitExceeded {
                        limit,
                        value,
                        bound,
                        time_s: t_s,
                    });
                }
            }
        }
        Ok(())
    }

    /// The plant's RK4 substeps with `target` held (chokepoint 2 after each:
    /// a finite state, every leg reaching, every joint in its range).
    fn integrate(&mut self, t_s: f64, target: &Vector6<f64>) -> Result<(), StopReason> {
        let substeps = self.scenario.substeps;
        let h = self.scenario.period_s() / substeps as f64;
        let lag = self.plant.actuator.lag_s > 0.0;
        for s in 0..substeps {
            let ts = t_s + s as f64 * h;
            self.state =
                rk4_step(&mut self.plant, &self.state, ts, h, target).map_err(|e| match e {
                    DynamicsError::Kinematics(error) => {
                        StopReason::LegUnreachable { error, time_s: ts }
                    }
                    error => StopReason::PlantFailed { error, time_s: ts },
                })?;
            if !lag {
                self.state.drive_n = *target;
            }
            let time_s = ts + h;
            if !finite_state(&self.state) {
                return Err(StopReason::NonFinite {
                    quantity: "plant state",
                    time_s,
                });
            }
            (self.q, self.qd) = self
                .plant
                .joints(&self.state)
                .map_err(|error| StopReason::LegUnreachable { error, time_s })?;
            if let Some((leg, q_m)) = first_out_of_range(self.plant.model(), &self.q) {
                let range = self.plant.model().legs()[leg].range;
                return Err(StopReason::JointOutOfRange {
                    leg,
                    q_m,
                    range_m: [range.min_m, range.max_m],
                    time_s,
                });
            }
        }
        Ok(())
    }

    /// What the run gives back.
    fn outcome(self, stop: Option<StopReason>, controller: &str, total_s: f64) -> Outcome {
        let simulated_s = self.recorded as f64 * self.scenario.period_s();
        Outcome {
            stop,
            controller: controller.to_string(),
            ticks: self.recorded,
            simulated_s,
            wall_time_s: total_s - self.timing.recording_s,
            timing: self.timing,
            tracking: self.tracking,
            peak_force_n: self.peak_n,
            saturation_time_s: self.saturated_ticks as f64 * self.scenario.period_s(),
            chattering_per_s: if simulated_s > 0.0 {
                self.variation_n / simulated_s
            } else {
                0.0
            },
            initial_state: self.initial_state,
            final_state: self.state,
            columns: self.columns.names().to_vec(),
            trip: self.supervisor.as_ref().and_then(|s| s.trip().cloned()),
        }
    }
}
