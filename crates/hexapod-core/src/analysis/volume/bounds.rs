//! The box the volume is integrated over: where every leg could reach, and
//! where the platform is feasible at all.

use nalgebra::Vector3;

use super::line::{line_axis, line_intervals, Line};
use crate::analysis::home_sign;
use crate::data::Data;
use crate::model::Model;

/// A box of positions [m]: `min` and `max` corners.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Lower corner.
    pub min: Vector3<f64>,
    /// Upper corner.
    pub max: Vector3<f64>,
}

/// Positions where every leg could possibly reach, at `rotation`: the
/// intersection over legs of the box about each leg's reachable set.
pub fn bounds(model: &Model, rotation: &nalgebra::UnitQuaternion<f64>) -> Bounds {
    let mut min = Vector3::repeat(f64::NEG_INFINITY);
    let mut max = Vector3::repeat(f64::INFINITY);
    for leg in model.legs() {
        let ra = rotation * leg.platform_joint_p_m;
        let (lo, hi) = leg.kind.reach_box([leg.range.min_m, leg.range.max_m], &ra);
        min = min.sup(&lo);
        max = max.inf(&hi);
    }
    Bounds { min, max }
}

impl Bounds {
    /// The box with its axes reordered so that `axis` comes second: the
    /// order [`integrate`] takes (its lines run along the second axis).
    pub fn across(&self, axis: usize) -> Bounds {
        let (i, j) = Line::across(axis);
        let pick = |v: &Vector3<f64>| Vector3::new(v[i], v[axis], v[j]);
        Bounds {
            min: pick(&self.min),
            max: pick(&self.max),
        }
    }
}

/// The box of the feasible positions at `rotation`, found on the exact
/// feasible intervals of `lines`² lines across [`bounds`] and widened by
/// one line's spacing on each side across them (a sliver between lines may
/// stick out that far); `None` when no line holds a feasible position.
pub fn feasible_bounds(
    model: &Model,
    data: &mut Data,
    rotation: &nalgebra::UnitQuaternion<f64>,
    lines: usize,
) -> Option<Bounds> {
    let b = bounds(model, rotation);
    if (b.max - b.min).iter().any(|w| *w <= 0.0) {
        return None;
    }
    let sign = home_sign(model, data);
    let axis = line_axis(model);
    let (i, j) = Line::across(axis);
    let lines = lines.max(2);
    let (mut points, mut intervals) = (Vec::with_capacity(64), Vec::with_capacity(16));
    let mut found = Bounds {
        min: Vector3::repeat(f64::INFINITY),
        max: Vector3::repeat(f64::NEG_INFINITY),
    };
    let step = |k: usize| (b.max[k] - b.min[k]) / (lines - 1) as f64;
    for a in 0..lines {
        for c in 0..lines {
            let (u, v) = (b.min[i] + a as f64 * step(i), b.min[j] + c as f64 * step(j));
            let line = Line::along(axis, u, v);
            line_intervals(
                model,
                data,
                rotation,
                &line,
                (b.min[axis], b.max[axis]),
                sign,
                &mut points,
                &mut intervals,
            );
            for &(s, e) in intervals.iter() {
                found.min = found.min.inf(&line.at(s));
                found.max = found.max.sup(&line.at(e));
            }
        }
    }
    if !found.min.iter().all(|x| x.is_finite()) {
        return None;
    }
    for k in [i, j] {
        found.min[k] = (found.min[k] - step(k)).max(b.min[k]);
        found.max[k] = (found.max[k] + step(k)).min(b.max[k]);
    }
    Some(found)
}
