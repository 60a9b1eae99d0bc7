//! The cueing safety layer: a smooth cue inside the limits passes
//! untouched; one held past the strokes is drawn, continuously, to exactly
//! the margin; one racing to a stroke's end is braked before it; one too
//! violent for the drives asks them no more than their share; a washout
//! tuned to leave the workspace runs, limited, with every leg inside; and
//! under any finite vehicle motion, through every law, the plant keeps its
//! actuators 10 mm inside.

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

/// A surge cue `x(t)` with its rates, sampled at `t` [s].
fn surge(x: f64, v: f64, a: f64) -> Cue {
    Cue {
        position_m: Vector3::new(x, 0.0, 0.0),
        velocity_m_s: Vector3::new(v, 0.0, 0.0),
        acceleration_m_s2: Vector3::new(a, 0.0, 0.0),
        ..Cue::default()
    }
}

/// The joint rates at a cue's pose and velocity (no rotation) [m/s].
fn joint_rates(model: &Model, cue: &Cue) -> [f64; 6] {
    let mut data = model.make_data();
    let home = model.home();
    let pose = Pose::from_rpy(home.position_m + cue.position_m, home.rpy_rad());
    let twist = hexapod_core::pose::stack(&cue.velocity_m_s, &Vector3::zeros());
    hexapod_core::kinematics::inverse(model, &mut data, &pose, &twist, &(twist * 0.0)).unwrap();
    data.qd_m_s.into()
}

#[test]
fn a_smooth_cue_inside_the_limits_passes_untouched() {
    let m = model();
    let mut data = m.make_data();
    let mut layer = SafetyLayer::new(&m, SAFETY_MARGIN_M, 0.01).unwrap();
    let w = std::f64::consts::TAU * 0.5;
    for k in 0..400 {
        let t = k as f64 * 0.01;
        // 5 cm of surge at 0.5 Hz, from rest at home
        let (x, v, a) = (
            0.05 * (1.0 - (w * t).cos()),
            0.05 * w * (w * t).sin(),
            0.05 * w * w * (w * t).cos(),
        );
        assert!(
            layer.apply(&m, &mut data, &surge(x, v, a)).is_none(),
            "step {k}"
        );
    }
    assert_eq!(
        factor(&m, &mut data, &surge(0.05, 0.0, 0.0), SAFETY_MARGIN_M),
        1.0
    );
}

#[test]
fn a_cue_held_past_the_strokes_is_drawn_to_the_margin_continuously() {
    let m = model();
    let mut data = m.make_data();
    let far = Cue {
        position_m: Vector3::new(0.9, 0.2, 0.0),
        rpy_rad: Vector3::new(0.0, 0.3, 0.0),
        ..Cue::default()
    };
    let f = factor(&m, &mut data, &far, SAFETY_MARGIN_M);
    assert!(f > 0.0 && f < 1.0, "{f}");
    let mut layer = SafetyLayer::new(&m, SAFETY_MARGIN_M, 0.01).unwrap();
    let mut last = Cue::default();
    let mut c = Cue::default();
    for k in 0..600 {
        c = layer.apply(&m, &mut data, &far).expect("governed");
        // never past the margin, and no jump: the knots are those of a
        // motion whose acceleration moves linearly between them
        let margin = closest(&m, &c);
        assert!(margin >= SAFETY_MARGIN_M - 1e-9, "step {k}: {margin} m");
        let h = 0.01;
        let dx = c.position_m
            - last.position_m
            - last.velocity_m_s * h
            - (last.acceleration_m_s2 / 3.0 + c.acceleration_m_s2 / 6.0) * (h * h);
        let dv = c.velocity_m_s
            - last.velocity_m_s
            - (last.acceleration_m_s2 + c.acceleration_m_s2) * (0.5 * h);
        assert!(
            dx.amax() < 1e-12 && dv.amax() < 1e-10,
            "step {k}: {dx} {dv}"
        );
        last = c;
    }
    // at rest, at the drawn pose: the cue scaled by the factor, exactly at
    // the margin
    assert!(c.velocity_m_s.amax() < 1e-6, "{}", c.velocity_m_s);
    assert!(
        (c.position_m - far.position_m * f).amax() < 1e-5,
        "{}",
        c.position_m
    );
    assert!((c.rpy_rad - far.rpy_rad * f).amax() < 1e-5, "{}", c.rpy_rad);
    assert!((closest(&m, &c) - SAFETY_MARGIN_M).abs() < 1e-5);
}

/// A cue racing toward a stroke's end at 3 m/s: the position alone drawn
/// inside would reach the margin at that speed (a stop no drive can make);
/// the governed reference brakes before it, every leg's rate within what
/// the braking bound allows for its room.
#[test]
fn a_cue_racing_to_a_stroke_end_is_braked_before_the_margin() {
    let m = model();
    let mut data = m.make_data();
    let mut layer = SafetyLayer::new(&m, SAFETY_MARGIN_M, 0.01).unwrap();
    let brake = layer.brake_m_s2();
    assert!(brake > 1.0 && brake < 1e3, "{brake} m/s²");
    let h = 0.01;
    let mut slowest_near_end = f64::INFINITY;
    let mut fastest_near_end: f64 = 0.0;
    for k in 0..300 {
        let t = k as f64 * h;
        // a smooth start (3 m/s reached after 0.2 s), then 3 m/s straight on
        let (x, v, a) = if t < 0.2 {
            (7.5 * t * t, 15.0 * t, 15.0)
        } else {
            (0.3 + 3.0 * (t - 0.2), 3.0, 0.0)
        };
        let cue = surge(x, v, a);
        let c = layer.apply(&m, &mut data, &cue).unwrap_or(cue);
        let room = closest(&m, &c) - SAFETY_MARGIN_M;
        assert!(room >= -1e-9, "step {k}: {room} m");
        let qd = joint_rates(&m, &c);
        // each leg's rate inside its own braking bound (the room of the leg
        // closest to an end bounds them all from above)
        let fastest = qd.iter().fold(0.0f64, |s, q| s.max(q.abs()));
        if room < 0.002 {
            fastest_near_end = fastest_near_end.max(fastest);
            slowest_near_end = slowest_near_end.min(fastest);
        }
    }
    // near the margin the reference has all but stopped: the bound allows
    // √(2·a·2 mm) plus a step's rate
    let allowed = (2.0 * brake * 0.002).sqrt() + brake * h;
    assert!(
        fastest_near_end <= allowed,
        "{fastest_near_end} m/s against {allowed}"
    );
    // the cause: the law's cue itself gets there at 3 m/s of surge, which
    // the legs see as well over a metre per second
    let qd_law = joint_rates(&m, &surge(0.6, 3.0, 0.0));
    let law = qd_law.iter().fold(0.0f64, |s, q| s.max(q.abs()));
    assert!(law > 1.0 && law > 5.0 * allowed, "{law} m/s");
    assert!(
        slowest_near_end.is_finite(),
        "the reference never came near the end"
    );
}

/// A cue that asks 300 m/s² for 20 ms: the reference asks no drive more
/// than its share, by the inverse dynamics, at any knot.
#[test]
fn a_cue_too_violent_for_the_drives_is_governed_within_their_share() {
    use hexapod_core::dynamics;
    use hexapod_cueing::safety::FORCE_SHARE;
    let m = model();
    let mut data = m.make_data();
    let mut layer = SafetyLayer::new(&m, SAFETY_MARGIN_M, 0.01).unwrap();
    let mut governed = 0;
    let mut worst: f64 = 0.0;
    for k in 0..100 {
        let t = k as f64 * 0.01;
        // 300 m/s² from 0.1 s for 20 ms, then at rest 6 cm on
        let cue = if t < 0.1 {
            surge(0.0, 0.0, 0.0)
        } else if t < 0.12 {
            surge(150.0 * (t - 0.1).powi(2), 300.0 * (t - 0.1), 300.0)
        } else {
            surge(0.06, 0.0, 0.0)
        };
        let c = match layer.apply(&m, &mut data, &cue) {
            Some(c) => {
                governed += 1;
                c
            }
            None => cue,
        };
        let home = m.home();
        let pose = Pose::from_rpy(home.position_m + c.position_m, home.rpy_rad() + c.rpy_rad);
        let twist = hexapod_core::pose::stack(&c.velocity_m_s, &Vector3::zeros());
        let accel = hexapod_core::pose::stack(&c.acceleration_m_s2, &Vector3::zeros());
        let f = dynamics::inverse(
            &m,
            &mut data,
            &pose,
            &twist,
            &accel,
            &(twist * 0.0),
            hexapod_core::FrictionMode::Included,
        )
        .unwrap();
        let load = m
            .legs()
            .iter()
            .zip(f.iter())
            .map(|(l, f)| f.abs() / l.drive.peak_force_n())
            .fold(0.0, f64::max);
        worst = worst.max(load);
    }
    assert!(governed > 0);
    assert!(worst <= FORCE_SHARE + 1e-9, "{worst}");
    // the cue itself would ask several times the drives' peak
    let mut data = m.make_data();
    let home = m.home();
    let f = dynamics::inverse(
        &m,
        &mut data,
        home,
        &hexapod_core::TaskVector::zeros(),
        &hexapod_core::pose::stack(&Vector3::new(300.0, 0.0, 0.0), &Vector3::zeros()),
        &hexapod_core::TaskVector::zeros(),
        hexapod_core::FrictionMode::Included,
    )
    .unwrap();
    assert!(
        f.amax() > 1.5 * m.legs()[0].drive.peak_force_n(),
        "{}",
        f.amax()
    );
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

/// A random vehicle motion: `levels` held 0.5 s each (joined by 20 ms
/// ramps), specific force per axis up to `force_m_s2` about rest and
/// angular rate per axis up to `rate_rad_s`, sampled at 50 Hz.
fn random_signal(levels: &[[f64; 6]], duration_s: f64) -> hexapod_cueing::signal::Signal {
    use hexapod_cueing::signal::{Signal, VehicleMotion};
    let n = (duration_s * 50.0).round() as usize;
    let time_s: Vec<f64> = (0..=n).map(|k| k as f64 * 0.02).collect();
    let motion = time_s
        .iter()
        .map(|&t| {
            // rest for the first half second, then a level each half second
            let l = if t < 0.5 {
                [0.0; 6]
            } else {
                levels[((t - 0.5) / 0.5) as usize % levels.len()]
            };
            VehicleMotion {
                force_m_s2: Vector3::new(l[0], l[1], 9.81 + l[2]),
                rate_rad_s: Vector3::new(l[3], l[4], l[5]),
            }
        })
        .collect();
    Signal::Samples { time_s, motion }
}

/// The closest any knot of a law's reference came to a stroke's end [m].
fn reference_margin(model: &Model, log: &hexapod_sim::reference::CueingLog) -> f64 {
    log.knots
        .iter()
        .map(|k| {
            let cue = Cue {
                position_m: k[0].fixed_rows::<3>(0).into(),
                rpy_rad: k[0].fixed_rows::<3>(3).into(),
                ..Cue::default()
            };
            closest(model, &cue)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Every law of the cueing step's scenario, cut to 4 s, under the vehicle
/// motion of `levels`: every run ends, every knot of the reference keeps
/// the margin, and the plant following it keeps its actuators 10 mm inside.
fn every_law_holds(levels: &[[f64; 6]]) -> Result<(), String> {
    let mut s = common::variant("cueing-step-1", "duration_s = 20.0", "duration_s = 4.0");
    let signal = random_signal(levels, s.duration_s);
    for e in &mut s.controllers {
        if let Some(c) = e.cueing.as_mut() {
            c.signal = signal.clone();
        }
    }
    for (label, run) in common::run_all(&s) {
        let f = common::cueing(&run);
        let knots = reference_margin(&s.model, run.outcome.cueing.as_ref().unwrap());
        if let Some(why) = &run.summary.stopped {
            return Err(format!("{label}: {why} under {levels:?}"));
        }
        if knots < SAFETY_MARGIN_M - 1e-9 {
            return Err(format!("{label}: reference {knots} m under {levels:?}"));
        }
        if f.leg_margin_min_m <= 0.010 {
            return Err(format!(
                "{label}: plant {} m under {levels:?}",
                f.leg_margin_min_m
            ));
        }
    }
    Ok(())
}

/// Two motions that took the plant out of its stroke while the layer was
/// being built (the reference braked too late near a stroke's end, then
/// near a singularity): the optimal washout's cue through them.
#[test]
fn the_motions_that_once_beat_the_layer_are_held() {
    let cases = [
        [
            [-18.55, 23.79, 3.36, 2.12, 4.91, 0.0],
            [0.0, 0.0, 0.0, 16.92, -25.62, 3.99],
            [-194.51, -192.58, 56.97, 0.15, 0.01, -0.17],
            [8.24, -1.13, 23.91, 20.0, -6.73, 9.66],
        ],
        [
            [-18.55, 23.79, 3.36, 2.12, 4.91, -8.84],
            [0.0, 0.0, 0.0, 16.92, 0.0, 0.0],
            [-194.51, 0.0, 56.97, 0.0, 0.0, 0.0],
            [0.0; 6],
        ],
    ];
    for levels in cases {
        every_law_holds(&levels).unwrap();
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig {
        cases: 12,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20_261_222),
        failure_persistence: Some(Box::new(proptest::test_runner::FileFailurePersistence::Off)),
        ..Default::default()
    })]
    /// Whatever finite motion the vehicle makes, through every law: force
    /// up to 3000 m/s² and rate up to 100 rad/s per axis, log-uniform.
    #[test]
    fn every_law_keeps_the_legs_inside_under_any_motion(
        levels in proptest::collection::vec(
            (proptest::array::uniform3(-1.0f64..1.0), proptest::array::uniform3(-1.0f64..1.0), 0.0f64..3.5, 0.0f64..2.0),
            4..8,
        )
    ) {
        let levels: Vec<[f64; 6]> = levels
            .iter()
            .map(|(f, w, fe, we)| {
                let (fs, ws) = (10f64.powf(*fe), 10f64.powf(*we) - 1.0);
                [f[0] * fs, f[1] * fs, f[2] * fs, w[0] * ws, w[1] * ws, w[2] * ws]
            })
            .collect();
        let held = every_law_holds(&levels);
        proptest::prop_assert!(held.is_ok(), "{}", held.unwrap_err());
    }
}
