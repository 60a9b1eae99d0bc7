//! hexapod-core: mechanism models, exact kinematics and rigid-body dynamics of
//! six-legged parallel manipulators.
//!
//! The equations solved are, in task space with `x` the pose of the platform
//! frame {P} in the base frame {B}, `ẋ = [v; ω]` and `ẍ = [a; α]` in {B}:
//!
//! ```text
//! q = IK(x),   q̇ = J(x)·ẋ,   M(x)·ẍ + h(x, ẋ) = Jᵀ·(F − f(q̇)) + W = Y(x, ẋ, ẍ)·p − Jᵀ f + …
//! ```
//!
//! # The Model/Data contract
//! A [`Model`] is immutable and made only by validating a model file. A
//! [`Data`] made by [`Model::make_data`] holds every result and scratch
//! buffer; hot functions take `(&Model, &mut Data, inputs…)`, write into the
//! `Data` and allocate nothing.
//!
//! # Modules
//! - [`model`]: the file format, validation, legs (range, drive, friction),
//!   inertia, the regressor's parameter layout.
//! - [`load`]: reading a model file end to end, home pose included.
//! - [`kinematics`]: inverse and forward kinematics, Jacobian, conditioning.
//! - [`dynamics`]: Newton-Euler and Lagrange derivations, regressor, forward
//!   and inverse dynamics, energy.
//! - [`leg`]: what each kind of leg contributes: UPS (`leg/ups.rs`) and PUS
//!   (`leg/pus.rs`), each with fallible position kinematics and its own block
//!   of inertial parameters.
//! - [`math`]: rotations, the Euler-rate map, the sign.
//!
//! Modules depend on one another in one direction:
//! `math ← pose ← leg ← model ← data ← kinematics ← dynamics ← load`.
//! - [`input`]: TOML parsing and range checks shared by the file readers.

pub mod analysis;
pub mod data;
pub mod dynamics;
pub mod export;
pub mod input;
pub mod kinematics;
pub mod leg;
pub mod load;
pub mod math;
pub mod model;
pub mod output;
pub mod pose;

pub use data::Data;
pub use dynamics::{DynamicsError, FrictionMode};
pub use kinematics::IkError;
pub use leg::{JointColumn, LegData, LegError, LegKind};
pub use model::{Belief, Model, ModelError, LEGS};
pub use pose::{Pose, TaskVector};
