//! `[cueing]` of a scenario file: the vehicle's motion and the law, checked
//! when the file is read; the law runs in the loop as the run's reference
//! source (`reference::CueingSource`).

use std::path::Path;

use serde::Deserialize;

use super::error::Ck;
use super::ScenarioError;
use std::sync::Arc;

use hexapod_core::input::TableError;
use hexapod_cueing::evaluate::Case;
use hexapod_cueing::law::LawConfig;
use hexapod_cueing::registry;
use hexapod_cueing::signal::Signal;

/// `[cueing]`: the vehicle's motion at the pilot's head and the law that
/// turns it into the platform's reference (`docs/motion-cueing.md`): the
/// keys every law shares; the rest of the table is the law's own, read by
/// the law (`hexapod_cueing::registry`).
#[derive(Debug, Clone, Deserialize)]
pub struct CueingFile {
    /// The law: `"classical washout"`, `"optimal washout"`, `"mpc"` or
    /// `"clairvoyant"`.
    pub law: String,
    /// The run's name when a scenario lists several laws; none: the law.
    pub label: Option<String>,
    /// The pilot's head in {P} [m]; default the {P} origin.
    #[serde(default)]
    pub head_m: [f64; 3],
    /// The law's rate [Hz]; default 100.
    #[serde(default = "default_rate_hz")]
    pub rate_hz: f64,
    /// The vehicle's motion.
    pub signal: CueSignalFile,
}

/// 100 Hz: hexapod's choice, ten control ticks a cue at the default
/// 1 kHz loop.
fn default_rate_hz() -> f64 {
    100.0
}

/// `[cueing.signal]`: each kind with its own keys.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CueSignalFile {
    /// `"step"`, `"trapezoid"`, `"sines"`, `"takeoff"`, `"coordinated-turn"`,
    /// `"lane-change"`, `"braking"` or `"csv"`.
    pub kind: String,
    /// Step: `"x"` (surge) or `"y"` (sway); none: `"x"`.
    pub axis: Option<String>,
    /// Step and trapezoid: its size [m/s²].
    pub amplitude_m_s2: Option<f64>,
    /// When it starts [s] (every kind but sines and csv).
    pub start_s: Option<f64>,
    /// Trapezoid: rise and fall [s].
    pub ramp_s: Option<f64>,
    /// Trapezoid: hold [s].
    pub hold_s: Option<f64>,
    /// Sines: `[amplitude m/s², frequency Hz, phase rad]` each.
    pub terms: Option<Vec<[f64; 3]>>,
    /// CSV: the file, relative to the scenario.
    pub file: Option<String>,
}

/// A `[cueing]` table: the keys every law shares, and the law's own.
pub(crate) struct CueingTable {
    /// The key its errors name: `cueing`, or `cueing[k]` in a list.
    pub key: String,
    /// The keys every law shares.
    pub shared: CueingFile,
    /// The rest, the law's own.
    pub tuning: toml::Table,
}

/// The `[cueing]` tables of a scenario.
pub(crate) fn tables(ck: &Ck, value: &toml::Value) -> Result<Vec<CueingTable>, ScenarioError> {
    let read = |key: String, v: &toml::Value| -> Result<CueingTable, ScenarioError> {
        let shared: CueingFile = serde_path_to_error::deserialize(v.clone()).map_err(|e| {
            let inner = e.path().to_string();
            ck.invalid(
                &if inner == "." {
                    key.clone()
                } else {
                    format!("{key}.{inner}")
                },
                e.inner().message().trim(),
                "a cueing table (`docs/scenario-format.md`)",
            )
        })?;
        let shared_keys = serde_aux::serde_introspection::serde_introspect::<CueingFile>();
        let tuning = match v {
            toml::Value::Table(t) => t
                .iter()
                .filter(|(k, _)| !shared_keys.contains(&k.as_str()))
                .map(|(k, v)| (k.clone(), v.clone()))
                .collect(),
            _ => toml::Table::new(),
        };
        Ok(CueingTable {
            key,
            shared,
            tuning,
        })
    };
    match value {
        toml::Value::Table(_) => Ok(vec![read("cueing".into(), value)?]),
        toml::Value::Array(list) if !list.is_empty() => list
            .iter()
            .enumerate()
            .map(|(k, v)| read(format!("cueing[{k}]"), v))
            .collect(),
        other => Err(ck.invalid(
            "cueing",
            other.type_str(),
            "one [cueing] table or a non-empty [[cueing]] list",
        )),
    }
}

/// The law `c` describes, checked, not yet run; `key` names its table. The
/// keys every law shares are read here; the law reads its own
/// (`hexapod_cueing::registry`).
pub(crate) fn plan(
    ck: &Ck,
    table: &CueingTable,
    scenario_path: &Path,
) -> Result<CueingSpec, ScenarioError> {
    let (key, c) = (table.key.as_str(), &table.shared);
    let rate_hz = ck.positive(&format!("{key}.rate_hz"), c.rate_hz)?;
    let config = registry::configure(&c.law, &table.tuning, 1.0 / rate_hz).map_err(|e| match e
        .within(key)
    {
        TableError::Parse { key, message } => ScenarioError::Parse {
            path: ck.path().to_path_buf(),
            key,
            message: message.trim().to_string(),
        },
        TableError::Invalid {
            key,
            value,
            expected,
        } => ck.invalid(&key, value, &expected),
    })?;
    let signal = signal(ck, key, c, scenario_path)?;
    let head_m = ck.vector3(&format!("{key}.head_m"), c.head_m)?;
    if head_m.norm() > 3.0 {
        return Err(ck.invalid(
            &format!("{key}.head_m"),
            format!("{:?}", c.head_m),
            "the head within 3 m of the platform's origin",
        ));
    }
    Ok(CueingSpec {
        label: c.label.clone().unwrap_or_else(|| c.law.clone()),
        head_m,
        law: config.law(),
        rate_hz,
        signal,
        config,
    })
}

fn signal(
    ck: &Ck,
    key: &str,
    c: &CueingFile,
    scenario_path: &Path,
) -> Result<Signal, ScenarioError> {
    let s = &c.signal;
    let need = |name: &str, v: Option<f64>| -> Result<f64, ScenarioError> {
        let v = v.ok_or_else(|| {
            ck.invalid(
                &format!("{key}.signal.{name}"),
                "missing",
                &format!("a number for a signal of kind \"{}\"", s.kind),
            )
        })?;
        ck.finite(&format!("{key}.signal.{name}"), v)
    };
    Ok(match s.kind.as_str() {
        "step" => Signal::Step {
            axis: match s.axis.as_deref().unwrap_or("x") {
                "x" => 0,
                "y" => 1,
                other => {
                    return Err(ck.invalid(
                        &format!("{key}.signal.axis"),
                        format!("\"{other}\""),
                        "\"x\" (surge) or \"y\" (sway)",
                    ))
                }
            },
            amplitude_m_s2: need("amplitude_m_s2", s.amplitude_m_s2)?,
            at_s: need("start_s", s.start_s)?,
        },
        "trapezoid" => Signal::Trapezoid {
            amplitude_m_s2: need("amplitude_m_s2", s.amplitude_m_s2)?,
            at_s: need("start_s", s.start_s)?,
            ramp_s: ck.positive(&format!("{key}.signal.ramp_s"), need("ramp_s", s.ramp_s)?)?,
            hold_s: ck.non_negative(&format!("{key}.signal.hold_s"), need("hold_s", s.hold_s)?)?,
        },
        "sines" => {
            let terms = s.terms.as_ref().filter(|t| !t.is_empty()).ok_or_else(|| {
                ck.invalid(
                    &format!("{key}.signal.terms"),
                    "missing",
                    "a list of [amplitude m/s², frequency Hz, phase rad]",
                )
            })?;
            let mut out = Vec::with_capacity(terms.len());
            for (k, t) in terms.iter().enumerate() {
                let t = ck.array(&format!("{key}.signal.terms[{k}]"), *t)?;
                ck.positive(&format!("{key}.signal.terms[{k}][1]"), t[1])?;
                out.push((t[0], t[1], t[2]));
            }
            Signal::Sines { terms: out }
        }
        "takeoff" => Signal::Takeoff {
            at_s: need("start_s", s.start_s)?,
        },
        "coordinated-turn" => Signal::CoordinatedTurn {
            at_s: need("start_s", s.start_s)?,
        },
        "lane-change" => Signal::LaneChange {
            at_s: need("start_s", s.start_s)?,
        },
        "braking" => Signal::Braking {
            at_s: need("start_s", s.start_s)?,
        },
        "csv" => {
            let file = s.file.as_ref().ok_or_else(|| {
                ck.invalid(
                    &format!("{key}.signal.file"),
                    "missing",
                    "a CSV file of the vehicle's motion",
                )
            })?;
            let path = scenario_path
                .parent()
                .unwrap_or_else(|| Path::new("."))
                .join(file);
            Signal::read_csv(&path).map_err(|e| {
                ck.invalid(
                    &format!("{key}.signal.file"),
                    format!("\"{file}\": {e}"),
                    "a readable CSV of the vehicle's motion",
                )
            })?
        }
        other => {
            return Err(ck.invalid(
                &format!("{key}.signal.kind"),
                format!("\"{other}\""),
                "\"step\", \"trapezoid\", \"sines\", \"takeoff\", \"coordinated-turn\", \"lane-change\", \"braking\" or \"csv\"",
            ))
        }
    })
}

/// A scenario's cueing: the vehicle's motion and the law, checked; the
/// law runs in the loop (`reference::CueingSource`), what it did is the
/// run's (`Outcome::cueing`).
#[derive(Debug, Clone)]
pub struct CueingSpec {
    /// The run's name (the `label` key, else the law's).
    pub label: String,
    /// The law's name, as the scenario gives it (`"classical washout"`,
    /// `"optimal washout"`, `"mpc"`, `"clairvoyant"`: `hexapod_cueing::registry`).
    pub law: &'static str,
    /// Its rate [Hz].
    pub rate_hz: f64,
    /// The vehicle's motion at the head.
    pub signal: Signal,
    /// The pilot's head in {P} [m] (where the motion is felt).
    pub head_m: nalgebra::Vector3<f64>,
    /// The law's settings, which build it for a run.
    pub config: Arc<dyn LawConfig>,
}

/// Every `cueing-*.toml` of folder `dir`, read, in the order of their names.
pub fn cueing_scenarios(
    dir: &std::path::Path,
) -> Result<Vec<super::Scenario>, super::ScenarioError> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .map_err(|source| super::ScenarioError::Io {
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
    files.iter().map(super::Scenario::load).collect()
}

/// The eleven signals of the shipped cueing scenarios, as the scenarios
/// give them (for the search; the scenarios are the reference).
pub fn shipped_cases(scenarios: &[super::Scenario]) -> Vec<Case> {
    scenarios
        .iter()
        .filter_map(|s| {
            s.cueings.first().map(|c| Case {
                name: s.name.clone(),
                signal: c.signal.clone(),
                duration_s: s.duration_s,
            })
        })
        .collect()
}
