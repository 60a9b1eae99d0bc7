//! Independent-joint PD on the leg lengths, with or without gravity
//! compensation: what most flight-simulator motion controllers use (Wu & Gu,
//! §1). Each leg is servoed to the length the inverse kinematics gives.

use hexapod_core::dynamics::{self, FrictionMode};
use hexapod_core::{Data, Model, TaskVector};

use crate::controller::{ControlInput, Controller};

/// Gains of the joint PD, the same on every leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointPdGains {
    /// Stiffness on the length error [N/m].
    pub stiffness_n_m: f64,
    /// Damping on the rate error [N·s/m].
    pub damping_n_s_m: f64,
    /// Add the leg forces that hold the platform still against gravity at the
    /// measured pose (from the controller's model).
    pub gravity_compensation: bool,
}

/// `F = k·(q_d − q) + d·(q̇_d − q̇) [+ G(x)]` per leg.
#[derive(Debug, Clone)]
pub struct JointPd {
    gains: JointPdGains,
    model: Model,
    data: Data,
    name: String,
}

impl JointPd {
    /// A PD controller using `model` for its gravity compensation.
    pub fn new(model: &Model, gains: JointPdGains) -> Self {
        let name = if gains.gravity_compensation {
            "joint PD + gravity"
        } else {
            "joint PD"
        };
        Self {
            gains,
            model: model.clone(),
            data: model.make_data(),
            name: name.to_string(),
        }
    }

    /// The gains.
    pub fn gains(&self) -> &JointPdGains {
        &self.gains
    }
}

impl Controller for JointPd {
    fn name(&self) -> &str {
        &self.name
    }

    fn reset(&mut self) {}

    fn step(&mut self, input: &ControlInput) -> TaskVector {
        let (m, r) = (input.measured, input.reference);
        let k = self.gains.stiffness_n_m;
        let d = self.gains.damping_n_s_m;
        let mut f = (r.lengths_m - m.lengths_m) * k + (r.rates_m_s - m.rates_m_s) * d;
        if self.gains.gravity_compensation {
            // static forces at the measured pose: inverse dynamics at rest
            let zero = TaskVector::zeros();
            f += dynamics::inverse(
                &self.model,
                &mut self.data,
                &m.pose,
                &zero,
                &zero,
                &zero,
                FrictionMode::Excluded,
            );
        }
        f
    }
}
