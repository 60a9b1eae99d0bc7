//! The optimal washout: its regulator against the Riccati recursion, a
//! known answer and perturbed gains; its filters' behaviour on rest and on
//! a sustained surge (tilt of the right sign within its rate limit, the
//! platform back home, a cue consistent with its own rates); the limited
//! tilt settling where the unlimited one does; and the law in a scenario.

use hexapod_cueing::cue::Cue;
use hexapod_cueing::judge::{delivered, judge};
use hexapod_cueing::optimal::{OptimalParams, OptimalWashout};
use hexapod_cueing::perception::G_M_S2;
use hexapod_cueing::riccati::{lqr, spectral_radius, RiccatiError};
use hexapod_cueing::signal::VehicleMotion;
use nalgebra::{DMatrix, DVector, Vector3};

mod common;

/// `Σ xᵀQx + uᵀRu` from `x0` under `u = −K x` over `steps`.
fn cost(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    k: &DMatrix<f64>,
    x0: &DVector<f64>,
    steps: usize,
) -> f64 {
    let mut x = x0.clone();
    let mut j = 0.0;
    for _ in 0..steps {
        let u = -(k * &x);
        j += (x.transpose() * q * &x)[(0, 0)] + (u.transpose() * r * &u)[(0, 0)];
        x = a * &x + b * u;
    }
    j
}

/// A four-state, two-input system with an unstable mode.
fn system() -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            1.02, 0.1, 0.0, 0.03, //
            -0.05, 0.95, 0.08, 0.0, //
            0.0, 0.02, 0.9, 0.1, //
            0.01, 0.0, -0.1, 0.99,
        ],
    );
    let b = DMatrix::from_row_slice(4, 2, &[0.0, 0.1, 0.05, 0.0, 0.0, 0.02, 0.1, 0.01]);
    let c = DMatrix::from_row_slice(2, 4, &[1.0, 0.0, 0.5, 0.0, 0.0, 1.0, 0.0, -0.3]);
    let q = c.transpose() * &c + DMatrix::identity(4, 4) * 0.01;
    let r = DMatrix::from_row_slice(2, 2, &[0.5, 0.1, 0.1, 2.0]);
    (a, b, q, r)
}

#[test]
fn the_scalar_regulator_is_the_golden_ratio() {
    let one = DMatrix::from_element(1, 1, 1.0);
    let reg = lqr(&one, &one, &one, &one).unwrap();
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    // P = P/(1 + P) + 1, K = P/(1 + P) = 1/φ
    assert!((reg.cost_to_go[(0, 0)] - phi).abs() < 1e-13);
    assert!((reg.gain[(0, 0)] - 1.0 / phi).abs() < 1e-13);
}

/// The doubling's `P` is the fixed point of the plain recursion, the cost
/// it predicts is the cost the closed loop runs up, and any other gain
/// costs more (by a second-order amount: `K` is a minimum).
#[test]
fn the_regulator_is_the_recursions_fixed_point_and_optimal() {
    let (a, b, q, r) = system();
    let reg = lqr(&a, &b, &q, &r).unwrap();
    let mut p = q.clone();
    for _ in 0..20_000 {
        let btpb = &r + b.transpose() * &p * &b;
        let k = btpb.lu().solve(&(b.transpose() * &p * &a)).unwrap();
        p = &q + a.transpose() * &p * &a - a.transpose() * &p * &b * k;
    }
    let gap = (&p - &reg.cost_to_go).norm() / p.norm();
    assert!(gap < 1e-10, "{gap}");
    assert!(spectral_radius(&(&a - &b * &reg.gain)) < 1.0);
    let x0 = DVector::from_column_slice(&[1.0, -0.5, 0.3, 0.8]);
    let predicted = (x0.transpose() * &reg.cost_to_go * &x0)[(0, 0)];
    let run = cost(&a, &b, &q, &r, &reg.gain, &x0, 20_000);
    assert!(
        (run - predicted).abs() < 1e-9 * predicted,
        "{run} vs {predicted}"
    );
    for k in 0..8 {
        let mut delta = DMatrix::zeros(2, 4);
        delta[(k % 2, k / 2)] = 1e-2 * if k % 3 == 0 { -1.0 } else { 1.0 };
        let worse = cost(&a, &b, &q, &r, &(&reg.gain + &delta), &x0, 20_000);
        let excess = worse - predicted;
        assert!(excess > 0.0, "gain {k}: {worse} vs {predicted}");
        // second order in the perturbation: well below its first power
        assert!(excess < 1e-2 * predicted, "gain {k}: {excess}");
    }
}

#[test]
fn an_unstabilisable_system_is_refused() {
    let a = DMatrix::from_element(1, 1, 2.0);
    let b = DMatrix::from_element(1, 1, 0.0);
    let one = DMatrix::from_element(1, 1, 1.0);
    let e = lqr(&a, &b, &one, &one).unwrap_err();
    assert!(
        matches!(
            e,
            RiccatiError::NotConverged { .. } | RiccatiError::Singular(_)
        ),
        "{e}"
    );
}

fn rest() -> VehicleMotion {
    VehicleMotion {
        force_m_s2: Vector3::new(0.0, 0.0, G_M_S2),
        rate_rad_s: Vector3::zeros(),
    }
}

/// `steps` cues of a 1 m/s² surge from t = 1 s.
fn surge_run(params: OptimalParams, steps: usize) -> (Vec<VehicleMotion>, Vec<Cue>) {
    let h = 0.01;
    let mut law = OptimalWashout::new(params, h).unwrap();
    let mut vehicle = Vec::with_capacity(steps);
    let mut cues = Vec::with_capacity(steps);
    for k in 0..steps {
        let mut m = rest();
        if k as f64 * h >= 1.0 {
            m.force_m_s2.x = 1.0;
        }
        cues.push(law.step(&m.force_m_s2, &m.rate_rad_s));
        vehicle.push(m);
    }
    (vehicle, cues)
}

#[test]
fn at_rest_the_platform_stays_home() {
    let law = OptimalWashout::new(OptimalParams::default(), 0.01).unwrap();
    let radius = law.spectral_radius();
    // stable, with the vestibular model's slow modes (30 s adaptation)
    assert!(radius < 1.0 && radius > 0.99, "{radius}");
    // the doubling settles in a few tens of passes, not tens of thousands
    for passes in law.design_passes() {
        assert!((5..=40).contains(&passes), "{passes}");
    }
    let mut law = law;
    for _ in 0..1000 {
        let cue = law.step(&rest().force_m_s2, &rest().rate_rad_s);
        assert_eq!(cue, Cue::default());
    }
}

/// A held surge is given by tilting nose down (gravity along +x, within
/// 3 °/s), the onset by acceleration; the platform comes back home, and
/// the pilot feels much more of the surge than on a platform at rest.
#[test]
fn a_sustained_surge_is_tilted_washed_out_and_felt() {
    let h = 0.01;
    let p = OptimalParams::default();
    let (vehicle, cues) = surge_run(p, 6000);
    let peak_x = cues
        .iter()
        .map(|c| c.position_m.x.abs())
        .fold(0.0, f64::max);
    let end = cues.last().unwrap();
    assert!(peak_x > 1e-3, "{peak_x}");
    assert!(
        end.position_m.x.abs() < 0.1 * peak_x,
        "{} of {peak_x}",
        end.position_m.x
    );
    assert!(end.velocity_m_s.norm() < 1e-3, "{}", end.velocity_m_s);
    assert!(cues[150].acceleration_m_s2.x > 0.0);
    assert!(cues[1000].rpy_rad.y < -1e-3, "{}", cues[1000].rpy_rad.y);
    for c in &cues {
        assert!(c.tilt_rate_rad_s[1].abs() <= p.tilt_rate_limit_rad_s + 1e-15);
        assert!(c.rpy_rad.x.abs() < 1e-12 && c.position_m.y.abs() < 1e-12);
    }
    // the cue is the motion its own rates make: held acceleration, held rate
    for w in cues.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let x = a.position_m.x + a.velocity_m_s.x * h + 0.5 * a.acceleration_m_s2.x * h * h;
        assert!(
            (b.position_m.x - x).abs() < 1e-12,
            "{} vs {x}",
            b.position_m.x
        );
        assert!((b.velocity_m_s.x - a.velocity_m_s.x - a.acceleration_m_s2.x * h).abs() < 1e-12);
        assert!((b.rpy_rad.y - a.rpy_rad.y - a.rpy_rate_rad_s.y * h).abs() < 1e-12);
    }
    let platform: Vec<VehicleMotion> = cues.iter().map(delivered).collect();
    let still = vec![rest(); vehicle.len()];
    let cued = judge(h, &vehicle, &platform);
    let none = judge(h, &vehicle, &still);
    assert!(
        cued.perceived_force_rms_error_m_s2 < 0.5 * none.perceived_force_rms_error_m_s2,
        "{} vs {}",
        cued.perceived_force_rms_error_m_s2,
        none.perceived_force_rms_error_m_s2
    );
}

/// With a tilt limit that binds, the regulator — which integrates the
/// limited rate — still settles where the unlimited law does; without the
/// limit the rate goes past it.
#[test]
fn a_binding_tilt_limit_settles_where_the_free_law_does() {
    let free = OptimalParams {
        tilt_rate_limit_rad_s: 1.0,
        ..OptimalParams::default()
    };
    let tight = OptimalParams {
        tilt_rate_limit_rad_s: 0.5f64.to_radians(),
        ..OptimalParams::default()
    };
    let (_, a) = surge_run(free, 8000);
    let (_, b) = surge_run(tight, 8000);
    let fastest = |c: &[Cue]| {
        c.iter()
            .map(|c| c.tilt_rate_rad_s[1].abs())
            .fold(0.0, f64::max)
    };
    assert!(
        fastest(&a) > tight.tilt_rate_limit_rad_s * 2.0,
        "{}",
        fastest(&a)
    );
    assert!((fastest(&b) - tight.tilt_rate_limit_rad_s).abs() < 1e-15);
    let (ea, eb) = (a.last().unwrap(), b.last().unwrap());
    assert!(
        (ea.rpy_rad.y - eb.rpy_rad.y).abs() < 1e-4,
        "{} vs {}",
        ea.rpy_rad.y,
        eb.rpy_rad.y
    );
    assert!((ea.position_m.x - eb.position_m.x).abs() < 1e-3);
}

#[test]
fn weights_that_cannot_make_filters_are_refused() {
    let bad = OptimalParams {
        position_weight: -1.0,
        ..OptimalParams::default()
    };
    let e = OptimalWashout::new(bad, 0.01).unwrap_err().to_string();
    assert!(e.contains("position_weight"), "{e}");
    let bad = OptimalParams {
        input_bandwidth_rad_s: f64::NAN,
        ..OptimalParams::default()
    };
    assert!(OptimalWashout::new(bad, 0.01).is_err());
}

const THREE_LAWS: &str = r#"
model = "../models/flight-sim-6-3.toml"
duration_s = 3.0

[[cueing]]
law = "classical washout"

[cueing.signal]
kind = "step"
amplitude_m_s2 = 1.0
start_s = 0.5

[[cueing]]
law = "optimal washout"

[cueing.signal]
kind = "step"
amplitude_m_s2 = 1.0
start_s = 0.5

[cueing.optimal]
position_weight = 900.0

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

/// The optimal washout runs in a scenario beside the other laws, its own
/// keys read (the file's weight, not the default) and checked by name.
#[test]
fn the_optimal_washout_runs_in_a_scenario_and_its_keys_are_checked() {
    let s = common::inline(THREE_LAWS);
    let labels: Vec<&str> = s.controllers.iter().map(|e| e.label.as_str()).collect();
    assert_eq!(labels, ["classical washout", "optimal washout", "mpc"]);
    let spec = s.controllers[1].cueing.as_ref().unwrap();
    let tuning = spec
        .config
        .as_any()
        .downcast_ref::<hexapod_cueing::optimal::OptimalConfig>()
        .expect("the optimal washout's settings")
        .optimal;
    assert_eq!(tuning.position_weight, 900.0);
    let runs = common::run_all(&s);
    let o = common::find(&runs, "optimal washout");
    assert!(o.summary.stopped.is_none());
    assert!(common::cueing(o).tilt_rate_max_rad_s <= 3f64.to_radians() + 1e-12);
    assert!(common::cueing(o).leg_margin_min_m > 0.010);
    for (from, to, key) in [
        (
            "position_weight = 900.0",
            "position_weight = -2.0",
            "cueing[1].optimal.position_weight",
        ),
        ("position_weight = 900.0", "stiffness = 1.0", "stiffness"),
        (
            "position_weight = 900.0",
            "input_bandwidth_rad_s = 0.0",
            "cueing[1].optimal.input_bandwidth_rad_s",
        ),
    ] {
        let text = THREE_LAWS.replace(from, to);
        let e =
            hexapod_sim::Scenario::from_toml_str(&text, common::scenario_path("inline-test.toml"))
                .unwrap_err()
                .to_string();
        assert!(e.contains(key), "{e}");
    }
}

/// The optimal washout's default is the searched tuning: on the shipped
/// signals its mean error ratio to the classical washout is below the
/// start's and below 1, with every leg 10 mm inside its stroke.
#[test]
fn the_default_optimal_washout_is_the_searched_tuning() {
    use hexapod_cueing::evaluate::{evaluate, evaluate_optimal, mean_ratio};
    use hexapod_cueing::optimal::START;
    use hexapod_sim::scenario::{cueing_scenarios, shipped_cases};
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let scenarios = cueing_scenarios(&dir).unwrap();
    assert_eq!(scenarios.len(), 11);
    let cases = shipped_cases(&scenarios);
    let model = &scenarios[0].model;
    let washout = evaluate(model, &Default::default(), 100.0, &cases);
    let tuned = evaluate_optimal(model, &OptimalParams::default(), 100.0, &cases);
    let start = evaluate_optimal(model, &START, 100.0, &cases);
    let (r_tuned, r_start) = (mean_ratio(&tuned, &washout), mean_ratio(&start, &washout));
    assert!(r_tuned < r_start && r_tuned < 1.0, "{r_tuned} vs {r_start}");
    assert!(
        tuned.leg_margin_min_m >= 0.010,
        "{}",
        tuned.leg_margin_min_m
    );
    assert!(tuned.tilt_rate_max_rad_s <= 3f64.to_radians() + 1e-12);
}
