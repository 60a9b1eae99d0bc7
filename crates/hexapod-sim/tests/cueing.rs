//! Cueing end to end without the platform: a recorded CSV of the vehicle's
//! motion read and interpolated, the classical washout's cue, what the
//! platform delivers at the head, and the judgement's figures on cases
//! whose answers are known (a perfect cue, a delayed one, a reversed one).

use hexapod_cueing::judge::{delivered, judge};
use hexapod_cueing::perception::G_M_S2;
use hexapod_cueing::signal::{Signal, SignalError, VehicleMotion};
use hexapod_cueing::washout::{ClassicalWashout, WashoutParams};
use nalgebra::Vector3;

mod common;

fn data(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/cueing")
        .join(name)
}

#[test]
fn a_recorded_csv_is_read_interpolated_and_cued() {
    let s = Signal::read_csv(&data("surge-and-yaw-100hz.csv")).unwrap();
    // between samples, linear; the step at 1 s, the yaw rate from 2 s
    assert_eq!(s.at(0.5).force_m_s2, Vector3::new(0.0, 0.0, G_M_S2));
    assert!((s.at(0.995).force_m_s2.x - 0.5).abs() < 1e-12);
    assert!((s.at(3.0).rate_rad_s.z - 5f64.to_radians()).abs() < 1e-9);
    assert_eq!(s.at(100.0), s.at(8.0));
    let h = 0.01;
    let mut w = ClassicalWashout::new(WashoutParams::default(), h);
    let (mut vehicle, mut platform) = (Vec::new(), Vec::new());
    let mut tilt_rate: f64 = 0.0;
    for k in 0..800 {
        let m = s.at(k as f64 * h);
        let cue = w.step(&m.force_m_s2, &m.rate_rad_s);
        tilt_rate = tilt_rate.max(cue.tilt_rate_rad_s[1].abs());
        vehicle.push(m);
        platform.push(delivered(&cue));
    }
    let j = judge(h, &vehicle, &platform);
    // the washout follows the onset with the same sign: well correlated, no false cue at the onset
    assert!(j.correlation > 0.5, "{j:?}");
    assert!(tilt_rate <= 3f64.to_radians() + 1e-12);
    assert!(j.perceived_force_rms_error_m_s2 > 0.0);
}

#[test]
fn bad_csv_files_name_the_line_and_what_was_expected() {
    let msg = |name: &str| match Signal::read_csv(&data(name)) {
        Err(e @ SignalError::Line { .. }) => e.to_string(),
        other => panic!("{name}: {other:?}"),
    };
    let m = msg("bad-gap.csv");
    assert!(m.contains("line 3") && m.contains("50 Hz or faster"), "{m}");
    let m = msg("bad-value.csv");
    assert!(
        m.contains("line 3") && m.contains("expected a finite number"),
        "{m}"
    );
    // a value past its unit's plausible range: its row and its column
    let m = msg("bad-implausible.csv");
    assert!(
        m.contains("line 4") && m.contains("column 3 (`f_y`) = 3e5") && m.contains("1e4 m/s²"),
        "{m}"
    );
    let m = msg("bad-header.csv");
    assert!(
        m.contains("line 1") && m.contains("time,f_x,f_y,f_z,omega_x,omega_y,omega_z"),
        "{m}"
    );
    assert!(matches!(
        Signal::read_csv(&data("none.csv")),
        Err(SignalError::Io { .. })
    ));
}

fn surge(t: f64) -> VehicleMotion {
    let mut m = VehicleMotion::rest();
    m.force_m_s2.x = (0.8 * t).sin() + 0.5 * (2.1 * t).sin();
    m.rate_rad_s.y = 0.05 * (1.3 * t).sin();
    m
}

#[test]
fn a_perfect_cue_is_judged_perfect() {
    let h = 0.01;
    let v: Vec<_> = (0..3000).map(|k| surge(k as f64 * h)).collect();
    let j = judge(h, &v, &v);
    assert_eq!(j.perceived_force_rms_error_m_s2, 0.0);
    assert_eq!(j.perceived_rate_rms_error_rad_s, 0.0);
    assert!((j.correlation - 1.0).abs() < 1e-12);
    assert_eq!((j.delay_s, j.false_cue_time_s), (0.0, 0.0));
}

#[test]
fn a_delayed_cue_is_judged_late_and_a_reversed_one_false() {
    let h = 0.01;
    // at rest until 2 s, then the surge; the same 0.25 s later: the
    // perceptions are the same shifted, and so is their onset
    let from = |t0: f64| -> Vec<VehicleMotion> {
        (0..3000)
            .map(|k| {
                let t = k as f64 * h;
                if t < t0 {
                    VehicleMotion::rest()
                } else {
                    surge(t - t0)
                }
            })
            .collect()
    };
    let (v, late) = (from(2.0), from(2.25));
    let j = judge(h, &v, &late);
    assert!((j.delay_s - 0.25).abs() <= h + 1e-12, "{j:?}");
    assert!(j.perceived_force_rms_error_m_s2 > 0.01);
    let v: Vec<_> = (0..3000).map(|k| surge(k as f64 * h)).collect();
    // the surge reversed for 2 s: the perception points the wrong way for
    // about as long, beyond the otoliths' lag
    let reversed: Vec<_> = (0..3000)
        .map(|k| {
            let t = k as f64 * h;
            let mut m = surge(t);
            if (10.0..12.0).contains(&t) {
                m.force_m_s2.x = -m.force_m_s2.x;
            }
            m
        })
        .collect();
    let j = judge(h, &v, &reversed);
    assert!(
        j.false_cue_time_s > 0.5 && j.false_cue_time_s < 3.0,
        "{j:?}"
    );
}

/// What the platform delivers for a static tilt is gravity in its frame:
/// pitch nose up (negative about y) gives a forward specific force.
#[test]
fn a_tilt_delivers_gravity_along_the_platform() {
    let mut cue = hexapod_cueing::cue::Cue::default();
    cue.rpy_rad.y = -0.1;
    let m = delivered(&cue);
    assert!((m.force_m_s2.x - G_M_S2 * 0.1f64.sin()).abs() < 1e-12);
    assert!((m.force_m_s2.z - G_M_S2 * 0.1f64.cos()).abs() < 1e-12);
    cue.rpy_rate_rad_s = Vector3::new(0.0, 0.0, 0.2);
    assert!(
        (delivered(&cue).rate_rad_s - Vector3::new(0.2 * 0.1f64.sin(), 0.0, 0.2 * 0.1f64.cos()))
            .norm()
            < 1e-12
    );
}

const STEP: &str = r#"
model = "../models/flight-sim-6-3.toml"
duration_s = 12.0

[cueing]
law = "classical washout"

[cueing.signal]
kind = "step"
amplitude_m_s2 = 1.0
start_s = 1.0

[controller]
kind = "computed-torque"
label = "classical washout"
natural_frequency_hz = 15.0
"#;

/// A `[cueing]` scenario through computed torque and the plant: the
/// summary's `"cueing"` figures, from the plant's true motion, equal those of
/// the law's own cue judged offline to the tracking's accuracy, and every
/// figure is there.
#[test]
fn a_cueing_scenario_is_judged_from_the_plants_motion() {
    let s = common::inline(STEP);
    let c = &s.cueings[0];
    let run = common::run_labelled(&s, "classical washout");
    assert!(run.summary.stopped.is_none());
    assert!(run.summary.tracking.max_position_error_m < 1e-6);
    let f = common::cueing(&run);
    // the law's cue judged without the platform
    let h = 1.0 / c.rate_hz;
    let tuning = c
        .config
        .as_any()
        .downcast_ref::<hexapod_cueing::washout::ClassicalConfig>()
        .expect("the classical washout's settings")
        .washout;
    let mut law = ClassicalWashout::new(tuning, h);
    let (mut vehicle, mut platform) = (Vec::new(), Vec::new());
    for k in 0..(12.0 / h) as usize {
        let m = c.signal.at(k as f64 * h);
        let cue = law.step(&m.force_m_s2, &m.rate_rad_s);
        if k >= 1 {
            vehicle.push(m);
            platform.push(delivered(&cue));
        }
    }
    let offline = judge(h, &vehicle, &platform);
    let rms = f.judgement.perceived_force_rms_error_m_s2;
    assert!(
        (rms - offline.perceived_force_rms_error_m_s2).abs() < 2e-3 * rms,
        "{rms} vs {offline:?}"
    );
    assert!((f.judgement.correlation - offline.correlation).abs() < 1e-3);
    assert!(f.tilt_rate_max_rad_s <= 3f64.to_radians() + 1e-12);
    assert!(f.leg_margin_min_m > 0.01);
    for (key, value) in [
        (
            "perceived_force_peak_error_m_s2",
            f.judgement.perceived_force_peak_error_m_s2,
        ),
        (
            "perceived_rate_rms_error_rad_s",
            f.judgement.perceived_rate_rms_error_rad_s,
        ),
        ("delay_s", f.judgement.delay_s),
        ("false_cue_time_s", f.judgement.false_cue_time_s),
        ("solve_time_p99_s", f.solve_time_p99_s.unwrap_or(f64::NAN)),
        ("solve_time_max_s", f.solve_time_max_s.unwrap_or(f64::NAN)),
    ] {
        assert!(value.is_finite(), "{key}");
    }
}

#[test]
fn cueing_tables_are_checked() {
    let bad = |from: &str, to: &str| {
        let text = STEP.replace(from, to);
        hexapod_sim::Scenario::from_toml_str(&text, common::scenario_path("inline-test.toml"))
            .unwrap_err()
            .to_string()
    };
    let e = bad("law = \"classical washout\"", "law = \"magic\"");
    assert!(
        e.contains("key `cueing.law`") && e.contains("\"classical washout\""),
        "{e}"
    );
    let e = bad("amplitude_m_s2 = 1.0\n", "");
    assert!(
        e.contains("cueing.signal.amplitude_m_s2") && e.contains("missing"),
        "{e}"
    );
    let e = bad(
        "[cueing]",
        "[[trajectory.sine]]\namplitude = [0.1, 0, 0, 0, 0, 0]\nperiod_s = 1.0\n\n[cueing]",
    );
    assert!(
        e.contains("either a [trajectory] or a [cueing] table"),
        "{e}"
    );
    let e = bad("kind = \"step\"", "kind = \"ramp\"");
    assert!(
        e.contains("cueing.signal.kind") && e.contains("\"trapezoid\""),
        "{e}"
    );
}

/// The named signals' physics: a coordinated turn has no lateral force and
/// `g/cos φ` vertically; the take-off's climb gives `g·sin 9°` more surge
/// than its acceleration; braking ends at standstill (20 m/s lost); the lane
/// change returns to its lane (its lateral velocity and displacement end at
/// zero).
#[test]
fn the_named_signals_obey_their_physics() {
    let turn = Signal::CoordinatedTurn { at_s: 0.0 };
    let held = turn.at(8.0);
    assert!(held.force_m_s2.y.abs() < 1e-12);
    assert!((held.force_m_s2.z - G_M_S2 / 45f64.to_radians().cos()).abs() < 1e-9);
    // its rate is about the vertical: no component along the banked wings' horizontal
    let w = held.rate_rad_s;
    let bank = 45f64.to_radians();
    assert!((w.y * bank.cos() - w.z * bank.sin()).abs() < 1e-12 && w.norm() > 0.05);
    let climb = Signal::Takeoff { at_s: 0.0 }.at(20.0);
    assert!((climb.force_m_s2.x - (1.0 + G_M_S2 * 9f64.to_radians().sin())).abs() < 1e-9);
    let h = 1e-3;
    let brake = Signal::Braking { at_s: 1.0 };
    let lost: f64 = (0..10_000)
        .map(|k| -brake.at(k as f64 * h).force_m_s2.x * h)
        .sum();
    assert!((lost - 20.0).abs() < 0.01, "{lost}");
    let lane = Signal::LaneChange { at_s: 0.5 };
    let (mut v, mut y) = (0.0, 0.0);
    for k in 0..10_000 {
        v += lane.at(k as f64 * h).force_m_s2.y * h;
        y += v * h;
    }
    assert!(v.abs() < 1e-6 && y.abs() < 0.01, "{v} {y}");
}

/// The washout's default is the searched tuning: on the shipped signals it
/// does better than the textbook start by the search's objective and keeps
/// every leg 10 mm inside its stroke.
#[test]
fn the_default_washout_is_the_searched_tuning() {
    use hexapod_cueing::evaluate::evaluate;
    use hexapod_sim::scenario::shipped_cases;
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut scenarios = Vec::new();
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        let n = p.file_name().unwrap().to_str().unwrap().to_string();
        if n.starts_with("cueing-") && n.ends_with(".toml") {
            scenarios.push(hexapod_sim::Scenario::load(&p).unwrap());
        }
    }
    assert_eq!(scenarios.len(), 11);
    let cases = shipped_cases(&scenarios);
    let model = &scenarios[0].model;
    let tuned = evaluate(model, &WashoutParams::default(), 100.0, &cases);
    let start = evaluate(model, &hexapod_cueing::washout::TEXTBOOK, 100.0, &cases);
    assert!(
        tuned.objective < start.objective,
        "{} vs {}",
        tuned.objective,
        start.objective
    );
    assert!(
        tuned.leg_margin_min_m >= 0.010,
        "{}",
        tuned.leg_margin_min_m
    );
}

const TWO_LAWS: &str = r#"
model = "../models/flight-sim-6-3.toml"
duration_s = 3.0

[[cueing]]
law = "classical washout"

[cueing.signal]
kind = "step"
amplitude_m_s2 = 1.0
start_s = 0.5

[[cueing]]
law = "mpc"

[cueing.signal]
kind = "step"
amplitude_m_s2 = 1.0
start_s = 0.5

[cueing.mpc]
time_budget_s = 10.0

[controller]
kind = "computed-torque"
natural_frequency_hz = 15.0
"#;

/// A scenario listing two laws runs each, labelled by its law, the MPC
/// stepped in its run's loop; its summary counts its fall-backs and times
/// its solves, and the two runs' cues differ.
#[test]
fn each_cueing_table_is_a_run_labelled_by_its_law() {
    let s = common::inline(TWO_LAWS);
    let labels: Vec<&str> = s.controllers.iter().map(|e| e.label.as_str()).collect();
    assert_eq!(labels, ["classical washout", "mpc"]);
    let laws: Vec<&str> = s
        .controllers
        .iter()
        .map(|e| e.cueing.as_ref().unwrap().law)
        .collect();
    assert_eq!(laws, ["classical washout", "mpc"]);
    let runs = common::run_all(&s);
    let (w, m) = (
        common::find(&runs, "classical washout"),
        common::find(&runs, "mpc"),
    );
    // a step of the law for every knot of the 3 s at 100 Hz, 0 to 300
    let log = m.outcome.cueing.as_ref().unwrap();
    assert_eq!((log.step_times_s.len(), log.fallbacks), (301, 0));
    assert!(w.summary.stopped.is_none() && m.summary.stopped.is_none());
    assert_eq!(common::cueing(m).fallbacks, 0);
    assert!(common::cueing(m).solve_time_max_s.is_some_and(|t| t > 0.0));
    let delay = |r: &common::Run| common::cueing(r).judgement.delay_s;
    assert!(delay(m) < delay(w), "{} vs {}", delay(m), delay(w));
}

/// The clairvoyant reference runs as a law of a scenario: through the
/// plant like the others, its cue nearer the vehicle's than the washout's,
/// its planning counted as its first step's time.
#[test]
fn the_clairvoyant_reference_runs_as_a_scenario_law() {
    let text = TWO_LAWS
        .replace("law = \"mpc\"", "law = \"clairvoyant\"")
        .replace("[cueing.mpc]\ntime_budget_s = 10.0\n", "");
    let s = hexapod_sim::Scenario::from_toml_str(&text, common::scenario_path("inline-test.toml"))
        .unwrap();
    let runs = common::run_all(&s);
    let (w, c) = (
        common::find(&runs, "classical washout"),
        common::find(&runs, "clairvoyant"),
    );
    assert!(c.summary.stopped.is_none());
    let rms = |r: &common::Run| common::cueing(r).judgement.perceived_force_rms_error_m_s2;
    assert!(rms(c) < 0.8 * rms(w), "{} vs {}", rms(c), rms(w));
    // the plan (of 3 s) takes longer than any step of playing it back
    let log = c.outcome.cueing.as_ref().unwrap();
    let (first, rest) = log.step_times_s.split_first().unwrap();
    assert!(rest.iter().all(|t| t < first), "{first} s planning");
    assert!(common::cueing(c).leg_margin_min_m > 0.010);
}

/// A second table's mistakes name it: `cueing[1]`.
#[test]
fn a_bad_second_cueing_table_is_named() {
    let text = TWO_LAWS.replace("law = \"mpc\"", "law = \"magic\"");
    let e = hexapod_sim::Scenario::from_toml_str(&text, common::scenario_path("inline-test.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("cueing[1].law") && e.contains("\"mpc\"") && e.contains("\"clairvoyant\""),
        "{e}"
    );
    let text = TWO_LAWS.replace("time_budget_s = 10.0", "blocks = 40");
    let e = hexapod_sim::Scenario::from_toml_str(&text, common::scenario_path("inline-test.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("cueing[1].mpc.blocks"), "{e}");
    // the prediction's keys: read, and checked
    for (key, value) in [
        ("jump_jerk_m_s3", "0.0"),
        ("steady_hold_s", "-1.0"),
        ("trend_horizon_s", "nan"),
        ("false_cue_weight", "-1.0"),
        ("oscillation_memory_s", "-0.5"),
        ("oscillation_fit", "0.0"),
    ] {
        let text = TWO_LAWS.replace("time_budget_s = 10.0", &format!("{key} = {value}"));
        let e =
            hexapod_sim::Scenario::from_toml_str(&text, common::scenario_path("inline-test.toml"))
                .unwrap_err()
                .to_string();
        assert!(e.contains(&format!("cueing[1].mpc.{key}")), "{e}");
    }
    let text = TWO_LAWS.replace(
        "time_budget_s = 10.0",
        "time_budget_s = 10.0\ntrend_horizon_s = 0.5\nstale_plan_s = 0.1\nfalse_cue_weight = 0\noscillation_memory_s = 2.5",
    );
    let s = hexapod_sim::Scenario::from_toml_str(&text, common::scenario_path("inline-test.toml"))
        .expect("the prediction's and the fall-back's keys are read");
    let mpc = s.cueings[1]
        .config
        .as_any()
        .downcast_ref::<hexapod_cueing::mpc::MpcConfig>()
        .expect("the MPC's tuning")
        .mpc;
    assert_eq!(
        (
            mpc.prediction.trend_horizon_s,
            mpc.stale_plan_s,
            mpc.false_cue_weight,
            mpc.prediction.oscillation_memory_s
        ),
        (0.5, 0.1, 0.0, 2.5)
    );
    let text = TWO_LAWS.replace("law = \"mpc\"", "law = \"mpc\"\nhead_m = [9.0, 0.0, 0.0]");
    let e = hexapod_sim::Scenario::from_toml_str(&text, common::scenario_path("inline-test.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("cueing[1].head_m") && e.contains("3 m"), "{e}");
    // a law's table under another law is no key of that law's
    let text = TWO_LAWS.replace("law = \"mpc\"", "law = \"classical washout\"");
    let e = hexapod_sim::Scenario::from_toml_str(&text, common::scenario_path("inline-test.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("cueing[1].mpc") && e.contains("unknown field"),
        "{e}"
    );
    let text = text.replace("[cueing.mpc]\ntime_budget_s = 10.0\n", "");
    let e = hexapod_sim::Scenario::from_toml_str(&text, common::scenario_path("inline-test.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("cueing[1].label"), "{e}");
}

/// OSQP does not hold the false-cue price: a scenario that asks for both
/// is refused by name, and runs with the price off.
#[cfg(feature = "osqp")]
#[test]
fn osqp_is_refused_with_false_cues_priced() {
    let text = TWO_LAWS.replace("time_budget_s = 10.0", "solver = \"osqp\"");
    let e = hexapod_sim::Scenario::from_toml_str(&text, common::scenario_path("inline-test.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("cueing[1].mpc.false_cue_weight"), "{e}");
    let text = TWO_LAWS.replace(
        "time_budget_s = 10.0",
        "solver = \"osqp\"\nfalse_cue_weight = 0",
    );
    hexapod_sim::Scenario::from_toml_str(&text, common::scenario_path("inline-test.toml"))
        .expect("OSQP without the false-cue price");
}

/// The law stepped in the loop, one of its steps ahead of the loop's time,
/// makes exactly the knots it makes stepped on its own over the whole run
/// (each cue through the safety layer), and the reference the controller
/// followed is those knots joined: the loop asks nothing of the law that an
/// open-loop plan would not give.
#[test]
fn the_law_in_the_loop_makes_the_knots_it_makes_on_its_own() {
    use hexapod_cueing::safety::{SafetyLayer, SAFETY_MARGIN_M};
    let s = common::inline(STEP);
    let spec = &s.cueings[0];
    let run = common::run_labelled(&s, "classical washout");
    let log = run.outcome.cueing.as_ref().unwrap();
    let (mut law, _) = hexapod_sim::reference::build_law(spec, &s.model, s.duration_s).unwrap();
    let h = 1.0 / spec.rate_hz;
    let mut guard = SafetyLayer::new(&s.model, SAFETY_MARGIN_M, h).unwrap();
    let mut data = s.model.make_data();
    let steps = (s.duration_s * spec.rate_hz).ceil() as usize;
    assert_eq!(log.knots.len(), steps + 1);
    for (k, knot) in log.knots.iter().enumerate() {
        let m = spec.signal.at(k as f64 * h);
        let mut cue = law.cue(&m.force_m_s2, &m.rate_rad_s);
        if let Some(limited) = guard.apply(&s.model, &mut data, &cue) {
            cue = limited;
        }
        assert_eq!(knot[0].fixed_rows::<3>(0), cue.position_m, "knot {k}");
        assert_eq!(knot[0].fixed_rows::<3>(3), cue.rpy_rad, "knot {k}");
        assert_eq!(knot[1].fixed_rows::<3>(0), cue.velocity_m_s, "knot {k}");
        assert_eq!(
            knot[2].fixed_rows::<3>(0),
            cue.acceleration_m_s2,
            "knot {k}"
        );
    }
    // the recorded reference is the knots' trajectory at every tick
    let reference = log.trajectory();
    let t = run.records.column("time_s").unwrap();
    let x = run.records.column("ref_x_m").unwrap();
    for k in (0..t.len()).step_by(37) {
        assert_eq!(x[k], reference.evaluate(t[k]).0[0], "tick {k}");
    }
}
