//! The run's reference checked: reachable by every leg, inside the ranges,
//! clear of parallel singularities, its start one the plant can hold.

use hexapod_core::dynamics;
use hexapod_core::kinematics::{inverse_position, out_of_range};
use hexapod_core::Model;
use nalgebra::Vector6;

use super::error::Ck;
use super::ScenarioError;
use crate::trajectory::Trajectory;

/// Time step at which the reference is checked against the joint ranges [s].
const RANGE_CHECK_STEP_S: f64 = 1e-3;

/// The reference is checked at no more than this many instants (for runs
/// longer than 1000 s, every `duration/RANGE_CHECK_SAMPLES`), so that the
/// check stays within about a second; the loop checks every step anyway.
const RANGE_CHECK_SAMPLES: f64 = 1e6;

/// The reference must be reachable by every leg, keep every joint inside
/// its range, stay clear of parallel singularities and (where the model
/// gives them) inside its passive limits for the whole run.
pub(super) fn check_reference_in_range(
    ck: &Ck,
    model: &Model,
    traj: &Trajectory,
    duration_s: f64,
) -> Result<(), ScenarioError> {
    let mut data = model.make_data();
    let sign = hexapod_core::analysis::home_sign(model, &mut data);
    let step = RANGE_CHECK_STEP_S.max(duration_s / RANGE_CHECK_SAMPLES);
    let steps = (duration_s / step).ceil() as usize;
    for k in 0..=steps {
        let t = (k as f64 * step).min(duration_s);
        let (x, _, _) = traj.evaluate(t);
        if let Err(e) =
            inverse_position(model, &mut data, &hexapod_core::Pose::from_coordinates(&x))
        {
            return Err(ck.invalid(
                "trajectory",
                format!("a pose at t = {t:.3} s where {e}"),
                "a reference every leg reaches",
            ));
        }
        if let Some((i, q)) = out_of_range(model, &data) {
            let range = model.legs()[i].range;
            return Err(ck.invalid(
                "trajectory",
                format!("leg {} at q = {q:.4} m at t = {t:.3} s", i + 1),
                &format!(
                    "a reference inside the joint range [{}, {}] m",
                    range.min_m, range.max_m
                ),
            ));
        }
        // a reference through a parallel singularity asks for forces no leg
        // can give (the Jacobian's determinant leaves home's sign, or vanishes)
        if hexapod_core::analysis::parallel_singular(model, &data, sign) {
            return Err(ck.invalid(
                "trajectory",
                format!("a pose at t = {t:.3} s past a parallel singularity"),
                "a reference that keeps the Jacobian's determinant the sign it has at home, away from zero",
            ));
        }
        if let Some(limit) = hexapod_core::analysis::passive::passive_limit(model, &data) {
            return Err(ck.invalid(
                "trajectory",
                format!("a pose at t = {t:.3} s with {limit}"),
                "a reference inside the model's passive limits (joint cones, link clearance)",
            ));
        }
    }
    Ok(())
}

/// The start (the reference at t = 0 plus the initial offset) must be a pose
/// every leg of the plant reaches, inside the ranges, with forces that hold it.
pub(super) fn check_start(
    ck: &Ck,
    plant: &Model,
    traj: &Trajectory,
    offset: &Vector6<f64>,
) -> Result<(), ScenarioError> {
    let (x0, _, _) = traj.evaluate(0.0);
    let pose = hexapod_core::Pose::from_coordinates(&(x0 + offset));
    let mut data = plant.make_data();
    if let Err(e) = dynamics::static_forces(plant, &mut data, &pose) {
        return Err(ck.invalid(
            "initial.offset",
            format!("a start where {e}"),
            "a start every leg reaches, away from singularities",
        ));
    }
    if let Some((i, q)) = out_of_range(plant, &data) {
        return Err(ck.invalid(
            "initial.offset",
            format!("a start with leg {} at q = {q:.4} m", i + 1),
            "a start with every joint inside its range",
        ));
    }
    Ok(())
}
