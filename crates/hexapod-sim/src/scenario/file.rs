//! The raw stage of a scenario file: serde structs that mirror the TOML
//! exactly, the top level here and each section's in `section/` beside its
//! defaults and check. Every key is documented in `docs/scenario-format.md`.

use serde::Deserialize;
use toml::Spanned;

pub use super::cueing::{CueSignalFile, CueingFile};
pub use super::section::*;

/// The whole scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Name of the scenario; default the file's stem.
    pub name: Option<String>,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Model file, relative to the scenario file.
    pub model: String,
    /// Simulated time [s].
    pub duration_s: f64,
    /// Seed of every random draw (sensor noise).
    #[serde(default)]
    pub seed: u64,
    /// Control rate and integration substeps.
    #[serde(default)]
    pub rates: RatesFile,
    /// The reference motion (or give `[cueing]`).
    pub trajectory: Option<TrajectoryFile>,
    /// A cueing law that makes the reference from the vehicle's motion: one
    /// `[cueing]` table, or several `[[cueing]]` (a run each), read into
    /// [`CueingFile`]s by the validation so that an error names its table.
    pub cueing: Option<toml::Value>,
    /// The controller and its gains (or give `[[controllers]]`): `kind`,
    /// `label`, `belief` and the kind's own keys, read by the controller
    /// (`hexapod_control::registry`); the span gives error lines.
    pub controller: Option<Spanned<toml::Table>>,
    /// Several controllers, each run on the same plant and reference.
    pub controllers: Option<Vec<Spanned<toml::Table>>>,
    /// Put this scenario's runs in the report's comparison of controllers.
    #[serde(default)]
    pub comparison: bool,
    /// What the controller does not know.
    #[serde(default)]
    pub plant: PlantFile,
    /// Sensors.
    #[serde(default)]
    pub sensors: SensorsFile,
    /// Initial state.
    #[serde(default)]
    pub initial: InitialFile,
    /// Limits that stop the run.
    #[serde(default)]
    pub limits: LimitsFile,
    /// The part of the run the joint-space and forward-kinematics figures measure.
    #[serde(default)]
    pub evaluation: EvaluationFile,
    /// Faults injected during the run.
    #[serde(default)]
    pub faults: Vec<FaultFile>,
    /// A supervisor between the controller and the drives.
    pub supervisor: Option<SupervisorFile>,
    /// The draws of a sweep (read by `crate::sweep`; a single run ignores it
    /// and runs the nominal plant).
    pub sweep: Option<toml::Table>,
}
