//! Closed loops that must behave: computed torque with perfect knowledge,
//! joint PD, the statics of PD under a constant push, and the integrator's
//! accuracy at the step the speed figures use.

mod common;

use common::{inline, shipped, simulate};
use hexapod_core::kinematics::inverse_position;
use nalgebra::Vector6;

/// With the exact model, exact sensors and the hold accounted for, the only
/// errors left are the integrator's and the O(T²) remainder of the midpoint
/// rule: well below 1e-6 m RMS — on the flight simulator's sine, and on the
/// PUS machines too: the HexaSlide's circle (its sliders reversing through the
/// Stribeck friction at mm/s) and the Hexaglide's sines.
#[test]
fn computed_torque_tracks_below_a_micrometre_on_every_machine() {
    for name in [
        "flight-sim-computed-torque-sine",
        "hexaslide-computed-torque-circle",
        "hexaglide-computed-torque-sine",
    ] {
        let (out, _) = simulate(&shipped(name));
        assert!(out.stop.is_none(), "{name}: {:?}", out.stop);
        let rms = out.tracking.position_m.rms();
        assert!(rms < 1e-6, "{name}: RMS position error {rms:e} m");
        assert!(out.tracking.orientation_rad.rms() < 1e-6);
    }
}

/// The same law evaluated at the start of each hold lags by half a tick:
/// jerk·T/(2·Kp) ≈ 24.8·5e-4/8883 ≈ 1.4e-6 m per axis, about 2.4e-6 m over
/// three axes — so the compensation is what brings the error under 1e-6 m.
#[test]
fn computed_torque_without_hold_compensation_lags_half_a_tick() {
    let s = common::variant(
        "flight-sim-computed-torque-sine",
        "damping_ratio = 1.0",
        "damping_ratio = 1.0\nhold_compensation = false",
    );
    let (out, _) = simulate(&s);
    let rms = out.tracking.position_m.rms();
    assert!(rms > 1.5e-6 && rms < 4e-6, "RMS position error {rms:e} m");
}

/// The substeps the PUS scenarios use are enough: twice as many change the
/// path by less than 1e-9 m on the HexaSlide (10 → 20 per tick, ε = 0.1 mm/s;
/// measured 1e-11 m) and 1e-8 m on the Hexaglide (4 → 8, ε = 1 mm/s;
/// measured 1.2e-9 m), far below the micrometre of tracking.
#[test]
fn pus_substeps_are_within_tolerance_of_twice_as_many() {
    for (name, bound) in [
        ("hexaslide-computed-torque-circle", 1e-9),
        ("hexaglide-computed-torque-sine", 1e-8),
    ] {
        let s = shipped(name);
        let mut fine = s.clone();
        fine.substeps = 2 * s.substeps;
        let (_, a) = simulate(&s);
        let (_, b) = simulate(&fine);
        let mut worst: f64 = 0.0;
        for c in ["x_m", "y_m", "z_m"] {
            for (x, y) in a.column(c).unwrap().iter().zip(b.column(c).unwrap()) {
                worst = worst.max((x - y).abs());
            }
        }
        assert!(
            worst < bound,
            "{name}: largest position difference {worst:e} m"
        );
    }
}

/// RK4 at the scenario's step (one per 1 ms tick) stays within 1e-8 m of a run
/// with steps ten times smaller, over the whole 10 s.
#[test]
fn integration_step_is_within_1e_8_m_of_a_ten_times_smaller_one() {
    let s = shipped("flight-sim-computed-torque-sine");
    let mut fine = s.clone();
    fine.substeps = 10 * s.substeps;
    let (_, a) = simulate(&s);
    let (_, b) = simulate(&fine);
    let mut worst: f64 = 0.0;
    for c in ["x_m", "y_m", "z_m"] {
        for (x, y) in a.column(c).unwrap().iter().zip(b.column(c).unwrap()) {
            worst = worst.max((x - y).abs());
        }
    }
    assert!(worst < 1e-8, "largest position difference {worst:e} m");
}

/// Joint PD on the PUS machines stays bounded and tracks far worse than
/// computed torque: its static deviation alone is friction over stiffness,
/// 90 N / 2e5 N/m = 0.45 mm on the HexaSlide (the platform follows the sliders
/// through a Jacobian of order one), so the errors are of that order.
#[test]
fn joint_pd_on_the_pus_machines_is_bounded_and_larger() {
    for (pd, ct) in [
        (
            "hexaslide-joint-pd-circle",
            "hexaslide-computed-torque-circle",
        ),
        ("hexaglide-joint-pd-sine", "hexaglide-computed-torque-sine"),
    ] {
        let (pd_out, _) = simulate(&shipped(pd));
        let (ct_out, _) = simulate(&shipped(ct));
        assert!(pd_out.stop.is_none(), "{pd}: {:?}", pd_out.stop);
        let (e_pd, e_ct) = (
            pd_out.tracking.position_m.rms(),
            ct_out.tracking.position_m.rms(),
        );
        assert!(
            e_pd > 100.0 * e_ct && e_pd < 2e-3,
            "{pd}: PD {e_pd:e} vs CT {e_ct:e}"
        );
    }
}

/// Joint PD stays bounded on the sine but tracks far worse than computed torque.
#[test]
fn pd_error_is_bounded_and_larger() {
    let (pd, _) = simulate(&shipped("flight-sim-pd-sine"));
    let (ct, _) = simulate(&shipped("flight-sim-computed-torque-sine"));
    assert!(pd.stop.is_none(), "{:?}", pd.stop);
    let (e_pd, e_ct) = (pd.tracking.position_m.rms(), ct.tracking.position_m.rms());
    assert!(e_pd > 100.0 * e_ct, "PD {e_pd:e} vs CT {e_ct:e}");
    assert!(
        pd.tracking.position_m.max < 0.02,
        "PD max error {} m",
        pd.tracking.position_m.max
    );
}

/// Under a constant push, PD with gravity compensation settles where its
/// stiffness says: `Jᵀ·k·J·δx = W`, so `δx = (k·JᵀJ)⁻¹·W` at home. Coulomb
/// friction is off (it would hold the platform anywhere within ±fc/k); the
/// linearization leaves an error of order δx/l ≈ 1e-3 relative.
#[test]
fn pd_settles_at_the_deviation_its_stiffness_predicts() {
    let s = inline(
        r#"
        model = "../models/flight-sim-6-3.toml"
        duration_s = 4.0
        [[trajectory.constant]]
        offset = [0, 0, 0, 0, 0, 0]
        [controller]
        kind = "joint-pd"
        stiffness_n_m = 2.0e5
        damping_n_s_m = 3000.0
        [plant.friction]
        coulomb_n = 0.0
        [[plant.wrench]]
        start_s = 0.5
        duration_s = 10.0
        force_n = [500.0, 0.0, 0.0]
        "#,
    );
    let (out, sink) = simulate(&s);
    assert!(out.stop.is_none());
    let mut data = s.model.make_data();
    inverse_position(&s.model, &mut data, s.model.home()).unwrap();
    let j = data.jacobian;
    let w = Vector6::new(500.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let predicted = (j.transpose() * j * 2.0e5).lu().solve(&w).unwrap();
    let last = sink.rows() - 1;
    let home = s.trajectory.base;
    let settled = Vector6::from_fn(|i, _| sink.row(last)[7 + i] - home[i]);
    // x moves by about a millimetre; the other coordinates follow the coupling
    assert!(predicted[0] > 5e-4, "{predicted}");
    let err = (settled - predicted).amax() / predicted.amax();
    assert!(err < 5e-3, "settled {settled} vs predicted {predicted}");
}

/// The same seed gives the same run; another seed gives another noise.
#[test]
fn runs_are_deterministic_for_a_seed() {
    let text = |seed: u64| {
        format!(
            r#"
            model = "../models/flight-sim-6-3.toml"
            duration_s = 0.3
            seed = {seed}
            [[trajectory.sine]]
            amplitude = [0.02, 0, 0, 0, 0, 0.05]
            period_s = 1.0
            [controller]
            kind = "computed-torque"
            natural_frequency_hz = 10.0
            [sensors]
            encoder_resolution_m = 1e-6
            encoder_noise_m = 2e-6
            velocity = "filtered"
            velocity_cutoff_hz = 80.0
            pose = "forward-kinematics"
            "#
        )
    };
    let (_, a) = simulate(&inline(&text(7)));
    let (_, b) = simulate(&inline(&text(7)));
    let (_, c) = simulate(&inline(&text(8)));
    let xa = a.column("x_m").unwrap();
    assert_eq!(xa, b.column("x_m").unwrap());
    assert_ne!(xa, c.column("x_m").unwrap());
}
