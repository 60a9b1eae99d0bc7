//! Scenario files damaged at random: the reader never panics, and a damaged
//! scenario it accepts runs its first ticks without panicking. Inputs that
//! once failed are kept in `tests/data/fuzz/` and read again.

#[path = "../../hexapod-core/tests/support/mutate.rs"]
mod mutate;

use hexapod_sim::{run, MemorySink, Scenario};
use proptest::prelude::*;

const SCENARIOS: [&str; 8] = [
    "flight-sim-computed-torque-sine",
    "wu-gu-identification",
    "iqbal-bhatti-model-error",
    "kim-hexaslide-circle",
    "honegger-hexaglide-learning",
    "sliding-laws-drive-lag",
    "faults-encoder-dropout",
    "faults-drive-failure",
];

fn path(name: &str) -> String {
    format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

/// Read the text as a scenario beside the shipped ones; run 50 ticks of
/// each of its controllers on it.
fn exercise(text: &str) {
    if let Ok(mut s) = Scenario::from_toml_str(text, path("fuzzed")) {
        s.duration_s = s.duration_s.min(50.0 / s.control_hz);
        for e in &s.controllers {
            let mut c = e.build(&s.model);
            let mut sink = MemorySink::with_capacity(s.ticks());
            let _ = run(&s, e, c.as_mut(), &mut sink, &mut |_, _| {});
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: mutate::cases(), ..ProptestConfig::default() })]

    #[test]
    fn damaged_scenario_files_never_panic(k in 0..SCENARIOS.len(), edits in mutate::edits()) {
        let text = std::fs::read_to_string(path(SCENARIOS[k])).unwrap();
        let damaged = mutate::apply(&text, &edits);
        let outcome = std::panic::catch_unwind(|| exercise(&damaged));
        prop_assert!(outcome.is_ok(), "panic on:\n{damaged}");
    }
}

/// The inputs that once made the reader or the first ticks panic.
#[test]
fn kept_crashes_stay_fixed() {
    let dir = format!("{}/tests/data/fuzz", env!("CARGO_MANIFEST_DIR"));
    for entry in std::fs::read_dir(&dir).into_iter().flatten().flatten() {
        let p = entry.path();
        if p.extension().is_some_and(|x| x == "toml") {
            let text = std::fs::read_to_string(&p).unwrap();
            assert!(
                std::panic::catch_unwind(|| exercise(&text)).is_ok(),
                "{}",
                p.display()
            );
        }
    }
}
