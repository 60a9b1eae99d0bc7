//! A single-input single-output linear filter of order `N`, discretized
//! exactly for an input held over each step (zero-order hold):
//! `x⁺ = e^{Ah} x + (∫₀ʰ e^{Aτ} dτ) B u`, `y = C x + D u`, with `(A, B, C,
//! D)` the controllable canonical form of the transfer function. Exact at
//! the sample instants for any input that is constant between them — a
//! step is reproduced to rounding, not to O(h) as by Euler's rule.

use nalgebra::{DMatrix, DVector, SMatrix, SVector};

/// A transfer function's coefficients, highest power first:
/// `(b₀ sᵐ + … + b_m) / (a₀ sᴺ + … + a_N)`, `m ≤ N`.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferFunction {
    /// Numerator, highest power first.
    pub numerator: Vec<f64>,
    /// Denominator, highest power first (`a₀ ≠ 0`).
    pub denominator: Vec<f64>,
}

impl TransferFunction {
    /// `H(jω)` at `omega_rad_s`, as (real, imaginary).
    pub fn at(&self, omega_rad_s: f64) -> (f64, f64) {
        let eval = |c: &[f64]| {
            // Horner in complex arithmetic, s = jω
            let (mut re, mut im) = (0.0, 0.0);
            for &k in c {
                let (r, i) = (re * 0.0 - im * omega_rad_s, re * omega_rad_s + im * 0.0);
                re = r + k;
                im = i;
            }
            (re, im)
        };
        let (nr, ni) = eval(&self.numerator);
        let (dr, di) = eval(&self.denominator);
        let d2 = dr * dr + di * di;
        ((nr * dr + ni * di) / d2, (ni * dr - nr * di) / d2)
    }

    /// The gain `|H(jω)|` [-] and phase [rad] at `omega_rad_s`.
    pub fn gain_phase(&self, omega_rad_s: f64) -> (f64, f64) {
        let (re, im) = self.at(omega_rad_s);
        (re.hypot(im), im.atan2(re))
    }
}

/// The continuous controllable canonical form `(A, B, C, D)` of `tf`
/// (`x' = A x + B u`, `y = C·x + D u`, `x_k` the k-th derivative of the
/// first state), for filters assembled into larger systems (the optimal
/// washout's design). Panics if `tf` is not proper (the filters are
/// built from fixed models, not from user input).
pub fn companion(tf: &TransferFunction) -> (DMatrix<f64>, DVector<f64>, DVector<f64>, f64) {
    let n = tf.denominator.len() - 1;
    assert!(tf.numerator.len() <= n + 1, "a proper transfer function");
    let a0 = tf.denominator[0];
    let a: Vec<f64> = tf.denominator.iter().map(|x| x / a0).collect();
    let mut b = vec![0.0; n + 1 - tf.numerator.len()];
    b.extend(tf.numerator.iter().map(|x| x / a0));
    // y = d u + Σ c_k x_k with b(s) = d·a(s) + remainder
    let d = b[0];
    let mut am = DMatrix::zeros(n, n);
    for k in 0..n.saturating_sub(1) {
        am[(k, k + 1)] = 1.0;
    }
    for k in 0..n {
        am[(n - 1, k)] = -a[n - k];
    }
    let mut bm = DVector::zeros(n);
    bm[n - 1] = 1.0;
    let c = DVector::from_fn(n, |k, _| b[n - k] - d * a[n - k]);
    (am, bm, c, d)
}

/// The filter, discretized for a step of `h` seconds.
#[derive(Debug, Clone, PartialEq)]
pub struct Lti<const N: usize> {
    ad: SMatrix<f64, N, N>,
    bd: SVector<f64, N>,
    c: SVector<f64, N>,
    d: f64,
    x: SVector<f64, N>,
    /// The continuous companion matrix's last row `−a_N … −a_1`.
    last_row: SVector<f64, N>,
}

impl<const N: usize> Lti<N> {
    /// The filter of `tf` (denominator of degree `N`) for steps of `h_s`.
    /// Panics if the degrees do not fit (a programming error: the
    /// filters are built from fixed models, not from user input).
    pub fn new(tf: &TransferFunction, h_s: f64) -> Self {
        assert_eq!(tf.denominator.len(), N + 1, "denominator of degree N");
        let (a, b, c, d) = companion(tf);
        // [A B; 0 0] exponentiated: e^{Ah} and ∫₀ʰ e^{Aτ} dτ B in one matrix
        let mut am = DMatrix::zeros(N + 1, N + 1);
        am.view_mut((0, 0), (N, N)).copy_from(&a);
        am.view_mut((0, N), (N, 1)).copy_from(&b);
        let c = SVector::<f64, N>::from_fn(|k, _| c[k]);
        let e = (am * h_s).exp();
        let ad = SMatrix::<f64, N, N>::from_fn(|i, j| e[(i, j)]);
        let bd = SVector::<f64, N>::from_fn(|i, _| e[(i, N)]);
        let last_row = SVector::<f64, N>::from_fn(|k, _| a[(N - 1, k)]);
        Self {
            ad,
            bd,
            c,
            d,
            x: SVector::zeros(),
            last_row,
        }
    }

    /// The output and its first two time derivatives now, for input `u`
    /// now, of a filter of relative degree at least 2 (`c·B = 0`: the
    /// output is then differentiable twice through a held input): a
    /// position with its velocity and acceleration.
    pub fn output_rates(&self, u: f64) -> [f64; 3] {
        // A x for the companion form: shift up, the last row from `last_row`
        let ax = |x: &SVector<f64, N>| {
            SVector::<f64, N>::from_fn(|k, _| {
                if k + 1 < N {
                    x[k + 1]
                } else {
                    self.last_row.dot(x)
                }
            })
        };
        let x1 = ax(&self.x);
        let x2 = ax(&x1);
        // c·A·B with B = e_N: A e_N = e_{N−1} + a e_N
        let cab = if N >= 2 { self.c[N - 2] } else { 0.0 } + self.c[N - 1] * self.last_row[N - 1];
        [
            self.c.dot(&self.x) + self.d * u,
            self.c.dot(&x1) + self.c[N - 1] * u,
            self.c.dot(&x2) + cab * u,
        ]
    }

    /// The output for input `u` held over the next step, then the step.
    /// Allocates nothing.
    #[inline]
    pub fn step(&mut self, u: f64) -> f64 {
        let y = self.c.dot(&self.x) + self.d * u;
        self.x = self.ad * self.x + self.bd * u;
        y
    }

    /// The state now.
    pub fn state(&self) -> &SVector<f64, N> {
        &self.x
    }

    /// The state after one step of input `u` from state `x`, this filter
    /// left as it is (a prediction).
    #[inline]
    pub fn propagate(&self, x: &SVector<f64, N>, u: f64) -> SVector<f64, N> {
        self.ad * x + self.bd * u
    }

    /// The discrete state matrix, input vector and output row
    /// (`x⁺ = Ad·x + Bd·u`, `y = c·x + d·u`).
    pub fn matrices(&self) -> (&SMatrix<f64, N, N>, &SVector<f64, N>, &SVector<f64, N>, f64) {
        (&self.ad, &self.bd, &self.c, self.d)
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.x = SVector::zeros();
    }

    /// Start at the steady state of a constant input `u` (a pilot who has
    /// sat in a steady condition long enough to have adapted).
    pub fn settle(&mut self, u: f64) {
        // x = (I − Ad)⁻¹ Bd u, where I − Ad is invertible (stable poles)
        let m = DMatrix::from_fn(N, N, |i, j| f64::from(u8::from(i == j)) - self.ad[(i, j)]);
        let rhs = DMatrix::from_fn(N, 1, |i, _| self.bd[i] * u);
        self.x = match m.lu().solve(&rhs) {
            Some(x) => SVector::from_fn(|i, _| x[(i, 0)]),
            None => SVector::zeros(),
        };
    }
}
