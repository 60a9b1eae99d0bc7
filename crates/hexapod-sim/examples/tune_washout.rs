//! The classical washout's one tuning: `cargo run --release -p hexapod-sim
//! --example tune_washout` searches it over the signals of every
//! `scenarios/cueing-*.toml` (`cueing::tune`), every leg kept 10 mm inside
//! its stroke, the tilt rate at most 3 °/s (the law's limit), from the
//! textbook tuning (`washout::TEXTBOOK`); prints each accepted move and the result, which
//! `WashoutParams::default` holds (`docs/motion-cueing.md`).

fn main() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
    let scenarios = hexapod_sim::scenario::cueing_scenarios(std::path::Path::new(dir))
        .expect("the shipped cueing scenarios load");
    let cases = hexapod_sim::scenario::shipped_cases(&scenarios);
    let model = &scenarios[0].model;
    let start = hexapod_cueing::washout::TEXTBOOK;
    let (best, eval, log) = hexapod_cueing::tune::search(model, start, 100.0, &cases, 0.010);
    for line in log {
        println!("{line}");
    }
    println!("{best:#?}");
    for (case, j) in cases.iter().zip(&eval.cases) {
        println!(
            "{:<26} RMS {:.3} peak {:.3} rate RMS {:.4} correlation {:.3} false cue {:.2} s",
            case.name,
            j.perceived_force_rms_error_m_s2,
            j.perceived_force_peak_error_m_s2,
            j.perceived_rate_rms_error_rad_s,
            j.correlation,
            j.false_cue_time_s
        );
    }
    println!(
        "objective {:.3}: mean {:.4} m/s², {:.4} rad/s, closest leg {:.1} mm",
        eval.objective,
        eval.mean_force_rms_error_m_s2,
        eval.mean_rate_rms_error_rad_s,
        eval.leg_margin_min_m * 1e3
    );
}
