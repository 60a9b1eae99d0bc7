//! The loop's near end: what feeds the controller its reference. A
//! [`ReferenceSource`] answers pose coordinates and their derivatives at a
//! time; the loop turns them into a [`hexapod_control::Reference`] (task
//! and, by inverse kinematics of the nominal model, joint space). A
//! trajectory is one ([`TrajectorySource`]), a cueing law fed by a motion
//! signal another ([`CueingSource`]); a live stream is the next, without a
//! change inside the loop.

mod cueing;

pub use cueing::{build_law, CueingLog, CueingSource};

use hexapod_cueing::LawError;

use crate::scenario::{CueingSpec, Scenario};
use crate::trajectory::{Sample, Trajectory};

/// A source of the reference pose.
///
/// At every tick the loop asks first for the tick's own time, then for
/// times within the tick and ahead of it (the middle of the hold, the
/// controller's lookahead), ticks in increasing order. A source that cannot
/// see ahead (a law stepped by a live stream) answers later times by
/// extrapolating what it has; it always answers (a stream that fails holds
/// or parks), so the loop never waits on it.
pub trait ReferenceSource {
    /// Pose coordinates `[x, y, z, roll, pitch, yaw]` [m, rad] and their
    /// first and second time derivatives at `time_s` [s].
    fn sample(&mut self, time_s: f64) -> Sample;
}

/// A scenario's trajectory as a reference source: analytic in time, so any
/// time can be asked.
#[derive(Debug, Clone, Copy)]
pub struct TrajectorySource<'a> {
    trajectory: &'a Trajectory,
}

impl<'a> TrajectorySource<'a> {
    /// The source of `trajectory`.
    pub fn new(trajectory: &'a Trajectory) -> Self {
        Self { trajectory }
    }
}

impl ReferenceSource for TrajectorySource<'_> {
    #[inline]
    fn sample(&mut self, time_s: f64) -> Sample {
        self.trajectory.evaluate(time_s)
    }
}

/// The reference a scenario's run follows: its trajectory, or its cueing
/// law stepped in the loop.
pub enum ScenarioSource<'a> {
    /// A `[trajectory]`.
    Trajectory(TrajectorySource<'a>),
    /// A `[cueing]` law (the run's: `ControllerEntry::cueing`).
    Cueing(Box<CueingSource<'a>>),
}

impl<'a> ScenarioSource<'a> {
    /// The source of a run of `scenario` whose reference `cueing` makes
    /// (none: the scenario's trajectory); an error where the law cannot be
    /// made (the clairvoyant reference's plan failing, say).
    pub fn new(scenario: &'a Scenario, cueing: Option<&'a CueingSpec>) -> Result<Self, LawError> {
        Ok(match cueing {
            Some(spec) => Self::Cueing(Box::new(CueingSource::new(
                spec,
                &scenario.model,
                scenario.duration_s,
            )?)),
            None => Self::Trajectory(TrajectorySource::new(&scenario.trajectory)),
        })
    }

    /// What the cueing law did, for a cueing run.
    pub fn into_log(self) -> Option<CueingLog> {
        match self {
            Self::Trajectory(_) => None,
            Self::Cueing(c) => Some(c.into_log()),
        }
    }
}

impl ReferenceSource for ScenarioSource<'_> {
    #[inline]
    fn sample(&mut self, time_s: f64) -> Sample {
        match self {
            Self::Trajectory(t) => t.sample(time_s),
            Self::Cueing(c) => c.sample(time_s),
        }
    }
}
