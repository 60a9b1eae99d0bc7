//! Pure mathematics with no knowledge of a mechanism: rotations and the
//! Euler-angle rate map. Nothing here reads a `Model` or writes a `Data`.

pub mod so3;
