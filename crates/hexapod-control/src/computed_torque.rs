//! Task-space computed torque with the controller's model: the reference for
//! what perfect knowledge of the mechanism gives.
//!
//! `ẍ_c = ẍ_d + K_d·(ẋ_d − ẋ) + K_p·e`, `F = J⁻ᵀ(M(x)·ẍ_c + h(x, ẋ)) + f(q̇)`,
//! with `e = [p_d − p; log(R_d Rᵀ)]`. The gains put both closed-loop poles of
//! every axis at `ω_n` with damping `ζ`: `K_p = ω_n²`, `K_d = 2ζω_n`.
//!
//! Hold compensation. The force is held for a whole control period `T`, so a
//! force computed for the start of the period is late by `T/2` on average: on a
//! trajectory with jerk `j` this leaves an acceleration error `j·T/2`, which the
//! loop turns into a position error `j·T/(2·K_p)` (about 2e-6 m on the 1 Hz,
//! 0.1 m sine with a 15 Hz loop at 1 kHz). With compensation the law is
//! evaluated at the middle of the hold: the state is predicted half a period
//! ahead with the reference acceleration, the reference is taken there, and the
//! friction is averaged over the period (`laws::hold_average_friction_n`).

use hexapod_core::dynamics::{self, FrictionMode};
use hexapod_core::{Data, Model, TaskVector};
use serde::Deserialize;

use crate::config::{self, ConfigError, ControllerConfig};
use crate::controller::MidReference;
use crate::controller::{pose_error, ControlError, ControlInput, Controller};
use crate::laws::hold_average_friction_n;

/// The keys of `kind = "computed-torque"`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ComputedTorqueFile {
    natural_frequency_hz: Option<f64>,
    damping_ratio: Option<f64>,
    hold_compensation: Option<bool>,
    friction_compensation: Option<bool>,
}

/// Read and check the keys of `kind = "computed-torque"`:
/// `natural_frequency_hz` (> 0, required), `damping_ratio` (> 0, default 1),
/// `hold_compensation` and `friction_compensation` (default true).
pub fn config(table: &toml::Table) -> Result<Box<dyn ControllerConfig>, ConfigError> {
    let raw: ComputedTorqueFile = config::read(table)?;
    let ck = config::checker();
    Ok(Box::new(ComputedTorqueGains {
        natural_frequency_hz: ck.positive(
            "natural_frequency_hz",
            config::required(
                "natural_frequency_hz",
                raw.natural_frequency_hz,
                "computed-torque",
            )?,
        )?,
        damping_ratio: ck.positive("damping_ratio", raw.damping_ratio.unwrap_or(1.0))?,
        hold_compensation: raw.hold_compensation.unwrap_or(true),
        friction: if raw.friction_compensation.unwrap_or(true) {
            FrictionMode::Included
        } else {
            FrictionMode::Excluded
        },
    }))
}

impl ControllerConfig for ComputedTorqueGains {
    fn kind(&self) -> &'static str {
        "computed-torque"
    }

    fn name(&self) -> String {
        "computed torque".to_string()
    }

    fn build(&self, model: &Model) -> Box<dyn Controller> {
        Box::new(ComputedTorque::new(model, *self))
    }
}

/// Gains and options of computed torque.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComputedTorqueGains {
    /// Closed-loop natural frequency of every axis [Hz].
    pub natural_frequency_hz: f64,
    /// Closed-loop damping ratio [-].
    pub damping_ratio: f64,
    /// Evaluate the law at the middle of the hold (see the module doc).
    pub hold_compensation: bool,
    /// Compensate the model's friction (its own law, regularization included).
    pub friction: FrictionMode,
}

/// Task-space computed torque.
#[derive(Debug, Clone)]
pub struct ComputedTorque {
    gains: ComputedTorqueGains,
    kp: f64,
    kd: f64,
    model: Model,
    data: Data,
}

impl ComputedTorque {
    /// A computed-torque controller with `model` as its knowledge of the plant.
    pub fn new(model: &Model, gains: ComputedTorqueGains) -> Self {
        let wn = std::f64::consts::TAU * gains.natural_frequency_hz;
        Self {
            gains,
            kp: wn * wn,
            kd: 2.0 * gains.damping_ratio * wn,
            model: model.clone(),
            data: model.make_data(),
        }
    }
}

impl Controller for ComputedTorque {
    /// The law at the middle of the hold reads the reference's task-space
    /// part there.
    fn mid_reference(&self) -> MidReference {
        if self.gains.hold_compensation {
            MidReference::TaskSpace
        } else {
            MidReference::None
        }
    }

    fn name(&self) -> &str {
        "computed torque"
    }

    fn reset(&mut self) {}

    fn step(&mut self, input: &ControlInput) -> Result<TaskVector, ControlError> {
        let m = input.measured;
        let t = input.period_s;
        // where the law is evaluated: now, or the middle of the hold
        let (pose, twist, r) = if self.gains.hold_compensation {
            let acc = input.reference.accel;
            let pose = m
                .pose
                .perturbed(&(m.twist * (0.5 * t) + acc * (0.125 * t * t)));
            (pose, m.twist + acc * (0.5 * t), input.reference_mid)
        } else {
            (m.pose, m.twist, input.reference)
        };

        // commanded acceleration and the forces that produce it
        let e = pose_error(&r.pose, &pose);
        let accel = r.accel + (r.twist - twist) * self.kd + e * self.kp;
        let zero = TaskVector::zeros();
        let mut f = *dynamics::inverse(
            &self.model,
            &mut self.data,
            &pose,
            &twist,
            &accel,
            &zero,
            FrictionMode::Excluded,
        )?;

        // friction along each joint, over the hold when compensating it
        if self.gains.friction == FrictionMode::Included {
            for (i, leg) in self.model.legs().iter().enumerate() {
                let a = if self.gains.hold_compensation {
                    self.data.qdd_m_s2[i]
                } else {
                    0.0
                };
                f[i] += hold_average_friction_n(&leg.friction, m.qd_m_s[i], a, t);
            }
        }
        Ok(f)
    }
}
