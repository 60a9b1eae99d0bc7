//! Forward kinematics: actuated coordinates → pose, by Newton-Raphson on the
//! pose, warm-started from a guess (the last solution, as Wu & Gu recommend in
//! their §2.1; the home pose for a cold start).
//!
//! Each iteration solves `J·δ = −(q(x) − q*)` for the displacement
//! `δ = [δp; δθ]` in {B} and moves the pose by `p + δp`, `exp(δθ)·R`, the
//! displacement the Jacobian is the derivative for; so convergence is quadratic
//! near the solution. Where a full step leaves the poses some leg can reach (a
//! PUS link stretched beyond its length, or past the serial singularity), the
//! step is halved until it does not.

use crate::data::Data;
use crate::model::Model;
use crate::pose::{Pose, TaskVector};

use super::{first_out_of_range, inverse_position, IkError};

/// How many times a Newton step may be halved to stay where every leg reaches.
const MAX_HALVINGS: usize = 12;

/// Settings of the Newton iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FkOptions {
    /// Stop when every actuated coordinate is within this of its target [m].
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
    /// The pose whose inverse kinematics gives the asked coordinates.
    pub pose: Pose,
    /// Newton steps taken (0 when the guess already fits).
    pub iterations: usize,
    /// Largest remaining error of an actuated coordinate [m].
    pub residual_m: f64,
}

/// Why forward kinematics gave no pose.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum FkError {
    /// An asked coordinate is outside its joint's range, so no admissible pose has it.
    #[error("leg {} joint at {q_m} m is outside its range [{min_m}, {max_m}] m", leg + 1)]
    OutOfRange {
        /// The leg, 0-based.
        leg: usize,
        /// The asked coordinate [m].
        q_m: f64,
        /// Range minimum [m].
        min_m: f64,
        /// Range maximum [m].
        max_m: f64,
    },
    /// The iteration cap was reached, or the iterate stopped being finite.
    #[error("forward kinematics did not converge in {iterations} iterations (residual {residual_m:.3e} m)")]
    NotConverged {
        /// Newton steps taken.
        iterations: usize,
        /// Largest coordinate error at the last iterate [m].
        residual_m: f64,
    },
    /// The Jacobian at an iterate could not be inverted.
    #[error("forward kinematics met a singular Jacobian after {iterations} iterations")]
    Singular {
        /// Newton steps taken before the singular one.
        iterations: usize,
    },
    /// The guess, or every shortened step from an iterate, is a pose some leg
    /// cannot reach.
    #[error("forward kinematics left the reachable poses after {iterations} iterations: {error}")]
    Unreachable {
        /// Newton steps taken.
        iterations: usize,
        /// The leg that could not follow.
        error: IkError,
    },
}

/// Solve for the pose whose actuated coordinates are `q_m` [m], starting
/// from `guess`.
///
/// On success `data` holds the position kinematics of the solution and
/// `data.fk_iterations` the steps taken. Allocates nothing.
pub fn forward(
    model: &Model,
    data: &mut Data,
    q_m: &TaskVector,
    guess: &Pose,
    options: &FkOptions,
) -> Result<FkSolution, FkError> {
    debug_assert!(data.belongs_to(model));
    // no admissible pose has a coordinate outside its range
    if let Some((leg, q)) = first_out_of_range(model, q_m) {
        let range = model.legs()[leg].range;
        return Err(FkError::OutOfRange {
            leg,
            q_m: q,
            min_m: range.min_m,
            max_m: range.max_m,
        });
    }

    let mut pose = *guess;
    let mut iterations = 0;
    let mut residual: TaskVector = match inverse_position(model, data, &pose) {
        Ok(q) => q - q_m,
        Err(error) => return Err(FkError::Unreachable { iterations, error }),
    };
    loop {
        let residual_m = residual.amax();
        data.fk_iterations = iterations;
        if residual_m <= options.tolerance_m {
            // data holds the kinematics of `pose`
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

        // Newton step J·δ = −residual, halved while it leaves the reachable poses
        let Some(mut step) = data.jacobian.lu().solve(&(-residual)) else {
            return Err(FkError::Singular { iterations });
        };
        iterations += 1;
        let mut halvings = 0;
        loop {
            let trial = pose.perturbed(&step);
            match inverse_position(model, data, &trial) {
                Ok(q) => {
                    residual = q - q_m;
                    pose = trial;
                    break;
                }
                Err(error) if halvings == MAX_HALVINGS => {
                    return Err(FkError::Unreachable { iterations, error })
                }
                Err(_) => {
                    step *= 0.5;
                    halvings += 1;
                }
            }
        }
    }
}
