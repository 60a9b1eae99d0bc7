//! Raw model file → [`Model`]: the only place a `Model` is made. Every check
//! names the file, the key path, the value found and what was expected.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};

use crate::input::{parse_toml, InvalidInput};

use super::file::{LegBodyFile, LegsFile, ModelFile, RigidBodyFile};
use super::inertia::{check_physical, InertiaDefect, RigidInertia};
use super::leg::{Actuator, JointFriction, Leg, LegBody, LegKind, Stroke, UpsLeg};
use super::{Model, ModelError, LEGS, NEXT_MODEL_ID};
use crate::kinematics;
use crate::pose::Pose;

/// Base joints closer than this are taken as coincident [m].
const COINCIDENT_JOINTS_M: f64 = 1e-6;
/// A home pose whose scaled Jacobian has a larger condition number is singular.
const SINGULAR_CONDITION: f64 = 1e8;

/// Parse TOML text into the raw structs, with the key path of any error.
pub(super) fn parse(text: &str, path: &Path) -> Result<ModelFile, ModelError> {
    parse_toml(text, path)
}

type Checker<'a> = crate::input::Checker<'a, ModelError>;

impl InvalidInput for ModelError {
    fn invalid(path: &Path, key: &str, value: String, expected: &str) -> Self {
        ModelError::Invalid {
            path: path.to_path_buf(),
            key: key.to_string(),
            value,
            expected: expected.to_string(),
        }
    }

    fn parse(path: &Path, key: String, message: String) -> Self {
        ModelError::Parse {
            path: path.to_path_buf(),
            key,
            message,
        }
    }
}

/// Raw file → validated model.
pub(super) fn validate(file: &ModelFile, path: &Path) -> Result<Model, ModelError> {
    let ck = Checker::new(path);
    if file.name.trim().is_empty() {
        return Err(ck.invalid("name", "\"\"", "a non-empty name"));
    }
    let gravity = ck.vector3(
        "gravity_m_s2",
        file.gravity_m_s2.unwrap_or([0.0, 0.0, -9.81]),
    )?;
    let platform = platform(&ck, &file.platform)?;
    let legs = legs(&ck, &file.legs)?;

    // home pose
    let position = ck.vector3("home.position_m", file.home.position_m)?;
    let rpy_deg = ck.vector3("home.rpy_deg", file.home.rpy_deg.unwrap_or([0.0; 3]))?;
    let home = Pose::from_rpy(position, rpy_deg.map(f64::to_radians));

    let characteristic_length_m = legs
        .iter()
        .map(|leg| leg.platform_joint_p_m.norm())
        .sum::<f64>()
        / LEGS as f64;
    let mut model = Model {
        id: NEXT_MODEL_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
        name: file.name.clone(),
        description: file.description.clone(),
        source: path.to_path_buf(),
        gravity_b_m_s2: gravity,
        platform,
        legs,
        home,
        characteristic_length_m,
    };
    if characteristic_length_m <= 0.0 {
        return Err(ck.invalid(
            "legs.platform_joints_m",
            "all at the {P} origin",
            "platform joints away from the {P} origin",
        ));
    }
    model.characteristic_length_m = characteristic_length_m;
    check_home(&ck, &model)?;
    Ok(model)
}

/// The home pose must put every leg inside its stroke and be far from singular.
fn check_home(ck: &Checker, model: &Model) -> Result<(), ModelError> {
    let mut data = model.make_data();
    let home = *model.home();
    let q = *kinematics::inverse_position(model, &mut data, &home);
    for (i, leg) in model.legs().iter().enumerate() {
        if !leg.stroke.contains(q[i]) {
            return Err(ck.invalid(
                "home",
                format!("leg {} at {:.6} m", i + 1, q[i]),
                &format!(
                    "every leg inside its stroke [{}, {}] m",
                    leg.stroke.min_m, leg.stroke.max_m
                ),
            ));
        }
    }
    let cond = kinematics::condition_number(model, &data);
    if !(cond.is_finite() && cond < SINGULAR_CONDITION) {
        return Err(ck.invalid(
            "home",
            format!("a pose whose scaled Jacobian has condition number {cond:.3e}"),
            &format!("a non-singular pose (condition number below {SINGULAR_CONDITION:.0e})"),
        ));
    }
    Ok(())
}

/// Platform inertia: positive mass, finite centre of mass, physical tensor.
fn platform(ck: &Checker, raw: &RigidBodyFile) -> Result<RigidInertia, ModelError> {
    let mass_kg = ck.positive("platform.mass_kg", raw.mass_kg)?;
    let com_m = ck.vector3("platform.com_m", raw.com_m)?;
    let d = ck.vector3("platform.inertia_kg_m2", raw.inertia_kg_m2)?;
    let p = ck.vector3(
        "platform.products_of_inertia_kg_m2",
        raw.products_of_inertia_kg_m2.unwrap_or([0.0; 3]),
    )?;
    let inertia = Matrix3::new(d.x, p.x, p.y, p.x, d.y, p.z, p.y, p.z, d.z);
    let body = RigidInertia {
        mass_kg,
        com_m,
        inertia_com_kg_m2: inertia,
    };
    check_platform(&body, ck.path())?;
    Ok(body)
}

/// The checks on a platform inertia, shared with [`Model::with_platform`].
pub(super) fn check_platform(body: &RigidInertia, path: &Path) -> Result<(), ModelError> {
    let ck = Checker::new(path);
    ck.positive("platform.mass_kg", body.mass_kg)?;
    match check_physical(&body.inertia_com_kg_m2) {
        Ok(()) => Ok(()),
        Err(InertiaDefect::NotPositiveDefinite { principal_kg_m2 }) => Err(ck.invalid(
            "platform.inertia_kg_m2",
            format!("principal moments {principal_kg_m2:?}"),
            "a positive definite inertia (every principal moment > 0)",
        )),
        Err(InertiaDefect::TriangleInequality { principal_kg_m2 }) => Err(ck.invalid(
            "platform.inertia_kg_m2",
            format!("principal moments {principal_kg_m2:?}"),
            "principal moments obeying the triangle inequality (largest <= sum of the other two)",
        )),
    }
}

/// Joint centres given either as a list of points or in polar form.
fn joints(
    ck: &Checker,
    side: &str,
    list: &Option<Vec<[f64; 3]>>,
    radius: Option<f64>,
    angles_deg: &Option<Vec<f64>>,
    z: Option<f64>,
) -> Result<[Vector3<f64>; LEGS], ModelError> {
    let key_list = format!("legs.{side}_joints_m");
    let key_radius = format!("legs.{side}_radius_m");
    let key_angles = format!("legs.{side}_angles_deg");
    let key_z = format!("legs.{side}_z_m");
    let mut out = [Vector3::zeros(); LEGS];
    match (list, radius, angles_deg) {
        (Some(points), None, None) => {
            if z.is_some() {
                return Err(ck.invalid(
                    &key_z,
                    "given",
                    &format!("no `{key_z}` beside `{key_list}`"),
                ));
            }
            if points.len() != LEGS {
                return Err(ck.invalid(&key_list, format!("{} points", points.len()), "6 points"));
            }
            for (i, p) in points.iter().enumerate() {
                out[i] = ck.vector3(&format!("{key_list}[{i}]"), *p)?;
            }
        }
        (None, Some(r), Some(angles)) => {
            let r = ck.positive(&key_radius, r)?;
            let z = ck.finite(&key_z, z.unwrap_or(0.0))?;
            if angles.len() != LEGS {
                return Err(ck.invalid(
                    &key_angles,
                    format!("{} angles", angles.len()),
                    "6 angles",
                ));
            }
            for (i, a) in angles.iter().enumerate() {
                let a = ck.finite(&format!("{key_angles}[{i}]"), *a)?.to_radians();
                out[i] = Vector3::new(r * a.cos(), r * a.sin(), z);
            }
        }
        _ => {
            return Err(ck.invalid(
                &format!("legs.{side}_*"),
                "an incomplete or doubled description",
                &format!("either `{key_list}` or both `{key_radius}` and `{key_angles}`"),
            ))
        }
    }
    Ok(out)
}

fn leg_body(ck: &Checker, key: &str, raw: &Option<LegBodyFile>) -> Result<LegBody, ModelError> {
    let raw = raw
        .as_ref()
        .ok_or_else(|| ck.invalid(key, "missing", &format!("a `[{key}]` table for ups legs")))?;
    Ok(LegBody {
        mass_kg: ck.positive(&format!("{key}.mass_kg"), raw.mass_kg)?,
        com_from_joint_m: ck
            .non_negative(&format!("{key}.com_from_joint_m"), raw.com_from_joint_m)?,
        transverse_inertia_kg_m2: ck.non_negative(
            &format!("{key}.transverse_inertia_kg_m2"),
            raw.transverse_inertia_kg_m2,
        )?,
    })
}

/// The six legs: kind, joints, stroke, bodies, actuator, friction.
fn legs(ck: &Checker, raw: &LegsFile) -> Result<[Leg; LEGS], ModelError> {
    if raw.kind != "ups" {
        return Err(ck.invalid("legs.kind", format!("\"{}\"", raw.kind), "\"ups\""));
    }
    let base = joints(
        ck,
        "base",
        &raw.base_joints_m,
        raw.base_radius_m,
        &raw.base_angles_deg,
        raw.base_z_m,
    )?;
    let platform = joints(
        ck,
        "platform",
        &raw.platform_joints_m,
        raw.platform_radius_m,
        &raw.platform_angles_deg,
        raw.platform_z_m,
    )?;
    for i in 0..LEGS {
        for j in i + 1..LEGS {
            let d = (base[i] - base[j]).norm();
            if d < COINCIDENT_JOINTS_M {
                return Err(ck.invalid(
                    "legs.base_joints",
                    format!("legs {} and {} {d:.3e} m apart", i + 1, j + 1),
                    "distinct base joints (at least 1e-6 m apart)",
                ));
            }
        }
    }
    let min_m = ck.positive("legs.stroke_min_m", raw.stroke_min_m)?;
    let max_m = ck.positive("legs.stroke_max_m", raw.stroke_max_m)?;
    if max_m <= min_m {
        return Err(ck.invalid(
            "legs.stroke_max_m",
            max_m,
            &format!("more than legs.stroke_min_m = {min_m}"),
        ));
    }
    let lower = leg_body(ck, "legs.lower", &raw.lower)?;
    let upper = leg_body(ck, "legs.upper", &raw.upper)?;
    let actuator = Actuator {
        screw_lead_m: ck.positive("legs.actuator.screw_lead_m", raw.actuator.screw_lead_m)?,
        peak_motor_torque_n_m: ck.positive(
            "legs.actuator.peak_motor_torque_n_m",
            raw.actuator.peak_motor_torque_n_m,
        )?,
        rotor_inertia_kg_m2: ck.non_negative(
            "legs.actuator.rotor_inertia_kg_m2",
            raw.actuator.rotor_inertia_kg_m2,
        )?,
    };
    let friction = JointFriction {
        coulomb_n: ck.non_negative("legs.friction.coulomb_n", raw.friction.coulomb_n)?,
        viscous_n_s_m: ck
            .non_negative("legs.friction.viscous_n_s_m", raw.friction.viscous_n_s_m)?,
    };
    Ok(std::array::from_fn(|i| {
        Leg::new(
            LegKind::Ups(UpsLeg {
                base_joint_b_m: base[i],
                lower,
                upper,
            }),
            platform[i],
            Stroke { min_m, max_m },
            actuator,
            friction,
        )
    }))
}
