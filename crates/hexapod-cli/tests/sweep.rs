//! `hexapod sweep`: shards merged give exactly the unsplit sweep's table and
//! page; a draw rerun alone gives its row; an interrupted sweep resumes
//! without running a finished draw again; bad sweeps are refused by key.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

const MODEL: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../models/flight-sim-6-3.toml"
);

fn hexapod(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hexapod"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .output()
        .expect("the binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hexapod-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A small sweep: `draws` plants of a 0.5 s sine through two controllers.
fn small(dir: &Path, draws: usize, duration_s: f64, extra: &str) -> String {
    let path = dir.join("small.toml");
    std::fs::write(
        &path,
        format!(
            "model = {MODEL:?}\nduration_s = {duration_s}\nseed = 5\n\
             [[trajectory.sine]]\namplitude = [0.05, 0.05, 0.05, 0.1, 0.1, 0.1]\nperiod_s = 1.0\n\
             [[plant.payload]]\nat_s = 0.0\nmass_kg = 45.2\n\
             [sensors]\nencoder_noise_m = 1.0e-6\n\
             [[controllers]]\nlabel = \"PD\"\nkind = \"joint-pd\"\nstiffness_n_m = 2.0e5\ndamping_n_s_m = 3000.0\n\
             [[controllers]]\nlabel = \"CT\"\nkind = \"computed-torque\"\nnatural_frequency_hz = 15.0\n\
             [sweep]\ndraws = {draws}\ntarget = {{ figure = \"rms_position_error_m\", max = 1.0e-3 }}\n\
             [sweep.parameters]\n\"plant.payload[0].mass_kg\" = {{ uniform = [20.0, 90.0] }}\n\
             \"plant.actuator.lag_s\" = {{ values = [0.0, 0.001, 0.002] }}\n\
             \"sensors.encoder_noise_m\" = {{ log_uniform = [1.0e-7, 1.0e-5] }}\n{extra}"
        ),
    )
    .unwrap();
    path.to_string_lossy().into_owned()
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn shards_merged_equal_the_unsplit_sweep_and_a_draw_rerun_equals_its_row() {
    let dir = scratch("shards");
    let s = small(&dir, 7, 0.5, "");
    let all = dir.join("all");
    ok(&hexapod(&["sweep", &s, "--out", all.to_str().unwrap()]));
    // three shards on one core each, merged
    let mut shards = Vec::new();
    for k in 0..3 {
        let d = dir.join(format!("shard{k}"));
        ok(&hexapod(&[
            "sweep",
            &s,
            "--shard",
            &format!("{k}/3"),
            "--jobs",
            "1",
            "--out",
            d.to_str().unwrap(),
        ]));
        shards.push(d.to_string_lossy().into_owned());
    }
    let merged = dir.join("merged");
    let mut args = vec!["sweep", "merge"];
    args.extend(shards.iter().map(String::as_str));
    args.extend(["--out", merged.to_str().unwrap()]);
    ok(&hexapod(&args));
    for f in [
        "sweep.parquet",
        "sweep.html",
        "sweep.json",
        "scatter-rms_position_error_m.svg",
        "histogram-peak_force_n.svg",
    ] {
        assert!(read(&all.join(f)) == read(&merged.join(f)), "{f} differs");
    }
    // a shard holds its own draws only, k ≡ 1 mod 3
    let names: Vec<String> = std::fs::read_dir(dir.join("shard1/draws"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    let mut names = names;
    names.sort();
    assert_eq!(names, ["draw-000001.json", "draw-000004.json"]);

    // draw 4 alone, with every output of a run: the same figures, exactly
    let one = dir.join("draw4");
    ok(&hexapod(&[
        "sweep",
        &s,
        "--draw",
        "4",
        "--out",
        one.to_str().unwrap(),
    ]));
    let row: serde_json::Value =
        serde_json::from_slice(&read(&all.join("draws/draw-000004.json"))).unwrap();
    for (r, folder) in row["rows"].as_array().unwrap().iter().zip(["pd", "ct"]) {
        let summary: serde_json::Value =
            serde_json::from_slice(&read(&one.join(folder).join("summary.json"))).unwrap();
        assert_eq!(summary["seed"], r["seed"]);
        let t = &summary["tracking"];
        assert_eq!(r["figures"][0], t["rms_position_error_m"], "{folder}");
        assert_eq!(r["figures"][1], t["max_position_error_m"], "{folder}");
        assert_eq!(r["figures"][4], summary["peak_force_n"], "{folder}");
    }
    // the table reads back with a row per draw and controller
    let file = std::fs::File::open(all.join("sweep.parquet")).unwrap();
    let reader = parquet::file::reader::SerializedFileReader::new(file).unwrap();
    use parquet::file::reader::FileReader;
    assert_eq!(reader.metadata().file_metadata().num_rows(), 14);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_resumed_sweep_runs_only_the_draws_it_lacks() {
    let dir = scratch("resume");
    let s = small(&dir, 6, 0.5, "");
    let out = dir.join("out");
    ok(&hexapod(&["sweep", &s, "--out", out.to_str().unwrap()]));
    let table = read(&out.join("sweep.parquet"));
    // as if interrupted after four draws: two are missing
    for k in [2, 5] {
        std::fs::remove_file(out.join(format!("draws/draw-{k:06}.json"))).unwrap();
    }
    let kept: Vec<(PathBuf, std::time::SystemTime)> = std::fs::read_dir(out.join("draws"))
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            let t = std::fs::metadata(&p).unwrap().modified().unwrap();
            (p, t)
        })
        .collect();
    assert_eq!(kept.len(), 4);
    std::thread::sleep(std::time::Duration::from_millis(20));
    let again = hexapod(&["sweep", &s, "--resume", "--out", out.to_str().unwrap()]);
    ok(&again);
    let said = String::from_utf8_lossy(&again.stderr);
    assert!(
        said.contains("4 of the 6 draws are done already; running the other 2"),
        "{said}"
    );
    assert!(String::from_utf8_lossy(&again.stdout).contains("(2 run now"));
    for (p, t) in &kept {
        assert_eq!(
            std::fs::metadata(p).unwrap().modified().unwrap(),
            *t,
            "{} was run again",
            p.display()
        );
    }
    assert!(
        read(&out.join("sweep.parquet")) == table,
        "the resumed table differs"
    );
    // without --resume the sweep starts afresh
    let fresh = hexapod(&["sweep", &s, "--out", out.to_str().unwrap()]);
    ok(&fresh);
    assert!(String::from_utf8_lossy(&fresh.stdout).contains("(6 run now"));
    // a changed scenario does not resume into the old folder
    let changed = small(&dir, 6, 0.6, "");
    let refused = hexapod(&[
        "sweep",
        &changed,
        "--resume",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(refused.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&refused.stderr)
        .contains("holds a sweep of another scenario or model"));
    std::fs::remove_dir_all(&dir).ok();
}

/// Ctrl-C during a sweep keeps the finished draws and exits 130; `--resume`
/// then finishes exactly the rest.
#[cfg(unix)]
#[test]
fn an_interrupted_sweep_keeps_its_finished_draws() {
    let dir = scratch("interrupt");
    let s = small(&dir, 100, 3.0, "");
    let out = dir.join("out");
    let child = Command::new(env!("CARGO_BIN_EXE_hexapod"))
        .args(["sweep", &s, "--jobs", "1", "--out", out.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // wait for the first finished draw, then interrupt
    let draws = out.join("draws");
    let start = std::time::Instant::now();
    while std::fs::read_dir(&draws).map_or(0, |d| d.count()) < 2 {
        assert!(start.elapsed().as_secs() < 120, "no draw finished");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    assert!(Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap()
        .success());
    let first = child.wait_with_output().unwrap();
    assert_eq!(
        first.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let kept = std::fs::read_dir(&draws)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "json")
        })
        .count();
    assert!((2..100).contains(&kept), "{kept} draws kept");
    let again = hexapod(&["sweep", &s, "--resume", "--out", out.to_str().unwrap()]);
    ok(&again);
    let said = String::from_utf8_lossy(&again.stderr);
    assert!(
        said.contains(&format!(
            "{kept} of the 100 draws are done already; running the other {}",
            100 - kept
        )),
        "{said}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_sweeps_are_refused_with_their_key() {
    let dir = scratch("bad");
    let cases = [
        (
            "\"plant.friction.colomb_n\" = { uniform = [1.0, 2.0] }\n",
            &[
                "sweep.parameters.\"plant.friction.colomb_n\"",
                "unknown field `colomb_n`",
            ][..],
        ),
        (
            "\"duration_s\" = { uniform = [1.0, 2.0] }\n",
            &[
                "sweep.parameters.\"duration_s\"",
                "a path into the plant or the sensors",
            ][..],
        ),
        (
            "\"plant.friction.scale\" = { uniform = [2.0, 1.0] }\n",
            &["sweep.parameters.\"plant.friction.scale\"", "lo ≤ hi"][..],
        ),
        (
            "\"plant.friction.scale\" = { gaussian = [1.0, 0.1] }\n",
            &[
                "sweep.parameters.\"plant.friction.scale\"",
                "unknown field `gaussian`",
            ][..],
        ),
        (
            "\"plant.payload[1].mass_kg\" = { uniform = [20.0, 30.0] }\n",
            &["sweep.parameters.\"plant.payload[1].mass_kg\"", "no [1]"][..],
        ),
        (
            "\"plant.friction.drift_amplitude\" = { uniform = [-0.1, 0.1] }\n",
            &[
                "key `sweep.parameters.\"plant.friction.drift_amplitude\"` = -0.1",
                "key `plant.friction.drift_amplitude` = -0.1",
                "a number >= 0",
            ][..],
        ),
    ];
    for (extra, parts) in cases {
        let s = small(&dir, 4, 0.5, extra);
        let out = hexapod(&["sweep", &s, "--out", dir.join("x").to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(1), "{extra}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("small.toml"), "file not named: {err}");
        for p in parts {
            assert!(err.contains(p), "{extra}: `{p}` not in {err}");
        }
    }
    let s = small(&dir, 4, 0.5, "");
    for (args, part) in [
        (vec!["--shard", "3/3"], "--shard 3/3: expected K/M"),
        (vec!["--shard", "x"], "--shard x: expected K/M"),
        (vec!["--draw", "4"], "--draw 4: the sweep has draws 0 to 3"),
    ] {
        let mut a = vec!["sweep", s.as_str()];
        a.extend(args);
        let out = hexapod(&a);
        assert_eq!(out.status.code(), Some(1));
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(part),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
