//! The papers' table at the top of the report: for each seed paper (and
//! machine), its headline claim, what the paper says, what the paper's law
//! gives here, what hexapod's own gives, the target and whether it is met.
//! Which run and which figure of its `summary.json` stand for each claim is
//! data (`scenarios/papers/claims.toml`), so the report stays free of any
//! particular controller.

use std::path::Path;

use serde::Deserialize;

use crate::{ReportError, RunReport};

/// The claims file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClaimsFile {
    /// One entry per row.
    pub claim: Vec<Claim>,
}

/// One row of the papers' table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    /// The paper, as cited.
    pub paper: String,
    /// The machine it is about.
    pub machine: String,
    /// The claim, in a line.
    pub claim: String,
    /// What is measured, in words.
    pub measure: String,
    /// The unit of the displayed numbers.
    #[serde(default)]
    pub unit: String,
    /// Displayed value = figure × scale (100 for %, 1e6 for µm).
    #[serde(default = "one")]
    pub scale: f64,
    /// What the paper itself reports.
    #[serde(default)]
    pub paper_says: String,
    /// The paper's law run here.
    pub theirs: Option<Figure>,
    /// hexapod's own law, where it has one.
    pub ours: Option<Figure>,
    /// The bound the better of the two must meet (displayed units).
    pub target: Option<Target>,
}

fn one() -> f64 {
    1.0
}

/// A figure of a run: `run` is `scenario/label` (or the scenario alone when
/// it has one controller); `value` a dotted path into its `summary.json`, or
/// `parameters:worst_error` (the largest relative error of the identifiable
/// estimates with a truth).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Figure {
    /// Which run.
    pub run: String,
    /// Which figure.
    pub value: String,
    /// What the figure of this run shows where the claim's words would
    /// mislead (a law that runs away gives a "reversal peak" that is its
    /// runaway); printed beside the value.
    pub note: Option<String>,
}

/// A bound on a figure, in displayed units.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Target {
    /// At most this.
    pub max: Option<f64>,
    /// At least this.
    pub min: Option<f64>,
}

/// Read a claims file; errors name the file and the key.
pub fn load(path: &Path) -> Result<ClaimsFile, ReportError> {
    let text = std::fs::read_to_string(path).map_err(|source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    toml::from_str(&text).map_err(|e| ReportError::Claims {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// The runs the claims name that are not among `ids` (`scenario/label`, or
/// `scenario` for a scenario with one controller), as `paper: run`.
pub fn unresolved(claims: &ClaimsFile, ids: &[String]) -> Vec<String> {
    claims
        .claim
        .iter()
        .flat_map(|c| {
            [&c.theirs, &c.ours]
                .into_iter()
                .flatten()
                .map(move |f| (c, f))
        })
        .filter(|(_, f)| !ids.contains(&f.run))
        .map(|(c, f)| format!("{}: \"{}\"", c.paper, f.run))
        .collect()
}

/// A claim's row, evaluated on the runs.
#[derive(Debug, Clone)]
pub struct Row<'a> {
    /// The claim.
    pub claim: &'a Claim,
    /// The paper's law: its run's folder and the displayed value.
    pub theirs: Option<(&'a RunReport, Option<f64>)>,
    /// Ours.
    pub ours: Option<(&'a RunReport, Option<f64>)>,
    /// Whether the target holds for ours (or theirs when there is no ours);
    /// `None` without a target or a value.
    pub met: Option<bool>,
}

/// The run named `scenario/label` or `scenario`.
fn find<'a>(runs: &'a [RunReport], id: &str) -> Option<&'a RunReport> {
    runs.iter().find(|r| {
        let s = &r.summary;
        id == format!("{}/{}", s.scenario, s.controller)
            || (id == s.scenario && runs.iter().filter(|o| o.summary.scenario == id).count() == 1)
    })
}

/// A figure of a summary by path.
pub fn figure(summary: &hexapod_sim::Summary, path: &str) -> Option<f64> {
    let json = serde_json::to_value(summary).ok()?;
    if path == "parameters:worst_error" {
        return json["parameters"]
            .as_array()?
            .iter()
            .filter(|p| p["identifiable"].as_bool() == Some(true))
            .filter_map(|p| {
                let (t, e) = (p["true"].as_f64()?, p["estimate"].as_f64()?);
                Some(((e - t) / t).abs())
            })
            .reduce(f64::max);
    }
    let mut v = &json;
    for key in path.split('.') {
        v = v.get(key)?;
    }
    v.as_f64()
}

/// Evaluate every claim on `runs`.
pub fn rows<'a>(claims: &'a ClaimsFile, runs: &'a [RunReport]) -> Vec<Row<'a>> {
    claims
        .claim
        .iter()
        .map(|c| {
            let eval = |f: &Option<Figure>| {
                f.as_ref().and_then(|f| {
                    find(runs, &f.run)
                        .map(|r| (r, figure(&r.summary, &f.value).map(|x| x * c.scale)))
                })
            };
            let (theirs, ours) = (eval(&c.theirs), eval(&c.ours));
            let judged = ours.or(theirs).and_then(|(_, v)| v);
            let met = match (&c.target, judged) {
                (Some(t), Some(v)) => {
                    Some(t.max.is_none_or(|m| v <= m) && t.min.is_none_or(|m| v >= m))
                }
                _ => None,
            };
            Row {
                claim: c,
                theirs,
                ours,
                met,
            }
        })
        .collect()
}

/// A displayed number (three significant digits, plain where it reads well).
pub fn number(x: f64) -> String {
    crate::units::plain(x)
}

/// The target as text.
pub fn target_text(c: &Claim) -> String {
    match &c.target {
        Some(Target {
            max: Some(m),
            min: None,
        }) => format!("≤ {} {}", number(*m), c.unit),
        Some(Target {
            max: None,
            min: Some(m),
        }) => format!("≥ {} {}", number(*m), c.unit),
        Some(Target {
            max: Some(a),
            min: Some(b),
        }) => {
            format!("{} … {} {}", number(*b), number(*a), c.unit)
        }
        _ => "–".to_string(),
    }
}
