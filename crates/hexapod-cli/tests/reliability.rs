//! The classes of hostile input and interruption the binary must survive:
//! closed pipes and full disks, bad bytes and shapes in batch lines,
//! results that overflow, runs too large to start, folder names that would
//! escape or collide, Ctrl-C in the middle of a run, runs that stop early
//! in `reproduce`.

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

const MODEL: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../models/flight-sim-6-3.toml"
);

fn hexapod(args: &[&str], stdin: &[u8]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_hexapod"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    child.stdin.take().unwrap().write_all(stdin).unwrap();
    child.wait_with_output().unwrap()
}

/// The binary run with `args`, sent SIGINT (by its pid) after `ms`, to its end.
fn interrupted_after(args: &[&str], ms: u64) -> Output {
    let child = Command::new(env!("CARGO_BIN_EXE_hexapod"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    std::thread::sleep(std::time::Duration::from_millis(ms));
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    child.wait_with_output().unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hexapod-rel-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn scenario(dir: &std::path::Path, file: &str, body: &str) -> String {
    let path = dir.join(file);
    std::fs::write(&path, format!("model = {MODEL:?}\n{body}")).unwrap();
    path.to_string_lossy().into_owned()
}

const SINE: &str = "[[trajectory.sine]]\namplitude = [0.02, 0, 0, 0, 0, 0]\nperiod_s = 1.0\n";
const CT: &str = "[controller]\nkind = \"computed-torque\"\nnatural_frequency_hz = 15.0\n";

/// A reader that closes the pipe early ends the program quietly with the
/// conventional 141; a full disk is an error that says so.
#[test]
fn closed_pipes_end_quietly_and_full_disks_are_errors() {
    let many = "{\"position\":[0,0,1.05],\"rpy\":[0,0,0]}\n".repeat(200_000);
    let mut child = Command::new(env!("CARGO_BIN_EXE_hexapod"))
        .args(["ik", MODEL])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(many.as_bytes());
    });
    // read one line, then close our end
    let mut stdout = child.stdout.take().unwrap();
    let mut first = [0u8; 64];
    std::io::Read::read_exact(&mut stdout, &mut first).unwrap();
    drop(stdout);
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    assert_eq!(
        out.status.code(),
        Some(141),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    if std::path::Path::new("/dev/full").exists() {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_hexapod"))
            .args(["check", MODEL])
            .stdout(full)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("cannot write standard output"), "{err}");
    }
}

/// Each batch line is decoded on its own: bad bytes, an array, an array of
/// the wrong length, a result that overflows — each gets its error line,
/// the batch goes on, the status says some failed.
#[test]
fn every_bad_batch_line_gets_its_own_error() {
    let mut input = b"{\"position\":[0,0,1.05],\"rpy\":[0,0,0]}\n".to_vec();
    input.extend_from_slice(b"\xff\xfe\n");
    input.extend_from_slice(b"[1,2,3]\n");
    input.extend_from_slice(b"{\"position\":[0,0,1,4],\"rpy\":[0,0,0]}\n");
    input.extend_from_slice(b"{\"position\":[0,0],\"rpy\":[0,0,0]}\n");
    input.extend_from_slice(b"{\"position\":[1e308,0,1],\"rpy\":[0,0,0]}\n");
    input.extend_from_slice(b"{\"position\":[0,0,1.05],\"rpy\":[0,0,0]}\n");
    let out = hexapod(&["ik", MODEL], &input);
    assert_eq!(out.status.code(), Some(1));
    let lines: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 7);
    let error = |k: usize| lines[k]["error"].as_str().unwrap_or("").to_string();
    assert!(lines[0]["joints"].is_array() && lines[6]["joints"].is_array());
    assert!(error(1).contains("line 2: not UTF-8"), "{}", error(1));
    assert!(error(2).contains("expected a JSON object"), "{}", error(2));
    assert!(
        error(3).contains("\"position\": got 4 numbers"),
        "{}",
        error(3)
    );
    assert!(
        error(4).contains("\"position\": expected 3 numbers, got 2"),
        "{}",
        error(4)
    );
    assert!(
        error(5).contains("not finite") && error(5).contains("overflow"),
        "{}",
        error(5)
    );
    // no output number is ever null
    assert!(!String::from_utf8_lossy(&out.stdout).contains("null"));
}

/// A run too large to record is refused before it starts, naming the limit;
/// a long run's reference check stays bounded in time.
#[test]
fn runs_are_bounded_before_they_start() {
    let dir = scratch("bounds");
    let big = scenario(&dir, "big.toml", &format!("duration_s = 1e9\n{SINE}{CT}"));
    let start = std::time::Instant::now();
    let out = hexapod(
        &["simulate", &big, "--out", dir.join("o").to_str().unwrap()],
        b"",
    );
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("key `duration_s`") && err.contains("GB"),
        "{err}"
    );
    assert!(start.elapsed().as_secs_f64() < 10.0);
    let fast = scenario(
        &dir,
        "fast.toml",
        &format!("duration_s = 1e9\n[rates]\ncontrol_hz = 1e9\n{SINE}{CT}"),
    );
    let out = hexapod(
        &["simulate", &fast, "--out", dir.join("o").to_str().unwrap()],
        b"",
    );
    assert_eq!(out.status.code(), Some(1));
    std::fs::remove_dir_all(&dir).ok();
}

/// Names that become folders may not escape the output folder, and two runs
/// may not write into one.
#[test]
fn folder_names_are_safe_and_unique() {
    let dir = scratch("names");
    let escape = scenario(
        &dir,
        "escape.toml",
        &format!("name = \"..\"\nduration_s = 0.1\n{SINE}{CT}"),
    );
    let out = hexapod(&["simulate", &escape], b"");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("key `name` = \"..\""));
    let pd = "kind = \"joint-pd\"\nstiffness_n_m = 1e5\ndamping_n_s_m = 1e3\n";
    let twins = scenario(
        &dir,
        "twins.toml",
        &format!("duration_s = 0.1\n{SINE}[[controllers]]\nlabel = \"PD a\"\n{pd}[[controllers]]\nlabel = \"pd-a\"\n{pd}"),
    );
    let out = hexapod(&["simulate", &twins], b"");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("\"PD a\" and this one both write to 'pd-a'"),
        "{err}"
    );

    // two scenario files of one name in reproduce
    let folder = scratch("same-name");
    scenario(
        &folder,
        "a.toml",
        &format!("name = \"same\"\nduration_s = 0.1\n{SINE}{CT}"),
    );
    scenario(
        &folder,
        "b.toml",
        &format!("name = \"same\"\nduration_s = 0.1\n{SINE}{CT}"),
    );
    let out = hexapod(
        &[
            "reproduce",
            "--scenarios",
            folder.to_str().unwrap(),
            "--out",
            dir.join("r").to_str().unwrap(),
        ],
        b"",
    );
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("a.toml") && err.contains("b.toml") && err.contains("'same'"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
    std::fs::remove_dir_all(&folder).ok();
}

/// `reproduce` writes the whole report and then says, with its status, that
/// a run stopped early.
#[test]
fn reproduce_fails_when_a_run_stopped() {
    let folder = scratch("stops");
    scenario(&folder, "ok.toml", &format!("duration_s = 0.1\n{SINE}{CT}"));
    // a joint PD too soft to hold the platform: it sinks out of its strokes
    scenario(
        &folder,
        "sinks.toml",
        &format!("duration_s = 3.0\n{SINE}[controller]\nkind = \"joint-pd\"\nstiffness_n_m = 10.0\ndamping_n_s_m = 1.0\ngravity_compensation = false\n"),
    );
    let out_dir = scratch("stops-out");
    let out = hexapod(
        &[
            "reproduce",
            "--scenarios",
            folder.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
        ],
        b"",
    );
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("runs stopped early") && err.contains("sinks"),
        "{err}"
    );
    assert!(out_dir.join("index.html").exists() && out_dir.join("ok/summary.json").exists());
    std::fs::remove_dir_all(&folder).ok();
    std::fs::remove_dir_all(&out_dir).ok();
}

/// Ctrl-C in the middle of a run: it stops at the next tick, writes what it
/// has with `"stopped": "interrupted …"`, clears what an earlier run left,
/// and ends with 130.
#[cfg(unix)]
#[test]
fn an_interrupted_run_keeps_what_it_has_and_says_so() {
    let dir = scratch("interrupt");
    let long = scenario(
        &dir,
        "long.toml",
        // long enough to be running when interrupted, short enough that its
        // reference is checked well within the 1.5 s before the interrupt
        &format!("duration_s = 600\n[rates]\nsubsteps = 4\n{SINE}{CT}"),
    );
    let out_dir = dir.join("out");
    std::fs::create_dir_all(&out_dir).unwrap();
    // what an earlier run left
    std::fs::write(out_dir.join("errors.svg"), "old").unwrap();
    let out = interrupted_after(
        &["simulate", &long, "--out", out_dir.to_str().unwrap()],
        1500,
    );
    assert_eq!(
        out.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
            .unwrap();
    assert!(
        summary["stopped"]
            .as_str()
            .unwrap()
            .starts_with("interrupted at t ="),
        "{summary}"
    );
    let simulated = summary["duration_s"].as_f64().unwrap();
    assert!(simulated > 0.0 && simulated < 600.0, "{simulated}");
    assert_ne!(
        std::fs::read_to_string(out_dir.join("errors.svg")).unwrap(),
        "old"
    );
    assert!(out_dir.join("timeseries.csv.gz").exists());
    assert!(!out_dir.join("timeseries.csv.gz.part").exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// A JSON line that gives a key twice is refused naming the key (at any
/// depth), and a byte-order mark before the first line is not JSON's.
#[test]
fn repeated_keys_are_refused_and_a_byte_order_mark_is_accepted() {
    let twice = "{\"position\":[0,0,1.2],\"rpy\":[0,0,0],\"position\":[0,0,1.1]}\n";
    let out = hexapod(&["ik", MODEL], twice.as_bytes());
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("key \\\"position\\\" given twice"), "{text}");
    let nested = "{\"joints\":[1.3,1.3,1.3,1.3,1.3,1.3],\"guess\":{\"position\":[0,0,1.2],\"position\":[0,0,1.1],\"rpy\":[0,0,0]}}\n";
    let out = hexapod(&["fk", MODEL], nested.as_bytes());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("key \\\"guess.position\\\" given twice"),
        "{text}"
    );
    let mut bom = "\u{feff}".as_bytes().to_vec();
    bom.extend_from_slice(b"{\"position\":[0,0,1.2],\"rpy\":[0,0,0]}\n");
    let out = hexapod(&["ik", MODEL], &bom);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
}

/// Every numeric option is held to the plausible range of its quantity, and
/// a result that overflows is an error, never `null` with success: for
/// options drawn over the whole range of f64.
#[test]
fn numeric_options_that_overflow_are_refused_by_name() {
    use proptest::prelude::*;
    use proptest::test_runner::{Config, TestRunner};
    let wild = (-300.0..300.0f64, any::<bool>()).prop_map(|(e, neg)| {
        if neg {
            -(10f64.powf(e))
        } else {
            10f64.powf(e)
        }
    });
    let option = prop_oneof![
        Just(("--acceleration", 6)),
        Just(("--velocity", 6)),
        Just(("--velocity-box", 6)),
        Just(("--at", 3)),
        Just(("--rpy-deg", 3)),
    ];
    let mut runner = TestRunner::new(Config {
        cases: 64,
        ..Config::default()
    });
    runner
        .run(
            &(option, proptest::collection::vec(wild, 6)),
            |((flag, n), values)| {
                let list = values[..n]
                    .iter()
                    .map(|x| format!("{x:e}"))
                    .collect::<Vec<_>>()
                    .join(",");
                let arg = format!("{flag}={list}");
                let out = hexapod(&["sizing", MODEL, &arg, "--json"], b"");
                let stdout = String::from_utf8_lossy(&out.stdout);
                let stderr = String::from_utf8_lossy(&out.stderr);
                if out.status.success() {
                    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
                    let peaks = v["peak_force_n"].as_array().unwrap();
                    prop_assert!(
                        peaks.iter().all(|x| x.as_f64().is_some_and(f64::is_finite)),
                        "{arg}: {stdout}"
                    );
                } else {
                    prop_assert!(
                        stderr.contains(flag)
                            || stderr.contains("not feasible")
                            || stderr.contains("overflow"),
                        "{arg}: {stderr}"
                    );
                }
                Ok(())
            },
        )
        .unwrap();
    // a direction whose norm overflows is still a direction
    let out = hexapod(
        &["workspace", MODEL, "--direction=1e300,1e300,0", "--json"],
        b"",
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["parallel_singularity_along"]["direction"][0]
        .as_f64()
        .is_some_and(|d| (d - 0.5f64.sqrt()).abs() < 1e-12));
    // a number of workers that would exhaust the threads
    for args in [
        ["reproduce", "--jobs", "100000"],
        ["reproduce", "--jobs", "0"],
    ] {
        let out = hexapod(&args, b"");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && stderr.contains("--jobs"),
            "{stderr}"
        );
    }
    // a tolerance that would take hours is refused with the time it would take
    let out = hexapod(&["workspace", MODEL, "--volume-tolerance=1e-14"], b"");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && stderr.contains("would take up to about"),
        "{stderr}"
    );
}

/// An output is written whole under its name only where the name is free
/// or a regular file: a link, a folder or a device is refused and left as
/// it was, a named pipe is written into, and no `.part` stays behind.
#[cfg(unix)]
#[test]
fn outputs_never_replace_what_is_not_a_regular_file() {
    let dir = scratch("targets");
    let kept = dir.join("kept.xml");
    std::fs::write(&kept, "keep").unwrap();
    let link = dir.join("link.xml");
    std::os::unix::fs::symlink(&kept, &link).unwrap();
    let folder = dir.join("folder.xml");
    std::fs::create_dir(&folder).unwrap();
    for target in [&link, &folder] {
        let out = hexapod(
            &["export", "mjcf", MODEL, "--out", &target.to_string_lossy()],
            b"",
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{stderr}");
        assert!(
            stderr.contains("link.xml") || stderr.contains("folder.xml"),
            "{stderr}"
        );
    }
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(folder.is_dir());
    assert_eq!(std::fs::read_to_string(&kept).unwrap(), "keep");
    let out = hexapod(&["export", "mjcf", MODEL, "--out", "/dev/null"], b"");
    assert!(String::from_utf8_lossy(&out.stderr).contains("character device"));
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().ends_with(".part"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    // a regular file is replaced whole
    let out = hexapod(
        &["export", "mjcf", MODEL, "--out", &kept.to_string_lossy()],
        b"",
    );
    assert!(out.status.success());
    assert!(std::fs::read_to_string(&kept).unwrap().contains("<mujoco"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// An error's cause is said once.
#[test]
fn an_error_says_its_cause_once() {
    let out = hexapod(&["check", "/no/such/model.toml"], b"");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        stderr.matches("No such file or directory").count(),
        1,
        "{stderr}"
    );
}

/// The long design computations stop at the first Ctrl-C: a volume at the
/// finest tolerance accepted (about 31 s for the Hexaglide) and an envelope
/// of 200³ positions (about 4.4 s) end within seconds with 130, the
/// envelope with what it reached.
#[test]
fn long_design_computations_stop_at_the_first_interrupt() {
    let hexaglide = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/hexaglide.toml");
    for args in [
        vec!["workspace", hexaglide, "--volume-tolerance", "1e-8"],
        vec!["sizing", MODEL, "--envelope", "200", "--json"],
    ] {
        let clock = std::time::Instant::now();
        let out = interrupted_after(&args, 1000);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(130), "{args:?}: {stderr}");
        // a second of start, then at most seconds to stop
        assert!(clock.elapsed().as_secs_f64() < 11.0, "{args:?}");
        assert!(stderr.contains("interrupted"), "{stderr}");
        if args[0] == "sizing" {
            let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            let e = &v["envelope"];
            assert_eq!(e["interrupted"], true);
            assert!(e["evaluated"].as_u64().unwrap() < e["positions"].as_u64().unwrap());
        }
    }
}
