//! Kim, Kim & Ryu on the HexaSlide (`scenarios/kim-hexaslide-circle.toml`):
//! the targets of the protected law with and without friction feed-forward,
//! the joint PD's miss and its cause, the printed law's drift by its
//! mechanism and its removal, and the protection over a long run.

mod common;

use std::sync::OnceLock;

use common::{find, run_all, run_labelled, shipped, variant, Run};
use hexapod_core::dynamics::{self, FrictionMode};
use hexapod_core::{Pose, TaskVector};
use hexapod_sim::joint_figures::joint_tracking;
use hexapod_sim::Scenario;

const SCENARIO: &str = "kim-hexaslide-circle";

/// The shipped scenario's five runs, run once for every test here.
fn runs() -> &'static [(String, Run)] {
    static RUNS: OnceLock<Vec<(String, Run)>> = OnceLock::new();
    RUNS.get_or_init(|| run_all(&shipped(SCENARIO)))
}

fn joint(run: &Run) -> &hexapod_sim::joint_figures::JointTracking {
    run.summary.joint_tracking.as_ref().unwrap()
}

fn fk(run: &Run) -> &hexapod_sim::joint_figures::FkPath {
    run.summary.fk_path.as_ref().unwrap()
}

/// The estimates `p̂` (`"m"`, `"c"`, `"k"`, `"f"`) of axis `i` (1-based) over the run.
fn estimate(run: &Run, p: &str, i: usize) -> Vec<f64> {
    let unit = match p {
        "m" => "kg",
        "c" => "n_s_m",
        "k" => "n_m",
        _ => "n",
    };
    run.records
        .column(&format!("{p}_hat_leg{i}_{unit}"))
        .unwrap()
}

/// Every run covers the two turns without stopping, sees the 24 reversals
/// of `q̇_d` (six sliders, two per turn each) and meets its targets: the
/// protected law under one count RMS, 25 µm at the reversals and 12 µm on
/// the path by forward kinematics of the readings; with friction feed-forward
/// 10 µm at the reversals, also when the feed-forward's model is 30 % off.
#[test]
fn protected_law_meets_the_targets_and_feed_forward_cuts_the_reversal_peaks() {
    for (label, run) in runs() {
        assert!(
            run.outcome.stop.is_none(),
            "{label}: {:?}",
            run.outcome.stop
        );
        assert_eq!(joint(run).reversals, 24, "{label}");
    }
    let protected = find(runs(), "protected");
    assert!(joint(protected).rms_m <= 3e-6, "{}", joint(protected).rms_m);
    assert!(joint(protected).reversal_peak_m <= 25e-6);
    assert!(fk(protected).max_error_to_desired_m <= 12e-6);
    for label in [
        "protected + friction feed-forward",
        "protected + friction feed-forward, 30 % wrong",
    ] {
        let r = find(runs(), label);
        assert!(
            joint(r).reversal_peak_m <= 10e-6,
            "{label}: {}",
            joint(r).reversal_peak_m
        );
        assert!(joint(r).rms_m <= 3e-6);
    }
    // what the feed-forward buys is at the reversals
    let ff = find(runs(), "protected + friction feed-forward");
    assert!(joint(ff).reversal_peak_m < 0.5 * joint(protected).reversal_peak_m);
    // the pose by forward kinematics is off the true one by what the
    // quantisation of six 4 µm encoders allows, whatever the controller
    for (label, run) in runs() {
        assert!(fk(run).max_error_to_true_m < 6e-6, "{label}");
    }
}

/// The loop is designed as the scenario file's header says: both
/// factors have their double roots, the sampled loop is stable with margin,
/// and the joint PD has the protected loop's own P and D gains.
#[test]
fn loop_design_has_its_double_roots_and_the_joint_pd_its_gains() {
    let protected = find(runs(), "protected");
    let d = &protected.summary.controller_figures["loop_design"];
    let num = |k: &str| d[k].as_f64().unwrap();
    for (key, root) in [
        ("error_poles_rad_s", -40.0),
        ("sliding_poles_rad_s", -200.0),
    ] {
        for r in d[key].as_array().unwrap() {
            assert!((r[0].as_f64().unwrap() - root).abs() < 1e-6, "{key}");
            assert!(r[1].as_f64().unwrap().abs() < 1e-6);
        }
    }
    let disc = &d["discrete"];
    assert!(disc["phase_margin_deg"].as_f64().unwrap() > 30.0, "{disc}");
    assert!(disc["gain_margin_db"].as_f64().unwrap() > 6.0, "{disc}");
    let (m, a1, a0) = (num("nominal_mass_kg"), num("a1_per_s"), num("a0_per_s2"));
    let (b1e, b2) = (num("b1_effective_n_s_m"), num("b2_n_m"));
    let p = m * a0 + b1e * a1 + b2;
    let dd = m * a1 + b1e;
    let s = shipped(SCENARIO);
    let pd = s
        .controllers
        .iter()
        .find(|e| e.label == "joint PD")
        .unwrap();
    let text = format!("{:?}", pd.config);
    let gain = |key: &str| -> f64 {
        let at = text.find(key).unwrap() + key.len() + 2;
        text[at..]
            .split([',', ' ', '}'])
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    assert!((gain("stiffness_n_m") - p).abs() < 1e-4 * p, "P {p}");
    assert!((gain("damping_n_s_m") - dd).abs() < 1e-4 * dd, "D {dd}");
}

/// The joint PD misses the RMS target by what it lacks: with no integral
/// action its error is the force the slider needs — gravity, Coulomb and
/// viscous friction, inertia, along the reference — over its stiffness.
/// That prediction, from the plant's inverse dynamics alone, explains most
/// of the error; the protected law, with the same P and D, does not have it.
#[test]
fn joint_pd_misses_by_the_force_it_needs_over_its_stiffness() {
    let pd = find(runs(), "joint PD");
    assert!(joint(pd).rms_m > 3.0 * 3e-6, "{}", joint(pd).rms_m);
    let s = shipped(SCENARIO);
    let model = &s.model;
    let kp = 6.5692e6;
    let t = pd.records.column("time_s").unwrap();
    let mut data = model.make_data();
    let (mut residual, mut total) = (0.0, 0.0);
    for k in (0..t.len())
        .filter(|&k| t[k] >= 2.5 && t[k] < 22.5)
        .step_by(10)
    {
        let (x, xd, xdd) = s.trajectory.evaluate(t[k]);
        let pose = Pose::from_coordinates(&x);
        let r = hexapod_control::Reference::from_coordinates(model, &mut data, t[k], &x, &xd, &xdd)
            .unwrap();
        let need = *dynamics::inverse(
            model,
            &mut data,
            &pose,
            &r.twist,
            &r.accel,
            &TaskVector::zeros(),
            FrictionMode::Included,
        )
        .unwrap();
        for i in 1..=6 {
            let q = pd.records.column(&format!("q_leg{i}_m")).unwrap()[k];
            let e = q - r.q_m[i - 1];
            let predicted = -need[i - 1] / kp;
            residual += (e - predicted).powi(2);
            total += e * e;
        }
    }
    let explained = 1.0 - residual / total;
    assert!(
        explained > 0.8,
        "the needed force over Kp explains {explained:.3} of the error"
    );
}

/// The printed law drifts by its mechanism. Over the first 10 s `m̂` rises
/// on every axis by half the nominal mass or more, nine tenths of it from
/// the `+γ a1 s ė` inside `−γ s q̈_r` (whatever else moves `m̂` averages
/// out); by 25 s the estimates have run away and the tracking with them.
/// The same law and gain with the regressor from the reference (which has
/// no `ė`) keeps `m̂` where it was and tracks within the protected targets.
#[test]
fn printed_law_drifts_by_its_a1_edot_term_and_the_desired_regressor_removes_it() {
    let early = variant(SCENARIO, "to_s = 22.5", "to_s = 10.0");
    let early = Scenario {
        duration_s: 10.0,
        ..early
    };
    let run = run_labelled(&early, "paper's law");
    let drift = &run.summary.controller_figures["mass_drift"];
    let numbers = |k: &str| -> Vec<f64> { serde_json::from_value(drift[k].clone()).unwrap() };
    let (change, from_edot) = (
        numbers("mass_estimate_change_kg"),
        numbers("from_a1_s_edot_kg"),
    );
    let nominal = run.summary.controller_figures["loop_design"]["nominal_mass_kg"]
        .as_f64()
        .unwrap();
    for i in 0..6 {
        assert!(
            change[i] > 0.5 * nominal,
            "axis {i}: m̂ rose by {} kg",
            change[i]
        );
        assert!(
            from_edot[i] > 0.9 * change[i],
            "axis {i}: {} of {}",
            from_edot[i],
            change[i]
        );
    }

    let paper = find(runs(), "paper's law");
    for i in 1..=6 {
        let m = estimate(paper, "m", i);
        assert!(
            m[m.len() - 1] > 10.0 * nominal,
            "axis {i}: m̂ ends at {}",
            m[m.len() - 1]
        );
    }
    assert!(joint(paper).rms_m > 10.0 * 3e-6);

    let fixed = variant(
        SCENARIO,
        "regressor = \"measured\"",
        "regressor = \"desired\"",
    );
    let run = run_labelled(&fixed, "paper's law");
    for i in 1..=6 {
        let m = estimate(&run, "m", i);
        let moved = m.iter().map(|x| (x - m[0]).abs()).fold(0.0, f64::max);
        assert!(moved < 10.0, "axis {i}: m̂ moved {moved} kg");
    }
    assert!(joint(&run).rms_m <= 3e-6 && joint(&run).reversal_peak_m <= 25e-6);
}

/// The protection over 60 s: every estimate stays inside its bounds on
/// every tick, `m̂` settles (it moves less than 10 kg over the last 40 s),
/// and the tracking of the last 20 s is as good as that of the first turns.
#[test]
fn protected_estimates_stay_bounded_and_do_not_drift_over_60_s() {
    let long = variant(SCENARIO, "duration_s = 25.0", "duration_s = 60.0");
    let run = run_labelled(&long, "protected");
    assert!(run.outcome.stop.is_none());
    let t = run.records.column("time_s").unwrap();
    for i in 1..=6 {
        for (p, lo, hi) in [
            ("m", 40.0, 160.0),
            ("c", 0.0, 1000.0),
            ("k", -1000.0, 1000.0),
            ("f", 0.0, 150.0),
        ] {
            let v = estimate(&run, p, i);
            assert!(v.iter().all(|x| (lo..=hi).contains(x)), "{p} leg {i}");
        }
        let m = estimate(&run, "m", i);
        let late: Vec<f64> = (0..t.len())
            .filter(|&k| t[k] >= 20.0)
            .map(|k| m[k])
            .collect();
        let (lo, hi) = late
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(*x), b.max(*x)));
        assert!(hi - lo < 10.0, "m̂ leg {i} moved {} kg after 20 s", hi - lo);
    }
    let end = joint_tracking(&run.records, (40.0, 60.0)).unwrap();
    assert!(end.rms_m <= 3e-6 && end.reversal_peak_m <= 25e-6, "{end:?}");
}
