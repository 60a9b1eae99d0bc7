//! The clairvoyant reference: a motion the platform can make exactly is
//! cued almost without error; on a step it is no worse than the MPC (it
//! solves the MPC's programme for the whole run, knowing it) and keeps the
//! same limits; it holds still until the vehicle moves unless it may
//! anticipate, and anticipating can only help; unpriced it buys force with
//! a false cue that the MPC's price removes; bad settings are refused.

use hexapod_core::Model;
use hexapod_cueing::clairvoyant::{
    evaluate_clairvoyant, plan, ClairvoyantError, ClairvoyantParams,
};
use hexapod_cueing::evaluate::{evaluate_mpc, Case};
use hexapod_cueing::mpc::MpcParams;
use hexapod_cueing::signal::{Signal, VehicleMotion};
use hexapod_cueing::washout::WashoutParams;
use nalgebra::Vector3;

const RATE_HZ: f64 = 100.0;

fn model() -> Model {
    Model::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/flight-sim-6-3.toml"
    ))
    .expect("the flight simulator's model")
}

fn step_case() -> Case {
    Case {
        name: "step".into(),
        signal: Signal::Step {
            axis: 0,
            amplitude_m_s2: 1.0,
            at_s: 1.0,
        },
        duration_s: 8.0,
    }
}

#[test]
fn a_motion_inside_the_workspace_is_cued_almost_exactly() {
    // 0.3 m/s² at 0.5 Hz: ±30 mm of surge, far inside the strokes, and
    // nothing a tilt need do
    let m = model();
    let case = Case {
        name: "small sine".into(),
        signal: Signal::Sines {
            terms: vec![(0.3, 0.5, 0.0)],
        },
        duration_s: 6.0,
    };
    let (e, _) =
        evaluate_clairvoyant(&m, &ClairvoyantParams::default(), RATE_HZ, &[case]).expect("a plan");
    let j = &e.cases[0];
    // the perception's threshold is 0.063 m/s²: measured 0.001
    assert!(
        j.perceived_force_rms_error_m_s2 < 0.005,
        "{} m/s²",
        j.perceived_force_rms_error_m_s2
    );
    assert!(j.correlation > 0.999, "{}", j.correlation);
}

#[test]
fn on_a_step_it_is_no_worse_than_the_mpc_and_keeps_the_limits() {
    let m = model();
    let params = ClairvoyantParams::default();
    let cases = [step_case()];
    let (best, changes) = evaluate_clairvoyant(&m, &params, RATE_HZ, &cases).expect("a plan");
    let mpc = evaluate_mpc(
        &m,
        &MpcParams::default(),
        &WashoutParams::default(),
        RATE_HZ,
        &cases,
    );
    let (b, c) = (
        best.cases[0].perceived_force_rms_error_m_s2,
        mpc.cases[0].perceived_force_rms_error_m_s2,
    );
    // measured 0.085 against 0.088 m/s² over the shipped 20 s step
    assert!(b < c, "clairvoyant {b} against the MPC's {c}");
    assert!(b > 0.5 * c, "{b} against {c}: the limits must still bite");
    // the legs are checked at the blocks' ends only: a millimetre's leeway
    assert!(
        best.leg_margin_min_m > params.leg_margin_m - 1e-3,
        "{} m",
        best.leg_margin_min_m
    );
    assert!(best.tilt_rate_max_rad_s <= params.tilt_rate_limit_rad_s + 1e-9);
    assert!(changes[0] < 0.1, "passes not settled: {}", changes[0]);
}

#[test]
fn it_holds_still_until_the_vehicle_moves_unless_it_may_anticipate() {
    let m = model();
    let h = 1.0 / RATE_HZ;
    let case = step_case();
    let vehicle: Vec<VehicleMotion> = (0..(case.duration_s * RATE_HZ) as usize)
        .map(|k| case.signal.at(k as f64 * h))
        .collect();
    let causal = ClairvoyantParams::default();
    let p = plan(&m, &vehicle, h, &Vector3::zeros(), &causal).expect("a plan");
    // the step starts at 1 s, in block 50 of 0.02 s
    let onset_block = (1.0 / causal.block_s).round() as usize;
    let before = p.accelerations[..onset_block]
        .iter()
        .map(|a| a.amax())
        .fold(0.0, f64::max);
    assert_eq!(before, 0.0, "before the onset");
    let after = p.accelerations[onset_block..]
        .iter()
        .map(|a| a.amax())
        .fold(0.0, f64::max);
    assert!(after > 0.1, "{after} after it");
    let seer = ClairvoyantParams {
        anticipate: true,
        ..causal
    };
    let q = plan(&m, &vehicle, h, &Vector3::zeros(), &seer).expect("a plan");
    let moved = q.accelerations[..onset_block]
        .iter()
        .map(|a| a.amax())
        .fold(0.0, f64::max);
    assert!(moved > 1e-3, "{moved}: anticipation unused");
    let cases = [case];
    let (e_causal, _) = evaluate_clairvoyant(&m, &causal, RATE_HZ, &cases).unwrap();
    let (e_seer, _) = evaluate_clairvoyant(&m, &seer, RATE_HZ, &cases).unwrap();
    let (a, b) = (
        e_causal.cases[0].perceived_force_rms_error_m_s2,
        e_seer.cases[0].perceived_force_rms_error_m_s2,
    );
    // measured 0.083 against 0.020 m/s² on the shipped step: tilting below
    // the threshold before the onset
    assert!(b < 0.8 * a, "anticipating {b} against {a}");
}

#[test]
fn bad_settings_are_refused() {
    let m = model();
    let h = 1.0 / RATE_HZ;
    let vehicle = vec![VehicleMotion::rest(); 10];
    let odd = ClairvoyantParams {
        block_s: 0.015,
        ..ClairvoyantParams::default()
    };
    assert!(matches!(
        plan(&m, &vehicle, h, &Vector3::zeros(), &odd),
        Err(ClairvoyantError::Block { .. })
    ));
    assert_eq!(
        plan(&m, &[], h, &Vector3::zeros(), &ClairvoyantParams::default()),
        Err(ClairvoyantError::Empty)
    );
}

#[test]
fn a_vehicle_at_rest_leaves_the_platform_at_rest() {
    let m = model();
    let h = 1.0 / RATE_HZ;
    let p = plan(
        &m,
        &vec![VehicleMotion::rest(); 100],
        h,
        &Vector3::zeros(),
        &ClairvoyantParams::default(),
    )
    .expect("a plan");
    assert!(p.accelerations.iter().all(|a| a.amax() == 0.0));
}

#[test]
fn unpriced_it_buys_force_with_a_false_cue_and_priced_it_does_not() {
    // unpriced, the plan kicks the platform the wrong way at the onset to
    // gain stroke for later (measured −11 m/s² over the first block on the
    // lateral step), a false cue; the MPC's price removes it
    let m = model();
    let case = Case {
        name: "lateral step".into(),
        signal: Signal::Step {
            axis: 1,
            amplitude_m_s2: 1.0,
            at_s: 1.0,
        },
        duration_s: 8.0,
    };
    let cases = [case];
    let free = ClairvoyantParams {
        false_cue_weight: 0.0,
        ..ClairvoyantParams::default()
    };
    let (e_free, _) = evaluate_clairvoyant(&m, &free, RATE_HZ, &cases).unwrap();
    let (e_priced, _) =
        evaluate_clairvoyant(&m, &ClairvoyantParams::default(), RATE_HZ, &cases).unwrap();
    let (f, p) = (
        e_free.cases[0].false_cue_time_s,
        e_priced.cases[0].false_cue_time_s,
    );
    // measured 0.21 s unpriced, none priced
    assert!(f > 0.1, "{f} s of false cue unpriced");
    assert!(p < 0.02, "{p} s of false cue priced");
    // and the freedom is worth something to the force error
    let (rf, rp) = (
        e_free.cases[0].perceived_force_rms_error_m_s2,
        e_priced.cases[0].perceived_force_rms_error_m_s2,
    );
    assert!(rf < rp, "{rf} unpriced against {rp} priced");
}
