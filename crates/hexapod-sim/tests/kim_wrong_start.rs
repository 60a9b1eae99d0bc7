//! Kim, Kim & Ryu's law from a wrong start (`scenarios/kim-hexaslide-wrong-start.toml`):
//! the mass estimates from half and from twice the effective mass reach it
//! and the tracking targets hold; the friction feed-forward of the wrong
//! shape still cuts the reversal peaks; and each cause of a miss, by a run
//! that keeps it: the circle's law does not adapt, a model without gravity
//! fits it as mass.

mod common;

use std::sync::OnceLock;

use common::{find, run_all, shipped, Run};

const SCENARIO: &str = "kim-hexaslide-wrong-start";

fn runs() -> &'static [(String, Run)] {
    static RUNS: OnceLock<Vec<(String, Run)>> = OnceLock::new();
    RUNS.get_or_init(|| run_all(&shipped(SCENARIO)))
}

/// `mass_adaptation.axes[i].key` of a run.
fn axis(run: &Run, i: usize, key: &str) -> f64 {
    run.summary.controller_figures["mass_adaptation"]["axes"][i][key]
        .as_f64()
        .unwrap()
}

fn masses(run: &Run, when: &str) -> Vec<f64> {
    (0..6)
        .map(|i| axis(run, i, &format!("estimate_at_{when}_kg")))
        .collect()
}

fn truths(run: &Run, when: &str) -> Vec<f64> {
    (0..6)
        .map(|i| axis(run, i, &format!("true_at_{when}_kg")))
        .collect()
}

fn m_hat(run: &Run, i: usize) -> Vec<f64> {
    run.records
        .column(&format!("m_hat_leg{}_kg", i + 1))
        .unwrap()
}

/// From half and from twice the effective mass, with the composite least
/// squares and the gravity term: every axis's mass estimate ends within 6 %
/// of the effective mass at the pose the plant has at 22.5 s (the target is
/// 10 %), each estimate has moved at least three quarters of the way from
/// where it started, and the circle's tracking targets hold (3 µm RMS,
/// 25 µm at the reversals, 12 µm on the path by forward kinematics).
#[test]
fn masses_adapt_from_half_and_from_twice_and_the_targets_hold() {
    for (label, start) in [
        ("protected, from half the mass", 0.5),
        ("protected, from twice the mass", 2.0),
    ] {
        let run = find(runs(), label);
        assert!(
            run.outcome.stop.is_none(),
            "{label}: {:?}",
            run.outcome.stop
        );
        let (end, truth) = (masses(run, "end"), truths(run, "end"));
        for i in 0..6 {
            let t = truth[i];
            assert!((80.0..100.0).contains(&t), "{label} axis {i}: truth {t}");
            let err = (end[i] - t) / t;
            assert!(
                err.abs() < 0.06,
                "{label} axis {}: m̂ {} against {t}",
                i + 1,
                end[i]
            );
            let m0 = m_hat(run, i)[0];
            assert!(
                (m0 - start * 89.2554).abs() < 1e-3,
                "{label}: started at {m0}"
            );
            assert!(
                (end[i] - t).abs() < 0.25 * (m0 - t).abs(),
                "{label} axis {}: from {m0} to {} against {t}",
                i + 1,
                end[i]
            );
        }
        let j = run.summary.joint_tracking.as_ref().unwrap();
        assert!(j.rms_m < 3e-6, "{label}: RMS {}", j.rms_m);
        assert!(
            j.reversal_peak_m < 25e-6,
            "{label}: reversal {}",
            j.reversal_peak_m
        );
        let fk = run.summary.fk_path.as_ref().unwrap();
        assert!(
            fk.max_error_to_desired_m < 12e-6,
            "{label}: path {}",
            fk.max_error_to_desired_m
        );
        // the loop is the circle's: same gains whatever the estimates believe
        let d = &run.summary.controller_figures["loop_design"];
        assert!((d["b1_effective_n_s_m"].as_f64().unwrap() - 35702.16).abs() < 1e-6);
    }
}

/// A feed-forward friction of the wrong shape (Stribeck speed half the
/// plant's, force at rest 30 % low, viscous 30 % high) from half the mass:
/// the reversal peak stays under 10 µm, and ĉ learns the viscous
/// coefficient's error, 200 − 285.71 = −85.7 N·s/m, to within 30 N·s/m on
/// every axis.
#[test]
fn the_wrong_shape_feed_forward_still_cuts_the_reversal_peaks() {
    let run = find(runs(), "protected + friction feed-forward, wrong shape");
    assert!(run.outcome.stop.is_none());
    let j = run.summary.joint_tracking.as_ref().unwrap();
    assert!(j.reversal_peak_m < 10e-6, "reversal {}", j.reversal_peak_m);
    assert!(j.rms_m < 3e-6);
    let (end, truth) = (masses(run, "end"), truths(run, "end"));
    for i in 0..6 {
        assert!(
            ((end[i] - truth[i]) / truth[i]).abs() < 0.06,
            "axis {}: {}",
            i + 1,
            end[i]
        );
        let c = run
            .records
            .column(&format!("c_hat_leg{}_n_s_m", i + 1))
            .unwrap();
        let c_end = *c.last().unwrap();
        assert!((c_end + 85.71).abs() < 30.0, "axis {}: ĉ {c_end}", i + 1);
    }
}

/// The cause of the circle's law's miss: from half the mass its tracking
/// error stays inside the boundary layer, so it adapts on under 1 % of the
/// ticks and its masses end within 15 % of where they started — the
/// adapting law of the same loop from the same start ends within 6 %.
#[test]
fn the_circles_law_does_not_adapt_from_a_wrong_start() {
    let run = find(runs(), "protected as on the circle, from half the mass");
    let fraction = run.summary.controller_figures["adaptation"]["fraction_of_ticks"]
        .as_f64()
        .unwrap();
    assert!(fraction < 0.01, "adapted on {fraction}");
    let start = 0.5 * 89.2554;
    for (i, m) in masses(run, "end").iter().enumerate() {
        assert!((m - start).abs() < 0.15 * start, "axis {}: {m}", i + 1);
    }
    let worst = run.summary.controller_figures["mass_adaptation"]["worst_error_at_end"]
        .as_f64()
        .unwrap();
    assert!(worst > 0.4, "{worst}");
}

/// The cause of fitting the wrong mass: along a 20° rail the weight of the
/// links and the platform changes with the pose, in phase with q̈_d on the
/// circle. Without the gravity term least squares takes it for mass: at
/// least four axes end above twice the effective mass (with it, all within
/// 6 %: the first test).
#[test]
fn without_gravity_the_least_squares_fit_gravity_as_mass() {
    let run = find(runs(), "composite without gravity, from half the mass");
    let (end, truth) = (masses(run, "end"), truths(run, "end"));
    let heavy = (0..6).filter(|&i| end[i] > 2.0 * truth[i]).count();
    assert!(heavy >= 4, "{end:?} against {truth:?}");
}
