//! The optimal washout's one tuning: `cargo run --release -p hexapod-sim
//! --example tune_optimal` searches its weights over the signals of every
//! `scenarios/cueing-*.toml` (`cueing::tune::search_optimal`): the mean
//! ratio of its perceived-force RMS error to the classical washout's,
//! every leg kept 10 mm inside its stroke, the tilt rate at most 3 °/s (a
//! limit of the law), from `optimal::START`; prints each accepted move and
//! the result, which `OptimalParams::default` holds
//! (`docs/motion-cueing.md`).

use std::io::Write;

use hexapod_cueing::evaluate::evaluate;
use hexapod_cueing::optimal::START;
use hexapod_cueing::tune::search_optimal;
use hexapod_cueing::washout::WashoutParams;
use hexapod_sim::scenario::{cueing_scenarios, shipped_cases};

fn main() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
    let scenarios =
        cueing_scenarios(std::path::Path::new(dir)).expect("the shipped cueing scenarios load");
    let cases = shipped_cases(&scenarios);
    let model = &scenarios[0].model;
    let reference = evaluate(model, &WashoutParams::default(), 100.0, &cases);
    let (best, eval) = search_optimal(
        model,
        START,
        100.0,
        &cases,
        0.010,
        &reference,
        &mut |line| {
            println!("{line}");
            let _ = std::io::stdout().flush();
        },
    );
    println!("{best:#?}");
    for ((case, j), w) in cases.iter().zip(&eval.cases).zip(&reference.cases) {
        println!(
            "{:<26} RMS {:.3} ({:.2} of the washout's) peak {:.3} correlation {:.3} false cue {:.2} s",
            case.name,
            j.perceived_force_rms_error_m_s2,
            j.perceived_force_rms_error_m_s2 / w.perceived_force_rms_error_m_s2,
            j.perceived_force_peak_error_m_s2,
            j.correlation,
            j.false_cue_time_s
        );
    }
    println!(
        "closest leg {:.1} mm, tilt rate {:.2} °/s",
        eval.leg_margin_min_m * 1e3,
        eval.tilt_rate_max_rad_s.to_degrees()
    );
}
