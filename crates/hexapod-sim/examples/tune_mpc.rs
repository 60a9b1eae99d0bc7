//! The model-predictive cueing's one tuning: `cargo run --release -p
//! hexapod-sim --example tune_mpc` searches it over the signals of every
//! `scenarios/cueing-*.toml` (`cueing::tune::search_mpc`): the mean ratio
//! of its perceived-force RMS error to the classical washout's, every leg
//! kept 15.5 mm inside its stroke (the safety layer's margin and
//! `SEARCH_LEG_ROOM_M`), the mean perceived-rate error no larger
//! than the washout's, the tilt rate at most 3 °/s (a constraint of the
//! law), and the targets a law that cannot anticipate can reach
//! (`Targets::reachable`: the 1 m/s² steps and the 0.1 Hz sine at most 0.7,
//! the steps' correlation at least 0.9, …, each with `SEARCH_ROOM` to
//! spare), from `MpcParams::default()`;
//! prints each accepted move and the result (`docs/motion-cueing.md`).
//! `factors=1.4,1.15` runs only those rounds (to resume a search from the
//! present default); `knob=value` (any knob's name, `horizon_decay_s=4`)
//! starts it elsewhere (and `blocks=n` with another number of blocks);
//! `targets=none` keeps only the legs and the rate, `room=r` another room.

use std::io::Write;

use hexapod_cueing::evaluate::evaluate;
use hexapod_cueing::mpc::MpcParams;
use hexapod_cueing::tune::{
    search_mpc_with, MpcSearch, Targets, MPC_KNOBS, SEARCH_LEG_ROOM_M, SEARCH_ROOM,
};
use hexapod_cueing::washout::WashoutParams;
use hexapod_sim::scenario::{cueing_scenarios, shipped_cases};

fn main() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
    let scenarios =
        cueing_scenarios(std::path::Path::new(dir)).expect("the shipped cueing scenarios load");
    let cases = shipped_cases(&scenarios);
    let model = &scenarios[0].model;
    let washout = WashoutParams::default();
    let reference = evaluate(model, &washout, 100.0, &cases);
    let mut factors = vec![2.0, 1.4, 1.15];
    let mut start = MpcParams::default();
    let mut targets = Targets::reachable().with_room(SEARCH_ROOM);
    for arg in std::env::args().skip(1) {
        let Some((key, value)) = arg.split_once('=') else {
            panic!("{arg}: expected key=value");
        };
        match key {
            "factors" => {
                factors = value
                    .split(',')
                    .map(|f| f.parse().expect("factors=a,b,… of numbers above 1"))
                    .collect()
            }
            "blocks" => {
                start.blocks = value
                    .parse()
                    .unwrap_or_else(|_| panic!("blocks={value}: expected a whole number"))
            }
            "targets" if value == "none" => targets = Targets::none(),
            "targets" if value == "reachable" => {}
            "room" => {
                let room: f64 = value
                    .parse()
                    .unwrap_or_else(|_| panic!("room={value}: expected a number"));
                targets = Targets::reachable().with_room(room);
            }
            _ => {
                let knob = MPC_KNOBS
                    .iter()
                    .find(|k| k.name == key)
                    .unwrap_or_else(|| panic!("{key}: not a knob of MPC_KNOBS"));
                *(knob.value)(&mut start) = value
                    .parse()
                    .unwrap_or_else(|_| panic!("{key}={value}: expected a number"));
            }
        }
    }
    let set = MpcSearch {
        model,
        fallback: &washout,
        rate_hz: 100.0,
        cases: &cases,
        // the safety layer's margin and half a millimetre, so that it never
        // edits an MPC cue (the targets ask 10 mm of the actuators; the
        // layer keeps 5 more for the controller's tracking)
        margin_m: hexapod_cueing::safety::SAFETY_MARGIN_M + SEARCH_LEG_ROOM_M,
        reference: &reference,
        targets: &targets,
    };
    let (best, eval) = search_mpc_with(&set, start, &factors, &mut |line| {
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
