//! One `step` of every controller at a known state, against the law's value
//! computed here another way: from the engine's matrices (`M`, `C`, `G`, the
//! bias, `J`) rather than through the path the controller takes (inverse
//! dynamics, regressors), or by hand at home.

use hexapod_control::adaptive_sliding::{AdaptiveSliding, AdaptiveSlidingGains, DeadZone};
use hexapod_control::computed_torque::{ComputedTorque, ComputedTorqueGains};
use hexapod_control::direct_sliding_mode::{DirectSlidingMode, DirectSlidingModeGains, Switching};
use hexapod_control::laws::sat;
use hexapod_control::pd::{JointPd, JointPdGains};
use hexapod_control::robust_adaptive_joint::{
    AdaptationSignal, Composite, Gravity, LoopDesign, Regressor, RobustAdaptiveJoint,
    RobustAdaptiveJointConfig,
};
use hexapod_control::{ControlInput, Controller, Measurement, Reference};
use hexapod_core::dynamics::{self, newton_euler, FrictionMode};
use hexapod_core::kinematics::inverse_position;
use hexapod_core::math::so3::Euler;
use hexapod_core::{Model, Pose, TaskVector};
use nalgebra::{Matrix6, Vector3, Vector6};

mod common;

use common::{flight_sim, measure};

/// A reference on a brisk motion and a measured state off it.
fn state(model: &Model) -> (Reference, Measurement) {
    let mut data = model.make_data();
    let x = Vector6::new(0.03, -0.02, 1.04, 0.05, -0.04, 0.08);
    let xd = Vector6::new(0.2, -0.1, 0.15, 0.3, -0.2, 0.25);
    let xdd = Vector6::new(1.0, 0.5, -0.8, 2.0, -1.5, 1.0);
    let r = Reference::from_coordinates(model, &mut data, 0.4, &x, &xd, &xdd).unwrap();
    let pose = r
        .pose
        .perturbed(&TaskVector::new(2e-3, -1e-3, 1.5e-3, 4e-3, -3e-3, 2e-3));
    let twist = r.twist + TaskVector::new(0.02, -0.015, 0.01, 0.03, 0.02, -0.025);
    (r, measure(model, pose, twist))
}

fn input<'a>(r: &'a Reference, m: &'a Measurement) -> ControlInput<'a> {
    ControlInput {
        time_s: 0.4,
        period_s: 1e-3,
        measured: m,
        reference: r,
        reference_mid: r,
        reference_ahead: r,
    }
}

/// Relative size of the difference of two force vectors.
fn rel(a: &TaskVector, b: &TaskVector) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
}

/// Joint PD at home with given errors in q and q̇: `k Δq + d Δq̇` plus the
/// static force 134.058280307 N per leg (hand statics, `hexapod-core`'s
/// dynamics tests).
#[test]
fn joint_pd_step_is_stiffness_damping_and_the_static_force() {
    let model = flight_sim();
    let mut data = model.make_data();
    let q0 = *inverse_position(&model, &mut data, model.home()).unwrap();
    let r = Reference::at_rest(&model, &mut data, 0.0, model.home()).unwrap();
    let dq = Vector6::new(1e-4, -2e-4, 3e-4, 0.0, -1e-4, 5e-5);
    let dqd = Vector6::new(0.01, 0.0, -0.02, 0.005, 0.0, 0.01);
    let m = Measurement {
        q_m: q0 + dq,
        qd_m_s: dqd,
        pose: *model.home(),
        twist: TaskVector::zeros(),
    };
    let (k, d) = (2e5, 3e3);
    let mut pd = JointPd::new(
        &model,
        JointPdGains {
            stiffness_n_m: k,
            damping_n_s_m: d,
            gravity_compensation: true,
        },
    );
    let f = pd.step(&input(&r, &m)).unwrap();
    let expected = -dq * k - dqd * d + Vector6::repeat(134.058_280_307);
    assert!((f - expected).amax() < 1e-6, "{f} vs {expected}");
}

/// Computed torque without hold compensation or friction: `J⁻ᵀ(M ẍ_c + h)`
/// with `ẍ_c = ẍ_d + K_d(ẋ_d − ẋ) + K_p e`, from the mass matrix and the bias.
#[test]
fn computed_torque_step_is_mass_matrix_times_commanded_acceleration_plus_bias() {
    let model = flight_sim();
    let (r, m) = state(&model);
    let wn = std::f64::consts::TAU * 12.0;
    let mut ct = ComputedTorque::new(
        &model,
        ComputedTorqueGains {
            natural_frequency_hz: 12.0,
            damping_ratio: 0.8,
            hold_compensation: false,
            friction: FrictionMode::Excluded,
        },
    );
    let f = ct.step(&input(&r, &m)).unwrap();

    let mut data = model.make_data();
    inverse_position(&model, &mut data, &m.pose).unwrap();
    let mass = *dynamics::mass_matrix(&model, &mut data);
    let h = *newton_euler::generalized_force(&model, &mut data, &m.twist, &TaskVector::zeros());
    let e = m.pose.displacement_to(&r.pose);
    let acc = r.accel + (r.twist - m.twist) * (2.0 * 0.8 * wn) + e * (wn * wn);
    let expected = data
        .jacobian
        .transpose()
        .lu()
        .solve(&(mass * acc + h))
        .unwrap();
    assert!(rel(&f, &expected) < 1e-9, "{f} vs {expected}");
}

/// Computed torque at the middle of the hold reads only the task-space
/// part of the reference there (it says so, `MidReference::TaskSpace`): its
/// step with the task-space reference, whose joint fields are NaN, is its
/// step with the full one to the last bit, and the task-space reference is
/// the full one's task-space part exactly.
#[test]
fn computed_torque_needs_only_the_task_space_of_the_mid_reference() {
    use hexapod_control::MidReference;
    let model = flight_sim();
    let (r, m) = state(&model);
    let (x, xd, xdd) = (
        r.coordinates,
        r.coordinate_rates,
        r.coordinate_accelerations,
    );
    let task = Reference::task_space(r.time_s, &x, &xd, &xdd);
    assert_eq!(
        (task.pose, task.twist, task.accel),
        (r.pose, r.twist, r.accel)
    );
    assert!(task
        .q_m
        .iter()
        .chain(&task.qd_m_s)
        .chain(&task.qdd_m_s2)
        .all(|q| q.is_nan()));
    let gains = ComputedTorqueGains {
        natural_frequency_hz: 12.0,
        damping_ratio: 0.8,
        hold_compensation: true,
        friction: FrictionMode::Included,
    };
    let mut ct = ComputedTorque::new(&model, gains);
    assert_eq!(ct.mid_reference(), MidReference::TaskSpace);
    let full = ct.step(&input(&r, &m)).unwrap();
    let with_task = ct
        .step(&ControlInput {
            reference_mid: &task,
            ..input(&r, &m)
        })
        .unwrap();
    assert_eq!(full, with_task);
    let plain = ComputedTorque::new(
        &model,
        ComputedTorqueGains {
            hold_compensation: false,
            ..gains
        },
    );
    assert_eq!(plain.mid_reference(), MidReference::None);
}

/// Iqbal & Bhatti's tracker (3.26) in matrix form:
/// `u = J_q⁻ᵀ(M_q q̈_c + C q̇ + G)` with `J_q = J H`, `M_q = HᵀMH`,
/// `C q̇ + G = Hᵀ(M Ḣ q̇ + h)` and `q̈_c = q̈_d − Λ ė − K_d sat(s/δ)` — for both
/// conventions of Euler angles, each with its own `H`.
#[test]
fn direct_sliding_mode_step_is_the_tracker_in_pose_coordinates() {
    let model = flight_sim();
    let (r, m) = state(&model);
    for euler in [Euler::Zyx, Euler::Xyz] {
        let (lambda, kd, delta) = (5.0, 15.0, 0.01);
        let mut dsm = DirectSlidingMode::new(
            &model,
            DirectSlidingModeGains {
                lambda,
                switching_gain: kd,
                switching: Switching::Saturation {
                    boundary_layer: delta,
                },
                euler,
            },
        );
        let u = dsm.step(&input(&r, &m)).unwrap();

        // pose coordinates of the state and the reference, in this convention
        let coords = |pose: &Pose, twist: &TaskVector, accel: Option<&TaskVector>| {
            let eta = euler.angles(&pose.rotation);
            let w = Vector3::new(twist[3], twist[4], twist[5]);
            let rate = euler.rates_from_angular_velocity(&eta, &w).unwrap();
            let p = pose.position_m;
            let q = Vector6::new(p.x, p.y, p.z, eta.x, eta.y, eta.z);
            let qd = Vector6::new(twist[0], twist[1], twist[2], rate.x, rate.y, rate.z);
            let qdd = accel.map(|a| {
                let al = Vector3::new(a[3], a[4], a[5]);
                let ed = euler.rate_matrix_derivative(&eta, &rate);
                let eta_dd = euler.rate_matrix(&eta).try_inverse().unwrap() * (al - ed * rate);
                Vector6::new(a[0], a[1], a[2], eta_dd.x, eta_dd.y, eta_dd.z)
            });
            (q, qd, qdd, eta, rate)
        };
        let (q, qd, _, eta, rate) = coords(&m.pose, &m.twist, None);
        let (q_d, qd_d, qdd_d, _, _) = coords(&r.pose, &r.twist, Some(&r.accel));
        let e = q - q_d;
        let e_dot = qd - qd_d;
        let s = e * lambda + e_dot;
        let qdd_c = qdd_d.unwrap() - e_dot * lambda - s.map(|x| kd * sat(x / delta));

        // the model's matrices in pose coordinates
        let mut data = model.make_data();
        inverse_position(&model, &mut data, &m.pose).unwrap();
        let mass = *dynamics::mass_matrix(&model, &mut data);
        let h = *newton_euler::generalized_force(&model, &mut data, &m.twist, &TaskVector::zeros());
        let mut hm = Matrix6::identity();
        hm.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&euler.rate_matrix(&eta));
        let mut hd = Matrix6::zeros();
        hd.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&euler.rate_matrix_derivative(&eta, &rate));
        let m_q = hm.transpose() * mass * hm;
        let cg = hm.transpose() * (mass * hd * qd + h);
        let j_q = data.jacobian * hm;
        let expected = j_q.transpose().lu().solve(&(m_q * qdd_c + cg)).unwrap();
        assert!(rel(&u, &expected) < 1e-9, "{euler:?}: {u} vs {expected}");
    }
}

/// Wu & Gu's law (7) with the true payload in Slotine–Li form:
/// `J⁻ᵀ(M Ẍ_r + C Ẋ_r + G + Jᵀf(q̇) − K_D s − k ⊙ sat(s/Φ))` with
/// `k_i = Σ_j |(Jᵀσ)_ij| p̃_r + D̃ + η` (8), from `M`, `C`, `G` as matrices;
/// and one step of (11) without dead zone: `p̂ ← p̂ − Γ T Y_aᵀ s`, with
/// `Y_a p_a` the payload's part of `M Ẍ_r + C Ẋ_r + G`.
#[test]
fn adaptive_sliding_step_is_law_7_in_slotine_li_form() {
    let model = flight_sim();
    let (r, m) = state(&model);
    let p_a = Vector6::new(45.2, 11.9, 12.6, 11.3, 11.3, 2.825);
    let gains = AdaptiveSlidingGains {
        dead_zone: DeadZone::None,
        sigma: 0.0,
        ..AdaptiveSlidingGains::paper()
    };
    let mut ctl = AdaptiveSliding::new(&model, gains, p_a);
    let f = ctl.step(&input(&r, &m)).unwrap();

    let g = &gains;
    // Ẋ_r = Ẋ_d − Λ X̃ and its derivative, with θ̇ = J_l⁻¹(θ)(ω − R R_dᵀ ω_d)
    let x_tilde = r.pose.displacement_to(&m.pose);
    let xd_r = r.twist - x_tilde * g.lambda;
    let theta = x_tilde.fixed_rows::<3>(3).into_owned();
    let e = (m.pose.rotation * r.pose.rotation.inverse()).to_rotation_matrix();
    let w_err = m.twist.fixed_rows::<3>(3) - e * r.twist.fixed_rows::<3>(3);
    let theta_dot = hexapod_core::math::so3::left_jacobian_inverse(&theta) * w_err;
    let v_err = m.twist.fixed_rows::<3>(0) - r.twist.fixed_rows::<3>(0);
    let x_tilde_dot = TaskVector::new(
        v_err.x,
        v_err.y,
        v_err.z,
        theta_dot.x,
        theta_dot.y,
        theta_dot.z,
    );
    let xdd_r = r.accel - x_tilde_dot * g.lambda;
    let s = m.twist - xd_r;
    let mut data = model.make_data();
    inverse_position(&model, &mut data, &m.pose).unwrap();
    let mass = *dynamics::mass_matrix(&model, &mut data);
    let c = dynamics::coriolis_matrix(&model, &mut data, &m.twist);
    let grav = dynamics::gravity(&model, &data);
    let jt = data.jacobian.transpose();
    let mut friction = Vector6::zeros();
    let mut k = Vector6::repeat(g.disturbance_bound + g.reaching);
    for (i, leg) in model.legs().iter().enumerate() {
        let qd = data.qd_m_s[i];
        friction[i] = leg.friction.force_n(qd);
        let col = jt.column(i) * leg.friction.sigma(qd);
        k += col.abs() * g.friction_bound_n;
    }
    let wrench = mass * xdd_r + c * xd_r + grav + jt * friction
        - s * g.damping
        - Vector6::from_fn(|i, _| k[i] * sat(s[i] / g.boundary_layer));
    let expected = jt.lu().solve(&wrench).unwrap();
    assert!(rel(&f, &expected) < 1e-9, "{f} vs {expected}");

    // (11): the payload's columns are the difference of the law with the payload and without
    let p_hat = *ctl.estimates();
    let light = model.believed(&hexapod_core::Belief {
        mass_scale: 1e-9,
        inertia_scale: 1e-9,
        ..hexapod_core::Belief::default()
    });
    let mut ld = light.make_data();
    inverse_position(&light, &mut ld, &m.pose).unwrap();
    let with = dynamics::slotine_li(&model, &mut data, &m.twist, &xd_r, &xdd_r);
    let without = dynamics::slotine_li(&light, &mut ld, &m.twist, &xd_r, &xdd_r);
    // Y_a p_a = with − without (the payload's part, up to the 1e-9 left of it)
    let ya_pa = with - without;
    let step = p_hat - p_a;
    // Y_aᵀ s · p_a = (Y_a p_a)ᵀ s: the step projected on p_a is −ΓT (Y_a p_a)·s
    let expected_projection = -g.adaptation_gain * 1e-3 * ya_pa.dot(&s);
    assert!(
        (step.dot(&p_a) - expected_projection).abs() < 1e-6 * expected_projection.abs().max(1e-9),
        "{} vs {expected_projection}",
        step.dot(&p_a)
    );
}

/// The Kim, Kim & Ryu settings these tests use: the gains given as the
/// paper's, so that the law is evaluated from numbers written here.
fn kim(regressor: Regressor, gamma: [f64; 4]) -> RobustAdaptiveJointConfig {
    RobustAdaptiveJointConfig {
        design: LoopDesign::Gains {
            a1_per_s: 80.0,
            a0_per_s2: 1600.0,
            b1_n_s_m: 1.2e4,
            b2_n_m: 2.5e6,
        },
        robust_gain_n: 100.0,
        boundary_layer_m_s: 5e-3,
        nominal_mass_kg: Some(90.0),
        adaptation_gains: gamma,
        regressor,
        adaptation_signal: AdaptationSignal::Sliding,
        bounds: [None; 4],
        initial: (Some(90.0), [10.0, 5.0, 2.0]),
        friction_feedforward: None,
        composite: None,
        gravity: None,
    }
}

/// A joint-space reference and measurement per axis: `(q_d, q̇_d, q̈_d, q, q̇)`.
fn joint_state(model: &Model, axes: [(f64, f64, f64, f64, f64); 6]) -> (Reference, Measurement) {
    let mut data = model.make_data();
    let mut r = Reference::at_rest(model, &mut data, 0.0, model.home()).unwrap();
    let mut m = measure(model, *model.home(), TaskVector::zeros());
    for (i, (q_d, qd_d, qdd_d, q, qd)) in axes.into_iter().enumerate() {
        (r.q_m[i], r.qd_m_s[i], r.qdd_m_s2[i]) = (q_d, qd_d, qdd_d);
        (m.q_m[i], m.qd_m_s[i]) = (q, qd);
    }
    (r, m)
}

/// Two steps of Kim, Kim & Ryu's law (16) with the paper's regressor,
/// against the formula evaluated here: the integrals by rectangles,
/// `s = ė + a1 e + a0 ∫e`, `q̈_r = q̈_d − a1 ė − a0 e`,
/// `u = m̂ q̈_r + ĉ q̇ + k̂ q + f̂ sgn q̇ − b1 s − b2 ∫s − h sat(s/Φ)`, and
/// the adaptation (24) on the axes outside the layer only.
#[test]
fn kim_step_is_law_16_with_adaptation_24() {
    let model = common::hexaslide();
    let gamma = [2e5, 3e4, 1e3, 50.0];
    let mut c = RobustAdaptiveJoint::new(&model, &kim(Regressor::Measured, gamma));
    // axis 0 and 3 outside the layer (|s| ≥ 5 mm/s), the others inside
    let axes = [
        (0.25, 0.05, 0.02, 0.25004, 0.062),
        (0.30, -0.04, 0.01, 0.29999, -0.0405),
        (0.20, 0.0, 0.0, 0.200002, 0.001),
        (0.35, -0.02, -0.03, 0.3498, -0.015),
        (0.28, 0.03, 0.0, 0.28, 0.03),
        (0.22, 0.01, 0.05, 0.220001, 0.0095),
    ];
    let (r, m) = joint_state(&model, axes);
    let t = 1e-3;
    let (a1, a0, b1, b2, h, phi) = (80.0, 1600.0, 1.2e4, 2.5e6, 100.0, 5e-3);
    let mut theta = [[90.0, 10.0, 5.0, 2.0]; 6];
    let (mut ie, mut is) = ([0.0; 6], [0.0; 6]);
    for tick in 0..2 {
        let u = c.step(&input(&r, &m)).unwrap();
        for (i, &(q_d, qd_d, qdd_d, q, qd)) in axes.iter().enumerate() {
            let (e, ed) = (q - q_d, qd - qd_d);
            ie[i] += t * e;
            let s = ed + a1 * e + a0 * ie[i];
            is[i] += t * s;
            let qdd_r = qdd_d - a1 * ed - a0 * e;
            let y = [qdd_r, qd, q, qd.signum()];
            let th = theta[i];
            let want = th[0] * y[0] + th[1] * y[1] + th[2] * y[2] + th[3] * y[3]
                - b1 * s
                - b2 * is[i]
                - h * sat(s / phi);
            assert!(
                (u[i] - want).abs() < 1e-9 * want.abs().max(1.0),
                "tick {tick} axis {i}: {} vs {want}",
                u[i]
            );
            assert!((c.sliding()[i] - s).abs() < 1e-15);
            if s.abs() >= phi {
                for k in 0..4 {
                    theta[i][k] -= t * gamma[k] * y[k] * s;
                }
            }
            let got = c.estimates_of(i);
            for k in 0..4 {
                assert!((got[k] - theta[i][k]).abs() < 1e-9 * theta[i][k].abs().max(1.0));
            }
        }
        if tick == 0 {
            // the chosen states sit where the test says they do
            assert!(c.sliding()[0].abs() >= phi && c.sliding()[3].abs() >= phi);
            assert!(c.sliding()[1].abs() < phi && c.sliding()[2].abs() < phi);
        }
    }
}

/// One step of the composite law by hand: the gravity term `ĝ g` with `g`
/// the static forces of the model at the reference pose, the prediction
/// error `ε = θ̂ᵀ[q̈_d, q̇_d, q_d, sgn q̇_d, g] − u` and the first step of
/// recursive least squares from `P(0) = diag(σ²)/σ_n²`,
/// `θ̂ ← θ̂ − P φ ε/(1 + φᵀPφ)`, on the axes where `|q̇_d| ≥ 10 mm/s`; the
/// others (and the tracking term, whose gains are 0) leave their estimates.
#[test]
fn kim_composite_step_is_least_squares_on_the_prediction_error() {
    let model = common::hexaslide();
    let mut config = kim(Regressor::Desired, [0.0; 4]);
    let (prior, noise, g_prior, g0) = ([100.0, 500.0, 0.0, 100.0], 10.0, 1.0, 0.5);
    config.composite = Some(Composite {
        prior_std: prior,
        noise_n: noise,
        min_speed_m_s: 0.01,
        settle_s: 0.0,
        forgetting_s: None,
    });
    config.gravity = Some(Gravity {
        prior_std: g_prior,
        initial_scale: g0,
        bounds: None,
    });
    let mut c = RobustAdaptiveJoint::new(&model, &config);
    let axes = [
        (0.25, 0.05, 0.02, 0.25004, 0.062),
        (0.30, -0.04, 0.01, 0.29999, -0.0405),
        (0.20, 0.005, 0.0, 0.200002, 0.001),
        (0.35, -0.02, -0.03, 0.3498, -0.015),
        (0.28, 0.03, 0.0, 0.28, 0.03),
        (0.22, 0.01, 0.05, 0.220001, 0.0095),
    ];
    let (r, m) = joint_state(&model, axes);
    let mut data = model.make_data();
    let g = *dynamics::static_forces(&model, &mut data, &r.pose).unwrap();
    let u = c.step(&input(&r, &m)).unwrap();
    let (a1, a0, b1, b2, h, phi, t) = (80.0, 1600.0, 1.2e4, 2.5e6, 100.0, 5e-3, 1e-3);
    for (i, &(q_d, qd_d, qdd_d, q, qd)) in axes.iter().enumerate() {
        let (e, ed) = (q - q_d, qd - qd_d);
        let s = ed + a1 * e + a0 * t * e;
        let qdd_r = qdd_d - a1 * ed - a0 * e;
        let th = [90.0, 10.0, 5.0, 2.0, g0];
        let phi_d = [qdd_d, qd_d, q_d, qd_d.signum(), g[i]];
        let want_u = th[0] * qdd_r + th[1] * qd_d + th[2] * q_d + th[3] * qd_d.signum() + g0 * g[i]
            - b1 * s
            - b2 * t * s
            - h * sat(s / phi);
        assert!(
            (u[i] - want_u).abs() < 1e-9 * want_u.abs().max(1.0),
            "axis {i}"
        );
        let p0: Vec<f64> = prior
            .iter()
            .chain([g_prior].iter())
            .map(|x| (x / noise).powi(2))
            .collect();
        let eps: f64 = (0..5).map(|k| th[k] * phi_d[k]).sum::<f64>() - u[i];
        let denom = 1.0 + (0..5).map(|k| p0[k] * phi_d[k] * phi_d[k]).sum::<f64>();
        let got = c.estimates_of(i);
        for k in 0..4 {
            let want = if qd_d.abs() >= 0.01 {
                th[k] - p0[k] * phi_d[k] * eps / denom
            } else {
                th[k]
            };
            assert!(
                (got[k] - want).abs() < 1e-9 * want.abs().max(1.0),
                "axis {i} parameter {k}: {} vs {want}",
                got[k]
            );
        }
        let want_g = if qd_d.abs() >= 0.01 {
            g0 - p0[4] * g[i] * eps / denom
        } else {
            g0
        };
        assert!((c.gravity_scales()[i] - want_g).abs() < 1e-12, "axis {i}");
    }
}

/// The drift of the printed law, at its source: holding `q_d` with `e = 0`
/// and the measured rate flipping between `±v` (what a differenced encoder
/// gives at rest, here beyond the layer), `s = ė` and `q̈_r = −a1 ė`, so
/// every tick adds `T γ a1 v²` to `m̂` (and takes `T γ v²` from `ĉ`, `T γ v`
/// from `f̂`), whatever the sign of the noise. With the regressor from the
/// reference the same noise leaves `m̂`, `ĉ` and `f̂` alone, and `k̂` returns
/// to where it started after an even number of ticks.
#[test]
fn kim_printed_law_drifts_on_encoder_noise_and_the_desired_regressor_does_not() {
    let model = common::hexaslide();
    let gamma = 1e5;
    let v = 0.008; // two counts of 4 µm per 1 ms tick
    let t = 1e-3;
    let ticks = 200;
    for regressor in [Regressor::Measured, Regressor::Desired] {
        let mut c = RobustAdaptiveJoint::new(&model, &kim(regressor, [gamma; 4]));
        let before = c.estimates_of(0);
        for k in 0..ticks {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            let (r, m) = joint_state(&model, [(0.25, 0.0, 0.0, 0.25, sign * v); 6]);
            c.step(&input(&r, &m)).unwrap();
        }
        let change = c.estimates_of(0) - before;
        let n = ticks as f64;
        match regressor {
            Regressor::Measured => {
                let dm = n * t * gamma * 80.0 * v * v;
                assert!((change[0] - dm).abs() < 1e-9 * dm, "{change:?} vs {dm}");
                assert!((change[1] + n * t * gamma * v * v).abs() < 1e-9);
                assert!((change[3] + n * t * gamma * v).abs() < 1e-9);
                assert!((c.mass_drift_kg()[0] - dm).abs() < 1e-9 * dm);
            }
            Regressor::Desired => {
                assert!(change.amax() < 1e-9, "{change:?}");
            }
        }
    }
}

/// Two steps of Honegger, Codourey & Burdet's AFFC (33)–(36) on the
/// Hexaglide, against the law written out here: `τ = Φ(q_d, q̇_d, q̈_d) p̂ +
/// Kp e + Kd ė` with `e = q_d − q`, and `p̂ ← p̂ + Γ Φᵀ W τ_FB` with the
/// per-parameter `Γ = (T/τ) diag(R̄)⁻¹`, `R̄` the mean of `Φᵀ W Φ` so far and
/// `W` dropping the rows of sliders slower than 5 mm/s.
#[test]
fn affc_step_is_law_33_with_learning_36() {
    use hexapod_control::adaptive_feedforward::{
        paper_regressor, AdaptiveFeedforward, AdaptiveFeedforwardConfig, FrictionColumns, Learning,
        Phase,
    };
    let model = common::hexaglide();
    let config = AdaptiveFeedforwardConfig {
        stiffness_n_m: 1e6,
        damping_n_s_m: 2.5e4,
        parameters: 13,
        learning: Learning::PerParameter,
        learning_time_s: 0.5,
        phases: vec![Phase {
            name: "all".into(),
            from_s: 0.0,
            to_s: 10.0,
            learn: (0..13).collect(),
            learning_time_s: None,
        }],
        min_learning_speed_m_s: 0.005,
        warmup_s: 0.0,
        settle_s: 0.0,
        lookahead_s: 0.0,
        learn_lag: false,
    };
    let mut c = AdaptiveFeedforward::new(&model, config);
    let mut data = model.make_data();
    let x = model.home().coordinates() + Vector6::new(0.03, -0.02, 0.01, 0.02, -0.01, 0.03);
    let xd = Vector6::new(0.2, -0.1, 0.15, 0.3, -0.2, 0.25);
    let xdd = Vector6::new(2.0, 1.0, -1.5, 3.0, -2.0, 1.0);
    let mut r = Reference::from_coordinates(&model, &mut data, 0.4, &x, &xd, &xdd).unwrap();
    // slider 4 desired nearly at rest: its row must not learn
    r.qd_m_s[3] = 0.001;
    let pose = r
        .pose
        .perturbed(&TaskVector::new(2e-5, -1e-5, 1e-5, 3e-5, -2e-5, 1e-5));
    let m = measure(
        &model,
        pose,
        r.twist + TaskVector::new(1e-3, 2e-3, -1e-3, 0.0, 1e-3, 0.0),
    );
    let phi = paper_regressor(
        &model,
        &mut data,
        &r.pose,
        &r.twist,
        &r.accel,
        FrictionColumns::Sign,
    )
    .unwrap()
    .columns(0, 13)
    .into_owned();
    let fb = (r.q_m - m.q_m) * 1e6 + (r.qd_m_s - m.qd_m_s) * 2.5e4;
    let mut w = phi.clone();
    for i in 0..6 {
        if r.qd_m_s[i].abs() < 0.005 {
            w.row_mut(i).fill(0.0);
        }
    }
    let info = w.transpose() * &w;
    let g = w.transpose() * fb;
    let mut p = nalgebra::SVector::<f64, 13>::zeros();
    for tick in 0..2 {
        let u = c.step(&input(&r, &m)).unwrap();
        let want = &phi * p + fb;
        assert!(
            (u - want).amax() < 1e-9 * want.amax(),
            "tick {tick}: {u} vs {want}"
        );
        for k in 0..13 {
            if info[(k, k)] > 0.0 {
                p[k] += 1e-3 / 0.5 * g[k] / info[(k, k)];
            }
        }
        for k in 0..13 {
            let got = c.estimate()[k];
            assert!(
                (got - p[k]).abs() < 1e-9 * p[k].abs().max(1e-9),
                "tick {tick} p[{k}]: {got} vs {}",
                p[k]
            );
        }
    }
}
