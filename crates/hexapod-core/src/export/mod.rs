//! The model in other programs' formats.

pub mod mjcf;
