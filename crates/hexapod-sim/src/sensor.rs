//! What the controller can know: encoders on the actuated joints (leg
//! lengths, slider positions) with quantisation and noise, their rates by
//! finite differences (as Kim et al. do at 1 kHz) or filtered, and the
//! platform pose by forward kinematics of the readings, the way a real
//! machine gets it, or ideal.

use hexapod_control::Measurement;

use crate::fault::Faults;
use hexapod_core::kinematics::{forward, FkError, FkOptions};
use hexapod_core::{Data, Model, Pose, TaskVector};
use nalgebra::Vector6;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;

/// How joint rates are estimated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VelocityEstimate {
    /// The true rates.
    Ideal,
    /// Backward difference of the readings over one control period.
    Difference,
    /// The backward difference through a first-order low-pass filter.
    Filtered {
        /// Cut-off frequency [Hz].
        cutoff_hz: f64,
    },
}

/// How the platform pose and twist are obtained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PoseEstimate {
    /// The true pose and twist.
    Ideal,
    /// Forward kinematics of the readings, warm-started from the last
    /// solution; the twist is `J⁻¹·q̇` with the estimated rates.
    ForwardKinematics,
}

/// The sensor settings of a scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorSpec {
    /// Encoder resolution [m]; 0 for none.
    pub resolution_m: f64,
    /// Standard deviation of white encoder noise [m]; 0 for none.
    pub noise_m: f64,
    /// Rate estimate.
    pub velocity: VelocityEstimate,
    /// Pose estimate.
    pub pose: PoseEstimate,
}

impl SensorSpec {
    /// Perfect sensors.
    pub fn ideal() -> Self {
        Self {
            resolution_m: 0.0,
            noise_m: 0.0,
            velocity: VelocityEstimate::Ideal,
            pose: PoseEstimate::Ideal,
        }
    }
}

/// The sensors with their state: random generator, last reading, filter, last pose.
#[derive(Debug)]
pub struct Sensors {
    spec: SensorSpec,
    rng: ChaCha8Rng,
    model: Model,
    data: Data,
    previous_q_m: Vector6<f64>,
    filtered_rates_m_s: Vector6<f64>,
    last_pose: Pose,
    started: bool,
    faults: Faults,
    /// This tick's readings and rates, kept also when forward kinematics of
    /// them fails.
    readings: (Vector6<f64>, Vector6<f64>),
}

impl Sensors {
    /// Sensors for `model`'s geometry, with noise drawn from `seed`.
    pub fn new(spec: SensorSpec, model: &Model, seed: u64) -> Self {
        Self::with_faults(spec, model, seed, Faults::new(&[], 1.0, seed))
    }

    /// Sensors whose encoders suffer `faults`.
    pub fn with_faults(spec: SensorSpec, model: &Model, seed: u64, faults: Faults) -> Self {
        Self {
            spec,
            rng: ChaCha8Rng::seed_from_u64(seed),
            model: model.clone(),
            data: model.make_data(),
            previous_q_m: Vector6::zeros(),
            filtered_rates_m_s: Vector6::zeros(),
            last_pose: *model.home(),
            started: false,
            faults,
            readings: (Vector6::zeros(), Vector6::zeros()),
        }
    }

    /// This tick's encoder readings [m] and rate estimates [m/s].
    pub fn readings(&self) -> &(Vector6<f64>, Vector6<f64>) {
        &self.readings
    }

    /// The last pose forward kinematics gave (or the true one, ideal).
    pub fn last_pose(&self) -> &Pose {
        &self.last_pose
    }

    fn read_encoder(&mut self, q: f64) -> f64 {
        let mut x = q;
        if self.spec.noise_m > 0.0 {
            let n: f64 = self.rng.sample(StandardNormal);
            x += self.spec.noise_m * n;
        }
        if self.spec.resolution_m > 0.0 {
            x = (x / self.spec.resolution_m).round() * self.spec.resolution_m;
        }
        x
    }

    /// A measurement of the true state, taken every `period_s` [s]. Fails only
    /// when forward kinematics of the readings does.
    pub fn measure(
        &mut self,
        true_pose: &Pose,
        true_twist: &TaskVector,
        true_q_m: &Vector6<f64>,
        true_rates_m_s: &Vector6<f64>,
        period_s: f64,
    ) -> Result<Measurement, FkError> {
        self.measure_at(
            0.0,
            true_pose,
            true_twist,
            true_q_m,
            true_rates_m_s,
            period_s,
        )
    }

    /// [`Sensors::measure`] at time `t_s` [s], when the faults act.
    pub fn measure_at(
        &mut self,
        t_s: f64,
        true_pose: &Pose,
        true_twist: &TaskVector,
        true_q_m: &Vector6<f64>,
        true_rates_m_s: &Vector6<f64>,
        period_s: f64,
    ) -> Result<Measurement, FkError> {
        let mut q_m = Vector6::from_fn(|i, _| self.read_encoder(true_q_m[i]));
        self.faults.readings(t_s, &mut q_m);
        if !self.started {
            // as if the sensors had been running: history consistent with the true rates
            self.previous_q_m = q_m - true_rates_m_s * period_s;
            self.filtered_rates_m_s = *true_rates_m_s;
            self.last_pose = *true_pose;
            self.started = true;
        }
        let difference = (q_m - self.previous_q_m) / period_s;
        self.previous_q_m = q_m;
        let rates_m_s = match self.spec.velocity {
            VelocityEstimate::Ideal => *true_rates_m_s,
            VelocityEstimate::Difference => difference,
            VelocityEstimate::Filtered { cutoff_hz } => {
                let alpha = 1.0 - (-std::f64::consts::TAU * cutoff_hz * period_s).exp();
                self.filtered_rates_m_s += (difference - self.filtered_rates_m_s) * alpha;
                self.filtered_rates_m_s
            }
        };
        self.readings = (q_m, rates_m_s);
        let (pose, twist) = match self.spec.pose {
            PoseEstimate::Ideal => (*true_pose, *true_twist),
            PoseEstimate::ForwardKinematics => {
                let sol = forward(
                    &self.model,
                    &mut self.data,
                    &q_m,
                    &self.last_pose,
                    &FkOptions::default(),
                )?;
                self.last_pose = sol.pose;
                let twist = self
                    .data
                    .jacobian
                    .lu()
                    .solve(&rates_m_s)
                    .ok_or(FkError::Singular {
                        iterations: sol.iterations,
                    })?;
                (sol.pose, twist)
            }
        };
        Ok(Measurement {
            q_m,
            qd_m_s: rates_m_s,
            pose,
            twist,
        })
    }
}
