//! `[plant]`: what the plant really is where the controller's model does
//! not say it: payload phases, friction, actuators, external wrenches.

use hexapod_core::model::{JointFriction, RigidInertia};
use hexapod_core::Model;
use nalgebra::{Matrix3, Vector3, Vector6};
use serde::Deserialize;

use crate::actuator::ActuatorModel;
use crate::friction::PlantFriction;
use crate::plant::WrenchEvent;
use crate::scenario::error::Ck;
use crate::scenario::ScenarioError;

/// `[plant]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlantFile {
    /// Payload phases.
    pub payload: Vec<PayloadFile>,
    /// Friction.
    pub friction: PlantFrictionFile,
    /// Actuators.
    pub actuator: ActuatorFile,
    /// External wrenches.
    pub wrench: Vec<WrenchFile>,
}

/// `[[plant.payload]]`: the platform's true inertia from `at_s` on.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PayloadFile {
    /// From when [s].
    pub at_s: f64,
    /// Platform mass [kg]; none: the model's.
    pub mass_kg: Option<f64>,
    /// Centre of mass in {P} [m]; none: the model's.
    pub com_m: Option<[f64; 3]>,
    /// Moments of inertia about the centre of mass [kg·m²]; none: the model's.
    pub inertia_kg_m2: Option<[f64; 3]>,
    /// Factor on that inertia [-]; default 1 (the inertia as given).
    #[serde(default = "one")]
    pub inertia_scale: f64,
}

/// `[plant.friction]`: the plant's friction where it differs from the
/// model's (each coefficient none: the model's, leg by leg).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlantFrictionFile {
    /// Coulomb force [N].
    pub coulomb_n: Option<f64>,
    /// Viscous coefficient [N·s/m].
    pub viscous_n_s_m: Option<f64>,
    /// Force at rest, the Stribeck peak [N]; none: the model's rise above
    /// the Coulomb force kept.
    pub static_n: Option<f64>,
    /// Stribeck velocity [m/s].
    pub stribeck_velocity_m_s: Option<f64>,
    /// Sign regularization [m/s].
    pub smoothing_m_s: Option<f64>,
    /// Factor on every force coefficient (Coulomb, static, viscous) [-].
    pub scale: f64,
    /// Relative drift amplitude [-].
    pub drift_amplitude: f64,
    /// Drift period [s].
    pub drift_period_s: f64,
}

impl Default for PlantFrictionFile {
    fn default() -> Self {
        PlantFrictionFile {
            coulomb_n: None,
            viscous_n_s_m: None,
            static_n: None,
            stribeck_velocity_m_s: None,
            smoothing_m_s: None,
            // the model's forces as they are
            scale: 1.0,
            // no drift
            drift_amplitude: 0.0,
            // a period that only matters once an amplitude is given
            drift_period_s: 1.0,
        }
    }
}

/// `[plant.actuator]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ActuatorFile {
    /// Clamp forces to the motor's peak.
    pub force_limit: bool,
    /// Drive lag [s].
    pub lag_s: f64,
}

impl Default for ActuatorFile {
    fn default() -> Self {
        ActuatorFile {
            // a drive gives no more than its motor's peak (the model's drive)
            force_limit: true,
            // the force as commanded, at once
            lag_s: 0.0,
        }
    }
}

/// `[[plant.wrench]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WrenchFile {
    /// Start [s].
    pub start_s: f64,
    /// Duration [s].
    pub duration_s: f64,
    /// Force in {B} [N]; default zero.
    #[serde(default)]
    pub force_n: [f64; 3],
    /// Moment about the {P} origin in {B} [N·m]; default zero.
    #[serde(default)]
    pub moment_n_m: [f64; 3],
}

fn one() -> f64 {
    1.0
}

impl PlantFile {
    /// The plant's true model from time 0 and from each payload's `at_s`
    /// on, in increasing order.
    pub(in crate::scenario) fn payloads(
        &self,
        ck: &Ck,
        model: &Model,
    ) -> Result<Vec<(f64, Model)>, ScenarioError> {
        let mut phases = vec![(0.0, model.clone())];
        let mut last_t = -1.0;
        for (k, p) in self.payload.iter().enumerate() {
            let key = format!("plant.payload[{k}]");
            let at = ck.non_negative(&format!("{key}.at_s"), p.at_s)?;
            if at <= last_t {
                return Err(ck.invalid(&format!("{key}.at_s"), at, "times in increasing order"));
            }
            last_t = at;
            let base = model.platform();
            let inertia = match p.inertia_kg_m2 {
                Some(d) => {
                    let d = ck.array(&format!("{key}.inertia_kg_m2"), d)?;
                    Matrix3::from_diagonal(&Vector3::from(d))
                }
                None => base.inertia_com_kg_m2,
            } * ck.positive(&format!("{key}.inertia_scale"), p.inertia_scale)?;
            let body = RigidInertia {
                mass_kg: p.mass_kg.unwrap_or(base.mass_kg),
                com_m: match p.com_m {
                    Some(c) => Vector3::from(ck.array(&format!("{key}.com_m"), c)?),
                    None => base.com_m,
                },
                inertia_com_kg_m2: inertia,
            };
            let true_model = model.with_platform(body).map_err(|e| {
                ck.invalid(&key, "a platform", &format!("a physical platform ({e})"))
            })?;
            if at == 0.0 {
                phases[0] = (0.0, true_model);
            } else {
                phases.push((at, true_model));
            }
        }
        Ok(phases)
    }

    /// The external wrenches.
    pub(in crate::scenario) fn wrenches(&self, ck: &Ck) -> Result<Vec<WrenchEvent>, ScenarioError> {
        let mut wrenches = Vec::new();
        for (k, w) in self.wrench.iter().enumerate() {
            let key = format!("plant.wrench[{k}]");
            let f = ck.array(&format!("{key}.force_n"), w.force_n)?;
            let m = ck.array(&format!("{key}.moment_n_m"), w.moment_n_m)?;
            wrenches.push(WrenchEvent {
                start_s: ck.non_negative(&format!("{key}.start_s"), w.start_s)?,
                duration_s: ck.positive(&format!("{key}.duration_s"), w.duration_s)?,
                wrench: Vector6::new(f[0], f[1], f[2], m[0], m[1], m[2]),
            });
        }
        Ok(wrenches)
    }
}

impl PlantFrictionFile {
    /// The plant's friction: the model's law, each coefficient replaceable.
    pub(in crate::scenario) fn check(
        &self,
        ck: &Ck,
        model: &Model,
    ) -> Result<PlantFriction, ScenarioError> {
        let mut joints = [JointFriction {
            coulomb_n: 0.0,
            static_n: 0.0,
            stribeck_velocity_m_s: 1.0,
            viscous_n_s_m: 0.0,
            smoothing_m_s: 0.0,
        }; 6];
        let scale = ck.non_negative("plant.friction.scale", self.scale)?;
        for (joint, leg) in joints.iter_mut().zip(model.legs()) {
            let m = leg.friction;
            let coulomb_n = ck.non_negative(
                "plant.friction.coulomb_n",
                self.coulomb_n.unwrap_or(m.coulomb_n),
            )?;
            // a Coulomb force given without a static one keeps the model's rise
            let static_default = m.static_n - m.coulomb_n + coulomb_n;
            *joint = JointFriction {
                coulomb_n,
                static_n: ck.non_negative(
                    "plant.friction.static_n",
                    self.static_n.unwrap_or(static_default),
                )?,
                stribeck_velocity_m_s: ck.positive(
                    "plant.friction.stribeck_velocity_m_s",
                    self.stribeck_velocity_m_s
                        .unwrap_or(m.stribeck_velocity_m_s),
                )?,
                viscous_n_s_m: ck.non_negative(
                    "plant.friction.viscous_n_s_m",
                    self.viscous_n_s_m.unwrap_or(m.viscous_n_s_m),
                )?,
                smoothing_m_s: ck.non_negative(
                    "plant.friction.smoothing_m_s",
                    self.smoothing_m_s.unwrap_or(m.smoothing_m_s),
                )?,
            };
            joint.coulomb_n *= scale;
            joint.static_n *= scale;
            joint.viscous_n_s_m *= scale;
        }
        let drift_amplitude =
            ck.non_negative("plant.friction.drift_amplitude", self.drift_amplitude)?;
        if drift_amplitude >= 1.0 {
            return Err(ck.invalid(
                "plant.friction.drift_amplitude",
                drift_amplitude,
                "a fraction below 1",
            ));
        }
        Ok(PlantFriction {
            joints,
            drift_amplitude,
            drift_period_s: ck.positive("plant.friction.drift_period_s", self.drift_period_s)?,
        })
    }
}

impl ActuatorFile {
    /// The drives: each leg's force limit (its motor's peak, or none) and
    /// the lag.
    pub(in crate::scenario) fn check(
        &self,
        ck: &Ck,
        model: &Model,
    ) -> Result<ActuatorModel, ScenarioError> {
        Ok(ActuatorModel {
            limit_n: Vector6::from_fn(|i, _| {
                if self.force_limit {
                    model.legs()[i].drive.peak_force_n()
                } else {
                    f64::INFINITY
                }
            }),
            lag_s: ck.non_negative("plant.actuator.lag_s", self.lag_s)?,
        })
    }
}
