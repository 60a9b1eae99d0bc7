//! Design analysis: what poses a machine can take and what its actuators
//! must give, computed from the exact kinematics and dynamics.
//!
//! A pose is feasible when every leg reaches it (a PUS link outside its
//! serial-singularity margin), every actuated joint is inside its range, and
//! the Jacobian's determinant has the sign it has at home (no parallel
//! singularity crossed: the platform cannot get to the other side of one
//! without losing control). Where the model gives them, the passive joints'
//! cones and the links' interference follow ([`passive`]). `limit_at` says
//! which limit a pose breaks first.
//!
//! - [`travel`]: from a pose, along an axis of {B} or about one through the
//!   {P} origin, how far until the first limit, and which.
//! - [`singularity`]: the distance along a direction to the nearest parallel
//!   singularity, and (UPS) the determinant along a line as a polynomial.
//! - [`sizing`]: the exact worst-case actuator forces over a box of
//!   accelerations at a state.

pub mod passive;
pub mod region;
pub mod singularity;
pub mod sizing;
pub mod slice;
pub mod travel;
pub mod volume;

use std::fmt;

use crate::data::Data;
use crate::kinematics::{inverse_position, out_of_range};
use crate::leg::LegError;
use crate::model::Model;
use crate::pose::Pose;

/// The limit a pose breaks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// Leg `leg` (0-based) at the lower end of its range.
    JointMin {
        /// The leg, 0-based.
        leg: usize,
        /// Whether its joint is a slider on a rail (PUS) rather than a leg that changes length.
        slider: bool,
    },
    /// Leg `leg` at the upper end of its range.
    JointMax {
        /// The leg, 0-based.
        leg: usize,
        /// As for [`Limit::JointMin`].
        slider: bool,
    },
    /// Leg `leg` cannot reach the platform joint (PUS: further than its link).
    Unreachable {
        /// The leg, 0-based.
        leg: usize,
    },
    /// Leg `leg`'s link within the model's margin of its serial singularity.
    SerialSingularity {
        /// The leg, 0-based.
        leg: usize,
    },
    /// The Jacobian's determinant changes sign: a parallel singularity.
    ParallelSingularity,
    /// Leg `leg`'s base joint (PUS: the joint on the slider) at the edge of its cone.
    BaseJointCone {
        /// The leg, 0-based.
        leg: usize,
    },
    /// Leg `leg`'s platform joint at the edge of its cone.
    PlatformJointCone {
        /// The leg, 0-based.
        leg: usize,
    },
    /// Two legs (0-based) closer than twice the links' radius.
    LinkInterference {
        /// The two legs, the lower first.
        legs: (usize, usize),
    },
}

impl fmt::Display for Limit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Limit::JointMin { leg, slider: false } => {
                write!(f, "leg {} at its minimum length", leg + 1)
            }
            Limit::JointMax { leg, slider: false } => {
                write!(f, "leg {} at its maximum length", leg + 1)
            }
            Limit::JointMin { leg, slider: true } => {
                write!(f, "slider {} at the start of its rail", leg + 1)
            }
            Limit::JointMax { leg, slider: true } => {
                write!(f, "slider {} at the end of its rail", leg + 1)
            }
            Limit::Unreachable { leg } => {
                write!(f, "leg {} cannot reach the platform joint", leg + 1)
            }
            Limit::SerialSingularity { leg } => {
                write!(f, "link {} at its serial singularity margin", leg + 1)
            }
            Limit::ParallelSingularity => write!(f, "parallel singularity"),
            Limit::BaseJointCone { leg } => {
                write!(f, "leg {}'s base joint at the edge of its cone", leg + 1)
            }
            Limit::PlatformJointCone { leg } => {
                write!(
                    f,
                    "leg {}'s platform joint at the edge of its cone",
                    leg + 1
                )
            }
            Limit::LinkInterference { legs: (a, b) } => {
                write!(f, "legs {} and {} touching", a + 1, b + 1)
            }
        }
    }
}

/// The determinant of the Jacobian in `data` (after position kinematics).
pub fn jacobian_determinant(data: &Data) -> f64 {
    data.jacobian.determinant()
}

/// The Jacobian's determinant relative to its largest possible value for
/// rows of its length (Hadamard's bound), the rotation columns scaled by
/// the model's characteristic length: in [−1, 1], 0 at a parallel
/// singularity, ±1 where the rows are orthogonal.
pub fn relative_determinant(model: &Model, data: &Data) -> f64 {
    let l = model.characteristic_length_m();
    let mut j = data.jacobian;
    for c in 3..6 {
        for r in 0..6 {
            j[(r, c)] /= l;
        }
    }
    let rows: f64 = (0..6).map(|r| j.row(r).norm()).product();
    if rows > 0.0 {
        j.determinant() / rows
    } else {
        0.0
    }
}

/// Below this relative determinant ([`relative_determinant`]) a pose is
/// at a parallel singularity: where the determinant only touches zero
/// (a double root, as on a plane the Hexaglide's platform shares with two
/// of its rails) its sign alone does not say so.
pub const SINGULAR_RELATIVE_DETERMINANT: f64 = 1e-9;

/// The sign of the Jacobian's determinant at home (+1 or −1).
pub fn home_sign(model: &Model, data: &mut Data) -> f64 {
    match inverse_position(model, data, model.home()) {
        Ok(_) => jacobian_determinant(data).signum(),
        Err(_) => 1.0,
    }
}

/// The first limit `pose` breaks, or `None` when it is feasible; `sign` is
/// [`home_sign`]. Allocates nothing.
pub fn limit_at(model: &Model, data: &mut Data, pose: &Pose, sign: f64) -> Option<Limit> {
    if let Err(e) = inverse_position(model, data, pose) {
        return Some(match e.error {
            LegError::SerialSingularity { .. } => Limit::SerialSingularity { leg: e.leg },
            _ => Limit::Unreachable { leg: e.leg },
        });
    }
    if let Some((leg, q)) = out_of_range(model, data) {
        let slider = !model.legs()[leg].kind.lower_joint().is_fixed();
        let r = model.legs()[leg].range;
        return Some(if (q - r.min_m).abs() <= (q - r.max_m).abs() {
            Limit::JointMin { leg, slider }
        } else {
            Limit::JointMax { leg, slider }
        });
    }
    if parallel_singular(model, data, sign) {
        return Some(Limit::ParallelSingularity);
    }
    passive::passive_limit(model, data)
}

/// Whether the pose in `data` (after position kinematics) is at or past a
/// parallel singularity: the Jacobian's determinant not of home's `sign`,
/// or vanishingly small ([`SINGULAR_RELATIVE_DETERMINANT`]). The one test
/// every check of a pose uses.
pub fn parallel_singular(model: &Model, data: &Data, sign: f64) -> bool {
    let det = relative_determinant(model, data);
    det * sign <= 0.0 || det.abs() < SINGULAR_RELATIVE_DETERMINANT
}

/// The smallest value of `f` on `[a, b]` by golden-section search
/// (`iterations` steps, each shrinking the bracket by 0.618), with where;
/// `key` orders the values. For a function with one minimum in the bracket.
pub(crate) fn golden_min<T: Copy>(
    mut f: impl FnMut(f64) -> T,
    key: impl Fn(&T) -> f64,
    (mut a, mut b): (f64, f64),
    iterations: usize,
) -> (f64, T) {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..iterations {
        if key(&fc) < key(&fd) {
            (b, d, fd) = (d, c, fc);
            c = b - g * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    if key(&fc) < key(&fd) {
        (c, fc)
    } else {
        (d, fd)
    }
}
