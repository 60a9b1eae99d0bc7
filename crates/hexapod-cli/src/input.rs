//! JSON input and output shapes shared by the batch commands, and their checks.

use anyhow::{bail, Result};
use hexapod_core::kinematics::{inverse_position, out_of_range};
use hexapod_core::{Data, Model, Pose, TaskVector};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// A quaternion whose norm is further than this from 1 is rejected.
const QUATERNION_NORM_SLACK: f64 = 1e-3;

/// A pose as written in JSON: a position and either a quaternion or Euler angles.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseIn {
    /// Position of the {P} origin in {B} [m].
    pub position: [f64; 3],
    /// Unit quaternion `[w, x, y, z]` of {P} in {B}.
    pub quaternion: Option<[f64; 4]>,
    /// Z-Y-X Euler angles `[roll, pitch, yaw]` [rad].
    pub rpy: Option<[f64; 3]>,
}

/// Check that every number under `key` is finite.
pub fn finite<const N: usize>(key: &str, v: &[f64; N]) -> Result<()> {
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        bail!("\"{key}\"[{i}] is {}: expected a finite number", v[i]);
    }
    Ok(())
}

impl PoseIn {
    /// The pose, or an error naming the key at fault.
    pub fn to_pose(&self, prefix: &str) -> Result<Pose> {
        finite(&format!("{prefix}position"), &self.position)?;
        let position_m = Vector3::from(self.position);
        match (self.quaternion, self.rpy) {
            (Some(q), None) => {
                finite(&format!("{prefix}quaternion"), &q)?;
                let quat = Quaternion::new(q[0], q[1], q[2], q[3]);
                let norm = quat.norm();
                if (norm - 1.0).abs() > QUATERNION_NORM_SLACK {
                    bail!("\"{prefix}quaternion\" has norm {norm}: expected a unit quaternion [w, x, y, z]");
                }
                Ok(Pose {
                    position_m,
                    rotation: UnitQuaternion::new_normalize(quat),
                })
            }
            (None, Some(rpy)) => {
                finite(&format!("{prefix}rpy"), &rpy)?;
                Ok(Pose::from_rpy(position_m, Vector3::from(rpy)))
            }
            (Some(_), Some(_)) => {
                bail!("give either \"{prefix}quaternion\" or \"{prefix}rpy\", not both")
            }
            (None, None) => bail!("missing \"{prefix}quaternion\" (or \"{prefix}rpy\")"),
        }
    }
}

/// A pose as written in JSON output.
#[derive(Debug, Serialize)]
pub struct PoseOut {
    /// Position of the {P} origin in {B} [m].
    pub position: [f64; 3],
    /// Unit quaternion `[w, x, y, z]`, with `w >= 0`.
    pub quaternion: [f64; 4],
    /// Z-Y-X Euler angles `[roll, pitch, yaw]` [rad].
    pub rpy: [f64; 3],
}

impl From<&Pose> for PoseOut {
    fn from(p: &Pose) -> Self {
        let q = p.rotation.into_inner();
        // q and −q are the same rotation: report the one with w ≥ 0
        let s = if q.w < 0.0 { -1.0 } else { 1.0 };
        // adding 0.0 turns −0.0 into 0.0, which reads better and compares equal
        let rpy = p.rpy_rad();
        Self {
            position: (p.position_m.add_scalar(0.0)).into(),
            quaternion: [s * q.w + 0.0, s * q.i + 0.0, s * q.j + 0.0, s * q.k + 0.0],
            rpy: rpy.add_scalar(0.0).into(),
        }
    }
}

/// Stack two JSON 3-vectors into a task vector.
pub fn task(linear: &[f64; 3], angular: &[f64; 3]) -> TaskVector {
    TaskVector::new(
        linear[0], linear[1], linear[2], angular[0], angular[1], angular[2],
    )
}

/// Run the position kinematics at `pose` and fail if a leg cannot reach it
/// or a joint is out of its range.
pub fn pose_in_range(model: &Model, data: &mut Data, pose: &Pose) -> Result<()> {
    inverse_position(model, data, pose)?;
    if let Some((i, q)) = out_of_range(model, data) {
        let range = model.legs()[i].range;
        bail!(
            "leg {} joint at {q:.6} m is outside its range [{}, {}] m at this pose",
            i + 1,
            range.min_m,
            range.max_m
        );
    }
    Ok(())
}
