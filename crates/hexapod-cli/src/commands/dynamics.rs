//! `hexapod dynamics forward|inverse MODEL`: task-space dynamics, one JSON line
//! per state.

use anyhow::Result;
use hexapod_core::dynamics::{self, FrictionMode};
use hexapod_core::TaskVector;
use serde::{Deserialize, Serialize};

use crate::args::DynamicsArgs;
use crate::input::{finite, pose_in_range, task, PoseIn};
use crate::{jsonl, Outcome};

/// The platform state and loads shared by both directions.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StateIn {
    #[serde(flatten)]
    pose: PoseIn,
    /// Velocity of the {P} origin in {B} [m/s]; default zero.
    #[serde(default)]
    velocity: [f64; 3],
    /// Angular velocity of {P} in {B} [rad/s]; default zero.
    #[serde(default)]
    angular_velocity: [f64; 3],
    /// External force on the platform in {B} [N]; default zero.
    #[serde(default)]
    external_force: [f64; 3],
    /// External moment about the {P} origin in {B} [N·m]; default zero.
    #[serde(default)]
    external_moment: [f64; 3],
}

#[derive(Deserialize)]
struct ForwardIn {
    #[serde(flatten)]
    state: StateIn,
    /// Actuator forces [N], positive pushing `q` up (extending a leg,
    /// moving a slider along its rail).
    forces: [f64; 6],
}

#[derive(Deserialize)]
struct InverseIn {
    #[serde(flatten)]
    state: StateIn,
    /// Acceleration of the {P} origin in {B} [m/s²].
    linear_acceleration: [f64; 3],
    /// Angular acceleration of {P} in {B} [rad/s²].
    angular_acceleration: [f64; 3],
}

#[derive(Serialize)]
struct ForwardOut {
    linear_acceleration: [f64; 3],
    angular_acceleration: [f64; 3],
}

#[derive(Serialize)]
struct InverseOut {
    forces: [f64; 6],
}

fn friction(args: &DynamicsArgs) -> FrictionMode {
    if args.no_friction {
        FrictionMode::Excluded
    } else {
        FrictionMode::Included
    }
}

impl StateIn {
    fn twist_and_wrench(&self) -> Result<(TaskVector, TaskVector)> {
        finite("velocity", &self.velocity)?;
        finite("angular_velocity", &self.angular_velocity)?;
        finite("external_force", &self.external_force)?;
        finite("external_moment", &self.external_moment)?;
        Ok((
            task(&self.velocity, &self.angular_velocity),
            task(&self.external_force, &self.external_moment),
        ))
    }
}

/// `hexapod dynamics forward`.
pub fn forward(args: &DynamicsArgs) -> Result<Outcome> {
    let model = super::load(&args.model)?;
    let mut data = model.make_data();
    let mode = friction(args);
    jsonl::run_stdio(|input: ForwardIn| {
        let pose = input.state.pose.to_pose("")?;
        let (twist, wrench) = input.state.twist_and_wrench()?;
        finite("forces", &input.forces)?;
        pose_in_range(&model, &mut data, &pose)?;
        let forces = TaskVector::from(input.forces);
        let acc = *dynamics::forward(&model, &mut data, &pose, &twist, &forces, &wrench, mode)?;
        Ok(ForwardOut {
            linear_acceleration: [acc[0], acc[1], acc[2]],
            angular_acceleration: [acc[3], acc[4], acc[5]],
        })
    })
}

/// `hexapod dynamics inverse`.
pub fn inverse(args: &DynamicsArgs) -> Result<Outcome> {
    let model = super::load(&args.model)?;
    let mut data = model.make_data();
    let mode = friction(args);
    jsonl::run_stdio(|input: InverseIn| {
        let pose = input.state.pose.to_pose("")?;
        let (twist, wrench) = input.state.twist_and_wrench()?;
        finite("linear_acceleration", &input.linear_acceleration)?;
        finite("angular_acceleration", &input.angular_acceleration)?;
        pose_in_range(&model, &mut data, &pose)?;
        let accel = task(&input.linear_acceleration, &input.angular_acceleration);
        let f = *dynamics::inverse(&model, &mut data, &pose, &twist, &accel, &wrench, mode)?;
        Ok(InverseOut { forces: f.into() })
    })
}
