//! hexapod-cueing — motion cueing: what a pilot on the platform feels,
//! against what the aircraft would make them feel. [`perception`] models the vestibular
//! organs — otoliths for the specific force, semicircular canals for the
//! angular velocity — as exactly discretized linear filters, so that a
//! cueing law can be judged by the difference of the two perceptions
//! (`docs/motion-cueing.md`).

pub mod clairvoyant;
mod config;
pub mod cue;
pub mod evaluate;
pub mod judge;
pub mod law;
pub mod lti;
pub mod mpc;
pub mod optimal;
pub mod perception;
pub mod prediction;
mod programme;
pub mod qp;
pub mod registry;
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
    /// The safety layer's: the drives' capacity at home could not be found.
    #[error("safety layer: the joint acceleration capacity at home: {0}")]
    Safety(#[from] hexapod_core::DynamicsError),
}
