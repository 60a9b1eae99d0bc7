//! One line of the volume: its boundary points along the line, found in
//! closed form where each limit has one and bracketed on a grid where not,
//! and the feasible intervals between them.

use nalgebra::{Matrix6, Vector3};

use crate::analysis::limit_at;
use crate::data::Data;
use crate::math::quadratic_roots;
use crate::model::Model;
use crate::pose::Pose;

/// Real roots of the cubic `c₀ + c₁y + c₂y² + c₃y³` (by the companion
/// matrix's eigenvalues, polished by Newton steps).
fn cubic(c: [f64; 4], out: &mut Vec<f64>) {
    let scale = c.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if scale == 0.0 {
        return;
    }
    if c[3].abs() < 1e-12 * scale {
        quadratic_roots(c[2], c[1], c[0], out);
        return;
    }
    let (a, b, d) = (c[2] / c[3], c[1] / c[3], c[0] / c[3]);
    let m = nalgebra::Matrix3::new(0.0, 0.0, -d, 1.0, 0.0, -b, 0.0, 1.0, -a);
    for z in m.complex_eigenvalues().iter() {
        if z.im.abs() <= 1e-9 * (1.0 + z.re.abs()) {
            let mut y = z.re;
            for _ in 0..3 {
                let f = d + y * (b + y * (a + y));
                let df = b + y * (2.0 * a + 3.0 * y);
                if df != 0.0 {
                    y -= f / df;
                }
            }
            out.push(y);
        }
    }
}

/// A line along a coordinate axis of {B}: the points `origin + t·e_axis`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    /// Which axis it runs along: 0 (x), 1 (y) or 2 (z).
    pub axis: usize,
    /// The point at `t = 0` (its coordinate along the axis is 0) [m].
    pub origin: Vector3<f64>,
}

impl Line {
    /// The line along `axis` through the point whose other two coordinates,
    /// in the order x, y, z, are `u` and `v` [m].
    pub fn along(axis: usize, u: f64, v: f64) -> Line {
        let (i, j) = Line::across(axis);
        let mut origin = Vector3::zeros();
        origin[i] = u;
        origin[j] = v;
        Line { axis, origin }
    }

    /// The two axes across `axis`, in the order x, y, z.
    pub fn across(axis: usize) -> (usize, usize) {
        match axis {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        }
    }

    /// The point at `t` [m].
    pub fn at(&self, t: f64) -> Vector3<f64> {
        let mut p = self.origin;
        p[self.axis] += t;
        p
    }
}

/// The feasible intervals `(t₀, t₁)` of `line` between `span.0` and
/// `span.1`, at `rotation`, into `out`; `sign` is [`home_sign`]; `points`
/// is scratch for the boundary points.
#[allow(clippy::too_many_arguments)]
pub fn line_intervals(
    model: &Model,
    data: &mut Data,
    rotation: &nalgebra::UnitQuaternion<f64>,
    line: &Line,
    (y0, y1): (f64, f64),
    sign: f64,
    points: &mut Vec<f64>,
    out: &mut Vec<(f64, f64)>,
) {
    points.clear();
    out.clear();
    points.push(y0);
    points.push(y1);
    let k = line.axis;
    let mut ups = true;
    let passive = model.passive_limits();
    for (i, leg) in model.legs().iter().enumerate() {
        let ra = rotation * leg.platform_joint_p_m;
        // a leg whose lower joint moves (a slider) has no determinant cubic
        ups &= leg.kind.lower_joint().is_fixed();
        let cones = match passive {
            Some(p) => [
                (p.base_cone_rad, p.base_axes_b[i]),
                (p.platform_cone_rad, rotation * p.platform_axes_p[i]),
            ],
            None => [(None, Vector3::zeros()); 2],
        };
        let range = [leg.range.min_m, leg.range.max_m];
        leg.kind
            .line_crossings(range, &line.origin, &ra, k, &cones, points);
    }
    let at = |t: f64| Pose {
        position_m: line.at(t),
        rotation: *rotation,
    };
    let arms: [Vector3<f64>; 6] =
        std::array::from_fn(|i| rotation * model.legs()[i].platform_joint_p_m);
    let hold = |t: f64| legs_hold(model, &arms.map(|a| line.at(t) + a));
    // the UPS determinant's sign changes: its cubic
    if ups {
        let r = rotation.to_rotation_matrix();
        let det_n = |t: f64| {
            let p = line.at(t);
            Matrix6::from_fn(|i, j| {
                let leg = &model.legs()[i];
                let base = leg.kind.lower_joint();
                if !base.is_fixed() {
                    return 0.0;
                }
                let ra = r * leg.platform_joint_p_m;
                let l = p + ra - base.origin_b_m;
                if j < 3 {
                    l[j]
                } else {
                    ra.cross(&l)[j - 3]
                }
            })
            .determinant()
        };
        // the cubic through four values, in a local variable s = (t − mid)/h
        let mid = 0.5 * (y0 + y1);
        let h = 0.5 * (y1 - y0).max(1e-3);
        let f = [
            det_n(mid - h),
            det_n(mid - h / 3.0),
            det_n(mid + h / 3.0),
            det_n(mid + h),
        ];
        let t: [f64; 4] = [-1.0, -1.0 / 3.0, 1.0 / 3.0, 1.0];
        let v = nalgebra::Matrix4::from_fn(|i, j| t[i].powi(j as i32));
        if let Some(c) = v.lu().solve(&nalgebra::Vector4::from(f)) {
            let start = points.len();
            cubic([c[0], c[1], c[2], c[3]], points);
            for y in &mut points[start..] {
                *y = mid + h * *y;
            }
        }
    }
    // limits with no closed form along the line: the links' interference,
    // traced (UPS); the PUS determinant and cones, bracketed
    let interference = passive.is_some_and(|p| p.link_radius_m.is_some());
    let pus_cones =
        !ups && passive.is_some_and(|p| p.base_cone_rad.is_some() || p.platform_cone_rad.is_some());
    // along rails parallel to the line the sliders all move with the
    // platform and the Jacobian does not change: its sign is the midpoint's
    let pus_constant = !ups
        && model.legs().iter().all(|leg| {
            let rail = leg.kind.lower_joint();
            !rail.is_fixed() && rail.direction_b[k].abs() >= 1.0 - 1e-12
        });
    let grid = (!ups && !pus_constant) || pus_cones || (!ups && interference);
    let trace = ups && interference;
    if grid || trace {
        let bracketed = |l: crate::analysis::Limit| {
            use crate::analysis::Limit::*;
            match l {
                LinkInterference { .. } => true,
                ParallelSingularity | BaseJointCone { .. } | PlatformJointCone { .. } => !ups,
                _ => false,
            }
        };
        points.retain(|y| y.is_finite() && *y >= y0 && *y <= y1);
        points.sort_by(f64::total_cmp);
        let n = points.len();
        for w in 0..n.saturating_sub(1) {
            let (a, b) = (points[w], points[w + 1]);
            if b <= a || !hold(0.5 * (a + b)) {
                continue;
            }
            match limit_at(model, data, &at(0.5 * (a + b)), sign) {
                None => {}
                Some(l) if bracketed(l) => {}
                Some(_) => continue,
            }
            if trace {
                trace_clearance(model, data, &at, (a, b), points);
            } else {
                bracket_on_grid(model, data, &at, (a, b), sign, points);
            }
        }
    }
    points.retain(|y| y.is_finite() && *y >= y0 && *y <= y1);
    points.sort_by(f64::total_cmp);
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let m = 0.5 * (a + b);
        if b - a > 0.0 && hold(m) && limit_at(model, data, &at(m), sign).is_none() {
            match out.last_mut() {
                Some(last) if last.1 == a => last.1 = b,
                _ => out.push((a, b)),
            }
        }
    }
}

/// Whether every leg reaches the platform joints `joints` (in {B}, [m]) and
/// keeps its actuated joint in range (PUS: its link outside the serial
/// margin) — the cheap part of [`limit_at`], which tells most stretches of a
/// line apart without kinematics.
fn legs_hold(model: &Model, joints: &[Vector3<f64>; 6]) -> bool {
    model.legs().iter().zip(joints).all(|(leg, x)| {
        leg.kind
            .coordinate_at(x)
            .is_some_and(|q| leg.range.contains(q))
    })
}

/// Points per stretch on which limits with no closed form are bracketed.
const GRID: usize = 16;

/// The changes of feasibility on `(a, b)` found on a grid of [`GRID`]
/// points, each bisected to the last bit, pushed to `points`.
fn bracket_on_grid(
    model: &Model,
    data: &mut Data,
    at: &dyn Fn(f64) -> Pose,
    (a, b): (f64, f64),
    sign: f64,
    points: &mut Vec<f64>,
) {
    let mut last: Option<(f64, bool)> = None;
    for g in 0..=GRID {
        let y = a + (b - a) * g as f64 / GRID as f64;
        let ok = limit_at(model, data, &at(y), sign).is_none();
        if let Some((yl, okl)) = last {
            if ok != okl {
                let (mut lo, mut hi) = (yl, y);
                for _ in 0..60 {
                    let m = 0.5 * (lo + hi);
                    if (limit_at(model, data, &at(m), sign).is_none()) == okl {
                        lo = m;
                    } else {
                        hi = m;
                    }
                }
                points.push(0.5 * (lo + hi));
            }
        }
        last = Some((y, ok));
    }
}

/// The zeros of the legs' clearance on `(a, b)`, pushed to `points`. At a
/// fixed orientation every point of a UPS leg moves at most as far as the
/// platform, so two legs' distance changes at most twice as fast: a step of
/// half the clearance's magnitude cannot cross a zero. Steps shorter than
/// [`TRACE_RESOLUTION_M`] are taken at that length (a touch shorter than it
/// may be missed); each sign change is bisected.
fn trace_clearance(
    model: &Model,
    data: &mut Data,
    at: &dyn Fn(f64) -> Pose,
    (a, b): (f64, f64),
    points: &mut Vec<f64>,
) {
    let clearance = |data: &mut Data, t: f64| -> f64 {
        match crate::kinematics::inverse_position(model, data, &at(t)) {
            Ok(_) => {
                crate::analysis::passive::link_clearance(model, data).map_or(f64::INFINITY, |c| c.0)
            }
            Err(_) => f64::NAN,
        }
    };
    let mut t = a;
    let mut c = clearance(data, t);
    while t < b && c.is_finite() {
        let next = (t + (0.5 * c.abs()).max(TRACE_RESOLUTION_M)).min(b);
        let cn = clearance(data, next);
        if !cn.is_finite() {
            return;
        }
        if (cn < 0.0) != (c < 0.0) {
            let (mut lo, mut hi) = (t, next);
            for _ in 0..60 {
                let m = 0.5 * (lo + hi);
                if (clearance(data, m) < 0.0) == (c < 0.0) {
                    lo = m;
                } else {
                    hi = m;
                }
            }
            points.push(0.5 * (lo + hi));
        }
        (t, c) = (next, cn);
    }
}

/// The shortest step [m] of [`trace_clearance`].
const TRACE_RESOLUTION_M: f64 = 1e-4;

/// The axis the volume's lines run along: for PUS legs the coordinate axis
/// nearest the rails' mean direction (along parallel rails the slider
/// positions are linear in the line's parameter, and the Jacobian constant),
/// y for UPS legs.
pub fn line_axis(model: &Model) -> usize {
    let mut mean = Vector3::zeros();
    for leg in model.legs() {
        let lower = leg.kind.lower_joint();
        if lower.is_fixed() {
            return 1;
        }
        mean += lower.direction_b.abs();
    }
    mean.imax()
}
