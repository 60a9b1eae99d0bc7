//! The `Controller` trait: what every controller of hexapod implements, what
//! it is given at each control tick, and what it tells the simulator and the
//! report about itself — its signals, its parameter estimates beside their
//! truth and the paper's value, and summary figures of its own.

use hexapod_core::kinematics::inverse;
use hexapod_core::math::so3::EulerSingularity;
use hexapod_core::pose::motion_from_coordinates;
use hexapod_core::{Data, DynamicsError, IkError, Model, Pose, TaskVector};
use nalgebra::Vector6;
use serde::Serialize;

/// Why a controller gave no forces at a tick: its model of the mechanism
/// has none to give at the measured state.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// The controller's dynamics failed (a leg cannot reach the measured
    /// pose, or `Jᵀ` is singular there).
    #[error("{0}")]
    Dynamics(#[from] DynamicsError),
    /// A leg of the controller's model cannot reach the measured pose.
    #[error("no inverse kinematics at the measured pose: {0}")]
    Kinematics(#[from] IkError),
    /// A law in Euler-angle coordinates met their singularity.
    #[error("{0}")]
    EulerSingularity(#[from] EulerSingularity),
}

/// What the sensors tell the controller at a tick (all in {B}).
#[derive(Debug, Clone, Copy)]
pub struct Measurement {
    /// Measured actuated coordinates `q` (leg lengths, slider positions) [m].
    pub q_m: Vector6<f64>,
    /// Their estimated rates `q̇` [m/s].
    pub qd_m_s: Vector6<f64>,
    /// Platform pose, measured or from forward kinematics of `q`.
    pub pose: Pose,
    /// Platform twist `[v; ω]` [m/s, rad/s].
    pub twist: TaskVector,
}

/// The reference motion at one instant, in task space and, through the
/// inverse kinematics of the controller's model, in joint space.
#[derive(Debug, Clone, Copy)]
pub struct Reference {
    /// Time of this reference [s].
    pub time_s: f64,
    /// Pose coordinates `[x, y, z, roll, pitch, yaw]` [m, rad] (Z-Y-X Euler angles).
    pub coordinates: Vector6<f64>,
    /// Their time derivatives [m/s, rad/s].
    pub coordinate_rates: Vector6<f64>,
    /// Their second derivatives [m/s², rad/s²].
    pub coordinate_accelerations: Vector6<f64>,
    /// The pose.
    pub pose: Pose,
    /// Twist `[v; ω]` in {B} [m/s, rad/s].
    pub twist: TaskVector,
    /// Its derivative `[a; α]` in {B} [m/s², rad/s²].
    pub accel: TaskVector,
    /// Actuated coordinates `q` [m].
    pub q_m: Vector6<f64>,
    /// Their rates `q̇` [m/s].
    pub qd_m_s: Vector6<f64>,
    /// Their accelerations `q̈` [m/s²].
    pub qdd_m_s2: Vector6<f64>,
}

impl Reference {
    /// The task-space part alone of [`Reference::from_coordinates`], its
    /// joint-space fields NaN, so that a controller that reads them by
    /// mistake stops the run at the loop's check of its output.
    pub fn task_space(
        time_s: f64,
        x: &Vector6<f64>,
        xd: &Vector6<f64>,
        xdd: &Vector6<f64>,
    ) -> Self {
        let (pose, twist, accel) = motion_from_coordinates(x, xd, xdd);
        let nan = Vector6::repeat(f64::NAN);
        Self {
            time_s,
            coordinates: *x,
            coordinate_rates: *xd,
            coordinate_accelerations: *xdd,
            pose,
            twist,
            accel,
            q_m: nan,
            qd_m_s: nan,
            qdd_m_s2: nan,
        }
    }

    /// The reference for pose coordinates `x = [p; rpy]` and their first two
    /// derivatives: `ω = E(rpy)·rpy'`, `α = E·rpy'' + Ė·rpy'` (`math::so3`), then
    /// inverse kinematics on `model` for the joint-space part; fails where a
    /// leg cannot reach the pose. Allocates nothing.
    pub fn from_coordinates(
        model: &Model,
        data: &mut Data,
        time_s: f64,
        x: &Vector6<f64>,
        xd: &Vector6<f64>,
        xdd: &Vector6<f64>,
    ) -> Result<Self, IkError> {
        let mut r = Self::task_space(time_s, x, xd, xdd);
        inverse(model, data, &r.pose, &r.twist, &r.accel)?;
        r.q_m = data.q_m;
        r.qd_m_s = data.qd_m_s;
        r.qdd_m_s2 = data.qdd_m_s2;
        Ok(r)
    }

    /// A reference at rest at `pose` (regulation).
    pub fn at_rest(
        model: &Model,
        data: &mut Data,
        time_s: f64,
        pose: &Pose,
    ) -> Result<Self, IkError> {
        Self::from_coordinates(
            model,
            data,
            time_s,
            &pose.coordinates(),
            &Vector6::zeros(),
            &Vector6::zeros(),
        )
    }
}

/// How much of the reference at the middle of the hold a controller reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MidReference {
    /// None of it: the loop gives the reference now in its place.
    None,
    /// Its task-space part (pose, twist, acceleration); the joint-space
    /// fields are NaN.
    TaskSpace,
    /// All of it, joint space by inverse kinematics included.
    Full,
}

/// Everything a controller is given at one tick.
#[derive(Debug, Clone, Copy)]
pub struct ControlInput<'a> {
    /// Time of the tick [s].
    pub time_s: f64,
    /// Control period: the output is held this long [s].
    pub period_s: f64,
    /// What the sensors say now.
    pub measured: &'a Measurement,
    /// The reference now.
    pub reference: &'a Reference,
    /// The reference half a period ahead, the middle of the hold.
    pub reference_mid: &'a Reference,
    /// The reference [`Controller::lookahead_s`] ahead (the reference itself
    /// for controllers that look no further).
    pub reference_ahead: &'a Reference,
}

/// One parameter a controller estimates, as the summary and the report show it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    /// Its name (`m`, `Ixx`, `m_s`, `b1`, …).
    pub name: String,
    /// Its unit (`kg`, `kg·m²`, `N`, …).
    pub unit: String,
    /// The recorded signal that holds the estimate over time.
    pub column: String,
    /// Its true value on the plant model asked about, where there is one.
    #[serde(rename = "true")]
    pub truth: Option<f64>,
    /// The value the paper reports, where it gives one.
    pub paper: Option<f64>,
    /// The true value of the paper's own experiment, where it differs from
    /// ours (its error is then against this one).
    pub paper_true: Option<f64>,
    /// Whether the data can determine it (an unidentifiable combination is
    /// shown, not scored).
    pub identifiable: bool,
    /// Estimates of one group (one parameter on six axes) share a plot panel;
    /// `None` gives the estimate a panel of its own.
    pub group: Option<String>,
    /// The recorded signal that is 1 on the ticks the estimate adapted and 0
    /// on the others, where the law switches its adaptation on and off.
    pub adapting_column: Option<String>,
}

/// What a finished run offers a controller's summary figures.
pub trait RunRecord {
    /// The values of a recorded column, one per control tick, or `None`.
    fn column(&self, name: &str) -> Option<Vec<f64>>;
    /// The values of joint column `c` of leg `leg` (1-based), named with
    /// the unit of the plant's legs' coordinate.
    fn joint(&self, c: hexapod_core::JointColumn, leg: usize) -> Option<Vec<f64>> {
        let unit = self.plant_at(0.0).legs()[0].kind.coordinate_unit();
        self.column(&c.name(leg, unit))
    }
    /// The control period [s].
    fn period_s(&self) -> f64;
    /// The simulated time covered [s].
    fn duration_s(&self) -> f64;
    /// The reference in pose coordinates at `t_s` [s]: `(x, ẋ, ẍ)`.
    fn reference(&self, t_s: f64) -> (Vector6<f64>, Vector6<f64>, Vector6<f64>);
    /// The plant's true model at `t_s` [s].
    fn plant_at(&self, t_s: f64) -> &Model;
    /// The time constant of the plant's drives [s] (0 for none).
    fn drive_lag_s(&self) -> f64;
    /// The part of the run `[from, to)` [s] the scenario's figures measure.
    fn window_s(&self) -> (f64, f64) {
        (0.0, self.duration_s())
    }
}

/// A controller: immutable gains from the scenario, its own state, six forces
/// per tick. `step` must not allocate.
pub trait Controller: Send {
    /// The method's name, for summaries and plots.
    fn name(&self) -> &str;
    /// Forget all state (integrals, estimates, filters) and start afresh.
    fn reset(&mut self);
    /// The actuator forces [N] (positive pushing `q` up) to hold over the next
    /// period, or why the controller's model has none at this state.
    fn step(&mut self, input: &ControlInput) -> Result<TaskVector, ControlError>;
    /// Names of the internal signals this controller exposes for recording,
    /// with units (`s_x_m_s`, `m_hat_kg`, …). Called once, before the run.
    fn signal_names(&self) -> Vec<String> {
        Vec::new()
    }
    /// Write the current internal signals into `out`, in the order of
    /// [`Controller::signal_names`]. Called after every `step`.
    fn signals(&self, out: &mut [f64]) {
        let _ = out;
    }
    /// The parameters this controller estimates (each recorded as one of its
    /// signals), with their truth on `plant`, the true model of a moment.
    fn estimates(&self, plant: &Model) -> Vec<Estimate> {
        let _ = plant;
        Vec::new()
    }
    /// What the controller reads of [`ControlInput::reference_mid`], the
    /// reference at the middle of the hold: the loop computes only that
    /// (asked once, before the run). By default all of it.
    fn mid_reference(&self) -> MidReference {
        MidReference::Full
    }
    /// How far ahead of the tick the controller wants the reference as
    /// [`ControlInput::reference_ahead`] [s] (a feed-forward that has to
    /// lead a lagging drive); 0 for none. Asked once, before the run.
    fn lookahead_s(&self) -> f64 {
        0.0
    }
    /// Summary figures of its own, computed from the finished run: named
    /// JSON values that `summary.json` and the report show as they are.
    fn figures(&self, run: &dyn RunRecord) -> Vec<(String, serde_json::Value)> {
        let _ = run;
        Vec::new()
    }
}

/// The pose error `[p_d − p; log(R_d·Rᵀ)]` in {B} [m, rad]: the displacement
/// that takes `actual` to `desired` (rotation on the {B} side).
#[inline]
pub fn pose_error(desired: &Pose, actual: &Pose) -> TaskVector {
    actual.displacement_to(desired)
}
