//! Rigid-body dynamics of the platform, the leg bodies and the rotors, in
//! task space:
//!
//! ```text
//! M(x)·ẍ + h(x, ẋ) = Jᵀ·(F − f(q̇)) + W
//! ```
//!
//! `ẍ = [a; α]` is the acceleration of the {P} origin and the angular
//! acceleration of {P}, both in {B}; `F` the actuator forces, `f(q̇)` the
//! friction forces, `W` an external wrench `[force; moment about the {P}
//! origin]` in {B}. The left side is computed two independent ways
//! ([`newton_euler`], [`lagrange`]), in linear form ([`regressor`]), in
//! momentum form ([`momentum`]) and in Slotine–Li form `M ẍ + C ẋ + G` with
//! `Ṁ − 2C` skew ([`coriolis`]).

pub mod coriolis;
mod energy;
mod forward;
mod inverse;
pub mod lagrange;
pub mod momentum;
pub mod newton_euler;
pub mod regressor;

pub use coriolis::{coriolis, coriolis_matrix, gravity, slotine_li};
pub use energy::{kinetic_energy, potential_energy, power, Power};
pub use forward::{forward, forward_at_current_pose, mass_matrix};
pub use inverse::{inverse, static_forces};

use crate::data::Data;
use crate::kinematics::IkError;
use crate::model::Model;

/// Why the dynamics gave no forces or accelerations.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// Some leg cannot reach the pose.
    #[error("no inverse kinematics at this pose: {0}")]
    Kinematics(#[from] IkError),
    /// `Jᵀ` cannot be inverted: at a parallel singularity the legs cannot
    /// hold every wrench.
    #[error("the pose is at a parallel singularity: Jᵀ cannot be inverted, so the legs cannot hold every wrench")]
    SingularJacobian,
    /// The mass matrix is not positive definite (a model never gives this;
    /// values too large for floating point do).
    #[error(
        "the mass matrix is not positive definite (are the inputs finite and of a physical size?)"
    )]
    MassMatrix,
    /// A result is not finite: the inputs overflowed.
    #[error("the result is not finite: the inputs overflow floating point")]
    Overflow,
}

/// Whether the actuator friction of the model enters a computation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrictionMode {
    /// The model's friction law (Coulomb, Stribeck, viscous; `JointFriction`).
    Included,
    /// No friction.
    Excluded,
}

/// Friction forces [N] at the rates in `data.qd_m_s`, written to
/// `data.friction_forces_n` (zero when excluded).
pub(crate) fn friction_forces(model: &Model, data: &mut Data, mode: FrictionMode) {
    for (i, leg) in model.legs().iter().enumerate() {
        data.friction_forces_n[i] = match mode {
            FrictionMode::Included => leg.friction.force_n(data.qd_m_s[i]),
            FrictionMode::Excluded => 0.0,
        };
    }
}
