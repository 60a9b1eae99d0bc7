//! The mechanism model: immutable, validated, made only from a model file.
//!
//! A [`Model`] holds geometry, inertia, limits and friction. Everything a
//! computation writes goes into a [`crate::Data`] made by [`Model::make_data`].

mod error;
pub mod file;
pub mod inertia;
pub mod leg;
mod validate;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use nalgebra::Vector3;

pub use error::ModelError;
pub use inertia::RigidInertia;
pub use leg::{Actuator, JointFriction, Leg, LegBody, LegKind, Stroke, UpsLeg};

use crate::data::Data;
use crate::pose::Pose;

/// Number of legs of every mechanism hexapod models.
pub const LEGS: usize = 6;

static NEXT_MODEL_ID: AtomicU64 = AtomicU64::new(1);

/// A validated mechanism: platform, six legs, gravity and home pose.
#[derive(Debug, Clone)]
pub struct Model {
    id: u64,
    name: String,
    description: String,
    source: PathBuf,
    gravity_b_m_s2: Vector3<f64>,
    platform: RigidInertia,
    legs: [Leg; LEGS],
    home: Pose,
    characteristic_length_m: f64,
}

impl Model {
    /// Read and validate a model file.
    pub fn load(path: impl AsRef<Path>) -> Result<Model, ModelError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| ModelError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml_str(&text, path)
    }

    /// Validate a model given as TOML text; `source` names it in error messages.
    pub fn from_toml_str(text: &str, source: impl AsRef<Path>) -> Result<Model, ModelError> {
        let source = source.as_ref();
        let file = validate::parse(text, source)?;
        validate::validate(&file, source)
    }

    /// A copy of this model with another platform inertia (a payload change),
    /// validated again. The copy is a new model: make a new `Data` for it.
    pub fn with_platform(&self, platform: RigidInertia) -> Result<Model, ModelError> {
        validate::check_platform(&platform, &self.source)?;
        let mut model = self.clone();
        model.platform = platform;
        model.id = NEXT_MODEL_ID.fetch_add(1, Ordering::Relaxed);
        Ok(model)
    }

    /// Allocate the scratch and results that every computation on this model needs.
    pub fn make_data(&self) -> Data {
        Data::new(self)
    }

    /// Unique identity of this model, used to check that a `Data` belongs to it.
    pub fn id(&self) -> u64 {
        self.id
    }

    /// Short name from the file.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Free text from the file.
    pub fn description(&self) -> &str {
        &self.description
    }

    /// The file the model was read from.
    pub fn source(&self) -> &Path {
        &self.source
    }

    /// Gravity in {B} [m/s²].
    pub fn gravity_b_m_s2(&self) -> &Vector3<f64> {
        &self.gravity_b_m_s2
    }

    /// The platform with its payload, in {P}.
    pub fn platform(&self) -> &RigidInertia {
        &self.platform
    }

    /// The six legs, leg 1 first.
    pub fn legs(&self) -> &[Leg; LEGS] {
        &self.legs
    }

    /// The home pose.
    pub fn home(&self) -> &Pose {
        &self.home
    }

    /// Length that makes rotations comparable to translations in the scaled
    /// Jacobian: the mean distance of the platform joints from the {P} origin [m].
    pub fn characteristic_length_m(&self) -> f64 {
        self.characteristic_length_m
    }

    /// Total moving mass: platform plus every leg body [kg] (rotor inertia excluded).
    pub fn moving_mass_kg(&self) -> f64 {
        self.platform.mass_kg
            + self
                .legs
                .iter()
                .map(|leg| match &leg.kind {
                    LegKind::Ups(ups) => ups.lower.mass_kg + ups.upper.mass_kg,
                })
                .sum::<f64>()
    }
}
