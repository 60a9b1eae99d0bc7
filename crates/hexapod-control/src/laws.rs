//! Pieces shared by controllers.

use hexapod_core::math::sign;
use hexapod_core::model::JointFriction;

/// `ln cosh x`, without overflow for large `|x|`.
#[inline]
fn ln_cosh(x: f64) -> f64 {
    let a = x.abs();
    a + (-2.0 * a).exp().ln_1p() - std::f64::consts::LN_2
}

/// The friction force [N] of `friction` (`JointFriction`: Coulomb
/// regularized as `σ(q̇) = tanh(q̇/ε)`, Stribeck, viscous) averaged over a
/// hold of `period_s` [s] while the rate moves linearly from `rate_m_s` [m/s]
/// with `accel_m_s2` [m/s²].
///
/// A force held over a control period acts through the whole period; where a
/// joint reverses inside it, the friction at the start of the period is the
/// wrong one for most of it. The average of `σ` is exact for a linear rate:
/// `(1/T)∫tanh((v₀ + a s)/ε) ds = ε/(aT)·[ln cosh((v₀ + aT)/ε) − ln cosh(v₀/ε)]`.
/// The Stribeck shape `exp(−(q̇/vs)²)` changes little over a hold (`vs` is
/// millimetres per second where `ε` is tenths of them) and is taken at the
/// middle of it, times the exact average of `σ`.
pub fn hold_average_friction_n(
    friction: &JointFriction,
    rate_m_s: f64,
    accel_m_s2: f64,
    period_s: f64,
) -> f64 {
    let eps = friction.smoothing_m_s;
    let dv = accel_m_s2 * period_s;
    let mid = rate_m_s + 0.5 * dv;
    let coulomb = if eps <= 0.0 {
        // no regularization: the share of the period spent on each side of zero
        let end = rate_m_s + dv;
        if rate_m_s.signum() == end.signum() || dv == 0.0 {
            sign(mid)
        } else {
            let t0 = -rate_m_s / dv; // fraction of the period before the reversal
            sign(end) * (1.0 - 2.0 * t0)
        }
    } else if dv.abs() < 1e-6 * eps {
        (mid / eps).tanh()
    } else {
        eps / dv * (ln_cosh((rate_m_s + dv) / eps) - ln_cosh(rate_m_s / eps))
    };
    let stribeck = (friction.static_n - friction.coulomb_n) * friction.stribeck_shape(mid);
    (friction.coulomb_n + stribeck) * coulomb + friction.viscous_n_s_m * mid
}

/// Saturation `sat(x) = x` for `|x| ≤ 1`, `sgn(x)` beyond: the boundary-layer
/// replacement of `sgn` in sliding-mode laws.
#[inline]
pub fn sat(x: f64) -> f64 {
    x.clamp(-1.0, 1.0)
}

/// The largest loop gain `g·T` [-] for which a sampled boundary layer stays
/// stable: inside the layer a sliding law is the proportional loop
/// `ṡ = a, τ ȧ = u − a, u_k = −g·s_k`, the command held over the period `T`
/// (`period_s`) and reaching the plant through a first-order drive lag `τ`
/// (`lag_s`; 0 for none). Exactly discretized, with `ρ = e^{−T/τ}`,
///
/// ```text
/// s_{k+1} = (1 − g b) s_k + τ(1 − ρ) a_k,   a_{k+1} = −g(1 − ρ) s_k + ρ a_k,   b = T − τ(1 − ρ)
/// ```
///
/// whose characteristic polynomial `z² − (1 + ρ − g b) z + ρ + g c`,
/// `c = τ(1 − ρ)² − ρ b`, has both roots inside the unit circle (Jury) while
/// `ρ + g c < 1`, `ρ + g c > −1` and `2(1 + ρ) − g(b − c) > 0`. Without lag this
/// is `g·T < 2`; a lag of twice the period moves it to about 2.18, with the
/// roots leaving the circle as a complex pair (an oscillation of about six
/// periods) instead of at −1.
pub fn sampled_layer_limit(period_s: f64, lag_s: f64) -> f64 {
    let t = period_s;
    if lag_s <= 0.0 {
        return 2.0;
    }
    let rho = (-t / lag_s).exp();
    let b = t - lag_s * (1.0 - rho);
    let c = lag_s * (1.0 - rho).powi(2) - rho * b;
    let mut g_max = f64::INFINITY;
    if c > 0.0 {
        g_max = g_max.min((1.0 - rho) / c);
    }
    if c < 0.0 {
        g_max = g_max.min((1.0 + rho) / -c);
    }
    if b - c > 0.0 {
        g_max = g_max.min(2.0 * (1.0 + rho) / (b - c));
    }
    g_max * t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn friction(coulomb_n: f64, viscous_n_s_m: f64, smoothing_m_s: f64) -> JointFriction {
        JointFriction {
            coulomb_n,
            static_n: coulomb_n,
            stribeck_velocity_m_s: 0.01,
            viscous_n_s_m,
            smoothing_m_s,
        }
    }

    /// The closed form against a fine midpoint rule (error ~1e-10 N here).
    #[test]
    fn hold_average_matches_quadrature() {
        let fr = friction(40.0, 150.0, 1e-3);
        for &(v0, a) in &[
            (0.002, -5.0),
            (-0.001, 3.0),
            (0.3, 1.0),
            (1e-5, 1e-3),
            (0.0, 0.0),
        ] {
            let (t, eps, n) = (1e-3, fr.smoothing_m_s, 100_000);
            let quad: f64 = (0..n)
                .map(|k| {
                    let v = v0 + a * t * (k as f64 + 0.5) / n as f64;
                    40.0 * (v / eps).tanh() + 150.0 * v
                })
                .sum::<f64>()
                / n as f64;
            let closed = hold_average_friction_n(&fr, v0, a, t);
            assert!((closed - quad).abs() < 1e-6, "{v0} {a}: {closed} vs {quad}");
        }
    }

    /// The sampled layer's limit against the loop itself, integrated in
    /// continuous time (RK4, 50 steps per period, the command held): just
    /// below it a disturbance of `s` decays, just above it grows; without lag
    /// the limit is `g·T = 2`.
    #[test]
    fn sampled_layer_limit_separates_decay_from_growth() {
        assert_eq!(sampled_layer_limit(1e-3, 0.0), 2.0);
        for lag in [5e-4, 2e-3, 5e-3] {
            let t = 1e-3;
            let limit = sampled_layer_limit(t, lag);
            let grow = |gt: f64| {
                let g = gt / t;
                let (mut s, mut a) = (1.0_f64, 0.0_f64);
                let h = t / 50.0;
                let f = |a: f64, u: f64| (a, (u - a) / lag);
                for _ in 0..4000 {
                    let u = -g * s;
                    for _ in 0..50 {
                        let k1 = f(a, u);
                        let k2 = f(a + 0.5 * h * k1.1, u);
                        let k3 = f(a + 0.5 * h * k2.1, u);
                        let k4 = f(a + h * k3.1, u);
                        s += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
                        a += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
                    }
                }
                s.abs() + a.abs() * t
            };
            assert!(grow(0.98 * limit) < 1e-3, "{lag}: {limit}");
            assert!(grow(1.02 * limit) > 1e3, "{lag}: {limit}");
        }
        assert!((sampled_layer_limit(1e-3, 2e-3) - 2.18).abs() < 0.01);
    }

    /// Without regularization a reversal at the middle of the hold averages to
    /// pure viscous friction.
    #[test]
    fn hold_average_of_a_sign_reversal() {
        let fr = friction(40.0, 0.0, 0.0);
        assert!(hold_average_friction_n(&fr, 0.001, -2.0, 1e-3).abs() < 1e-12);
        assert!((hold_average_friction_n(&fr, 0.001, -4.0, 1e-3) + 20.0).abs() < 1e-9);
    }

    /// With a Stribeck rise the average stays within the shape's change over
    /// the hold of a fine midpoint rule of the whole law: the HexaSlide's
    /// friction (60/90 N, 5 mm/s, ε = 0.1 mm/s) through a reversal.
    #[test]
    fn hold_average_with_stribeck_matches_quadrature() {
        let fr = JointFriction {
            coulomb_n: 60.0,
            static_n: 90.0,
            stribeck_velocity_m_s: 5e-3,
            viscous_n_s_m: 200.0,
            smoothing_m_s: 1e-4,
        };
        for &(v0, a) in &[(5e-5, -0.1), (-2e-4, 0.3), (3e-3, 0.05), (0.0, 0.0)] {
            let (t, n) = (1e-3, 100_000);
            let quad: f64 = (0..n)
                .map(|k| fr.force_n(v0 + a * t * (k as f64 + 0.5) / n as f64))
                .sum::<f64>()
                / n as f64;
            let closed = hold_average_friction_n(&fr, v0, a, t);
            // the shape moves by at most |a|·T·2|v|/vs² ≈ 1e-3 here: 30 N × 1e-3
            assert!((closed - quad).abs() < 0.05, "{v0} {a}: {closed} vs {quad}");
        }
    }
}
