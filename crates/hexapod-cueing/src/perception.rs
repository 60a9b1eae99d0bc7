//! The vestibular model: what a pilot perceives of the specific force and
//! the angular velocity at the head, in the head frame (x forward, y left,
//! z up; `docs/conventions.md`).
//!
//! - Otoliths, per axis: `K(τa s + 1) / ((τL s + 1)(τs s + 1))`, K = 0.4,
//!   τa = 13.2 s, τL = 5.33 s, τs = 0.66 s; input the specific force
//!   [m/s²], output the perceived specific force in the same units (×K at
//!   steady state).
//! - Semicircular canals, per axis: `(1/τs) s² / ((s + 1/τa)(s + 1/τL)(s +
//!   1/τs))`, τL = 6.1 s (roll), 5.3 s (pitch), 10.2 s (yaw), τs = 0.1 s,
//!   τa = 30 s (adaptation); input the angular velocity [rad/s], output the
//!   perceived angular velocity (unit gain in the band between 1/τL and
//!   1/τs).
//! - Thresholds of perception: 0.063, 0.057, 0.154 m/s² (fore-aft, lateral,
//!   vertical) and 2.04, 2.07, 1.5 °/s (roll, pitch, yaw).
//!
//! The constants are those of the motion-cueing literature, collected by
//! Telban & Cardullo (NASA CR-2005-213747); sources in
//! `docs/motion-cueing.md`. Each filter is discretized exactly for an
//! input held over the step ([`super::lti`]).

use nalgebra::Vector3;

use super::lti::{Lti, TransferFunction};

/// Standard gravity [m/s²]: the specific force of a pilot at rest, level,
/// is `[0, 0, G]` in the head frame.
pub const G_M_S2: f64 = 9.81;

/// Otolith gain K [-].
pub const OTOLITH_GAIN: f64 = 0.4;
/// Otolith lead time constant τa [s].
pub const OTOLITH_TAU_A_S: f64 = 13.2;
/// Otolith long time constant τL [s].
pub const OTOLITH_TAU_L_S: f64 = 5.33;
/// Otolith short time constant τs [s].
pub const OTOLITH_TAU_S_S: f64 = 0.66;

/// Canal long time constants τL [s], roll, pitch, yaw.
pub const CANAL_TAU_L_S: [f64; 3] = [6.1, 5.3, 10.2];
/// Canal short time constant τs [s].
pub const CANAL_TAU_S_S: f64 = 0.1;
/// Canal adaptation time constant τa [s].
pub const CANAL_TAU_A_S: f64 = 30.0;

/// Thresholds of the perceived specific force [m/s²], x, y, z.
pub const FORCE_THRESHOLD_M_S2: [f64; 3] = [0.063, 0.057, 0.154];
/// Thresholds of the perceived angular velocity [°/s], roll, pitch, yaw.
pub const RATE_THRESHOLD_DEG_S: [f64; 3] = [2.04, 2.07, 1.5];

/// The otolith's transfer function (one axis).
pub fn otolith() -> TransferFunction {
    let (k, ta, tl, ts) = (
        OTOLITH_GAIN,
        OTOLITH_TAU_A_S,
        OTOLITH_TAU_L_S,
        OTOLITH_TAU_S_S,
    );
    TransferFunction {
        numerator: vec![k * ta, k],
        denominator: vec![tl * ts, tl + ts, 1.0],
    }
}

/// The canal's transfer function about axis `axis` (0 roll, 1 pitch, 2 yaw).
pub fn canal(axis: usize) -> TransferFunction {
    let (a, b, c) = (
        1.0 / CANAL_TAU_A_S,
        1.0 / CANAL_TAU_L_S[axis],
        1.0 / CANAL_TAU_S_S,
    );
    // (s + a)(s + b)(s + c)
    TransferFunction {
        numerator: vec![c, 0.0, 0.0],
        denominator: vec![1.0, a + b + c, a * b + b * c + a * c, a * b * c],
    }
}

/// The perceived specific force and angular velocity of one pilot.
#[derive(Debug, Clone, PartialEq)]
pub struct Vestibular {
    otoliths: [Lti<2>; 3],
    canals: [Lti<3>; 3],
}

/// What a pilot perceives at one instant, in the head frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Perceived {
    /// Perceived specific force [m/s²].
    pub force_m_s2: Vector3<f64>,
    /// Perceived angular velocity [rad/s].
    pub rate_rad_s: Vector3<f64>,
}

impl Vestibular {
    /// A pilot sampled every `h_s` seconds, adapted to sitting level at
    /// rest (the otoliths settled on `[0, 0, G]`).
    pub fn new(h_s: f64) -> Self {
        let mut v = Self {
            otoliths: std::array::from_fn(|_| Lti::new(&otolith(), h_s)),
            canals: std::array::from_fn(|k| Lti::new(&canal(k), h_s)),
        };
        v.reset();
        v
    }

    /// Back to rest, level, adapted.
    pub fn reset(&mut self) {
        for (k, o) in self.otoliths.iter_mut().enumerate() {
            o.settle(if k == 2 { G_M_S2 } else { 0.0 });
        }
        for c in self.canals.iter_mut() {
            c.reset();
        }
    }

    /// The perception of specific force `force_m_s2` and angular velocity
    /// `rate_rad_s` (head frame) held over the next step. Allocates nothing.
    pub fn step(&mut self, force_m_s2: &Vector3<f64>, rate_rad_s: &Vector3<f64>) -> Perceived {
        Perceived {
            force_m_s2: Vector3::from_fn(|k, _| self.otoliths[k].step(force_m_s2[k])),
            rate_rad_s: Vector3::from_fn(|k, _| self.canals[k].step(rate_rad_s[k])),
        }
    }
}
