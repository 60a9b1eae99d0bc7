//! Properties of the kinematics over the reachable workspace.

mod common;

use common::{config, flight_sim, pose, task_vector};
use hexapod_core::kinematics::{
    condition_number, forward, inverse_acceleration, inverse_position, inverse_velocity, FkError,
    FkOptions,
};
use hexapod_core::{Pose, TaskVector};
use nalgebra::{SymmetricEigen, Vector6};
use proptest::prelude::*;

proptest! {
    #![proptest_config(config(256))]

    /// FK(IK(x)) = x from a cold start at home. Lengths are solved to 1e-12 m
    /// and the condition number is below 10 here, so the pose is good to ~1e-11.
    #[test]
    fn fk_inverts_ik_over_workspace(x in pose()) {
        let model = flight_sim();
        let mut data = model.make_data();
        let q = *inverse_position(&model, &mut data, &x);
        let sol = forward(&model, &mut data, &q, model.home(), &FkOptions::default()).unwrap();
        let (dp, dr) = sol.pose.distance(&x);
        prop_assert!(dp < 1e-10 && dr < 1e-10, "{dp} m, {dr} rad after {} iterations", sol.iterations);
        prop_assert!(sol.iterations <= 8);
    }

    /// Warm-started from a pose 1 ms away at 1 m/s and 2 rad/s, Newton needs
    /// at most three steps (quadratic convergence from a 1e-3 error).
    #[test]
    fn fk_warm_start_converges_in_few_iterations(x in pose(), xd in task_vector(1.0, 2.0)) {
        let model = flight_sim();
        let mut data = model.make_data();
        let previous = x.perturbed(&(xd * -1e-3));
        let q = *inverse_position(&model, &mut data, &x);
        let sol = forward(&model, &mut data, &q, &previous, &FkOptions::default()).unwrap();
        prop_assert!(sol.iterations <= 3, "{} iterations", sol.iterations);
        prop_assert_eq!(data.fk_iterations, sol.iterations);
    }

    /// The analytic Jacobian against central differences of the lengths along
    /// the displacement the twist generates. h = 1e-6 gives truncation ~h² and
    /// round-off ~1e-16/h, both below 1e-9.
    #[test]
    fn jacobian_matches_central_differences(x in pose(), xd in task_vector(1.0, 1.0)) {
        let model = flight_sim();
        let mut data = model.make_data();
        let h = 1e-6;
        let plus = *inverse_position(&model, &mut data, &x.perturbed(&(xd * h)));
        let minus = *inverse_position(&model, &mut data, &x.perturbed(&(xd * -h)));
        inverse_position(&model, &mut data, &x);
        let analytic = data.jacobian * xd;
        let rates = *inverse_velocity(&model, &mut data, &xd);
        let fd = (plus - minus) / (2.0 * h);
        prop_assert!((analytic - fd).amax() < 1e-8, "{analytic} vs {fd}");
        prop_assert!((analytic - rates).amax() < 1e-14);
    }

    /// Leg accelerations against central differences of the leg rates along
    /// the path x(t) = x ⊕ (t·ẋ + ½t²·ẍ), whose twist is ẋ + t·ẍ to first
    /// order and whose second-order error cancels in the central difference.
    #[test]
    fn leg_accelerations_match_differentiated_rates(x in pose(), xd in task_vector(1.0, 2.0), xdd in task_vector(10.0, 20.0)) {
        let model = flight_sim();
        let mut data = model.make_data();
        let h = 1e-5;
        let mut rate_at = |t: f64| -> Vector6<f64> {
            let at = x.perturbed(&(xd * t + xdd * (0.5 * t * t)));
            inverse_position(&model, &mut data, &at);
            *inverse_velocity(&model, &mut data, &(xd + xdd * t))
        };
        let fd = (rate_at(h) - rate_at(-h)) / (2.0 * h);
        inverse_position(&model, &mut data, &x);
        inverse_velocity(&model, &mut data, &xd);
        let analytic = *inverse_acceleration(&model, &mut data, &xd, &xdd);
        prop_assert!((analytic - fd).amax() < 1e-6 * analytic.amax().max(1.0), "{analytic} vs {fd}");
    }
}

/// Lengths outside the stroke have no admissible pose: a typed error, not a pose.
#[test]
fn fk_rejects_lengths_outside_the_stroke() {
    let model = flight_sim();
    let mut data = model.make_data();
    let mut q = *inverse_position(&model, &mut data, model.home());
    q[3] = 1.7;
    let err = forward(&model, &mut data, &q, model.home(), &FkOptions::default()).unwrap_err();
    assert!(
        matches!(err, FkError::OutOfStroke { leg: 3, .. }),
        "{err:?}"
    );
    assert!(err
        .to_string()
        .contains("leg 4 length 1.7 m is outside its stroke"));
}

/// Lengths that no pose has (all at the stroke minimum but one at the maximum)
/// end in `NotConverged` or `Singular` within the cap, never in a wrong pose.
#[test]
fn fk_reports_failure_instead_of_a_wrong_pose() {
    let model = flight_sim();
    let mut data = model.make_data();
    let q = TaskVector::new(0.95, 0.95, 0.95, 0.95, 0.95, 1.6);
    let options = FkOptions {
        max_iterations: 20,
        ..FkOptions::default()
    };
    match forward(&model, &mut data, &q, model.home(), &options) {
        Ok(sol) => {
            // if a pose exists it must really have these lengths
            let got = *inverse_position(&model, &mut data, &sol.pose);
            assert!((got - q).amax() <= 1e-12);
        }
        Err(FkError::NotConverged { iterations, .. }) => assert!(iterations <= 20),
        Err(e) => assert!(matches!(e, FkError::Singular { .. }), "{e:?}"),
    }
}

/// The scaled condition number is √(λmax/λmin) of JₛᵀJₛ, computed here by an
/// independent eigen-decomposition; at home it is modest (well conditioned).
#[test]
fn condition_number_at_home_matches_eigenvalues() {
    let model = flight_sim();
    let mut data = model.make_data();
    inverse_position(&model, &mut data, model.home());
    let cond = condition_number(&model, &data);
    let mut js = data.jacobian;
    for c in 3..6 {
        js.column_mut(c).scale_mut(1.0 / 0.6);
    }
    let eig = SymmetricEigen::new(js.transpose() * js).eigenvalues;
    let expected = (eig.max() / eig.min()).sqrt();
    assert!(
        (cond - expected).abs() < 1e-9 * expected,
        "{cond} vs {expected}"
    );
    assert!(cond > 1.0 && cond < 10.0, "{cond}");
}

/// Leg lengths at home are 1.2604 m for every leg (the model's design figure).
#[test]
fn home_leg_lengths_are_1_2604_m() {
    let model = flight_sim();
    let mut data = model.make_data();
    let q = *inverse_position(
        &model,
        &mut data,
        &Pose::from_rpy(
            nalgebra::Vector3::new(0.0, 0.0, 1.0),
            nalgebra::Vector3::zeros(),
        ),
    );
    for i in 0..6 {
        assert!((q[i] - 1.2604).abs() < 5e-5, "leg {}: {}", i + 1, q[i]);
    }
}
