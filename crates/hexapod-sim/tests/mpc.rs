//! Model-predictive cueing: at rest it stays at home; a surge step is felt
//! sooner than through the classical washout while every actuator keeps
//! its margin and the tilt its rate limit; when solves overrun their
//! budget or fail, the platform goes on along its last plan without a
//! jolt (and jolts when the washout takes those steps instead), and with
//! no plan at all the step is the washout's and the platform ends on the
//! washout's motion — with the cause removed there is no fall-back. A
//! braking's onset is never felt the wrong way once false cues are priced
//! (and is, unpriced). A solve stops at its time limit; the shipped tuning
//! keeps, on the shipped signals, every limit it was searched under.

mod common;

use hexapod_core::kinematics::inverse_position;
use hexapod_core::{Model, Pose};
use hexapod_cueing::judge::{delivered, judge};
use hexapod_cueing::mpc::{MpcCueing, MpcParams};
use hexapod_cueing::perception::G_M_S2;
use hexapod_cueing::qp::{solver, Qp, QpSolverKind};
use hexapod_cueing::signal::VehicleMotion;
use hexapod_cueing::washout::{ClassicalWashout, WashoutParams};
use nalgebra::Vector3;

const H: f64 = 0.01;

fn model() -> Model {
    Model::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/flight-sim-6-3.toml"
    ))
    .expect("the flight simulator's model")
}

/// A generous budget, so that timing on a loaded machine cannot decide.
fn params() -> MpcParams {
    MpcParams {
        time_budget_s: 10.0,
        ..MpcParams::default()
    }
}

fn surge(t: f64, amplitude: f64) -> VehicleMotion {
    VehicleMotion {
        force_m_s2: Vector3::new(if t >= 0.2 { amplitude } else { 0.0 }, 0.0, G_M_S2),
        rate_rad_s: Vector3::zeros(),
    }
}

#[test]
fn at_rest_the_platform_stays_at_home() {
    let m = model();
    let mut mpc = MpcCueing::new(&m, params(), WashoutParams::default(), H).unwrap();
    // over 10 s; the solver's tolerance on the cost (10⁻⁶) leaves
    // speeds of a few µm/s unpriced: measured, a heave creeping at 2 µm/s
    let mut worst: f64 = 0.0;
    for _ in 0..1000 {
        let s = mpc.step(&Vector3::new(0.0, 0.0, G_M_S2), &Vector3::zeros());
        assert!(!s.fallback);
        worst = worst.max(s.cue.position_m.norm()).max(s.cue.rpy_rad.norm());
    }
    assert!(worst < 1e-4, "{worst} from home");
}

#[test]
fn a_surge_step_is_felt_sooner_than_through_the_washout_inside_every_limit() {
    let m = model();
    let p = params();
    let mut mpc = MpcCueing::new(&m, p, WashoutParams::default(), H).unwrap();
    let mut washout = ClassicalWashout::new(WashoutParams::default(), H);
    let mut data = m.make_data();
    let home = *m.home();
    let (mut vehicle, mut by_mpc, mut by_washout) = (Vec::new(), Vec::new(), Vec::new());
    let mut closest = f64::INFINITY;
    for k in 0..500 {
        let v = surge(k as f64 * H, 1.0);
        let s = mpc.step(&v.force_m_s2, &v.rate_rad_s);
        assert!(!s.fallback, "step {k} fell back");
        for r in s.cue.tilt_rate_rad_s {
            assert!(r.abs() <= p.tilt_rate_limit_rad_s + 1e-6, "tilt rate {r}");
        }
        let pose = Pose::from_rpy(
            home.position_m + s.cue.position_m,
            home.rpy_rad() + s.cue.rpy_rad,
        );
        inverse_position(&m, &mut data, &pose).expect("a reachable cue");
        for (i, leg) in m.legs().iter().enumerate() {
            closest = closest.min(leg.range.margin_m(data.q_m[i]));
        }
        by_mpc.push(delivered(&s.cue));
        by_washout.push(delivered(&washout.step(&v.force_m_s2, &v.rate_rad_s)));
        vehicle.push(v);
    }
    // the stroke constraint is linearised along the plan: a millimetre of slack
    assert!(closest >= p.leg_margin_m - 1e-3, "closest leg {closest} m");
    let (jm, jw) = (judge(H, &vehicle, &by_mpc), judge(H, &vehicle, &by_washout));
    assert!(jm.delay_s < jw.delay_s, "{jm:?} against {jw:?}");
    assert!(jm.correlation > 0.7, "{jm:?}");
}

#[test]
fn an_overrun_or_a_failed_solve_takes_the_washouts_step_and_the_cause_removed_none() {
    let m = model();
    let run = |p: MpcParams| {
        let mut mpc = MpcCueing::new(&m, p, WashoutParams::default(), H).unwrap();
        let mut washout = ClassicalWashout::new(WashoutParams::default(), H);
        let mut gap: f64 = 0.0;
        for k in 0..400 {
            let v = surge(k as f64 * H, 1.0);
            let s = mpc.step(&v.force_m_s2, &v.rate_rad_s);
            let w = washout.step(&v.force_m_s2, &v.rate_rad_s);
            if k >= 300 {
                gap = gap
                    .max((s.cue.position_m - w.position_m).norm())
                    .max((s.cue.rpy_rad - w.rpy_rad).norm());
            }
        }
        (mpc.fallbacks(), gap)
    };
    // no time at all: every step overruns
    let (fallbacks, gap) = run(MpcParams {
        time_budget_s: 0.0,
        ..params()
    });
    assert_eq!(fallbacks, 400);
    assert!(gap < 1e-3, "{gap} from the washout's motion");
    // one iteration: no solve converges
    let (fallbacks, _) = run(MpcParams {
        max_iterations: 1,
        ..params()
    });
    assert_eq!(fallbacks, 400);
    // time and iterations enough: the MPC's own motion, not the washout's
    let (fallbacks, gap) = run(params());
    assert_eq!(fallbacks, 0);
    assert!(gap > 1e-2, "{gap}: the MPC moved as the washout does");
}

#[test]
fn the_solver_meets_a_programme_whose_answer_is_known() {
    // min ½(x − 1)² + ½(y − 3)² with y = 2x and x ≤ 0.5: x = 0.5, y = 1,
    // written three times over the same pattern
    let mut qp = Qp::new(2, 2, 1);
    for _ in 0..3 {
        common::write_known_programme(&mut qp);
        for kind in [QpSolverKind::Clarabel, QpSolverKind::Osqp] {
            let Some(mut s) = solver(kind, 2, 2) else {
                assert!(!kind.available());
                continue;
            };
            let out = s.solve(&qp, &[0.0, 0.0], 4000, f64::INFINITY);
            assert!(out.solved, "{kind:?}");
            let x = s.solution();
            assert!(
                (x[0] - 0.5).abs() < 1e-3 && (x[1] - 1.0).abs() < 1e-3,
                "{kind:?}: {x:?}"
            );
        }
    }
}

/// A step's budget bounds the solve itself, not only what is done with
/// it: a solver given no time stops at its first check and reports no
/// solution, and the same solver given time solves the same programme.
#[test]
fn a_solve_stops_at_its_time_limit() {
    let mut qp = Qp::new(2, 2, 1);
    common::write_known_programme(&mut qp);
    for kind in [QpSolverKind::Clarabel, QpSolverKind::Osqp] {
        let Some(mut s) = solver(kind, 2, 2) else {
            continue;
        };
        for _ in 0..2 {
            let out = s.solve(&qp, &[0.0, 0.0], 4000, 0.0);
            assert!(!out.solved, "{kind:?} solved with no time");
            assert!(
                out.iterations <= 1,
                "{kind:?}: {} iterations",
                out.iterations
            );
            let out = s.solve(&qp, &[0.0, 0.0], 4000, f64::INFINITY);
            assert!(out.solved, "{kind:?}");
            assert!((s.solution()[0] - 0.5).abs() < 1e-3, "{kind:?}");
        }
    }
}

/// A braking car makes no yaw; the MPC, whose stroke limits couple surge
/// with yaw, would buy surge travel with a yaw swing the pilot feels (a
/// false rotation) if the yaw-rate error were priced like the roll and
/// pitch rates that tilt coordination needs. Priced apart, the platform
/// hardly yaws; with the old, shared price the swing comes back.
#[test]
fn a_braking_is_cued_without_a_yaw_the_vehicle_never_made() {
    let m = model();
    let signal = hexapod_cueing::signal::Signal::Braking { at_s: 1.0 };
    let largest_yaw = |p: MpcParams| {
        let mut mpc = MpcCueing::new(&m, p, WashoutParams::default(), H).unwrap();
        (0..700)
            .map(|k| {
                let v = signal.at(k as f64 * H);
                mpc.step(&v.force_m_s2, &v.rate_rad_s).cue.rpy_rad.z.abs()
            })
            .fold(0.0, f64::max)
    };
    let priced = largest_yaw(params());
    let shared = largest_yaw(MpcParams {
        yaw_rate_weight: params().rate_weight,
        ..params()
    });
    // measured 0.036 rad: the false cue's price buys the legs two degrees
    // of yaw as the pitch comes back (0.017 with 30 mm of leg margin
    // rather than 16); priced like roll and pitch, 0.42 rad
    assert!(priced < 0.05, "{priced} rad");
    assert!(shared > 0.2, "{shared} rad");
}

#[test]
fn through_overruns_the_platform_goes_on_along_its_last_plan_without_a_jolt() {
    let m = model();
    // steps 30..45 (0.1 s after a 1 m/s² surge step began, while the MPC
    // accelerates and tilts) give up their solves
    let run = |p: MpcParams, overrun: bool| {
        let mut mpc = MpcCueing::new(&m, p, WashoutParams::default(), H).unwrap();
        let mut accel = Vec::new();
        let (mut fallbacks, mut washout) = (0, 0);
        for k in 0..80 {
            let v = surge(k as f64 * H, 1.0);
            let s = if overrun && (30..45).contains(&k) {
                mpc.step_overrun(&v.force_m_s2, &v.rate_rad_s)
            } else {
                mpc.step(&v.force_m_s2, &v.rate_rad_s)
            };
            fallbacks += s.fallback as usize;
            washout += s.washout as usize;
            accel.push(nalgebra::Vector6::new(
                s.cue.acceleration_m_s2.x,
                s.cue.acceleration_m_s2.y,
                s.cue.acceleration_m_s2.z,
                s.cue.rpy_accel_rad_s2.x,
                s.cue.rpy_accel_rad_s2.y,
                s.cue.rpy_accel_rad_s2.z,
            ));
        }
        // the largest change of acceleration from one step to the next
        // around the overruns, and the largest departure from the
        // uninterrupted accelerations
        let jolt = (26..60)
            .map(|k| (accel[k] - accel[k - 1]).norm())
            .fold(0.0, f64::max);
        (accel, jolt, fallbacks, washout)
    };
    let (reference, jolt_ref, f_ref, _) = run(params(), false);
    assert_eq!(f_ref, 0);
    let (followed, jolt, fallbacks, washout) = run(params(), true);
    assert_eq!((fallbacks, washout), (15, 0));
    let departure = (30..45)
        .map(|k| (followed[k] - reference[k]).norm())
        .fold(0.0, f64::max);
    // cause removed: no plan may be followed, the washout takes the steps
    let (by_washout, jolt_washout, fallbacks, washout) = run(
        MpcParams {
            stale_plan_s: 0.0,
            ..params()
        },
        true,
    );
    assert_eq!((fallbacks, washout), (15, 15));
    // measured: 0.19 m/s² uninterrupted, 0.29 along the plan (at the
    // first fresh solve: the stale plan kept its perception inside the
    // false-cue band at its old block ends only), 3.0 by the washout; 0.37
    // from the uninterrupted accelerations (0.11 before false cues were
    // priced), against 0.77 by the washout
    assert!(
        jolt < 2.5 * jolt_ref,
        "{jolt} against {jolt_ref} uninterrupted"
    );
    assert!(
        jolt_washout > 4.0 * jolt,
        "{jolt_washout} by the washout, {jolt} along the plan"
    );
    let departure_washout = (30..45)
        .map(|k| (by_washout[k] - reference[k]).norm())
        .fold(0.0, f64::max);
    assert!(
        departure < 0.45 && departure < 0.6 * departure_washout,
        "{departure} m/s² from the uninterrupted accelerations, {departure_washout} by the washout"
    );
}

/// The wrong way first: at a braking's onset, with no price on a false
/// cue, the plan winds up — it runs the platform forward to gain travel for
/// the long deceleration the prediction holds, and the pilot feels a push
/// forward (measured: +1.08 m/s² while the vehicle's perception passes
/// −1 m/s²). Priced, the perceived surge stays inside its threshold until
/// it can point the vehicle's way.
#[test]
fn a_braking_onset_is_never_felt_the_wrong_way_once_false_cues_are_priced() {
    use hexapod_cueing::judge::perceive;
    use hexapod_cueing::perception::FORCE_THRESHOLD_M_S2;
    let m = model();
    let signal = hexapod_cueing::signal::Signal::Braking { at_s: 1.0 };
    let vehicle: Vec<VehicleMotion> = (0..300).map(|k| signal.at(k as f64 * H)).collect();
    let felt_vehicle = perceive(H, &vehicle);
    // the largest perceived surge while the vehicle's perception points
    // backward beyond its threshold, and the platform's furthest forward
    let onset = |p: MpcParams| {
        let mut mpc = MpcCueing::new(&m, p, WashoutParams::default(), H).unwrap();
        let cues: Vec<_> = vehicle
            .iter()
            .map(|v| mpc.step(&v.force_m_s2, &v.rate_rad_s).cue)
            .collect();
        let delivered: Vec<_> = cues.iter().map(delivered).collect();
        let felt = perceive(H, &delivered);
        let wrong = felt
            .iter()
            .zip(&felt_vehicle)
            .filter(|(_, v)| v.force_m_s2.x < -FORCE_THRESHOLD_M_S2[0])
            .map(|(f, _)| f.force_m_s2.x)
            .fold(f64::NEG_INFINITY, f64::max);
        let forward = cues.iter().map(|c| c.position_m.x).fold(0.0, f64::max);
        (wrong, forward)
    };
    let (priced, _) = onset(params());
    let (free, forward) = onset(MpcParams {
        false_cue_weight: 0.0,
        ..params()
    });
    assert!(priced <= FORCE_THRESHOLD_M_S2[0], "{priced} m/s² forward");
    assert!(free > 0.5, "{free} m/s² forward");
    assert!(forward > 0.3, "the wind-up: {forward} m forward");
}

/// OSQP does not hold the false-cue price: the MPC refuses the pair, and
/// takes OSQP with the price off.
#[test]
fn osqp_is_refused_with_false_cues_priced() {
    use hexapod_cueing::mpc::MpcError;
    let m = model();
    let osqp = MpcParams {
        solver: QpSolverKind::Osqp,
        ..params()
    };
    let e = MpcCueing::new(&m, osqp, WashoutParams::default(), H).unwrap_err();
    assert_eq!(e, MpcError::FalseCuesWithOsqp(osqp.false_cue_weight));
    let unpriced = MpcParams {
        false_cue_weight: 0.0,
        ..osqp
    };
    let made = MpcCueing::new(&m, unpriced, WashoutParams::default(), H);
    if QpSolverKind::Osqp.available() {
        assert!(made.is_ok());
    } else {
        assert_eq!(made.unwrap_err(), MpcError::SolverMissing("osqp"));
    }
}

/// The shipped tuning keeps, on the shipped signals, every limit it was
/// searched under (`tune_mpc`): its plan keeps half a millimetre outside the
/// safety layer's margin (inside it the layer would edit its cues), its perceived-rate
/// error is no larger than the washout's, and the targets a law that
/// cannot anticipate can reach are met with the search's room to spare
/// (`Targets::reachable`, `SEARCH_ROOM`).
#[test]
fn the_shipped_tuning_keeps_the_limits_it_was_found_under() {
    use hexapod_cueing::evaluate::{evaluate, evaluate_mpc};
    use hexapod_cueing::safety::SAFETY_MARGIN_M;
    use hexapod_cueing::tune::{Targets, SEARCH_LEG_ROOM_M, SEARCH_ROOM};
    use hexapod_sim::scenario::{cueing_scenarios, shipped_cases};
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
    let scenarios = cueing_scenarios(std::path::Path::new(dir)).unwrap();
    let cases = shipped_cases(&scenarios);
    assert_eq!(cases.len(), 11);
    let m = &scenarios[0].model;
    let washout = evaluate(m, &WashoutParams::default(), 100.0, &cases);
    let mpc = evaluate_mpc(
        m,
        &MpcParams::default(),
        &WashoutParams::default(),
        100.0,
        &cases,
    );
    assert!(
        mpc.leg_margin_min_m >= SAFETY_MARGIN_M + SEARCH_LEG_ROOM_M,
        "{} mm",
        mpc.leg_margin_min_m * 1e3
    );
    assert!(
        mpc.mean_rate_rms_error_rad_s <= washout.mean_rate_rms_error_rad_s,
        "{} rad/s against {}",
        mpc.mean_rate_rms_error_rad_s,
        washout.mean_rate_rms_error_rad_s
    );
    let short = Targets::reachable()
        .with_room(SEARCH_ROOM)
        .shortfall(&mpc, &washout, &cases);
    assert_eq!(short, 0.0, "outside the targets by {short}");
}
