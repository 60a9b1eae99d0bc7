//! The cueing safety layer: a cue inside the strokes passes untouched; one
//! past them is drawn toward home to exactly the margin; and a washout
//! tuned to leave the workspace runs, limited, with every leg inside.

mod common;

use hexapod_core::kinematics::inverse_position;
use hexapod_core::{Model, Pose};
use hexapod_cueing::cue::Cue;
use hexapod_cueing::safety::{factor, SafetyLayer, SAFETY_MARGIN_M};
use nalgebra::Vector3;

fn model() -> Model {
    Model::load(common::scenario_path("../models/flight-sim-6-3.toml")).unwrap()
}

fn closest(model: &Model, cue: &Cue) -> f64 {
    let mut data = model.make_data();
    let home = model.home();
    let pose = Pose::from_rpy(
        home.position_m + cue.position_m,
        home.rpy_rad() + cue.rpy_rad,
    );
    inverse_position(model, &mut data, &pose).unwrap();
    model
        .legs()
        .iter()
        .enumerate()
        .map(|(i, l)| l.range.margin_m(data.q_m[i]))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn a_cue_inside_passes_and_one_outside_is_drawn_to_the_margin() {
    let m = model();
    let mut data = m.make_data();
    let small = Cue {
        position_m: Vector3::new(0.05, 0.0, 0.0),
        ..Cue::default()
    };
    assert_eq!(factor(&m, &mut data, &small, SAFETY_MARGIN_M), 1.0);
    let mut layer = SafetyLayer::new(SAFETY_MARGIN_M, 0.01);
    assert!(layer.apply(&m, &mut data, &small).is_none());
    let far = Cue {
        position_m: Vector3::new(0.9, 0.2, 0.0),
        velocity_m_s: Vector3::new(0.5, 0.0, 0.0),
        rpy_rad: Vector3::new(0.0, 0.3, 0.0),
        ..Cue::default()
    };
    // held there: the factor's rate is zero from the second step on
    layer.apply(&m, &mut data, &far).expect("limited");
    layer.apply(&m, &mut data, &far).expect("limited");
    let c = layer.apply(&m, &mut data, &far).expect("limited");
    let margin = closest(&m, &c);
    assert!(
        (margin - SAFETY_MARGIN_M).abs() < 1e-6,
        "{margin} m from the nearest end"
    );
    // the pose, its rates and accelerations scaled by one factor
    let f = c.position_m.x / far.position_m.x;
    assert!(f > 0.0 && f < 1.0);
    assert!((c.velocity_m_s.x - f * 0.5).abs() < 1e-12);
    assert!((c.rpy_rad.y - f * 0.3).abs() < 1e-12);
}

#[test]
fn a_washout_tuned_past_the_workspace_runs_limited_inside_it() {
    // a slow translational high-pass: a 2 m/s² step would carry the
    // platform metres away
    let s = common::variant(
        "cueing-step-2",
        "law = \"classical washout\"\nrate_hz = 100.0\n",
        "law = \"classical washout\"\nrate_hz = 100.0\n[cueing.washout]\ntranslation_omega_rad_s = 0.5\ntranslation_break_rad_s = 0.05\n",
    );
    let run = common::run_labelled(&s, "classical washout");
    assert!(run.summary.stopped.is_none());
    let limited = run.outcome.cueing.as_ref().unwrap().safety_limited_steps;
    assert!(limited > 0);
    let f = common::cueing(&run);
    assert_eq!(f.safety_limited_steps, limited);
    // the plant, following the limited cue, keeps its actuators 10 mm in
    assert!(f.leg_margin_min_m > 0.010, "{}", f.leg_margin_min_m);
}
