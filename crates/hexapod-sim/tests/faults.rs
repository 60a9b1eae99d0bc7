//! Faults injected during runs of the flight simulator, with and without the
//! supervisor: without it each fault ends where it leads (a stopped run, or
//! a motion carried on off its path); with it the platform ends at rest in
//! its range with the reason recorded. Each test also removes the cause and
//! sees the effect go.

mod common;

use common::{run_all, scenario_path, Run};
use hexapod_core::kinematics::inverse_position;
use hexapod_sim::{Scenario, StopReason};
use nalgebra::Vector6;

/// A shipped fault scenario, its text changed by `edit`.
fn scenario(name: &str, edit: impl Fn(&str) -> String) -> Scenario {
    let path = scenario_path(&format!("{name}.toml"));
    let text = std::fs::read_to_string(&path).unwrap();
    Scenario::from_toml_str(&edit(&text), &path).unwrap()
}

/// The text without its `[supervisor]` table (the last in the file).
fn unsupervised(text: &str) -> String {
    text[..text.find("[supervisor]").expect("a [supervisor] table")].to_string()
}

fn only(s: &Scenario) -> Run {
    run_all(s).into_iter().next().unwrap().1
}

fn faults(run: &Run) -> &hexapod_sim::summary::FaultsFigure {
    run.summary.faults.as_ref().unwrap()
}

fn trip_figures(run: &Run) -> &hexapod_sim::summary::TripFigures {
    faults(run).trip.as_ref().unwrap()
}

/// The true joint positions at the last recorded tick [m].
fn last_q(run: &Run) -> Vector6<f64> {
    Vector6::from_fn(|i, _| {
        *run.records
            .column(&format!("q_leg{}_m", i + 1))
            .unwrap()
            .last()
            .unwrap()
    })
}

#[test]
fn encoder_dropout_stops_the_run_unsupervised_and_is_held_supervised() {
    // unsupervised: forward kinematics of a reading of 0 m fails at once
    let bare = only(&scenario("faults-encoder-dropout", unsupervised));
    match bare.outcome.stop {
        Some(StopReason::ForwardKinematicsFailed { time_s, .. }) => {
            assert!((time_s - 2.0).abs() < 1e-9)
        }
        ref other => panic!("expected forward kinematics to fail, got {other:?}"),
    }

    let held = only(&scenario("faults-encoder-dropout", str::to_string));
    assert!(held.outcome.stop.is_none(), "{:?}", held.outcome.stop);
    let trip = held.outcome.trip.as_ref().expect("the supervisor trips");
    assert!(
        (trip.time_s - 2.0).abs() < 1e-9,
        "tripped at {}",
        trip.time_s
    );
    assert!(
        trip.reason.contains("leg 3") && trip.reason.contains("jumped"),
        "{}",
        trip.reason
    );
    // it held: the platform came to rest within 3 cm of where it was, inside
    // its soft limits
    let travel = trip_figures(&held).travel_after_trip_m;
    let rest = trip_figures(&held).at_rest_after_s.expect("at rest");
    let margin = faults(&held).min_margin_to_range_m.unwrap();
    assert!(travel < 0.03, "travel {travel} m");
    assert!(rest < 1.0, "at rest after {rest} s");
    assert!(margin > 0.02, "margin {margin} m");

    // the same fault before the run ends but with the encoder healthy again
    // after 1 ms: the reading jumps back, and nothing lasting happens
    let brief = only(&scenario("faults-encoder-dropout", |t| {
        t.replace("at_s = 2.0", "at_s = 2.0\nduration_s = 1.0e-3")
    }));
    assert!(brief.outcome.stop.is_none());
    assert!(trip_figures(&brief).travel_after_trip_m < 0.03);
}

#[test]
fn failing_drive_trips_on_following_error_and_goes_home() {
    // unsupervised, computed torque carries on centimetres off its path
    let bare = only(&scenario("faults-drive-failure", unsupervised));
    assert!(bare.outcome.stop.is_none());
    assert!(
        bare.outcome.tracking.position_m.max > 0.02,
        "{}",
        bare.outcome.tracking.position_m.max
    );

    let s = scenario("faults-drive-failure", str::to_string);
    let home = {
        let mut d = s.model.make_data();
        *inverse_position(&s.model, &mut d, s.model.home()).unwrap()
    };
    let run = only(&s);
    assert!(run.outcome.stop.is_none(), "{:?}", run.outcome.stop);
    let trip = run.outcome.trip.as_ref().expect("the supervisor trips");
    assert!(
        trip.reason.contains("leg 2") && trip.reason.contains("reference"),
        "{}",
        trip.reason
    );
    assert!(
        trip.time_s > 2.0 && trip.time_s < 2.2,
        "tripped at {}",
        trip.time_s
    );
    // home and at rest: the five healthy joints within 1 mm of their home
    // positions, leg 2 — 5 % of its stiffness and of its gravity force —
    // sagging below home by less than 4 cm
    assert!(trip_figures(&run).at_rest_after_s.is_some());
    let off = last_q(&run) - home;
    for i in [0, 2, 3, 4, 5] {
        assert!(off[i].abs() < 1e-3, "leg {} {} m from home", i + 1, off[i]);
    }
    assert!(
        off[1] < 0.0 && off[1] > -0.04,
        "leg 2 {} m from home",
        off[1]
    );

    // a drive that gives nothing leaves leg 2 to gravity: the supervisor
    // trips just the same, and leg 2 still reaches its stroke end
    let dead = only(&scenario("faults-drive-failure", |t| {
        t.replace("fraction = 0.05", "fraction = 0.0")
    }));
    assert!(dead.outcome.trip.is_some());
    match dead.outcome.stop {
        Some(StopReason::JointOutOfRange { leg, .. }) => assert_eq!(leg, 1, "the failed leg"),
        ref other => panic!("expected leg 2 to leave its range, got {other:?}"),
    }
}

#[test]
fn payload_shift_does_not_trip_and_reports_no_trip_figures() {
    let run = only(&scenario("faults-payload-shift", str::to_string));
    assert!(run.outcome.stop.is_none() && run.outcome.trip.is_none());
    assert!(!faults(&run).tripped);
    assert!(faults(&run).trip.is_none());
    // a following error limit tighter than the shift's error trips it
    let tight = only(&scenario("faults-payload-shift", |t| {
        t.replace(
            "max_following_error_m = 0.01",
            "max_following_error_m = 2.0e-4",
        )
    }));
    let trip = tight
        .outcome
        .trip
        .as_ref()
        .expect("the tighter limit trips");
    assert!(trip.time_s >= 2.0, "only after the shift: {}", trip.time_s);
}

#[test]
fn a_frozen_encoder_is_named_but_its_leg_cannot_be_stopped_blind() {
    // leg 1's reading freezes at 2 s, when the leg moves at its fastest: the
    // supervisor names the frozen reading within 10 ms, but with five legs
    // held the sixth degree of freedom moves leg 1 alone, and no force on
    // a leg it cannot see stops it: leg 1, and only leg 1, reaches its end
    let frozen = |t: &str| {
        t.replace(
            "kind = \"encoder-dropout\"\nleg = 3",
            "kind = \"encoder-freeze\"\nleg = 1",
        )
    };
    let run = only(&scenario("faults-encoder-dropout", frozen));
    let trip = run.outcome.trip.as_ref().expect("the supervisor trips");
    assert!(trip.time_s - 2.0 < 0.01, "tripped at {}", trip.time_s);
    assert!(
        trip.reason.contains("frozen") && trip.leg == Some(0),
        "{trip:?}"
    );
    match run.outcome.stop {
        Some(StopReason::JointOutOfRange { leg, .. }) => assert_eq!(leg, 0),
        ref other => panic!("expected leg 1 to leave its range, got {other:?}"),
    }
    // without the freeze nothing trips and nothing stops
    let healthy = only(&scenario("faults-encoder-dropout", |t| {
        frozen(t).replace("at_s = 2.0", "at_s = 5.999")
    }));
    assert!(healthy.outcome.stop.is_none());
    assert!(healthy.outcome.trip.is_none_or(|t| t.time_s > 5.99));
}

#[test]
fn cutting_the_drives_lets_the_platform_fall_where_holding_keeps_it() {
    let cut = only(&scenario("faults-encoder-dropout", |t| {
        let t = t.replace("reaction = \"hold\"", "reaction = \"cut\"");
        let t = t.replace("stiffness_n_m = 1.0e5\n", "");
        t.replace("damping_n_s_m = 2500.0\n", "")
    }));
    let trip = cut.outcome.trip.as_ref().expect("the supervisor trips");
    match cut.outcome.stop {
        // with no force, the platform falls: every leg shortens
        Some(StopReason::JointOutOfRange {
            q_m,
            range_m,
            time_s,
            ..
        }) => {
            assert!((q_m - range_m[0]).abs() < 0.01, "at its lower end: {q_m}");
            assert!(time_s > trip.time_s);
        }
        ref other => panic!("expected a leg to reach its end, got {other:?}"),
    }
}
