//! A law judged offline on a set of signals: every signal through the law
//! and the vestibular model (the platform's controller follows the cue to
//! far below the perception's thresholds), the objective the mean
//! perceived-force and perceived-rate RMS errors in units of their
//! thresholds, every cue pose checked by inverse kinematics against the
//! legs' strokes. The tuner searches on these figures; the scenarios'
//! runs are judged the same way from what the platform did.

use hexapod_core::kinematics::inverse_position;
use hexapod_core::{Model, Pose};

use crate::judge::{delivered, judge, Judgement};
use crate::law::CueingLaw;
use crate::signal::Signal;
use crate::washout::{ClassicalWashout, WashoutParams};

/// One signal of the set and how long to run it [s].
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Its name.
    pub name: String,
    /// The vehicle's motion.
    pub signal: Signal,
    /// How long [s].
    pub duration_s: f64,
}

/// A tuning judged on the whole set.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The objective: the mean over the cases of the perceived-force and
    /// perceived-rate RMS errors, each in units of its threshold of
    /// perception (0.063 m/s², 2.07 °/s), summed [-].
    pub objective: f64,
    /// The mean over the cases of the perceived-force RMS error [m/s²].
    pub mean_force_rms_error_m_s2: f64,
    /// The mean of the perceived-rate RMS error [rad/s].
    pub mean_rate_rms_error_rad_s: f64,
    /// Each case's judgement.
    pub cases: Vec<Judgement>,
    /// The closest any leg comes to an end of its stroke over every cue
    /// (negative: out of range or unreachable) [m].
    pub leg_margin_min_m: f64,
    /// The largest roll or pitch rate of the tilt the law asked for [rad/s].
    pub tilt_rate_max_rad_s: f64,
    /// How long each step of the law took, every case one after the other [s].
    pub step_times_s: Vec<f64>,
    /// Steps that gave up their own solve.
    pub fallbacks: usize,
    /// Of those, the steps the washout took.
    pub washout_steps: usize,
}

/// The washout `params` at `rate_hz` on every case, with `model`'s legs.
pub fn evaluate(model: &Model, params: &WashoutParams, rate_hz: f64, cases: &[Case]) -> Evaluation {
    let h = 1.0 / rate_hz;
    evaluate_law(model, rate_hz, cases, || {
        Box::new(ClassicalWashout::new(*params, h)) as Box<dyn CueingLaw>
    })
}

/// A law made fresh by `make` for each case at `rate_hz`, on every case,
/// with `model`'s legs (the times of its steps in the judgement's
/// `step_times_s`).
pub fn evaluate_law(
    model: &Model,
    rate_hz: f64,
    cases: &[Case],
    mut make: impl FnMut() -> Box<dyn CueingLaw>,
) -> Evaluation {
    let h = 1.0 / rate_hz;
    let mut data = model.make_data();
    let home = *model.home();
    let mut margin = f64::INFINITY;
    let mut judged = Vec::with_capacity(cases.len());
    let mut tilt_rate_max: f64 = 0.0;
    let mut step_times_s = Vec::new();
    let (mut fallbacks, mut washout_steps) = (0, 0);
    for case in cases {
        let mut law = make();
        let steps = (case.duration_s * rate_hz).ceil() as usize;
        let (mut vehicle, mut platform) = (Vec::with_capacity(steps), Vec::with_capacity(steps));
        for k in 0..steps {
            let m = case.signal.at(k as f64 * h);
            let clock = std::time::Instant::now();
            let cue = law.cue(&m.force_m_s2, &m.rate_rad_s);
            step_times_s.push(clock.elapsed().as_secs_f64());
            tilt_rate_max = tilt_rate_max
                .max(cue.tilt_rate_rad_s[0].abs())
                .max(cue.tilt_rate_rad_s[1].abs());
            let pose = Pose::from_rpy(
                home.position_m + cue.position_m,
                home.rpy_rad() + cue.rpy_rad,
            );
            match inverse_position(model, &mut data, &pose) {
                Ok(_) => {
                    for (i, leg) in model.legs().iter().enumerate() {
                        margin = margin.min(leg.range.margin_m(data.q_m[i]));
                    }
                }
                Err(_) => margin = margin.min(-1.0),
            }
            vehicle.push(m);
            platform.push(delivered(&cue));
        }
        fallbacks += law.fallbacks();
        washout_steps += law.washout_steps();
        judged.push(judge(h, &vehicle, &platform));
    }
    let n = judged.len().max(1) as f64;
    let mean = judged
        .iter()
        .map(|j| j.perceived_force_rms_error_m_s2)
        .sum::<f64>()
        / n;
    let rate = judged
        .iter()
        .map(|j| j.perceived_rate_rms_error_rad_s)
        .sum::<f64>()
        / n;
    let (f_th, w_th) = (
        crate::perception::FORCE_THRESHOLD_M_S2[0],
        crate::perception::RATE_THRESHOLD_DEG_S[1].to_radians(),
    );
    Evaluation {
        objective: mean / f_th + rate / w_th,
        mean_force_rms_error_m_s2: mean,
        mean_rate_rms_error_rad_s: rate,
        cases: judged,
        leg_margin_min_m: margin,
        tilt_rate_max_rad_s: tilt_rate_max,
        step_times_s,
        fallbacks,
        washout_steps,
    }
}

/// The MPC `params` on every case, its solves given all the time they
/// need (a tuning must not depend on the machine's load).
pub fn evaluate_mpc(
    model: &Model,
    params: &crate::mpc::MpcParams,
    fallback: &WashoutParams,
    rate_hz: f64,
    cases: &[Case],
) -> Evaluation {
    let p = crate::mpc::MpcParams {
        time_budget_s: f64::INFINITY,
        ..*params
    };
    evaluate_law(model, rate_hz, cases, || {
        Box::new(
            crate::mpc::MpcCueing::new(model, p, *fallback, 1.0 / rate_hz)
                .expect("a valid MPC tuning"),
        ) as Box<dyn CueingLaw>
    })
}

/// The mean over the cases of `e`'s perceived-force RMS error as a ratio
/// to `reference`'s (infinite when the two did not judge the same number of cases: a
/// tuning that could not run).
pub fn mean_ratio(e: &Evaluation, reference: &Evaluation) -> f64 {
    if e.cases.len() != reference.cases.len() || e.cases.is_empty() {
        return f64::INFINITY;
    }
    let n = e.cases.len() as f64;
    e.cases
        .iter()
        .zip(&reference.cases)
        .map(|(a, b)| a.perceived_force_rms_error_m_s2 / b.perceived_force_rms_error_m_s2)
        .sum::<f64>()
        / n
}

/// The optimal washout `params` at `rate_hz` on every case, with
/// `model`'s legs; a tuning whose filters cannot be computed judges no
/// case (its [`mean_ratio`] is infinite) and breaks every margin.
pub fn evaluate_optimal(
    model: &Model,
    params: &crate::optimal::OptimalParams,
    rate_hz: f64,
    cases: &[Case],
) -> Evaluation {
    let h = 1.0 / rate_hz;
    match crate::optimal::OptimalWashout::new(*params, h) {
        Ok(law) => evaluate_law(model, rate_hz, cases, || {
            Box::new(law.clone()) as Box<dyn CueingLaw>
        }),
        Err(_) => Evaluation {
            objective: f64::INFINITY,
            mean_force_rms_error_m_s2: f64::INFINITY,
            mean_rate_rms_error_rad_s: f64::INFINITY,
            cases: Vec::new(),
            leg_margin_min_m: f64::NEG_INFINITY,
            tilt_rate_max_rad_s: 0.0,
            step_times_s: Vec::new(),
            fallbacks: 0,
            washout_steps: 0,
        },
    }
}
