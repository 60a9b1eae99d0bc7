//! The figures of a machine's workspace at a pose, computed once for the
//! command line's text and JSON and for the report.

use std::collections::BTreeMap;

use hexapod_core::analysis::region::{largest_cube, largest_tilt_cone, orientation_workspace};
use hexapod_core::analysis::singularity::{distance_along, inverse_condition};
use hexapod_core::analysis::travel::{travel, Axis};
use hexapod_core::analysis::{home_sign, limit_at, Limit};
use hexapod_core::{Model, Pose};
use nalgebra::Vector3;
use serde::Serialize;

/// Torsions of the orientation workspace's rows [deg].
pub const TORSIONS_DEG: [f64; 7] = [-30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0];
/// Azimuths of the orientation workspace, evenly from 0.
pub const AZIMUTHS: usize = 72;
/// Lines per side that check each candidate of the largest cube.
pub const CUBE_LINES: usize = 25;

/// What stops a motion, as text ("none within reach" for nothing).
pub fn limit_name(l: &Option<Limit>) -> String {
    l.map_or_else(|| "none within reach".to_string(), |l| l.to_string())
}

/// The orientation workspace at a point.
#[derive(Debug, Clone, Serialize)]
pub struct OrientationWorkspace {
    /// The point [m].
    pub position_m: [f64; 3],
    /// The torsions of the rows [rad].
    pub torsion_rad: Vec<f64>,
    /// The azimuths of the columns [rad].
    pub azimuth_rad: Vec<f64>,
    /// The largest tilt per torsion and azimuth [rad] (null: that torsion
    /// is not feasible even untilted).
    pub max_tilt_rad: Vec<Vec<Option<f64>>>,
}

/// Every figure of `hexapod workspace`.
#[derive(Debug, Clone, Serialize)]
pub struct WorkspaceFigures {
    /// The model's name.
    pub model: String,
    /// The pose the figures start from.
    pub pose: BTreeMap<&'static str, [f64; 3]>,
    /// Per axis, the range `[lo, hi]` [m or rad] of travel from the pose.
    pub travel: BTreeMap<&'static str, [f64; 2]>,
    /// Per axis, the limit at each end.
    pub travel_limits: BTreeMap<&'static str, [String; 2]>,
    /// Per axis, the signed distance to the nearest parallel singularity
    /// each way (null: none within 3 m, or half a turn).
    pub parallel_singularity_distance: BTreeMap<&'static str, [Option<f64>; 2]>,
    /// Along `--direction`, when given: the direction and the distance [m].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parallel_singularity_along: Option<BTreeMap<&'static str, serde_json::Value>>,
    /// The scaled Jacobian's smallest over largest singular value.
    pub inverse_condition: f64,
    /// The volume of the constant-orientation workspace's piece that holds
    /// the pose's position [m³].
    pub volume_m3: f64,
    /// The volume of all its pieces [m³].
    pub volume_all_pieces_m3: f64,
    /// How many pieces it has (told apart on a grid of lines).
    pub volume_pieces: usize,
    /// Its relative accuracy.
    pub volume_relative_tolerance: f64,
    /// How long it took [s].
    pub volume_seconds: f64,
    /// The largest cube of translations about the pose, half its side [m].
    pub largest_cube_half_side_m: f64,
    /// The limit just beyond it.
    pub largest_cube_limit: String,
    /// The largest cone of tilts about the pose's orientation [rad].
    pub largest_tilt_cone_rad: f64,
    /// The azimuth where it is narrowest [rad].
    pub largest_tilt_cone_azimuth_rad: f64,
    /// The limit there.
    pub largest_tilt_cone_limit: String,
    /// The orientation workspace at the pose's position.
    pub orientation_workspace: OrientationWorkspace,
    /// The length that scales rotations in the condition [m].
    pub characteristic_length_m: f64,
}

/// Why the figures could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FiguresError {
    /// The starting pose breaks a limit.
    #[error("the pose is not feasible: {0}")]
    Infeasible(Limit),
    /// Interrupted (a Ctrl-C) while the volume was being integrated.
    #[error("interrupted while integrating the workspace's volume")]
    Interrupted,
}

/// The figures at `pose`; the volume to `tolerance` relative; the distance
/// to a parallel singularity along the unit `direction` too when given;
/// given up once `stop` is set.
pub fn workspace_figures(
    model: &Model,
    pose: &Pose,
    tolerance: f64,
    direction: Option<Vector3<f64>>,
    stop: &std::sync::atomic::AtomicBool,
) -> Result<WorkspaceFigures, FiguresError> {
    let mut data = model.make_data();
    let sign = home_sign(model, &mut data);
    if let Some(limit) = limit_at(model, &mut data, pose, sign) {
        return Err(FiguresError::Infeasible(limit));
    }
    let condition = inverse_condition(&data, model.characteristic_length_m());
    let clock = std::time::Instant::now();
    let volume = hexapod_core::analysis::volume::connected_volume_until(
        model, &mut data, pose, tolerance, stop,
    )
    .ok_or(FiguresError::Interrupted)?;
    let volume_seconds = clock.elapsed().as_secs_f64();
    let mut f = WorkspaceFigures {
        model: model.name().to_string(),
        pose: BTreeMap::from([
            ("position_m", pose.position_m.into()),
            ("rpy_rad", pose.rpy_rad().into()),
        ]),
        travel: BTreeMap::new(),
        travel_limits: BTreeMap::new(),
        parallel_singularity_distance: BTreeMap::new(),
        parallel_singularity_along: None,
        inverse_condition: condition,
        volume_m3: volume.connected_m3,
        volume_all_pieces_m3: volume.all_m3,
        volume_pieces: volume.pieces,
        volume_relative_tolerance: tolerance,
        volume_seconds,
        largest_cube_half_side_m: 0.0,
        largest_cube_limit: String::new(),
        largest_tilt_cone_rad: 0.0,
        largest_tilt_cone_azimuth_rad: 0.0,
        largest_tilt_cone_limit: String::new(),
        orientation_workspace: OrientationWorkspace {
            position_m: pose.position_m.into(),
            torsion_rad: TORSIONS_DEG.iter().map(|d| d.to_radians()).collect(),
            azimuth_rad: (0..AZIMUTHS)
                .map(|k| std::f64::consts::TAU * k as f64 / AZIMUTHS as f64)
                .collect(),
            max_tilt_rad: Vec::new(),
        },
        characteristic_length_m: model.characteristic_length_m(),
    };
    for (k, axis) in Axis::ALL.iter().enumerate() {
        let [lo, hi] = travel(model, &mut data, pose, *axis);
        f.travel.insert(axis.key(), [lo.at, hi.at]);
        f.travel_limits
            .insert(axis.key(), [limit_name(&lo.limit), limit_name(&hi.limit)]);
        let mut dir = Vector3::zeros();
        dir[k % 3] = 1.0;
        let rotation = k >= 3;
        let reach = if rotation { std::f64::consts::PI } else { 3.0 };
        let minus = distance_along(model, &mut data, pose, &-dir, rotation, reach);
        let plus = distance_along(model, &mut data, pose, &dir, rotation, reach);
        f.parallel_singularity_distance
            .insert(axis.key(), [minus.map(|d| -d), plus]);
    }
    if let Some(d) = direction {
        let distance = distance_along(model, &mut data, pose, &d, false, 3.0);
        f.parallel_singularity_along = Some(BTreeMap::from([
            ("direction", serde_json::json!([d.x, d.y, d.z])),
            ("distance_m", serde_json::json!(distance)),
        ]));
    }
    let cube = largest_cube(model, &mut data, pose, CUBE_LINES);
    f.largest_cube_half_side_m = cube.half_side_m;
    f.largest_cube_limit = limit_name(&cube.limit);
    let (cone, azimuth, cone_limit) = largest_tilt_cone(model, &mut data, pose);
    f.largest_tilt_cone_rad = cone;
    f.largest_tilt_cone_azimuth_rad = azimuth;
    f.largest_tilt_cone_limit = limit_name(&cone_limit);
    let torsions = f.orientation_workspace.torsion_rad.clone();
    f.orientation_workspace.max_tilt_rad =
        orientation_workspace(model, &mut data, pose, &torsions, AZIMUTHS)
            .into_iter()
            .map(|row| {
                row.into_iter()
                    .map(|e| Some(e.tilt_rad).filter(|t| t.is_finite()))
                    .collect()
            })
            .collect();
    Ok(f)
}
