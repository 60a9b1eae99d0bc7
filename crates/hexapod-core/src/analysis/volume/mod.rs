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

mod bounds;
mod line;
mod pieces;
mod quadrature;

pub use bounds::{bounds, feasible_bounds, Bounds};
pub use line::{line_axis, line_intervals, Line};
pub use pieces::{pieces, Pieces};
pub use quadrature::{integrate, integrate_parallel};

use std::sync::atomic::{AtomicBool, Ordering};

use super::home_sign;
use crate::data::Data;
use crate::model::Model;
use crate::pose::Pose;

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
    connected_volume_until(model, data, pose, relative, &AtomicBool::new(false))
        .expect("a quadrature never stopped finishes")
}

/// [`connected_volume`], given up once `stop` is set (a Ctrl-C): `None`
/// then, since a volume cut short is no volume. The lines left return at
/// once, so the quadrature ends within a line's time.
pub fn connected_volume_until(
    model: &Model,
    data: &mut Data,
    pose: &Pose,
    relative: f64,
    stop: &AtomicBool,
) -> Option<Volume> {
    let all = integrate_lines(model, data, &pose.rotation, relative, None, stop);
    let p = pieces(model, data, &pose.rotation, &pose.position_m, PIECES_GRID);
    let connected = if p.count <= 1 {
        all
    } else {
        integrate_lines(model, data, &pose.rotation, relative, Some(&p), stop)
    };
    if stop.load(Ordering::Relaxed) {
        return None;
    }
    Some(Volume {
        connected_m3: connected,
        all_m3: all,
        pieces: p.count,
    })
}

/// The volume [m³] of the constant-orientation workspace at `rotation`
/// (every piece), to about `relative` of itself, on every core.
pub fn volume(
    model: &Model,
    data: &mut Data,
    rotation: &nalgebra::UnitQuaternion<f64>,
    relative: f64,
) -> f64 {
    integrate_lines(
        model,
        data,
        rotation,
        relative,
        None,
        &AtomicBool::new(false),
    )
}

/// The quadrature of the lines' feasible lengths (only home's piece's
/// intervals with `pieces`), on every core.
fn integrate_lines(
    model: &Model,
    data: &mut Data,
    rotation: &nalgebra::UnitQuaternion<f64>,
    relative: f64,
    pieces: Option<&Pieces>,
    stop: &AtomicBool,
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
            if stop.load(Ordering::Relaxed) {
                return 0.0;
            }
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
