//! The raw stage of a scenario file: serde structs that mirror the TOML
//! exactly. Every key is documented in `docs/scenario-format.md`.

use serde::Deserialize;
use toml::Spanned;

/// The whole scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Name of the scenario; default the file's stem.
    pub name: Option<String>,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Model file, relative to the scenario file.
    pub model: String,
    /// Simulated time [s].
    pub duration_s: f64,
    /// Seed of every random draw (sensor noise).
    #[serde(default)]
    pub seed: u64,
    /// Control rate and integration substeps.
    #[serde(default)]
    pub rates: RatesFile,
    /// The reference motion (or give `[cueing]`).
    pub trajectory: Option<TrajectoryFile>,
    /// A cueing law that makes the reference from the vehicle's motion: one
    /// `[cueing]` table, or several `[[cueing]]` (a run each), read into
    /// [`CueingFile`]s by the validation so that an error names its table.
    pub cueing: Option<toml::Value>,
    /// The controller and its gains (or give `[[controllers]]`): `kind`,
    /// `label`, `belief` and the kind's own keys, read by the controller
    /// (`hexapod_control::registry`); the span gives error lines.
    pub controller: Option<Spanned<toml::Table>>,
    /// Several controllers, each run on the same plant and reference.
    pub controllers: Option<Vec<Spanned<toml::Table>>>,
    /// Put this scenario's runs in the report's comparison of controllers.
    #[serde(default)]
    pub comparison: bool,
    /// What the controller does not know.
    #[serde(default)]
    pub plant: PlantFile,
    /// Sensors.
    #[serde(default)]
    pub sensors: SensorsFile,
    /// Initial state.
    #[serde(default)]
    pub initial: InitialFile,
    /// Limits that stop the run.
    #[serde(default)]
    pub limits: LimitsFile,
    /// The part of the run the joint-space and forward-kinematics figures measure.
    #[serde(default)]
    pub evaluation: EvaluationFile,
    /// Faults injected during the run.
    #[serde(default)]
    pub faults: Vec<FaultFile>,
    /// A supervisor between the controller and the drives.
    pub supervisor: Option<SupervisorFile>,
    /// The draws of a sweep (read by `crate::sweep`; a single run ignores it
    /// and runs the nominal plant).
    pub sweep: Option<toml::Table>,
}

/// `[[faults]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultFile {
    /// `"encoder-freeze"`, `"encoder-jump"`, `"encoder-dropout"`,
    /// `"noise-burst"`, `"drive-loss"`, `"drive-saturation"`, `"command-delay"`.
    pub kind: String,
    /// The leg, 1-based (encoder and drive faults).
    pub leg: Option<i64>,
    /// From when [s].
    pub at_s: f64,
    /// For how long [s]; default to the end.
    pub duration_s: Option<f64>,
    /// `"encoder-jump"`: the offset [m].
    pub offset_m: Option<f64>,
    /// `"noise-burst"`: the standard deviation [m].
    pub noise_m: Option<f64>,
    /// `"drive-loss"`: the share of the force delivered [-].
    pub fraction: Option<f64>,
    /// `"drive-saturation"`: the force limit [N].
    pub limit_n: Option<f64>,
    /// `"command-delay"`: the delay [s].
    pub delay_s: Option<f64>,
}

/// `[supervisor]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SupervisorFile {
    /// Soft limits inside the range [m]; default 0.02.
    pub soft_margin_m: Option<f64>,
    /// Braking deceleration [m/s²]; default 5.
    pub braking_m_s2: Option<f64>,
    /// Fastest joint [m/s].
    pub max_joint_speed_m_s: Option<f64>,
    /// Fastest command change [N/s].
    pub max_force_rate_n_s: Option<f64>,
    /// Largest following error [m].
    pub max_following_error_m: Option<f64>,
    /// Trip when forward kinematics fails; default true.
    pub watchdog: Option<bool>,
    /// `"hold"`, `"home"` or `"cut"`.
    pub reaction: String,
    /// Stiffness of hold and home [N/m].
    pub stiffness_n_m: Option<f64>,
    /// Damping of hold and home [N·s/m].
    pub damping_n_s_m: Option<f64>,
    /// Time of the ramp home [s]; default 3.
    pub home_time_s: Option<f64>,
}

/// `[evaluation]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluationFile {
    /// Start of the measured window [s]; default 0.
    pub from_s: Option<f64>,
    /// Its end (excluded) [s]; default the end of the run.
    pub to_s: Option<f64>,
}

/// `[rates]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RatesFile {
    /// Control rate [Hz]; default 1000.
    pub control_hz: Option<f64>,
    /// RK4 steps per control period; default 1.
    pub substeps: Option<i64>,
}

/// `[cueing]`: the vehicle's motion at the pilot's head and the law that
/// turns it into the platform's reference (`docs/motion-cueing.md`): the
/// keys every law shares; the rest of the table is the law's own, read by
/// the law (`hexapod_cueing::registry`).
#[derive(Debug, Clone, Deserialize)]
pub struct CueingFile {
    /// The law: `"classical washout"`, `"optimal washout"`, `"mpc"` or
    /// `"clairvoyant"`.
    pub law: String,
    /// The run's name when a scenario lists several laws; default the law.
    pub label: Option<String>,
    /// The pilot's head in {P} [m]; default the {P} origin.
    pub head_m: Option<[f64; 3]>,
    /// The law's rate [Hz]; default 100.
    pub rate_hz: Option<f64>,
    /// The vehicle's motion.
    pub signal: CueSignalFile,
}

/// `[cueing.signal]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CueSignalFile {
    /// `"step"`, `"trapezoid"`, `"sines"`, `"takeoff"`, `"coordinated-turn"`,
    /// `"lane-change"`, `"braking"` or `"csv"`.
    pub kind: String,
    /// Step: `"x"` (surge) or `"y"` (sway); default `"x"`.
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

/// `[trajectory]`: a base pose plus terms.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryFile {
    /// Base position [m]; default the model's home.
    pub base_position_m: Option<[f64; 3]>,
    /// Base Euler angles [deg]; default the model's home.
    pub base_rpy_deg: Option<[f64; 3]>,
    /// Sine terms.
    #[serde(default)]
    pub sine: Vec<SineFile>,
    /// Circle terms.
    #[serde(default)]
    pub circle: Vec<CircleFile>,
    /// Smooth steps.
    #[serde(default)]
    pub step: Vec<StepFile>,
    /// Constant offsets.
    #[serde(default)]
    pub constant: Vec<ConstantFile>,
}

/// `[[trajectory.sine]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SineFile {
    /// Amplitudes `[x, y, z, roll, pitch, yaw]` [m, m, m, rad, rad, rad].
    pub amplitude: [f64; 6],
    /// Period [s].
    pub period_s: f64,
    /// Phases [deg]; default zero.
    pub phase_deg: Option<[f64; 6]>,
    /// Start of the term's window [s] (the sine's time origin); none: always.
    pub start_s: Option<f64>,
    /// End of the window [s].
    pub end_s: Option<f64>,
    /// Quintic ramps of the amplitude at both ends of the window [s]; default 0.
    pub ramp_s: Option<f64>,
}

/// `[[trajectory.circle]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CircleFile {
    /// Radius [m].
    pub radius_m: f64,
    /// Time for one turn [s].
    pub period_s: f64,
    /// `"xy"`, `"xz"` or `"yz"`; default `"xy"`.
    pub plane: Option<String>,
    /// Angle on the circle at t = 0 [deg]; default 0.
    pub phase_deg: Option<f64>,
    /// Time at rest before the circle starts [s]; default 0.
    pub start_s: Option<f64>,
    /// Time for the rate to rise from 0 to full [s]; default 0.
    pub ramp_s: Option<f64>,
}

/// `[[trajectory.step]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepFile {
    /// Displacement `[x, y, z, roll, pitch, yaw]` [m, rad].
    pub offset: [f64; 6],
    /// Start [s].
    pub start_s: f64,
    /// Duration [s].
    pub duration_s: f64,
}

/// `[[trajectory.constant]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstantFile {
    /// Offset `[x, y, z, roll, pitch, yaw]` [m, rad].
    pub offset: [f64; 6],
}

/// `[belief]` of a controller: how the model it believes in differs from
/// the scenario's (factors, each default 1).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeliefFile {
    /// Factor on the platform's mass.
    pub mass_scale: Option<f64>,
    /// Factor on the platform's centre of mass (0: at the {P} origin).
    pub com_scale: Option<f64>,
    /// Factor on the platform's inertia about its centre of mass.
    pub inertia_scale: Option<f64>,
    /// Factor on every leg's masses and inertias (0: massless legs).
    pub legs_scale: Option<f64>,
}

/// `[plant]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantFile {
    /// Payload phases.
    #[serde(default)]
    pub payload: Vec<PayloadFile>,
    /// Friction.
    #[serde(default)]
    pub friction: PlantFrictionFile,
    /// Actuators.
    #[serde(default)]
    pub actuator: ActuatorFile,
    /// External wrenches.
    #[serde(default)]
    pub wrench: Vec<WrenchFile>,
}

/// `[[plant.payload]]`: the platform's true inertia from `at_s` on.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PayloadFile {
    /// From when [s].
    pub at_s: f64,
    /// Platform mass [kg]; default the model's.
    pub mass_kg: Option<f64>,
    /// Centre of mass in {P} [m]; default the model's.
    pub com_m: Option<[f64; 3]>,
    /// Moments of inertia about the centre of mass [kg·m²]; default the model's.
    pub inertia_kg_m2: Option<[f64; 3]>,
    /// Factor on that inertia [-]; default 1.
    pub inertia_scale: Option<f64>,
}

/// `[plant.friction]`: the plant's friction where it differs from the model's.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantFrictionFile {
    /// Coulomb force [N]; default the model's.
    pub coulomb_n: Option<f64>,
    /// Viscous coefficient [N·s/m]; default the model's.
    pub viscous_n_s_m: Option<f64>,
    /// Force at rest, the Stribeck peak [N]; default the model's.
    pub static_n: Option<f64>,
    /// Stribeck velocity [m/s]; default the model's.
    pub stribeck_velocity_m_s: Option<f64>,
    /// Sign regularization [m/s]; default the model's.
    pub smoothing_m_s: Option<f64>,
    /// Factor on every force coefficient (Coulomb, static, viscous) [-];
    /// default 1.
    pub scale: Option<f64>,
    /// Relative drift amplitude; default 0.
    pub drift_amplitude: Option<f64>,
    /// Drift period [s]; default 1.
    pub drift_period_s: Option<f64>,
}

/// `[plant.actuator]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorFile {
    /// Clamp forces to the motor's peak; default true.
    pub force_limit: Option<bool>,
    /// Drive lag [s]; default 0.
    pub lag_s: Option<f64>,
}

/// `[[plant.wrench]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WrenchFile {
    /// Start [s].
    pub start_s: f64,
    /// Duration [s].
    pub duration_s: f64,
    /// Force in {B} [N]; default zero.
    pub force_n: Option<[f64; 3]>,
    /// Moment about the {P} origin in {B} [N·m]; default zero.
    pub moment_n_m: Option<[f64; 3]>,
}

/// `[sensors]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorsFile {
    /// Encoder resolution [m]; default 0 (none).
    pub encoder_resolution_m: Option<f64>,
    /// Encoder noise standard deviation [m]; default 0.
    pub encoder_noise_m: Option<f64>,
    /// `"ideal"`, `"difference"` or `"filtered"`; default ideal.
    pub velocity: Option<String>,
    /// Cut-off of the filtered estimate [Hz]; default 100.
    pub velocity_cutoff_hz: Option<f64>,
    /// `"ideal"` or `"forward-kinematics"`; default ideal.
    pub pose: Option<String>,
}

/// `[initial]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialFile {
    /// Displacement from the reference at t = 0 `[x, y, z, roll, pitch, yaw]` [m, rad].
    pub offset: Option<[f64; 6]>,
    /// Start at rest instead of with the reference's velocity; default false.
    pub at_rest: Option<bool>,
}

/// `[limits]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsFile {
    /// Stop when the position error exceeds this [m].
    pub max_position_error_m: Option<f64>,
    /// Stop when the orientation error exceeds this [rad].
    pub max_orientation_error_rad: Option<f64>,
    /// Stop when a commanded force exceeds this [N].
    pub max_force_n: Option<f64>,
}
