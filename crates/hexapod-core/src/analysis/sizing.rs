//! Actuator sizing over a box of accelerations. At a fixed state (pose and
//! twist) the actuator forces are affine in the platform's acceleration:
//! `F(ẍ) = c + A·(ẍ − ẍ₀)`, `c = F(ẍ₀)`, `A = ∂F/∂ẍ = J⁻ᵀ M` (friction
//! depends on the joint rates, fixed by the twist). Over the box
//! `|ẍ_j − ẍ₀_j| ≤ r_j` each force's largest magnitude is therefore exactly
//! `|c_i| + Σ_j |A_ij| r_j`, at the corner `ẍ₀ + sign(c_i)·sign(A_ij)·r_j`.

use crate::data::Data;
use crate::dynamics::{self, DynamicsError, FrictionMode};
use crate::model::Model;
use crate::pose::{Pose, TaskVector};

/// The worst case of one actuator over the box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// The largest force magnitude [N].
    pub force_n: f64,
    /// The acceleration `[a; α]` in {B} that gives it [m/s², rad/s²].
    pub corner: TaskVector,
}

/// The exact worst-case force of each actuator over accelerations
/// `center ± half_widths` at the state (`pose`, `twist`), with the joints'
/// friction and no external wrench.
pub fn peak_forces(
    model: &Model,
    data: &mut Data,
    pose: &Pose,
    twist: &TaskVector,
    center: &TaskVector,
    half_widths: &TaskVector,
) -> Result<[Peak; 6], DynamicsError> {
    let none = TaskVector::zeros();
    let force = |data: &mut Data, a: &TaskVector| {
        dynamics::inverse(model, data, pose, twist, a, &none, FrictionMode::Included).copied()
    };
    let c = force(data, center)?;
    // the columns of A, by unit steps (exact: F is affine in ẍ)
    let mut a = nalgebra::Matrix6::zeros();
    for j in 0..6 {
        let mut e = *center;
        e[j] += 1.0;
        a.set_column(j, &(force(data, &e)? - c));
    }
    Ok(std::array::from_fn(|i| {
        let s = if c[i] >= 0.0 { 1.0 } else { -1.0 };
        let corner =
            TaskVector::from_fn(|j, _| center[j] + s * a[(i, j)].signum() * half_widths[j]);
        let force_n = c[i].abs()
            + (0..6)
                .map(|j| a[(i, j)].abs() * half_widths[j])
                .sum::<f64>();
        Peak { force_n, corner }
    }))
}
