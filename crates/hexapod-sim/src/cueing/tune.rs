//! The search for a cueing law's one tuning: every signal of a set through
//! the law and the vestibular model offline (the platform's controller
//! follows the cue to far below the perception's thresholds), the
//! objective the mean perceived-force and perceived-rate RMS errors in
//! units of their thresholds, every cue pose checked by
//! inverse kinematics against the legs' strokes with a margin. A
//! coordinate search: each parameter in turn multiplied by a factor while
//! that lowers the objective and keeps every limit, the factors narrowing
//! when none does.

use super::judge::{delivered, judge, Judgement};
use super::signal::Signal;
use super::washout::{ClassicalWashout, Cue, WashoutParams};
use hexapod_core::kinematics::inverse_position;
use hexapod_core::{Model, Pose};
use nalgebra::Vector3;

/// A cueing law as the judging sees it: the vehicle's specific force and
/// angular velocity at the head in, the platform's cue out, a step at a time.
pub trait CueLaw {
    /// The cue for the next step.
    fn cue(&mut self, force_m_s2: &Vector3<f64>, rate_rad_s: &Vector3<f64>) -> Cue;
    /// Steps that gave up their own solve so far.
    fn fallbacks(&self) -> usize {
        0
    }
    /// Of those, the steps given to a fall-back law.
    fn washout_steps(&self) -> usize {
        0
    }
}

impl CueLaw for ClassicalWashout {
    fn cue(&mut self, force_m_s2: &Vector3<f64>, rate_rad_s: &Vector3<f64>) -> Cue {
        self.step(force_m_s2, rate_rad_s)
    }
}

impl CueLaw for super::optimal::OptimalWashout {
    fn cue(&mut self, force_m_s2: &Vector3<f64>, rate_rad_s: &Vector3<f64>) -> Cue {
        self.step(force_m_s2, rate_rad_s)
    }
}

impl CueLaw for super::mpc::MpcCueing {
    fn cue(&mut self, force_m_s2: &Vector3<f64>, rate_rad_s: &Vector3<f64>) -> Cue {
        self.step(force_m_s2, rate_rad_s).cue
    }
    fn fallbacks(&self) -> usize {
        super::mpc::MpcCueing::fallbacks(self)
    }
    fn washout_steps(&self) -> usize {
        super::mpc::MpcCueing::washout_steps(self)
    }
}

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
        Box::new(ClassicalWashout::new(*params, h)) as Box<dyn CueLaw>
    })
}

/// A law made fresh by `make` for each case at `rate_hz`, on every case,
/// with `model`'s legs (the times of its steps in the judgement's
/// `step_times_s`).
pub fn evaluate_law(
    model: &Model,
    rate_hz: f64,
    cases: &[Case],
    mut make: impl FnMut() -> Box<dyn CueLaw>,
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
        super::perception::FORCE_THRESHOLD_M_S2[0],
        super::perception::RATE_THRESHOLD_DEG_S[1].to_radians(),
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

/// A parameter the search moves: its name, bounds and place in the tuning.
#[derive(Debug, Clone, Copy)]
pub struct Knob<P> {
    /// Its name, as the search's log gives it.
    pub name: &'static str,
    /// The smallest value allowed.
    pub lo: f64,
    /// The largest.
    pub hi: f64,
    /// Where it is in the tuning.
    pub value: fn(&mut P) -> &mut f64,
}

/// A knob `name` in `[lo, hi]` at `value` of the tuning.
pub const fn knob<P>(
    name: &'static str,
    lo: f64,
    hi: f64,
    value: fn(&mut P) -> &mut f64,
) -> Knob<P> {
    Knob {
        name,
        lo,
        hi,
        value,
    }
}

/// What a coordinate search judges with: how a tuning does on the set,
/// what it minimises, and how far it is from the limits it must keep.
pub struct Judge<'a, P> {
    /// The tuning on every case.
    pub evaluate: &'a (dyn Fn(&P) -> Evaluation + Sync),
    /// What the search minimises.
    pub score: &'a (dyn Fn(&Evaluation) -> f64 + Sync),
    /// How far the tuning is outside the search's limits (0 inside them).
    pub shortfall: &'a (dyn Fn(&Evaluation) -> f64 + Sync),
    /// How much a move must lower the score to be kept.
    pub tolerance: f64,
    /// What a unit of shortfall is worth in score while the tuning is
    /// outside its limits: a move is kept when it lowers `score +
    /// outside_price·shortfall` (an exact penalty: above the limits' own
    /// prices its least is inside them); infinite: any move that comes
    /// nearer, whatever it costs.
    pub outside_price: f64,
}

/// The shortfall of a tuning that must keep every leg `margin_m` inside
/// its stroke: how many metres closer it comes [m].
pub fn leg_shortfall(e: &Evaluation, margin_m: f64) -> f64 {
    (margin_m - e.leg_margin_min_m).max(0.0)
}

/// The coordinate search every cueing law's one tuning comes from: each
/// knob in turn multiplied and divided by a factor (the two moves judged
/// on two threads), the better move kept when it lowers the score inside
/// the search's limits — or, from a tuning outside them, when it comes
/// nearer (a smaller `judge.shortfall`) — while any knob moves; then the
/// next, smaller factor. At a finite `judge.outside_price`, from outside
/// the move kept is the one that lowers the score and the priced
/// shortfall together. `progress` gets a line for the start and one per
/// accepted move.
pub fn coordinate_search<P: Copy + Send + Sync>(
    start: P,
    knobs: &[Knob<P>],
    factors: &[f64],
    judge: &Judge<P>,
    progress: &mut dyn FnMut(&str),
) -> (P, Evaluation) {
    let feasible = |e: &Evaluation| (judge.shortfall)(e) <= 0.0;
    // how tunings outside the limits compare (lexicographically): at an
    // infinite price by the shortfall, then the score; at a finite one by
    // the score and the priced shortfall together
    let rank = |r: f64, e: &Evaluation| {
        let short = (judge.shortfall)(e);
        if judge.outside_price.is_infinite() {
            (short, r)
        } else {
            (r + judge.outside_price * short, 0.0)
        }
    };
    // any move that comes nearer, or one worth more than the tolerance
    let outside_tolerance = if judge.outside_price.is_infinite() {
        0.0
    } else {
        judge.tolerance
    };
    let mut best = start;
    let mut eval = (judge.evaluate)(&best);
    let mut score = (judge.score)(&eval);
    progress(&format!(
        "start: score {score:.4}, mean perceived-force RMS error {:.4} m/s², rate {:.4} rad/s, closest leg {:.1} mm, outside the limits by {:.5}",
        eval.mean_force_rms_error_m_s2,
        eval.mean_rate_rms_error_rad_s,
        eval.leg_margin_min_m * 1e3,
        (judge.shortfall)(&eval)
    ));
    for &factor in factors {
        loop {
            let mut moved = false;
            for knob in knobs {
                let trials: Vec<P> = [factor, 1.0 / factor]
                    .iter()
                    .filter_map(|f| {
                        let mut t = best;
                        let v = (knob.value)(&mut t);
                        let next = if v.is_finite() { *v * f } else { 10.0 };
                        let next = next.clamp(knob.lo, knob.hi);
                        if next == *v {
                            return None;
                        }
                        *v = next;
                        Some(t)
                    })
                    .collect();
                let judged: Vec<Evaluation> = std::thread::scope(|s| {
                    let handles: Vec<_> = trials
                        .iter()
                        .map(|t| s.spawn(move || (judge.evaluate)(t)))
                        .collect();
                    handles
                        .into_iter()
                        .map(|h| h.join().expect("an evaluation"))
                        .collect()
                });
                let pick = trials
                    .iter()
                    .zip(judged)
                    .map(|(t, e)| ((judge.score)(&e), *t, e))
                    .filter(|(r, _, e)| {
                        if feasible(&eval) {
                            feasible(e) && *r < score - judge.tolerance
                        } else {
                            rank(*r, e).0 < rank(score, &eval).0 - outside_tolerance
                        }
                    })
                    .min_by(|a, b| {
                        let (ra, rb) = (rank(a.0, &a.2), rank(b.0, &b.2));
                        ra.0.total_cmp(&rb.0).then(ra.1.total_cmp(&rb.1))
                    });
                if let Some((r, mut t, e)) = pick {
                    progress(&format!(
                        "{} → {}: score {r:.4}, {:.4} m/s², {:.4} rad/s, closest leg {:.1} mm, outside by {:.5}",
                        knob.name,
                        *(knob.value)(&mut t),
                        e.mean_force_rms_error_m_s2,
                        e.mean_rate_rms_error_rad_s,
                        e.leg_margin_min_m * 1e3,
                        (judge.shortfall)(&e)
                    ));
                    (best, eval, score) = (t, e, r);
                    moved = true;
                }
            }
            if !moved {
                break;
            }
        }
    }
    (best, eval)
}

/// The washout's knobs (one value for the three axes of each filter).
pub const WASHOUT_KNOBS: [Knob<WashoutParams>; 6] = [
    knob("force_scale", 0.05, 1.0, |p| &mut p.force_scale),
    knob("rate_scale", 0.05, 1.0, |p| &mut p.rate_scale),
    knob("translation_omega_rad_s", 0.2, 20.0, |p| {
        &mut p.translation[0].omega_rad_s
    }),
    knob("translation_break_rad_s", 0.01, 5.0, |p| {
        &mut p.translation_break_rad_s[0]
    }),
    knob("tilt_omega_rad_s", 0.2, 20.0, |p| &mut p.tilt.omega_rad_s),
    knob("rotation_omega_rad_s", 0.05, 20.0, |p| {
        &mut p.rotation[0].omega_rad_s
    }),
];

/// The washout's search from `start` on the mean perceived-force RMS
/// error, every leg `margin_m` inside its stroke: the tuning found, its
/// evaluation, and a line per accepted move.
pub fn search(
    model: &Model,
    start: WashoutParams,
    rate_hz: f64,
    cases: &[Case],
    margin_m: f64,
) -> (WashoutParams, Evaluation, Vec<String>) {
    // the knobs stand for all three axes: spread each one's value
    let evaluate = |p: &WashoutParams| {
        let mut p = *p;
        p.translation = [p.translation[0]; 3];
        p.translation_break_rad_s = [p.translation_break_rad_s[0]; 3];
        p.rotation = [p.rotation[0]; 3];
        evaluate(model, &p, rate_hz, cases)
    };
    let judge = Judge {
        evaluate: &evaluate,
        score: &|e: &Evaluation| e.mean_force_rms_error_m_s2,
        shortfall: &|e: &Evaluation| leg_shortfall(e, margin_m),
        tolerance: 1e-9,
        outside_price: f64::INFINITY,
    };
    let mut log = Vec::new();
    let (mut best, eval) = coordinate_search(
        start,
        &WASHOUT_KNOBS,
        &[2.0, 1.4, 1.15, 1.05],
        &judge,
        &mut |line| log.push(line.to_string()),
    );
    best.translation = [best.translation[0]; 3];
    best.translation_break_rad_s = [best.translation_break_rad_s[0]; 3];
    best.rotation = [best.rotation[0]; 3];
    (best, eval, log)
}

/// Every `cueing-*.toml` of folder `dir`, read, in the order of their names.
pub fn cueing_scenarios(
    dir: &std::path::Path,
) -> Result<Vec<crate::Scenario>, crate::ScenarioError> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .map_err(|source| crate::ScenarioError::Io {
            path: dir.to_path_buf(),
            source,
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("cueing-") && n.ends_with(".toml"))
        })
        .collect();
    files.sort();
    files.iter().map(crate::Scenario::load).collect()
}

/// The eleven signals of the shipped cueing scenarios, as the scenarios
/// give them (for the search; the scenarios are the reference).
pub fn shipped_cases(scenarios: &[crate::Scenario]) -> Vec<Case> {
    scenarios
        .iter()
        .filter_map(|s| {
            s.cueing.as_ref().map(|c| Case {
                name: s.name.clone(),
                signal: c.signal.clone(),
                duration_s: s.duration_s,
            })
        })
        .collect()
}

/// The MPC's knobs. The jerk weight is not one: the perceived-force
/// objective cannot see the chattering that a small one lets through (the
/// otoliths filter it), so the search would drive it down.
pub const MPC_KNOBS: [Knob<super::mpc::MpcParams>; 14] = [
    knob("force_scale", 0.3, 1.0, |p| &mut p.force_scale),
    knob("position_weight", 0.1, 1e5, |p| &mut p.position_weight),
    knob("angle_weight", 0.01, 1e4, |p| &mut p.angle_weight),
    knob("velocity_weight", 0.1, 1000.0, |p| &mut p.velocity_weight),
    knob("horizon_decay_s", 0.05, 5.0, |p| &mut p.horizon_decay_s),
    knob("prediction_decay_s", 0.1, 100.0, |p| {
        &mut p.prediction.decay_s
    }),
    knob("rate_weight", 1e-5, 1.0, |p| &mut p.rate_weight),
    knob("yaw_rate_weight", 1e-3, 10.0, |p| &mut p.yaw_rate_weight),
    knob("trend_horizon_s", 0.01, 2.0, |p| {
        &mut p.prediction.trend_horizon_s
    }),
    knob("steady_jerk_m_s3", 0.01, 5.0, |p| {
        &mut p.prediction.steady_jerk_m_s3
    }),
    knob("steady_hold_s", 0.01, 5.0, |p| {
        &mut p.prediction.steady_hold_s
    }),
    // never nearer than the safety layer's margin: a plan inside it would
    // have its cues edited by the layer
    knob("leg_margin_m", super::safety::SAFETY_MARGIN_M, 0.05, |p| {
        &mut p.leg_margin_m
    }),
    knob("oscillation_memory_s", 0.1, 10.0, |p| {
        &mut p.prediction.oscillation_memory_s
    }),
    knob("oscillation_fit", 1e-4, 0.5, |p| {
        &mut p.prediction.oscillation_fit
    }),
];

/// The MPC `params` on every case, its solves given all the time they
/// need (a tuning must not depend on the machine's load).
pub fn evaluate_mpc(
    model: &Model,
    params: &super::mpc::MpcParams,
    fallback: &WashoutParams,
    rate_hz: f64,
    cases: &[Case],
) -> Evaluation {
    let p = super::mpc::MpcParams {
        time_budget_s: f64::INFINITY,
        ..*params
    };
    evaluate_law(model, rate_hz, cases, || {
        Box::new(
            super::mpc::MpcCueing::new(model, p, *fallback, 1.0 / rate_hz)
                .expect("a valid MPC tuning"),
        ) as Box<dyn CueLaw>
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

/// What the MPC's search runs on and against.
#[derive(Debug, Clone, Copy)]
pub struct MpcSearch<'a> {
    /// The platform.
    pub model: &'a Model,
    /// The MPC's fall-back.
    pub fallback: &'a WashoutParams,
    /// The law's rate [Hz].
    pub rate_hz: f64,
    /// The signals.
    pub cases: &'a [Case],
    /// How far inside its stroke every leg must stay [m].
    pub margin_m: f64,
    /// The washout's evaluation on the same cases.
    pub reference: &'a Evaluation,
    /// The per-signal and aggregate targets the tuning must also keep
    /// (none: only the legs and the rate error).
    pub targets: &'a Targets,
}

/// What a unit of the MPC search's shortfall (a ratio or correlation,
/// a metre, a rad/s) is worth in mean ratio while its tuning is outside
/// the limits [-]: taking any move that came nearer (an infinite price),
/// a search from outside once paid 0.04 of mean ratio for 0.0013 rad/s
/// of rate error, and another stalled a millionth outside; at
/// 10, a millimetre of leg or a thousandth of correlation is worth a
/// hundredth of mean ratio, above what the limits have cost (a
/// thousandth of lateral correlation 0.0015 of mean ratio).
pub const MPC_OUTSIDE_PRICE: f64 = 10.0;

/// The room the MPC's search keeps inside [`Targets::reachable`]
/// ([`Targets::with_room`]) [-]: through the plant the lateral step's
/// correlation came out 0.0004 below its offline figure; five times that.
pub const SEARCH_ROOM: f64 = 0.002;

/// The room the MPC's search keeps outside the safety layer's margin
/// [m]: a plan followed through a fall-back comes a little nearer the
/// ends than the solves that made it (0.3 mm through outages of 0.1 s).
/// Less than the 1 mm between the safety layer's margin and the shipped
/// plan's own (`leg_margin_m`, 16 mm), which its soft, linearised
/// constraint keeps only to about 10⁻⁸ m.
pub const SEARCH_LEG_ROOM_M: f64 = 0.0005;

/// What a signal's figures must be (by its case name), beside the whole
/// set's: the targets of `docs/motion-cueing.md` that a search keeps as
/// limits rather than merely reports.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Targets {
    /// Per case name: the largest ratio of its perceived-force RMS error
    /// to the washout's [-].
    pub max_ratio: Vec<(&'static str, f64)>,
    /// Per case name: the smallest correlation of perceived forces [-].
    pub min_correlation: Vec<(&'static str, f64)>,
    /// The largest ratio on any signal [-] (infinite: none).
    pub max_ratio_any: f64,
    /// The largest mean ratio of peak errors [-] (infinite: none).
    pub max_mean_peak_ratio: f64,
    /// The largest ratio of the summed false-cue time to the washout's [-]
    /// (infinite: none).
    pub max_false_cue_ratio: f64,
}

impl Targets {
    /// No targets beyond the legs and the rate error.
    pub fn none() -> Self {
        Self {
            max_ratio_any: f64::INFINITY,
            max_mean_peak_ratio: f64::INFINITY,
            max_false_cue_ratio: f64::INFINITY,
            ..Self::default()
        }
    }

    /// The targets of `docs/motion-cueing.md` that the
    /// clairvoyant reference shows a causal law can reach at the MPC's
    /// prices: the 1 m/s² longitudinal and lateral steps and the 0.1 Hz
    /// sine at most 0.7 of the washout's error, the two steps' correlation
    /// at least 0.9, no signal above 1.1, the mean peak ratio at most 0.9,
    /// false cues at most half the washout's. (The 2 m/s² step's 0.7 and
    /// its correlation are left out: no law that cannot anticipate gets
    /// below 0.875 there.)
    pub fn reachable() -> Self {
        Self {
            max_ratio: vec![
                ("cueing-step-1", 0.7),
                ("cueing-lateral-step", 0.7),
                ("cueing-sine-0.1hz", 0.7),
            ],
            min_correlation: vec![("cueing-step-1", 0.9), ("cueing-lateral-step", 0.9)],
            max_ratio_any: 1.1,
            max_mean_peak_ratio: 0.9,
            max_false_cue_ratio: 0.5,
        }
    }

    /// These targets with `room` to spare: every ratio's limit `room`
    /// lower, every correlation's `room` higher. A tuning searched at a
    /// limit sits on it, and the plant's motion (judged in `hexapod
    /// reproduce`) or a fall-back on a loaded machine moves a figure by a
    /// few thousandths: [`SEARCH_ROOM`] is what the search keeps.
    pub fn with_room(&self, room: f64) -> Self {
        Self {
            max_ratio: self.max_ratio.iter().map(|&(n, r)| (n, r - room)).collect(),
            min_correlation: self
                .min_correlation
                .iter()
                .map(|&(n, c)| (n, c + room))
                .collect(),
            max_ratio_any: self.max_ratio_any - room,
            max_mean_peak_ratio: self.max_mean_peak_ratio - room,
            max_false_cue_ratio: self.max_false_cue_ratio - room,
        }
    }

    /// How far `e` is outside these targets, against the washout's
    /// `reference` on the same `cases`: the ratios' and correlations'
    /// excesses summed [-] (0 inside them; infinite when the evaluation
    /// judged other cases than the reference).
    pub fn shortfall(&self, e: &Evaluation, reference: &Evaluation, cases: &[Case]) -> f64 {
        if e.cases.len() != reference.cases.len() || e.cases.len() != cases.len() {
            return f64::INFINITY;
        }
        let mut short = 0.0;
        let mut peak = 0.0;
        let (mut false_cue, mut false_cue_ref) = (0.0, 0.0);
        for ((case, j), w) in cases.iter().zip(&e.cases).zip(&reference.cases) {
            let ratio = j.perceived_force_rms_error_m_s2 / w.perceived_force_rms_error_m_s2;
            short += (ratio - self.max_ratio_any).max(0.0);
            for (name, max) in &self.max_ratio {
                if case.name == *name {
                    short += (ratio - max).max(0.0);
                }
            }
            for (name, min) in &self.min_correlation {
                if case.name == *name {
                    short += (min - j.correlation).max(0.0);
                }
            }
            peak += j.perceived_force_peak_error_m_s2 / w.perceived_force_peak_error_m_s2;
            false_cue += j.false_cue_time_s;
            false_cue_ref += w.false_cue_time_s;
        }
        let n = cases.len().max(1) as f64;
        short += (peak / n - self.max_mean_peak_ratio).max(0.0);
        if false_cue_ref > 0.0 {
            short += (false_cue / false_cue_ref - self.max_false_cue_ratio).max(0.0);
        }
        short
    }
}

/// The MPC's search from `start` ([`coordinate_search`]) on the mean
/// ratio of its perceived-force RMS error to the washout's (the set's
/// `reference`), every leg `margin_m` inside its stroke and the mean
/// perceived-rate RMS error at most the washout's (the shortfall the
/// metres short of the margin plus the rad/s above that error).
/// `progress` gets each accepted move.
pub fn search_mpc(
    set: &MpcSearch,
    start: super::mpc::MpcParams,
    progress: &mut dyn FnMut(&str),
) -> (super::mpc::MpcParams, Evaluation) {
    search_mpc_with(set, start, &[2.0, 1.4, 1.15], progress)
}

/// [`search_mpc`] with its factors given (to resume a search in a later
/// round).
pub fn search_mpc_with(
    set: &MpcSearch,
    start: super::mpc::MpcParams,
    factors: &[f64],
    progress: &mut dyn FnMut(&str),
) -> (super::mpc::MpcParams, Evaluation) {
    let evaluate = |p: &super::mpc::MpcParams| {
        evaluate_mpc(set.model, p, set.fallback, set.rate_hz, set.cases)
    };
    let judge = Judge {
        evaluate: &evaluate,
        score: &|e: &Evaluation| mean_ratio(e, set.reference),
        // the legs inside, and the rotation felt no worse than the
        // washout's: force bought with a yaw the vehicle never made is
        // a false cue of its own
        shortfall: &|e: &Evaluation| {
            leg_shortfall(e, set.margin_m)
                + (e.mean_rate_rms_error_rad_s - set.reference.mean_rate_rms_error_rad_s).max(0.0)
                + set.targets.shortfall(e, set.reference, set.cases)
        },
        tolerance: 1e-4,
        outside_price: MPC_OUTSIDE_PRICE,
    };
    coordinate_search(start, &MPC_KNOBS, factors, &judge, progress)
}

/// The optimal washout's knobs (its force weight fixes the cost's scale).
pub const OPTIMAL_KNOBS: [Knob<super::optimal::OptimalParams>; 9] = [
    knob("force_scale", 0.3, 1.0, |p| &mut p.force_scale),
    knob("rate_scale", 0.01, 1.0, |p| &mut p.rate_scale),
    knob("rate_weight", 1e-3, 1e6, |p| &mut p.rate_weight),
    knob("position_weight", 1e-2, 1e7, |p| &mut p.position_weight),
    knob("velocity_weight", 1e-3, 1e6, |p| &mut p.velocity_weight),
    knob("angle_weight", 1e-3, 1e6, |p| &mut p.angle_weight),
    knob("acceleration_weight", 1e-5, 1e3, |p| {
        &mut p.acceleration_weight
    }),
    knob("angular_rate_weight", 1e-4, 1e5, |p| {
        &mut p.angular_rate_weight
    }),
    knob("input_bandwidth_rad_s", 1e-2, 1e2, |p| {
        &mut p.input_bandwidth_rad_s
    }),
];

/// The optimal washout `params` at `rate_hz` on every case, with
/// `model`'s legs; a tuning whose filters cannot be computed judges no
/// case (its [`mean_ratio`] is infinite) and breaks every margin.
pub fn evaluate_optimal(
    model: &Model,
    params: &super::optimal::OptimalParams,
    rate_hz: f64,
    cases: &[Case],
) -> Evaluation {
    let h = 1.0 / rate_hz;
    match super::optimal::OptimalWashout::new(*params, h) {
        Ok(law) => evaluate_law(model, rate_hz, cases, || {
            Box::new(law.clone()) as Box<dyn CueLaw>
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

/// The optimal washout's search from `start` ([`coordinate_search`]) on
/// the mean ratio of its perceived-force RMS error to `reference`'s (the
/// classical washout's on the same `cases`), every leg `margin_m` inside
/// its stroke.
pub fn search_optimal(
    model: &Model,
    start: super::optimal::OptimalParams,
    rate_hz: f64,
    cases: &[Case],
    margin_m: f64,
    reference: &Evaluation,
    progress: &mut dyn FnMut(&str),
) -> (super::optimal::OptimalParams, Evaluation) {
    let evaluate = |p: &super::optimal::OptimalParams| evaluate_optimal(model, p, rate_hz, cases);
    let judge = Judge {
        evaluate: &evaluate,
        score: &|e: &Evaluation| mean_ratio(e, reference),
        shortfall: &|e: &Evaluation| leg_shortfall(e, margin_m),
        tolerance: 1e-4,
        outside_price: f64::INFINITY,
    };
    coordinate_search(
        start,
        &OPTIMAL_KNOBS,
        &[2.0, 1.4, 1.15, 1.05],
        &judge,
        progress,
    )
}
