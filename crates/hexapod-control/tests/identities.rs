//! The closed loops the papers' proofs rest on, one step at a time: each law
//! on an exact plant (the plant's forward dynamics under the law's forces, at
//! random states) gives the error dynamics its proof assumes.
//!
//! - Wu & Gu in Slotine–Li form with `p̂ = p`: `M ṡ + C s = −K_D s − k ⊙ sat(s/Φ)`,
//!   with `ṡ = ẍ − Ẍ_r` for the law's own `Ẍ_r`; the printed reading
//!   (`M Ẍ_r + H`) gives `M ṡ = −K_D s − k ⊙ sat(s/Φ)` instead, which leaves
//!   `½ sᵀṀ s` in `V̇`.
//! - Iqbal & Bhatti: `ṡ = −K_d sign(s)` (and `−K_d sat(s/δ)`) in pose coordinates.

use hexapod_control::adaptive_sliding::{AdaptiveSliding, AdaptiveSlidingGains, Coriolis};
use hexapod_control::direct_sliding_mode::{DirectSlidingMode, DirectSlidingModeGains, Switching};
use hexapod_control::laws::sat;
use hexapod_control::{ControlInput, Controller, Reference};
use hexapod_core::dynamics::{self, FrictionMode};
use hexapod_core::kinematics::inverse_velocity;
use hexapod_core::math::sign;
use hexapod_core::math::so3::Euler;
use hexapod_core::{Pose, TaskVector};
use nalgebra::{Vector3, Vector6};
use proptest::prelude::*;

mod common;

use common::{flight_sim, measure};
use proptest::test_runner::{FileFailurePersistence, RngSeed};

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(20_261_216),
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        ..ProptestConfig::default()
    }
}

fn six(a: f64, b: f64) -> impl Strategy<Value = Vector6<f64>> {
    (prop::array::uniform3(-a..a), prop::array::uniform3(-b..b))
        .prop_map(|(l, r)| Vector6::new(l[0], l[1], l[2], r[0], r[1], r[2]))
}

/// Pose coordinates, their rates and accelerations about home, and a
/// displacement and a twist error of the measured state from them.
type States = (
    Vector6<f64>,
    Vector6<f64>,
    Vector6<f64>,
    Vector6<f64>,
    Vector6<f64>,
);

/// A reference (pose coordinates and their derivatives about home) and a
/// measured state displaced from it.
fn states() -> impl Strategy<Value = States> {
    (
        six(0.1, 0.15),
        six(0.3, 0.5),
        six(2.0, 3.0),
        six(0.01, 0.02),
        six(0.05, 0.1),
    )
}

proptest! {
    #![proptest_config(config(128))]

    /// With `p̂ = p` and no disturbance, law (7) in Slotine–Li form on the
    /// exact plant (friction included: the law compensates the model's) gives
    /// `M ṡ + C s + K_D s + k ⊙ sat(s/Φ) = 0`, to round-off (1e-9 of the
    /// forces); the printed reading leaves out exactly `C s`.
    #[test]
    fn wu_gu_closed_loop_is_the_proofs((x, xd, xdd, dx, dxd) in states()) {
        let model = flight_sim();
        let mut data = model.make_data();
        let home = model.home().coordinates();
        let r = Reference::from_coordinates(&model, &mut data, 0.0, &(home + x), &xd, &xdd).unwrap();
        let pose = r.pose.perturbed(&dx);
        let twist = r.twist + dxd;
        let m = measure(&model, pose, twist);
        let p_a = Vector6::new(45.2, 11.9, 12.6, 11.3, 11.3, 2.825);
        for coriolis in [Coriolis::SlotineLi, Coriolis::Bias] {
            let gains = AdaptiveSlidingGains { coriolis, ..AdaptiveSlidingGains::paper() };
            let mut ctl = AdaptiveSliding::new(&model, gains, p_a);
            let input = ControlInput { time_s: 0.0, period_s: 1e-3, measured: &m, reference: &r, reference_mid: &r,
                reference_ahead: &r };
            let f = ctl.step(&input).unwrap();
            let s = *ctl.sliding_variable();
            let zero = TaskVector::zeros();
            let acc = *dynamics::forward(&model, &mut data, &pose, &twist, &f, &zero, FrictionMode::Included).unwrap();
            let (_, xdd_r) = hexapod_control::adaptive_sliding::reference_motion(
                &r.pose, &r.twist, &r.accel, &pose, &twist, gains.lambda);
            let mass = data.mass_matrix;
            let c = dynamics::coriolis_matrix(&model, &mut data, &twist);
            // k from (8) at the measured rates
            inverse_velocity(&model, &mut data, &twist);
            let jt = data.jacobian.transpose();
            let mut k = Vector6::repeat(gains.disturbance_bound + gains.reaching);
            for (i, leg) in model.legs().iter().enumerate() {
                k += jt.column(i).abs() * (leg.friction.sigma(data.qd_m_s[i]).abs() * gains.friction_bound_n);
            }
            let switch = Vector6::from_fn(|i, _| k[i] * sat(s[i] / gains.boundary_layer));
            let lhs = mass * (acc - xdd_r) + s * gains.damping + switch;
            let scale = f.amax().max(1.0);
            match coriolis {
                Coriolis::SlotineLi => {
                    prop_assert!((lhs + c * s).amax() < 1e-9 * scale, "M ṡ + C s + K_D s + k sat = {}", lhs + c * s);
                }
                Coriolis::Bias => {
                    prop_assert!(lhs.amax() < 1e-9 * scale, "M ṡ + K_D s + k sat = {lhs}");
                    prop_assert!((c * s).amax() > 1e-6 * scale, "C s vanishes: the two readings would not differ");
                }
            }
        }
    }

    /// Iqbal & Bhatti's tracker on the exact frictionless plant: in the law's
    /// pose coordinates `ṡ = Λė + ë = −K_d sign(s)` (3.27), and `−K_d sat(s/δ)`
    /// with the boundary layer, to round-off; in both Euler conventions.
    #[test]
    fn iqbal_bhatti_sliding_variable_obeys_the_reaching_law((x, xd, xdd, dx, dxd) in states()) {
        let model = flight_sim();
        let mut data = model.make_data();
        let home = model.home().coordinates();
        let r = Reference::from_coordinates(&model, &mut data, 0.0, &(home + x), &xd, &xdd).unwrap();
        let pose = r.pose.perturbed(&dx);
        let twist = r.twist + dxd;
        let m = measure(&model, pose, twist);
        for euler in [Euler::Zyx, Euler::Xyz] {
            for switching in [Switching::Sign, Switching::Saturation { boundary_layer: 0.01 }] {
                let (lambda, kd) = (5.0, 15.0);
                let mut ctl = DirectSlidingMode::new(&model, DirectSlidingModeGains { lambda, switching_gain: kd, switching, euler });
                let input = ControlInput { time_s: 0.0, period_s: 1e-3, measured: &m, reference: &r, reference_mid: &r,
                reference_ahead: &r };
                let u = ctl.step(&input).unwrap();
                let s = *ctl.sliding_variable();
                let zero = TaskVector::zeros();
                let acc = *dynamics::forward(&model, &mut data, &pose, &twist, &u, &zero, FrictionMode::Excluded).unwrap();

                // q̈ of the plant and of the reference in the law's coordinates
                let second = |pose: &Pose, twist: &TaskVector, accel: &TaskVector| {
                    let eta = euler.angles(&pose.rotation);
                    let w = Vector3::new(twist[3], twist[4], twist[5]);
                    let rate = euler.rates_from_angular_velocity(&eta, &w).unwrap();
                    let al = Vector3::new(accel[3], accel[4], accel[5]);
                    let ed = euler.rate_matrix_derivative(&eta, &rate);
                    let eta_dd = euler.rate_matrix(&eta).try_inverse().unwrap() * (al - ed * rate);
                    (Vector6::new(twist[0], twist[1], twist[2], rate.x, rate.y, rate.z),
                     Vector6::new(accel[0], accel[1], accel[2], eta_dd.x, eta_dd.y, eta_dd.z))
                };
                let (qd, qdd) = second(&pose, &twist, &acc);
                let (qd_d, qdd_d) = second(&r.pose, &r.twist, &r.accel);
                let s_dot = (qd - qd_d) * lambda + (qdd - qdd_d);
                let reaching = s.map(|si| match switching {
                    Switching::Sign => -kd * sign(si),
                    Switching::Saturation { boundary_layer } => -kd * sat(si / boundary_layer),
                });
                prop_assert!((s_dot - reaching).amax() < 1e-9 * kd, "{euler:?} {switching:?}: ṡ {s_dot} vs {reaching}");
            }
        }
    }
}
