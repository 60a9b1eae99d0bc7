//! Power balance over a simulated free motion on every shipped model: the
//! change of kinetic plus potential energy equals the work of the actuators,
//! less friction losses, plus the work of the external wrench.

mod common;

use common::{flight_sim, machines};
use hexapod_core::dynamics::{self, FrictionMode};
use hexapod_core::kinematics::inverse_position;
use hexapod_core::{Data, Model, Pose, TaskVector};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use proptest::prelude::*;

/// Platform state plus the running integral of the power put in [J].
#[derive(Clone, Copy)]
struct State {
    pose: Pose,
    twist: TaskVector,
    work_j: f64,
}

/// Time derivative of the state: (ṗ, q̇ as a quaternion, ẍ, power), under
/// the static forces `hold` plus a sine per leg.
fn derivative(
    model: &Model,
    data: &mut Data,
    s: &State,
    t: f64,
    hold: &TaskVector,
    friction: FrictionMode,
) -> (Vector3<f64>, Quaternion<f64>, TaskVector, f64) {
    let forces = actuator_forces(hold, t);
    let wrench = external_wrench(t);
    let acc = *dynamics::forward(model, data, &s.pose, &s.twist, &forces, &wrench, friction)
        .expect("the motion stays where every leg reaches");
    let power = dynamics::power(model, data, &s.twist, &forces, &wrench, friction).net_w();
    let omega = Quaternion::new(0.0, s.twist[3], s.twist[4], s.twist[5]);
    let qdot = omega * s.pose.rotation.into_inner() * 0.5;
    (s.twist.fixed_rows::<3>(0).into_owned(), qdot, acc, power)
}

/// Static forces plus a different sine of 60 N on every leg [N].
fn actuator_forces(hold: &TaskVector, t: f64) -> TaskVector {
    TaskVector::from_fn(|i, _| {
        hold[i] + 60.0 * (std::f64::consts::TAU * (1.0 + 0.37 * i as f64) * t).sin()
    })
}

/// A slowly turning push and twist on the platform [N, N·m].
fn external_wrench(t: f64) -> TaskVector {
    TaskVector::new(
        20.0 * t.cos(),
        15.0 * t.sin(),
        0.0,
        0.0,
        0.0,
        8.0 * (2.0 * t).cos(),
    )
}

fn add(s: &State, k: &(Vector3<f64>, Quaternion<f64>, TaskVector, f64), h: f64) -> State {
    let q = s.pose.rotation.into_inner() + k.1 * h;
    State {
        pose: Pose {
            position_m: s.pose.position_m + k.0 * h,
            rotation: UnitQuaternion::new_normalize(q),
        },
        twist: s.twist + k.2 * h,
        work_j: s.work_j + k.3 * h,
    }
}

fn energy(model: &Model, data: &mut Data, s: &State) -> f64 {
    inverse_position(model, data, &s.pose).unwrap();
    dynamics::kinetic_energy(model, data, &s.twist) + dynamics::potential_energy(model, data)
}

/// Integrate 0.5 s with classical RK4 and return (ΔE, work in, ∫|P| dt) [J].
fn run(model: &Model, friction: FrictionMode, dt: f64) -> (f64, f64, f64) {
    let model = model.clone();
    let mut data = model.make_data();
    let hold = *dynamics::static_forces(&model, &mut data, model.home()).unwrap();
    let mut s = State {
        pose: *model.home(),
        twist: TaskVector::new(0.05, -0.03, 0.02, 0.1, 0.05, -0.08),
        work_j: 0.0,
    };
    let e0 = energy(&model, &mut data, &s);
    let mut throughput = 0.0;
    let steps = (0.5 / dt).round() as usize;
    for n in 0..steps {
        let t = n as f64 * dt;
        let k1 = derivative(&model, &mut data, &s, t, &hold, friction);
        let k2 = derivative(
            &model,
            &mut data,
            &add(&s, &k1, dt / 2.0),
            t + dt / 2.0,
            &hold,
            friction,
        );
        let k3 = derivative(
            &model,
            &mut data,
            &add(&s, &k2, dt / 2.0),
            t + dt / 2.0,
            &hold,
            friction,
        );
        let k4 = derivative(
            &model,
            &mut data,
            &add(&s, &k3, dt),
            t + dt,
            &hold,
            friction,
        );
        throughput += k1.3.abs() * dt;
        let mix = (
            (k1.0 + (k2.0 + k3.0) * 2.0 + k4.0) / 6.0,
            (k1.1 + (k2.1 + k3.1) * 2.0 + k4.1) / 6.0,
            (k1.2 + (k2.2 + k3.2) * 2.0 + k4.2) / 6.0,
            (k1.3 + (k2.3 + k3.3) * 2.0 + k4.3) / 6.0,
        );
        s = add(&s, &mix, dt);
        let q = *inverse_position(&model, &mut data, &s.pose).unwrap();
        assert!(
            model
                .legs()
                .iter()
                .enumerate()
                .all(|(i, l)| l.range.contains(q[i])),
            "{}: {q}",
            model.name()
        );
    }
    (energy(&model, &mut data, &s) - e0, s.work_j, throughput)
}

/// Without friction the integrand is smooth and RK4 at 0.2 ms is accurate to
/// ~dt⁴·(derivatives) ≈ 1e-12 of the energy flow; 1e-9 leaves room for round-off.
#[test]
fn power_balance_on_free_motion() {
    for m in machines() {
        let (de, work, throughput) = run(&m.model, FrictionMode::Excluded, 2e-4);
        assert!(
            throughput > 1.0,
            "{}: the test must move energy: {throughput} J",
            m.model.name()
        );
        assert!(
            (de - work).abs() < 1e-9 * throughput,
            "{}: ΔE {de} J, work {work} J",
            m.model.name()
        );
    }
}

/// Viscous friction keeps the motion smooth, so the integrated balance holds
/// as tightly as without friction, now with the losses in it.
#[test]
fn power_balance_with_viscous_losses() {
    let model = flight_sim();
    let viscous_only = model.with_friction(std::array::from_fn(|i| {
        let mut f = model.legs()[i].friction;
        f.coulomb_n = 0.0;
        f.static_n = 0.0;
        f
    }));
    let (de, work, throughput) = run(&viscous_only, FrictionMode::Included, 2e-4);
    let (de_free, _, _) = run(&viscous_only, FrictionMode::Excluded, 2e-4);
    assert!(
        (de - work).abs() < 1e-9 * throughput,
        "ΔE {de} J, work {work} J, flow {throughput} J"
    );
    assert!(
        de_free - de > 0.1,
        "friction must take energy out: {de_free} vs {de}"
    );
}

proptest! {
    #![proptest_config(common::config(128))]

    /// With Coulomb friction the equations are stiff (or, with a sharp sign,
    /// discontinuous) where a leg reverses, so an integrated balance only
    /// closes to the step's accuracy there. The balance itself is checked at
    /// each instant instead, Coulomb and Stribeck friction included:
    /// dE/dt = ∂E/∂x·ẋ + (M ẋ)·ẍ, with the first term by central differences
    /// along ẋ (h = 1e-6: error ~1e-10 W).
    #[test]
    fn power_balance_with_coulomb_friction_at_every_instant(
        (k, x) in common::machine_pose(),
        u in common::task_vector(0.5, 0.5),
        forces in common::task_vector(2000.0, 2000.0),
        wrench in common::task_vector(300.0, 100.0),
    ) {
        let model = &machines()[k].model;
        let xd = common::scaled(k, &u, 1.0);
        let mut data = model.make_data();
        let friction = FrictionMode::Included;
        let h = 1e-6;
        let mut energy_at = |t: f64| {
            inverse_position(model, &mut data, &x.perturbed(&(xd * t))).unwrap();
            dynamics::kinetic_energy(model, &mut data, &xd) + dynamics::potential_energy(model, &data)
        };
        let de_dx = (energy_at(h) - energy_at(-h)) / (2.0 * h);
        let acc = *dynamics::forward(model, &mut data, &x, &xd, &forces, &wrench, friction).unwrap();
        let de_dt = de_dx + (data.mass_matrix * xd).dot(&acc);
        let power = dynamics::power(model, &mut data, &xd, &forces, &wrench, friction);
        prop_assert!(power.friction_w >= 0.0);
        let scale = power.actuator_w.abs() + power.friction_w + power.external_w.abs();
        prop_assert!((de_dt - power.net_w()).abs() < 1e-7 * scale.max(1.0), "dE/dt {de_dt} W, power {power:?}");
    }
}
