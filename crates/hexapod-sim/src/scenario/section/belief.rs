//! `[controllers.belief]`: how the model a controller believes in differs
//! from the scenario's.

use hexapod_core::Belief;
use serde::Deserialize;

use crate::scenario::error::Ck;
use crate::scenario::ScenarioError;

/// The largest factor a belief may put on a model's value [-].
const MAX_FACTOR: f64 = 10.0;

/// `[belief]` of a controller: factors on what its model holds.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BeliefFile {
    /// Factor on the platform's mass.
    pub mass_scale: f64,
    /// Factor on the platform's centre of mass (0: at the {P} origin).
    pub com_scale: f64,
    /// Factor on the platform's inertia about its centre of mass.
    pub inertia_scale: f64,
    /// Factor on every leg's masses and inertias (0: massless legs).
    pub legs_scale: f64,
}

impl Default for BeliefFile {
    fn default() -> Self {
        // the controller believes the scenario's model as it is
        BeliefFile {
            mass_scale: 1.0,
            com_scale: 1.0,
            inertia_scale: 1.0,
            legs_scale: 1.0,
        }
    }
}

impl BeliefFile {
    /// The belief, each factor from 0 to [`MAX_FACTOR`]; `key` is the
    /// controller's table.
    pub(in crate::scenario) fn check(&self, ck: &Ck, key: &str) -> Result<Belief, ScenarioError> {
        let factor = |name: &str, v: f64| -> Result<f64, ScenarioError> {
            let k = format!("{key}.belief.{name}");
            let x = ck.non_negative(&k, v)?;
            if x > MAX_FACTOR {
                return Err(ck.invalid(&k, x, "a factor from 0 to 10"));
            }
            Ok(x)
        };
        Ok(Belief {
            mass_scale: factor("mass_scale", self.mass_scale)?,
            com_scale: factor("com_scale", self.com_scale)?,
            inertia_scale: factor("inertia_scale", self.inertia_scale)?,
            legs_scale: factor("legs_scale", self.legs_scale)?,
        })
    }
}
