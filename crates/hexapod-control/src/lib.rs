//! hexapod-control: the [`Controller`] trait and the controllers that
//! implement it. A controller sees measurements and the reference, keeps its
//! own state, and returns six actuator forces per tick without allocating —
//! or a [`ControlError`] where its model has none to give.
//!
//! - [`pd`]: independent-joint PD on the actuated coordinates, with or without gravity
//!   compensation (the usual flight-simulator motion controller).
//! - [`computed_torque`]: task-space computed torque with the model, the
//!   reference for what perfect knowledge gives.
//! - [`adaptive_sliding`]: Wu & Gu's task-space adaptive sliding control.
//! - [`direct_sliding_mode`]: Iqbal & Bhatti's direct sliding-mode regulator and
//!   tracker, with sign or boundary layer.
//! - [`robust_adaptive_joint`]: Kim, Kim & Ryu's robust adaptive
//!   independent-joint control, as printed and protected.
//! - [`adaptive_feedforward`]: Honegger, Codourey & Burdet's adaptive
//!   feed-forward controller on the Hexaglide's dynamics in linear form.
//! - [`identification`]: payload identification by least squares on the
//!   momentum balance (no measured acceleration).
//! - [`laws`]: pieces shared by controllers (friction over a hold, sat).
//! - [`config`], [`registry`]: each controller reads its own table of a
//!   scenario file; the registry lists them by `kind`, one line each.

pub mod adaptive_feedforward;
pub mod adaptive_sliding;
pub mod computed_torque;
pub mod config;
pub mod controller;
pub mod direct_sliding_mode;
pub mod identification;
pub mod laws;
pub mod pd;
pub mod registry;
pub mod robust_adaptive_joint;

pub use adaptive_sliding::{AdaptiveSliding, AdaptiveSlidingGains};
pub use computed_torque::{ComputedTorque, ComputedTorqueGains};
pub use config::{ConfigError, ControllerConfig};
pub use controller::{
    ControlError, ControlInput, Controller, Estimate, Measurement, MidReference, Reference,
    RunRecord,
};
pub use direct_sliding_mode::{DirectSlidingMode, DirectSlidingModeGains, Switching};
pub use pd::{JointPd, JointPdGains};
pub use robust_adaptive_joint::{RobustAdaptiveJoint, RobustAdaptiveJointConfig};
