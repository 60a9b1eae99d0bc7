//! Pure mathematics with no knowledge of a mechanism: rotations, the
//! Euler-angle rate map and the sign function. Nothing here reads a `Model`
//! or writes a `Data`.

pub mod so3;

/// `sgn` with `sgn(0) = 0`.
#[inline]
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// An angle difference wrapped into (−π, π] [rad].
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let w = (a + PI).rem_euclid(TAU) - PI;
    if w <= -PI {
        w + TAU
    } else {
        w
    }
}
