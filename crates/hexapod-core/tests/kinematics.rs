//! Properties of the kinematics over the reachable workspace of every shipped
//! model, and the failures of position kinematics as typed errors.

mod common;

use common::{config, machine_pose, machines, scaled, shipped, task_vector};
use hexapod_core::kinematics::{
    condition_number, forward, inverse_acceleration, inverse_position, inverse_velocity, FkError,
    FkOptions,
};
use hexapod_core::leg::{self, LegData, LinkBody, PusLeg, Rail};
use hexapod_core::{LegError, LegKind, Pose, TaskVector};
use nalgebra::{SymmetricEigen, Vector3, Vector6};
use proptest::prelude::*;

proptest! {
    #![proptest_config(config(512))]

    /// FK(IK(x)) = x from a cold start at home. Coordinates are solved to
    /// 1e-12 m and the scaled condition number is below ~20 here, so the pose
    /// is good to ~1e-11.
    #[test]
    fn fk_inverts_ik_over_workspace((k, x) in machine_pose()) {
        let model = &machines()[k].model;
        let mut data = model.make_data();
        let q = *inverse_position(model, &mut data, &x).unwrap();
        let sol = forward(model, &mut data, &q, model.home(), &FkOptions::default()).unwrap();
        let (dp, dr) = sol.pose.distance(&x);
        prop_assert!(dp < 1e-10 && dr < 1e-10, "{}: {dp} m, {dr} rad after {} iterations", model.name(), sol.iterations);
        prop_assert!(sol.iterations <= 8, "{}: {} iterations", model.name(), sol.iterations);
    }

    /// Warm-started from a pose 1 ms away at the machine's test speed, Newton
    /// needs at most three steps (quadratic convergence from a 1e-3 error).
    #[test]
    fn fk_warm_start_converges_in_few_iterations((k, x) in machine_pose(), u in task_vector(1.0, 1.0)) {
        let model = &machines()[k].model;
        let xd = scaled(k, &u, 1.0);
        let mut data = model.make_data();
        let previous = x.perturbed(&(xd * -1e-3));
        let q = *inverse_position(model, &mut data, &x).unwrap();
        let sol = forward(model, &mut data, &q, &previous, &FkOptions::default()).unwrap();
        prop_assert!(sol.iterations <= 3, "{}: {} iterations", model.name(), sol.iterations);
        prop_assert_eq!(data.fk_iterations, sol.iterations);
    }

    /// The analytic Jacobian against central differences of `q` along the
    /// displacement the twist generates. h = 1e-6 gives truncation ~h²·|q'''|
    /// and round-off ~1e-16/h, both below 1e-9 at these speeds.
    #[test]
    fn jacobian_matches_central_differences((k, x) in machine_pose(), u in task_vector(1.0, 1.0)) {
        let model = &machines()[k].model;
        let xd = scaled(k, &u, 1.0);
        let mut data = model.make_data();
        let h = 1e-6;
        let plus = *inverse_position(model, &mut data, &x.perturbed(&(xd * h))).unwrap();
        let minus = *inverse_position(model, &mut data, &x.perturbed(&(xd * -h))).unwrap();
        inverse_position(model, &mut data, &x).unwrap();
        let analytic = data.jacobian * xd;
        let rates = *inverse_velocity(model, &mut data, &xd);
        let fd = (plus - minus) / (2.0 * h);
        prop_assert!((analytic - fd).amax() < 1e-8, "{}: {analytic} vs {fd}", model.name());
        prop_assert!((analytic - rates).amax() < 1e-14);
    }

    /// Accelerations of `q` against central differences of the rates along
    /// the path x(t) = x ⊕ (t·ẋ + ½t²·ẍ), whose twist is ẋ + t·ẍ to first
    /// order and whose second-order error cancels in the central difference.
    #[test]
    fn joint_accelerations_match_differentiated_rates((k, x) in machine_pose(), u in task_vector(1.0, 1.0), w in task_vector(1.0, 1.0)) {
        let model = &machines()[k].model;
        let (xd, xdd) = (scaled(k, &u, 1.0), scaled(k, &w, 10.0));
        let mut data = model.make_data();
        let h = 1e-5;
        let mut rate_at = |t: f64| -> Vector6<f64> {
            let at = x.perturbed(&(xd * t + xdd * (0.5 * t * t)));
            inverse_position(model, &mut data, &at).unwrap();
            *inverse_velocity(model, &mut data, &(xd + xdd * t))
        };
        let fd = (rate_at(h) - rate_at(-h)) / (2.0 * h);
        inverse_position(model, &mut data, &x).unwrap();
        inverse_velocity(model, &mut data, &xd);
        let analytic = *inverse_acceleration(model, &mut data, &xd, &xdd);
        prop_assert!((analytic - fd).amax() < 1e-6 * analytic.amax().max(1.0), "{}: {analytic} vs {fd}", model.name());
    }

    /// The other branch of a PUS leg is the other root of Kim et al.'s
    /// quadratic (6): both slider positions put the link's end on the joint,
    /// and they are symmetric about the foot of the joint on the rail.
    #[test]
    fn both_pus_branches_solve_the_constraint((k, x) in machine_pose()) {
        let model = &machines()[k].model;
        let mut data = model.make_data();
        inverse_position(model, &mut data, &x).unwrap();
        for (i, spec) in model.legs().iter().enumerate() {
            let LegKind::Pus(pus) = &spec.kind else { continue };
            let q = data.q_m[i];
            let mut other = pus.clone();
            other.branch = -pus.branch;
            let mut ld = LegData { joint_b_m: data.legs[i].joint_b_m, ..LegData::default() };
            let q_other = match leg::position(&LegKind::Pus(other), &mut ld) {
                Ok(q) => q,
                // the other branch may be near its own singularity
                Err(LegError::SerialSingularity { .. }) => continue,
                Err(e) => panic!("{e}"),
            };
            let d = data.legs[i].joint_b_m - pus.rail.start_b_m;
            let a = pus.rail.direction_b;
            prop_assert!(((q + q_other) * 0.5 - a.dot(&d)).abs() < 1e-12);
            for s in [q, q_other] {
                prop_assert!(((d - a * s).norm() - pus.link_length_m).abs() < 1e-12);
            }
            prop_assert!((q - q_other).abs() > 1e-6);
        }
    }
}

/// A PUS leg on a rail along x from the origin with a 1 m link and the
/// default 5° margin, branch −1.
fn test_rail_leg() -> LegKind {
    LegKind::Pus(PusLeg::new(
        Rail {
            start_b_m: Vector3::zeros(),
            direction_b: Vector3::x(),
            length_m: 2.0,
        },
        1.0,
        -1.0,
        1.0,
        LinkBody {
            mass_kg: 1.0,
            com_from_slider_joint_m: 0.5,
            transverse_inertia_kg_m2: 0.1,
        },
        0.0,
        5f64.to_radians(),
    ))
}

/// A joint further from the rail than the link is long has no slider
/// position: `Unreachable`, with the negative discriminant, not NaN.
#[test]
fn pus_joint_beyond_the_link_is_unreachable() {
    let kind = test_rail_leg();
    let mut ld = LegData {
        joint_b_m: Vector3::new(0.7, 0.8, 0.62),
        ..LegData::default()
    };
    // distance to the rail line √(0.8² + 0.62²) = 1.0121 m > 1 m
    match leg::position(&kind, &mut ld) {
        Err(LegError::Unreachable { discriminant_m2 }) => {
            assert!((discriminant_m2 - (1.0 - 0.64 - 0.3844)).abs() < 1e-12)
        }
        other => panic!("{other:?}"),
    }
}

/// A link within the margin of perpendicular to its rail is the serial
/// singularity: at 0.999 m from the rail line the link makes asin(√(1 −
/// 0.999²)) = 2.56° with the perpendicular plane, inside the 5° margin; at
/// 0.99 m, 8.1°, it is outside and the gradient is `u/(u·a)`.
#[test]
fn pus_link_near_perpendicular_is_the_serial_singularity() {
    let kind = test_rail_leg();
    let mut ld = LegData {
        joint_b_m: Vector3::new(0.7, 0.999, 0.0),
        ..LegData::default()
    };
    match leg::position(&kind, &mut ld) {
        Err(LegError::SerialSingularity {
            angle_deg,
            margin_deg,
        }) => {
            let expected = (1.0f64 - 0.999 * 0.999).sqrt().asin().to_degrees();
            assert!((angle_deg - expected).abs() < 1e-9, "{angle_deg}");
            assert!((margin_deg - 5.0).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    ld.joint_b_m = Vector3::new(0.7, 0.99, 0.0);
    let q = leg::position(&kind, &mut ld).unwrap();
    let c = (1.0f64 - 0.99 * 0.99).sqrt();
    assert!((q - (0.7 - c)).abs() < 1e-12);
    assert!((ld.transmission - c).abs() < 1e-12);
    assert!((ld.gradient_b - ld.axis_b / c).amax() < 1e-12);
}

/// A platform pose no slider can follow gives the leg and the reason, and
/// FK started from it says it left the reachable poses.
#[test]
fn unreachable_pose_is_a_typed_error() {
    let model = shipped("hexaslide.toml");
    let mut data = model.make_data();
    let far = Pose::from_rpy(Vector3::new(0.0, 0.0, 1.5), Vector3::zeros());
    let err = inverse_position(model, &mut data, &far).unwrap_err();
    assert!(matches!(err.error, LegError::Unreachable { .. }), "{err:?}");
    assert!(
        err.to_string().starts_with("leg 1: no position reaches"),
        "{err}"
    );
    let q = *inverse_position(model, &mut data, model.home()).unwrap();
    let fk = forward(model, &mut data, &q, &far, &FkOptions::default()).unwrap_err();
    assert!(
        matches!(fk, FkError::Unreachable { iterations: 0, .. }),
        "{fk:?}"
    );
}

/// Two sliders on one rail (the Hexaglide's legs 1 and 2) have the same rail
/// and reach their joints from either side of them.
#[test]
fn two_sliders_share_a_rail() {
    let model = shipped("hexaglide.toml");
    let (LegKind::Pus(a), LegKind::Pus(b)) = (&model.legs()[0].kind, &model.legs()[1].kind) else {
        panic!("the Hexaglide has PUS legs");
    };
    assert_eq!(a.rail, b.rail);
    let mut data = model.make_data();
    let q = *inverse_position(model, &mut data, model.home()).unwrap();
    // leg 1 ahead of its joint (x = 0.07 m), leg 2 behind its own (x = −0.07 m)
    assert!(q[0] - 1.2 > 0.07 && q[1] - 1.2 < -0.07, "{q}");
}

/// Coordinates outside a joint's range have no admissible pose: a typed
/// error, not a pose (a leg's stroke, a slider's rail).
#[test]
fn fk_rejects_coordinates_outside_the_range() {
    let model = &machines()[0].model;
    let mut data = model.make_data();
    let mut q = *inverse_position(model, &mut data, model.home()).unwrap();
    q[3] = 1.7;
    let err = forward(model, &mut data, &q, model.home(), &FkOptions::default()).unwrap_err();
    assert!(matches!(err, FkError::OutOfRange { leg: 3, .. }), "{err:?}");
    assert!(err
        .to_string()
        .contains("leg 4 joint at 1.7 m is outside its range [0.95, 1.6] m"));

    let model = shipped("hexaslide.toml");
    let mut data = model.make_data();
    let mut q = *inverse_position(model, &mut data, model.home()).unwrap();
    q[5] = -0.01;
    let err = forward(model, &mut data, &q, model.home(), &FkOptions::default()).unwrap_err();
    assert!(matches!(err, FkError::OutOfRange { leg: 5, .. }), "{err:?}");
}

/// Coordinates that no pose has end in `NotConverged`, `Singular` or
/// `Unreachable` within the cap, never in a wrong pose.
#[test]
fn fk_reports_failure_instead_of_a_wrong_pose() {
    let cases = [
        ("flight-sim-6-3.toml", [0.95, 0.95, 0.95, 0.95, 0.95, 1.6]),
        ("hexaslide.toml", [0.0, 0.0, 0.0, 0.0, 0.0, 0.5]),
        ("hexaglide.toml", [2.4, 0.0, 2.4, 0.0, 0.0, 2.4]),
    ];
    for (name, q) in cases {
        let model = shipped(name);
        let mut data = model.make_data();
        let q = TaskVector::from(q);
        let options = FkOptions {
            max_iterations: 20,
            ..FkOptions::default()
        };
        match forward(model, &mut data, &q, model.home(), &options) {
            Ok(sol) => {
                // if a pose exists it must really have these coordinates
                let got = *inverse_position(model, &mut data, &sol.pose).unwrap();
                assert!((got - q).amax() <= 1e-12, "{name}");
            }
            Err(FkError::NotConverged { iterations, .. }) => assert!(iterations <= 20),
            Err(e) => assert!(
                matches!(e, FkError::Singular { .. } | FkError::Unreachable { .. }),
                "{name}: {e:?}"
            ),
        }
    }
}

/// The scaled condition number is √(λmax/λmin) of JₛᵀJₛ, computed here by an
/// independent eigen-decomposition with the rotational columns divided by the
/// RMS platform-joint radius; at home it is 1.85 for the flight simulator,
/// 2.00 for the HexaSlide and 4.57 for the Hexaglide.
#[test]
fn condition_number_at_home_matches_eigenvalues() {
    for (m, expected_at_home) in machines().iter().zip([1.8502, 2.0023, 4.5740, 4.5740]) {
        let model = &m.model;
        let mut data = model.make_data();
        inverse_position(model, &mut data, model.home()).unwrap();
        let cond = condition_number(model, &data);
        let rms = (model
            .legs()
            .iter()
            .map(|l| l.platform_joint_p_m.norm_squared())
            .sum::<f64>()
            / 6.0)
            .sqrt();
        let mut js = data.jacobian;
        for c in 3..6 {
            js.column_mut(c).scale_mut(1.0 / rms);
        }
        let eig = SymmetricEigen::new(js.transpose() * js).eigenvalues;
        let expected = (eig.max() / eig.min()).sqrt();
        assert!(
            (cond - expected).abs() < 1e-9 * expected,
            "{cond} vs {expected}"
        );
        assert!(
            (cond - expected_at_home).abs() < 5e-5,
            "{}: {cond}",
            model.name()
        );
    }
}

/// Home coordinates: legs of 1.2604 m on the flight simulator (its design
/// figure); sliders at 0.2529413 m on the HexaSlide; on the Hexaglide
/// 1.906789, 0.493211, 2.028665, 0.371335, 1.906789, 0.493211 m — each from
/// eq. (1) by hand: e.g. leg 1, d = (1.27, 0.4, −0.53), a·d = 1.27,
/// k = 1.27² − |d|² + 0.92² = 0.4055, q = 1.27 + √k.
#[test]
fn home_coordinates_match_the_design() {
    let cases: [(&str, [f64; 6], f64); 3] = [
        ("flight-sim-6-3.toml", [1.2604; 6], 5e-5),
        ("hexaslide.toml", [0.2529413; 6], 5e-8),
        (
            "hexaglide.toml",
            [1.906789, 0.493211, 2.028665, 0.371335, 1.906789, 0.493211],
            5e-7,
        ),
    ];
    for (name, expected, tol) in cases {
        let model = shipped(name);
        let mut data = model.make_data();
        let q = *inverse_position(model, &mut data, model.home()).unwrap();
        for i in 0..6 {
            assert!(
                (q[i] - expected[i]).abs() < tol,
                "{name} leg {}: {}",
                i + 1,
                q[i]
            );
        }
    }
    let k: f64 = 1.27f64.powi(2) - (1.27f64.powi(2) + 0.16 + 0.2809) + 0.92f64.powi(2);
    assert!((1.27 + k.sqrt() - 1.906789).abs() < 5e-7);
}

/// The model of the HexaSlide (polar rails) puts its rails where its
/// design says: starts on r = 0.8 m, directions inward and up at 20°.
#[test]
fn hexaslide_rails_are_inclined_inward_at_20_degrees() {
    let model = shipped("hexaslide.toml");
    let phi = [-10.0f64, 10.0, 110.0, 130.0, 230.0, 250.0];
    for (leg, phi) in model.legs().iter().zip(phi) {
        let LegKind::Pus(p) = &leg.kind else {
            panic!("PUS legs")
        };
        let (s, c) = phi.to_radians().sin_cos();
        let e = 20f64.to_radians();
        let a = Vector3::new(-c * e.cos(), -s * e.cos(), e.sin());
        assert!((p.rail.direction_b - a).amax() < 1e-15);
        assert!((p.rail.start_b_m - Vector3::new(0.8 * c, 0.8 * s, 0.0)).amax() < 1e-15);
        assert_eq!((leg.range.min_m, leg.range.max_m), (0.0, 0.5));
    }
}

/// The workspace strategy reaches every shipped machine often: a machine
/// whose reach the filter rejected wholesale would leave its properties
/// untested without a failure.
#[test]
fn every_machine_is_sampled() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::new(config(1));
    let strategy = machine_pose();
    let mut count = [0usize; common::SHIPPED.len()];
    for _ in 0..400 {
        let (k, _) = strategy.new_tree(&mut runner).unwrap().current();
        count[k] += 1;
    }
    assert!(count.iter().all(|&c| c > 60), "{count:?}");
}
