//! The layout of the parameter vector `p` of the regressor
//! `Y(x, ẋ, ẍ)·p = M·ẍ + h + Jᵀf(q̇)`, built from the blocks each kind of leg
//! declares when the model is validated:
//!
//! | entries | parameters |
//! | --- | --- |
//! | 0 | platform mass `m` [kg] |
//! | 1..4 | platform first moment `m·c` in {P} [kg·m] |
//! | 4..10 | platform inertia about the {P} origin in {P}: `Ixx, Iyy, Izz, Ixy, Ixz, Iyz` [kg·m²] |
//! | then, leg by leg | that leg's block (`crate::leg::parameter_names`: six for UPS, five for PUS) |
//! | then, leg by leg | Coulomb `fc` [N], Stribeck excess `fs − fc` [N], viscous `b` [N·s/m] |
//!
//! The vector and the regressor have the fixed size [`MAX_PARAMETERS`]; the
//! entries past [`ParameterLayout::len`] are zero.

use super::leg::Leg;
use super::LEGS;
use crate::leg::{self, MAX_LEG_PARAMETERS};

/// Inertial parameters of the platform (a rigid body).
pub const PLATFORM_PARAMETERS: usize = 10;
/// Friction parameters per leg.
pub const FRICTION_PARAMETERS: usize = 3;
/// The fixed capacity of the parameter vector.
pub const MAX_PARAMETERS: usize =
    PLATFORM_PARAMETERS + LEGS * MAX_LEG_PARAMETERS + LEGS * FRICTION_PARAMETERS;
/// Index of the platform mass.
pub const PLATFORM_MASS: usize = 0;
/// Index of the first of the three platform first moments.
pub const PLATFORM_FIRST_MOMENT: usize = 1;
/// Index of the first of the six platform inertia entries.
pub const PLATFORM_INERTIA: usize = 4;

/// Where each block of the parameter vector starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ParameterLayout {
    leg_start: [usize; LEGS],
    leg_len: [usize; LEGS],
    friction_start: usize,
}

impl ParameterLayout {
    /// The layout for these legs.
    pub fn new(legs: &[Leg; LEGS]) -> Self {
        let mut leg_start = [0; LEGS];
        let mut leg_len = [0; LEGS];
        let mut next = PLATFORM_PARAMETERS;
        for (i, l) in legs.iter().enumerate() {
            leg_start[i] = next;
            leg_len[i] = leg::parameters(&l.kind).len();
            next += leg_len[i];
        }
        Self {
            leg_start,
            leg_len,
            friction_start: next,
        }
    }

    /// Number of parameters in use.
    pub fn len(&self) -> usize {
        self.friction_start + LEGS * FRICTION_PARAMETERS
    }

    /// Whether the layout is empty (never: the platform is always there).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Index of inertial parameter `k` of leg `leg` (both 0-based).
    #[inline]
    pub fn leg(&self, leg: usize, k: usize) -> usize {
        debug_assert!(k < self.leg_len[leg]);
        self.leg_start[leg] + k
    }

    /// Number of inertial parameters of leg `leg`.
    #[inline]
    pub fn leg_len(&self, leg: usize) -> usize {
        self.leg_len[leg]
    }

    /// Index of the Coulomb friction of leg `leg` (0-based).
    #[inline]
    pub fn coulomb(&self, leg: usize) -> usize {
        self.friction_start + FRICTION_PARAMETERS * leg
    }

    /// Index of the Stribeck excess `fs − fc` of leg `leg` (0-based).
    #[inline]
    pub fn stribeck(&self, leg: usize) -> usize {
        self.coulomb(leg) + 1
    }

    /// Index of the viscous friction of leg `leg` (0-based).
    #[inline]
    pub fn viscous(&self, leg: usize) -> usize {
        self.coulomb(leg) + 2
    }
}
