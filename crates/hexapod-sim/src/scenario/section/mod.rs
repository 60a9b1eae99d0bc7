//! The sections of a scenario file, one file a section: the serde struct
//! that mirrors the TOML (`deny_unknown_fields`), each default beside its
//! key with where it comes from, and the section's one check, which turns
//! it into what the run uses and names the key path of every bad value.
//! `docs/scenario-format.md` documents each key; a test holds the page to
//! these structs.

mod belief;
mod evaluation;
pub(super) mod faults;
mod initial;
mod limits;
mod plant;
mod rates;
mod sensors;
mod supervisor;
mod trajectory;

pub use belief::BeliefFile;
pub use evaluation::EvaluationFile;
pub use faults::FaultFile;
pub use initial::InitialFile;
pub use limits::LimitsFile;
pub use plant::{ActuatorFile, PayloadFile, PlantFile, PlantFrictionFile, WrenchFile};
pub use rates::RatesFile;
pub use sensors::SensorsFile;
pub use supervisor::SupervisorFile;
pub use trajectory::{CircleFile, ConstantFile, SineFile, StepFile, TrajectoryFile};
