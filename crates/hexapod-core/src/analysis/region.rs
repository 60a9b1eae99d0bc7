//! Regions about a pose that are feasible as a whole: the largest cube of
//! translations (orientation held), the largest cone of tilts (position
//! held), and the orientation workspace at a point in tilt-and-torsion
//! angles (Bonev & Ryu): `R = Rz(φ)·Ry(θ)·Rz(σ − φ)·R₀`, a tilt `θ` of the
//! platform's z axis towards the azimuth `φ` and a torsion `σ` about it,
//! applied about {B}'s axes through the {P} origin to the pose's own
//! orientation `R₀`.

use nalgebra::{UnitQuaternion, Vector3};

use super::volume::{line_axis, line_intervals, Line};
use super::{home_sign, limit_at, Limit};
use crate::data::Data;
use crate::model::Model;
use crate::pose::Pose;

/// The rotation of tilt `theta` towards azimuth `phi` and torsion `sigma`
/// [rad].
pub fn tilt_torsion(phi: f64, theta: f64, sigma: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), phi)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), theta)
        * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), sigma - phi)
}

/// Where the tilt towards one azimuth ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltEnd {
    /// The largest feasible tilt [rad] (every smaller one feasible too).
    pub tilt_rad: f64,
    /// What stops it (`None`: feasible up to a half turn).
    pub limit: Option<Limit>,
}

/// The largest tilt towards `phi` at torsion `sigma` from `pose`: steps of
/// 0.1° to the first infeasible tilt, then bisection to 1e-12 rad.
pub fn max_tilt(
    model: &Model,
    data: &mut Data,
    pose: &Pose,
    phi: f64,
    sigma: f64,
    sign: f64,
) -> TiltEnd {
    let at = |theta: f64| Pose {
        position_m: pose.position_m,
        rotation: tilt_torsion(phi, theta, sigma) * pose.rotation,
    };
    if let Some(l) = limit_at(model, data, &at(0.0), sign) {
        return TiltEnd {
            tilt_rad: f64::NAN,
            limit: Some(l),
        };
    }
    let h = 0.1_f64.to_radians();
    let mut good = 0.0;
    let mut k = 1;
    loop {
        let theta = (k as f64 * h).min(std::f64::consts::PI);
        if limit_at(model, data, &at(theta), sign).is_some() {
            let (mut lo, mut hi) = (good, theta);
            while hi - lo > 1e-12 {
                let mid = 0.5 * (lo + hi);
                if limit_at(model, data, &at(mid), sign).is_some() {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return TiltEnd {
                tilt_rad: lo,
                limit: limit_at(model, data, &at(hi), sign),
            };
        }
        good = theta;
        if theta >= std::f64::consts::PI {
            return TiltEnd {
                tilt_rad: theta,
                limit: None,
            };
        }
        k += 1;
    }
}

/// The orientation workspace at `pose`'s position: the largest tilt
/// [rad] towards each of `azimuths` azimuths (evenly from 0) at each torsion
/// of `torsions_rad`, as rows per torsion. A torsion infeasible even untilted
/// gives NaN.
pub fn orientation_workspace(
    model: &Model,
    data: &mut Data,
    pose: &Pose,
    torsions_rad: &[f64],
    azimuths: usize,
) -> Vec<Vec<TiltEnd>> {
    let sign = home_sign(model, data);
    torsions_rad
        .iter()
        .map(|&sigma| {
            (0..azimuths)
                .map(|k| {
                    let phi = std::f64::consts::TAU * k as f64 / azimuths as f64;
                    max_tilt(model, data, pose, phi, sigma, sign)
                })
                .collect()
        })
        .collect()
}

/// The largest cone of tilts (torsion 0) about `pose`'s orientation that is
/// feasible throughout: the smallest largest tilt over the azimuths, found on
/// 360 of them and refined about the smallest by golden-section search.
pub fn largest_tilt_cone(model: &Model, data: &mut Data, pose: &Pose) -> (f64, f64, Option<Limit>) {
    let sign = home_sign(model, data);
    let n = 360;
    let step = std::f64::consts::TAU / n as f64;
    let tilt = |data: &mut Data, phi: f64| max_tilt(model, data, pose, phi, 0.0, sign);
    let (mut best_phi, mut best) = (0.0, tilt(data, 0.0));
    for k in 1..n {
        let phi = k as f64 * step;
        let t = tilt(data, phi);
        if t.tilt_rad < best.tilt_rad {
            (best_phi, best) = (phi, t);
        }
    }
    // golden section on the bracket about the smallest sample
    let (phi, t) = super::golden_min(
        |phi| tilt(data, phi),
        |t| t.tilt_rad,
        (best_phi - step, best_phi + step),
        60,
    );
    if t.tilt_rad < best.tilt_rad {
        (best_phi, best) = (phi, t);
    }
    (
        best.tilt_rad,
        best_phi.rem_euclid(std::f64::consts::TAU),
        best.limit,
    )
}

/// The largest cube about a pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cube {
    /// Half its side [m] (infinite: none found within 20 m).
    pub half_side_m: f64,
    /// An infeasible position on the surface of a cube 1e-9 m larger [m].
    pub beyond_m: Option<Vector3<f64>>,
    /// The limit there.
    pub limit: Option<Limit>,
}

/// The largest cube of translations centred on `pose` (orientation held,
/// edges along {B}'s axes) feasible throughout, and where it stops. Each candidate cube is checked on `lines`² lines
/// through it (edges included) along the volume's line axis, each exactly
/// (the boundary points of `volume::line_intervals`); the half-side is
/// bisected to 1e-9 m.
pub fn largest_cube(model: &Model, data: &mut Data, pose: &Pose, lines: usize) -> Cube {
    let sign = home_sign(model, data);
    if let Some(l) = limit_at(model, data, pose, sign) {
        return Cube {
            half_side_m: 0.0,
            beyond_m: Some(pose.position_m),
            limit: Some(l),
        };
    }
    let axis = line_axis(model);
    let (i, j) = Line::across(axis);
    let c = pose.position_m;
    let (mut points, mut intervals) = (Vec::with_capacity(64), Vec::with_capacity(16));
    let lines = lines.max(2);
    // the first line of the cube not feasible throughout, and where on it
    let mut broken = |data: &mut Data, h: f64| -> Option<Vector3<f64>> {
        for a in 0..lines {
            for b in 0..lines {
                let u = c[i] - h + 2.0 * h * a as f64 / (lines - 1) as f64;
                let v = c[j] - h + 2.0 * h * b as f64 / (lines - 1) as f64;
                let line = Line::along(axis, u, v);
                let span = (c[axis] - h, c[axis] + h);
                line_intervals(
                    model,
                    data,
                    &pose.rotation,
                    &line,
                    span,
                    sign,
                    &mut points,
                    &mut intervals,
                );
                let whole =
                    intervals.len() == 1 && intervals[0].0 <= span.0 && intervals[0].1 >= span.1;
                if !whole {
                    // an infeasible point on the line: just past the end
                    // of the feasible part it starts in, or its start
                    let t = match intervals.first() {
                        Some(&(s, e)) if s <= span.0 => e + 1e-9,
                        _ => span.0,
                    };
                    return Some(line.at(t));
                }
            }
        }
        None
    };
    let (mut lo, mut hi) = (0.0, 1e-3);
    while broken(data, hi).is_none() {
        lo = hi;
        hi *= 2.0;
        if hi > 20.0 {
            return Cube {
                half_side_m: f64::INFINITY,
                beyond_m: None,
                limit: None,
            };
        }
    }
    while hi - lo > 1e-9 {
        let mid = 0.5 * (lo + hi);
        if broken(data, mid).is_some() {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    // the limit at the first infeasible point of the slightly larger cube
    let beyond = broken(data, hi);
    let limit = beyond.and_then(|p| {
        let at = Pose {
            position_m: p,
            rotation: pose.rotation,
        };
        limit_at(model, data, &at, sign)
    });
    Cube {
        half_side_m: lo,
        beyond_m: beyond,
        limit,
    }
}
