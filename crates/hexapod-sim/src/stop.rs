//! Why a run ended before its duration: typed reasons, each with the time
//! and what failed, and a sentence for people.

use std::fmt;

use hexapod_control::ControlError;
use hexapod_core::kinematics::FkError;
use hexapod_core::{DynamicsError, IkError};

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
    /// The reference source could not start (a cueing law whose plan
    /// failed).
    SourceFailed {
        /// Why.
        message: String,
        /// When [s].
        time_s: f64,
    },
    /// The user asked the run to stop (Ctrl-C).
    Interrupted {
        /// When [s].
        time_s: f64,
    },
}

impl StopReason {
    /// The kind of stop in a few words, without the numbers (to count stops
    /// by kind across many runs).
    pub fn kind(&self) -> &'static str {
        match self {
            StopReason::JointOutOfRange { .. } => "joint out of range",
            StopReason::LegUnreachable { .. } => "leg cannot reach",
            StopReason::ReferenceUnreachable { .. } => "reference unreachable",
            StopReason::ControllerFailed { .. } => "controller failed",
            StopReason::PlantFailed { .. } => "plant failed",
            StopReason::ForwardKinematicsFailed { .. } => "forward kinematics failed",
            StopReason::NonFinite { .. } => "not finite",
            StopReason::LimitExceeded { .. } => "limit exceeded",
            StopReason::RecordingFailed { .. } => "recording failed",
            StopReason::SourceFailed { .. } => "reference source failed",
            StopReason::Interrupted { .. } => "interrupted",
        }
    }

    /// When the run stopped [s].
    pub fn time_s(&self) -> f64 {
        match self {
            StopReason::JointOutOfRange { time_s, .. }
            | StopReason::LegUnreachable { time_s, .. }
            | StopReason::ReferenceUnreachable { time_s, .. }
            | StopReason::ControllerFailed { time_s, .. }
            | StopReason::PlantFailed { time_s, .. }
            | StopReason::ForwardKinematicsFailed { time_s, .. }
            | StopReason::NonFinite { time_s, .. }
            | StopReason::LimitExceeded { time_s, .. }
            | StopReason::RecordingFailed { time_s, .. }
            | StopReason::SourceFailed { time_s, .. }
            | StopReason::Interrupted { time_s } => *time_s,
        }
    }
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
            StopReason::SourceFailed { message, time_s } => {
                write!(
                    f,
                    "the reference source failed at t = {time_s:.4} s: {message}"
                )
            }
            StopReason::Interrupted { time_s } => {
                write!(f, "interrupted at t = {time_s:.4} s")
            }
        }
    }
}
