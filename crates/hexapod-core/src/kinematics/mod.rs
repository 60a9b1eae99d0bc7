//! Inverse and forward kinematics, the Jacobian and nearness to singularity.

mod forward;
mod inverse;
mod jacobian;

pub use forward::{forward, FkError, FkOptions, FkSolution};
pub use inverse::{
    first_out_of_range, inverse, inverse_acceleration, inverse_position, inverse_velocity,
    out_of_range, IkError,
};
pub use jacobian::{condition_number, jacobian};
