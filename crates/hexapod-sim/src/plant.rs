//! The plant: the mechanism as it really is, with what the controller does not
//! know — true inertial parameters that may change during a run (a payload
//! step), friction that differs and varies, actuator limits and lag, and
//! external wrenches.

use hexapod_core::dynamics::{self, DynamicsError, FrictionMode};
use hexapod_core::kinematics::inverse_position;
use hexapod_core::{Data, IkError, Model, Pose, TaskVector};
use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector6};

use crate::actuator::ActuatorModel;
use crate::friction::PlantFriction;

/// A wrench on the platform over a time window, `[start, start + duration)`.
#[derive(Debug, Clone, PartialEq)]
pub struct WrenchEvent {
    /// When it starts [s].
    pub start_s: f64,
    /// How long it lasts [s].
    pub duration_s: f64,
    /// `[force; moment about the {P} origin]` in {B} [N, N·m].
    pub wrench: TaskVector,
}

/// The continuous state of the plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantState {
    /// Platform pose.
    pub pose: Pose,
    /// Platform twist `[v; ω]` in {B} [m/s, rad/s].
    pub twist: TaskVector,
    /// Forces the drives deliver [N] (they lag the command when a lag is set).
    pub drive_n: Vector6<f64>,
}

/// Time derivative of a [`PlantState`].
#[derive(Debug, Clone, Copy)]
pub struct PlantRate {
    /// Velocity of the {P} origin [m/s].
    pub position: Vector3<f64>,
    /// Derivative of the orientation quaternion `½·[0, ω] ⊗ q` [1/s].
    pub rotation: Quaternion<f64>,
    /// Task-space acceleration `[a; α]` [m/s², rad/s²].
    pub twist: TaskVector,
    /// Rate of the drive forces [N/s].
    pub drive: Vector6<f64>,
}

impl PlantState {
    /// `self + h·rate`, with the quaternion renormalized.
    #[inline]
    pub fn advanced(&self, rate: &PlantRate, h: f64) -> Self {
        let q = self.pose.rotation.into_inner() + rate.rotation * h;
        Self {
            pose: Pose {
                position_m: self.pose.position_m + rate.position * h,
                rotation: UnitQuaternion::new_normalize(q),
            },
            twist: self.twist + rate.twist * h,
            drive_n: self.drive_n + rate.drive * h,
        }
    }
}

/// The plant: one true model per payload phase, with its scratch.
#[derive(Debug, Clone)]
pub struct Plant {
    phases: Vec<(f64, Model, Data)>,
    current: usize,
    /// The pose and twist whose position and velocity kinematics the
    /// current phase's `Data` holds, with the joint rates they gave: the
    /// state the last substep ended on is the next step's first stage, so
    /// its kinematics are not computed twice.
    kinematics_of: Option<(Pose, TaskVector, Vector6<f64>)>,
    /// Friction law.
    pub friction: PlantFriction,
    /// Actuator limits and lag.
    pub actuator: ActuatorModel,
    /// External wrenches.
    pub wrenches: Vec<WrenchEvent>,
}

impl Plant {
    /// A plant whose true model is `phases[k].1` from time `phases[k].0` [s] on
    /// (the first from the start of the run).
    pub fn new(
        phases: Vec<(f64, Model)>,
        friction: PlantFriction,
        actuator: ActuatorModel,
        wrenches: Vec<WrenchEvent>,
    ) -> Self {
        let phases = phases
            .into_iter()
            .map(|(t, m)| {
                let d = m.make_data();
                (t, m, d)
            })
            .collect();
        Self {
            phases,
            current: 0,
            kinematics_of: None,
            friction,
            actuator,
            wrenches,
        }
    }

    /// The true model now.
    pub fn model(&self) -> &Model {
        &self.phases[self.current].1
    }

    /// Move to the payload phase in force at `t_s` [s]; returns whether the
    /// phase changed (its kinematics must then be computed afresh).
    pub fn advance_to(&mut self, t_s: f64) -> bool {
        let before = self.current;
        while self.current + 1 < self.phases.len() && self.phases[self.current + 1].0 <= t_s {
            self.current += 1;
        }
        if self.current != before {
            self.kinematics_of = None;
        }
        self.current != before
    }

    /// The Jacobian of the state last given to [`Plant::joints`].
    pub fn jacobian(&self) -> &nalgebra::Matrix6<f64> {
        &self.phases[self.current].2.jacobian
    }

    /// Restart from the first phase.
    pub fn reset(&mut self) {
        self.current = 0;
        self.kinematics_of = None;
    }

    /// The external wrench at `t_s` [s] [N, N·m].
    #[inline]
    pub fn wrench(&self, t_s: f64) -> TaskVector {
        self.wrenches
            .iter()
            .filter(|w| t_s >= w.start_s && t_s < w.start_s + w.duration_s)
            .fold(TaskVector::zeros(), |acc, w| acc + w.wrench)
    }

    /// The state's rate at `t_s` [s] with the drive target `target_n` [N]
    /// (the clamped command) and the external wrench `wrench`; fails where a
    /// leg cannot reach the state's pose.
    pub fn rate(
        &mut self,
        state: &PlantState,
        t_s: f64,
        target_n: &Vector6<f64>,
        wrench: &TaskVector,
    ) -> Result<PlantRate, DynamicsError> {
        let lag = self.actuator.lag_s > 0.0;
        let (_, model, data) = &mut self.phases[self.current];
        let drive = if lag { state.drive_n } else { *target_n };

        // joint rates (kept from `joints` when it was given this state),
        // then friction, then the accelerations
        let rates = match self.kinematics_of {
            Some((pose, twist, rates)) if pose == state.pose && twist == state.twist => rates,
            _ => {
                self.kinematics_of = None;
                inverse_position(model, data, &state.pose)?;
                *hexapod_core::kinematics::inverse_velocity(model, data, &state.twist)
            }
        };
        let net = drive - self.friction.forces_n(&rates, t_s);
        // the accelerations leave the position and velocity kinematics as
        // they are; the next stage's state is another
        let acc = *dynamics::forward_at_current_pose(
            model,
            data,
            &state.twist,
            &net,
            wrench,
            FrictionMode::Excluded,
        )?;

        let w = state.twist;
        let omega = Quaternion::new(0.0, w[3], w[4], w[5]);
        Ok(PlantRate {
            position: Vector3::new(w[0], w[1], w[2]),
            rotation: omega * state.pose.rotation.into_inner() * 0.5,
            twist: acc,
            drive: self.actuator.drive_rate(target_n, &state.drive_n),
        })
    }

    /// True actuated coordinates and rates of `state` [m, m/s], or the leg
    /// that cannot reach its pose.
    pub fn joints(&mut self, state: &PlantState) -> Result<(Vector6<f64>, Vector6<f64>), IkError> {
        let (_, model, data) = &mut self.phases[self.current];
        self.kinematics_of = None;
        let q = *inverse_position(model, data, &state.pose)?;
        let qd = *hexapod_core::kinematics::inverse_velocity(model, data, &state.twist);
        self.kinematics_of = Some((state.pose, state.twist, qd));
        Ok((q, qd))
    }

    /// Kinetic plus potential energy of `state` [J], or the leg that cannot
    /// reach its pose.
    pub fn energy_j(&mut self, state: &PlantState) -> Result<f64, IkError> {
        self.kinematics_of = None;
        let (_, model, data) = &mut self.phases[self.current];
        inverse_position(model, data, &state.pose)?;
        Ok(dynamics::kinetic_energy(model, data, &state.twist)
            + dynamics::potential_energy(model, data))
    }
}
