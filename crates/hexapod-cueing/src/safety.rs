//! The safety layer between a cueing law and the platform: every cue's
//! pose through the inverse kinematics, and a cue that would take an
//! actuator closer than the margin to an end of its stroke (or out of
//! reach) drawn toward home — pose, rates and accelerations scaled by the
//! largest factor in [0, 1] that keeps every actuator inside, found by
//! bisection, the rates those of the limited pose — so that no law,
//! however tuned, can command the legs past their limits. Home must itself
//! be inside by the margin.

use hexapod_core::kinematics::inverse_position;
use hexapod_core::{Data, Model, Pose};

use super::cue::Cue;

/// How far inside its stroke every actuator's reference is kept [m]: 10 mm
/// for the actuator itself, and 5 mm for the controller's tracking when a
/// limited cue turns abruptly.
pub const SAFETY_MARGIN_M: f64 = 0.015;

/// Bisection steps: the factor to 2⁻³⁰.
const STEPS: usize = 30;

/// Whether every actuator is `margin_m` inside its stroke at `cue` scaled
/// by `factor`.
fn fits(model: &Model, data: &mut Data, cue: &Cue, factor: f64, margin_m: f64) -> bool {
    let home = model.home();
    let pose = Pose::from_rpy(
        home.position_m + cue.position_m * factor,
        home.rpy_rad() + cue.rpy_rad * factor,
    );
    inverse_position(model, data, &pose).is_ok()
        && model
            .legs()
            .iter()
            .enumerate()
            .all(|(i, leg)| leg.range.margin_m(data.q_m[i]) >= margin_m)
}

/// The largest factor in [0, 1] by which `cue`'s pose keeps every
/// actuator `margin_m` inside its stroke (1 when the cue already does).
pub fn factor(model: &Model, data: &mut Data, cue: &Cue, margin_m: f64) -> f64 {
    if fits(model, data, cue, 1.0, margin_m) {
        return 1.0;
    }
    let (mut inside, mut outside) = (0.0, 1.0);
    for _ in 0..STEPS {
        let mid = 0.5 * (inside + outside);
        if fits(model, data, cue, mid, margin_m) {
            inside = mid;
        } else {
            outside = mid;
        }
    }
    inside
}

/// The safety layer of one run, stepped with the law: it remembers the
/// factor it drew the last cues by, so that a limited cue's rates are the
/// derivatives of its limited pose (`f·x` has rate `f·ẋ + ḟ·x`), which the
/// controller's interpolation then follows without overshoot.
#[derive(Debug, Clone)]
pub struct SafetyLayer {
    margin_m: f64,
    h_s: f64,
    /// The factor and its rate at the last step.
    last: (f64, f64),
}

impl SafetyLayer {
    /// A layer keeping `margin_m` for a law stepped every `h_s` seconds.
    pub fn new(margin_m: f64, h_s: f64) -> Self {
        Self {
            margin_m,
            h_s,
            last: (1.0, 0.0),
        }
    }

    /// `cue` drawn toward home until every actuator is inside by the
    /// margin; `None` when it is untouched.
    pub fn apply(&mut self, model: &Model, data: &mut Data, cue: &Cue) -> Option<Cue> {
        let f = factor(model, data, cue, self.margin_m);
        let (f0, df0) = self.last;
        let df = (f - f0) / self.h_s;
        let ddf = (df - df0) / self.h_s;
        self.last = (f, df);
        if f == 1.0 && f0 == 1.0 {
            return None;
        }
        Some(Cue {
            position_m: cue.position_m * f,
            velocity_m_s: cue.velocity_m_s * f + cue.position_m * df,
            acceleration_m_s2: cue.acceleration_m_s2 * f
                + cue.velocity_m_s * (2.0 * df)
                + cue.position_m * ddf,
            rpy_rad: cue.rpy_rad * f,
            rpy_rate_rad_s: cue.rpy_rate_rad_s * f + cue.rpy_rad * df,
            rpy_accel_rad_s2: cue.rpy_accel_rad_s2 * f
                + cue.rpy_rate_rad_s * (2.0 * df)
                + cue.rpy_rad * ddf,
            tilt_rate_rad_s: cue.tilt_rate_rad_s.map(|r| r * f),
        })
    }
}
