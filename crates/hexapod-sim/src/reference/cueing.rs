//! A cueing law as a reference source: stepped inside the loop at its own
//! rate, each cue through the safety layer, its cues the knots of the
//! reference the controller follows at the control rate (quintic Hermite
//! pieces between them, as `trajectory::sampled` joins any knots).
//!
//! A piece from knot `k` to `k + 1` needs the law's cue at `(k + 1)·h`, so
//! the source steps the law one of its steps ahead of the loop's time,
//! reading the vehicle's motion there from the signal. A live stream, which
//! has no future, would feed the same law one step late instead.

use std::time::Instant;

use hexapod_core::{Data, Model};
use hexapod_cueing::law::{CueingLaw, LawSetup};
use hexapod_cueing::safety::{SafetyLayer, SAFETY_MARGIN_M};
use hexapod_cueing::LawError;
use nalgebra::{Vector3, Vector6};

use super::ReferenceSource;
use crate::scenario::CueingSpec;
use crate::trajectory::{sampled, Component, Sample, Trajectory};

/// What a cueing law did over a run: its cues and how it made them.
#[derive(Debug, Clone, PartialEq)]
pub struct CueingLog {
    /// The cues as knots `[x, ẋ, ẍ]` of the pose offset from home, one a
    /// law step from 0 [m, rad, and their rates].
    pub knots: Vec<[Vector6<f64>; 3]>,
    /// The law's step [s].
    pub step_s: f64,
    /// Home's pose coordinates, to which the knots are added [m, rad].
    pub home: Vector6<f64>,
    /// The largest tilt-coordination rate the law asked for [rad/s].
    pub tilt_rate_max_rad_s: f64,
    /// How long each of the law's steps took [s] (the clairvoyant
    /// reference's planning of the whole run counted in its first).
    pub step_times_s: Vec<f64>,
    /// Steps that gave up their own solve (failed or overran).
    pub fallbacks: usize,
    /// Of those, the steps the washout took.
    pub washout_steps: usize,
    /// Steps whose cue the safety layer drew toward home.
    pub safety_limited_steps: usize,
}

impl CueingLog {
    /// The reference the law made, as a trajectory (for figures that ask
    /// for the reference at any time after the run).
    pub fn trajectory(&self) -> Trajectory {
        Trajectory {
            base: self.home,
            components: vec![Component::Sampled {
                start_s: 0.0,
                step_s: self.step_s,
                knots: self.knots.clone(),
            }],
        }
    }
}

/// The law of `spec` made for `model`'s legs at the law's rate, not yet
/// stepped; a law that plans ahead (the clairvoyant reference) plans the
/// whole `duration_s` here, and the time it took is returned beside [s].
pub fn build_law(
    spec: &CueingSpec,
    model: &Model,
    duration_s: f64,
) -> Result<(Box<dyn CueingLaw>, f64), LawError> {
    let setup = LawSetup {
        model,
        step_s: 1.0 / spec.rate_hz,
        head_m: spec.head_m,
        signal: &spec.signal,
        steps: law_steps(spec, duration_s),
    };
    let clock = Instant::now();
    let law = spec.config.build(&setup)?;
    let planned_s = if spec.config.plans_ahead() {
        clock.elapsed().as_secs_f64()
    } else {
        0.0
    };
    Ok((law, planned_s))
}

/// The law's steps over `duration_s` [s]: knots `0..=steps`.
fn law_steps(spec: &CueingSpec, duration_s: f64) -> usize {
    (duration_s * spec.rate_hz).ceil() as usize
}

/// A cueing law stepped by the loop.
pub struct CueingSource<'a> {
    spec: &'a CueingSpec,
    model: &'a Model,
    law: Box<dyn CueingLaw>,
    guard: SafetyLayer,
    data: Data,
    steps: usize,
    /// The planning time still to be counted in the first step [s].
    planned_s: f64,
    log: CueingLog,
}

impl<'a> CueingSource<'a> {
    /// The law of `spec` on `model`'s legs for a run of `duration_s` [s].
    pub fn new(spec: &'a CueingSpec, model: &'a Model, duration_s: f64) -> Result<Self, LawError> {
        let (law, planned_s) = build_law(spec, model, duration_s)?;
        let h = 1.0 / spec.rate_hz;
        let steps = law_steps(spec, duration_s);
        let home = model.home();
        let (p, rpy) = (home.position_m, home.rpy_rad());
        Ok(Self {
            spec,
            model,
            law,
            guard: SafetyLayer::new(model, SAFETY_MARGIN_M, h)?,
            data: model.make_data(),
            steps,
            planned_s,
            log: CueingLog {
                // the whole run's room now: the loop's steps allocate nothing
                knots: Vec::with_capacity(steps + 1),
                step_s: h,
                home: Vector6::new(p.x, p.y, p.z, rpy.x, rpy.y, rpy.z),
                tilt_rate_max_rad_s: 0.0,
                step_times_s: Vec::with_capacity(steps + 1),
                fallbacks: 0,
                washout_steps: 0,
                safety_limited_steps: 0,
            },
        })
    }

    /// One step of the law at its next knot's time, through the safety layer.
    fn step(&mut self) {
        let k = self.log.knots.len();
        let h = self.log.step_s;
        let m = self.spec.signal.at(k as f64 * h);
        let clock = Instant::now();
        let mut cue = self.law.cue(&m.force_m_s2, &m.rate_rad_s);
        let planned = std::mem::take(&mut self.planned_s);
        self.log
            .step_times_s
            .push(clock.elapsed().as_secs_f64() + planned);
        if let Some(limited) = self.guard.apply(self.model, &mut self.data, &cue) {
            cue = limited;
            self.log.safety_limited_steps += 1;
        }
        self.log.tilt_rate_max_rad_s = self
            .log
            .tilt_rate_max_rad_s
            .max(cue.tilt_rate_rad_s[0].abs())
            .max(cue.tilt_rate_rad_s[1].abs());
        let join = |a: &Vector3<f64>, b: &Vector3<f64>| Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z);
        self.log.knots.push([
            join(&cue.position_m, &cue.rpy_rad),
            join(&cue.velocity_m_s, &cue.rpy_rate_rad_s),
            join(&cue.acceleration_m_s2, &cue.rpy_accel_rad_s2),
        ]);
    }

    /// What the law did so far.
    pub fn into_log(mut self) -> CueingLog {
        self.log.fallbacks = self.law.fallbacks();
        self.log.washout_steps = self.law.washout_steps();
        self.log
    }
}

impl ReferenceSource for CueingSource<'_> {
    /// Steps the law until the piece holding `time_s` has both its knots
    /// (at most to the run's last knot), then joins them.
    fn sample(&mut self, time_s: f64) -> Sample {
        let h = self.log.step_s;
        let needed = if time_s <= 0.0 {
            1
        } else {
            (time_s / h).floor() as usize + 1
        }
        .min(self.steps);
        while self.log.knots.len() <= needed {
            self.step();
        }
        let (x, v, a) = sampled(&self.log.knots, 0.0, h, time_s);
        (self.log.home + x, v, a)
    }
}
