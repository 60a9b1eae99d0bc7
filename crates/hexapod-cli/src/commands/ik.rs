//! `hexapod ik MODEL`: poses in, actuated coordinates out (leg lengths, slider
//! positions), one JSON line each.

use anyhow::Result;
use hexapod_core::kinematics::{inverse_position, out_of_range};
use serde::Serialize;

use crate::args::ModelArg;
use crate::input::PoseIn;
use crate::{jsonl, Outcome};

#[derive(Serialize)]
struct Output {
    /// Actuated coordinates `q` (leg lengths, slider positions) [m], leg 1 first.
    joints: [f64; 6],
    /// Whether every coordinate lies inside its joint's range.
    in_range: bool,
}

/// Run the command.
pub fn run(args: &ModelArg) -> Result<Outcome> {
    let model = super::load(&args.model)?;
    let mut data = model.make_data();
    jsonl::run_stdio(|input: PoseIn| {
        let pose = input.to_pose("")?;
        let q = *inverse_position(&model, &mut data, &pose)?;
        let in_range = out_of_range(&model, &data).is_none();
        Ok(Output {
            joints: q.into(),
            in_range,
        })
    })
}
