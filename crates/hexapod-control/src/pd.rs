//! Independent-joint PD on the actuated coordinates, with or without gravity
//! compensation: what most flight-simulator motion controllers use (Wu & Gu,
//! §1). Each joint is servoed to the `q` the inverse kinematics gives.

use hexapod_core::dynamics;
use hexapod_core::{Data, Model, TaskVector};
use serde::Deserialize;

use crate::config::{self, ConfigError, ControllerConfig};
use crate::controller::MidReference;
use crate::controller::{ControlError, ControlInput, Controller};

/// The keys of `kind = "joint-pd"`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct JointPdFile {
    stiffness_n_m: Option<f64>,
    damping_n_s_m: Option<f64>,
    gravity_compensation: Option<bool>,
}

/// Read and check the keys of `kind = "joint-pd"`: `stiffness_n_m` (> 0) and
/// `damping_n_s_m` (≥ 0), both required; `gravity_compensation`, default true.
pub fn config(table: &toml::Table) -> Result<Box<dyn ControllerConfig>, ConfigError> {
    let raw: JointPdFile = config::read(table)?;
    let ck = config::checker();
    let kind = "joint-pd";
    Ok(Box::new(JointPdGains {
        stiffness_n_m: ck.positive(
            "stiffness_n_m",
            config::required("stiffness_n_m", raw.stiffness_n_m, kind)?,
        )?,
        damping_n_s_m: ck.non_negative(
            "damping_n_s_m",
            config::required("damping_n_s_m", raw.damping_n_s_m, kind)?,
        )?,
        gravity_compensation: raw.gravity_compensation.unwrap_or(true),
    }))
}

impl ControllerConfig for JointPdGains {
    fn kind(&self) -> &'static str {
        "joint-pd"
    }

    fn name(&self) -> String {
        JointPd::name_of(self).to_string()
    }

    fn build(&self, model: &Model) -> Box<dyn Controller> {
        Box::new(JointPd::new(model, *self))
    }
}

/// Gains of the joint PD, the same on every leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointPdGains {
    /// Stiffness on the error of `q` [N/m].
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
        Self {
            gains,
            model: model.clone(),
            data: model.make_data(),
            name: Self::name_of(&gains).to_string(),
        }
    }

    fn name_of(gains: &JointPdGains) -> &'static str {
        if gains.gravity_compensation {
            "joint PD + gravity"
        } else {
            "joint PD"
        }
    }

    /// The gains.
    pub fn gains(&self) -> &JointPdGains {
        &self.gains
    }
}

impl Controller for JointPd {
    fn mid_reference(&self) -> MidReference {
        MidReference::None
    }

    fn name(&self) -> &str {
        &self.name
    }

    fn reset(&mut self) {}

    fn step(&mut self, input: &ControlInput) -> Result<TaskVector, ControlError> {
        let (m, r) = (input.measured, input.reference);
        let k = self.gains.stiffness_n_m;
        let d = self.gains.damping_n_s_m;
        let mut f = (r.q_m - m.q_m) * k + (r.qd_m_s - m.qd_m_s) * d;
        if self.gains.gravity_compensation {
            // the forces that hold the platform still at the measured pose
            f += dynamics::static_forces(&self.model, &mut self.data, &m.pose)?;
        }
        Ok(f)
    }
}
