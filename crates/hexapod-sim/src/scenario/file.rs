//! The raw stage of a scenario file: serde structs that mirror the TOML
//! exactly. Every key is documented in `docs/scenario-format.md`.

use serde::Deserialize;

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
    /// The reference motion.
    pub trajectory: TrajectoryFile,
    /// The controller and its gains (or give `[[controllers]]`).
    pub controller: Option<ControllerFile>,
    /// Several controllers, each run on the same plant and reference.
    pub controllers: Option<Vec<ControllerFile>>,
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

/// `[controller]`: `kind` selects the law; the other keys are its gains.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerFile {
    /// `"joint-pd"` or `"computed-torque"`.
    pub kind: String,
    /// Name of this run in outputs; default the controller's own name.
    pub label: Option<String>,
    /// joint-pd: stiffness [N/m].
    pub stiffness_n_m: Option<f64>,
    /// joint-pd: damping [N·s/m].
    pub damping_n_s_m: Option<f64>,
    /// joint-pd: add gravity compensation; default true.
    pub gravity_compensation: Option<bool>,
    /// computed-torque: closed-loop natural frequency [Hz].
    pub natural_frequency_hz: Option<f64>,
    /// computed-torque: damping ratio; default 1.
    pub damping_ratio: Option<f64>,
    /// computed-torque: evaluate at the middle of the hold; default true.
    pub hold_compensation: Option<bool>,
    /// computed-torque: compensate the model's friction; default true.
    pub friction_compensation: Option<bool>,
    /// direct-sliding-mode, adaptive-sliding: `Λ = λ·E₆` [1/s].
    pub lambda_per_s: Option<f64>,
    /// direct-sliding-mode: `K_d` [m/s², rad/s²].
    pub switching_gain: Option<f64>,
    /// direct-sliding-mode: `"sign"` or `"sat"`.
    pub switching: Option<String>,
    /// direct-sliding-mode (with sat), adaptive-sliding: the layer `δ` or `Φ`.
    pub boundary_layer: Option<f64>,
    /// adaptive-sliding: bound on the friction error `p̃_r` [N].
    pub friction_bound_n: Option<f64>,
    /// adaptive-sliding: bound on the disturbance `D̃`.
    pub disturbance_bound: Option<f64>,
    /// adaptive-sliding: reaching speed `η`.
    pub reaching: Option<f64>,
    /// adaptive-sliding: `K_D`.
    pub damping: Option<f64>,
    /// adaptive-sliding: `Γ`.
    pub adaptation_gain: Option<f64>,
    /// adaptive-sliding: σ-modification.
    pub sigma: Option<f64>,
    /// adaptive-sliding: include the sliding term `F_s`; default true.
    pub robust: Option<bool>,
    /// adaptive-sliding: `K_D` during the initial identification.
    pub identification_damping: Option<f64>,
    /// adaptive-sliding: how long the initial identification lasts [s].
    pub identification_duration_s: Option<f64>,
    /// adaptive-sliding: `p̂_a0 = [m, Ixx, Iyy, Izz, m·r_z, m·r_z²]`; default zero.
    pub initial_estimates: Option<[f64; 6]>,
    /// adaptive-sliding: `"paper"` (11) or `"least-squares"` (ours); default paper.
    pub adaptation: Option<String>,
    /// adaptive-sliding with least squares: filter cut-off [Hz]; default 2.
    pub identification_filter_hz: Option<f64>,
    /// adaptive-sliding with least squares: initial covariance; default 1e4.
    pub initial_covariance: Option<f64>,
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
