//! The model-predictive cueing's one tuning: `cargo run --release -p
//! hexapod-sim --example tune_mpc` searches it over the signals of every
//! `scenarios/cueing-*.toml` (`cueing::tune::search_mpc`): the mean ratio
//! of its perceived-force RMS error to the classical washout's, every leg
//! kept 10 mm inside its stroke, the mean perceived-rate error no larger
//! than the washout's, the tilt rate at most 3 °/s (a constraint of the
//! law), from `MpcParams::default()`; prints each accepted move and the
//! result (`docs/motion-cueing.md`). `factors=1.4,1.15` runs only those
//! rounds (to resume a search from the present default).

use std::io::Write;

use hexapod_sim::cueing::mpc::MpcParams;
use hexapod_sim::cueing::tune::{
    cueing_scenarios, evaluate, search_mpc_with, shipped_cases, MpcSearch,
};
use hexapod_sim::cueing::washout::WashoutParams;

fn main() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
    let scenarios =
        cueing_scenarios(std::path::Path::new(dir)).expect("the shipped cueing scenarios load");
    let cases = shipped_cases(&scenarios);
    let model = &scenarios[0].model;
    let washout = WashoutParams::default();
    let reference = evaluate(model, &washout, 100.0, &cases);
    let set = MpcSearch {
        model,
        fallback: &washout,
        rate_hz: 100.0,
        cases: &cases,
        margin_m: 0.010,
        reference: &reference,
    };
    let mut factors = vec![2.0, 1.4, 1.15];
    for arg in std::env::args().skip(1) {
        if let Some(list) = arg.strip_prefix("factors=") {
            factors = list
                .split(',')
                .map(|f| f.parse().expect("factors=a,b,… of numbers above 1"))
                .collect();
        }
    }
    let (best, eval) = search_mpc_with(&set, MpcParams::default(), &factors, &mut |line| {
        println!("{line}");
        let _ = std::io::stdout().flush();
    });
    println!("{best:#?}");
    for ((case, j), w) in cases.iter().zip(&eval.cases).zip(&reference.cases) {
        println!(
            "{:<26} RMS {:.3} ({:.2} of the washout's) peak {:.3} rate RMS {:.4} ({:.4}) correlation {:.3} false cue {:.2} s",
            case.name,
            j.perceived_force_rms_error_m_s2,
            j.perceived_force_rms_error_m_s2 / w.perceived_force_rms_error_m_s2,
            j.perceived_force_peak_error_m_s2,
            j.perceived_rate_rms_error_rad_s,
            w.perceived_rate_rms_error_rad_s,
            j.correlation,
            j.false_cue_time_s
        );
    }
}
