//! What the model-predictive cueing expects the vehicle to do over its
//! horizon, from what the vehicle has done so far: the present specific
//! force plus its trend (its rate of change, filtered, extrapolated over a
//! short horizon and saturating), decaying to rest — unless the force has
//! been steady for a while, in which case it is expected to stay.
//!
//! Why these three parts: a force that has been held (a sustained
//! acceleration, a braking) is best predicted held, and tilt coordination
//! needs that to start at once; a force that keeps changing (a sine, a
//! lane change) is best predicted by its trend over a fraction of a
//! second; and a prediction that decays to rest is the safe guess for
//! everything else, since every manoeuvre ends. A change faster than a
//! vehicle's jerk (a step in a test signal, a bump) is a jump to a new
//! level, not a trend: it restarts the trend from zero instead of being
//! extrapolated, and leaves the force as steady as it was.

use nalgebra::Vector3;

/// The prediction's tuning, as `[cueing.mpc]` gives it beside the MPC's own
/// keys (each defaults to [`PredictionParams::default`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PredictionParams {
    /// Time constant of the predicted departure from rest decaying [s]
    /// (infinite: held).
    #[serde(rename = "prediction_decay_s")]
    pub decay_s: f64,
    /// How far ahead the trend is extrapolated: the predicted change is
    /// `trend·T·(1 − e^(−t/T))`, at most `trend·T` [s] (0: no trend).
    pub trend_horizon_s: f64,
    /// Time constant of the low-pass filter on the force's rate of change [s].
    pub trend_filter_s: f64,
    /// A change over one step faster than this is a jump to a new level,
    /// which restarts the trend from zero [m/s³].
    pub jump_jerk_m_s3: f64,
    /// Below this filtered rate of change (every axis) the force is steady [m/s³].
    pub steady_jerk_m_s3: f64,
    /// After the force has been steady this long, it is predicted held [s]
    /// (infinite: never).
    pub steady_hold_s: f64,
    /// Memory of the oscillation fit (its exponential forgetting) [s]
    /// (0: no oscillation fit, the trend alone).
    pub oscillation_memory_s: f64,
    /// Largest share of the force's third differences the fitted
    /// oscillation may leave unexplained for it to be used on an axis
    /// instead of the trend [-].
    pub oscillation_fit: f64,
}

impl Default for PredictionParams {
    /// The MPC's tuning, found with the rest of it by `cargo run --release
    /// -p hexapod-sim --example tune_mpc` (`docs/motion-cueing.md`),
    /// rounded to the digits that guide gives.
    fn default() -> Self {
        Self {
            decay_s: 1.44,
            trend_horizon_s: 0.264,
            trend_filter_s: 0.05,
            jump_jerk_m_s3: 10.0,
            steady_jerk_m_s3: 0.214,
            steady_hold_s: 0.036,
            oscillation_memory_s: 0.364,
            oscillation_fit: 0.01,
        }
    }
}

/// The fit of one axis's force increments `d` to an undamped oscillation,
/// `d[k+1] − 2d[k] + d[k−1] = −κ·d[k]` (`κ = 2(1 − cos ωh)`): a sine of
/// any frequency satisfies it exactly, a held force trivially (its
/// increments are 0). Fitted on the second difference of the increments,
/// not on `d[k+1] + d[k−1]`, which is `2d[k]` to within `(ωh)²` whatever
/// the signal and would make any smooth signal look like a fit.
/// Exponentially weighted sums of the products, so the fit follows a
/// frequency that changes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct OscillationFit {
    /// The two last increments [m/s²]: `d[k]`, `d[k−1]`.
    d: [f64; 2],
    /// How many increments have been seen since the last restart (0–2).
    seen: u8,
    /// Σ x², Σ x·z, Σ z² with x = d[k], z = d[k+1] − 2d[k] + d[k−1].
    xx: f64,
    xz: f64,
    zz: f64,
}

impl OscillationFit {
    fn restart(&mut self) {
        *self = Self::default();
    }

    /// Take increment `d` [m/s²] with forgetting factor `keep`.
    fn observe(&mut self, d: f64, keep: f64) {
        if self.seen >= 2 {
            let (x, z) = (self.d[0], d - 2.0 * self.d[0] + self.d[1]);
            self.xx = keep * self.xx + x * x;
            self.xz = keep * self.xz + x * z;
            self.zz = keep * self.zz + z * z;
        } else {
            self.seen += 1;
        }
        self.d = [d, self.d[0]];
    }

    /// `cos ωh`, when the fit explains all but `fit` of the increments'
    /// second differences, gives a real frequency, and the increments' weighted
    /// mean square is above `least` (m/s² per step, squared; an axis that
    /// has stopped changing is not oscillating, however well it fitted).
    fn cosine(&self, fit: f64, least: f64, keep: f64) -> Option<f64> {
        if self.seen < 2 || self.xx * (1.0 - keep) <= least || self.zz <= 0.0 {
            return None;
        }
        let c = 1.0 + self.xz / (2.0 * self.xx);
        let unexplained = (self.zz - self.xz * self.xz / self.xx) / self.zz;
        (unexplained <= fit && c.abs() < 1.0).then_some(c)
    }

    /// The change of the force from now to `t` seconds ahead along the
    /// fitted oscillation, steps of `h` seconds [m/s²].
    fn change(&self, c: f64, t_s: f64, h_s: f64) -> f64 {
        // d[k+n] = A cos nθ + B sin nθ through d[k] and d[k−1], summed
        // over n = 1…N in closed form (N need not be whole)
        let theta = c.acos();
        let (a, before) = (self.d[0], self.d[1]);
        let b_sin = a * c - before; // B·sin θ
        let n = t_s / h_s;
        if theta < 1e-4 {
            // the limit as θ → 0: a ramp with its curvature
            return a * n + b_sin * n * (n + 1.0) / 2.0;
        }
        let half = (theta / 2.0).sin();
        let cos_sum = ((n + 0.5) * theta).sin() / (2.0 * half) - 0.5;
        let sin_sum = ((theta / 2.0).cos() - ((n + 0.5) * theta).cos()) / (2.0 * half);
        a * cos_sum + b_sin / theta.sin() * sin_sum
    }
}

/// The prediction's state: the last force, its trend, how long it has been
/// steady.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    params: PredictionParams,
    h_s: f64,
    last_m_s2: Option<Vector3<f64>>,
    trend_m_s3: Vector3<f64>,
    steady_s: f64,
    oscillation: [OscillationFit; 3],
    /// Each axis's fitted `cos ωh` where the fit is in use, judged once
    /// per observation (the horizon's queries read it).
    cosine: [Option<f64>; 3],
}

impl Prediction {
    /// A prediction fed every `h_s` seconds, nothing seen yet.
    pub fn new(params: PredictionParams, h_s: f64) -> Self {
        Self {
            params,
            h_s,
            last_m_s2: None,
            trend_m_s3: Vector3::zeros(),
            steady_s: 0.0,
            oscillation: [OscillationFit::default(); 3],
            cosine: [None; 3],
        }
    }

    /// Take the vehicle's specific force of this step [m/s²].
    pub fn observe(&mut self, force_m_s2: &Vector3<f64>) {
        let p = &self.params;
        let h = self.h_s;
        if let Some(last) = self.last_m_s2 {
            let rate = (force_m_s2 - last) / h;
            if rate.amax() > p.jump_jerk_m_s3 {
                self.trend_m_s3 = Vector3::zeros();
                // a jump is no part of an oscillation: the fit starts again
                self.oscillation
                    .iter_mut()
                    .for_each(OscillationFit::restart);
            } else {
                self.trend_m_s3 += (rate - self.trend_m_s3) * (h / (h + p.trend_filter_s));
                if p.oscillation_memory_s > 0.0 {
                    let keep = (-h / p.oscillation_memory_s).exp();
                    for (k, fit) in self.oscillation.iter_mut().enumerate() {
                        fit.observe(rate[k] * h, keep);
                    }
                }
            }
        }
        self.last_m_s2 = Some(*force_m_s2);
        if self.trend_m_s3.amax() > p.steady_jerk_m_s3 {
            self.steady_s = 0.0;
        } else {
            self.steady_s += h;
        }
        if p.oscillation_memory_s > 0.0 {
            let keep = (-h / p.oscillation_memory_s).exp();
            let least = (p.steady_jerk_m_s3 * h).powi(2);
            self.cosine =
                std::array::from_fn(|k| self.oscillation[k].cosine(p.oscillation_fit, least, keep));
        }
    }

    /// The filtered rate of change of the force [m/s³].
    pub fn trend_m_s3(&self) -> &Vector3<f64> {
        &self.trend_m_s3
    }

    /// Whether the force is now predicted held: steady for long enough and
    /// oscillating on no axis (a sine is steady at its peaks).
    pub fn held(&self) -> bool {
        (self.steady_s >= self.params.steady_hold_s && self.oscillating() == [false; 3])
            || !self.params.decay_s.is_finite()
    }

    /// On each axis, the fitted oscillation's `cos ωh` when it is in use.
    fn cosine(&self, k: usize) -> Option<f64> {
        self.cosine[k]
    }

    /// Whether the oscillation fit is in use on each axis.
    pub fn oscillating(&self) -> [bool; 3] {
        self.cosine.map(|c| c.is_some())
    }

    /// The factor on the present departure from rest `t` seconds ahead
    /// (also on the angular velocity's): 1 while held, else `e^(−t/τ)`.
    pub fn fade(&self, t_s: f64) -> f64 {
        if self.held() {
            1.0
        } else {
            (-t_s / self.params.decay_s).exp()
        }
    }

    /// The predicted change from the present force `t` seconds ahead,
    /// before the fade: along the fitted oscillation on an axis where the
    /// fit holds, else by the trend [m/s²].
    pub fn trend_change_m_s2(&self, t_s: f64) -> Vector3<f64> {
        let tt = self.params.trend_horizon_s;
        let trend = if tt > 0.0 {
            self.trend_m_s3 * (tt * (1.0 - (-t_s / tt).exp()))
        } else {
            Vector3::zeros()
        };
        Vector3::from_fn(|k, _| match self.cosine(k) {
            Some(c) => self.oscillation[k].change(c, t_s, self.h_s),
            None => trend[k],
        })
    }

    /// The vehicle's specific force `t` seconds ahead, given the present
    /// one and rest (1 g up), its departure from rest scaled by
    /// `scale` [m/s²].
    pub fn force_m_s2(
        &self,
        t_s: f64,
        now_m_s2: &Vector3<f64>,
        rest_m_s2: &Vector3<f64>,
        scale: f64,
    ) -> Vector3<f64> {
        // an axis that oscillates is predicted along its oscillation, which
        // is a whole model of its future: it does not fade
        let change = self.trend_change_m_s2(t_s);
        let fade = self.fade(t_s);
        Vector3::from_fn(|k, _| {
            let f = if self.cosine(k).is_some() { 1.0 } else { fade };
            rest_m_s2[k] + (now_m_s2[k] - rest_m_s2[k] + change[k]) * (f * scale)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const H: f64 = 0.01;
    const REST: Vector3<f64> = Vector3::new(0.0, 0.0, 9.81);

    /// Round numbers, so that the expected values can be written down.
    const PARAMS: PredictionParams = PredictionParams {
        decay_s: 2.5,
        trend_horizon_s: 0.2,
        trend_filter_s: 0.05,
        jump_jerk_m_s3: 10.0,
        steady_jerk_m_s3: 0.3,
        steady_hold_s: 0.1,
        oscillation_memory_s: 0.0,
        oscillation_fit: 0.01,
    };

    fn fed(f: impl Fn(f64) -> Vector3<f64>, until_s: f64) -> Prediction {
        let mut p = Prediction::new(PARAMS, H);
        for k in 0..=(until_s / H).round() as usize {
            p.observe(&f(k as f64 * H));
        }
        p
    }

    #[test]
    fn a_steady_force_is_predicted_held_and_a_jump_keeps_it_steady() {
        let step = |t: f64| REST + Vector3::new(if t >= 1.0 { 1.0 } else { 0.0 }, 0.0, 0.0);
        // just after the jump: no trend (a jump is not extrapolated), and
        // the new level held, as the rest before it was
        let p = fed(step, 1.01);
        assert_eq!(*p.trend_m_s3(), Vector3::zeros());
        assert!(p.held());
        assert!((p.force_m_s2(2.0, &step(1.01), &REST, 1.0) - step(1.01)).norm() < 1e-12);
        // a slow change (0.5 m/s³, under the jump) is no longer steady:
        // the prediction decays, from the level plus the trend
        let slope = |t: f64| REST + Vector3::new(0.5 * t, 0.0, 0.0);
        let p = fed(slope, 1.0);
        assert!(!p.held());
        let f = p.force_m_s2(2.5, &slope(1.0), &REST, 1.0);
        let change = 0.5 * 0.2 * (1.0 - (-2.5f64 / 0.2).exp());
        assert!((f.x - (0.5 + change) * (-1.0f64).exp()).abs() < 1e-6, "{f}");
        // steady again 0.1 s after the change stops
        let stop = |t: f64| REST + Vector3::new(0.5 * t.min(1.0), 0.0, 0.0);
        assert!(!fed(stop, 1.05).held());
        assert!(fed(stop, 1.5).held());
    }

    #[test]
    fn a_ramp_is_extrapolated_by_its_trend() {
        // 1 m/s³, below the jump and above the steady limit
        let ramp = |t: f64| REST + Vector3::new(t, 0.0, 0.0);
        let p = fed(ramp, 2.0);
        assert!((p.trend_m_s3().x - 1.0).abs() < 1e-9, "{}", p.trend_m_s3());
        assert!(!p.held());
        // the change saturates at trend·T = 0.2 m/s²
        let tt = PARAMS.trend_horizon_s;
        assert!((p.trend_change_m_s2(tt).x - tt * (1.0 - (-1.0f64).exp())).abs() < 1e-9);
        assert!((p.trend_change_m_s2(100.0).x - tt).abs() < 1e-9);
    }

    #[test]
    fn a_sine_is_extrapolated_along_itself() {
        let params = PredictionParams {
            oscillation_memory_s: 1.0,
            ..PARAMS
        };
        // (up to 1.5 Hz: faster, a 1 m/s² sine changes faster than the jump)
        for hz in [0.1, 0.5, 1.0, 1.5] {
            let w = 2.0 * std::f64::consts::PI * hz;
            let sine = |t: f64| REST + Vector3::new(0.0, (w * t).sin(), 0.0);
            let mut p = Prediction::new(params, H);
            // a zero crossing, where the trend is steepest
            let now = 5.0;
            for k in 0..=(now / H).round() as usize {
                p.observe(&sine(k as f64 * H));
            }
            assert_eq!(p.oscillating(), [false, true, false], "{hz} Hz");
            // the discrete sum against the sine itself, up to a second ahead
            for t in [0.05, 0.2, 0.5, 1.0] {
                let predicted = sine(now).y + p.trend_change_m_s2(t).y;
                let truth = sine(now + t).y;
                assert!(
                    (predicted - truth).abs() < 0.02,
                    "{hz} Hz, {t} s ahead: {predicted} against {truth}"
                );
            }
        }
        // two frequencies at once are not one oscillation: the trend is used
        let two = |t: f64| REST + Vector3::new((2.0 * t).sin() + (7.0 * t).sin(), 0.0, 0.0);
        let mut p = Prediction::new(params, H);
        for k in 0..=300 {
            p.observe(&two(k as f64 * H));
        }
        assert_eq!(p.oscillating(), [false; 3]);
        // nor is a step, which restarts the fit
        let step = |t: f64| REST + Vector3::new(if t >= 1.0 { 1.0 } else { 0.0 }, 0.0, 0.0);
        let mut p = Prediction::new(params, H);
        for k in 0..=150 {
            p.observe(&step(k as f64 * H));
        }
        assert_eq!(p.oscillating(), [false; 3]);
    }

    #[test]
    fn without_trend_or_hold_it_is_a_plain_decay() {
        let params = PredictionParams {
            trend_horizon_s: 0.0,
            steady_hold_s: f64::INFINITY,
            ..PARAMS
        };
        let mut p = Prediction::new(params, H);
        let now = REST + Vector3::new(0.5, -0.2, 0.1);
        for _ in 0..500 {
            p.observe(&now);
        }
        let f = p.force_m_s2(1.0, &now, &REST, 0.8);
        let expect = REST + (now - REST) * (0.8 * (-1.0 / 2.5f64).exp());
        assert!((f - expect).norm() < 1e-12);
    }
}
