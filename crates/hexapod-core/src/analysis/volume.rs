//! The constant-orientation workspace: the positions of the {P} origin at
//! which the platform, at a fixed orientation, is feasible (`super`).
//!
//! Its volume is `∫∫ L(x, z) dx dz`, where `L` is the length of the
//! feasible part of the line along y at `(x, z)`. On such a line every limit
//! has its boundary at points found exactly: a UPS leg's range is a
//! spherical shell about `bᵢ − R aᵢ` (two square roots); a PUS leg's slider
//! reaches the ends of its rail and its link the serial margin where
//! quadratics in y vanish; the UPS determinant is a cubic along the line
//! (`singularity`), and a PUS determinant's sign changes are bracketed on a
//! fine grid and bisected. Between consecutive boundary points the whole
//! feasibility test decides, so `L` is exact to the roots' precision; the
//! two outer integrals are adaptive Simpson quadratures to a relative
//! tolerance.

use nalgebra::{Matrix6, Vector3};

use super::{home_sign, limit_at};
use crate::data::Data;
use crate::leg::LegKind;
use crate::model::Model;
use crate::pose::Pose;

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
        let (lo, hi) = match &leg.kind {
            LegKind::Ups(u) => {
                let c = u.base_joint_b_m - ra;
                (
                    c.add_scalar(-leg.range.max_m),
                    c.add_scalar(leg.range.max_m),
                )
            }
            LegKind::Pus(p) => {
                let a = p.rail.start_b_m + p.rail.direction_b * leg.range.min_m.max(0.0);
                let b = p.rail.start_b_m + p.rail.direction_b * leg.range.max_m;
                let l = p.link_length_m;
                (a.inf(&b).add_scalar(-l) - ra, a.sup(&b).add_scalar(l) - ra)
            }
        };
        min = min.sup(&lo);
        max = max.inf(&hi);
    }
    Bounds { min, max }
}

/// Real roots of `a y² + b y + c = 0`.
fn quadratic(a: f64, b: f64, c: f64, out: &mut Vec<f64>) {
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
    // the numerically stable pair
    let q = -0.5 * (b + b.signum() * s);
    if q != 0.0 {
        out.push(q / a);
        out.push(c / q);
    } else {
        out.push(0.0);
    }
}

/// Real roots of the cubic `c₀ + c₁y + c₂y² + c₃y³` (by the companion
/// matrix's eigenvalues, polished by Newton steps).
fn cubic(c: [f64; 4], out: &mut Vec<f64>) {
    let scale = c.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if scale == 0.0 {
        return;
    }
    if c[3].abs() < 1e-12 * scale {
        quadratic(c[2], c[1], c[0], out);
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

/// The feasible length of the line along y at `(x, z)` between `y0` and
/// `y1`, at `rotation`; `sign` is [`home_sign`]; `points` is scratch for
/// the boundary points.
#[allow(clippy::too_many_arguments)]
pub fn line_length(
    model: &Model,
    data: &mut Data,
    rotation: &nalgebra::UnitQuaternion<f64>,
    x: f64,
    z: f64,
    (y0, y1): (f64, f64),
    sign: f64,
    points: &mut Vec<f64>,
) -> f64 {
    points.clear();
    points.push(y0);
    points.push(y1);
    let mut ups = true;
    for leg in model.legs() {
        let ra = rotation * leg.platform_joint_p_m;
        match &leg.kind {
            LegKind::Ups(u) => {
                let c = u.base_joint_b_m - ra;
                let rho2 = (x - c.x).powi(2) + (z - c.z).powi(2);
                for r in [leg.range.min_m, leg.range.max_m] {
                    let h = r * r - rho2;
                    if h >= 0.0 {
                        points.push(c.y - h.sqrt());
                        points.push(c.y + h.sqrt());
                    }
                }
            }
            LegKind::Pus(p) => {
                ups = false;
                // d(y) = x_i − A₀ = d0 + y·e_y
                let d0 = Vector3::new(x, 0.0, z) + ra - p.rail.start_b_m;
                let a = p.rail.direction_b;
                let l = p.link_length_m;
                // k(y) = (a·d)² − d·d + l² = ka y² + kb y + kc
                let (ad0, ay) = (a.dot(&d0), a.y);
                let (ka, kb, kc) = (
                    ay * ay - 1.0,
                    2.0 * (ad0 * ay - d0.y),
                    ad0 * ad0 - d0.dot(&d0) + l * l,
                );
                let margin = (l * p.singularity_margin_rad.sin()).powi(2);
                quadratic(ka, kb, kc - margin, points);
                quadratic(ka, kb, kc, points);
                // q(y) = q* ⇔ (q* − a·d)² = k(y): (q* − ad0 − ay y)² − k(y) = 0
                for qs in [leg.range.min_m, leg.range.max_m] {
                    let e = qs - ad0;
                    quadratic(ay * ay - ka, -2.0 * e * ay - kb, e * e - kc, points);
                }
            }
        }
    }
    let at = |y: f64| Pose {
        position_m: Vector3::new(x, y, z),
        rotation: *rotation,
    };
    // the determinant's sign changes: the UPS cubic, or a fine grid for PUS
    if ups {
        let r = rotation.to_rotation_matrix();
        let det_n = |y: f64| {
            let p = Vector3::new(x, y, z);
            Matrix6::from_fn(|i, j| {
                let leg = &model.legs()[i];
                let LegKind::Ups(u) = &leg.kind else {
                    return 0.0;
                };
                let ra = r * leg.platform_joint_p_m;
                let l = p + ra - u.base_joint_b_m;
                if j < 3 {
                    l[j]
                } else {
                    ra.cross(&l)[j - 3]
                }
            })
            .determinant()
        };
        // the cubic through four values, in a local variable t = y − mid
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
    } else {
        // the PUS determinant is no polynomial: bracket its sign changes on
        // a grid over each stretch where every other limit holds
        points.retain(|y| y.is_finite() && *y >= y0 && *y <= y1);
        points.sort_by(f64::total_cmp);
        let det = |data: &mut Data, y: f64| -> Option<f64> {
            crate::kinematics::inverse_position(model, data, &at(y)).ok()?;
            Some(data.jacobian.determinant())
        };
        let stretches: Vec<(f64, f64)> = points
            .windows(2)
            .filter(|w| w[1] > w[0])
            .filter(|w| {
                matches!(
                    limit_at(model, data, &at(0.5 * (w[0] + w[1])), sign),
                    None | Some(super::Limit::ParallelSingularity)
                )
            })
            .map(|w| (w[0], w[1]))
            .collect();
        const GRID: usize = 32;
        for (a, b) in stretches {
            let mut last: Option<(f64, f64)> = None;
            for k in 0..=GRID {
                let y = a + (b - a) * k as f64 / GRID as f64;
                let d = det(data, y);
                if let (Some((yl, dl)), Some(d)) = (last, d) {
                    if dl * d < 0.0 {
                        let (mut lo, mut hi) = (yl, y);
                        for _ in 0..60 {
                            let m = 0.5 * (lo + hi);
                            match det(data, m) {
                                Some(dm) if dm * dl > 0.0 => lo = m,
                                _ => hi = m,
                            }
                        }
                        points.push(0.5 * (lo + hi));
                    }
                }
                last = d.map(|d| (y, d));
            }
        }
    }
    points.retain(|y| y.is_finite() && *y >= y0 && *y <= y1);
    points.sort_by(f64::total_cmp);
    let mut length = 0.0;
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        if b - a > 0.0 && limit_at(model, data, &at(0.5 * (a + b)), sign).is_none() {
            length += b - a;
        }
    }
    length
}

/// Adaptive Simpson of `f` on `[a, b]` to relative tolerance `tol` of
/// `scale` (at most `depth` halvings).
fn simpson(f: &mut dyn FnMut(f64) -> f64, a: f64, b: f64, tol: f64, depth: u32) -> f64 {
    // start from panels fine enough that no part of the set falls between
    // the first samples (the workspace need not reach the box's centre)
    const PANELS: usize = 24;
    let h = (b - a) / PANELS as f64;
    let mut total = 0.0;
    let mut fa = f(a);
    for k in 0..PANELS {
        let (x0, x1) = (a + k as f64 * h, a + (k + 1) as f64 * h);
        let (fm, fb) = (f(0.5 * (x0 + x1)), f(x1));
        let whole = h / 6.0 * (fa + 4.0 * fm + fb);
        total += step(f, x0, x1, fa, fm, fb, whole, tol / PANELS as f64, depth);
        fa = fb;
    }
    total
}

#[allow(clippy::too_many_arguments)]
fn step(
    f: &mut dyn FnMut(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fm: f64,
    fb: f64,
    whole: f64,
    tol: f64,
    depth: u32,
) -> f64 {
    let m = 0.5 * (a + b);
    let (lm, rm) = (f(0.5 * (a + m)), f(0.5 * (m + b)));
    let left = (m - a) / 6.0 * (fa + 4.0 * lm + fm);
    let right = (b - m) / 6.0 * (fm + 4.0 * rm + fb);
    let diff = left + right - whole;
    if depth == 0 || diff.abs() <= 15.0 * tol {
        return left + right + diff / 15.0;
    }
    step(f, a, m, fa, lm, fm, left, tol / 2.0, depth - 1)
        + step(f, m, b, fm, rm, fb, right, tol / 2.0, depth - 1)
}

/// The integral of a line length `length(x, z)` over the box's x and z: a
/// volume [m³], to about `relative` of itself.
pub fn integrate(length: &mut dyn FnMut(f64, f64) -> f64, b: &Bounds, relative: f64) -> f64 {
    // a first coarse pass sets the absolute tolerance of the fine one
    let mut pass = |tol_of: f64| {
        let mut area = |z: f64| {
            let mut line = |x: f64| length(x, z);
            simpson(
                &mut line,
                b.min.x,
                b.max.x,
                tol_of * (b.max.x - b.min.x) * (b.max.y - b.min.y),
                10,
            )
        };
        simpson(
            &mut area,
            b.min.z,
            b.max.z,
            tol_of * (b.max.x - b.min.x) * (b.max.y - b.min.y) * (b.max.z - b.min.z),
            10,
        )
    };
    let box_volume = (b.max - b.min).product();
    let rough = pass(1e-3);
    if rough <= 0.0 {
        return 0.0;
    }
    pass(relative * rough / box_volume)
}

/// The volume [m³] of the constant-orientation workspace at `rotation`, to
/// about `relative` of itself.
pub fn volume(
    model: &Model,
    data: &mut Data,
    rotation: &nalgebra::UnitQuaternion<f64>,
    relative: f64,
) -> f64 {
    let b = bounds(model, rotation);
    if (b.max - b.min).iter().any(|w| *w <= 0.0) {
        return 0.0;
    }
    let sign = home_sign(model, data);
    let mut points = Vec::with_capacity(64);
    let mut length = |x: f64, z: f64| {
        line_length(
            model,
            data,
            rotation,
            x,
            z,
            (b.min.y, b.max.y),
            sign,
            &mut points,
        )
    };
    integrate(&mut length, &b, relative)
}
