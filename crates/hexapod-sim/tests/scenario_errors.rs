//! Every bad scenario file gets an error that names the file, the key and
//! what was expected.

use hexapod_sim::Scenario;

fn data(name: &str) -> String {
    format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn expect(name: &str, parts: &[&str]) {
    let err = Scenario::load(data(&format!("bad/{name}.toml")))
        .expect_err(name)
        .to_string();
    assert!(
        err.contains(&format!("{name}.toml")),
        "file not named: {err}"
    );
    for p in parts {
        assert!(err.contains(p), "{name}: `{p}` not in: {err}");
    }
}

#[test]
fn the_good_file_is_valid() {
    let s = Scenario::load(data("good.toml")).unwrap();
    assert_eq!(s.name, "good");
    assert_eq!(s.ticks(), 2000);
}

#[test]
fn missing_scenario_file_is_named() {
    let err = Scenario::load("no/such.toml").unwrap_err().to_string();
    assert!(
        err.contains("cannot read scenario file 'no/such.toml'"),
        "{err}"
    );
}

#[test]
fn unknown_keys_and_syntax_errors() {
    expect("unknown_key", &["unknown field `duraton_s`", "line 4"]);
    expect("syntax_error", &["line 4, column 8"]);
}

#[test]
fn the_model_must_load() {
    expect(
        "missing_model_file",
        &["key `model`", "cannot read model file", "nope.toml"],
    );
}

#[test]
fn times_and_rates_must_be_positive() {
    expect("negative_duration", &["key `duration_s` = -2", "positive"]);
    expect(
        "zero_control_rate",
        &["key `rates.control_hz` = 0", "positive"],
    );
    expect(
        "zero_substeps",
        &["key `rates.substeps` = 0", "from 1 to 1000"],
    );
    expect(
        "zero_period",
        &["key `trajectory.sine[0].period_s` = 0", "positive"],
    );
}

#[test]
fn controllers_are_checked() {
    expect(
        "unknown_controller",
        &[
            "key `controller.kind` (line 15) = \"fuzzy\"",
            "\"joint-pd\", \"computed-torque\", \"direct-sliding-mode\", \"adaptive-sliding\"",
        ],
    );
    expect(
        "gain_of_another_controller",
        &[
            "key `controller.stiffness_n_m`: line 17",
            "unknown field `stiffness_n_m`, expected one of `natural_frequency_hz`",
        ],
    );
    expect(
        "missing_gain",
        &[
            "key `controller.natural_frequency_hz` (line 14) = missing",
            "computed-torque controller needs it",
        ],
    );
    expect(
        "bad_belief",
        &["key `controllers[1].belief.mass_scale` = -0.3", ">= 0"],
    );
    expect(
        "bad_dead_zone",
        &[
            "key `controllers[0].dead_zone` (line 16) = \"sometimes\"",
            "\"boundary-layer\" or \"none\" or \"s-delta\"",
        ],
    );
    expect(
        "kim_mixed_loop_keys",
        &[
            "key `controller.error_poles_rad_s` (line 17)",
            "error_poles_rad_s and sliding_poles_rad_s, or all of a1_per_s",
        ],
    );
    expect(
        "kim_inverted_bounds",
        &[
            "key `controller.coulomb_bounds_n` (line 20) = [150, 0]",
            "lo < hi",
        ],
    );
    expect(
        "affc_on_a_stewart_platform",
        &[
            "key `controller.kind` (line 10) = \"adaptive-feedforward\" on the model 'flight-sim-6-3'",
            "a machine of PUS legs",
        ],
    );
    expect(
        "affc_unknown_parameter",
        &[
            "key `controller.phases[0].learn` (line 14) = \"m7_ry\"",
            "one of the 12 parameters",
        ],
    );
    expect(
        "kim_feedforward_typo",
        &[
            "key `controller.friction_feedforward.coulomb`: line 19",
            "unknown field `coulomb`, expected one of `coulomb_n`",
        ],
    );
}

#[test]
fn the_evaluation_window_is_inside_the_run() {
    expect(
        "evaluation_past_the_end",
        &["key `evaluation` = [0.5, 3) s", "to_s ≤ duration_s = 2 s"],
    );
}

#[test]
fn trajectories_are_checked() {
    expect(
        "trajectory_out_of_range",
        &["key `trajectory`", "inside the joint range [0.95, 1.6] m"],
    );
    expect(
        "bad_circle_plane",
        &["key `trajectory.circle[0].plane` = \"xw\""],
    );
    expect(
        "nan_amplitude",
        &["key `trajectory.sine[0].amplitude[1]` = NaN", "finite"],
    );
}

#[test]
fn plant_changes_are_checked() {
    expect(
        "bad_payload_mass",
        &["key `plant.payload[0]`", "platform.mass_kg"],
    );
    expect(
        "wrench_without_duration",
        &["missing field `duration_s`", "plant.wrench"],
    );
    expect(
        "drift_too_large",
        &["key `plant.friction.drift_amplitude` = 1.5", "below 1"],
    );
}

#[test]
fn sensors_are_checked() {
    expect(
        "unknown_velocity_estimate",
        &["key `sensors.velocity` = \"psychic\"", "\"difference\""],
    );
}

#[test]
fn faults_are_checked() {
    expect(
        "fault_unknown_kind",
        &["key `faults[0].kind` = \"gremlin\"", "\"encoder-dropout\""],
    );
    expect(
        "fault_leg_seven",
        &["key `faults[0].leg` = 7", "from 1 to 6"],
    );
    expect(
        "fault_missing_offset",
        &["key `faults[0].offset_m`", "missing", "\"encoder-jump\""],
    );
    expect(
        "fault_key_of_another_kind",
        &["key `faults[0].limit_n`", "not with \"encoder-dropout\""],
    );
    expect(
        "fault_after_the_run",
        &["key `faults[0].at_s` = 5", "duration_s = 2"],
    );
    expect(
        "fault_fraction_one",
        &["key `faults[0].fraction` = 1", "below 1"],
    );
}

#[test]
fn the_supervisor_is_checked() {
    expect(
        "supervisor_unknown_reaction",
        &[
            "key `supervisor.reaction` = \"pray\"",
            "\"hold\", \"home\" or \"cut\"",
        ],
    );
    expect(
        "supervisor_hold_without_stiffness",
        &["key `supervisor.stiffness_n_m`", "missing"],
    );
    expect(
        "supervisor_cut_with_gains",
        &[
            "key `supervisor.stiffness_n_m`",
            "only with reaction = \"hold\" or \"home\"",
        ],
    );
    expect(
        "supervisor_negative_braking",
        &["key `supervisor.braking_m_s2` = -3", "positive"],
    );
}

#[test]
fn a_reference_through_a_parallel_singularity_is_refused() {
    expect(
        "reference_through_singularity",
        &[
            "key `trajectory`",
            "past a parallel singularity",
            "the sign it has at home",
        ],
    );
}

#[test]
fn a_reference_past_a_joint_cone_is_refused() {
    expect(
        "reference_past_a_joint_cone",
        &[
            "key `trajectory`",
            "platform joint at the edge of its cone",
            "passive limits",
        ],
    );
}

/// A scenario of the good file's model, sine and controller with `extra`
/// added, which must be refused: its error.
fn refused(extra: &str) -> String {
    let text = format!(
        "model = \"../../../../models/flight-sim-6-3.toml\"\nduration_s = 2.0\n\
         [[trajectory.sine]]\namplitude = [0.1, 0.1, 0.1, 0.2, 0.2, 0.2]\nperiod_s = 1.0\n\
         [controller]\nkind = \"computed-torque\"\nnatural_frequency_hz = 15.0\n{extra}"
    );
    Scenario::from_toml_str(&text, data("inline.toml"))
        .expect_err(extra)
        .to_string()
}

/// Settings are checked against the machine they act on, with the
/// machine's value in the message.
#[test]
fn settings_inconsistent_with_the_machine_are_refused() {
    // the flight simulator's strokes are [0.95, 1.6] m: half of 0.65 m
    let err = refused("[supervisor]\nreaction = \"cut\"\nsoft_margin_m = 0.4\n");
    assert!(
        err.contains("key `supervisor.soft_margin_m` = 0.4")
            && err.contains("[0.95, 1.6] m")
            && err.contains("0.325"),
        "{err}"
    );
    let err = refused("[sensors]\nencoder_resolution_m = 0.7\n");
    assert!(
        err.contains("key `sensors.encoder_resolution_m` = 0.7") && err.contains("0.65"),
        "{err}"
    );
    let err =
        refused("[[faults]]\nkind = \"drive-saturation\"\nleg = 2\nat_s = 0.5\nlimit_n = 1e7\n");
    assert!(
        err.contains("key `faults[0].limit_n`") && err.contains("leg 2's drive peak"),
        "{err}"
    );
    // lifting the drive's limit makes the same fault meaningful
    let text = std::fs::read_to_string(data("good.toml")).unwrap()
        + "[plant.actuator]\nforce_limit = false\n[[faults]]\nkind = \"drive-saturation\"\nleg = 2\nat_s = 0.5\nlimit_n = 1e7\n";
    Scenario::from_toml_str(&text, data("inline.toml")).unwrap();
}

/// One plausibility rule for a quantity wherever it appears: a noise of
/// 1e300 m is refused in a fault as in the sensors.
#[test]
fn a_quantity_has_one_plausible_range_wherever_it_appears() {
    let sensors = refused("[sensors]\nencoder_noise_m = 1e300\n");
    let fault = refused("[[faults]]\nkind = \"noise-burst\"\nat_s = 0.5\nnoise_m = 1e300\n");
    for err in [&sensors, &fault] {
        assert!(err.contains("at most 1e3 m"), "{err}");
    }
    assert!(fault.contains("key `faults[0].noise_m`"), "{fault}");
}

/// A periodic term shorter than two control periods is refused by its key;
/// one whose derivatives overflow or ask joints for absurd speeds is
/// refused by the reference's check.
#[test]
fn references_the_loop_cannot_sample_are_refused() {
    let text = |period: &str, amplitude: &str| {
        format!(
            "model = \"../../../../models/flight-sim-6-3.toml\"\nduration_s = 0.1\n\
             [[trajectory.sine]]\namplitude = [{amplitude}, 0, 0, 0, 0, 0]\nperiod_s = {period}\n\
             [controller]\nkind = \"computed-torque\"\nnatural_frequency_hz = 15.0\n"
        )
    };
    let err = Scenario::from_toml_str(&text("1e-300", "0.01"), data("inline.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        // the value as written, not three hundred zeros
        err.contains("key `trajectory.sine[0].period_s` = 1e-300")
            && err.contains("two control periods"),
        "{err}"
    );
    // 5 mm at a 2.5 ms period asks 32 km/s² of the platform
    let err = Scenario::from_toml_str(&text("0.0025", "0.005"), data("inline.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("key `trajectory`") && err.contains("joint acceleration"),
        "{err}"
    );
    // the same amplitude at a 1 s period is a reference like any other
    Scenario::from_toml_str(&text("1.0", "0.001"), data("inline.toml")).unwrap();
}

/// A `[sweep]` of the wrong shape is named by its innermost key.
#[test]
fn a_bad_sweep_names_its_innermost_key() {
    let text = "model = \"../../../../models/flight-sim-6-3.toml\"\nduration_s = 0.1\n\
         [[trajectory.sine]]\namplitude = [0.01, 0, 0, 0, 0, 0]\nperiod_s = 1.0\n\
         [controller]\nkind = \"computed-torque\"\nnatural_frequency_hz = 15.0\n\
         [sweep]\ndraws = \"many\"\n[sweep.parameters]\n";
    let err = hexapod_sim::sweep::Sweep::from_toml_str(text, data("inline.toml"))
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(err.contains("key `sweep.draws`"), "{err}");
}
