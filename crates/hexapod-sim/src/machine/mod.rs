//! The loop's far end: what the controller drives. A [`Machine`] measures
//! itself, takes six forces and runs for a tick; the loop
//! (`run.rs`) knows nothing else of it. Today's one implementation is
//! [`SimulatedMachine`], the scenario's plant with its sensors, drives and
//! injected faults; a machine on the network answers the same calls.

mod simulated;

use hexapod_control::Measurement;
use hexapod_core::kinematics::FkError;
use hexapod_core::Pose;
use nalgebra::Vector6;

pub use simulated::SimulatedMachine;

use crate::plant::PlantState;
use crate::stop::StopReason;

/// What the sensors gave at a tick.
#[derive(Debug, Clone)]
pub struct Sensed {
    /// The joint readings [m] and their rates [m/s], as the encoders and
    /// the rate estimate give them (the supervisor watches these).
    pub readings: (Vector6<f64>, Vector6<f64>),
    /// The measurement the controller is given, or why forward kinematics
    /// of the readings failed (the supervisor's watchdog may answer it).
    pub measurement: Result<Measurement, FkError>,
    /// The last pose the sensors gave: what a measurement holds when
    /// forward kinematics fails under a supervisor.
    pub last_pose: Pose,
}

/// What the recording and the tracking figures see of a machine at a tick:
/// the truth for a simulated plant; for a real machine, the best it knows.
#[derive(Debug, Clone, Copy)]
pub struct MachineView<'a> {
    /// The platform's pose.
    pub pose: &'a Pose,
    /// The actuated coordinates `q` [m].
    pub q_m: &'a Vector6<f64>,
    /// The forces the drives deliver [N].
    pub applied_n: &'a Vector6<f64>,
    /// The Jacobian at this state (twist → `q̇`), for the commanded wrench `Jᵀ·F`.
    pub jacobian: &'a nalgebra::Matrix6<f64>,
}

/// A machine the loop drives, one control tick at a time: [`Machine::measure`],
/// then [`Machine::drive`] with the tick's forces, then
/// [`Machine::advance`] over the tick with them held.
pub trait Machine {
    /// Read the sensors at the tick at `t_s` [s]; a stop when the machine
    /// cannot be at that tick at all (a leg that no longer reaches).
    fn measure(&mut self, t_s: f64) -> Result<Sensed, StopReason>;

    /// Send `command_n` [N] to the drives at `t_s`; returns whether a drive
    /// clamped it to its limit.
    fn drive(&mut self, t_s: f64, command_n: &Vector6<f64>) -> bool;

    /// Run over the tick from `t_s` with the drives' target held (a
    /// simulated plant integrates; a real one waits for the next cycle). A
    /// joint out of its range, a state that stops being finite or a
    /// failed step stops the run.
    fn advance(&mut self, t_s: f64) -> Result<(), StopReason>;

    /// The machine now, for the recording and the tracking figures.
    fn view(&self) -> MachineView<'_>;

    /// Its state now (pose, twist, drive forces).
    fn state(&self) -> PlantState;
}
