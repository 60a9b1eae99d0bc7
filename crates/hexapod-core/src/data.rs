//! [`Data`]: every per-call result and scratch buffer, fixed-size.
//!
//! A `Data` is made once by `Model::make_data` and passed to every
//! computation as `(&Model, &mut Data, …)`. Functions overwrite the fields they
//! document and read the fields of earlier stages (position → velocity →
//! acceleration kinematics for the same pose). Nothing here allocates.

use nalgebra::{Matrix3, Matrix6, SMatrix, Vector6};

use crate::leg::LegData;
use crate::model::{Model, LEGS, MAX_PARAMETERS};
use crate::pose::Pose;

/// Scratch and results for one [`Model`].
#[derive(Debug, Clone)]
pub struct Data {
    model_id: u64,
    /// Pose of the last position kinematics.
    pub pose: Pose,
    /// Rotation matrix `r_bp` of that pose.
    pub rotation_bp: Matrix3<f64>,
    /// Per-leg kinematics, leg 1 first.
    pub legs: [LegData; LEGS],
    /// Actuated coordinates `q` (leg lengths for UPS, slider positions for
    /// PUS) [m], one per leg.
    pub q_m: Vector6<f64>,
    /// Their rates `q̇` [m/s], one per leg.
    pub qd_m_s: Vector6<f64>,
    /// Their accelerations `q̈` [m/s²], one per leg.
    pub qdd_m_s2: Vector6<f64>,
    /// Jacobian from the platform twist `[v; ω]` to `q̇` [-, m], 6×6.
    pub jacobian: Matrix6<f64>,
    /// Task-space mass matrix `M(x)` [kg, kg·m, kg·m²], 6×6.
    pub mass_matrix: Matrix6<f64>,
    /// Generalized force `M·ẍ + h` that the motion needs, friction and
    /// external wrench excluded [N, N·m], `[force; moment]`.
    pub generalized_force: Vector6<f64>,
    /// Bias `h(x, ẋ)`: Coriolis, centrifugal and gravity terms [N, N·m].
    pub bias: Vector6<f64>,
    /// Actuator forces [N], one per leg, positive when they push `q` up.
    pub leg_forces_n: Vector6<f64>,
    /// Friction forces [N], one per leg, positive when `q` grows.
    pub friction_forces_n: Vector6<f64>,
    /// Task-space acceleration `[a; α]` [m/s², rad/s²].
    pub acceleration: Vector6<f64>,
    /// Regressor `Y(x, ẋ, ẍ)`, 6 × [`MAX_PARAMETERS`]; layout in
    /// `model::layout` (columns past the model's count are zero).
    pub regressor: SMatrix<f64, 6, MAX_PARAMETERS>,
    /// Newton iterations of the last forward kinematics [-].
    pub fk_iterations: usize,
}

impl Data {
    /// Fresh data for `model`, at its home pose (kinematics not yet computed).
    pub fn new(model: &Model) -> Self {
        Self {
            model_id: model.id(),
            pose: *model.home(),
            rotation_bp: model.home().rotation_matrix(),
            legs: [LegData::default(); LEGS],
            q_m: Vector6::zeros(),
            qd_m_s: Vector6::zeros(),
            qdd_m_s2: Vector6::zeros(),
            jacobian: Matrix6::zeros(),
            mass_matrix: Matrix6::zeros(),
            generalized_force: Vector6::zeros(),
            bias: Vector6::zeros(),
            leg_forces_n: Vector6::zeros(),
            friction_forces_n: Vector6::zeros(),
            acceleration: Vector6::zeros(),
            regressor: SMatrix::zeros(),
            fk_iterations: 0,
        }
    }

    /// Whether this data was made for `model`; hot functions `debug_assert!` it.
    #[inline]
    pub fn belongs_to(&self, model: &Model) -> bool {
        self.model_id == model.id()
    }
}

impl Model {
    /// Allocate the scratch and results that every computation on this model needs.
    pub fn make_data(&self) -> Data {
        Data::new(self)
    }
}
