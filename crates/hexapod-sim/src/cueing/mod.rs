//! Motion cueing: what a pilot on the platform feels, against what the
//! aircraft would make them feel. [`perception`] models the vestibular
//! organs — otoliths for the specific force, semicircular canals for the
//! angular velocity — as exactly discretized linear filters, so that a
//! cueing law can be judged by the difference of the two perceptions
//! (`docs/motion-cueing.md`).

pub mod judge;
pub mod lti;
pub mod mpc;
pub mod perception;
pub mod qp;
pub mod signal;
pub mod tune;
pub mod washout;

/// A scenario's cueing: the vehicle's motion, the law and what it did.
#[derive(Debug, Clone, PartialEq)]
pub struct CueingSpec {
    /// The law's name, as the scenario gives it (`"classical washout"`).
    pub law: String,
    /// Its rate [Hz].
    pub rate_hz: f64,
    /// The vehicle's motion at the head.
    pub signal: signal::Signal,
    /// The washout's tuning.
    pub washout: washout::WashoutParams,
    /// The largest tilt-coordination rate the law asked for [rad/s].
    pub tilt_rate_max_rad_s: f64,
    /// How long each of the law's steps took [s].
    pub step_times_s: Vec<f64>,
}
