//! The loop's near end: what feeds the controller its reference. A
//! [`ReferenceSource`] answers pose coordinates and their derivatives at a
//! time; the loop turns them into a [`hexapod_control::Reference`] (task
//! and, by inverse kinematics of the nominal model, joint space). A
//! trajectory is one ([`TrajectorySource`]); a cueing law fed by a motion
//! signal or a live stream is another, without a change inside the loop.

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
