//! The typed groups of a summary's figures beyond the ones every run has,
//! each serialised under its `summary.json` key.

use serde::Serialize;

/// What the pilot perceives on the platform and in the vehicle, every
/// step of the cueing law (head frame).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CueingSeries {
    /// Times [s].
    pub time_s: Vec<f64>,
    /// In the vehicle.
    pub vehicle: Vec<hexapod_cueing::perception::Perceived>,
    /// On the platform.
    pub platform: Vec<hexapod_cueing::perception::Perceived>,
    /// How long the law's step at each of those times took [s].
    pub law_step_time_s: Vec<f64>,
}

/// When the estimates reached their truth.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Settling {
    /// The first time every identifiable estimate was within 1 % of its truth [s].
    pub first_s: Option<f64>,
    /// From when on they all stay there to the end of the run [s].
    pub from_s_to_the_end: Option<f64>,
}

/// A payload that changes during the run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PayloadSwitch {
    /// When the plant changes [s].
    pub at_s: f64,
    /// How long after it every identifiable estimate stays within 1 % of
    /// the new truth [s]; `null` if they do not by the end.
    pub reidentified_after_s: Option<f64>,
    /// Why there is nothing to say, where there is not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<&'static str>,
}

/// Settling of a run that starts displaced from its reference.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Regulation {
    /// From when on the errors stay inside the band [s]; `null` if never.
    pub settling_time_s: Option<f64>,
    /// What the band is.
    pub settling_band: &'static str,
    /// Position error at the end [m].
    pub final_position_error_m: Option<f64>,
    /// Orientation error at the end [rad].
    pub final_orientation_error_rad: Option<f64>,
}

/// What the faults did and how the supervisor answered them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FaultsFigure {
    /// Each injected fault (and payload change), described.
    pub injected: Vec<String>,
    /// The supervisor's reaction (`hold`, `home`, `cut`), if there is one.
    pub supervisor: Option<&'static str>,
    /// Whether it tripped.
    pub tripped: bool,
    /// The least margin of any joint to its range over the run [m].
    pub min_margin_to_range_m: Option<f64>,
    /// When and why it tripped and what followed.
    #[serde(flatten)]
    pub trip: Option<TripFigures>,
}

/// A supervisor's trip and what followed it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TripFigures {
    /// When [s].
    pub tripped_at_s: f64,
    /// Why.
    pub reason: String,
    /// The largest travel of a joint after it [m].
    pub travel_after_trip_m: f64,
    /// How long after it every joint moves slower than 1 mm/s [s]; `null`
    /// if not by the end.
    pub at_rest_after_s: Option<f64>,
}

/// Tracking from the start of the first external wrench.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AfterDisturbance {
    /// When the first wrench starts [s].
    pub start_s: f64,
    /// RMS of the x error from then on [m].
    pub rms_x_error_m: Option<f64>,
    /// Largest x error from then on [m].
    pub max_x_error_m: Option<f64>,
    /// RMS of the position error from then on [m].
    pub rms_position_error_m: Option<f64>,
    /// Largest position error from then on [m].
    pub max_position_error_m: Option<f64>,
    /// Why there is nothing to say, where there is not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<&'static str>,
}

/// A cueing run judged through the vestibular model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CueingFigures {
    /// The law's name.
    pub law: String,
    /// Its rate [Hz].
    pub rate_hz: f64,
    /// The perceptions judged: errors, correlation, delay, false cues.
    #[serde(flatten)]
    pub judgement: hexapod_cueing::judge::Judgement,
    /// The largest tilt-coordination rate the law asked for [rad/s].
    pub tilt_rate_max_rad_s: f64,
    /// The closest any actuator came to its range's end [m].
    pub leg_margin_min_m: f64,
    /// The 99th percentile of the law's step times [s].
    pub solve_time_p99_s: Option<f64>,
    /// The longest step [s].
    pub solve_time_max_s: Option<f64>,
    /// Steps that gave up their own solve.
    pub fallbacks: usize,
    /// Of those, the steps the washout took.
    pub washout_steps: usize,
    /// Steps whose cue the safety layer drew toward home.
    pub safety_limited_steps: usize,
}

/// One estimated parameter beside its true value and the paper's.
#[derive(Debug, Clone, Serialize)]
pub struct ParameterReport {
    /// Its name.
    pub name: String,
    /// The plant's value at the end of the run.
    #[serde(rename = "true")]
    pub truth: Option<f64>,
    /// The controller's estimate at the end of the run.
    pub estimate: f64,
    /// The paper's value, where it gives one.
    pub paper: Option<f64>,
    /// The paper's own true value, where its experiment differs from ours.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub paper_true: Option<f64>,
    /// Unit.
    pub unit: String,
    /// The recorded signal of the estimate.
    pub column: String,
    /// Whether the data can determine it.
    pub identifiable: bool,
    /// The plot panel it shares with others, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub group: Option<String>,
    /// Share of the evaluation window's ticks on which it adapted, for laws
    /// that switch their adaptation on and off.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub adapting_fraction: Option<f64>,
}
