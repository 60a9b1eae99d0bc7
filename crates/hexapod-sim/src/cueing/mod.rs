//! Motion cueing: what a pilot on the platform feels, against what the
//! aircraft would make them feel. [`perception`] models the vestibular
//! organs — otoliths for the specific force, semicircular canals for the
//! angular velocity — as exactly discretized linear filters, so that a
//! cueing law can be judged by the difference of the two perceptions
//! (`docs/motion-cueing.md`).

pub mod clairvoyant;
pub mod judge;
pub mod lti;
pub mod mpc;
pub mod optimal;
pub mod perception;
pub mod prediction;
mod programme;
pub mod qp;
pub mod riccati;
pub mod safety;
pub mod signal;
pub mod tune;
pub mod washout;

/// Why a cueing law could not be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LawError {
    /// The MPC's.
    #[error(transparent)]
    Mpc(#[from] mpc::MpcError),
    /// The optimal washout's.
    #[error(transparent)]
    Optimal(#[from] optimal::OptimalError),
    /// The clairvoyant reference's.
    #[error(transparent)]
    Clairvoyant(#[from] clairvoyant::ClairvoyantError),
}

/// A scenario's cueing: the vehicle's motion, the law and what it did.
#[derive(Debug, Clone, PartialEq)]
pub struct CueingSpec {
    /// The run's name (the `label` key, else the law's).
    pub label: String,
    /// The law's name, as the scenario gives it (`"classical washout"`,
    /// `"optimal washout"`, `"mpc"`, `"clairvoyant"`).
    pub law: String,
    /// Its rate [Hz].
    pub rate_hz: f64,
    /// The vehicle's motion at the head.
    pub signal: signal::Signal,
    /// The pilot's head in {P} [m] (where the motion is felt).
    pub head_m: nalgebra::Vector3<f64>,
    /// The washout's tuning (the MPC's fall-back too).
    pub washout: washout::WashoutParams,
    /// The MPC's tuning, for the law `"mpc"`.
    pub mpc: Option<mpc::MpcParams>,
    /// The optimal washout's tuning, for the law `"optimal washout"`.
    pub optimal: Option<optimal::OptimalParams>,
    /// The largest tilt-coordination rate the law asked for [rad/s].
    pub tilt_rate_max_rad_s: f64,
    /// How long each of the law's steps took [s].
    pub step_times_s: Vec<f64>,
    /// Steps that gave up their own solve (failed or overran): the last
    /// plan followed, or the washout's step taken.
    pub fallbacks: usize,
    /// Of those, the steps the washout took (no plan fresh enough).
    pub washout_steps: usize,
    /// Steps whose cue the safety layer drew toward home to keep every
    /// actuator inside its stroke by the margin.
    pub safety_limited_steps: usize,
}
