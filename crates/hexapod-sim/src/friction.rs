//! Actuator friction of the plant: Coulomb plus viscous, a Stribeck rise at
//! low speed, coefficients that drift in time (Wu & Gu's "fast-varying"
//! screw friction), and a regularized sign so that fixed-step integration
//! stays accurate through leg reversals.
//!
//! ```text
//! f(q̇, t) = s(t)·[(fc + fs·exp(−(q̇/vs)²))·σ(q̇) + b·q̇],   σ(q̇) = tanh(q̇/ε)
//! s(t)    = 1 + A·sin(2π t/T_d + 2π i/6)        (leg i, 0-based)
//! ```

use std::f64::consts::TAU;

use hexapod_core::model::leg::sign;
use hexapod_core::model::LEGS;
use nalgebra::Vector6;

/// The plant's friction law, per leg.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantFriction {
    /// Coulomb force per leg [N].
    pub coulomb_n: Vector6<f64>,
    /// Viscous coefficient per leg [N·s/m].
    pub viscous_n_s_m: Vector6<f64>,
    /// Extra force at rest above Coulomb, the Stribeck peak [N].
    pub stribeck_n: f64,
    /// Speed at which the Stribeck term has fallen to 1/e [m/s].
    pub stribeck_velocity_m_s: f64,
    /// Regularization `ε` of the sign [m/s]; 0 for a sharp sign.
    pub smoothing_m_s: f64,
    /// Relative amplitude `A` of the drift of every coefficient [-].
    pub drift_amplitude: f64,
    /// Period `T_d` of the drift [s].
    pub drift_period_s: f64,
}

impl PlantFriction {
    /// The friction force [N] on leg `leg` (0-based) at rate `qd_m_s` [m/s] and
    /// time `t_s` [s], positive when it opposes an extending leg.
    #[inline]
    pub fn force_n(&self, leg: usize, qd_m_s: f64, t_s: f64) -> f64 {
        let s = if self.drift_amplitude == 0.0 {
            1.0
        } else {
            1.0 + self.drift_amplitude
                * (TAU * t_s / self.drift_period_s + TAU * leg as f64 / LEGS as f64).sin()
        };
        let sigma = if self.smoothing_m_s > 0.0 {
            (qd_m_s / self.smoothing_m_s).tanh()
        } else {
            sign(qd_m_s)
        };
        let stribeck = if self.stribeck_n == 0.0 {
            0.0
        } else {
            self.stribeck_n * (-(qd_m_s / self.stribeck_velocity_m_s).powi(2)).exp()
        };
        s * ((self.coulomb_n[leg] + stribeck) * sigma + self.viscous_n_s_m[leg] * qd_m_s)
    }

    /// Friction forces on all legs [N].
    #[inline]
    pub fn forces_n(&self, rates_m_s: &Vector6<f64>, t_s: f64) -> Vector6<f64> {
        Vector6::from_fn(|i, _| self.force_n(i, rates_m_s[i], t_s))
    }
}
