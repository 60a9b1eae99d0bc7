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

/// The prediction's tuning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PredictionParams {
    /// Time constant of the predicted departure from rest decaying [s]
    /// (infinite: held).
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
}

impl Default for PredictionParams {
    /// The MPC's tuning, found with the rest of it by `cargo run --release
    /// -p hexapod-sim --example tune_mpc` (`docs/motion-cueing.md`).
    fn default() -> Self {
        Self {
            decay_s: 1.1808035714285712,
            trend_horizon_s: 0.42584499999999986,
            trend_filter_s: 0.05,
            jump_jerk_m_s3: 10.0,
            steady_jerk_m_s3: 0.3,
            steady_hold_s: 0.025510204081632657,
        }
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
            } else {
                self.trend_m_s3 += (rate - self.trend_m_s3) * (h / (h + p.trend_filter_s));
            }
        }
        self.last_m_s2 = Some(*force_m_s2);
        if self.trend_m_s3.amax() > p.steady_jerk_m_s3 {
            self.steady_s = 0.0;
        } else {
            self.steady_s += h;
        }
    }

    /// The filtered rate of change of the force [m/s³].
    pub fn trend_m_s3(&self) -> &Vector3<f64> {
        &self.trend_m_s3
    }

    /// Whether the force is now predicted held.
    pub fn held(&self) -> bool {
        self.steady_s >= self.params.steady_hold_s || !self.params.decay_s.is_finite()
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

    /// The predicted change from the present force by its trend `t`
    /// seconds ahead, before the fade [m/s²].
    pub fn trend_change_m_s2(&self, t_s: f64) -> Vector3<f64> {
        let tt = self.params.trend_horizon_s;
        if tt > 0.0 {
            self.trend_m_s3 * (tt * (1.0 - (-t_s / tt).exp()))
        } else {
            Vector3::zeros()
        }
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
        rest_m_s2 + (now_m_s2 - rest_m_s2 + self.trend_change_m_s2(t_s)) * (self.fade(t_s) * scale)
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
