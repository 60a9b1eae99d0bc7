//! The coordinate search the cueing laws' tunings come from, on a problem
//! whose answer is known: from a start that breaks the limit it first
//! comes inside (even at a worse score), then finds the best tuning the
//! limit allows to within its finest factor.

use hexapod_sim::cueing::tune::{coordinate_search, Evaluation, Judge, Knob};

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
