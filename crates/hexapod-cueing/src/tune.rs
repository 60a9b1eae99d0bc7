//! The search for a cueing law's one tuning: every signal of a set through
//! the law and the vestibular model offline (the platform's controller
//! follows the cue to far below the perception's thresholds), the
//! objective the mean perceived-force and perceived-rate RMS errors in
//! units of their thresholds, every cue pose checked by
//! inverse kinematics against the legs' strokes with a margin. A
//! coordinate search: each parameter in turn multiplied by a factor while
//! that lowers the objective and keeps every limit, the factors narrowing
//! when none does.

use crate::evaluate::{evaluate, evaluate_mpc, evaluate_optimal, mean_ratio, Case, Evaluation};
use crate::washout::WashoutParams;
use hexapod_core::Model;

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
        &mut p.translation_omega_rad_s
    }),
    knob("translation_break_rad_s", 0.01, 5.0, |p| {
        &mut p.translation_break_rad_s
    }),
    knob("tilt_omega_rad_s", 0.2, 20.0, |p| &mut p.tilt_omega_rad_s),
    knob("rotation_omega_rad_s", 0.05, 20.0, |p| {
        &mut p.rotation_omega_rad_s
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
    let evaluate = |p: &WashoutParams| evaluate(model, p, rate_hz, cases);
    let judge = Judge {
        evaluate: &evaluate,
        score: &|e: &Evaluation| e.mean_force_rms_error_m_s2,
        shortfall: &|e: &Evaluation| leg_shortfall(e, margin_m),
        tolerance: 1e-9,
        outside_price: f64::INFINITY,
    };
    let mut log = Vec::new();
    let (best, eval) = coordinate_search(
        start,
        &WASHOUT_KNOBS,
        &[2.0, 1.4, 1.15, 1.05],
        &judge,
        &mut |line| log.push(line.to_string()),
    );
    (best, eval, log)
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
