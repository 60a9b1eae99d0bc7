//! `hexapod fk MODEL`: actuated coordinates in (leg lengths, slider
//! positions), poses out, one JSON line each. Each line
//! starts from its `"guess"`, else from the previous line's solution (a stream
//! of encoder readings), else from home.

use anyhow::{bail, Result};
use hexapod_core::kinematics::{forward, FkOptions};
use hexapod_core::TaskVector;
use serde::{Deserialize, Serialize};

use crate::args::FkArgs;
use crate::input::{finite, PoseIn, PoseOut};
use crate::{jsonl, Outcome};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Input {
    joints: [f64; 6],
    guess: Option<PoseIn>,
}

#[derive(Serialize)]
struct Output {
    #[serde(flatten)]
    pose: PoseOut,
    iterations: usize,
    residual_m: f64,
}

/// The loosest tolerance accepted [m]: a tenth of a millimetre is already
/// far coarser than any encoder.
const MAX_TOLERANCE_M: f64 = 1e-4;

/// The most Newton iterations a line may take.
const MAX_ITERATIONS: usize = 1000;

/// Run the command.
pub fn run(args: &FkArgs) -> Result<Outcome> {
    let model = super::load(&args.model)?;
    if !(args.tolerance.is_finite() && args.tolerance > 0.0 && args.tolerance <= MAX_TOLERANCE_M) {
        bail!(
            "--tolerance {}: expected a positive number of metres, at most {MAX_TOLERANCE_M} m",
            args.tolerance
        );
    }
    if !(1..=MAX_ITERATIONS).contains(&args.max_iterations) {
        bail!(
            "--max-iterations {}: expected from 1 to {MAX_ITERATIONS} (Newton's method converges in a handful where it converges at all)",
            args.max_iterations
        );
    }
    let options = FkOptions {
        tolerance_m: args.tolerance,
        max_iterations: args.max_iterations,
    };
    let mut data = model.make_data();
    let mut last = *model.home();
    jsonl::run_stdio(|input: Input| {
        finite("joints", &input.joints)?;
        let guess = match &input.guess {
            Some(g) => g.to_pose("guess.")?,
            None if args.cold => *model.home(),
            None => last,
        };
        let q = TaskVector::from(input.joints);
        let result = forward(&model, &mut data, &q, &guess, &options);
        let sol = match result {
            Ok(sol) => sol,
            Err(e) => {
                // a failed line must not poison the warm start of the next one
                last = *model.home();
                return Err(e.into());
            }
        };
        last = sol.pose;
        Ok(Output {
            pose: PoseOut::from(&sol.pose),
            iterations: sol.iterations,
            residual_m: sol.residual_m,
        })
    })
}
