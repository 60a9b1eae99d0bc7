//! `hexapod ik MODEL`: poses in, leg lengths out, one JSON line each.

use anyhow::Result;
use hexapod_core::kinematics::inverse_position;
use serde::Serialize;

use crate::args::ModelArg;
use crate::input::PoseIn;
use crate::{jsonl, Outcome};

#[derive(Serialize)]
struct Output {
    /// Actuator coordinates (leg lengths) [m], leg 1 first.
    lengths: [f64; 6],
    /// Whether every length lies inside its leg's stroke.
    in_stroke: bool,
}

/// Run the command.
pub fn run(args: &ModelArg) -> Result<Outcome> {
    let model = super::load(&args.model)?;
    let mut data = model.make_data();
    jsonl::run_stdio(|input: PoseIn| {
        let pose = input.to_pose("")?;
        let q = *inverse_position(&model, &mut data, &pose);
        let in_stroke = model
            .legs()
            .iter()
            .enumerate()
            .all(|(i, l)| l.stroke.contains(q[i]));
        Ok(Output {
            lengths: q.into(),
            in_stroke,
        })
    })
}
