//! Parallel singularities: where the Jacobian's determinant vanishes and the
//! legs lose control of a direction of the platform's motion.
//!
//! At a fixed orientation the determinant of a UPS platform along a line
//! `p(s) = p₀ + s·d` is `det N(s) / Π lᵢ(s)`, with `N`'s rows
//! `[Lᵢ, (R aᵢ) × Lᵢ]` and `Lᵢ = p + R aᵢ − bᵢ` linear in `s`; `det N` is a
//! polynomial in `s` — of degree 3, as the constant-orientation singularity
//! locus of the Gough-Stewart platform is a cubic surface (Mayer St-Onge &
//! Gosselin) — which [`ups_determinant_polynomial`] gives by exact
//! interpolation. [`distance_along`] finds the nearest sign change of the
//! determinant along a direction for any kind of leg.

use nalgebra::{Matrix6, SMatrix, Vector3, Vector6};

use super::home_sign;
use crate::data::Data;
use crate::kinematics::inverse_position;
use crate::model::Model;
use crate::pose::Pose;

/// The coefficients `c₀ … c₆` of `det N(s)` (see the module's text) of a
/// UPS platform along `p(s) = pose.position + s·direction` at the pose's
/// orientation, interpolated through seven values; `None` for PUS legs.
pub fn ups_determinant_polynomial(
    model: &Model,
    pose: &Pose,
    direction: &Vector3<f64>,
) -> Option<[f64; 7]> {
    let r = pose.rotation_matrix();
    let mut bases = Vec::with_capacity(6);
    for leg in model.legs() {
        // the form holds for legs whose links pivot about fixed base joints
        let base = leg.kind.lower_joint();
        if !base.is_fixed() {
            return None;
        }
        bases.push((base.origin_b_m, r * leg.platform_joint_p_m));
    }
    let det_n = |s: f64| {
        let p = pose.position_m + direction * s;
        let n = Matrix6::from_fn(|i, j| {
            let (b, a) = bases[i];
            let l = p + a - b;
            let m = a.cross(&l);
            if j < 3 {
                l[j]
            } else {
                m[j - 3]
            }
        });
        n.determinant()
    };
    // Vandermonde through s = −3 … 3 (in units of 0.1 m): exact for degree 6
    let nodes: [f64; 7] = std::array::from_fn(|k| (k as f64 - 3.0) * 0.1);
    let v = SMatrix::<f64, 7, 7>::from_fn(|i, j| nodes[i].powi(j as i32));
    let y = SMatrix::<f64, 7, 1>::from_fn(|i, _| det_n(nodes[i]));
    let c = v.lu().solve(&y)?;
    Some(std::array::from_fn(|k| c[k]))
}

/// The distance [m] along the unit `direction` (a translation at the pose's
/// orientation, or with `rotation` a turn about it through the {P} origin,
/// in rad) to the nearest sign change of the Jacobian's determinant, within
/// `reach`; `None` when there is none (or a leg stops reaching first).
pub fn distance_along(
    model: &Model,
    data: &mut Data,
    pose: &Pose,
    direction: &Vector3<f64>,
    rotation: bool,
    reach: f64,
) -> Option<f64> {
    let sign = home_sign(model, data);
    let at = |data: &mut Data, s: f64| -> Option<f64> {
        let p = if rotation {
            Pose {
                position_m: pose.position_m,
                rotation: nalgebra::UnitQuaternion::from_scaled_axis(direction * s) * pose.rotation,
            }
        } else {
            Pose {
                position_m: pose.position_m + direction * s,
                rotation: pose.rotation,
            }
        };
        inverse_position(model, data, &p).ok()?;
        Some(data.jacobian.determinant() * sign)
    };
    let h = if rotation { 0.1_f64.to_radians() } else { 1e-3 };
    let start = at(data, 0.0)?;
    if start <= 0.0 {
        return Some(0.0);
    }
    let mut good = 0.0;
    let mut s = h;
    while s <= reach {
        let d = at(data, s)?;
        if d <= 0.0 {
            let (mut lo, mut hi) = (good, s);
            while hi - lo > 1e-12 {
                let mid = 0.5 * (lo + hi);
                match at(data, mid) {
                    Some(x) if x > 0.0 => lo = mid,
                    _ => hi = mid,
                }
            }
            return Some(0.5 * (lo + hi));
        }
        good = s;
        s += h;
    }
    None
}

/// The Jacobian's smallest singular value over its largest at the pose
/// `data` holds (0 at a singularity, 1 for an isotropic one), the rotation
/// columns scaled by `length` [m] so that both parts are in metres.
pub fn inverse_condition(data: &Data, length_m: f64) -> f64 {
    let scale = Vector6::new(
        1.0,
        1.0,
        1.0,
        1.0 / length_m,
        1.0 / length_m,
        1.0 / length_m,
    );
    let j = data.jacobian * Matrix6::from_diagonal(&scale);
    let s = j.singular_values();
    let (lo, hi) = s
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(a, b), &x| (a.min(x), b.max(x)));
    if hi > 0.0 {
        lo / hi
    } else {
        0.0
    }
}
