//! hexapod-control: the [`Controller`] trait and the controllers that
//! implement it. A controller sees measurements and the reference, keeps its
//! own state, and returns six actuator forces per tick without allocating.
//!
//! - [`pd`]: independent-joint PD on the leg lengths, with or without gravity
//!   compensation (the usual flight-simulator motion controller).
//! - [`computed_torque`]: task-space computed torque with the model, the
//!   reference for what perfect knowledge gives.
//! - [`laws`]: pieces shared by controllers (friction compensation over a hold).

pub mod computed_torque;
pub mod controller;
pub mod laws;
pub mod pd;

pub use computed_torque::{ComputedTorque, ComputedTorqueGains};
pub use controller::{ControlInput, Controller, Measurement, Reference};
pub use pd::{JointPd, JointPdGains};
