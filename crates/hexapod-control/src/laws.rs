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

/// Crossover and stability margins of a sampled loop.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Margins {
    /// Gain crossover, `|L| = 1` (the highest) [rad/s].
    pub crossover_rad_s: f64,
    /// The same [Hz].
    pub crossover_hz: f64,
    /// `180° + ∠L` at the crossover [deg].
    pub phase_margin_deg: f64,
    /// Factor by which the gain may rise before instability, at the first
    /// phase crossover above the gain crossover [dB]; `None` if the phase
    /// stays above −180° up to the Nyquist frequency.
    pub gain_margin_db: Option<f64>,
    /// Factor by which the gain may fall (a conditionally stable loop, as
    /// any with more than two integrators), at the last phase crossover
    /// below the gain crossover [dB]; `None` if there is none.
    pub lower_gain_margin_db: Option<f64>,
}

/// The margins of the open loop `l(z)` of a system sampled with period
/// `period_s` [s], evaluated on `z = e^{jωT}` from 1e-4/T to the Nyquist
/// frequency π/T on a logarithmic grid; `integrators` is the number of poles
/// at `z = 1`, which fixes the phase branch at low frequency (−90° each).
/// `None` if `|L|` never crosses 1 there.
pub fn loop_margins(
    l: impl Fn(nalgebra::Complex<f64>) -> nalgebra::Complex<f64>,
    period_s: f64,
    integrators: u32,
) -> Option<Margins> {
    use std::f64::consts::PI;
    const POINTS: usize = 40_000;
    let (w0, w1) = (1e-4 / period_s, PI / period_s * (1.0 - 1e-9));
    let at = |k: usize| w0 * (w1 / w0).powf(k as f64 / (POINTS - 1) as f64);
    let mut mag = Vec::with_capacity(POINTS);
    let mut phase: Vec<f64> = Vec::with_capacity(POINTS);
    for k in 0..POINTS {
        let v = l(nalgebra::Complex::from_polar(1.0, at(k) * period_s));
        let raw = v.arg();
        let p = match phase.last() {
            // the branch nearest −90° per integrator at the lowest frequency
            None => {
                let target = -0.5 * PI * integrators as f64;
                raw + 2.0 * PI * ((target - raw) / (2.0 * PI)).round()
            }
            Some(&prev) => raw + 2.0 * PI * ((prev - raw) / (2.0 * PI)).round(),
        };
        mag.push(v.norm());
        phase.push(p);
    }
    let lerp = |k: usize, x0: f64, x1: f64, y: &[f64]| {
        let f = if x1 != x0 {
            (1.0 - x0) / (x1 - x0)
        } else {
            0.0
        };
        (
            at(k) + f * (at(k + 1) - at(k)),
            y[k] + f * (y[k + 1] - y[k]),
        )
    };
    let c = (0..POINTS - 1)
        .rev()
        .find(|&k| (mag[k] - 1.0) * (mag[k + 1] - 1.0) <= 0.0 && mag[k] != mag[k + 1])?;
    let (wc, pc) = lerp(c, mag[c], mag[c + 1], &phase);
    // phase crossovers: ∠L = −180° − 360°·n
    let mut upper: Option<f64> = None;
    let mut lower: Option<f64> = None;
    for k in 0..POINTS - 1 {
        let turn = |p: f64| ((p + PI) / (2.0 * PI)).floor();
        if turn(phase[k]) == turn(phase[k + 1]) {
            continue;
        }
        let db = 20.0 * mag[k].log10();
        if at(k) > wc {
            upper = Some(upper.map_or(-db, |u: f64| u.min(-db)));
        } else {
            lower = Some(db);
        }
    }
    Some(Margins {
        crossover_rad_s: wc,
        crossover_hz: wc / (2.0 * PI),
        phase_margin_deg: (PI + pc).to_degrees()
            - 360.0 * ((PI + pc).to_degrees() / 360.0 + 0.5).floor(),
        gain_margin_db: upper,
        lower_gain_margin_db: lower,
    })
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

    /// A sampled integrator `kT/(z − 1)`: crossover where `2 sin(ωT/2) = kT`,
    /// phase `−90° − ωT/2`, no phase crossover below Nyquist.
    #[test]
    fn margins_of_a_sampled_integrator() {
        let (k, t) = (100.0, 1e-3);
        let m = loop_margins(|z| nalgebra::Complex::new(k * t, 0.0) / (z - 1.0), t, 1).unwrap();
        let wc = 2.0 / t * (k * t / 2.0_f64).asin();
        assert!((m.crossover_rad_s - wc).abs() < 1e-3 * wc, "{m:?}");
        let pm = 90.0 - (wc * t / 2.0).to_degrees();
        assert!((m.phase_margin_deg - pm).abs() < 0.01, "{m:?}");
        assert!(m.gain_margin_db.is_none() && m.lower_gain_margin_db.is_none());
    }

    /// `K/(z(z − 1))`: phase `−90° − 3ωT/2` reaches −180° at `ωT = π/3`,
    /// where `|z − 1| = 1`, so the gain margin is `1/K`.
    #[test]
    fn margins_of_an_integrator_with_a_delay() {
        let (gain, t) = (0.1, 1e-3);
        let m = loop_margins(
            |z| nalgebra::Complex::new(gain, 0.0) / (z * (z - 1.0)),
            t,
            1,
        )
        .unwrap();
        let theta_c = 2.0 * (gain / 2.0_f64).asin();
        assert!((m.crossover_rad_s * t - theta_c).abs() < 1e-4, "{m:?}");
        assert!((m.phase_margin_deg - (90.0 - 1.5 * theta_c.to_degrees())).abs() < 0.01);
        let gm = m.gain_margin_db.unwrap();
        assert!((gm - 20.0).abs() < 0.01, "{gm}");
    }
}
