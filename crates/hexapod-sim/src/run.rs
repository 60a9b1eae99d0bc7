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

use hexapod_control::{ControlInput, Controller, Measurement, MidReference, Reference};
use hexapod_core::math::wrap_angle;
use hexapod_core::{Data, Model, TaskVector};
use nalgebra::{Vector3, Vector6};

use crate::columns::{Columns, Tick};
use crate::machine::{Machine, SimulatedMachine};
use crate::plant::PlantState;
use crate::record::Sink;
use crate::reference::{CueingLog, ReferenceSource, ScenarioSource};
use crate::scenario::{ControllerEntry, Limits, Scenario};
use crate::supervisor::{Supervisor, SupervisorSpec};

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
    /// What the cueing law did, for a run whose reference it made.
    pub cueing: Option<CueingLog>,
}

impl Outcome {
    /// The outcome of a run that could not start: no tick, the plant at
    /// home, `stop` why.
    fn not_started(scenario: &Scenario, stop: StopReason) -> Self {
        let home = PlantState {
            pose: *scenario.model.home(),
            twist: TaskVector::zeros(),
            drive_n: Vector6::zeros(),
        };
        Outcome {
            stop: Some(stop),
            controller: String::new(),
            ticks: 0,
            simulated_s: 0.0,
            wall_time_s: 0.0,
            timing: Timing::default(),
            tracking: Tracking::default(),
            peak_force_n: 0.0,
            saturation_time_s: 0.0,
            chattering_per_s: 0.0,
            initial_state: home,
            final_state: home,
            columns: Vec::new(),
            trip: None,
            cueing: None,
        }
    }
}

/// Seconds since `clock`, which moves to now.
#[inline]
fn lap(clock: &mut Instant) -> f64 {
    let now = Instant::now();
    let dt = (now - *clock).as_secs_f64();
    *clock = now;
    dt
}

/// Run `entry` of `scenario` (its reference: the scenario's trajectory or
/// the entry's cueing law) with `controller`, built from the entry,
/// handing every tick's row to `sink`. `progress(done, total)` is called
/// about a hundred times.
pub fn run(
    scenario: &Scenario,
    entry: &ControllerEntry,
    controller: &mut dyn Controller,
    sink: &mut dyn Sink,
    progress: &mut dyn FnMut(usize, usize),
) -> Outcome {
    run_until(
        scenario,
        entry,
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
    entry: &ControllerEntry,
    controller: &mut dyn Controller,
    sink: &mut dyn Sink,
    progress: &mut dyn FnMut(usize, usize),
    stop_flag: &AtomicBool,
) -> Outcome {
    let mut reference = match ScenarioSource::new(scenario, entry.cueing.as_ref()) {
        Ok(source) => source,
        Err(e) => {
            let reason = StopReason::SourceFailed {
                message: e.to_string(),
                time_s: 0.0,
            };
            return Outcome::not_started(scenario, reason);
        }
    };
    let start = {
        let model = &scenario.model;
        let (x0, v0, a0) = reference.sample(0.0);
        Reference::from_coordinates(
            model,
            &mut model.make_data(),
            0.0,
            &(x0 + scenario.initial_offset),
            &v0,
            &a0,
        )
    };
    let start = match start {
        Ok(start) => start,
        Err(error) => {
            let reason = StopReason::ReferenceUnreachable { error, time_s: 0.0 };
            return Outcome::not_started(scenario, reason);
        }
    };
    let mut machine = SimulatedMachine::new(scenario, &start);
    let mut outcome = run_loop(
        &LoopSettings::of(scenario),
        &mut reference,
        &mut machine,
        controller,
        sink,
        progress,
        stop_flag,
    );
    outcome.cueing = reference.into_log();
    outcome
}

/// What the loop needs to know beyond its two ends and the controller.
#[derive(Debug, Clone, Copy)]
pub struct LoopSettings<'a> {
    /// The model the reference is mapped to joint space with (the nominal one).
    pub model: &'a Model,
    /// The control period [s].
    pub period_s: f64,
    /// How many ticks to run.
    pub ticks: usize,
    /// Limits that stop the run.
    pub limits: Limits,
    /// The supervisor, if any.
    pub supervisor: Option<SupervisorSpec>,
}

impl<'a> LoopSettings<'a> {
    /// A scenario's.
    pub fn of(scenario: &'a Scenario) -> Self {
        Self {
            model: &scenario.model,
            period_s: scenario.period_s(),
            ticks: scenario.ticks(),
            limits: scenario.limits,
            supervisor: scenario.supervisor,
        }
    }
}

/// The loop between any reference source and any machine: at every tick,
/// measure, reference, control (through the supervisor), record, limits,
/// advance. `progress(done, total)` is called about a hundred times; `stop`
/// ends the run at the next tick with [`StopReason::Interrupted`].
pub fn run_loop(
    settings: &LoopSettings<'_>,
    reference: &mut dyn ReferenceSource,
    machine: &mut dyn Machine,
    controller: &mut dyn Controller,
    sink: &mut dyn Sink,
    progress: &mut dyn FnMut(usize, usize),
    stop_flag: &AtomicBool,
) -> Outcome {
    controller.reset();
    let ticks = settings.ticks;
    let mut run = Loop::start(
        settings,
        machine,
        reference,
        &controller.signal_names(),
        controller.lookahead_s(),
        controller.mid_reference(),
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
                    time_s: k as f64 * settings.period_s,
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
    let period = settings.period_s;
    if let Err(e) = sink.finish() {
        stop.get_or_insert(StopReason::RecordingFailed {
            message: e.to_string(),
            time_s: run.recorded as f64 * period,
        });
    }
    progress(run.recorded, ticks);
    run.outcome(stop, controller.name(), total)
}

/// The source's reference at `time_s` [s], joint space by inverse
/// kinematics of `model` included.
fn full_reference(
    model: &Model,
    data: &mut Data,
    source: &mut dyn ReferenceSource,
    time_s: f64,
) -> Result<Reference, StopReason> {
    let (x, xd, xdd) = source.sample(time_s);
    Reference::from_coordinates(model, data, time_s, &x, &xd, &xdd)
        .map_err(|error| StopReason::ReferenceUnreachable { error, time_s })
}

/// The loop's state between ticks: its two ends, the reference's scratch,
/// the row being recorded and the running statistics.
struct Loop<'s, 'm> {
    settings: &'s LoopSettings<'s>,
    machine: &'m mut dyn Machine,
    reference: &'m mut dyn ReferenceSource,
    ref_data: Data,
    initial_state: PlantState,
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
    /// What it reads of the reference at the middle of the hold.
    mid: MidReference,
    /// The supervisor, if the run has one.
    supervisor: Option<Supervisor>,
}

impl<'s, 'm> Loop<'s, 'm> {
    fn start(
        settings: &'s LoopSettings<'s>,
        machine: &'m mut dyn Machine,
        reference: &'m mut dyn ReferenceSource,
        signal_names: &[String],
        lookahead_s: f64,
        mid: MidReference,
    ) -> Self {
        let model = settings.model;
        let columns = Columns::new(signal_names, model.legs()[0].kind.coordinate_unit());
        Self {
            settings,
            initial_state: machine.state(),
            machine,
            reference,
            supervisor: settings.supervisor.map(|spec| Supervisor::new(spec, model)),
            ref_data: model.make_data(),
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
            mid,
        }
    }

    /// One control tick `k`: sensors, reference, controller, recording,
    /// limits, then the machine's tick with the command held. Each phase is
    /// timed from the previous phase's end.
    fn tick(
        &mut self,
        k: usize,
        controller: &mut dyn Controller,
        sink: &mut dyn Sink,
    ) -> Result<(), StopReason> {
        let t = k as f64 * self.settings.period_s;
        let mut clock = Instant::now();
        let measured = self.measure(t)?;
        self.timing.sensors_s += lap(&mut clock);
        let references = self.references(t)?;
        self.timing.reference_s += lap(&mut clock);
        let command = self.control(controller, t, &measured, &references)?;
        self.timing.controller_s += lap(&mut clock);
        let errors = self.record(t, &references[0], &measured, &command, sink);
        self.timing.recording_s += lap(&mut clock);
        let (position_error, rotation_error) = errors?;
        self.check_limits(t, position_error, rotation_error, &command)?;
        let advanced = self.machine.advance(t);
        self.timing.dynamics_s += lap(&mut clock);
        advanced
    }

    /// What the sensors give. With a supervisor it watches the readings
    /// first, and a failure of forward kinematics is its watchdog's to
    /// answer (the measurement then holds the last good pose).
    fn measure(&mut self, t_s: f64) -> Result<Measurement, StopReason> {
        let period = self.settings.period_s;
        let sensed = self.machine.measure(t_s)?;
        let Some(sup) = self.supervisor.as_mut() else {
            return sensed
                .measurement
                .map_err(|error| StopReason::ForwardKinematicsFailed { error, time_s: t_s });
        };
        let (q_m, rates) = sensed.readings;
        sup.watch(t_s, period, &q_m, &rates, sensed.measurement.as_ref().ok());
        match sensed.measurement {
            Ok(m) => Ok(m),
            Err(error) if sup.trip().is_none() => {
                Err(StopReason::ForwardKinematicsFailed { error, time_s: t_s })
            }
            Err(_) => Ok(Measurement {
                q_m,
                qd_m_s: rates,
                pose: sensed.last_pose,
                twist: TaskVector::zeros(),
            }),
        }
    }

    /// The reference now, at the middle of the hold (as much of it as the
    /// controller reads) and as far ahead as it asks (now again where it
    /// asks for nothing).
    fn references(&mut self, t_s: f64) -> Result<[Reference; 3], StopReason> {
        let model = self.settings.model;
        let source = &mut *self.reference;
        let data = &mut self.ref_data;
        let now = full_reference(model, data, source, t_s)?;
        let mid_s = t_s + 0.5 * self.settings.period_s;
        let mid = match self.mid {
            MidReference::Full => full_reference(model, data, source, mid_s)?,
            MidReference::None => now,
            MidReference::TaskSpace => {
                let (x, xd, xdd) = source.sample(mid_s);
                Reference::task_space(mid_s, &x, &xd, &xdd)
            }
        };
        let ahead = if self.lookahead_s > 0.0 {
            full_reference(model, data, source, t_s + self.lookahead_s)?
        } else {
            now
        };
        Ok([now, mid, ahead])
    }

    /// The controller's command (chokepoint 1: it must be finite), through
    /// the supervisor, sent to the machine's drives.
    fn control(
        &mut self,
        controller: &mut dyn Controller,
        t_s: f64,
        measured: &Measurement,
        [reference, reference_mid, reference_ahead]: &[Reference; 3],
    ) -> Result<Vector6<f64>, StopReason> {
        let period = self.settings.period_s;
        let input = ControlInput {
            time_s: t_s,
            period_s: period,
            measured,
            reference,
            reference_mid,
            reference_ahead,
        };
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
        let clamped = self.machine.drive(t_s, &command);
        self.saturated_ticks += clamped as usize;
        self.peak_n = self.peak_n.max(command.amax());
        if let Some(previous) = self.previous_command {
            self.variation_n += (command - previous).abs().sum();
        }
        self.previous_command = Some(command);
        Ok(command)
    }

    /// The tracking statistics of the machine's state and the tick's row;
    /// returns the position and rotation errors [m, rad].
    fn record(
        &mut self,
        t_s: f64,
        reference: &Reference,
        measured: &Measurement,
        command: &Vector6<f64>,
        sink: &mut dyn Sink,
    ) -> Result<(f64, f64), StopReason> {
        let view = self.machine.view();
        let actual = view.pose.coordinates();
        let measured = measured.pose.coordinates();
        let mut error = reference.coordinates - actual;
        for e in error.iter_mut().skip(3) {
            *e = wrap_angle(*e);
        }
        let position_error = Vector3::new(error[0], error[1], error[2]).norm();
        let rotation_error = reference.pose.rotation.angle_to(&view.pose.rotation);
        self.tracking.position_m.add(position_error);
        self.tracking.orientation_rad.add(rotation_error);
        for (i, s) in self.tracking.per_axis.iter_mut().enumerate() {
            s.add(error[i]);
        }
        let wrench = view.jacobian.transpose() * command;
        let tick = Tick {
            time_s: t_s,
            reference: &reference.coordinates,
            actual: &actual,
            error: &error,
            q_m: view.q_m,
            q_ref_m: &reference.q_m,
            qd_ref_m_s: &reference.qd_m_s,
            measured: &measured,
            command_n: command,
            applied_n: view.applied_n,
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

    /// The run's limits.
    fn check_limits(
        &self,
        t_s: f64,
        position_error: f64,
        rotation_error: f64,
        command: &Vector6<f64>,
    ) -> Result<(), StopReason> {
        let limits = &self.settings.limits;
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

    /// What the run gives back.
    fn outcome(self, stop: Option<StopReason>, controller: &str, total_s: f64) -> Outcome {
        let period = self.settings.period_s;
        let simulated_s = self.recorded as f64 * period;
        Outcome {
            stop,
            controller: controller.to_string(),
            ticks: self.recorded,
            simulated_s,
            wall_time_s: total_s - self.timing.recording_s,
            timing: self.timing,
            tracking: self.tracking,
            peak_force_n: self.peak_n,
            saturation_time_s: self.saturated_ticks as f64 * period,
            chattering_per_s: if simulated_s > 0.0 {
                self.variation_n / simulated_s
            } else {
                0.0
            },
            initial_state: self.initial_state,
            final_state: self.machine.state(),
            columns: self.columns.names().to_vec(),
            trip: self.supervisor.as_ref().and_then(|s| s.trip().cloned()),
            cueing: None,
        }
    }
}
