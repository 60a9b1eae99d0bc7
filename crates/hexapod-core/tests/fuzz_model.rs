//! Model files damaged at random (lines lost or doubled, numbers replaced by
//! extremes, keys misspelt, the text cut short): the reader and what runs on
//! what it accepts never panic. Every input that once made them fail is kept
//! in `tests/data/fuzz/` and read again here.

#[path = "support/mutate.rs"]
mod mutate;

use hexapod_core::dynamics;
use hexapod_core::kinematics::inverse_position;
use hexapod_core::Model;
use proptest::prelude::*;

const MODELS: [&str; 5] = [
    "flight-sim-6-3",
    "hexaslide",
    "hexaglide",
    "hexaglide-rigid",
    "hexaglide-paper",
];

fn text(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../models/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// Read the text; on a model, run its home kinematics and statics.
fn exercise(text: &str) {
    let path = format!("{}/../../models/fuzzed.toml", env!("CARGO_MANIFEST_DIR"));
    if let Ok(model) = Model::from_toml_str(text, &path) {
        let mut data = model.make_data();
        let _ = inverse_position(&model, &mut data, model.home());
        let _ = dynamics::static_forces(&model, &mut data, model.home());
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: mutate::cases(), ..ProptestConfig::default() })]

    #[test]
    fn damaged_model_files_never_panic(k in 0..MODELS.len(), edits in mutate::edits()) {
        let damaged = mutate::apply(&text(MODELS[k]), &edits);
        let outcome = std::panic::catch_unwind(|| exercise(&damaged));
        prop_assert!(outcome.is_ok(), "panic on:\n{damaged}");
    }
}

/// The inputs that once made the reader panic, kept as regression tests.
#[test]
fn kept_crashes_stay_fixed() {
    let dir = format!("{}/tests/data/fuzz", env!("CARGO_MANIFEST_DIR"));
    for entry in std::fs::read_dir(&dir).into_iter().flatten().flatten() {
        let path = entry.path();
        if path.extension().is_some_and(|x| x == "toml") {
            let text = std::fs::read_to_string(&path).unwrap();
            assert!(
                std::panic::catch_unwind(|| exercise(&text)).is_ok(),
                "{}",
                path.display()
            );
        }
    }
}
