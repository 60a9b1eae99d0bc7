//! The search for a cueing law's one tuning: every signal of a set through
//! the law and the vestibular model offline (the platform's controller
//! follows the cue to far below the perception's thresholds), the
//! objective the mean perceived-force and perceived-rate RMS errors in
//! units of their thresholds, every cue pose checked by
//! inverse kinematics against the legs' strokes with a margin. A
//! coordinate search: each parameter in turn multiplied by a factor while
//! that lowers the objective and keeps every limit, the factors narrowing
//! when none does.

use super::judge::{delivered, judge, Judgement};
use super::signal::Signal;
use super::washout::{ClassicalWashout, Cue, WashoutParams};
use hexapod_core::kinematics::inverse_position;
use hexapod_core::{Model, Pose};
use nalgebra::Vector3;

/// A cueing law as the judging sees it: the vehicle's specific force and
/// angular velocity at the head in, the platform's cue out, a step at a time.
pub trait CueLaw {
    /// The cue for the next step.
    fn cue(&mut self, force_m_s2: &Vector3<f64>, rate_rad_s: &Vector3<f64>) -> Cue;
    /// Steps given to a fall-back law so far.
    fn fallbacks(&self) -> usize {
        0
    }
}

impl CueLaw for ClassicalWashout {
    fn cue(&mut self, force_m_s2: &Vector3<f64>, rate_rad_s: &Vector3<f64>) -> Cue {
        self.step(force_m_s2, rate_rad_s)
    }
}

impl CueLaw for super::mpc::MpcCueing {
    fn cue(&mut self, force_m_s2: &Vector3<f64>, rate_rad_s: &Vector3<f64>) -> Cue {
        self.step(force_m_s2, rate_rad_s).cue
    }
    fn fallbacks(&self) -> usize {
        super::mpc::MpcCueing::fallbacks(self)
    }
}

/// One signal of the set and how long to run it [s].
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Its name.
    pub name: String,
    /// The vehicle's motion.
    pub signal: Signal,
    /// How long [s].
    pub duration_s: f64,
}

/// A tuning judged on the whole set.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The objective: the mean over the cases of the perceived-force and
    /// perceived-rate RMS errors, each in units of its threshold of
    /// perception (0.063 m/s², 2.07 °/s), summed [-].
    pub objective: f64,
    /// The mean over the cases of the perceived-force RMS error [m/s²].
    pub mean_force_rms_error_m_s2: f64,
    /// The mean of the perceived-rate RMS error [rad/s].
    pub mean_rate_rms_error_rad_s: f64,
    /// Each case's judgement.
    pub cases: Vec<Judgement>,
    /// The closest any leg comes to an end of its stroke over every cue
    /// (negative: out of range or unreachable) [m].
    pub leg_margin_min_m: f64,
    /// The largest roll or pitch rate of the tilt the law asked for [rad/s].
    pub tilt_rate_max_rad_s: f64,
    /// How long each step of the law took, every case one after the other [s].
    pub step_times_s: Vec<f64>,
    /// Steps the law gave to its fall-back.
    pub fallbacks: usize,
}

/// The washout `params` at `rate_hz` on every case, with `model`'s legs.
pub fn evaluate(model: &Model, params: &WashoutParams, rate_hz: f64, cases: &[Case]) -> Evaluation {
    let h = 1.0 / rate_hz;
    evaluate_law(model, rate_hz, cases, || {
        Box::new(ClassicalWashout::new(*params, h)) as Box<dyn CueLaw>
    })
}

/// A law made fresh by `make` for each case at `rate_hz`, on every case,
/// with `model`'s legs (the times of its steps in the judgement's
/// `step_times_s`).
pub fn evaluate_law(
    model: &Model,
    rate_hz: f64,
    cases: &[Case],
    mut make: impl FnMut() -> Box<dyn CueLaw>,
) -> Evaluation {
    let h = 1.0 / rate_hz;
    let mut data = model.make_data();
    let home = *model.home();
    let mut margin = f64::INFINITY;
    let mut judged = Vec::with_capacity(cases.len());
    let mut tilt_rate_max: f64 = 0.0;
    let mut step_times_s = Vec::new();
    let mut fallbacks = 0;
    for case in cases {
        let mut law = make();
        let steps = (case.duration_s * rate_hz).ceil() as usize;
        let (mut vehicle, mut platform) = (Vec::with_capacity(steps), Vec::with_capacity(steps));
        for k in 0..steps {
            let m = case.signal.at(k as f64 * h);
            let clock = std::time::Instant::now();
            let cue = law.cue(&m.force_m_s2, &m.rate_rad_s);
            step_times_s.push(clock.elapsed().as_secs_f64());
            tilt_rate_max = tilt_rate_max
                .max(cue.tilt_rate_rad_s[0].abs())
                .max(cue.tilt_rate_rad_s[1].abs());
            let pose = Pose::from_rpy(
                home.position_m + cue.position_m,
                home.rpy_rad() + cue.rpy_rad,
            );
            match inverse_position(model, &mut data, &pose) {
                Ok(_) => {
                    for (i, leg) in model.legs().iter().enumerate() {
                        margin = margin.min(leg.range.margin_m(data.q_m[i]));
                    }
                }
                Err(_) => margin = margin.min(-1.0),
            }
            vehicle.push(m);
            platform.push(delivered(&cue));
        }
        fallbacks += law.fallbacks();
        judged.push(judge(h, &vehicle, &platform));
    }
    let n = judged.len().max(1) as f64;
    let mean = judged
        .iter()
        .map(|j| j.perceived_force_rms_error_m_s2)
        .sum::<f64>()
        / n;
    let rate = judged
        .iter()
        .map(|j| j.perceived_rate_rms_error_rad_s)
        .sum::<f64>()
        / n;
    let (f_th, w_th) = (
        super::perception::FORCE_THRESHOLD_M_S2[0],
        super::perception::RATE_THRESHOLD_DEG_S[1].to_radians(),
    );
    Evaluation {
        objective: mean / f_th + rate / w_th,
        mean_force_rms_error_m_s2: mean,
        mean_rate_rms_error_rad_s: rate,
        cases: judged,
        leg_margin_min_m: margin,
        tilt_rate_max_rad_s: tilt_rate_max,
        step_times_s,
        fallbacks,
    }
}

/// The parameters the search moves, by name, with their bounds.
const KNOBS: [(&str, f64, f64); 6] = [
    ("force_scale", 0.05, 1.0),
    ("rate_scale", 0.05, 1.0),
    ("translation_omega_rad_s", 0.2, 20.0),
    ("translation_break_rad_s", 0.01, 5.0),
    ("tilt_omega_rad_s", 0.2, 20.0),
    ("rotation_omega_rad_s", 0.05, 20.0),
];

fn get(p: &WashoutParams, k: usize) -> f64 {
    match k {
        0 => p.force_scale,
        1 => p.rate_scale,
        2 => p.translation[0].omega_rad_s,
        3 => p.translation_break_rad_s[0],
        4 => p.tilt.omega_rad_s,
        _ => p.rotation[0].omega_rad_s,
    }
}

fn set(p: &mut WashoutParams, k: usize, v: f64) {
    match k {
        0 => p.force_scale = v,
        1 => p.rate_scale = v,
        2 => p.translation.iter_mut().for_each(|t| t.omega_rad_s = v),
        3 => p.translation_break_rad_s = [v; 3],
        4 => p.tilt.omega_rad_s = v,
        _ => p.rotation.iter_mut().for_each(|r| r.omega_rad_s = v),
    }
}

/// The search from `start`, keeping every leg `margin_m` inside its stroke:
/// the tuning found, its evaluation, and a line per accepted move.
pub fn search(
    model: &Model,
    start: WashoutParams,
    rate_hz: f64,
    cases: &[Case],
    margin_m: f64,
) -> (WashoutParams, Evaluation, Vec<String>) {
    let mut best = start;
    let mut eval = evaluate(model, &best, rate_hz, cases);
    let mut log = vec![format!(
        "start: objective {:.3}, mean perceived-force RMS error {:.4} m/s², rate {:.4} rad/s, closest leg {:.1} mm",
        eval.objective,
        eval.mean_force_rms_error_m_s2,
        eval.mean_rate_rms_error_rad_s,
        eval.leg_margin_min_m * 1e3
    )];
    let feasible = |e: &Evaluation| e.leg_margin_min_m >= margin_m;
    for factor in [2.0, 1.4, 1.15, 1.05] {
        loop {
            let mut moved = false;
            for (k, (name, lo, hi)) in KNOBS.iter().enumerate() {
                for f in [factor, 1.0 / factor] {
                    let v = (get(&best, k) * f).clamp(*lo, *hi);
                    if v == get(&best, k) {
                        continue;
                    }
                    let mut trial = best;
                    set(&mut trial, k, v);
                    let e = evaluate(model, &trial, rate_hz, cases);
                    let better =
                        e.mean_force_rms_error_m_s2 < eval.mean_force_rms_error_m_s2 - 1e-9;
                    if feasible(&e) && (better || !feasible(&eval)) {
                        log.push(format!(
                            "{name} → {v:.4}: objective {:.3}, {:.4} m/s², {:.4} rad/s, closest leg {:.1} mm",
                            e.objective,
                            e.mean_force_rms_error_m_s2,
                            e.mean_rate_rms_error_rad_s,
                            e.leg_margin_min_m * 1e3
                        ));
                        (best, eval) = (trial, e);
                        moved = true;
                        break;
                    }
                }
            }
            if !moved {
                break;
            }
        }
    }
    (best, eval, log)
}

/// Every `cueing-*.toml` of folder `dir`, read, in the order of their names.
pub fn cueing_scenarios(
    dir: &std::path::Path,
) -> Result<Vec<crate::Scenario>, crate::ScenarioError> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .map_err(|source| crate::ScenarioError::Io {
            path: dir.to_path_buf(),
            source,
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("cueing-") && n.ends_with(".toml"))
        })
        .collect();
    files.sort();
    files.iter().map(crate::Scenario::load).collect()
}

/// The eleven signals of the shipped cueing scenarios, as the scenarios
/// give them (for the search; the scenarios are the reference).
pub fn shipped_cases(scenarios: &[crate::Scenario]) -> Vec<Case> {
    scenarios
        .iter()
        .filter_map(|s| {
            s.cueing.as_ref().map(|c| Case {
                name: s.name.clone(),
                signal: c.signal.clone(),
                duration_s: s.duration_s,
            })
        })
        .collect()
}

/// The MPC's knobs the search moves, by name, with their bounds.
const MPC_KNOBS: [(&str, f64, f64); 8] = [
    ("force_scale", 0.3, 1.0),
    ("position_weight", 10.0, 1e5),
    ("angle_weight", 1e-2, 1e2),
    ("velocity_weight", 1e-1, 1e3),
    ("horizon_decay_s", 0.05, 5.0),
    ("prediction_decay_s", 0.1, 100.0),
    ("jerk_weight", 1e-3, 10.0),
    ("rate_weight", 1e-3, 1.0),
];

fn mpc_knob(p: &mut super::mpc::MpcParams, k: usize) -> &mut f64 {
    match k {
        0 => &mut p.force_scale,
        1 => &mut p.position_weight,
        2 => &mut p.angle_weight,
        3 => &mut p.velocity_weight,
        4 => &mut p.horizon_decay_s,
        5 => &mut p.prediction_decay_s,
        6 => &mut p.jerk_weight,
        _ => &mut p.rate_weight,
    }
}

/// The MPC `params` on every case, its solves given all the time they
/// need (a tuning must not depend on the machine's load).
pub fn evaluate_mpc(
    model: &Model,
    params: &super::mpc::MpcParams,
    fallback: &WashoutParams,
    rate_hz: f64,
    cases: &[Case],
) -> Evaluation {
    let p = super::mpc::MpcParams {
        time_budget_s: f64::INFINITY,
        ..*params
    };
    evaluate_law(model, rate_hz, cases, || {
        Box::new(
            super::mpc::MpcCueing::new(model, p, *fallback, 1.0 / rate_hz)
                .expect("a valid MPC tuning"),
        ) as Box<dyn CueLaw>
    })
}

/// The mean over the cases of `e`'s perceived-force RMS error as a ratio
/// to `reference`'s.
pub fn mean_ratio(e: &Evaluation, reference: &Evaluation) -> f64 {
    let n = e.cases.len().max(1) as f64;
    e.cases
        .iter()
        .zip(&reference.cases)
        .map(|(a, b)| a.perceived_force_rms_error_m_s2 / b.perceived_force_rms_error_m_s2)
        .sum::<f64>()
        / n
}

/// What the MPC's search runs on and against.
#[derive(Debug, Clone, Copy)]
pub struct MpcSearch<'a> {
    /// The platform.
    pub model: &'a Model,
    /// The MPC's fall-back.
    pub fallback: &'a WashoutParams,
    /// The law's rate [Hz].
    pub rate_hz: f64,
    /// The signals.
    pub cases: &'a [Case],
    /// How far inside its stroke every leg must stay [m].
    pub margin_m: f64,
    /// The washout's evaluation on the same cases.
    pub reference: &'a Evaluation,
}

/// The MPC's search from `start`, like the washout's ([`search`]) but on
/// the mean ratio of its perceived-force RMS error to the washout's (the
/// set's `reference`), every leg `margin_m` inside its stroke; the two moves of
/// a knob are judged on two threads. `progress` gets each accepted move.
pub fn search_mpc(
    set: &MpcSearch,
    start: super::mpc::MpcParams,
    progress: &mut dyn FnMut(&str),
) -> (super::mpc::MpcParams, Evaluation) {
    let MpcSearch {
        model,
        fallback,
        rate_hz,
        cases,
        margin_m,
        reference,
    } = *set;
    let mut best = start;
    let mut eval = evaluate_mpc(model, &best, fallback, rate_hz, cases);
    let mut ratio = mean_ratio(&eval, reference);
    progress(&format!(
        "start: mean ratio {ratio:.4}, closest leg {:.1} mm",
        eval.leg_margin_min_m * 1e3
    ));
    for factor in [2.0, 1.4, 1.15] {
        loop {
            let mut moved = false;
            for (k, (name, lo, hi)) in MPC_KNOBS.iter().enumerate() {
                let trials: Vec<super::mpc::MpcParams> = [factor, 1.0 / factor]
                    .iter()
                    .filter_map(|f| {
                        let mut t = best;
                        let v = mpc_knob(&mut t, k);
                        let next = if v.is_finite() { *v * f } else { 10.0 };
                        let next = next.clamp(*lo, *hi);
                        if next == *v {
                            return None;
                        }
                        *v = next;
                        Some(t)
                    })
                    .collect();
                let judged: Vec<Evaluation> = std::thread::scope(|s| {
                    let handles: Vec<_> = trials
                        .iter()
                        .map(|t| s.spawn(move || evaluate_mpc(model, t, fallback, rate_hz, cases)))
                        .collect();
                    handles
                        .into_iter()
                        .map(|h| h.join().expect("an evaluation"))
                        .collect()
                });
                let pick = trials
                    .iter()
                    .zip(judged)
                    .filter(|(_, e)| e.leg_margin_min_m >= margin_m)
                    .map(|(t, e)| (mean_ratio(&e, reference), *t, e))
                    .filter(|(r, _, _)| *r < ratio - 1e-4)
                    .min_by(|a, b| a.0.total_cmp(&b.0));
                if let Some((r, t, e)) = pick {
                    let mut probe = t;
                    progress(&format!(
                        "{name} → {:.4}: mean ratio {r:.4}, closest leg {:.1} mm",
                        *mpc_knob(&mut probe, k),
                        e.leg_margin_min_m * 1e3
                    ));
                    (best, eval, ratio) = (t, e, r);
                    moved = true;
                }
            }
            if !moved {
                break;
            }
        }
    }
    (best, eval)
}
