//! The quintic Hermite piece that joins two knots `[x, ẋ, ẍ]` with
//! position, velocity and acceleration continuous: how a reference made of
//! knots (a cueing law's cues, a sampled trajectory) is followed between
//! them, written once for the trajectory that evaluates it and the cueing
//! safety layer that checks it.

use nalgebra::Vector6;

/// The quintic Hermite piece through `(x, v, a)` at `s = 0` and at `s = 1`
/// of a step of `h` [s], at `s`, with its derivatives in time.
pub fn hermite5(
    k0: &[Vector6<f64>; 3],
    k1: &[Vector6<f64>; 3],
    h: f64,
    s: f64,
) -> (Vector6<f64>, Vector6<f64>, Vector6<f64>) {
    let (s2, s3) = (s * s, s * s * s);
    let (s4, s5) = (s3 * s, s3 * s2);
    // basis functions of position, velocity·h, acceleration·h² at each end
    let b = [
        1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5,
        s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5,
        0.5 * (s2 - 3.0 * s3 + 3.0 * s4 - s5),
        10.0 * s3 - 15.0 * s4 + 6.0 * s5,
        -4.0 * s3 + 7.0 * s4 - 3.0 * s5,
        0.5 * (s3 - 2.0 * s4 + s5),
    ];
    let db = [
        -30.0 * s2 + 60.0 * s3 - 30.0 * s4,
        1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4,
        0.5 * (2.0 * s - 9.0 * s2 + 12.0 * s3 - 5.0 * s4),
        30.0 * s2 - 60.0 * s3 + 30.0 * s4,
        -12.0 * s2 + 28.0 * s3 - 15.0 * s4,
        0.5 * (3.0 * s2 - 8.0 * s3 + 5.0 * s4),
    ];
    let ddb = [
        -60.0 * s + 180.0 * s2 - 120.0 * s3,
        -36.0 * s + 96.0 * s2 - 60.0 * s3,
        0.5 * (2.0 - 18.0 * s + 36.0 * s2 - 20.0 * s3),
        60.0 * s - 180.0 * s2 + 120.0 * s3,
        -24.0 * s + 84.0 * s2 - 60.0 * s3,
        0.5 * (6.0 * s - 24.0 * s2 + 20.0 * s3),
    ];
    let terms = [
        k0[0],
        k0[1] * h,
        k0[2] * (h * h),
        k1[0],
        k1[1] * h,
        k1[2] * (h * h),
    ];
    let (mut x, mut v, mut a) = (Vector6::zeros(), Vector6::zeros(), Vector6::zeros());
    for i in 0..6 {
        x += terms[i] * b[i];
        v += terms[i] * (db[i] / h);
        a += terms[i] * (ddb[i] / (h * h));
    }
    (x, v, a)
}
