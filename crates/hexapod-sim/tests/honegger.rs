//! Honegger, Codourey & Burdet on the Hexaglide: the step-wise learning of
//! the adaptive feed-forward controller reaches the effective truth within
//! 0.5 % with the parameters the machine needs, and what the paper's twelve,
//! the lookahead and the whitened gain each contribute.

mod common;

use common::{find, run_all, shipped, Run};

/// The relative error of every learned parameter, by name.
fn errors(run: &Run) -> Vec<(String, f64)> {
    run.summary
        .parameters
        .as_ref()
        .unwrap()
        .iter()
        .map(|p| {
            let (t, e) = (p.truth.unwrap(), p.estimate);
            (p.name.clone(), (e - t) / t)
        })
        .collect()
}

fn worst(run: &Run) -> f64 {
    errors(run).iter().map(|(_, e)| e.abs()).fold(0.0, f64::max)
}

fn error_of(run: &Run, name: &str) -> f64 {
    errors(run).into_iter().find(|(n, _)| n == name).unwrap().1
}

fn learning(run: &Run, key: &str) -> f64 {
    run.summary.controller_figures["learning"][key]
        .as_f64()
        .unwrap()
}

/// With the thirteen on the lumped bars and the fourteen on the uniform
/// ones every parameter ends within 0.5 % of the effective truth, despite
/// the 1 µm encoders and the 1 ms drive lag; the run that lacks the
/// machine's extra parameter is off by several per cent in the platform's
/// mass and first moments. Learning takes the tracking from hundreds of µm
/// under PD alone to tens.
#[test]
fn step_wise_learning_reaches_the_truth_with_the_parameters_the_machine_needs() {
    let lumped = run_all(&shipped("honegger-hexaglide-learning"));
    let rigid = run_all(&shipped("honegger-hexaglide-learning-rigid"));
    for (runs, good, short, missing) in [
        (&lumped, "13 parameters", "paper's 12 parameters", "m7"),
        (&rigid, "14 parameters", "13 parameters", "m7_ry"),
    ] {
        for (label, r) in runs.iter() {
            assert!(r.outcome.stop.is_none(), "{label}: {:?}", r.outcome.stop);
        }
        let g = find(runs, good);
        assert!(worst(g) < 0.005, "{good}: {:?}", errors(g));
        let s = find(runs, short);
        assert!(
            error_of(s, missing).abs() > 0.05,
            "{short}: {:?}",
            errors(s)
        );
        assert!(learning(g, "tracking_rms_before_m") > 300e-6);
        assert!(learning(g, "tracking_rms_after_m") < 100e-6);
    }
}

/// On the machine of the paper's Table 1 (massless bars, a symmetric
/// platform: `models/hexaglide-paper.toml`) the paper's own twelve
/// parameters are learned within 0.5 % from zero, on the same plant and
/// programme, each estimate moving to its truth in its own phase and
/// standing still before it; the same law on hexapod's asymmetric
/// Hexaglide misses the platform's mass by several per cent (the test
/// above), so the difference is the machine the form fits.
#[test]
fn the_papers_twelve_parameters_learn_the_papers_own_machine() {
    let runs = run_all(&shipped("honegger-hexaglide-paper-machine"));
    let r = find(&runs, "paper's 12 parameters");
    assert!(r.outcome.stop.is_none(), "{:?}", r.outcome.stop);
    assert!(worst(r) < 0.005, "{:?}", errors(r));
    let names: Vec<String> = errors(r).into_iter().map(|(n, _)| n).collect();
    assert_eq!(
        names,
        ["m_s", "b1", "b2", "b3", "b4", "b5", "b6", "m7", "m7_rz", "I7xx", "I7yy", "I7zz"]
    );
    // phase by phase: zero before its phase, within 2 % at its end
    let t = r.records.column("time_s").unwrap();
    let at = |name: &str, time: f64| {
        let k = t.iter().position(|&x| x >= time).unwrap();
        r.records.column(&format!("{name}_hat")).unwrap()[k]
    };
    let truth = |name: &str| {
        r.summary
            .parameters
            .as_ref()
            .unwrap()
            .iter()
            .find(|p| p.name == name)
            .unwrap()
            .truth
            .unwrap()
    };
    for (name, start, end) in [
        ("m7", 6.0, 26.0),
        ("m7_rz", 6.0, 26.0),
        ("I7xx", 26.0, 32.0),
        ("I7yy", 32.0, 38.0),
        ("I7zz", 38.0, 44.0),
    ] {
        assert_eq!(at(name, start - 0.01), 0.0, "{name} before its phase");
        let e = (at(name, end - 0.01) - truth(name)) / truth(name);
        assert!(e.abs() < 0.02, "{name} at its phase's end: {e}");
    }
    assert!(learning(r, "tracking_rms_before_m") > 300e-6);
    assert!(learning(r, "tracking_rms_after_m") < 100e-6);
}

/// On ideal encoders the learning is cleaner still and the learned
/// feed-forward tracks within a few µm: the tens of µm of the shipped plant
/// are the backward-difference rate of the 1 µm encoder acting through Kd.
#[test]
fn ideal_encoders_learn_to_a_few_micrometres() {
    let runs = run_all(&shipped("honegger-hexaglide-ideal-encoders"));
    let g = find(&runs, "13 parameters");
    assert!(worst(g) < 0.003, "{:?}", errors(g));
    assert!(learning(g, "tracking_rms_after_m") < 10e-6);
}

/// Each of the law's needs, left out: without the lookahead the friction
/// estimates land several per cent off (the lag shifts the force the
/// sign(q̇_d) column stands for); with the gain shaped per parameter rather
/// than whitened, the correlated first moment m7·r_y ends off by a per cent
/// or more; with one scalar gain (a third of the one that diverges) the
/// Coulomb forces are still far from learned when their phase ends.
#[test]
fn each_need_of_the_law_shows_when_left_out() {
    let runs = run_all(&shipped("honegger-hexaglide-ablations"));
    let full = find(&runs, "13 parameters");
    assert!(worst(full) < 0.005);
    let no_lookahead = find(&runs, "13 parameters, no lookahead");
    let friction = (1..=6)
        .map(|i| error_of(no_lookahead, &format!("b{i}")).abs())
        .fold(0.0, f64::max);
    assert!(friction > 0.03, "{friction}");
    let diagonal = find(&runs, "13 parameters, per-parameter gains");
    assert!(
        error_of(diagonal, "m7_ry").abs() > 0.01,
        "{:?}",
        errors(diagonal)
    );
    let scalar = find(&runs, "13 parameters, one scalar gain");
    assert!(error_of(scalar, "b1").abs() > 0.3, "{:?}", errors(scalar));
}

/// A drive lag nobody told the controller (0.5 ms and 2 ms where its
/// lookahead is set for 1 ms): learning the feed-forward's timing with the
/// Coulomb forces finds the lag within 5 % and takes the worst parameter
/// error from several per cent to about half a per cent; the same run
/// without it lands the Coulomb forces off the way the wrong lookahead
/// predicts (a lookahead too long makes the feed-forward's friction switch
/// early, which the learning pays for with friction too high; too short,
/// too low).
#[test]
fn a_lag_nobody_told_is_learned_from_the_data() {
    for (file, lag, friction_sign) in [
        ("honegger-hexaglide-lag-0.5ms", 0.0005, 1.0),
        ("honegger-hexaglide-lag-2ms", 0.002, -1.0),
    ] {
        let runs = run_all(&shipped(file));
        let told = find(&runs, "13 parameters, lag not told");
        assert!(
            told.outcome.stop.is_none(),
            "{file}: {:?}",
            told.outcome.stop
        );
        let found = learning(told, "lag_found_s");
        assert!((found - lag).abs() < 0.05 * lag, "{file}: found {found} s");
        // every parameter but the yaw inertia within 0.5 %; that one is
        // still converging when its phase stops learning (docs/papers.md)
        for (name, e) in errors(told) {
            let bound = if name == "I7zz" { 0.006 } else { 0.005 };
            assert!(e.abs() < bound, "{file}: {name} {e}");
        }
        let blind = find(&runs, "13 parameters, lag not told or learned");
        assert!(worst(blind) > 0.015, "{file}: {:?}", errors(blind));
        for i in 1..=6 {
            let e = error_of(blind, &format!("b{i}"));
            assert!(e * friction_sign > 0.005, "{file}: b{i} {e}");
        }
        assert!(worst(told) < worst(blind) / 3.0);
    }
}
