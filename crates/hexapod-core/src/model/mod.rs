//! The mechanism model: immutable, validated, made only from a model file.
//!
//! A [`Model`] holds geometry, inertia, limits, drives and friction. Everything
//! a computation writes goes into a `Data` made by `Model::make_data`.
//! Reading a file end to end (`Model::load`) lives in `load.rs`, above the
//! kinematics it needs to check the home pose; this module needs none of them.

mod error;
pub mod file;
pub mod inertia;
pub mod layout;
pub mod leg;
pub mod passive;
pub(crate) mod validate;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use nalgebra::Vector3;

pub use error::ModelError;
pub use inertia::RigidInertia;
pub use layout::{ParameterLayout, MAX_PARAMETERS};
pub use leg::{BallScrew, Drive, JointFriction, JointRange, Leg, LinearMotor};
pub use passive::PassiveLimits;

use crate::pose::Pose;

/// Number of legs of every mechanism hexapod models.
pub const LEGS: usize = 6;

/// How a model believed by a controller differs from the real one: factors
/// on the platform's mass, on its centre of mass (its distance from the {P}
/// origin), on its inertia about the centre of mass, and on every leg body's
/// mass and inertia (the drives' reflected masses included). All 1: the model itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Belief {
    /// Factor on the platform's mass [-].
    pub mass_scale: f64,
    /// Factor on the platform's centre of mass [-] (0: at the {P} origin).
    pub com_scale: f64,
    /// Factor on the platform's inertia about its centre of mass [-].
    pub inertia_scale: f64,
    /// Factor on every leg's masses and inertias [-] (0: massless legs).
    pub legs_scale: f64,
}

impl Default for Belief {
    fn default() -> Self {
        Self {
            mass_scale: 1.0,
            com_scale: 1.0,
            inertia_scale: 1.0,
            legs_scale: 1.0,
        }
    }
}

impl Belief {
    /// Whether this belief is the model itself.
    pub fn is_exact(&self) -> bool {
        *self == Self::default()
    }
}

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
    layout: ParameterLayout,
    passive_limits: Option<PassiveLimits>,
}

impl Model {
    /// A copy of this model with another platform inertia (a payload change),
    /// validated again. The copy is a new model: make a new `Data` for it.
    pub fn with_platform(&self, platform: RigidInertia) -> Result<Model, ModelError> {
        validate::check_platform(&platform, &self.source)?;
        let mut model = self.clone();
        model.platform = platform;
        model.id = NEXT_MODEL_ID.fetch_add(1, Ordering::Relaxed);
        Ok(model)
    }

    /// A copy of this model with other friction on every leg (a plant that
    /// differs from the model in its friction only). A new model, as above.
    pub fn with_friction(&self, friction: [JointFriction; LEGS]) -> Model {
        let mut model = self.clone();
        for (leg, f) in model.legs.iter_mut().zip(friction) {
            leg.friction = f;
        }
        model.id = NEXT_MODEL_ID.fetch_add(1, Ordering::Relaxed);
        model
    }

    /// A copy of this model as a controller may believe it to be
    /// (`belief`): the platform's mass, centre of mass and inertia and every
    /// leg's masses scaled. Not validated — a belief may be a point mass, or
    /// massless legs — so it is for controllers' models, never for a plant.
    pub fn believed(&self, belief: &Belief) -> Model {
        let mut model = self.clone();
        let p = &mut model.platform;
        p.mass_kg *= belief.mass_scale;
        p.com_m *= belief.com_scale;
        p.inertia_com_kg_m2 *= belief.inertia_scale;
        for leg in model.legs.iter_mut() {
            leg.kind = crate::leg::with_inertia_scaled(&leg.kind, belief.legs_scale);
        }
        model.id = NEXT_MODEL_ID.fetch_add(1, Ordering::Relaxed);
        model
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

    /// The leg (0-based) with the shortest stroke, and its range: what a
    /// setting in metres of stroke is checked against.
    pub fn shortest_stroke(&self) -> (usize, JointRange) {
        let mut best = (0, self.legs[0].range);
        for (i, leg) in self.legs.iter().enumerate().skip(1) {
            if leg.range.stroke_m() < best.1.stroke_m() {
                best = (i, leg.range);
            }
        }
        best
    }

    /// The home pose.
    pub fn home(&self) -> &Pose {
        &self.home
    }

    /// Length that makes rotations comparable to translations in the scaled
    /// Jacobian: the RMS distance of the platform joints from the {P} origin [m].
    pub fn characteristic_length_m(&self) -> f64 {
        self.characteristic_length_m
    }

    /// The passive joints' cones and the links' radius, where the file gives them.
    pub fn passive_limits(&self) -> Option<&PassiveLimits> {
        self.passive_limits.as_ref()
    }

    /// Set the cones' axes to the legs' directions at home (`load.rs`, which
    /// has the kinematics to find them).
    pub(crate) fn set_passive_axes(&mut self, axes_b: [Vector3<f64>; LEGS]) {
        let r = self.home.rotation_matrix();
        if let Some(p) = self.passive_limits.as_mut() {
            p.base_axes_b = axes_b;
            p.platform_axes_p = axes_b.map(|a| r.transpose() * a);
        }
    }

    /// Where each block of the regressor's parameter vector starts.
    pub fn layout(&self) -> &ParameterLayout {
        &self.layout
    }

    /// Total moving mass: platform plus every leg body [kg] (the drives'
    /// reflected mass excluded).
    pub fn moving_mass_kg(&self) -> f64 {
        self.platform.mass_kg
            + self
                .legs
                .iter()
                .map(|leg| crate::leg::moving_mass_kg(&leg.kind))
                .sum::<f64>()
    }
}
