//! The plant on its own: energy on an uncontrolled motion, and runs that
//! leave a joint's range or reach a PUS link's serial singularity stopping
//! with that reason and the data recorded so far.

mod common;

use common::inline;
use hexapod_control::{ControlError, ControlInput, Controller};
use hexapod_core::TaskVector;
use hexapod_sim::{run, CsvSink, StopReason};

/// Holds the same forces whatever happens: the platform moves on its own.
struct ConstantForces(TaskVector);

impl Controller for ConstantForces {
    fn name(&self) -> &str {
        "constant forces"
    }
    fn reset(&mut self) {}
    fn step(&mut self, _: &ControlInput) -> Result<TaskVector, ControlError> {
        Ok(self.0)
    }
}

/// With friction and wrenches off and constant leg forces `F`, the work done is
/// `F·(q(t) − q(0))` exactly, so `T + V − F·q` must stay constant: RK4 at 1 ms
/// over a smooth 0.5 s motion keeps it to ~1e-9 J of ~10 J moved.
#[test]
fn energy_is_conserved_on_uncontrolled_motion_with_friction_off() {
    let s = inline(
        r#"
        model = "../models/flight-sim-6-3.toml"
        duration_s = 0.5
        [[trajectory.sine]]
        amplitude = [0.02, -0.03, 0.01, 0.05, 0.02, -0.04]
        period_s = 1.0
        [controller]
        kind = "computed-torque"
        natural_frequency_hz = 10.0
        [plant.friction]
        coulomb_n = 0.0
        viscous_n_s_m = 0.0
        "#,
    );
    // static forces plus a push on two legs, so that the motion is not trivial
    let forces = TaskVector::new(160.0, 120.0, 134.0, 150.0, 110.0, 134.0);
    let mut c = ConstantForces(forces);
    let mut sink = hexapod_sim::MemorySink::default();
    let out = run(&s, s.controller(), &mut c, &mut sink, &mut |_, _| {});
    assert!(out.stop.is_none(), "{:?}", out.stop);
    let mut plant = s.plant();
    let e0 = plant.energy_j(&out.initial_state).unwrap();
    let e1 = plant.energy_j(&out.final_state).unwrap();
    let (q0, _) = plant.joints(&out.initial_state).unwrap();
    let (q1, _) = plant.joints(&out.final_state).unwrap();
    let work = forces.dot(&(q1 - q0));
    assert!(
        (e1 - e0).abs() > 1.0,
        "the platform must move: ΔE = {} J",
        e1 - e0
    );
    assert!(
        (e1 - e0 - work).abs() < 1e-7,
        "ΔE {} J vs work {work} J",
        e1 - e0
    );
}

/// PD without gravity compensation and with a weak spring lets the platform
/// sink until a leg reaches the bottom of its stroke: the run stops there, says
/// so, and the CSV holds every tick up to then.
#[test]
fn leaving_the_stroke_stops_the_run_and_leaves_a_partial_csv() {
    let s = inline(
        r#"
        model = "../models/flight-sim-6-3.toml"
        duration_s = 5.0
        [[trajectory.constant]]
        offset = [0, 0, 0, 0, 0, 0]
        [controller]
        kind = "joint-pd"
        stiffness_n_m = 100.0
        damping_n_s_m = 10.0
        gravity_compensation = false
        "#,
    );
    let dir = std::env::temp_dir().join(format!("hexapod-stroke-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("timeseries.csv");
    let mut sink = CsvSink::create(&path).unwrap();
    let mut c = s.controller().build(&s.model);
    let out = run(&s, s.controller(), c.as_mut(), &mut sink, &mut |_, _| {});
    drop(sink);
    let Some(StopReason::JointOutOfRange { q_m, time_s, .. }) = out.stop.clone() else {
        panic!("expected a range stop, got {:?}", out.stop);
    };
    assert!(
        q_m < 0.95 && time_s > 0.1 && time_s < 5.0,
        "{q_m} m at {time_s} s"
    );
    assert!(out
        .stop
        .unwrap()
        .to_string()
        .contains("left its range [0.95, 1.6] m"));
    let text = std::fs::read_to_string(&path).unwrap();
    let rows = text.lines().count() - 1;
    assert_eq!(rows, out.ticks, "one CSV row per tick run");
    assert!(rows > 100 && rows < 5000);
    assert!(text.lines().next().unwrap().starts_with("time_s,ref_x_m"));
    std::fs::remove_dir_all(&dir).ok();
}

/// A HexaSlide under the given constant slider forces [N], with a memory sink.
fn push_hexaslide(forces: [f64; 6]) -> (hexapod_sim::Outcome, hexapod_sim::MemorySink) {
    let s = inline(
        r#"
        model = "../models/hexaslide.toml"
        duration_s = 5.0
        [rates]
        substeps = 10
        [[trajectory.constant]]
        offset = [0, 0, 0, 0, 0, 0]
        [controller]
        kind = "computed-torque"
        natural_frequency_hz = 10.0
        "#,
    );
    let mut c = ConstantForces(TaskVector::from(forces));
    let mut sink = hexapod_sim::MemorySink::default();
    let out = run(&s, s.controller(), &mut c, &mut sink, &mut |_, _| {});
    (out, sink)
}

/// 300 N up every rail beats gravity and the 90 N of static friction: the
/// sliders run to the rail ends, and the run stops when one passes 0.5 m,
/// with the ticks before kept (the last recorded slider still on its rail).
#[test]
fn a_slider_leaving_its_rail_stops_the_run_and_keeps_the_data() {
    let (out, sink) = push_hexaslide([300.0; 6]);
    let Some(StopReason::JointOutOfRange {
        leg,
        q_m,
        range_m,
        time_s,
    }) = out.stop.clone()
    else {
        panic!("expected a range stop, got {:?}", out.stop);
    };
    assert_eq!(range_m, [0.0, 0.5]);
    // past the end by at most a substep's travel (< 1 mm/s·0.1 ms at most here)
    assert!(q_m > 0.5 && q_m < 0.5 + 1e-3, "leg {} at {q_m} m", leg + 1);
    assert!(time_s > 0.1 && time_s < 2.0, "{time_s} s");
    assert_eq!(sink.rows(), out.ticks);
    let last = *sink
        .column(&format!("q_leg{}_m", leg + 1))
        .unwrap()
        .last()
        .unwrap();
    assert!(last <= 0.5 && last > 0.45, "{last}");
    assert!(out
        .stop
        .unwrap()
        .to_string()
        .contains("left its range [0, 0.5] m"));
}

/// Pushing neighbouring sliders apart tilts the links towards their rails'
/// normal planes: the run stops at the model's 5° margin to the serial
/// singularity, named as such, not with a NaN or a wrong pose.
#[test]
fn reaching_the_serial_singularity_stops_the_run() {
    let (out, sink) = push_hexaslide([300.0, -300.0, 300.0, -300.0, 300.0, -300.0]);
    let Some(StopReason::LegUnreachable { error, time_s }) = out.stop.clone() else {
        panic!("expected a singularity stop, got {:?}", out.stop);
    };
    let hexapod_core::LegError::SerialSingularity {
        angle_deg,
        margin_deg,
    } = error.error
    else {
        panic!("expected the serial singularity, got {error}");
    };
    // crossed the margin within the last substep
    assert!(
        angle_deg < margin_deg && angle_deg > margin_deg - 0.1,
        "{angle_deg}°"
    );
    assert!(time_s > 0.1 && time_s < 2.0);
    assert_eq!(sink.rows(), out.ticks);
    assert!(out
        .stop
        .unwrap()
        .to_string()
        .contains("at the serial singularity"));
}

/// A lagging drive integrates exactly over each step: a lag 100 times
/// shorter than the 1 ms step (which RK4 on the drive's own equation cannot
/// take: it is stable only for lags above h/2.785, and blew up within 6 ms)
/// tracks within a micrometre, as a 10 µs delay should, and a 2 ms lag
/// matches a run with ten times as many steps.
#[test]
fn drive_lag_of_any_length_is_stable_and_converges() {
    let with = |lag: &str, substeps: &str| {
        let s = common::variant(
            "flight-sim-computed-torque-sine",
            "substeps = 1",
            &format!("substeps = {substeps}\n\n[plant.actuator]\nlag_s = {lag}"),
        );
        let (out, _) = common::simulate(&s);
        assert!(out.stop.is_none(), "lag {lag}: {:?}", out.stop);
        out
    };
    let none = common::simulate(&common::shipped("flight-sim-computed-torque-sine")).0;
    let tiny = with("1.0e-5", "1");
    let d = (tiny.tracking.position_m.rms() - none.tracking.position_m.rms()).abs();
    assert!(
        d < 1e-6,
        "1e-5 s lag: RMS {} vs {}",
        tiny.tracking.position_m.rms(),
        none.tracking.position_m.rms()
    );
    let coarse = with("2.0e-3", "1");
    let fine = with("2.0e-3", "10");
    let d = (coarse.final_state.pose.position_m - fine.final_state.pose.position_m).norm();
    assert!(d < 1e-7, "2 ms lag: {d} m between 1 and 10 substeps");
}

/// The plant keeps the kinematics of the state it was last asked the joints
/// of, and the next step's first stage, at that state, takes them instead of
/// computing them again: stepping with the joints asked between steps (the
/// loop's order) gives the same states, bit for bit, as a plant never asked.
#[test]
fn kept_kinematics_give_the_states_computed_afresh() {
    let s = common::shipped("hexaslide-computed-torque-circle");
    let (mut asked, mut fresh) = (s.plant(), s.plant());
    let start = {
        let model = &s.model;
        let home = *model.home();
        hexapod_sim::plant::PlantState {
            pose: home,
            twist: TaskVector::new(0.01, -0.02, 0.005, 0.02, 0.01, -0.03),
            drive_n: TaskVector::repeat(50.0),
        }
    };
    let target = TaskVector::new(40.0, 60.0, 55.0, 45.0, 50.0, 52.0);
    let h = 2e-4;
    let (mut a, mut b) = (start, start);
    for k in 0..200 {
        let t = k as f64 * h;
        // asked first: the step's first stage takes the kept kinematics
        asked.joints(&a).unwrap();
        a = hexapod_sim::integrator::rk4_step(&mut asked, &a, t, h, &target).unwrap();
        // never asked: every stage computes its own
        b = hexapod_sim::integrator::rk4_step(&mut fresh, &b, t, h, &target).unwrap();
        assert_eq!(a, b, "step {k}");
    }
}
