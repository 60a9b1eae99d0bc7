//! The plant on its own: energy on an uncontrolled motion, and a run that
//! leaves the stroke stopping with that reason and a partial CSV.

mod common;

use common::inline;
use hexapod_control::{ControlInput, Controller};
use hexapod_core::TaskVector;
use hexapod_sim::{run, CsvSink, StopReason};

/// Holds the same forces whatever happens: the platform moves on its own.
struct ConstantForces(TaskVector);

impl Controller for ConstantForces {
    fn name(&self) -> &str {
        "constant forces"
    }
    fn reset(&mut self) {}
    fn step(&mut self, _: &ControlInput) -> TaskVector {
        self.0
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
    let out = run(&s, &mut c, &mut sink, &mut |_, _| {});
    assert!(out.stop.is_none(), "{:?}", out.stop);
    let mut plant = s.plant();
    let e0 = plant.energy_j(&out.initial_state);
    let e1 = plant.energy_j(&out.final_state);
    let (q0, _) = plant.legs(&out.initial_state);
    let (q1, _) = plant.legs(&out.final_state);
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
    let out = run(&s, c.as_mut(), &mut sink, &mut |_, _| {});
    drop(sink);
    let Some(StopReason::LegOutOfStroke {
        length_m, time_s, ..
    }) = out.stop.clone()
    else {
        panic!("expected a stroke stop, got {:?}", out.stop);
    };
    assert!(
        length_m < 0.95 && time_s > 0.1 && time_s < 5.0,
        "{length_m} m at {time_s} s"
    );
    assert!(out.stop.unwrap().to_string().contains("left its stroke"));
    let text = std::fs::read_to_string(&path).unwrap();
    let rows = text.lines().count() - 1;
    assert_eq!(rows, out.ticks, "one CSV row per tick run");
    assert!(rows > 100 && rows < 5000);
    assert!(text.lines().next().unwrap().starts_with("time_s,ref_x_m"));
    std::fs::remove_dir_all(&dir).ok();
}
