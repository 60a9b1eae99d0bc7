//! Scenario files damaged at random: the reader never panics, and a damaged
//! scenario it accepts runs its first ticks without panicking. Inputs that
//! once failed are kept in `tests/data/fuzz/` and read again.

#[path = "../../hexapod-core/tests/support/mutate.rs"]
mod mutate;

use hexapod_sim::{run, MemorySink, Scenario};
use proptest::prelude::*;

const SCENARIOS: [&str; 11] = [
    "flight-sim-computed-torque-sine",
    "wu-gu-identification",
    "iqbal-bhatti-model-error",
    "kim-hexaslide-circle",
    "honegger-hexaglide-learning",
    "sliding-laws-drive-lag",
    "faults-encoder-dropout",
    "faults-drive-failure",
    // the cueing path: every law, on a step, a take-off and a trapezoid
    "cueing-lateral-step",
    "cueing-takeoff",
    "cueing-trapezoid",
];

fn path(name: &str) -> String {
    format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

/// Read the text as a scenario beside the shipped ones; run 50 ticks of
/// each of its runs on it.
fn exercise(text: &str) {
    // the sweep reader too, where the text has a [sweep] (it reads the
    // scenario again, so not for the others)
    if text.contains("[sweep") {
        let _ = hexapod_sim::sweep::Sweep::from_toml_str(text, path("fuzzed"));
    }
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
    fn damaged_scenario_files_never_panic(k in 0..SCENARIOS.len() + 1, edits in mutate::edits()) {
        // the shipped scenarios and the sweep
        let file = match SCENARIOS.get(k) {
            Some(name) => path(name),
            None => format!("{}/../../sweeps/stewart-payload-robustness.toml", env!("CARGO_MANIFEST_DIR")),
        };
        let text = std::fs::read_to_string(file).unwrap();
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

/// A magnitude from 1e-300 to 1e300, log-uniform, of either sign: finite
/// numbers each accepted alone whose products and quotients overflow.
fn wild() -> impl Strategy<Value = f64> {
    (-300.0..300.0f64, any::<bool>()).prop_map(|(e, neg)| {
        let x = 10f64.powf(e);
        if neg {
            -x
        } else {
            x
        }
    })
}

/// A reference of sines, a circle and a step whose numbers are each finite
/// and drawn over the whole range of f64.
fn wild_trajectory() -> impl Strategy<Value = String> {
    (
        proptest::array::uniform6(wild()),
        wild(),
        wild(),
        wild(),
        proptest::array::uniform6(wild()),
        wild(),
    )
        .prop_map(|(amp, period, radius, circle_period, offset, duration)| {
            let list = |v: [f64; 6]| {
                v.iter()
                    .map(|x| format!("{x:e}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            format!(
                "model = \"../models/flight-sim-6-3.toml\"\nduration_s = 0.05\n\
                 [[trajectory.sine]]\namplitude = [{}]\nperiod_s = {:e}\n\
                 [[trajectory.circle]]\nradius_m = {:e}\nperiod_s = {:e}\n\
                 [[trajectory.step]]\noffset = [{}]\nstart_s = 0.01\nduration_s = {:e}\n\
                 [controller]\nkind = \"computed-torque\"\nnatural_frequency_hz = 15.0\n",
                list(amp),
                period.abs(),
                radius.abs(),
                circle_period.abs(),
                list(offset),
                duration.abs()
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: (mutate::cases() / 20).max(300), ..ProptestConfig::default() })]

    /// A reference the reader accepts is finite, with its rate and
    /// acceleration, at every control tick, and its run starts without a
    /// panic; the reader refuses the rest by a key of `[trajectory]`.
    #[test]
    fn references_that_overflow_are_refused_by_the_reader(text in wild_trajectory()) {
        let read = std::panic::catch_unwind(|| Scenario::from_toml_str(&text, path("fuzzed")));
        prop_assert!(read.is_ok(), "the reader panicked on:\n{text}");
        match read.unwrap() {
            Err(e) => {
                let message = e.to_string();
                prop_assert!(message.contains("key `trajectory"), "{message}");
            }
            Ok(s) => {
                for k in 0..=s.ticks() {
                    let (x, v, a) = s.trajectory.evaluate(k as f64 * s.period_s());
                    prop_assert!(
                        x.iter().chain(v.iter()).chain(a.iter()).all(|c| c.is_finite()),
                        "accepted a reference not finite at tick {k}:\n{text}"
                    );
                }
                prop_assert!(std::panic::catch_unwind(|| exercise(&text)).is_ok(), "{text}");
            }
        }
    }
}
