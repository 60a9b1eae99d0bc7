//! The report as a browser shows it: `hexapod reproduce` on a Stewart
//! platform and a HexaSlide, opened in headless Chromium with `#selftest`,
//! which opens every run, loads every replay and plot, draws each replay at
//! three moments and writes what happened into the page. The test fails on
//! any console error, a replay that draws nothing or does not change, and a
//! plot that does not load — and, to show that it can, on a report with a
//! plot and a replay removed.
//!
//! Chromium is looked for as `$HEXAPOD_CHROMIUM`, `chromium`,
//! `chromium-browser`, `google-chrome`. Without it the test says so and
//! passes, unless `HEXAPOD_BROWSER_TEST=required` (as `.ci/run` sets, after
//! installing Chromium).

use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hexapod-browser-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn chromium() -> Option<String> {
    let candidates = std::env::var("HEXAPOD_CHROMIUM")
        .into_iter()
        .chain(["chromium", "chromium-browser", "google-chrome"].map(String::from));
    candidates.into_iter().find(|c| {
        Command::new(c)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    })
}

/// The page's self-test result.
fn selftest(browser: &str, page: &Path) -> serde_json::Value {
    let url = format!("file://{}#selftest", page.display());
    let out = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--virtual-time-budget=20000",
            "--dump-dom",
            &url,
        ])
        .output()
        .expect("the browser runs");
    let dom = String::from_utf8_lossy(&out.stdout);
    let start = dom
        .find("<pre id=\"selftest\">")
        .unwrap_or_else(|| panic!("no self-test block in the page: {dom}"))
        + "<pre id=\"selftest\">".len();
    let end = start + dom[start..].find("</pre>").unwrap();
    let text = dom[start..end]
        .replace("&quot;", "\"")
        .replace("&amp;", "&");
    serde_json::from_str(&text)
        .unwrap_or_else(|e| panic!("the self-test did not finish ({e}): '{text}'"))
}

#[test]
fn the_report_loads_and_replays_in_a_real_browser() {
    let Some(browser) = chromium() else {
        let required = std::env::var("HEXAPOD_BROWSER_TEST").is_ok_and(|v| v == "required");
        assert!(
            !required,
            "HEXAPOD_BROWSER_TEST=required but no Chromium found"
        );
        eprintln!("no Chromium found: the browser test of the report is skipped");
        return;
    };
    let scenarios = scratch("in");
    std::fs::create_dir_all(&scenarios).unwrap();
    let models = format!("{}/../../models", env!("CARGO_MANIFEST_DIR"));
    let files = [
        (
            "ups",
            format!(
                "model = \"{models}/flight-sim-6-3.toml\"\nduration_s = 1.0\n\
                 [[trajectory.sine]]\namplitude = [0.05, 0.0, 0.03, 0.0, 0.05, 0.0]\nperiod_s = 0.8\n\
                 [controller]\nkind = \"computed-torque\"\nnatural_frequency_hz = 15.0\n"
            ),
        ),
        (
            "pus",
            format!(
                "model = \"{models}/hexaslide.toml\"\nduration_s = 1.0\n[rates]\nsubsteps = 10\n\
                 [trajectory]\nbase_position_m = [0.15, 0.0, 0.53]\n\
                 [[trajectory.circle]]\nradius_m = 0.15\nperiod_s = 2.0\n\
                 [controller]\nkind = \"computed-torque\"\nnatural_frequency_hz = 15.0\n"
            ),
        ),
    ];
    for (name, text) in &files {
        std::fs::write(scenarios.join(format!("{name}.toml")), text).unwrap();
    }
    let out = scratch("out");
    let o = Command::new(env!("CARGO_BIN_EXE_hexapod"))
        .args(["reproduce", "--scenarios"])
        .arg(&scenarios)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let page = out.join("index.html");
    let r = selftest(&browser, &page);
    assert_eq!(r["errors"], serde_json::json!([]), "{r}");
    assert_eq!(r["replays"], 2, "{r}");
    assert_eq!(r["drawn"], 2, "{r}");
    assert!(r["images"].as_u64().unwrap() >= 10, "{r}");
    assert_eq!(r["images"], r["loaded"], "{r}");

    // the same check fails where it should: a plot and a replay gone
    std::fs::remove_file(out.join("pus/forces.svg")).unwrap();
    std::fs::remove_file(out.join("ups/replay.js")).unwrap();
    let broken = selftest(&browser, &page);
    let errors = broken["errors"].to_string();
    assert!(errors.contains("pus/forces.svg"), "{broken}");
    assert!(errors.contains("ups/replay.js"), "{broken}");
    assert_eq!(broken["drawn"], 1, "{broken}");
    assert_eq!(
        broken["loaded"].as_u64().unwrap() + 1,
        broken["images"].as_u64().unwrap(),
        "{broken}"
    );
    std::fs::remove_dir_all(&out).ok();
    std::fs::remove_dir_all(&scenarios).ok();
}
