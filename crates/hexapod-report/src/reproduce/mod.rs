//! `reproduce`: every scenario of a folder on a pool of workers, every
//! sweep of another, the workspace of every shipped machine, and one
//! report of them all with the papers' claims — as a library function, so
//! that the command line, Python and the tests run the same thing.

mod runs;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use hexapod_core::{Model, ModelError};
use hexapod_sim::sweep::Sweep;
use hexapod_sim::{Scenario, ScenarioError};

pub use runs::{write_runs, RunsError};

use crate::claims::{self, ClaimsFile};
use crate::design::page::DesignReport;
use crate::progress::Progress;
use crate::sweep::{run_sweep, SweepInfo, SweepReport, SweepRunError};
use crate::timeseries::Resolution;
use crate::{write_index, ReportError, RunReport};

/// What to reproduce and where.
#[derive(Debug, Clone)]
pub struct ReproduceOptions {
    /// Folder of the report.
    pub out: PathBuf,
    /// Folder of the scenario files.
    pub scenarios: PathBuf,
    /// The claims file of the papers' table; `<scenarios>/papers/claims.toml`
    /// when it exists if `None`.
    pub claims: Option<PathBuf>,
    /// Folder of the sweep files (skipped when it does not exist).
    pub sweeps: PathBuf,
    /// Folder of the model files whose workspaces the report analyses
    /// (skipped when it does not exist).
    pub models: PathBuf,
    /// How many scenarios run at once; the number of cores if `None`.
    pub jobs: Option<usize>,
    /// How much of each run's time series is kept.
    pub timeseries: Resolution,
}

/// What was reproduced.
#[derive(Debug)]
pub struct Reproduction {
    /// Every run, in the scenarios' order.
    pub runs: Vec<RunReport>,
    /// Every sweep.
    pub sweeps: Vec<SweepReport>,
    /// Every machine's workspace.
    pub design: Vec<DesignReport>,
    /// The claims of the papers' table, if there is a claims file.
    pub claims: Option<ClaimsFile>,
    /// How many scenarios ran.
    pub scenarios: usize,
    /// On how many workers.
    pub jobs: usize,
    /// Whether it was interrupted (the report then holds what was done).
    pub interrupted: bool,
}

/// Why the reproduction could not be done.
#[derive(Debug, thiserror::Error)]
pub enum ReproduceError {
    /// A folder could not be read.
    #[error("cannot read the {what} folder '{dir}': {source}")]
    Folder {
        /// Which folder (scenario, sweep, model).
        what: &'static str,
        /// It.
        dir: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The scenario folder has no scenario.
    #[error("no scenario files (*.toml) in '{0}'")]
    NoScenarios(PathBuf),
    /// Two scenarios would write into one folder.
    #[error("scenarios '{first}' and '{second}' are both named '{name}' and would write into one folder: give one another `name`")]
    SameName {
        /// The first file.
        first: PathBuf,
        /// The second.
        second: PathBuf,
        /// Their name.
        name: String,
    },
    /// A claims file was asked for and is not there.
    #[error("no claims file '{0}'")]
    NoClaims(PathBuf),
    /// The claims file names runs that no scenario has.
    #[error("claims file '{path}' names runs no scenario has: {missing}")]
    UnresolvedClaims {
        /// The claims file.
        path: PathBuf,
        /// The runs, `; `-separated.
        missing: String,
    },
    /// A sweep has a scenario's name.
    #[error("sweep '{path}' is named '{name}' like a scenario: give it another `name`")]
    SweepNamedLikeScenario {
        /// The sweep file.
        path: PathBuf,
        /// The name.
        name: String,
    },
    /// A sweep did not finish its draws.
    #[error("sweep '{path}' finished {done} of {of} draws")]
    SweepIncomplete {
        /// The sweep file.
        path: PathBuf,
        /// Draws finished.
        done: usize,
        /// Draws asked.
        of: usize,
    },
    /// A scenario or sweep file is not valid.
    #[error(transparent)]
    Scenario(Box<ScenarioError>),
    /// A scenario's runs could not be written.
    #[error("scenario '{name}': {source}")]
    Runs {
        /// The scenario.
        name: String,
        /// Why.
        source: Box<RunsError>,
    },
    /// A sweep could not be run.
    #[error("sweep '{path}': {source}")]
    Sweep {
        /// The sweep file.
        path: PathBuf,
        /// Why.
        source: Box<SweepRunError>,
    },
    /// A model file is not valid.
    #[error("invalid model: {0}")]
    Model(#[from] ModelError),
    /// The report could not be written.
    #[error(transparent)]
    Report(#[from] ReportError),
}

impl From<ScenarioError> for ReproduceError {
    fn from(e: ScenarioError) -> Self {
        ReproduceError::Scenario(Box::new(e))
    }
}

/// The `.toml` files of `dir`, in name order; `what` names the folder in
/// the error.
pub fn toml_files(dir: &Path, what: &'static str) -> Result<Vec<PathBuf>, ReproduceError> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|source| ReproduceError::Folder {
            what,
            dir: dir.to_path_buf(),
            source,
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    Ok(files)
}

/// The scenarios of `dir`, in name order, checked to write into folders of
/// their own.
fn load_scenarios(dir: &Path) -> Result<Vec<Scenario>, ReproduceError> {
    let files = toml_files(dir, "scenario")?;
    if files.is_empty() {
        return Err(ReproduceError::NoScenarios(dir.to_path_buf()));
    }
    let scenarios = files
        .iter()
        .map(Scenario::load)
        .collect::<Result<Vec<_>, _>>()?;
    for (i, a) in scenarios.iter().enumerate() {
        if let Some(b) = scenarios[..i].iter().find(|b| b.name == a.name) {
            return Err(ReproduceError::SameName {
                first: b.path.clone(),
                second: a.path.clone(),
                name: a.name.clone(),
            });
        }
    }
    Ok(scenarios)
}

/// The papers' table's claims, when the scenario folder (or the options)
/// say which runs make it, checked against the runs there will be.
fn load_claims(
    options: &ReproduceOptions,
    scenarios: &[Scenario],
) -> Result<Option<ClaimsFile>, ReproduceError> {
    let path = options
        .claims
        .clone()
        .unwrap_or_else(|| options.scenarios.join("papers").join("claims.toml"));
    let claims = if path.exists() {
        claims::load(&path)?
    } else if options.claims.is_some() {
        return Err(ReproduceError::NoClaims(path));
    } else {
        return Ok(None);
    };
    let ids: Vec<String> = scenarios
        .iter()
        .flat_map(|s| {
            let one = s.controllers.len() == 1;
            s.controllers.iter().flat_map(move |e| {
                let mut v = vec![format!("{}/{}", s.name, e.label)];
                if one {
                    v.push(s.name.clone());
                }
                v
            })
        })
        .collect();
    let missing = claims::unresolved(&claims, &ids);
    if !missing.is_empty() {
        return Err(ReproduceError::UnresolvedClaims {
            path,
            missing: missing.join("; "),
        });
    }
    Ok(Some(claims))
}

/// Run every scenario on a pool of `jobs` workers taking the next scenario
/// in turn; the runs in the scenarios' order (a scenario no worker took,
/// the run being interrupted, has none).
fn run_scenarios(
    scenarios: &[Scenario],
    options: &ReproduceOptions,
    jobs: usize,
    progress: &dyn Progress,
    interrupt: &AtomicBool,
) -> Result<Vec<RunReport>, ReproduceError> {
    let total: u64 = scenarios
        .iter()
        .map(|s| (s.ticks() * s.controllers.len()) as u64)
        .sum();
    progress.stage("reproduce", total);
    let next = AtomicUsize::new(0);
    type Slot = Option<Result<Vec<RunReport>, RunsError>>;
    let results: Mutex<Vec<Slot>> = Mutex::new((0..scenarios.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| loop {
                if interrupt.load(Ordering::SeqCst) {
                    break;
                }
                let k = next.fetch_add(1, Ordering::SeqCst);
                let Some(s) = scenarios.get(k) else { break };
                let dir = options.out.join(&s.name);
                let r = write_runs(
                    s,
                    &dir,
                    &s.name,
                    options.timeseries,
                    &mut |n| progress.advance(n),
                    interrupt,
                )
                .map(|runs| runs.into_iter().map(|(_, report)| report).collect());
                results
                    .lock()
                    .expect("no worker panics while holding the lock")[k] = Some(r);
            });
        }
    });
    progress.finish();
    let mut runs = Vec::new();
    for (s, r) in scenarios
        .iter()
        .zip(results.into_inner().expect("workers are done"))
    {
        let Some(r) = r else { continue };
        runs.extend(r.map_err(|source| ReproduceError::Runs {
            name: s.name.clone(),
            source: Box::new(source),
        })?);
    }
    Ok(runs)
}

/// Every sweep of the options' folder, each on all cores, after the
/// scenarios.
fn run_sweeps(
    scenarios: &[Scenario],
    options: &ReproduceOptions,
    progress: &dyn Progress,
    interrupt: &AtomicBool,
) -> Result<Vec<SweepReport>, ReproduceError> {
    let mut sweeps = Vec::new();
    if !options.sweeps.is_dir() || interrupt.load(Ordering::SeqCst) {
        return Ok(sweeps);
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    for f in toml_files(&options.sweeps, "sweep")? {
        let sweep = Sweep::load(&f)?;
        if scenarios.iter().any(|s| s.name == sweep.nominal.name) {
            return Err(ReproduceError::SweepNamedLikeScenario {
                path: f,
                name: sweep.nominal.name.clone(),
            });
        }
        let folder = format!("sweeps/{}", sweep.nominal.name);
        let info = SweepInfo::of(&sweep, &f.display().to_string());
        let ran = run_sweep(
            &sweep,
            &info,
            &options.out.join(&folder),
            (0, 1),
            false,
            options.jobs.unwrap_or(cores),
            progress,
            interrupt,
        )
        .map_err(|source| ReproduceError::Sweep {
            path: f.clone(),
            source: Box::new(source),
        })?;
        if ran.draws.len() < info.draws && !interrupt.load(Ordering::SeqCst) {
            return Err(ReproduceError::SweepIncomplete {
                path: f,
                done: ran.draws.len(),
                of: info.draws,
            });
        }
        sweeps.push(SweepReport::new(&info, &folder, &ran.draws));
    }
    Ok(sweeps)
}

/// The shipped machines' workspaces, at home.
fn design_pages(
    options: &ReproduceOptions,
    interrupt: &AtomicBool,
) -> Result<Vec<DesignReport>, ReproduceError> {
    let mut design = Vec::new();
    if !options.models.is_dir() || interrupt.load(Ordering::SeqCst) {
        return Ok(design);
    }
    for f in toml_files(&options.models, "model")? {
        let model = Model::load(&f)?;
        let folder = format!("design/{}", model.name());
        design.push(crate::design::page::write(
            &model,
            &options.out.join(&folder),
            &folder,
        )?);
    }
    Ok(design)
}

/// Run every scenario, sweep and design page the options name and write the
/// report (`index.md`, `index.html`) into `options.out`. Everything is
/// checked before anything runs: the scenarios, their folders' names, the
/// claims against the runs. Once `interrupt` is set nothing new starts;
/// the report then holds what was done.
pub fn reproduce(
    options: &ReproduceOptions,
    progress: &dyn Progress,
    interrupt: &AtomicBool,
) -> Result<Reproduction, ReproduceError> {
    let scenarios = load_scenarios(&options.scenarios)?;
    let claims = load_claims(options, &scenarios)?;
    std::fs::create_dir_all(&options.out).map_err(|source| ReportError::Io {
        path: options.out.clone(),
        source,
    })?;
    let jobs = options
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, scenarios.len());
    let runs = run_scenarios(&scenarios, options, jobs, progress, interrupt)?;
    let sweeps = run_sweeps(&scenarios, options, progress, interrupt)?;
    let design = design_pages(options, interrupt)?;
    let notes = vec![format!(
        "{} runs of {} scenarios from '{}', run by hexapod {} with {} workers. Errors are reference \
         minus actual, from the true plant state at every control tick; forces are the commanded ones; \
         wall and controller times were measured with the scenarios running side by side.",
        runs.len(),
        scenarios.len(),
        options.scenarios.display(),
        env!("CARGO_PKG_VERSION"),
        jobs
    )];
    write_index(
        &options.out,
        "hexapod: reproduced experiments",
        &runs,
        &notes,
        claims.as_ref(),
        &sweeps,
        &design,
    )?;
    Ok(Reproduction {
        runs,
        sweeps,
        design,
        claims,
        scenarios: scenarios.len(),
        jobs,
        interrupted: interrupt.load(Ordering::SeqCst),
    })
}
