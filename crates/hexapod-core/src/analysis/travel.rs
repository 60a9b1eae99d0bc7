//! Travel: from a pose, along one axis of {B} (the others held) or about
//! one through the {P} origin, how far the platform goes until the first
//! limit, to 1e-9 of the step — what a datasheet's per-axis travel means,
//! and, from any pose, the travel left.

use nalgebra::{UnitQuaternion, Vector3};

use super::{home_sign, limit_at, Limit};
use crate::data::Data;
use crate::model::Model;
use crate::pose::Pose;

/// One of the six axes: translation along x, y, z of {B}, or rotation about
/// them through the {P} origin.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// Along x [m].
    X,
    /// Along y [m].
    Y,
    /// Along z [m].
    Z,
    /// About x [rad].
    Roll,
    /// About y [rad].
    Pitch,
    /// About z [rad].
    Yaw,
}

impl Axis {
    /// All six, in order.
    pub const ALL: [Axis; 6] = [
        Axis::X,
        Axis::Y,
        Axis::Z,
        Axis::Roll,
        Axis::Pitch,
        Axis::Yaw,
    ];

    /// The JSON key: `x_m`, `y_m`, `z_m`, `roll_rad`, `pitch_rad`, `yaw_rad`.
    pub fn key(&self) -> &'static str {
        match self {
            Axis::X => "x_m",
            Axis::Y => "y_m",
            Axis::Z => "z_m",
            Axis::Roll => "roll_rad",
            Axis::Pitch => "pitch_rad",
            Axis::Yaw => "yaw_rad",
        }
    }

    fn index(&self) -> usize {
        Axis::ALL
            .iter()
            .position(|a| a == self)
            .expect("one of six")
    }

    /// `from` moved by `s` [m or rad] along this axis.
    pub fn moved(&self, from: &Pose, s: f64) -> Pose {
        let k = self.index();
        if k < 3 {
            let mut d = Vector3::zeros();
            d[k] = s;
            Pose {
                position_m: from.position_m + d,
                rotation: from.rotation,
            }
        } else {
            let mut w = Vector3::zeros();
            w[k - 3] = s;
            Pose {
                position_m: from.position_m,
                rotation: UnitQuaternion::from_scaled_axis(w) * from.rotation,
            }
        }
    }

    /// The step the search takes [m or rad]: 1 mm, 0.1°.
    fn step(&self) -> f64 {
        if self.index() < 3 {
            1e-3
        } else {
            0.1_f64.to_radians()
        }
    }

    /// How far the search looks [m or rad]: 10 m, or half a turn.
    fn reach(&self) -> f64 {
        if self.index() < 3 {
            10.0
        } else {
            std::f64::consts::PI
        }
    }
}

/// Where travel ends on one side: how far [m or rad] and what stops it
/// (`None`: nothing within the search's reach).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct End {
    /// Signed distance from the start [m or rad].
    pub at: f64,
    /// The limit there.
    pub limit: Option<Limit>,
}

/// Travel along `axis` from `from`: the ends below and above. A start that
/// is itself infeasible has no travel: both ends at 0 with its limit.
pub fn travel(model: &Model, data: &mut Data, from: &Pose, axis: Axis) -> [End; 2] {
    let sign = home_sign(model, data);
    if let Some(l) = limit_at(model, data, from, sign) {
        let end = End {
            at: 0.0,
            limit: Some(l),
        };
        return [end, end];
    }
    [-1.0, 1.0].map(|dir| one_side(model, data, from, axis, dir, sign))
}

fn one_side(model: &Model, data: &mut Data, from: &Pose, axis: Axis, dir: f64, sign: f64) -> End {
    let (h, reach) = (axis.step(), axis.reach());
    let mut good = 0.0;
    let mut k = 1;
    loop {
        let s = (k as f64 * h).min(reach);
        if limit_at(model, data, &axis.moved(from, dir * s), sign).is_some() {
            // bisect between the last feasible and the first infeasible
            let (mut lo, mut hi) = (good, s);
            while hi - lo > 1e-12 * h.max(1.0) {
                let mid = 0.5 * (lo + hi);
                if limit_at(model, data, &axis.moved(from, dir * mid), sign).is_some() {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            let limit = limit_at(model, data, &axis.moved(from, dir * hi), sign);
            return End {
                at: dir * lo,
                limit,
            };
        }
        good = s;
        if s >= reach {
            return End {
                at: dir * reach,
                limit: None,
            };
        }
        k += 1;
    }
}
