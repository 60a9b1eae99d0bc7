//! Controller steps, the plant's RK4 step, sensors and the whole loop allocate
//! nothing per tick: a counting global allocator watches them after warm-up.

mod common;

use hexapod_control::{
    ComputedTorque, ComputedTorqueGains, ControlInput, Controller, JointPd, JointPdGains, Reference,
};
use hexapod_core::dynamics::FrictionMode;
use hexapod_core::TaskVector;
use hexapod_sim::integrator::rk4_step;
use hexapod_sim::plant::PlantState;
use hexapod_sim::sensor::{PoseEstimate, SensorSpec, Sensors, VelocityEstimate};
use hexapod_sim::{run, MemorySink};

#[path = "../../hexapod-core/tests/support/counting_allocator.rs"]
mod counting_allocator;

use counting_allocator::{count, SERIAL};

#[test]
fn controller_steps_sensors_and_integration_allocate_nothing() {
    let _serial = SERIAL.lock().unwrap();
    let s = common::shipped("flight-sim-computed-torque-sine");
    let model = &s.model;
    let mut data = model.make_data();
    let (x, xd, xdd) = s.trajectory.evaluate(0.3);
    let reference = Reference::from_coordinates(model, &mut data, 0.3, &x, &xd, &xdd).unwrap();
    let mut sensors = Sensors::new(
        SensorSpec {
            resolution_m: 1e-6,
            noise_m: 1e-6,
            velocity: VelocityEstimate::Filtered { cutoff_hz: 100.0 },
            pose: PoseEstimate::ForwardKinematics,
        },
        model,
        5,
    );
    let mut plant = s.plant();
    let state = PlantState {
        pose: reference.pose,
        twist: reference.twist,
        drive_n: TaskVector::repeat(140.0),
    };
    let (q, qd) = plant.joints(&state).unwrap();
    let measured = sensors
        .measure(&state.pose, &state.twist, &q, &qd, 1e-3)
        .unwrap();
    let input = ControlInput {
        time_s: 0.3,
        period_s: 1e-3,
        measured: &measured,
        reference: &reference,
        reference_mid: &reference,
        reference_ahead: &reference,
    };
    let mut pd = JointPd::new(
        model,
        JointPdGains {
            stiffness_n_m: 2e5,
            damping_n_s_m: 3e3,
            gravity_compensation: true,
        },
    );
    let mut ct = ComputedTorque::new(
        model,
        ComputedTorqueGains {
            natural_frequency_hz: 15.0,
            damping_ratio: 1.0,
            hold_compensation: true,
            friction: FrictionMode::Included,
        },
    );
    let mut all = || {
        pd.step(&input).unwrap();
        ct.step(&input).unwrap();
        let (q, qd) = plant.joints(&state).unwrap();
        sensors
            .measure(&state.pose, &state.twist, &q, &qd, 1e-3)
            .unwrap();
        rk4_step(&mut plant, &state, 0.3, 1e-3, &TaskVector::repeat(150.0)).unwrap();
        Reference::from_coordinates(model, &mut data, 0.3, &x, &xd, &xdd).unwrap();
        s.trajectory.evaluate(0.31);
    };
    all();
    assert_eq!(count(&mut all), 0);
}

/// A run allocates at setup only: twice the ticks cost no extra allocation,
/// on a UPS and on a PUS machine, and with encoders, differenced rates and
/// forward kinematics of the readings under Kim, Kim & Ryu's law.
#[test]
fn the_loop_allocates_only_at_setup() {
    let _serial = SERIAL.lock().unwrap();
    for name in [
        "flight-sim-computed-torque-sine",
        "hexaslide-computed-torque-circle",
        "hexaglide-joint-pd-sine",
        "kim-hexaslide-circle",
    ] {
        let mut short = common::shipped(name);
        short.duration_s = 0.2;
        let mut long = short.clone();
        long.duration_s = 0.4;
        let allocations = |s: &hexapod_sim::Scenario| {
            let mut c = s.controller().build(&s.model);
            let mut sink = MemorySink::with_capacity(s.ticks());
            count(|| {
                run(s, s.controller(), c.as_mut(), &mut sink, &mut |_, _| {});
            })
        };
        allocations(&short);
        assert_eq!(allocations(&short), allocations(&long), "{name}");
    }
}

/// Every controller of the comparison scenarios, and ours, steps without
/// allocating (after the first steps, which fill the identifier's history).
#[test]
fn every_controller_steps_without_allocating() {
    let _serial = SERIAL.lock().unwrap();
    let s = common::shipped("comparison-sine");
    let mut entries = s.controllers.clone();
    entries.extend(common::shipped("wu-gu-identification").controllers);
    let model = &s.model;
    let mut data = model.make_data();
    for entry in &entries {
        let mut c = entry.build(model);
        let mut step = |k: usize| {
            let t = 0.3 + k as f64 * 1e-3;
            let (x, xd, xdd) = s.trajectory.evaluate(t);
            let r = Reference::from_coordinates(model, &mut data, t, &x, &xd, &xdd).unwrap();
            let measured = hexapod_control::Measurement {
                q_m: r.q_m,
                qd_m_s: r.qd_m_s,
                pose: r.pose,
                twist: r.twist,
            };
            let input = ControlInput {
                time_s: t,
                period_s: 1e-3,
                measured: &measured,
                reference: &r,
                reference_mid: &r,
                reference_ahead: &r,
            };
            c.step(&input).unwrap();
        };
        for k in 0..8 {
            step(k);
        }
        assert_eq!(count(|| step(8)), 0, "{}", entry.label);
    }
}

/// The cueing laws' steps (classical and optimal washout), the vestibular model's and a sampled reference's
/// evaluation allocate nothing either.
#[test]
fn cueing_steps_allocate_nothing() {
    use hexapod_cueing::optimal::{OptimalParams, OptimalWashout};
    use hexapod_cueing::perception::Vestibular;
    use hexapod_cueing::washout::{ClassicalWashout, WashoutParams};
    let _serial = SERIAL.lock().unwrap();
    let s = common::shipped("cueing-takeoff");
    let mut law = ClassicalWashout::new(WashoutParams::default(), 0.01);
    let mut optimal = OptimalWashout::new(OptimalParams::default(), 0.01).unwrap();
    let mut pilot = Vestibular::new(0.01);
    let force = nalgebra::Vector3::new(1.0, 0.2, 9.9);
    let rate = nalgebra::Vector3::new(0.01, -0.02, 0.03);
    let mut all = || {
        let cue = law.step(&force, &rate);
        optimal.step(&force, &rate);
        pilot.step(&force, &cue.rpy_rate_rad_s);
        s.trajectory.evaluate(7.345);
    };
    all();
    let allocations = count(|| {
        for _ in 0..100 {
            all();
        }
    });
    assert_eq!(allocations, 0);
}

/// The MPC's step — linearising, writing the programme's numbers into its
/// fixed pattern, solving — allocates nothing of its own: only what
/// Clarabel's solve allocates, which a bare solve of a two-unknown
/// programme shows (one block per solve, inside the crate).
#[test]
fn the_mpc_step_allocates_only_what_the_solver_does() {
    use hexapod_cueing::mpc::{MpcCueing, MpcParams};
    use hexapod_cueing::qp::{solver, Qp, QpSolverKind};
    use hexapod_cueing::washout::WashoutParams;
    let _serial = SERIAL.lock().unwrap();
    // the bare solver
    let mut qp = Qp::new(2, 2, 1);
    let fill = common::write_known_programme;
    fill(&mut qp);
    let mut bare = solver(QpSolverKind::Clarabel, 2, 2).unwrap();
    bare.solve(&qp, &[0.0, 0.0], 100, f64::INFINITY);
    assert_eq!(count(|| fill(&mut qp)), 0);
    let per_solve = count(|| {
        bare.solve(&qp, &[0.0, 0.0], 100, f64::INFINITY);
    });
    assert!(per_solve <= 1, "{per_solve} per bare solve");
    // the MPC
    let s = common::shipped("cueing-takeoff");
    let p = MpcParams {
        time_budget_s: 10.0,
        ..MpcParams::default()
    };
    let mut law = MpcCueing::new(&s.model, p, WashoutParams::default(), 0.01).unwrap();
    let force = nalgebra::Vector3::new(1.0, 0.2, 9.9);
    let rate = nalgebra::Vector3::new(0.01, -0.02, 0.03);
    law.step(&force, &rate);
    let allocations = count(|| {
        for _ in 0..20 {
            assert!(!law.step(&force, &rate).fallback);
        }
    });
    assert_eq!(allocations, 20 * per_solve);
    // its fall-backs: along the last plan, then the washout's
    let allocations = count(|| {
        for _ in 0..120 {
            law.step_overrun(&force, &rate);
        }
    });
    assert!(
        law.washout_steps() > 0,
        "the plan was followed past its time"
    );
    assert_eq!(allocations, 0);
}
