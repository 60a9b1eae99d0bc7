//! The constant-orientation workspace: the positions of the {P} origin at
//! which the platform, at a fixed orientation, is feasible (`super`).
//!
//! Its volume is `∫∫ L(x, z) dx dz`, where `L` is the length of the
//! feasible part of the line along y at `(x, z)`. On such a line every limit
//! has its boundary at points found exactly: a UPS leg's range is a
//! spherical shell about `bᵢ − R aᵢ` (two square roots); a PUS leg's slider
//! reaches the ends of its rail and its link the serial margin where
//! quadratics in y vanish; the UPS determinant is a cubic along the line
//! (`singularity`) and a UPS joint's cone edge a quadratic; a PUS
//! determinant's sign changes, a PUS joint's cone and the links'
//! interference are bracketed on a fine grid and bisected. Between consecutive boundary points the whole
//! feasibility test decides, so `L` is exact to the roots' precision; the
//! two outer integrals are adaptive Simpson quadratures to a relative
//! tolerance.

use nalgebra::{Matrix6, Vector3};

use super::{home_sign, limit_at};
use crate::data::Data;
use crate::math::quadratic_roots;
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
        let bracketed = |l: super::Limit| {
            use super::Limit::*;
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
            Ok(_) => super::passive::link_clearance(model, data).map_or(f64::INFINITY, |c| c.0),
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

/// Panels every Simpson quadrature starts from: fine enough that no part of
/// the set falls between the first samples (the workspace need not reach the
/// box's centre).
const PANELS: usize = 24;

/// Which of the [`PANELS`] a quadrature takes: all in order, or the next
/// one a shared counter hands out (threads sharing one quadrature).
#[derive(Debug, Clone, Copy)]
enum Panels<'a> {
    All,
    Shared(&'a std::sync::atomic::AtomicUsize),
}

/// Adaptive Simpson of `f` over the panels `panels` of `[a, b]` cut in
/// [`PANELS`], to absolute tolerance `tol` over the whole (at most `depth`
/// halvings).
fn simpson(
    f: &mut dyn FnMut(f64) -> f64,
    a: f64,
    b: f64,
    tol: f64,
    depth: u32,
    panels: Panels,
) -> f64 {
    let h = (b - a) / PANELS as f64;
    let mut total = 0.0;
    let mut last: Option<(usize, f64)> = None;
    loop {
        let k = match panels {
            Panels::All => last.map_or(0, |(k, _)| k + 1),
            Panels::Shared(next) => next.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
        };
        if k >= PANELS {
            return total;
        }
        let (x0, x1) = (a + k as f64 * h, a + (k + 1) as f64 * h);
        // the panel before's right end, when it was this thread's
        let fa = match last {
            Some((j, fb)) if j + 1 == k => fb,
            _ => f(x0),
        };
        let (fm, fb) = (f(0.5 * (x0 + x1)), f(x1));
        let whole = h / 6.0 * (fa + 4.0 * fm + fb);
        total += step(f, x0, x1, fa, fm, fb, whole, tol / PANELS as f64, depth);
        last = Some((k, fb));
    }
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

/// One pass of the double quadrature over the outer panels `panels`, to
/// `tol_of` of the box's volume.
fn pass(length: &mut dyn FnMut(f64, f64) -> f64, b: &Bounds, tol_of: f64, panels: Panels) -> f64 {
    let w = b.max - b.min;
    let mut area = |z: f64| {
        let mut line = |x: f64| length(x, z);
        simpson(
            &mut line,
            b.min.x,
            b.max.x,
            tol_of * w.x * w.y,
            10,
            Panels::All,
        )
    };
    simpson(
        &mut area,
        b.min.z,
        b.max.z,
        tol_of * w.product(),
        10,
        panels,
    )
}

/// The integral of a line length `length(x, z)` over the box's x and z
/// (the lines along its y): a volume [m³], to about `relative` of itself.
pub fn integrate(length: &mut dyn FnMut(f64, f64) -> f64, b: &Bounds, relative: f64) -> f64 {
    // a first coarse pass sets the absolute tolerance of the fine one
    let rough = pass(length, b, 1e-3, Panels::All);
    if rough <= 0.0 {
        return 0.0;
    }
    pass(
        length,
        b,
        relative * rough / (b.max - b.min).product(),
        Panels::All,
    )
}

/// [`integrate`] on `threads` threads, each with the line length `make`
/// gives it (its own scratch), each taking the next outer panel left (the
/// workspace fills the box unevenly): the same quadrature, so the same
/// result but for the order of the sum.
pub fn integrate_parallel<F, L>(make: &F, b: &Bounds, relative: f64, threads: usize) -> f64
where
    F: Fn() -> L + Sync,
    L: FnMut(f64, f64) -> f64,
{
    let threads = threads.clamp(1, PANELS);
    let run = |tol_of: f64| -> f64 {
        let next = std::sync::atomic::AtomicUsize::new(0);
        std::thread::scope(|s| {
            let handles: Vec<_> = (0..threads)
                .map(|_| {
                    let next = &next;
                    s.spawn(move || {
                        let mut length = make();
                        pass(&mut length, b, tol_of, Panels::Shared(next))
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().expect("a quadrature thread does not panic"))
                .sum()
        })
    };
    let rough = run(1e-3);
    if rough <= 0.0 {
        return 0.0;
    }
    run(relative * rough / (b.max - b.min).product())
}

/// The pieces of the constant-orientation workspace: the feasible
/// intervals of a grid of lines across its box, joined where intervals of
/// neighbouring lines overlap, and which piece holds a given position.
/// Along each line the pieces are told apart exactly; across, to the grid's
/// spacing.
#[derive(Debug, Clone)]
pub struct Pieces {
    axis: usize,
    grid: usize,
    origin: (f64, f64),
    spacing: (f64, f64),
    /// Per line (row-major over the two axes across), its intervals and their labels.
    lines: Vec<Vec<(f64, f64, usize)>>,
    /// The label of the piece holding the position asked for.
    pub home: Option<usize>,
    /// How many pieces there are (each at least a thousandth of the whole).
    pub count: usize,
}

fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

/// The pieces on `grid`² lines, with the one holding `position` as home's.
pub fn pieces(
    model: &Model,
    data: &mut Data,
    rotation: &nalgebra::UnitQuaternion<f64>,
    position: &Vector3<f64>,
    grid: usize,
) -> Pieces {
    let b = bounds(model, rotation);
    let sign = home_sign(model, data);
    let axis = line_axis(model);
    let (i, j) = Line::across(axis);
    let grid = grid.max(2);
    let spacing = (
        (b.max[i] - b.min[i]) / (grid - 1) as f64,
        (b.max[j] - b.min[j]) / (grid - 1) as f64,
    );
    let origin = (b.min[i], b.min[j]);
    let line_of = |k: usize| {
        Line::along(
            axis,
            origin.0 + (k / grid) as f64 * spacing.0,
            origin.1 + (k % grid) as f64 * spacing.1,
        )
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    // every row of lines on the next free thread (each with its own scratch)
    let rows = |work: &(dyn Fn(&mut Data, usize) + Sync)| {
        let next_row = std::sync::atomic::AtomicUsize::new(0);
        std::thread::scope(|s| {
            for _ in 0..threads {
                s.spawn(|| {
                    let mut data = model.make_data();
                    loop {
                        let a = next_row.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        if a >= grid {
                            break;
                        }
                        work(&mut data, a);
                    }
                });
            }
        });
    };
    // per row of lines, each line's feasible intervals
    type Row = Vec<Vec<(f64, f64)>>;
    let found: Vec<std::sync::Mutex<Row>> = (0..grid)
        .map(|_| std::sync::Mutex::new(Vec::new()))
        .collect();
    rows(&|data, a| {
        let (mut points, mut intervals) = (Vec::with_capacity(64), Vec::with_capacity(16));
        let row: Vec<Vec<(f64, f64)>> = (0..grid)
            .map(|c| {
                line_intervals(
                    model,
                    data,
                    rotation,
                    &line_of(a * grid + c),
                    (b.min[axis], b.max[axis]),
                    sign,
                    &mut points,
                    &mut intervals,
                );
                intervals.clone()
            })
            .collect();
        *found[a].lock().expect("no thread panics holding it") = row;
    });
    let mut lines = Vec::with_capacity(grid * grid);
    let mut next = 0;
    for row in found {
        for line in row.into_inner().expect("no thread panicked") {
            lines.push(
                line.into_iter()
                    .map(|(s, e)| {
                        next += 1;
                        (s, e, next - 1)
                    })
                    .collect::<Vec<_>>(),
            );
        }
    }
    // the joins between neighbouring lines, row by row on every thread
    let joins: Vec<std::sync::Mutex<Vec<(usize, usize)>>> = (0..grid)
        .map(|_| std::sync::Mutex::new(Vec::new()))
        .collect();
    rows(&|data, a| {
        let mut row = Vec::new();
        for c in 0..grid {
            let here = a * grid + c;
            for there in [
                (a + 1 < grid).then(|| here + grid),
                (c + 1 < grid).then(|| here + 1),
            ]
            .into_iter()
            .flatten()
            {
                for x in &lines[here] {
                    for y in &lines[there] {
                        // overlapping intervals of neighbouring lines join
                        // where the segment between them, across the lines
                        // at the overlap's middle, stays feasible and clear
                        // of a singularity the determinant only touches
                        if !(x.0 < y.1 && y.0 < x.1) {
                            continue;
                        }
                        let t = 0.5 * (x.0.max(y.0) + x.1.min(y.1));
                        if clear_between(
                            model,
                            data,
                            rotation,
                            &line_of(here).at(t),
                            &line_of(there).at(t),
                            sign,
                        ) {
                            row.push((x.2, y.2));
                        }
                    }
                }
            }
        }
        *joins[a].lock().expect("no thread panics holding it") = row;
    });
    let mut parent: Vec<usize> = (0..next).collect();
    for row in joins {
        for (x, y) in row.into_inner().expect("no thread panicked") {
            let (rx, ry) = (find(&mut parent, x), find(&mut parent, y));
            parent[rx] = ry;
        }
    }
    let roots: Vec<usize> = (0..next).map(|k| find(&mut parent, k)).collect();
    let mut length = vec![0.0; next];
    for line in lines.iter_mut() {
        for iv in line.iter_mut() {
            iv.2 = roots[iv.2];
            length[iv.2] += iv.1 - iv.0;
        }
    }
    // slivers at the edge that the straight joins miss are not pieces: a
    // piece holds at least a thousandth of the whole
    let total: f64 = length.iter().sum();
    let count = length.iter().filter(|l| **l > 1e-3 * total).count();
    // home's: the interval nearest the position on the nearest line
    let a = (((position[i] - origin.0) / spacing.0).round().max(0.0) as usize).min(grid - 1);
    let c = (((position[j] - origin.1) / spacing.1).round().max(0.0) as usize).min(grid - 1);
    let t = position[axis];
    let home = lines[a * grid + c]
        .iter()
        .min_by(|x, y| {
            let d = |iv: &(f64, f64, usize)| (iv.0 - t).max(t - iv.1).max(0.0);
            d(x).total_cmp(&d(y))
        })
        .map(|iv| iv.2);
    Pieces {
        axis,
        grid,
        origin,
        spacing,
        lines,
        home,
        count,
    }
}

impl Pieces {
    /// Whether the interval `(s, e)` of the line at `(u, v)` belongs to
    /// home's piece: an interval of home's on one of the 2×2 grid lines
    /// about it overlaps it (4×4 where none of those holds anything there).
    pub fn is_home(&self, u: f64, v: f64, (s, e): (f64, f64)) -> bool {
        let Some(home) = self.home else {
            return false;
        };
        let fu = (u - self.origin.0) / self.spacing.0;
        let fv = (v - self.origin.1) / self.spacing.1;
        for reach in [0_isize, 1] {
            let mut any = false;
            for a in fu.floor() as isize - reach..=fu.ceil() as isize + reach {
                for c in fv.floor() as isize - reach..=fv.ceil() as isize + reach {
                    if a < 0 || c < 0 || a >= self.grid as isize || c >= self.grid as isize {
                        continue;
                    }
                    for iv in &self.lines[a as usize * self.grid + c as usize] {
                        if iv.0 < e && s < iv.1 {
                            if iv.2 == home {
                                return true;
                            }
                            any = true;
                        }
                    }
                }
            }
            if any {
                return false;
            }
        }
        false
    }

    /// The axis the lines run along.
    pub fn axis(&self) -> usize {
        self.axis
    }
}

/// Points checked between two neighbouring lines' intervals before they
/// are joined into one piece.
const JOIN_SAMPLES: usize = 16;

/// Whether the straight way from `p` to `q` (both feasible) is feasible:
/// [`JOIN_SAMPLES`] points on it pass `limit_at`, and where the relative
/// determinant dips between them (a smaller sample inside than at both
/// ends), its minimum, found by golden section, is not a singularity.
fn clear_between(
    model: &Model,
    data: &mut Data,
    rotation: &nalgebra::UnitQuaternion<f64>,
    p: &Vector3<f64>,
    q: &Vector3<f64>,
    sign: f64,
) -> bool {
    let pose = |f: f64| Pose {
        position_m: p + (q - p) * f,
        rotation: *rotation,
    };
    let det = |data: &mut Data, f: f64| -> f64 {
        match crate::kinematics::inverse_position(model, data, &pose(f)) {
            Ok(_) => (super::relative_determinant(model, data) * sign).abs(),
            Err(_) => 0.0,
        }
    };
    let mut samples = [0.0; JOIN_SAMPLES + 1];
    for (k, s) in samples.iter_mut().enumerate() {
        let f = k as f64 / JOIN_SAMPLES as f64;
        if k > 0 && k < JOIN_SAMPLES && limit_at(model, data, &pose(f), sign).is_some() {
            return false;
        }
        *s = det(data, f);
    }
    let (k, low) =
        samples.iter().enumerate().fold(
            (0, f64::INFINITY),
            |(bk, b), (k, &v)| if v < b { (k, v) } else { (bk, b) },
        );
    if k == 0 || k == JOIN_SAMPLES || low > 0.5 * samples[0].min(samples[JOIN_SAMPLES]) {
        return true;
    }
    // a dip: its bottom
    let h = 1.0 / JOIN_SAMPLES as f64;
    let (_, bottom) = super::golden_min(
        |f| det(data, f),
        |v| *v,
        ((k as f64 - 1.0) * h, (k as f64 + 1.0) * h),
        80,
    );
    bottom >= super::SINGULAR_RELATIVE_DETERMINANT
}

/// The constant-orientation workspace's volume: the piece that holds a
/// position, and all of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Volume {
    /// The volume of the piece holding the position [m³].
    pub connected_m3: f64,
    /// The volume of every piece [m³].
    pub all_m3: f64,
    /// How many pieces there are.
    pub pieces: usize,
}

/// Lines per side that tell the workspace's pieces apart.
pub const PIECES_GRID: usize = 96;

/// The volume of the constant-orientation workspace at `pose`'s orientation:
/// the piece holding its position, and all pieces, to about `relative`.
pub fn connected_volume(model: &Model, data: &mut Data, pose: &Pose, relative: f64) -> Volume {
    let all = volume(model, data, &pose.rotation, relative);
    let p = pieces(model, data, &pose.rotation, &pose.position_m, PIECES_GRID);
    if p.count <= 1 {
        return Volume {
            connected_m3: all,
            all_m3: all,
            pieces: p.count,
        };
    }
    let connected = integrate_lines(model, data, &pose.rotation, relative, Some(&p));
    Volume {
        connected_m3: connected,
        all_m3: all,
        pieces: p.count,
    }
}

/// The volume [m³] of the constant-orientation workspace at `rotation`
/// (every piece), to about `relative` of itself, on every core.
pub fn volume(
    model: &Model,
    data: &mut Data,
    rotation: &nalgebra::UnitQuaternion<f64>,
    relative: f64,
) -> f64 {
    integrate_lines(model, data, rotation, relative, None)
}

/// The quadrature of the lines' feasible lengths (only home's piece's
/// intervals with `pieces`), on every core.
fn integrate_lines(
    model: &Model,
    data: &mut Data,
    rotation: &nalgebra::UnitQuaternion<f64>,
    relative: f64,
    pieces: Option<&Pieces>,
) -> f64 {
    let b = bounds(model, rotation);
    if (b.max - b.min).iter().any(|w| *w <= 0.0) {
        return 0.0;
    }
    let sign = home_sign(model, data);
    let axis = line_axis(model);
    let make = || {
        let mut data = model.make_data();
        let mut points = Vec::with_capacity(64);
        let mut intervals = Vec::with_capacity(16);
        move |u: f64, v: f64| {
            line_intervals(
                model,
                &mut data,
                rotation,
                &Line::along(axis, u, v),
                (b.min[axis], b.max[axis]),
                sign,
                &mut points,
                &mut intervals,
            );
            intervals
                .iter()
                .filter(|iv| pieces.is_none_or(|p| p.is_home(u, v, **iv)))
                .map(|(s, e)| e - s)
                .sum()
        }
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    integrate_parallel(&make, &b.across(axis), relative, threads)
}
