//! Friction of the plant: the model's law per joint (`JointFriction`:
//! Coulomb with a Stribeck rise, viscous, a regularized sign), with
//! coefficients the scenario may change and that may drift in time (Wu & Gu's
//! "fast-varying" screw friction):
//!
//! ```text
//! f(q̇, t) = s(t)·[(fc + (fs − fc)·exp(−(q̇/vs)²))·σ(q̇) + b·q̇],   σ(q̇) = tanh(q̇/ε)
//! s(t)    = 1 + A·sin(2π t/T_d + 2π i/6)        (leg i, 0-based)
//! ```

use std::f64::consts::TAU;

use hexapod_core::model::{JointFriction, LEGS};
use nalgebra::Vector6;

/// The plant's friction law, per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantFriction {
    /// The law of each joint, leg 1 first.
    pub joints: [JointFriction; LEGS],
    /// Relative amplitude `A` of the drift of every force coefficient [-].
    pub drift_amplitude: f64,
    /// Period `T_d` of the drift [s].
    pub drift_period_s: f64,
}

impl PlantFriction {
    /// The drift factor `s(t)` of joint `leg` (0-based) at `t_s` [s].
    #[inline]
    pub fn drift(&self, leg: usize, t_s: f64) -> f64 {
        if self.drift_amplitude == 0.0 {
            1.0
        } else {
            1.0 + self.drift_amplitude
                * (TAU * t_s / self.drift_period_s + TAU * leg as f64 / LEGS as f64).sin()
        }
    }

    /// The friction force [N] on joint `leg` (0-based) at rate `qd_m_s` [m/s]
    /// and time `t_s` [s], positive when it opposes a rising `q`.
    #[inline]
    pub fn force_n(&self, leg: usize, qd_m_s: f64, t_s: f64) -> f64 {
        self.drift(leg, t_s) * self.joints[leg].force_n(qd_m_s)
    }

    /// Friction forces on all joints [N].
    #[inline]
    pub fn forces_n(&self, rates_m_s: &Vector6<f64>, t_s: f64) -> Vector6<f64> {
        Vector6::from_fn(|i, _| self.force_n(i, rates_m_s[i], t_s))
    }
}
