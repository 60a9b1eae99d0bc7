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
//! ([`newton_euler`], [`lagrange`]) and in linear form ([`regressor`]).

mod energy;
mod forward;
mod inverse;
pub mod lagrange;
pub mod momentum;
pub mod newton_euler;
pub mod regressor;

pub use energy::{kinetic_energy, potential_energy, power, Power};
pub use forward::{forward, forward_at_current_pose, mass_matrix};
pub use inverse::inverse;

use crate::data::Data;
use crate::model::Model;

/// Whether the actuator friction of the model enters a computation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrictionMode {
    /// Coulomb plus viscous friction from the model file.
    Included,
    /// No friction.
    Excluded,
}

/// Friction forces [N] at the actuator rates in `data.rates_m_s`, written to
/// `data.friction_forces_n` (zero when excluded).
pub(crate) fn friction_forces(model: &Model, data: &mut Data, mode: FrictionMode) {
    for (i, leg) in model.legs().iter().enumerate() {
        data.friction_forces_n[i] = match mode {
            FrictionMode::Included => leg.friction.force_n(data.rates_m_s[i]),
            FrictionMode::Excluded => 0.0,
        };
    }
}
