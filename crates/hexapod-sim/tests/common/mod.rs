//! Helpers shared by the simulator tests.
#![allow(dead_code)] // each test binary uses its own subset

use hexapod_sim::{run, MemorySink, Outcome, Scenario};

/// Path of a file in the workspace's `scenarios/` folder.
pub fn scenario_path(name: &str) -> String {
    format!("{}/../../scenarios/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// A shipped scenario by name.
pub fn shipped(name: &str) -> Scenario {
    Scenario::load(scenario_path(&format!("{name}.toml"))).unwrap()
}

/// A shipped scenario with `old` replaced by `new` in its text (to change a
/// gain, say); `old` must be there.
pub fn variant(name: &str, old: &str, new: &str) -> Scenario {
    let path = scenario_path(&format!("{name}.toml"));
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains(old), "`{old}` not in {name}");
    Scenario::from_toml_str(&text.replace(old, new), &path).unwrap()
}

/// A scenario from TOML text, as if it were a file in `scenarios/`.
pub fn inline(text: &str) -> Scenario {
    Scenario::from_toml_str(text, scenario_path("inline-test.toml")).unwrap()
}

/// Run a scenario with its own controller into memory.
pub fn simulate(s: &Scenario) -> (Outcome, MemorySink) {
    let mut c = s.controller().build(&s.model);
    let mut sink = MemorySink::with_capacity(s.ticks());
    let out = run(s, s.controller(), c.as_mut(), &mut sink, &mut |_, _| {});
    (out, sink)
}

pub use hexapod_sim::Run;

/// Every controller of `s`, by label.
pub fn run_all(s: &Scenario) -> Vec<(String, Run)> {
    s.controllers
        .iter()
        .map(|e| (e.label.clone(), run_entry_of(s, e)))
        .collect()
}

/// The full run of entry `e` of `s`, through the library's pipeline.
fn run_entry_of(s: &Scenario, e: &hexapod_sim::ControllerEntry) -> Run {
    hexapod_sim::run_entry(
        s,
        e,
        hexapod_sim::Detail::Full,
        &mut |_, _| {},
        &std::sync::atomic::AtomicBool::new(false),
    )
}

pub fn find<'a>(runs: &'a [(String, Run)], label: &str) -> &'a Run {
    &runs
        .iter()
        .find(|(l, _)| l == label)
        .unwrap_or_else(|| panic!("no run labelled {label}"))
        .1
}

/// One of a controller's own figures (`Controller::figures`), as a number.
pub fn controller_figure(run: &Run, key: &str, field: &str) -> f64 {
    run.summary.controller_figures[key][field]
        .as_f64()
        .unwrap_or_else(|| panic!("{key}.{field} missing"))
}

/// A cueing run's figures.
pub fn cueing(run: &Run) -> &hexapod_sim::summary::CueingFigures {
    run.summary
        .cueing
        .as_ref()
        .unwrap_or_else(|| panic!("{} has no cueing figures", run.label))
}

/// The run of the controller labelled `label` in `s` alone.
pub fn run_labelled(s: &Scenario, label: &str) -> Run {
    let e = s
        .controllers
        .iter()
        .find(|e| e.label == label)
        .unwrap_or_else(|| panic!("no controller labelled {label}"));
    run_entry_of(s, e)
}

/// Write into `qp` (2 unknowns, 2 rows, 1 equality) the programme whose
/// answer is known: min ½(x − 1)² + ½(y − 3)² with y = 2x and x ≤ 0.5,
/// solved by x = 0.5, y = 1. P's diagonal entry is written in two halves
/// (duplicates add up); the pattern is the same at every call.
pub fn write_known_programme(qp: &mut hexapod_cueing::qp::Qp) {
    qp.p.begin();
    qp.g.begin();
    qp.p.add(0, 0, 0.5);
    qp.p.add(0, 0, 0.5);
    qp.p.add(1, 1, 1.0);
    qp.q.copy_from_slice(&[-1.0, -3.0]);
    qp.g.add(0, 1, 1.0);
    qp.g.add(0, 0, -2.0);
    qp.h[0] = 0.0;
    qp.g.add(1, 0, 1.0);
    qp.h[1] = 0.5;
    qp.p.finish();
    qp.g.finish();
}
