//! The coordinate search the cueing laws' tunings come from, on a problem
//! whose answer is known: from a start that breaks the limit it first
//! comes inside (even at a worse score), then finds the best tuning the
//! limit allows to within its finest factor; and the targets a search
//! keeps as limits, counted by signal.

use hexapod_cueing::evaluate::{Case, Evaluation};
use hexapod_cueing::judge::Judgement;
use hexapod_cueing::signal::Signal;
use hexapod_cueing::tune::{coordinate_search, Judge, Knob, Targets};

#[derive(Debug, Clone, Copy, PartialEq)]
struct Toy {
    a: f64,
    b: f64,
}

/// The score `(a − 4)² + (b − 0.5)²` and a "leg margin" `2 − a`: the best
/// inside the limit `a ≤ 2` is `(2, 0.5)`.
fn evaluation(p: &Toy) -> Evaluation {
    Evaluation {
        objective: 0.0,
        mean_force_rms_error_m_s2: (p.a - 4.0).powi(2) + (p.b - 0.5).powi(2),
        mean_rate_rms_error_rad_s: 0.0,
        cases: Vec::new(),
        leg_margin_min_m: 2.0 - p.a,
        tilt_rate_max_rad_s: 0.0,
        step_times_s: Vec::new(),
        fallbacks: 0,
        washout_steps: 0,
    }
}

#[test]
fn the_search_comes_inside_its_limit_then_finds_the_constrained_best() {
    let knobs = [
        Knob {
            name: "a",
            lo: 0.1,
            hi: 100.0,
            value: |p: &mut Toy| &mut p.a,
        },
        Knob {
            name: "b",
            lo: 0.01,
            hi: 100.0,
            value: |p: &mut Toy| &mut p.b,
        },
    ];
    let judge = Judge {
        evaluate: &evaluation,
        score: &|e: &Evaluation| e.mean_force_rms_error_m_s2,
        shortfall: &|e: &Evaluation| (-e.leg_margin_min_m).max(0.0),
        tolerance: 1e-12,
        outside_price: f64::INFINITY,
    };
    let mut log = Vec::new();
    // a = 4 is the unconstrained best, outside the limit
    let start = Toy { a: 4.0, b: 7.0 };
    let (best, eval) =
        coordinate_search(start, &knobs, &[2.0, 1.4, 1.15, 1.05], &judge, &mut |l| {
            log.push(l.to_string())
        });
    assert!(eval.leg_margin_min_m >= 0.0, "{best:?}");
    assert_eq!(best.a, 2.0, "{log:#?}");
    assert!((best.b - 0.5).abs() < 0.05 * 0.5, "{best:?}");
    assert!(log[0].starts_with("start"));
    // the first accepted move brought it inside, at a worse score
    assert!(log[1].starts_with("a → 2:"), "{log:#?}");
    assert_eq!(
        log.len(),
        1 + log.iter().skip(1).filter(|l| l.contains(" → ")).count()
    );
}

/// From outside its limits, at a finite price, the search keeps a move
/// only when it is worth its cost: a limit whose shortfall is cheap
/// against the score's rise is left broken, a dear one is kept — and at
/// an infinite price any move that comes nearer is kept.
#[test]
fn from_outside_a_move_is_kept_only_when_worth_its_price() {
    let knobs = [Knob {
        name: "a",
        lo: 0.1,
        hi: 100.0,
        value: |p: &mut Toy| &mut p.a,
    }];
    // the score (a − 4)², the shortfall a − 2 above 2 in thousandths
    let evaluate = |p: &Toy| Evaluation {
        leg_margin_min_m: 1e-3 * (2.0 - p.a),
        ..evaluation(p)
    };
    let search = |price: f64| {
        let judge = Judge {
            evaluate: &evaluate,
            score: &|e: &Evaluation| e.mean_force_rms_error_m_s2,
            shortfall: &|e: &Evaluation| (-e.leg_margin_min_m).max(0.0),
            tolerance: 1e-12,
            outside_price: price,
        };
        coordinate_search(Toy { a: 4.0, b: 0.5 }, &knobs, &[2.0], &judge, &mut |_| {}).0
    };
    // a → 2 costs 4 of score for 0.002 of shortfall: refused at 10 (worth
    // 0.02), kept at 10⁴ (worth 20) and at any price
    assert_eq!(search(10.0).a, 4.0);
    assert_eq!(search(1e4).a, 2.0);
    assert_eq!(search(f64::INFINITY).a, 2.0);
}

/// A judgement with these figures (the others irrelevant to the targets).
fn judged(rms: f64, peak: f64, correlation: f64, false_cue_s: f64) -> Judgement {
    Judgement {
        perceived_force_rms_error_m_s2: rms,
        perceived_force_peak_error_m_s2: peak,
        perceived_rate_rms_error_rad_s: 0.0,
        correlation,
        delay_s: 0.0,
        false_cue_time_s: false_cue_s,
    }
}

fn judged_set(cases: Vec<Judgement>) -> Evaluation {
    Evaluation {
        cases,
        ..evaluation(&Toy { a: 0.0, b: 0.0 })
    }
}

/// The targets a search keeps as limits: zero inside them, and outside,
/// each excess counted once, in its own units, whichever signal it is on.
#[test]
fn the_targets_shortfall_sums_each_excess_by_signal_name() {
    let cases: Vec<Case> = ["cueing-step-1", "cueing-lateral-step", "cueing-sine-1hz"]
        .iter()
        .map(|n| Case {
            name: n.to_string(),
            signal: Signal::Step {
                axis: 0,
                amplitude_m_s2: 1.0,
                at_s: 0.0,
            },
            duration_s: 1.0,
        })
        .collect();
    let washout = judged_set(vec![judged(1.0, 1.0, 0.5, 2.0); 3]);
    let t = Targets::reachable();
    // inside: ratios 0.6, 0.7 (at its limit), 1.0; correlations 0.95, 0.9
    let inside = judged_set(vec![
        judged(0.6, 0.8, 0.95, 0.0),
        judged(0.7, 0.8, 0.9, 0.0),
        judged(1.0, 0.8, 0.99, 3.0),
    ]);
    assert_eq!(t.shortfall(&inside, &washout, &cases), 0.0);
    // the lateral step 0.05 over its ratio and 0.02 under its correlation;
    // the sine (no target of its own) 0.1 over the 1.1 that every signal
    // keeps; false cues 4 s of the washout's 6 (0.17 over half)
    let outside = judged_set(vec![
        judged(0.6, 0.8, 0.95, 0.0),
        judged(0.75, 0.8, 0.88, 1.0),
        judged(1.2, 0.8, 0.99, 3.0),
    ]);
    let expect = 0.05 + 0.02 + 0.1 + (4.0 / 6.0 - 0.5);
    let got = t.shortfall(&outside, &washout, &cases);
    assert!((got - expect).abs() < 1e-12, "{got} against {expect}");
    // no targets: nothing counted; another number of cases: never inside
    assert_eq!(Targets::none().shortfall(&outside, &washout, &cases), 0.0);
    assert_eq!(t.shortfall(&inside, &washout, &cases[..2]), f64::INFINITY);
    // with room: the lateral step, at its limits (ratio 0.7, correlation
    // 0.9), is 0.01 short on each, and the false cues (half the
    // washout's) 0.01 too; the others keep more than the room
    let roomy = t.with_room(0.01);
    let got = roomy.shortfall(&inside, &washout, &cases);
    assert!((got - 0.03).abs() < 1e-12, "{got} against 0.03");
    assert_eq!(t.with_room(0.0), t);
}
