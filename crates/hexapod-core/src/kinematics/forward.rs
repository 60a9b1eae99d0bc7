//! Forward kinematics: actuator coordinates → pose, by Newton-Raphson on the
//! pose, warm-started from a guess (the last solution, as Wu & Gu recommend in
//! their §2.1; the home pose for a cold start).
//!
//! Each iteration solves `J·δ = −(q(x) − q*)` for the displacement
//! `δ = [δp; δθ]` in {B} and moves the pose by `p + δp`, `exp(δθ)·R`, the
//! displacement the Jacobian is the derivative for; so convergence is quadratic
//! near the solution.

use crate::data::Data;
use crate::model::{Model, LEGS};
use crate::pose::{Pose, TaskVector};

use super::inverse_position;

/// Settings of the Newton iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FkOptions {
    /// Stop when every actuator coordinate is within this of its target [m].
    pub tolerance_m: f64,
    /// Give up after this many Newton steps.
    pub max_iterations: usize,
}

impl Default for FkOptions {
    fn default() -> Self {
        Self {
            tolerance_m: 1e-12,
            max_iterations: 30,
        }
    }
}

/// A converged forward kinematics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FkSolution {
    /// The pose whose inverse kinematics gives the asked lengths.
    pub pose: Pose,
    /// Newton steps taken (0 when the guess already fits).
    pub iterations: usize,
    /// Largest remaining length error [m].
    pub residual_m: f64,
}

/// Why forward kinematics gave no pose.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum FkError {
    /// An asked length is outside its leg's stroke, so no admissible pose has it.
    #[error("leg {} length {length_m} m is outside its stroke [{min_m}, {max_m}] m", leg + 1)]
    OutOfStroke {
        /// The leg, 0-based.
        leg: usize,
        /// The asked length [m].
        length_m: f64,
        /// Stroke minimum [m].
        min_m: f64,
        /// Stroke maximum [m].
        max_m: f64,
    },
    /// The iteration cap was reached, or the iterate stopped being finite.
    #[error("forward kinematics did not converge in {iterations} iterations (residual {residual_m:.3e} m)")]
    NotConverged {
        /// Newton steps taken.
        iterations: usize,
        /// Largest length error at the last iterate [m].
        residual_m: f64,
    },
    /// The Jacobian at an iterate could not be inverted.
    #[error("forward kinematics met a singular Jacobian after {iterations} iterations")]
    Singular {
        /// Newton steps taken before the singular one.
        iterations: usize,
    },
}

/// Solve for the pose whose actuator coordinates are `lengths_m` [m], starting
/// from `guess`.
///
/// On success `data` holds the position kinematics of the solution and
/// `data.fk_iterations` the steps taken. Allocates nothing.
pub fn forward(
    model: &Model,
    data: &mut Data,
    lengths_m: &TaskVector,
    guess: &Pose,
    options: &FkOptions,
) -> Result<FkSolution, FkError> {
    debug_assert!(data.belongs_to(model));
    // no admissible pose has a length outside the stroke
    for (i, leg) in model.legs().iter().enumerate().take(LEGS) {
        let q = lengths_m[i];
        if !(q.is_finite() && leg.stroke.contains(q)) {
            return Err(FkError::OutOfStroke {
                leg: i,
                length_m: q,
                min_m: leg.stroke.min_m,
                max_m: leg.stroke.max_m,
            });
        }
    }

    let mut pose = *guess;
    let mut iterations = 0;
    loop {
        // residual of the current iterate
        let residual: TaskVector = inverse_position(model, data, &pose) - lengths_m;
        let residual_m = residual.amax();
        data.fk_iterations = iterations;
        if residual_m <= options.tolerance_m {
            return Ok(FkSolution {
                pose,
                iterations,
                residual_m,
            });
        }
        if iterations == options.max_iterations || !residual_m.is_finite() {
            return Err(FkError::NotConverged {
                iterations,
                residual_m,
            });
        }

        // Newton step J·δ = −residual
        let Some(step) = data.jacobian.lu().solve(&(-residual)) else {
            return Err(FkError::Singular { iterations });
        };
        pose = pose.perturbed(&step);
        iterations += 1;
    }
}
