//! The discrete-time linear-quadratic regulator: the feedback `u = −K x`
//! that minimises `Σ xᵀQx + uᵀRu` along `x⁺ = A x + B u`, from the
//! stabilising solution `P` of the discrete algebraic Riccati equation
//! `P = AᵀPA − AᵀPB (R + BᵀPB)⁻¹ BᵀPA + Q`.
//!
//! `P` is found by structure-preserving doubling (Chu, Fan & Lin 2005):
//! each pass folds twice as many steps of the Riccati recursion as the
//! last, so a closed loop whose slowest pole is `ρ` settles in about
//! `log₂(1 / (1 − ρ))` passes — 15 to 17 for the vestibular model's
//! 30 s adaptation sampled at 100 Hz, where the plain recursion would take
//! tens of thousands of steps. The answer is put back into the equation
//! before it is returned. Used offline (allocates), to design the optimal
//! washout's filters.

use nalgebra::DMatrix;

/// Why no regulator came out.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RiccatiError {
    /// A matrix the doubling inverts was singular (`R`, or `I + G·H`).
    #[error("a singular matrix in the Riccati doubling ({0})")]
    Singular(&'static str),
    /// The doubling did not settle, or settled on a matrix that does not
    /// solve the equation (the system is not stabilisable, or a mode on
    /// the unit circle is not seen by the cost).
    #[error("the Riccati equation did not converge (relative residual {residual:.1e} after {passes} passes)")]
    NotConverged {
        /// Passes made.
        passes: usize,
        /// `‖P − (AᵀPA − … + Q)‖ / ‖P‖` at the end.
        residual: f64,
    },
}

/// A regulator: its gain and the cost-to-go.
#[derive(Debug, Clone, PartialEq)]
pub struct Lqr {
    /// `K` of `u = −K x` (inputs × states).
    pub gain: DMatrix<f64>,
    /// `P`: `xᵀPx` is the cost from `x` on (states × states, symmetric).
    pub cost_to_go: DMatrix<f64>,
    /// The doubling passes it took.
    pub passes: usize,
}

/// How many doubling passes to allow: each doubles the steps covered, so
/// 64 covers far more than any well-posed problem needs.
const MAX_PASSES: usize = 64;

/// The regulator of `x⁺ = A x + B u` for the cost `Σ xᵀQx + uᵀRu`
/// (`Q` symmetric positive semidefinite, `R` symmetric positive definite).
pub fn lqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<Lqr, RiccatiError> {
    let n = a.nrows();
    let r_inv = r
        .clone()
        .cholesky()
        .ok_or(RiccatiError::Singular("R"))?
        .inverse();
    let mut ak = a.clone();
    let mut gk = b * &r_inv * b.transpose();
    let mut hk = q.clone();
    let identity = DMatrix::<f64>::identity(n, n);
    let mut passes = 0;
    while passes < MAX_PASSES {
        passes += 1;
        let w = (&identity + &gk * &hk)
            .lu()
            .try_inverse()
            .ok_or(RiccatiError::Singular("I + G·H"))?;
        let next_h = &hk + ak.transpose() * &hk * &w * &ak;
        let next_g = &gk + &ak * &w * &gk * ak.transpose();
        ak = &ak * &w * &ak;
        let change = (&next_h - &hk).norm();
        hk = (&next_h + next_h.transpose()) * 0.5;
        gk = (&next_g + next_g.transpose()) * 0.5;
        if change <= 1e-13 * hk.norm() {
            break;
        }
    }
    let p = hk;
    let btpb = r + b.transpose() * &p * b;
    let gain = btpb
        .clone()
        .lu()
        .solve(&(b.transpose() * &p * a))
        .ok_or(RiccatiError::Singular("R + BᵀPB"))?;
    let residual = (&p - (a.transpose() * &p * a - a.transpose() * &p * b * &gain + q)).norm()
        / p.norm().max(f64::MIN_POSITIVE);
    if !residual.is_finite() || residual > 1e-8 {
        return Err(RiccatiError::NotConverged { passes, residual });
    }
    Ok(Lqr {
        gain,
        cost_to_go: p,
        passes,
    })
}

/// The spectral radius of `m` (the largest modulus of its eigenvalues).
pub fn spectral_radius(m: &DMatrix<f64>) -> f64 {
    m.complex_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max)
}
