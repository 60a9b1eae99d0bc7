//! Command-line definitions (clap derive): every subcommand and flag, with the
//! help text users see.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// Models, kinematics and dynamics of six-legged parallel manipulators.
///
/// The batch commands (ik, fk, dynamics) read one JSON object per line on
/// standard input and write one JSON line per input line on standard output.
/// A line that fails gets {"error": "..."} and the rest go on; the exit status
/// is then 1. Units are SI; poses and twists are in the base frame {B}.
#[derive(Debug, Parser)]
#[command(name = "hexapod", version, about, long_about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Validate a model file and print its key figures; or a scenario file
    /// (its reference never crosses a parallel singularity nor a limit) and
    /// how close its reference comes to them.
    Check(CheckArgs),
    /// Inverse kinematics: {"position":[x,y,z],"quaternion":[w,x,y,z]} (or "rpy":[roll,pitch,yaw] rad) → {"joints":[…],"in_range"}.
    Ik(ModelArg),
    /// Forward kinematics: {"joints":[…], "guess": pose?} → {"position","quaternion","iterations"}.
    Fk(FkArgs),
    /// Run one scenario: time series CSV, summary.json and plots in --out.
    Simulate(SimulateArgs),
    /// Run every scenario in scenarios/ and every sweep in sweeps/, and write a report (index.md, index.html).
    Reproduce(ReproduceArgs),
    /// Run a scenario's [sweep]: every draw of the plant through every controller, on all cores; a table (sweep.parquet) and a page (sweep.html).
    Sweep(SweepArgs),
    /// Where the platform can go from a pose: travel along and about each axis
    /// to the first limit (and which), the distance to the nearest parallel
    /// singularity along each axis, the Jacobian's conditioning.
    Workspace(WorkspaceArgs),
    /// What the actuators must give: the exact worst-case force of each over a
    /// box of accelerations at a pose (MODEL), or along a scenario's
    /// reference (SCENARIO): peak and RMS force, speed, power, stroke.
    Sizing(SizingArgs),
    /// Write the model in another program's format: `hexapod export mjcf MODEL`.
    Export {
        /// Which format.
        #[command(subcommand)]
        command: ExportCommand,
    },
    /// Forward and inverse dynamics.
    Dynamics {
        /// Which direction.
        #[command(subcommand)]
        command: DynamicsCommand,
    },
}

/// `hexapod check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The model file (TOML), or a scenario file (one with a `model` key).
    pub model: PathBuf,
    /// Print the figures as one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// A model file argument.
#[derive(Debug, Args)]
pub struct ModelArg {
    /// The model file (TOML).
    pub model: PathBuf,
}

/// `hexapod fk`.
#[derive(Debug, Args)]
pub struct FkArgs {
    /// The model file (TOML).
    pub model: PathBuf,
    /// Start every line from the home pose. By default a line without "guess"
    /// starts from the previous line's solution (home for the first line).
    #[arg(long)]
    pub cold: bool,
    /// Stop when every actuated coordinate is within this of its target [m].
    #[arg(long, default_value_t = 1e-12)]
    pub tolerance: f64,
    /// Give up after this many Newton iterations.
    #[arg(long, default_value_t = 30)]
    pub max_iterations: usize,
}

/// `hexapod dynamics forward|inverse`.
#[derive(Debug, Subcommand)]
pub enum DynamicsCommand {
    /// {"position","quaternion"|"rpy","velocity","angular_velocity","forces":[…]} → {"linear_acceleration","angular_acceleration"}.
    Forward(DynamicsArgs),
    /// {"position","quaternion"|"rpy","velocity","angular_velocity","linear_acceleration","angular_acceleration"} → {"forces":[…]}.
    Inverse(DynamicsArgs),
}

/// Options of both dynamics commands.
#[derive(Debug, Args)]
pub struct DynamicsArgs {
    /// The model file (TOML).
    pub model: PathBuf,
    /// Leave the joints' friction out.
    #[arg(long)]
    pub no_friction: bool,
}

/// How much of a run `timeseries.csv.gz` keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Timeseries {
    /// A row every few ticks (at most 500), eight significant digits.
    Plots,
    /// Every tick, every digit.
    Full,
}

impl From<Timeseries> for hexapod_report::timeseries::Resolution {
    fn from(t: Timeseries) -> Self {
        match t {
            Timeseries::Plots => Self::Plots,
            Timeseries::Full => Self::Full,
        }
    }
}

/// `hexapod simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    /// Folder for the outputs; default `runs/<scenario name>`.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// How much of the run timeseries.csv.gz keeps (gzip CSV: pandas and
    /// polars read it directly).
    #[arg(long, value_enum, default_value_t = Timeseries::Full)]
    pub timeseries: Timeseries,
}

/// `hexapod reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Folder for the report.
    #[arg(long, default_value = "report")]
    pub out: PathBuf,
    /// Folder of the scenario files to run.
    #[arg(long, default_value = "scenarios")]
    pub scenarios: PathBuf,
    /// How many scenarios run at once; default the number of cores.
    #[arg(long, value_parser = workers)]
    pub jobs: Option<usize>,
    /// The claims file of the papers' table (which run and figure stands
    /// for each paper's claim); default `<scenarios>/papers/claims.toml`
    /// when it exists.
    #[arg(long)]
    pub claims: Option<PathBuf>,
    /// Folder of the sweep files to run (skipped when it does not exist).
    #[arg(long, default_value = "sweeps")]
    pub sweeps: PathBuf,
    /// Folder of the model files whose workspaces the report analyses
    /// (skipped when it does not exist).
    #[arg(long, default_value = "models")]
    pub models: PathBuf,
    /// How much of each run timeseries.csv.gz keeps: at the plots' resolution
    /// by default, to keep the report small; every tick on request.
    #[arg(long, value_enum, default_value_t = Timeseries::Plots)]
    pub timeseries: Timeseries,
}

/// `hexapod sweep`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    /// Join the folders of a sweep's shards into the table and page of one run.
    #[command(subcommand)]
    pub command: Option<SweepCommand>,
    /// The scenario file with a [sweep] table.
    #[arg(required = true)]
    pub scenario: Option<PathBuf>,
    /// Folder for the outputs; default `runs/<scenario name>-sweep`
    /// (with --draw, `runs/<scenario name>-draw-K`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run only draws K, K+M, K+2M, … (0 ≤ K < M), for a batch scheduler to
    /// spread one sweep over machines; `hexapod sweep merge` joins them.
    #[arg(long, value_name = "K/M")]
    pub shard: Option<String>,
    /// Keep the draws already finished in --out and run the rest.
    #[arg(long)]
    pub resume: bool,
    /// Run draw K alone and write every output of a single run.
    #[arg(long, value_name = "K")]
    pub draw: Option<usize>,
    /// How many draws run at once; default the number of cores.
    #[arg(long, value_parser = workers)]
    pub jobs: Option<usize>,
}

/// `hexapod sweep merge`.
#[derive(Debug, Subcommand)]
pub enum SweepCommand {
    /// Join shards: `hexapod sweep merge DIR… --out DIR`.
    Merge(MergeArgs),
}

/// `hexapod sweep merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shards' output folders.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Folder for the joined table and page.
    #[arg(long)]
    pub out: PathBuf,
}

/// `hexapod export`.
#[derive(Debug, Subcommand)]
pub enum ExportCommand {
    /// MuJoCo's MJCF: the platform a free body, the legs their chains, the
    /// loops closed by equality constraints, a motor per actuated joint.
    Mjcf(ExportArgs),
}

/// Options of `hexapod export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The model file (TOML).
    pub model: PathBuf,
    /// Write here instead of to standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `hexapod workspace`.
#[derive(Debug, Args)]
pub struct WorkspaceArgs {
    /// The model file (TOML).
    pub model: PathBuf,
    /// The pose's orientation, roll, pitch, yaw in degrees (Z-Y-X); default home's.
    #[arg(long, value_name = "R,P,Y", allow_hyphen_values = true)]
    pub rpy_deg: Option<String>,
    /// The pose's position [m] in {B}; default home's.
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub at: Option<String>,
    /// Relative accuracy of the constant-orientation workspace's volume
    /// (tenths of a second at 1e-4).
    #[arg(long, value_name = "REL", default_value_t = 1e-4)]
    pub volume_tolerance: f64,
    /// Also the distance to the nearest parallel singularity along this
    /// direction of translation in {B} (normalized).
    #[arg(long, value_name = "DX,DY,DZ", allow_hyphen_values = true)]
    pub direction: Option<String>,
    /// Draw the workspace's slices and orientation workspace (SVG) and
    /// write workspace.json into this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `hexapod sizing`.
#[derive(Debug, Args)]
pub struct SizingArgs {
    /// A model file, or a scenario file (one with a `model` key).
    pub file: PathBuf,
    /// Half-widths of the acceleration box about zero: a_x, a_y, a_z [m/s²],
    /// α_x, α_y, α_z [rad/s²] in {B} (model files only).
    #[arg(
        long,
        value_name = "AX,AY,AZ,WX,WY,WZ",
        default_value = "5,5,5,10,10,10"
    )]
    pub acceleration: String,
    /// The platform's twist during it: v [m/s], ω [rad/s] in {B} (model files only).
    #[arg(
        long,
        value_name = "VX,VY,VZ,WX,WY,WZ",
        default_value = "0,0,0,0,0,0",
        allow_hyphen_values = true
    )]
    pub velocity: String,
    /// Half-widths of a box of twists about `--velocity`: v [m/s], ω
    /// [rad/s]; the forces are then bounded (they are quadratic in the
    /// twist) beside the largest reached at the box's corners (model files only).
    #[arg(long, value_name = "VX,VY,VZ,WX,WY,WZ")]
    pub velocity_box: Option<String>,
    /// The envelope over the workspace: the worst case at rest over a grid
    /// of N³ positions at the pose's orientation, on all cores (model files only).
    #[arg(long, value_name = "N")]
    pub envelope: Option<usize>,
    /// Draw the envelope's map (SVG) into this folder (with `--envelope`).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// The pose's orientation, roll, pitch, yaw in degrees; default home's (model files only).
    #[arg(long, value_name = "R,P,Y", allow_hyphen_values = true)]
    pub rpy_deg: Option<String>,
    /// The pose's position [m] in {B}; default home's (model files only).
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub at: Option<String>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `--jobs`: a number of workers from 1 to [`MAX_JOBS`] (each is a thread;
/// far more than the cores only slows the runs down).
fn workers(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if (1..=MAX_JOBS).contains(&n) => Ok(n),
        _ => Err(format!(
            "expected a whole number of workers from 1 to {MAX_JOBS}"
        )),
    }
}

/// The most workers `--jobs` may ask for.
pub const MAX_JOBS: usize = 256;
