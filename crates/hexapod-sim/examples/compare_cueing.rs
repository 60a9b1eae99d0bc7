//! The two cueing laws side by side on the signals of every
//! `scenarios/cueing-*.toml`, offline (the law and the vestibular model,
//! no plant): `cargo run --release -p hexapod-sim --example compare_cueing`
//! prints each signal's figures, the MPC's ratios to the washout's and
//! the MPC's step times (`docs/motion-cueing.md`). Add `--features osqp`
//! and the argument `osqp` to solve with OSQP instead of Clarabel (false
//! cues unpriced, which OSQP does not hold);
//! `knob=value` sets a knob of `MpcParams`; `overruns=s outage_steps=n`
//! gives up the solves of outages of `n` steps starting at random (a fixed
//! seed) with probability `s/n` per step — about a share `s` of the steps —
//! to measure the fall-back apart from the machine's speed.

use hexapod_cueing::cue::Cue;
use hexapod_cueing::evaluate::{evaluate, evaluate_law};
use hexapod_cueing::law::CueingLaw;
use hexapod_cueing::mpc::{MpcCueing, MpcParams};
use hexapod_cueing::qp::QpSolverKind;
use hexapod_cueing::tune::{Targets, SEARCH_ROOM};
use hexapod_cueing::washout::WashoutParams;
use hexapod_sim::scenario::shipped_cases;
use nalgebra::Vector3;

/// The MPC with outages of its solver injected.
struct Outages {
    mpc: MpcCueing,
    /// A linear congruential generator's state (reproducible runs).
    state: u64,
    share: f64,
    steps: usize,
    left: usize,
    /// The iterations of every solve the MPC made, all cases.
    iterations: std::rc::Rc<std::cell::RefCell<Vec<u32>>>,
    /// Every step's wall time and the time the thread ran in it [s]: a
    /// step whose wall time is far above its run time was descheduled.
    times: std::rc::Rc<std::cell::RefCell<Vec<(f64, f64)>>>,
}

impl CueingLaw for Outages {
    fn cue(&mut self, force: &Vector3<f64>, rate: &Vector3<f64>) -> Cue {
        self.state = self
            .state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let u = (self.state >> 11) as f64 / (1u64 << 53) as f64;
        if self.left == 0 && u < self.share / self.steps as f64 {
            self.left = self.steps;
        }
        if self.left > 0 {
            self.left -= 1;
            self.mpc.step_overrun(force, rate).cue
        } else {
            let (wall, run) = (std::time::Instant::now(), cpu_time::ThreadTime::now());
            let step = self.mpc.step(force, rate);
            let times = (wall.elapsed().as_secs_f64(), run.elapsed().as_secs_f64());
            self.times.borrow_mut().push(times);
            self.iterations.borrow_mut().push(step.iterations);
            step.cue
        }
    }
    fn fallbacks(&self) -> usize {
        self.mpc.fallbacks()
    }
    fn washout_steps(&self) -> usize {
        self.mpc.washout_steps()
    }
}

fn main() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
    let scenarios = hexapod_sim::scenario::cueing_scenarios(std::path::Path::new(dir))
        .expect("the shipped cueing scenarios load");
    let cases = shipped_cases(&scenarios);
    let model = &scenarios[0].model;
    let mut params = MpcParams::default();
    let (mut share, mut outage_steps) = (0.0, 1);
    for arg in std::env::args().skip(1) {
        if arg == "osqp" {
            // OSQP does not hold the false-cue price (`MpcError`)
            params.solver = QpSolverKind::Osqp;
            params.false_cue_weight = 0.0;
        } else if let Some((k, v)) = arg.split_once('=') {
            let v: f64 = v.parse().expect("a number");
            match k {
                "force_weight" => params.force_weight = v,
                "rate_weight" => params.rate_weight = v,
                "yaw_rate_weight" => params.yaw_rate_weight = v,
                "position_weight" => params.position_weight = v,
                "angle_weight" => params.angle_weight = v,
                "velocity_weight" => params.velocity_weight = v,
                "acceleration_weight" => params.acceleration_weight = v,
                "horizon_decay_s" => params.horizon_decay_s = v,
                "prediction_decay_s" => params.prediction.decay_s = v,
                "trend_horizon_s" => params.prediction.trend_horizon_s = v,
                "trend_filter_s" => params.prediction.trend_filter_s = v,
                "jump_jerk_m_s3" => params.prediction.jump_jerk_m_s3 = v,
                "steady_jerk_m_s3" => params.prediction.steady_jerk_m_s3 = v,
                "steady_hold_s" => params.prediction.steady_hold_s = v,
                "oscillation_memory_s" => params.prediction.oscillation_memory_s = v,
                "oscillation_fit" => params.prediction.oscillation_fit = v,
                "horizon_s" => params.horizon_s = v,
                "blocks" => params.blocks = v as usize,
                "force_scale" => params.force_scale = v,
                "jerk_weight" => params.jerk_weight = v,
                "false_cue_weight" => params.false_cue_weight = v,
                "slack_weight" => params.slack_weight = v,
                "max_iterations" => params.max_iterations = v as u32,
                "time_budget_s" => params.time_budget_s = v,
                "stale_plan_s" => params.stale_plan_s = v,
                "leg_margin_m" => params.leg_margin_m = v,
                "overruns" => share = v,
                "outage_steps" => outage_steps = (v as usize).max(1),
                other => panic!("unknown knob {other}"),
            }
        }
    }
    let washout = evaluate(model, &WashoutParams::default(), 100.0, &cases);
    let iterations = std::rc::Rc::new(std::cell::RefCell::new(Vec::new()));
    let times = std::rc::Rc::new(std::cell::RefCell::new(Vec::new()));
    let mpc = evaluate_law(model, 100.0, &cases, || {
        let mpc = MpcCueing::new(model, params, WashoutParams::default(), 0.01).expect("an MPC");
        Box::new(Outages {
            mpc,
            state: 7,
            share,
            steps: outage_steps,
            left: 0,
            iterations: iterations.clone(),
            times: times.clone(),
        }) as Box<dyn CueingLaw>
    });
    let mut ratios = Vec::new();
    let mut peaks = Vec::new();
    for ((case, w), m) in cases.iter().zip(&washout.cases).zip(&mpc.cases) {
        let r = m.perceived_force_rms_error_m_s2 / w.perceived_force_rms_error_m_s2;
        let pr = m.perceived_force_peak_error_m_s2 / w.perceived_force_peak_error_m_s2;
        ratios.push(r);
        peaks.push(pr);
        println!(
            "{:<26} RMS {:.3}/{:.3} ({r:.3}) peak {:.3}/{:.3} ({pr:.3}) rate RMS {:.3}/{:.3} rad/s corr {:.4}/{:.3} false {:.2}/{:.2} s delay {:.2}/{:.2}",
            case.name,
            m.perceived_force_rms_error_m_s2,
            w.perceived_force_rms_error_m_s2,
            m.perceived_force_peak_error_m_s2,
            w.perceived_force_peak_error_m_s2,
            m.perceived_rate_rms_error_rad_s,
            w.perceived_rate_rms_error_rad_s,
            m.correlation,
            w.correlation,
            m.false_cue_time_s,
            w.false_cue_time_s,
            m.delay_s,
            w.delay_s,
        );
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let false_cues = |e: &hexapod_cueing::evaluate::Evaluation| {
        e.cases.iter().map(|j| j.false_cue_time_s).sum::<f64>()
    };
    println!(
        "false cues {:.2} / {:.2} s ({:.3})",
        false_cues(&mpc),
        false_cues(&washout),
        false_cues(&mpc) / false_cues(&washout)
    );
    let mut t = mpc.step_times_s.clone();
    t.sort_by(f64::total_cmp);
    let p99 = t[(0.99 * (t.len() - 1) as f64).round() as usize];
    println!(
        "mean RMS ratio {:.3}, mean peak ratio {:.3}, mean rate RMS {:.4} / {:.4} rad/s; closest leg {:.1} / {:.1} mm; tilt rate max {:.2} / {:.2} °/s; fallbacks {} ({} to the washout); step median {:.3} ms p99 {:.3} ms max {:.3} ms ({:?})",
        mean(&ratios),
        mean(&peaks),
        mpc.mean_rate_rms_error_rad_s,
        washout.mean_rate_rms_error_rad_s,
        mpc.leg_margin_min_m * 1e3,
        washout.leg_margin_min_m * 1e3,
        mpc.tilt_rate_max_rad_s.to_degrees(),
        washout.tilt_rate_max_rad_s.to_degrees(),
        mpc.fallbacks,
        mpc.washout_steps,
        t[t.len() / 2] * 1e3,
        p99 * 1e3,
        t[t.len() - 1] * 1e3,
        params.solver,
    );
    // how far outside the targets the search keeps (its room included)
    let targets = Targets::reachable();
    println!(
        "outside the targets by {:.2e}, outside them with the search's room ({SEARCH_ROOM}) by {:.2e}",
        targets.shortfall(&mpc, &washout, &cases),
        targets
            .with_room(SEARCH_ROOM)
            .shortfall(&mpc, &washout, &cases),
    );
    let mut it = iterations.borrow().clone();
    it.sort_unstable();
    if !it.is_empty() {
        println!(
            "iterations per solve: median {}, p99 {}, max {}",
            it[it.len() / 2],
            it[(0.99 * (it.len() - 1) as f64).round() as usize],
            it[it.len() - 1]
        );
    }
    let times = times.borrow();
    let most = |f: fn(&(f64, f64)) -> f64| times.iter().map(f).fold(0.0, f64::max);
    let over = |f: fn(&(f64, f64)) -> f64| times.iter().filter(|t| f(t) > 5e-3).count();
    println!(
        "the thread's own time in a step: max {:.3} ms (wall {:.3} ms); steps over 5 ms: {} by the wall, {} by the thread's time",
        most(|t| t.1) * 1e3,
        most(|t| t.0) * 1e3,
        over(|t| t.0),
        over(|t| t.1)
    );
}
