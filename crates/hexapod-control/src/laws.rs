//! Pieces shared by controllers.

use hexapod_core::model::JointFriction;

/// `ln cosh x`, without overflow for large `|x|`.
#[inline]
fn ln_cosh(x: f64) -> f64 {
    let a = x.abs();
    a + (-2.0 * a).exp().ln_1p() - std::f64::consts::LN_2
}

/// The friction force [N] averaged over a hold of `period_s` [s] while the
/// actuator rate moves linearly from `rate_m_s` [m/s] with `accel_m_s2`
/// [m/s²], for Coulomb friction regularized as `fc·tanh(q̇/ε)` with
/// `ε = smoothing_m_s` plus viscous friction.
///
/// A force held over a control period acts through the whole period; where a
/// leg reverses inside it, the friction at the start of the period is the wrong
/// one for most of it. The average is exact for a linear rate:
/// `(1/T)∫tanh((v₀ + a s)/ε) ds = ε/(aT)·[ln cosh((v₀ + aT)/ε) − ln cosh(v₀/ε)]`.
pub fn hold_average_friction_n(
    friction: &JointFriction,
    smoothing_m_s: f64,
    rate_m_s: f64,
    accel_m_s2: f64,
    period_s: f64,
) -> f64 {
    let eps = smoothing_m_s;
    let dv = accel_m_s2 * period_s;
    let mid = rate_m_s + 0.5 * dv;
    let coulomb = if eps <= 0.0 {
        // no regularization: the share of the period spent on each side of zero
        let end = rate_m_s + dv;
        if rate_m_s.signum() == end.signum() || dv == 0.0 {
            hexapod_core::model::leg::sign(mid)
        } else {
            let t0 = -rate_m_s / dv; // fraction of the period before the reversal
            hexapod_core::model::leg::sign(end) * (1.0 - 2.0 * t0)
        }
    } else if dv.abs() < 1e-6 * eps {
        (mid / eps).tanh()
    } else {
        eps / dv * (ln_cosh((rate_m_s + dv) / eps) - ln_cosh(rate_m_s / eps))
    };
    friction.coulomb_n * coulomb + friction.viscous_n_s_m * mid
}

/// Saturation `sat(x) = x` for `|x| ≤ 1`, `sgn(x)` beyond: the boundary-layer
/// replacement of `sgn` in sliding-mode laws.
#[inline]
pub fn sat(x: f64) -> f64 {
    x.clamp(-1.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form against a fine midpoint rule (error ~1e-10 N here).
    #[test]
    fn hold_average_matches_quadrature() {
        let fr = JointFriction {
            coulomb_n: 40.0,
            viscous_n_s_m: 150.0,
        };
        for &(v0, a) in &[
            (0.002, -5.0),
            (-0.001, 3.0),
            (0.3, 1.0),
            (1e-5, 1e-3),
            (0.0, 0.0),
        ] {
            let (t, eps, n) = (1e-3, 1e-3, 100_000);
            let quad: f64 = (0..n)
                .map(|k| {
                    let v = v0 + a * t * (k as f64 + 0.5) / n as f64;
                    40.0 * (v / eps).tanh() + 150.0 * v
                })
                .sum::<f64>()
                / n as f64;
            let closed = hold_average_friction_n(&fr, eps, v0, a, t);
            assert!((closed - quad).abs() < 1e-6, "{v0} {a}: {closed} vs {quad}");
        }
    }

    /// Without regularization a reversal at the middle of the hold averages to
    /// pure viscous friction.
    #[test]
    fn hold_average_of_a_sign_reversal() {
        let fr = JointFriction {
            coulomb_n: 40.0,
            viscous_n_s_m: 0.0,
        };
        assert!(hold_average_friction_n(&fr, 0.0, 0.001, -2.0, 1e-3).abs() < 1e-12);
        assert!((hold_average_friction_n(&fr, 0.0, 0.001, -4.0, 1e-3) + 20.0).abs() < 1e-9);
    }
}
