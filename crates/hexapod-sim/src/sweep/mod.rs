//! Monte Carlo sweeps: one scenario, many plants. A scenario's `[sweep]`
//! table says how many draws and from which distributions its plant's
//! parameters come (each a key path the scenario format already has); draw
//! `k` is the scenario file with those values set and its seed derived from
//! the scenario's seed and `k`, checked by the same reader as every file and
//! run through every controller. A draw's result depends on `k` alone, not
//! on which machine or thread ran it, so a sweep splits into shards freely.

pub mod distribution;

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use rand::rngs::ChaCha8Rng;
use rand::SeedableRng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

pub use distribution::Distribution;

use crate::pipeline::{run_entry, Detail};
use crate::scenario::{path, Scenario, ScenarioError};
use crate::{StopReason, Summary};

/// The figures a sweep keeps of every run, in the table's order.
pub const FIGURES: [&str; 6] = [
    "rms_position_error_m",
    "max_position_error_m",
    "rms_orientation_error_rad",
    "max_orientation_error_rad",
    "peak_force_n",
    "saturation_time_s",
];

/// The most draws a sweep may ask for.
pub const MAX_DRAWS: usize = 1_000_000;

/// A drawn parameter: where it goes and how it is drawn.
#[derive(Debug, Clone)]
pub struct Parameter {
    /// The key path in the scenario, e.g. `plant.payload[0].mass_kg`.
    pub path: String,
    /// How it is drawn.
    pub distribution: Distribution,
    steps: Vec<path::Step>,
}

/// What a controller should hold: `figure` at most `max` (the page counts
/// the draws that do).
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// One of [`FIGURES`].
    pub figure: String,
    /// The largest value that holds, in the figure's unit.
    pub max: f64,
}

/// A validated sweep.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The scenario as its file gives it (the nominal plant).
    pub nominal: Scenario,
    /// How many draws.
    pub draws: usize,
    /// The drawn parameters, in the order of the file's keys.
    pub parameters: Vec<Parameter>,
    /// What the page measures the controllers against.
    pub target: Option<Target>,
    /// A digest of the scenario file and its model file: the draws of two
    /// runs of a sweep belong together only when it is the same.
    pub fingerprint: String,
    base: toml::Table,
}

/// One run of a draw: the drawn values, the figures, how it ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The draw.
    pub draw: usize,
    /// The draw's seed (its sensor noise).
    pub seed: u64,
    /// The controller's label.
    pub controller: String,
    /// The drawn values, in the order of [`Sweep::parameters`].
    pub values: Vec<f64>,
    /// [`FIGURES`], `None` where the run stopped early.
    pub figures: Vec<Option<f64>>,
    /// The kind of stop ([`StopReason::kind`], or "invalid draw"), if any.
    pub stop_kind: Option<String>,
    /// Why it stopped, in full.
    pub stopped: Option<String>,
    /// When [s].
    pub stopped_at_s: Option<f64>,
}

/// Every run of one draw.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Draw {
    /// [`Sweep::fingerprint`] of the sweep it belongs to.
    pub fingerprint: String,
    /// Which draw.
    pub draw: usize,
    /// A row per controller, in the scenario's order.
    pub rows: Vec<Row>,
    /// Wall time of the draw's runs [s] (kept out of the table: it differs
    /// from machine to machine).
    pub wall_time_s: f64,
}

/// `[sweep]` as the file gives it.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    draws: i64,
    parameters: toml::Table,
    target: Option<TargetFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TargetFile {
    figure: String,
    max: f64,
}

/// FNV-1a, 64 bits: a digest that stays the same across builds and machines.
fn fnv1a(bytes: &[u8], mut h: u64) -> u64 {
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// SplitMix64 of `x`: seeds for draw `k` that differ in every bit.
fn mix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}

impl Sweep {
    /// Read a scenario file with a `[sweep]` table.
    pub fn load(path: impl AsRef<Path>) -> Result<Sweep, ScenarioError> {
        let path = path.as_ref();
        Self::from_toml_str(&crate::scenario::read_text(path)?, path)
    }

    /// A sweep from scenario TOML text; `path` names it and anchors the model.
    pub fn from_toml_str(text: &str, path: impl AsRef<Path>) -> Result<Sweep, ScenarioError> {
        let path = path.as_ref();
        let nominal = Scenario::from_toml_str(text, path)?;
        let invalid = |key: &str, value: String, expected: &str| ScenarioError::Invalid {
            path: path.to_path_buf(),
            key: key.to_string(),
            line: None,
            value,
            expected: expected.to_string(),
        };
        let mut base: toml::Table = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            path: path.to_path_buf(),
            key: String::new(),
            message: e.to_string(),
        })?;
        let Some(raw) = base.remove("sweep") else {
            return Err(invalid(
                "sweep",
                "missing".into(),
                "a [sweep] table with `draws` and `[sweep.parameters]`",
            ));
        };
        // the innermost key in the error (`sweep.draws`, not `sweep`)
        let file: SweepFile = serde_path_to_error::deserialize(raw).map_err(|e| {
            let inner = e.path().to_string();
            ScenarioError::Parse {
                path: path.to_path_buf(),
                key: if inner == "." {
                    "sweep".into()
                } else {
                    format!("sweep.{inner}")
                },
                message: e.inner().message().to_string(),
            }
        })?;
        if !(1..=MAX_DRAWS as i64).contains(&file.draws) {
            return Err(invalid(
                "sweep.draws",
                file.draws.to_string(),
                &format!("a whole number from 1 to {MAX_DRAWS}"),
            ));
        }
        let target = match file.target {
            None => None,
            Some(t) if !FIGURES.contains(&t.figure.as_str()) => {
                return Err(invalid(
                    "sweep.target.figure",
                    format!("\"{}\"", t.figure),
                    &format!("one of {}", FIGURES.join(", ")),
                ))
            }
            Some(t) if !(t.max.is_finite() && t.max > 0.0) => {
                return Err(invalid(
                    "sweep.target.max",
                    t.max.to_string(),
                    "a number > 0",
                ))
            }
            Some(t) => Some(Target {
                figure: t.figure,
                max: t.max,
            }),
        };
        if file.parameters.is_empty() {
            return Err(invalid(
                "sweep.parameters",
                "empty".into(),
                "at least one `\"plant.…\" = { uniform = [lo, hi] }`",
            ));
        }
        let mut parameters = Vec::new();
        for (key, value) in &file.parameters {
            let at = format!("sweep.parameters.\"{key}\"");
            if !(key.starts_with("plant.") || key.starts_with("sensors.")) {
                return Err(invalid(
                    &at,
                    format!("\"{key}\""),
                    "a path into the plant or the sensors (`plant.…` or `sensors.…`): a sweep varies what the controller does not know",
                ));
            }
            let steps = path::parse(key).map_err(|e| invalid(&at, format!("\"{key}\""), &e))?;
            let dist: distribution::DistributionFile = value
                .clone()
                .try_into()
                .map_err(|e: toml::de::Error| invalid(&at, value.to_string(), e.message()))?;
            let distribution = dist
                .build()
                .map_err(|e| invalid(&at, value.to_string(), &e))?;
            parameters.push(Parameter {
                path: key.clone(),
                distribution,
                steps,
            });
        }
        let model_text = base
            .get("model")
            .and_then(|m| m.as_str())
            .and_then(|m| std::fs::read(path.parent().unwrap_or(Path::new(".")).join(m)).ok())
            .unwrap_or_default();
        let digest = fnv1a(&model_text, fnv1a(text.as_bytes(), 0xcbf2_9ce4_8422_2325));
        let sweep = Sweep {
            nominal,
            draws: file.draws as usize,
            parameters,
            target,
            fingerprint: format!("{digest:016x}"),
            base,
        };
        // every parameter must land on a value the scenario reader accepts,
        // at each end of its range: a path that names nothing, or a range
        // no plant has, is an error now rather than in every draw
        for p in &sweep.parameters {
            let at = format!("sweep.parameters.\"{}\"", p.path);
            for probe in p.distribution.probes() {
                sweep
                    .scenario_set(&[(p, probe)], sweep.nominal.seed)
                    .map_err(|e| {
                        // the line of the text the draw was read from means nothing here
                        let message = e.message();
                        let message = match (
                            message.find("TOML parse error at line"),
                            message.rfind(": "),
                        ) {
                            (Some(a), Some(b)) if b > a => {
                                format!("{}{}", &message[..a], &message[b + 2..])
                            }
                            _ => message,
                        };
                        invalid(
                            &at,
                            probe.to_string(),
                            &format!("a value the scenario accepts there: {message}"),
                        )
                    })?;
            }
        }
        Ok(sweep)
    }

    /// The scenario file.
    pub fn path(&self) -> &Path {
        &self.nominal.path
    }

    /// The seed of draw `k`.
    pub fn draw_seed(&self, k: usize) -> u64 {
        // scenario seeds are TOML integers: keep them below 2^63
        mix(mix(self.nominal.seed) ^ k as u64) >> 1
    }

    /// The drawn values of draw `k`, in the order of the parameters.
    pub fn values(&self, k: usize) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(mix(self.draw_seed(k) ^ 0x0073_7765_6570));
        self.parameters
            .iter()
            .map(|p| p.distribution.sample(&mut rng))
            .collect()
    }

    /// Draw `k` as a scenario of its own.
    pub fn scenario(&self, k: usize) -> Result<Scenario, ScenarioError> {
        self.scenario_with(&self.values(k), self.draw_seed(k))
    }

    fn scenario_with(&self, values: &[f64], seed: u64) -> Result<Scenario, ScenarioError> {
        let set: Vec<(&Parameter, f64)> =
            self.parameters.iter().zip(values.iter().copied()).collect();
        self.scenario_set(&set, seed)
    }

    /// The scenario with the values `set` and the seed `seed`.
    fn scenario_set(
        &self,
        set: &[(&Parameter, f64)],
        seed: u64,
    ) -> Result<Scenario, ScenarioError> {
        let mut table = self.base.clone();
        for (p, v) in set {
            path::set(&mut table, &p.steps, *v).map_err(|e| ScenarioError::Invalid {
                path: self.nominal.path.clone(),
                key: p.path.clone(),
                line: None,
                value: v.to_string(),
                expected: e,
            })?;
        }
        table.insert("seed".into(), toml::Value::Integer(seed as i64));
        table.insert(
            "name".into(),
            toml::Value::String(self.nominal.name.clone()),
        );
        Scenario::from_table(&table, &self.nominal.path)
    }

    /// The draws of shard `index` of `count` (`k ≡ index mod count`).
    pub fn shard(&self, index: usize, count: usize) -> Vec<usize> {
        (0..self.draws).filter(|k| k % count == index).collect()
    }

    /// Run draw `k` through every controller; `None` when `interrupt` cut
    /// a run short (the draw is then not done).
    pub fn run_draw(&self, k: usize, interrupt: &AtomicBool) -> Option<Draw> {
        let clock = std::time::Instant::now();
        let values = self.values(k);
        let seed = self.draw_seed(k);
        let labels = self.nominal.controllers.iter().map(|e| e.label.clone());
        let scenario = match self.scenario(k) {
            Ok(s) => s,
            Err(e) => {
                // a drawn plant the reader refuses (a normal's tail below
                // zero, say) is a result too
                let rows = labels
                    .map(|controller| Row {
                        draw: k,
                        seed,
                        controller,
                        values: values.clone(),
                        figures: vec![None; FIGURES.len()],
                        stop_kind: Some("invalid draw".into()),
                        stopped: Some(e.to_string()),
                        stopped_at_s: Some(0.0),
                    })
                    .collect();
                return Some(self.finish(k, rows, clock));
            }
        };
        let mut rows = Vec::new();
        for entry in &scenario.controllers {
            let run = run_entry(&scenario, entry, Detail::Basic, &mut |_, _| {}, interrupt);
            let (outcome, summary) = (&run.outcome, &run.summary);
            if matches!(outcome.stop, Some(StopReason::Interrupted { .. })) {
                return None;
            }
            rows.push(Row {
                draw: k,
                seed,
                controller: entry.label.clone(),
                values: values.clone(),
                figures: match &outcome.stop {
                    Some(_) => vec![None; FIGURES.len()],
                    None => figures(summary).into_iter().map(Some).collect(),
                },
                stop_kind: outcome.stop.as_ref().map(|s| s.kind().to_string()),
                stopped: outcome.stop.as_ref().map(|s| s.to_string()),
                stopped_at_s: outcome.stop.as_ref().map(|s| s.time_s()),
            });
        }
        Some(self.finish(k, rows, clock))
    }

    fn finish(&self, k: usize, rows: Vec<Row>, clock: std::time::Instant) -> Draw {
        Draw {
            fingerprint: self.fingerprint.clone(),
            draw: k,
            rows,
            wall_time_s: clock.elapsed().as_secs_f64(),
        }
    }

    /// Run `draws` on `jobs` threads, handing each finished draw to
    /// `done` as it finishes (in no particular order); stops taking new
    /// draws once `interrupt` is set.
    pub fn run_draws(
        &self,
        draws: &[usize],
        jobs: usize,
        interrupt: &AtomicBool,
        done: &(dyn Fn(Draw) + Sync),
    ) -> Result<(), String> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(jobs.max(1))
            .build()
            .map_err(|e| format!("cannot start {jobs} worker threads: {e}"))?;
        pool.install(|| {
            draws.par_iter().with_max_len(1).for_each(|&k| {
                if interrupt.load(Ordering::SeqCst) {
                    return;
                }
                if let Some(d) = self.run_draw(k, interrupt) {
                    done(d);
                }
            })
        });
        Ok(())
    }
}

/// [`FIGURES`] of a summary.
pub fn figures(s: &Summary) -> [f64; 6] {
    [
        s.tracking.rms_position_error_m,
        s.tracking.max_position_error_m,
        s.tracking.rms_orientation_error_rad,
        s.tracking.max_orientation_error_rad,
        s.peak_force_n,
        s.saturation_time_s,
    ]
}

impl ScenarioError {
    /// The error without the file's name (for errors nested in another's).
    pub fn message(&self) -> String {
        let full = self.to_string();
        match full.split_once("': ") {
            Some((_, rest)) => rest.to_string(),
            None => full,
        }
    }
}
