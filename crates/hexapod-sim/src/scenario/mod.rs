//! Scenarios: a model, what the plant really is, a trajectory, a controller
//! with its gains, rates, sensors, duration and seed. Read in two stages like
//! the model: `file.rs` mirrors the TOML, `validate.rs` makes a [`Scenario`].

mod controllers;
pub(crate) mod cueing;
mod error;
pub mod file;
pub(crate) mod path;
mod reference_check;
mod section;
mod validate;

use std::path::{Path, PathBuf};

use std::sync::Arc;

use hexapod_control::{Controller, ControllerConfig};
use hexapod_core::{Belief, Model};
use nalgebra::Vector6;

pub use cueing::{cueing_scenarios, shipped_cases, CueingSpec};
pub use error::ScenarioError;

use crate::actuator::ActuatorModel;
use crate::friction::PlantFriction;
use crate::plant::{Plant, WrenchEvent};
use crate::sensor::SensorSpec;
use crate::trajectory::Trajectory;

/// One run of a scenario: its controller (the validated configuration,
/// from `hexapod_control::registry`), what the controller believes the
/// mechanism is, the law that makes the run's reference where a cueing law
/// does, and the name the run goes by.
#[derive(Debug, Clone)]
pub struct ControllerEntry {
    /// Name of the run in outputs (the `label` key, else the controller's name).
    pub label: String,
    /// The controller's settings; they build it.
    pub config: Arc<dyn ControllerConfig>,
    /// How the model the controller believes in differs from the scenario's.
    pub belief: Belief,
    /// The cueing law that makes this run's reference, stepped in the
    /// run's loop (one of `Scenario::cueings`); `None`: the scenario's
    /// trajectory.
    pub cueing: Option<CueingSpec>,
}

impl ControllerEntry {
    /// A fresh controller believing in `model` as `belief` changes it.
    pub fn build(&self, model: &Model) -> Box<dyn Controller> {
        if self.belief.is_exact() {
            self.config.build(model)
        } else {
            self.config.build(&model.believed(&self.belief))
        }
    }

    /// The `kind` key of the controller.
    pub fn kind(&self) -> &'static str {
        self.config.kind()
    }

    /// A folder name for this run: the label in lowercase with every run of
    /// other characters than letters and digits turned into one `-`.
    pub fn slug(&self) -> String {
        slug(&self.label)
    }
}

/// `label` in lowercase with every run of other characters than letters
/// and digits turned into one `-` (a folder name).
pub fn slug(label: &str) -> String {
    let mut out = String::new();
    for c in label.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('-') {
            out.push('-');
        }
    }
    out.trim_matches('-').to_string()
}

/// The text of a scenario file; the error names it.
pub(crate) fn read_text(path: &Path) -> Result<String, ScenarioError> {
    std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Limits that stop a run when passed; `None` means no limit.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Limits {
    /// Largest position error [m].
    pub max_position_error_m: Option<f64>,
    /// Largest orientation error [rad].
    pub max_orientation_error_rad: Option<f64>,
    /// Largest commanded force magnitude [N].
    pub max_force_n: Option<f64>,
}

/// A validated scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Name (the file stem unless given).
    pub name: String,
    /// Free text.
    pub description: String,
    /// The scenario file.
    pub path: PathBuf,
    /// The model as the file gives it: what the controller knows.
    pub model: Model,
    /// Simulated time [s].
    pub duration_s: f64,
    /// Seed of the sensor noise.
    pub seed: u64,
    /// Control rate [Hz].
    pub control_hz: f64,
    /// RK4 steps per control period.
    pub substeps: usize,
    /// The reference of a `[trajectory]` scenario; for a `[cueing]` one,
    /// home at rest (each run's law makes its reference in the loop, and
    /// the run's `Outcome::cueing` holds what it made).
    pub trajectory: Trajectory,
    /// Every cueing law the scenario lists, in its order (empty for a
    /// `[trajectory]` scenario); each run names its own in
    /// `ControllerEntry::cueing`.
    pub cueings: Vec<CueingSpec>,
    /// The runs: each controller on its own copy of the plant (for several
    /// cueing laws, each controller under each law).
    pub controllers: Vec<ControllerEntry>,
    /// Whether the report compares this scenario's runs side by side.
    pub comparison: bool,
    /// The plant's true model from each time on [s], the first from 0.
    pub plant_phases: Vec<(f64, Model)>,
    /// Plant friction.
    pub friction: PlantFriction,
    /// Plant actuators.
    pub actuator: ActuatorModel,
    /// External wrenches.
    pub wrenches: Vec<WrenchEvent>,
    /// Sensors.
    pub sensors: SensorSpec,
    /// Initial displacement from the reference [m, rad] in pose coordinates.
    pub initial_offset: Vector6<f64>,
    /// Whether the plant starts at rest rather than with the reference's velocity.
    pub initial_at_rest: bool,
    /// Limits that stop the run.
    pub limits: Limits,
    /// The window `[from, to)` [s] that the joint-space and forward-kinematics
    /// figures of the summary measure (the whole run by default).
    pub evaluation_s: (f64, f64),
    /// Faults injected during the run.
    pub faults: Vec<crate::fault::Fault>,
    /// The supervisor, if the scenario has one.
    pub supervisor: Option<crate::supervisor::SupervisorSpec>,
}

impl Scenario {
    /// Read and validate a scenario file (its model path is relative to it).
    pub fn load(path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
        let path = path.as_ref();
        Self::from_toml_str(&read_text(path)?, path)
    }

    /// Validate scenario TOML text; `path` names it and anchors the model path.
    pub fn from_toml_str(text: &str, path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
        let path = path.as_ref();
        let file = validate::parse(text, path)?;
        validate::validate(&file, path, text)
    }

    /// Read a scenario file with some of its keys replaced: each override
    /// is a key path (`duration_s`, `plant.friction.scale`,
    /// `plant.payload[0].mass_kg`) and a TOML value, set in the file's text
    /// before it is read, so that every override is checked like the file.
    pub fn load_with(
        path: impl AsRef<Path>,
        overrides: &[(String, toml::Value)],
    ) -> Result<Scenario, ScenarioError> {
        let path = path.as_ref();
        let text = read_text(path)?;
        if overrides.is_empty() {
            return Self::from_toml_str(&text, path);
        }
        let mut table: toml::Table = toml::from_str(&text).map_err(|e| ScenarioError::Parse {
            path: path.to_path_buf(),
            key: String::new(),
            message: e.to_string(),
        })?;
        for (key, value) in overrides {
            let invalid = |e: String| ScenarioError::Invalid {
                path: path.to_path_buf(),
                key: key.clone(),
                line: None,
                value: value.to_string(),
                expected: e,
            };
            let steps = path::parse(key).map_err(&invalid)?;
            path::set_value(&mut table, &steps, value.clone()).map_err(invalid)?;
        }
        Self::from_table(&table, path)
    }

    /// The scenario a TOML table describes, read as if it were the file at
    /// `path` (a file with keys set by path: overrides, a sweep's draws).
    pub(crate) fn from_table(table: &toml::Table, path: &Path) -> Result<Scenario, ScenarioError> {
        let text = toml::to_string(table).map_err(|e| ScenarioError::Parse {
            path: path.to_path_buf(),
            key: String::new(),
            message: e.to_string(),
        })?;
        Self::from_toml_str(&text, path)
    }

    /// The first (often the only) controller.
    pub fn controller(&self) -> &ControllerEntry {
        &self.controllers[0]
    }

    /// Control period [s].
    pub fn period_s(&self) -> f64 {
        1.0 / self.control_hz
    }

    /// Number of control ticks in the run.
    pub fn ticks(&self) -> usize {
        (self.duration_s * self.control_hz).round() as usize
    }

    /// The plant this scenario describes.
    pub fn plant(&self) -> Plant {
        Plant::new(
            self.plant_phases.clone(),
            self.friction.clone(),
            self.actuator.clone(),
            self.wrenches.clone(),
        )
    }
}
