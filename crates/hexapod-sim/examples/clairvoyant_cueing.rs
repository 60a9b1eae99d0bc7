//! What the platform could do at best: the clairvoyant reference
//! (`cueing::clairvoyant`, the MPC's programme for the whole run with the
//! vehicle's motion known) on the signals of every `scenarios/cueing-*.toml`,
//! beside the classical washout and the MPC, offline:
//! `cargo run --release -p hexapod-sim --example clairvoyant_cueing`
//! (`docs/motion-cueing.md`). `block_s=…` and `passes=…` set its blocks
//! and its passes.

use hexapod_cueing::clairvoyant::{evaluate_clairvoyant, ClairvoyantParams};
use hexapod_cueing::evaluate::{evaluate, evaluate_mpc};
use hexapod_cueing::mpc::MpcParams;
use hexapod_cueing::washout::WashoutParams;
use hexapod_sim::scenario::{cueing_scenarios, shipped_cases};

fn main() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
    let scenarios =
        cueing_scenarios(std::path::Path::new(dir)).expect("the shipped cueing scenarios load");
    let cases = shipped_cases(&scenarios);
    let model = &scenarios[0].model;
    let mut params = ClairvoyantParams::default();
    for arg in std::env::args().skip(1) {
        if let Some((k, v)) = arg.split_once('=') {
            let v: f64 = v.parse().expect("a number");
            match k {
                "block_s" => params.block_s = v,
                "passes" => params.passes = v as usize,
                "acceleration_weight" => params.acceleration_weight = v,
                "rate_weight" => params.rate_weight = v,
                "yaw_rate_weight" => params.yaw_rate_weight = v,
                "leg_margin_m" => params.leg_margin_m = v,
                "proximal_weight" => params.proximal_weight = v,
                "false_cue_weight" => params.false_cue_weight = v,
                "leg_speed_max_m_s" => params.leg_speed_max_m_s = v,
                "anticipate" => params.anticipate = v != 0.0,
                other => panic!("unknown setting {other}"),
            }
        }
    }
    let washout = evaluate(model, &WashoutParams::default(), 100.0, &cases);
    let mpc = evaluate_mpc(
        model,
        &MpcParams::default(),
        &WashoutParams::default(),
        100.0,
        &cases,
    );
    let clock = std::time::Instant::now();
    let (best, changes) = match evaluate_clairvoyant(model, &params, 100.0, &cases) {
        Ok(r) => r,
        Err((case, e)) => {
            eprintln!("{case}: {e}");
            std::process::exit(1);
        }
    };
    println!(
        "{:<26} {:>22} {:>22} {:>13} {:>13} {:>13} {:>8}",
        "signal",
        "RMS clairvoyant (×w)",
        "RMS MPC (×w)",
        "corr (MPC)",
        "false [s]",
        "delay [s]",
        "Δpass"
    );
    let (mut sum_c, mut sum_m) = (0.0, 0.0);
    for (i, case) in cases.iter().enumerate() {
        let w = washout.cases[i].perceived_force_rms_error_m_s2;
        let (c, m) = (&best.cases[i], &mpc.cases[i]);
        let (rc, rm) = (
            c.perceived_force_rms_error_m_s2 / w,
            m.perceived_force_rms_error_m_s2 / w,
        );
        sum_c += rc;
        sum_m += rm;
        println!(
            "{:<26} {:>12.3} ({rc:.3}) {:>12.3} ({rm:.3}) {:>6.3} ({:.3}) {:>6.2} ({:.2}) {:>6.2} ({:.2}) {:>8.1e}",
            case.name,
            c.perceived_force_rms_error_m_s2,
            m.perceived_force_rms_error_m_s2,
            c.correlation,
            m.correlation,
            c.false_cue_time_s,
            m.false_cue_time_s,
            c.delay_s,
            m.delay_s,
            changes[i]
        );
    }
    let n = cases.len() as f64;
    println!(
        "mean ratio to the washout's: clairvoyant {:.3}, MPC {:.3}; rate RMS {:.4} / {:.4} / {:.4} rad/s (clairvoyant / MPC / washout); closest leg {:.1} mm; tilt rate max {:.2} °/s; planned in {:.1} s",
        sum_c / n,
        sum_m / n,
        best.mean_rate_rms_error_rad_s,
        mpc.mean_rate_rms_error_rad_s,
        washout.mean_rate_rms_error_rad_s,
        best.leg_margin_min_m * 1e3,
        best.tilt_rate_max_rad_s.to_degrees(),
        clock.elapsed().as_secs_f64()
    );
}
