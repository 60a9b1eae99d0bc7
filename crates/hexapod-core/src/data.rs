//! [`Data`]: every per-call result and scratch buffer, fixed-size.
//!
//! A `Data` is made once by [`Model::make_data`] and passed to every
//! computation as `(&Model, &mut Data, …)`. Functions overwrite the fields they
//! document and read the fields of earlier stages (position → velocity →
//! acceleration kinematics for the same pose). Nothing here allocates.

use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3, Vector6};

use crate::dynamics::regressor::PARAMETERS;
use crate::model::{Model, LEGS};
use crate::pose::Pose;

/// Kinematic quantities of one leg, in {B}.
#[derive(Debug, Clone, Copy, Default)]
pub struct LegData {
    /// Platform joint in {P} rotated into {B}, `R·pᵢ` [m].
    pub arm_b_m: Vector3<f64>,
    /// Platform joint centre `aᵢ = p + R·pᵢ` in {B} [m].
    pub joint_b_m: Vector3<f64>,
    /// Velocity of the platform joint centre [m/s].
    pub joint_velocity_b_m_s: Vector3<f64>,
    /// Acceleration of the platform joint centre [m/s²].
    pub joint_acceleration_b_m_s2: Vector3<f64>,
    /// The leg's link vector from its lower joint to the platform joint [m].
    pub link_b_m: Vector3<f64>,
    /// Length of the link vector [m].
    pub link_length_m: f64,
    /// Its reciprocal [1/m], so that the hot paths multiply instead of divide.
    pub inverse_link_length_1_m: f64,
    /// Unit vector along the link, towards the platform [-].
    pub axis_b: Vector3<f64>,
    /// Time derivative of the unit vector [1/s].
    pub axis_rate_b: Vector3<f64>,
    /// Second time derivative of the unit vector [1/s²].
    pub axis_acceleration_b: Vector3<f64>,
    /// Gradient of the actuator coordinate with respect to the platform joint
    /// position, `∂q/∂aᵢ` [-]; for a UPS leg it is the unit vector.
    pub gradient_b: Vector3<f64>,
}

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
    /// Actuator coordinates (leg lengths for UPS legs) [m], one per leg.
    pub lengths_m: Vector6<f64>,
    /// Actuator rates [m/s], one per leg.
    pub rates_m_s: Vector6<f64>,
    /// Actuator accelerations [m/s²], one per leg.
    pub accelerations_m_s2: Vector6<f64>,
    /// Jacobian from the platform twist `[v; ω]` to actuator rates [-, m], 6×6.
    pub jacobian: Matrix6<f64>,
    /// Task-space mass matrix `M(x)` [kg, kg·m, kg·m²], 6×6.
    pub mass_matrix: Matrix6<f64>,
    /// Generalized force `M·ẍ + h` that the motion needs, friction and
    /// external wrench excluded [N, N·m], `[force; moment]`.
    pub generalized_force: Vector6<f64>,
    /// Bias `h(x, ẋ)`: Coriolis, centrifugal and gravity terms [N, N·m].
    pub bias: Vector6<f64>,
    /// Actuator forces [N], one per leg, positive extending.
    pub leg_forces_n: Vector6<f64>,
    /// Friction forces [N], one per leg, positive when the leg extends.
    pub friction_forces_n: Vector6<f64>,
    /// Task-space acceleration `[a; α]` [m/s², rad/s²].
    pub acceleration: Vector6<f64>,
    /// Regressor `Y(x, ẋ, ẍ)`, 6 × [`PARAMETERS`]; layout in `dynamics::regressor`.
    pub regressor: SMatrix<f64, 6, PARAMETERS>,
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
            lengths_m: Vector6::zeros(),
            rates_m_s: Vector6::zeros(),
            accelerations_m_s2: Vector6::zeros(),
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
