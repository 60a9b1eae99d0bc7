//! The `hexapod` binary as users and tools drive it: exit codes, messages on
//! stderr, and the JSON-lines batch behaviour.

use std::io::Write;
use std::process::{Command, Output, Stdio};

const MODEL: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../models/flight-sim-6-3.toml"
);

fn hexapod(args: &[&str], stdin: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_hexapod"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    child.wait_with_output().unwrap()
}

fn lines(out: &Output) -> Vec<serde_json::Value> {
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("every output line is JSON"))
        .collect()
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn check_prints_the_key_figures() {
    let out = hexapod(&["check", MODEL], "");
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for part in [
        "valid",
        "1.2604",
        "134.058",
        "condition number",
        "99.200 kg",
    ] {
        assert!(text.contains(part), "`{part}` missing from:\n{text}");
    }
}

#[test]
fn check_json_gives_static_forces_to_a_micronewton() {
    let out = hexapod(&["check", MODEL, "--json"], "");
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for f in numbers(&v["static_forces_n"]) {
        assert!((f - 134.058_280_307).abs() < 1e-6, "{f}");
    }
}

#[test]
fn bad_model_fails_with_file_and_key() {
    let bad = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../hexapod-core/tests/data/bad/negative_platform_mass.toml"
    );
    let out = hexapod(&["check", bad], "");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("negative_platform_mass.toml") && err.contains("platform.mass_kg"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn missing_model_file_is_an_error() {
    let out = hexapod(&["ik", "nowhere.toml"], "");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read model file 'nowhere.toml'"));
}

#[test]
fn bad_arguments_exit_with_usage_error() {
    let out = hexapod(&["fly", MODEL], "");
    assert_eq!(out.status.code(), Some(2));
    let out = hexapod(&["fk", MODEL, "--tolerance=-1"], "");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--tolerance"));
}

#[test]
fn batch_lines_fail_one_at_a_time() {
    let input = concat!(
        "{\"position\":[0,0,1],\"quaternion\":[1,0,0,0]}\n",
        "not json\n",
        "{\"position\":[0,0,1],\"quaternion\":[1,0,0,0],\"rpy\":[0,0,0]}\n",
        "{\"position\":[0,0,1],\"quaternion\":[2,0,0,0]}\n",
        "{\"position\":[0.05,0,1],\"rpy\":[0,0.1,0]}\n",
    );
    let out = hexapod(&["ik", MODEL], input);
    assert_eq!(
        out.status.code(),
        Some(1),
        "a failed line makes the exit status 1"
    );
    let v = lines(&out);
    assert_eq!(v.len(), 5, "one output line per input line");
    assert!(v[0]["joints"].is_array());
    assert!(v[1]["error"].as_str().unwrap().contains("line 2"));
    assert!(v[2]["error"].as_str().unwrap().contains("not both"));
    assert!(v[3]["error"].as_str().unwrap().contains("unit quaternion"));
    assert!(v[4]["joints"].is_array());
}

#[test]
fn fk_inverts_ik_through_the_command_line() {
    let pose = "{\"position\":[0.04,-0.03,1.06],\"rpy\":[0.05,-0.08,0.12]}\n";
    let ik = lines(&hexapod(&["ik", MODEL], pose));
    let q = ik[0]["joints"].to_string();
    assert_eq!(ik[0]["in_range"], true);
    let fk = lines(&hexapod(&["fk", MODEL], &format!("{{\"joints\":{q}}}\n")));
    let p = numbers(&fk[0]["position"]);
    let rpy = numbers(&fk[0]["rpy"]);
    for (a, b) in p.iter().zip([0.04, -0.03, 1.06]) {
        assert!((a - b).abs() < 1e-10);
    }
    for (a, b) in rpy.iter().zip([0.05, -0.08, 0.12]) {
        assert!((a - b).abs() < 1e-10);
    }
    assert!(fk[0]["iterations"].as_u64().unwrap() >= 1);
}

#[test]
fn fk_out_of_range_is_an_error_line() {
    let out = hexapod(&["fk", MODEL], "{\"joints\":[1,1,1,1,1,2]}\n");
    assert_eq!(out.status.code(), Some(1));
    assert!(lines(&out)[0]["error"]
        .as_str()
        .unwrap()
        .contains("leg 6 joint at 2 m is outside its range [0.95, 1.6] m"));
}

#[test]
fn dynamics_round_trip_and_statics() {
    let state = "\"position\":[0.02,0.01,1.03],\"rpy\":[0.03,-0.02,0.05],\"velocity\":[0.1,-0.2,0.05],\"angular_velocity\":[0.3,0.1,-0.2]";
    let inv = lines(&hexapod(
        &["dynamics", "inverse", MODEL],
        &format!("{{{state},\"linear_acceleration\":[1,-0.5,0.2],\"angular_acceleration\":[0.4,0.3,-1]}}\n"),
    ));
    let forces = inv[0]["forces"].to_string();
    let fwd = lines(&hexapod(
        &["dynamics", "forward", MODEL],
        &format!("{{{state},\"forces\":{forces}}}\n"),
    ));
    let a = numbers(&fwd[0]["linear_acceleration"]);
    let alpha = numbers(&fwd[0]["angular_acceleration"]);
    for (x, y) in a
        .iter()
        .chain(alpha.iter())
        .zip([1.0, -0.5, 0.2, 0.4, 0.3, -1.0])
    {
        assert!((x - y).abs() < 1e-9, "{x} vs {y}");
    }

    let home = "{\"position\":[0,0,1],\"quaternion\":[1,0,0,0],\"linear_acceleration\":[0,0,0],\"angular_acceleration\":[0,0,0]}\n";
    let stat = lines(&hexapod(
        &["dynamics", "inverse", MODEL, "--no-friction"],
        home,
    ));
    for f in numbers(&stat[0]["forces"]) {
        assert!((f - 134.058_280_307).abs() < 1e-6, "{f}");
    }
}

#[test]
fn dynamics_rejects_poses_outside_the_range() {
    let out = hexapod(
        &["dynamics", "forward", MODEL],
        "{\"position\":[0,0,1.5],\"quaternion\":[1,0,0,0],\"forces\":[0,0,0,0,0,0]}\n",
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(lines(&out)[0]["error"]
        .as_str()
        .unwrap()
        .contains("outside its range"));
}

const HEXASLIDE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/hexaslide.toml");
const HEXAGLIDE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/hexaglide.toml");

/// `check` of a PUS machine gives the facts of its kind: sliders and their
/// margins to the rail ends, the links' distance from the serial
/// singularity, the reflected mass of the screw and the conditioning.
#[test]
fn check_reports_the_facts_of_a_pus_machine() {
    let out = hexapod(&["check", HEXASLIDE, "--json"], "");
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["leg_kind"], "pus");
    assert_eq!(v["drive_kind"], "ball-screw");
    for q in numbers(&v["home_joints_m"]) {
        assert!((q - 0.2529413).abs() < 5e-8, "{q}");
    }
    let margins = v["home_range_margins_m"][0].clone();
    assert!((margins[0].as_f64().unwrap() - 0.2529413).abs() < 5e-8);
    assert!((margins[1].as_f64().unwrap() - 0.2470587).abs() < 5e-8);
    // the link makes asin(0.83354) = 56.46° with the plane across its rail
    for a in numbers(&v["serial_singularity"]["home_link_angles_deg"]) {
        assert!((a - 56.46).abs() < 0.01, "{a}");
    }
    assert!((v["reflected_mass_kg"].as_f64().unwrap() - 78.9568).abs() < 1e-4);
    assert!((v["peak_force_n"].as_f64().unwrap() - 1884.96).abs() < 1e-2);
    assert!((v["condition_number"].as_f64().unwrap() - 2.00).abs() < 0.01);
    for f in numbers(&v["static_forces_n"]) {
        assert!((f - 51.8911356).abs() < 1e-6, "{f}");
    }

    let text = hexapod(&["check", HEXAGLIDE], "");
    let text = String::from_utf8_lossy(&text.stdout);
    for part in [
        "6 × pus, linear-motor drive",
        "rail 0 … 2.4 m",
        "4.57",
        "206.405827",
    ] {
        assert!(text.contains(part), "`{part}` missing from:\n{text}");
    }
}

/// The batch commands take and give the same keys on every machine: `ik`
/// gives slider positions under "joints", `fk` takes them back, `dynamics`
/// gives slider forces; an unreachable pose is an error line naming the leg.
#[test]
fn batch_commands_work_on_a_pus_machine() {
    let pose = "{\"position\":[0.03,-0.02,-0.5],\"rpy\":[0.02,-0.03,0.05]}\n";
    let ik = lines(&hexapod(&["ik", HEXAGLIDE], pose));
    let q = ik[0]["joints"].to_string();
    let fk = lines(&hexapod(
        &["fk", HEXAGLIDE],
        &format!("{{\"joints\":{q}}}\n"),
    ));
    for (a, b) in numbers(&fk[0]["position"]).iter().zip([0.03, -0.02, -0.5]) {
        assert!((a - b).abs() < 1e-10);
    }
    let home = "{\"position\":[0,0,-0.53],\"quaternion\":[1,0,0,0],\"linear_acceleration\":[0,0,0],\"angular_acceleration\":[0,0,0]}\n";
    let stat = lines(&hexapod(
        &["dynamics", "inverse", HEXAGLIDE, "--no-friction"],
        home,
    ));
    let f = numbers(&stat[0]["forces"]);
    assert!(
        (f[0] - 206.405827).abs() < 1e-6 && (f[1] + 206.405827).abs() < 1e-6,
        "{f:?}"
    );

    let far = "{\"position\":[0,0,1.5],\"rpy\":[0,0,0]}\n";
    let out = hexapod(&["ik", HEXASLIDE], far);
    assert_eq!(out.status.code(), Some(1));
    let err = lines(&out)[0]["error"].as_str().unwrap().to_string();
    assert!(
        err.contains("leg 1: no position reaches the platform joint"),
        "{err}"
    );
}

/// `workspace --json`: travel on all six axes with the limit at each end,
/// the singularity distances; the ends of z are where a leg's range ends.
#[test]
fn workspace_gives_travel_with_its_limits() {
    let model = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/flight-sim-6-3.toml"
    );
    let out = hexapod(&["workspace", model, "--json"], "");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in ["x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"] {
        let [lo, hi] = [
            v["travel"][key][0].as_f64().unwrap(),
            v["travel"][key][1].as_f64().unwrap(),
        ];
        assert!(lo < 0.0 && hi > 0.0, "{key}: {lo} … {hi}");
    }
    assert_eq!(v["travel_limits"]["z_m"][1], "leg 1 at its maximum length");
    // a 6-3 platform is singular at a quarter turn of yaw
    let yaw = v["parallel_singularity_distance"]["yaw_rad"][1]
        .as_f64()
        .unwrap();
    assert!((yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-9, "{yaw}");
    assert!(v["largest_cube_half_side_m"].as_f64().unwrap() > 0.1);
    assert!(v["largest_tilt_cone_rad"].as_f64().unwrap() > 0.5);
    assert_eq!(v["volume_pieces"], 1);
    assert_eq!(
        v["orientation_workspace"]["max_tilt_rad"]
            .as_array()
            .unwrap()
            .len(),
        v["orientation_workspace"]["torsion_rad"]
            .as_array()
            .unwrap()
            .len()
    );
    // along a direction, and the pictures into a folder
    let dir = std::env::temp_dir().join(format!("hexapod-workspace-{}", std::process::id()));
    let out = hexapod(
        &[
            "workspace",
            model,
            "--json",
            "--direction",
            "0,0,-2",
            "--out",
            dir.to_str().unwrap(),
        ],
        "",
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // straight down, the 6-3 platform is singular in the base plane, 1 m below
    let down = v["parallel_singularity_along"]["distance_m"]
        .as_f64()
        .unwrap();
    assert!((down - 1.0).abs() < 1e-9, "{down}");
    for f in [
        "slice-xy-3.svg",
        "slice-xz.svg",
        "orientation.svg",
        "workspace.json",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    std::fs::remove_dir_all(&dir).ok();
    let bad = hexapod(&["workspace", model, "--direction", "0,0,0"], "");
    assert!(
        String::from_utf8_lossy(&bad.stderr).contains("--direction 0,0,0: expected a direction")
    );
    let bad = hexapod(&["workspace", model, "--rpy-deg", "10,0"], "");
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr)
        .contains("--rpy-deg 10,0: expected 3 numbers separated by commas, got 2"));
    let out = hexapod(&["workspace", model, "--at", "0,0,2"], "");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr)
        .contains("the pose is not feasible: leg 1 at its maximum length"));
}

/// `sizing` of a model over an acceleration box and of a scenario's reference.
#[test]
fn sizing_of_a_model_and_of_a_scenario() {
    let model = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/hexaglide.toml");
    let out = hexapod(
        &["sizing", model, "--json", "--acceleration", "2,2,2,0,0,0"],
        "",
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["peak_force_n"].as_array().unwrap().len(), 6);
    // a box of twists too, and the envelope over the workspace
    let out = hexapod(
        &[
            "sizing",
            model,
            "--json",
            "--acceleration",
            "2,2,2,0,0,0",
            "--velocity-box",
            "0.5,0.5,0.5,0,0,0",
            "--envelope",
            "12",
        ],
        "",
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let w: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for i in 0..6 {
        let at_rest = v["peak_force_n"][i].as_f64().unwrap();
        let bound = w["velocity_box"]["force_bound_n"][i].as_f64().unwrap();
        let reached = w["velocity_box"]["reached_at_corners_n"][i]
            .as_f64()
            .unwrap();
        assert!(
            reached <= bound && at_rest <= bound,
            "leg {i}: {at_rest} {reached} {bound}"
        );
        assert!(w["envelope"]["peak_force_n"][i].as_f64().unwrap() >= at_rest * 0.5);
    }
    assert_eq!(w["envelope"]["positions"], 12 * 12 * 12);
    let bad = hexapod(&["sizing", model, "--envelope", "1"], "");
    assert!(
        String::from_utf8_lossy(&bad.stderr).contains("--envelope 1: expected between 2 and 400")
    );
    let scenario = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/flight-sim-computed-torque-sine.toml"
    );
    let out = hexapod(&["sizing", scenario, "--json"], "");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let a = &v["actuators"][0];
    // Wu & Gu's sine moves leg 1 at 1.32 m/s at most; its stroke stays inside 0.95–1.6 m
    assert!(
        (a["peak_speed_m_s"].as_f64().unwrap() - 1.318).abs() < 1e-3,
        "{a}"
    );
    assert!(a["stroke_m"][0].as_f64().unwrap() > 0.95 && a["stroke_m"][1].as_f64().unwrap() < 1.6);
    let bad = hexapod(&["sizing", model, "--acceleration", "1,1,1,1,1,x"], "");
    assert!(String::from_utf8_lossy(&bad.stderr).contains("`x` is not a finite number"));
}

/// `check SCENARIO`: a reference through a parallel singularity is refused
/// with the time it crosses; a valid one says how close it comes.
#[test]
fn check_of_a_scenario_reports_its_reference_clearance() {
    let scenario = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/flight-sim-computed-torque-sine.toml"
    );
    let out = hexapod(&["check", scenario, "--json"], "");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let r = &v["reference"];
    let ic = r["min_inverse_condition"].as_f64().unwrap();
    assert!(ic > 0.3 && ic < 0.6, "{r}");
    let margin = r["min_joint_margin_m"].as_f64().unwrap();
    assert!(margin > 0.0 && margin < 0.3, "{r}");
    let bad = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../hexapod-sim/tests/data/bad/reference_through_singularity.toml"
    );
    let out = hexapod(&["check", bad], "");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("past a parallel singularity") && err.contains("t = 1.314 s"),
        "{err}"
    );
}
