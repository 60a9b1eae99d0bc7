//! `hexapod simulate` and `hexapod reproduce` as users run them.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn data(name: &str) -> String {
    format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hexapod-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn hexapod(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hexapod"))
        .args(args)
        .output()
        .unwrap()
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// The text of a gzip file.
fn gunzip(path: &std::path::Path) -> String {
    use std::io::Read;
    let mut text = String::new();
    flate2::read::GzDecoder::new(std::fs::File::open(path).unwrap())
        .read_to_string(&mut text)
        .unwrap();
    text
}

#[test]
fn simulate_writes_series_summary_and_plots() {
    let out = scratch("simulate");
    let o = hexapod(&[
        "simulate",
        &data("short-ct.toml"),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "timeseries.csv.gz",
        "summary.json",
        "tracking.svg",
        "errors.svg",
        "forces.svg",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let s = summary(&out);
    for key in [
        "scenario",
        "controller",
        "duration_s",
        "wall_time_s",
        "peak_force_n",
        "saturation_time_s",
    ] {
        assert!(!s[key].is_null(), "{key} missing");
    }
    assert!(s["stopped"].is_null());
    assert_eq!(s["scenario"], "short-ct");
    let t = &s["tracking"];
    for key in [
        "rms_position_error_m",
        "max_position_error_m",
        "rms_orientation_error_rad",
        "max_orientation_error_rad",
    ] {
        assert!(t[key].as_f64().unwrap() >= 0.0, "{key}");
    }
    assert!(t["per_axis"]["pitch_rad"]["rms_error"].as_f64().is_some());
    let csv = gunzip(&out.join("timeseries.csv.gz"));
    assert_eq!(
        csv.lines().count(),
        501,
        "header plus one row per 1 ms tick"
    );
    let svg = std::fs::read_to_string(out.join("tracking.svg")).unwrap();
    assert!(
        svg.contains("time [s]")
            && [
                "pitch [rad]",
                "pitch [mrad]",
                "pitch [µrad]",
                "pitch [nrad]"
            ]
            .iter()
            .any(|l| svg.contains(l)),
        "axes are labelled with their scaled units"
    );
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn a_stopped_run_keeps_its_data_and_fails() {
    let out = scratch("stopped");
    let o = hexapod(&[
        "simulate",
        &data("sinking-pd.toml"),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("left its range"), "{err}");
    let s = summary(&out);
    assert!(s["stopped"].as_str().unwrap().contains("left its range"));
    let rows = gunzip(&out.join("timeseries.csv.gz")).lines().count() - 1;
    assert!(rows > 100 && (rows as f64) < 5000.0, "{rows} rows");
    assert!((s["duration_s"].as_f64().unwrap() - rows as f64 * 1e-3).abs() < 1e-9);
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn a_bad_scenario_is_an_error_naming_it() {
    let o = hexapod(&["simulate", "no-such-scenario.toml"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr)
        .contains("cannot read scenario file 'no-such-scenario.toml'"));
}

#[test]
fn reproduce_runs_every_scenario_into_one_report() {
    let scenarios = scratch("reproduce-in");
    std::fs::create_dir_all(&scenarios).unwrap();
    // the model path is relative to each scenario file
    let model = format!(
        "{}/../../models/flight-sim-6-3.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let controllers = [
        (
            "a-ct",
            "kind = \"computed-torque\"\nnatural_frequency_hz = 15.0",
        ),
        (
            "b-pd",
            "kind = \"joint-pd\"\nstiffness_n_m = 2e5\ndamping_n_s_m = 3000.0",
        ),
    ];
    for (name, controller) in controllers {
        let text = format!(
            "model = {model:?}\nduration_s = 0.3\n[[trajectory.circle]]\nradius_m = 0.05\nperiod_s = 5.0\n[controller]\n{controller}\n"
        );
        std::fs::write(scenarios.join(format!("{name}.toml")), text).unwrap();
    }
    let out = scratch("reproduce-out");
    let o = hexapod(&[
        "reproduce",
        "--scenarios",
        scenarios.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(out.join("index.md")).unwrap();
    assert!(
        md.contains("| a-ct | computed torque |") && md.contains("| b-pd | joint PD + gravity |"),
        "{md}"
    );
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    // the column's unit scaled for its values, given once in the header,
    // and no number in e-notation in the table of every run
    assert!(
        ["[m]", "[mm]", "[µm]"]
            .iter()
            .any(|u| html.contains(&format!("RMS position error {u}"))),
        "{html}"
    );
    let every_run = md.split("## Every run").nth(1).unwrap_or("");
    let table: String = every_run
        .lines()
        .take_while(|l| l.starts_with('|') || l.is_empty())
        .collect();
    assert!(!table.contains("e-"), "{table}");
    // plots are linked from the runs' folders, which hold them
    assert!(html.contains("<img src=\"b-pd/tracking.svg\""), "{html}");
    assert!(out.join("b-pd/tracking.svg").exists());
    assert!(out.join("b-pd/timeseries.csv.gz").exists());
    assert!(out.join("b-pd/summary.json").exists());
    std::fs::remove_dir_all(&out).ok();
    std::fs::remove_dir_all(&scenarios).ok();
}

/// Every run the shipped claims file names is a run of a shipped scenario,
/// and a claims file that names another is refused before anything runs.
#[test]
fn the_papers_table_names_runs_that_exist() {
    let root = format!("{}/../..", env!("CARGO_MANIFEST_DIR"));
    let claims =
        hexapod_report::claims::load(Path::new(&format!("{root}/scenarios/papers/claims.toml")))
            .unwrap();
    let mut ids = Vec::new();
    for entry in std::fs::read_dir(format!("{root}/scenarios")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|x| x == "toml") {
            let s = hexapod_sim::Scenario::load(&path).unwrap();
            for e in &s.controllers {
                ids.push(format!("{}/{}", s.name, e.label));
            }
            if s.controllers.len() == 1 {
                ids.push(s.name.clone());
            }
        }
    }
    assert_eq!(
        hexapod_report::claims::unresolved(&claims, &ids),
        Vec::<String>::new()
    );

    let scenarios = scratch("claims-in");
    std::fs::create_dir_all(scenarios.join("papers")).unwrap();
    let model = format!("{root}/models/flight-sim-6-3.toml");
    std::fs::write(
        scenarios.join("a.toml"),
        format!("model = {model:?}\nduration_s = 0.1\n[[trajectory.sine]]\namplitude = [0.01, 0, 0, 0, 0, 0]\nperiod_s = 1.0\n[controller]\nkind = \"computed-torque\"\nnatural_frequency_hz = 15.0\n"),
    )
    .unwrap();
    std::fs::write(
        scenarios.join("papers/claims.toml"),
        "[[claim]]\npaper = \"P\"\nmachine = \"M\"\nclaim = \"c\"\nmeasure = \"m\"\ntheirs = { run = \"a/no such label\", value = \"chattering_per_s\" }\n",
    )
    .unwrap();
    let out = scratch("claims-out");
    let o = hexapod(&[
        "reproduce",
        "--scenarios",
        scenarios.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("names runs no scenario has") && err.contains("a/no such label"),
        "{err}"
    );
    assert!(!out.join("a").exists(), "nothing ran");
    std::fs::remove_dir_all(&scenarios).ok();
}
