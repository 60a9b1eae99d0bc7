//! The passive joints' cones and the links' interference, checked on the
//! legs' vectors that inverse kinematics leaves in `Data`.
//!
//! A base joint's cone holds the leg's unit vector `uᵢ` (from the base
//! joint towards the platform) within the half-angle `θ` of its axis `nᵢ`
//! (the direction at home, fixed to the base): `nᵢ·uᵢ ≥ cos θ`. A platform
//! joint's cone is the same with the axis turning with the platform,
//! `(R·mᵢ)·uᵢ ≥ cos θ`. Two legs that share no joint interfere when the
//! segments between their joint centres come closer than twice the links'
//! radius.

use nalgebra::Vector3;

use super::Limit;
use crate::data::Data;
use crate::model::Model;

/// The first passive limit the pose in `data` breaks (after position
/// kinematics), or `None`. Allocates nothing.
pub fn passive_limit(model: &Model, data: &Data) -> Option<Limit> {
    let p = model.passive_limits()?;
    let (cb, cp) = (p.base_cos(), p.platform_cos());
    for (i, leg) in data.legs.iter().enumerate() {
        if p.base_cone_rad.is_some() && p.base_axes_b[i].dot(&leg.axis_b) < cb {
            return Some(Limit::BaseJointCone { leg: i });
        }
        if p.platform_cone_rad.is_some()
            && (data.rotation_bp * p.platform_axes_p[i]).dot(&leg.axis_b) < cp
        {
            return Some(Limit::PlatformJointCone { leg: i });
        }
    }
    match link_clearance(model, data) {
        Some((c, legs)) if c < 0.0 => Some(Limit::LinkInterference { legs }),
        _ => None,
    }
}

/// The smallest clearance [m] between two legs that share no joint — their
/// segments' distance less twice the links' radius — and which two, after
/// position kinematics; `None` when the model gives no radius.
pub fn link_clearance(model: &Model, data: &Data) -> Option<(f64, (usize, usize))> {
    let p = model.passive_limits()?;
    let r = p.link_radius_m?;
    let mut best = (f64::INFINITY, (0, 0));
    for &(i, j) in &p.pairs {
        let (a, b) = (&data.legs[i], &data.legs[j]);
        let d = segment_distance(
            &(a.joint_b_m - a.link_b_m),
            &a.joint_b_m,
            &(b.joint_b_m - b.link_b_m),
            &b.joint_b_m,
        ) - 2.0 * r;
        if d < best.0 {
            best = (d, (i, j));
        }
    }
    Some(best)
}

/// The shortest distance [m] between the segments `p0–p1` and `q0–q1`: the
/// closest points' parameters minimise a convex quadratic over the unit
/// square, clamped edge by edge.
pub fn segment_distance(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    q0: &Vector3<f64>,
    q1: &Vector3<f64>,
) -> f64 {
    let (d1, d2, r) = (p1 - p0, q1 - q0, p0 - q0);
    let (a, e, f) = (d1.dot(&d1), d2.dot(&d2), d2.dot(&r));
    let tiny = 1e-30;
    let (s, t) = if a <= tiny && e <= tiny {
        (0.0, 0.0)
    } else if a <= tiny {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e <= tiny {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            // parallel segments: any s will do, take 0
            let mut s = if denom > 1e-14 * a * e {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    ((p0 + d1 * s) - (q0 + d2 * t)).norm()
}
