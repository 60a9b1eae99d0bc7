//! hexapod-sim: plants, trajectories, scenarios and the simulation loop.
//!
//! A [`Scenario`] (read from TOML) names a model, says what the plant really is
//! ([`plant`], [`friction`], [`actuator`]), what the sensors give ([`sensor`]),
//! the reference ([`trajectory`]) and the controller. [`run::run`] steps it at
//! the control rate with RK4 substeps ([`integrator`]) and hands every tick to a
//! [`record::Sink`]; [`summary::Summary`] is the `summary.json` of a run.

pub mod actuator;
pub mod columns;
pub mod fault;
pub mod friction;
pub mod integrator;
pub mod joint_figures;
pub mod machine;
pub mod pipeline;
pub mod plant;
pub mod record;
pub mod reference;
pub mod run;
pub mod scenario;
pub mod sensor;
pub mod sizing;
pub mod stop;
pub mod summary;
pub mod supervisor;
pub mod sweep;
pub mod trajectory;

pub use machine::{Machine, SimulatedMachine};
pub use pipeline::{run_entry, Detail, Run};
pub use record::{CsvSink, MemorySink, Sink, Tee};
pub use reference::{ReferenceSource, TrajectorySource};
pub use run::{run, run_loop, run_until, LoopSettings, Outcome, StopReason};
pub use scenario::{ControllerEntry, Scenario, ScenarioError};
pub use summary::Summary;
