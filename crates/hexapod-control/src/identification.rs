//! On-line identification of the platform's payload from measured motion by
//! recursive least squares on the equations of motion in momentum form
//! (`hexapod_core::dynamics::momentum`), which need no measured acceleration.
//!
//! Between two ticks `j` and `j + 1` with the force `F_j` held, the momentum
//! balance integrated by the trapezoidal rule reads
//!
//! ```text
//! (1) (A_{j+1} − A_j)/T·θ + B̄·θ + C̄·φ − W = J̄ᵀF_j − (Πₗ,_{j+1} − Πₗ,_j)/T − Ñ̄ₗ
//! ```
//!
//! with `A·θ`, `B·θ` the platform's momentum and remainder in the unknowns
//! `θ = [m, m·c_z, Ixx_o, Iyy_o, Izz_o]` (inertia about the {P} origin — the five
//! combinations Wu & Gu's payload vector can be learned as), `C·φ` the friction
//! of all legs with `φ = [f_c, b]` (`Σᵢ Jᵢᵀ tanh(q̇ᵢ/ε)`, `Σᵢ Jᵢᵀ q̇ᵢ`), `W` a
//! constant external wrench, and the legs' momentum `Πₗ` and remainder `Ñₗ`
//! known from the model; bars are averages over the two ticks. Both sides go
//! through the same first-order low-pass filter (which keeps (1) true and
//! takes the noise of the differenced momenta out), then into recursive least
//! squares without forgetting, so that the gain `P` only shrinks: a bounded gain.
//!
//! The twist at tick `j` is the fourth-order central difference of the
//! measured poses from `j − 2` to `j + 2`: no phase lag (a filtered rate would
//! lag the forces and bias the inertias) and little loss on the fast
//! oscillations a sampled sliding law excites, at the price of running two
//! ticks behind.
//!
//! Forgetting. Without it the gain shrinks like `1/t`: after a payload change
//! at time `t₀` the estimate would need about another `t₀` to move halfway.
//! Exponential forgetting would track changes but pays for it all the time,
//! averaging the sensor noise over its memory only. Instead the identifier
//! watches its own residual — the filtered balance (1) less its prediction —
//! and, where it jumps far above its running level (the plant changed, not
//! the noise), resets the covariance to `P₀` and so learns afresh from the
//! current estimate; in between it keeps the full memory of least squares.
//! The reset waits three time constants of the filter after the jump, so that
//! what the filter still holds of the old plant is not learned anew.

use hexapod_core::dynamics::momentum;
use hexapod_core::kinematics::{inverse_position, inverse_velocity};
use hexapod_core::{Data, Model, Pose, TaskVector};
use nalgebra::{Matrix6, SMatrix, SVector, Vector6};

/// Unknowns: five payload combinations, two friction coefficients, a wrench.
pub const UNKNOWNS: usize = 13;
const PAYLOAD: [usize; 5] = [0, 3, 4, 5, 6];

/// Settings of the identification.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeastSquaresSettings {
    /// Cut-off of the low-pass filter on both sides of (1) [Hz].
    pub filter_hz: f64,
    /// Initial covariance `P₀ = p₀·E` (in the units of each unknown, squared).
    pub initial_covariance: f64,
    /// How a change of the plant is detected, or `None` for no forgetting.
    pub change_detection: Option<ChangeDetection>,
}

/// When the identifier takes its residual as a sign that the plant changed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChangeDetection {
    /// The residual's size over its running RMS that counts as a change [-].
    pub threshold: f64,
    /// Time after the start and after each reset in which no change is
    /// detected, while the estimates settle [s].
    pub holdoff_s: f64,
}

/// Time constant of the residual's running mean square [s].
const RESIDUAL_MEMORY_S: f64 = 1.0;

/// What (1) needs at one tick.
#[derive(Debug, Clone, Copy)]
struct Sample {
    a: SMatrix<f64, 6, 5>,
    b: SMatrix<f64, 6, 5>,
    c: SMatrix<f64, 6, 2>,
    pi_legs: TaskVector,
    rest_legs: TaskVector,
    jt: Matrix6<f64>,
}

/// Recursive least squares on the filtered momentum balance.
#[derive(Debug, Clone)]
pub struct MomentumLeastSquares {
    settings: LeastSquaresSettings,
    model: Model,
    data: Data,
    poses: [Option<Pose>; 5],
    forces: [TaskVector; 3],
    previous: Option<Sample>,
    filtered_regressor: SMatrix<f64, 6, UNKNOWNS>,
    filtered_target: TaskVector,
    estimate: SVector<f64, UNKNOWNS>,
    covariance: SMatrix<f64, UNKNOWNS, UNKNOWNS>,
    initial: SVector<f64, UNKNOWNS>,
    /// Running mean of the squared residual [N²].
    residual_ms: f64,
    /// Time since the start or the last reset [s].
    since_reset_s: f64,
    /// Time left until a detected change resets the covariance [s].
    reset_in_s: Option<f64>,
    /// Covariance resets so far.
    resets: usize,
}

impl MomentumLeastSquares {
    /// An identifier knowing `model`'s legs, starting from `initial` for
    /// `θ = [m, m·c_z, Ixx_o, Iyy_o, Izz_o]` (friction and wrench from zero).
    pub fn new(model: &Model, settings: LeastSquaresSettings, initial: [f64; 5]) -> Self {
        let mut x0 = SVector::<f64, UNKNOWNS>::zeros();
        for (k, v) in initial.iter().enumerate() {
            x0[k] = *v;
        }
        Self {
            settings,
            model: model.clone(),
            data: model.make_data(),
            poses: [None; 5],
            forces: [TaskVector::zeros(); 3],
            previous: None,
            filtered_regressor: SMatrix::zeros(),
            filtered_target: TaskVector::zeros(),
            estimate: x0,
            covariance: SMatrix::identity() * settings.initial_covariance,
            initial: x0,
            residual_ms: 0.0,
            since_reset_s: 0.0,
            reset_in_s: None,
            resets: 0,
        }
    }

    /// How many times a change of the plant reset the covariance.
    pub fn resets(&self) -> usize {
        self.resets
    }

    /// Start again from the initial estimates.
    pub fn reset(&mut self) {
        let (model, s, init) = (self.model.clone(), self.settings, self.initial);
        *self = Self::new(&model, s, [init[0], init[1], init[2], init[3], init[4]]);
    }

    /// The estimates `θ = [m, m·c_z, Ixx_o, Iyy_o, Izz_o]`.
    pub fn payload(&self) -> [f64; 5] {
        [
            self.estimate[0],
            self.estimate[1],
            self.estimate[2],
            self.estimate[3],
            self.estimate[4],
        ]
    }

    /// Friction `[f_c, b]` and wrench estimates.
    pub fn others(&self) -> ([f64; 2], TaskVector) {
        let e = &self.estimate;
        (
            [e[5], e[6]],
            TaskVector::new(e[7], e[8], e[9], e[10], e[11], e[12]),
        )
    }

    /// What (1) needs at `pose` with `twist`, or `None` where the model's
    /// legs cannot reach the pose.
    fn sample(&mut self, pose: &Pose, twist: &TaskVector) -> Option<Sample> {
        let model = &self.model;
        let data = &mut self.data;
        inverse_position(model, data, pose).ok()?;
        let (a10, b10) = momentum::platform_regressor(model, data, twist);
        let legs = momentum::legs(model, data, twist);
        inverse_velocity(model, data, twist);
        let mut c = SMatrix::<f64, 6, 2>::zeros();
        for (i, leg) in model.legs().iter().enumerate() {
            let qd = data.qd_m_s[i];
            // the model's regularized sign: the shape of the friction, not its size
            let sigma = leg.friction.sigma(qd);
            let row = data.jacobian.row(i).transpose();
            c.set_column(0, &(c.column(0) + row * sigma));
            c.set_column(1, &(c.column(1) + row * qd));
        }
        Some(Sample {
            a: SMatrix::<f64, 6, 5>::from_fn(|r, k| a10[(r, PAYLOAD[k])]),
            b: SMatrix::<f64, 6, 5>::from_fn(|r, k| b10[(r, PAYLOAD[k])]),
            c,
            pi_legs: legs.momentum,
            rest_legs: legs.rest,
            jt: data.jacobian.transpose(),
        })
    }

    /// Feed the measured pose of this tick and the force commanded for the
    /// coming period; `period_s` is the control period [s]. Allocates nothing.
    pub fn update(&mut self, pose: &Pose, command_n: &TaskVector, period_s: f64) {
        let t = period_s;
        self.poses = [
            self.poses[1],
            self.poses[2],
            self.poses[3],
            self.poses[4],
            Some(*pose),
        ];
        let held = self.forces[0];
        self.forces = [self.forces[1], self.forces[2], *command_n];
        let [Some(p0), Some(p1), Some(mid), Some(p3), Some(p4)] = self.poses else {
            return;
        };

        // the twist at the middle pose by the fourth-order central difference
        // (x₋₂ − 8x₋₁ + 8x₁ − x₂)/12T, displacements taken from the middle pose
        let disp = |p: &Pose| mid.displacement_to(p);
        let twist = (disp(&p0) - disp(&p1) * 8.0 + disp(&p3) * 8.0 - disp(&p4)) / (12.0 * t);
        let Some(now) = self.sample(&mid, &twist) else {
            return;
        };
        let Some(prev) = self.previous.replace(now) else {
            return;
        };

        // eq. (1) between the previous middle tick and this one, under `held`
        let mut row = SMatrix::<f64, 6, UNKNOWNS>::zeros();
        row.fixed_view_mut::<6, 5>(0, 0)
            .copy_from(&((now.a - prev.a) / t + (now.b + prev.b) * 0.5));
        row.fixed_view_mut::<6, 2>(0, 5)
            .copy_from(&((now.c + prev.c) * 0.5));
        row.fixed_view_mut::<6, 6>(0, 7)
            .copy_from(&(-Matrix6::identity()));
        let target = (now.jt + prev.jt) * 0.5 * held
            - (now.pi_legs - prev.pi_legs) / t
            - (now.rest_legs + prev.rest_legs) * 0.5;

        // the same low-pass filter on both sides
        let c = 1.0 - (-std::f64::consts::TAU * self.settings.filter_hz * t).exp();
        self.filtered_regressor += (row - self.filtered_regressor) * c;
        self.filtered_target += (target - self.filtered_target) * c;

        // a change of the plant: the residual far above its running level
        let residual =
            (self.filtered_target - self.filtered_regressor * self.estimate).norm_squared();
        self.since_reset_s += t;
        if let Some(change) = self.settings.change_detection {
            let settled = self.since_reset_s > change.holdoff_s && self.reset_in_s.is_none();
            if settled && residual > change.threshold.powi(2) * self.residual_ms {
                // once the filter has forgotten the old plant
                let tau = 1.0 / (std::f64::consts::TAU * self.settings.filter_hz);
                self.reset_in_s = Some(3.0 * tau);
            }
            if let Some(left) = self.reset_in_s.as_mut() {
                *left -= t;
                if *left <= 0.0 {
                    self.covariance = SMatrix::identity() * self.settings.initial_covariance;
                    self.since_reset_s = 0.0;
                    self.reset_in_s = None;
                    self.resets += 1;
                }
            }
        }
        let w = t / RESIDUAL_MEMORY_S;
        self.residual_ms += (residual - self.residual_ms) * w.min(1.0);

        // recursive least squares, no forgetting between resets
        let psi = &self.filtered_regressor;
        let p = &self.covariance;
        let ps = p * psi.transpose();
        let s = psi * ps + Matrix6::identity();
        let Some(chol) = s.cholesky() else { return };
        let gain = ps * chol.inverse();
        let innovation = self.filtered_target - psi * self.estimate;
        self.estimate += gain * innovation;
        self.covariance -= gain * ps.transpose();
        // keep P symmetric against round-off
        self.covariance = (self.covariance + self.covariance.transpose()) * 0.5;
    }
}

/// `θ = [m, m·c_z, Ixx_o, Iyy_o, Izz_o]` in Wu & Gu's form
/// `[m, Ixx, Iyy, Izz, m·r_z, m·r_z²]` (inertia about the centre of mass).
pub fn wu_gu_form(theta: &[f64; 5]) -> Vector6<f64> {
    let [m, h, ixx_o, iyy_o, izz_o] = *theta;
    let h2 = if m.abs() > 1e-9 { h * h / m } else { 0.0 };
    Vector6::new(m, ixx_o - h2, iyy_o - h2, izz_o, h, h2)
}
