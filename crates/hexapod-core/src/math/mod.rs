//! Pure mathematics with no knowledge of a mechanism: rotations, the
//! Euler-angle rate map, the quintic Hermite piece and the sign function.
//! Nothing here reads a `Model` or writes a `Data`.

pub mod hermite;
pub mod so3;

use nalgebra::{SMatrix, Vector3};

/// `I·w = inertia_map(w)·[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` for a symmetric tensor
/// `I`: the linear map from the six entries of an inertia tensor to its
/// product with `w`.
#[inline]
pub fn inertia_map(w: &Vector3<f64>) -> SMatrix<f64, 3, 6> {
    SMatrix::<f64, 3, 6>::new(
        w.x, 0.0, 0.0, w.y, w.z, 0.0, //
        0.0, w.y, 0.0, w.x, 0.0, w.z, //
        0.0, 0.0, w.z, 0.0, w.x, w.y,
    )
}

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

/// Real roots of `a y² + b y + c = 0`, pushed to `out` (the numerically
/// stable pair; one root where `a` vanishes against `b` and `c`).
pub fn quadratic_roots(a: f64, b: f64, c: f64, out: &mut Vec<f64>) {
    if a.abs() < 1e-14 * (b.abs() + c.abs()).max(1e-300) {
        if b != 0.0 {
            out.push(-c / b);
        }
        return;
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return;
    }
    let s = disc.sqrt();
    let q = -0.5 * (b + b.signum() * s);
    if q != 0.0 {
        out.push(q / a);
        out.push(c / q);
    } else {
        out.push(0.0);
    }
}
