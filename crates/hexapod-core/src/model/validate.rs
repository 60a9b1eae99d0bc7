//! Raw model file → [`Model`]: the only place a `Model` is made. Every check
//! names the file, the key path, the value found and what was expected. The
//! checks that need the kinematics (the home pose) follow in `load.rs`.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};

use crate::input::{parse_toml, InvalidInput};
use crate::leg::{LegBody, LegKind, LinkBody, PusLeg, Rail, UpsLeg};
use crate::pose::Pose;

use super::file::{
    BallScrewFile, DriveFile, FrictionFile, Kinds, LegBodyFile, LegsFile, LinearMotorFile,
    ModelFile, ModelFileOf, PassiveLimitsFile, PusLegsFile, RigidBodyFile, UpsLegsFile,
};
use super::inertia::{check_physical, InertiaDefect, RigidInertia};
use super::layout::ParameterLayout;
use super::leg::{BallScrew, Drive, JointFriction, JointRange, Leg, LinearMotor};
use super::{Model, ModelError, PassiveLimits, LEGS, NEXT_MODEL_ID};

/// Stribeck velocity assumed where the file gives no Stribeck rise [m/s]; it
/// then multiplies a zero force and only shapes a regressor column.
const DEFAULT_STRIBECK_VELOCITY_M_S: f64 = 0.01;
/// Default margin to the serial singularity of a PUS leg [deg].
const DEFAULT_SINGULARITY_MARGIN_DEG: f64 = 5.0;

pub(crate) type Checker<'a> = crate::input::Checker<'a, ModelError>;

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

/// Parse TOML text into the raw structs, with the key path of any error: the
/// `kind` keys first, then the whole file as the structs of those kinds.
pub(crate) fn parse(text: &str, path: &Path) -> Result<ModelFile, ModelError> {
    let ck = Checker::new(path);
    let kinds: Kinds = parse_toml(text, path)?;
    // without a legs table the full read names what is missing
    let Some(legs) = kinds.legs else {
        return Ok(
            parse_toml::<ModelFileOf<UpsLegsFile<BallScrewFile>>, ModelError>(text, path)?
                .map_legs(|l| LegsFile::Ups(l.map_drive(DriveFile::BallScrew))),
        );
    };
    let ups = match legs.kind.as_deref() {
        Some("ups") => true,
        Some("pus") => false,
        other => {
            return Err(ck.invalid(
                "legs.kind",
                other.map_or("missing".to_string(), |k| format!("\"{k}\"")),
                "\"ups\" (universal–prismatic–spherical) or \"pus\" (slider on a rail, link)",
            ))
        }
    };
    let screw = match legs.drive.map(|d| d.kind) {
        None => true, // the full read names the missing table
        Some(Some(k)) if k == "ball-screw" => true,
        Some(Some(k)) if k == "linear-motor" => false,
        Some(k) => {
            return Err(ck.invalid(
                "legs.drive.kind",
                k.map_or("missing".to_string(), |k| format!("\"{k}\"")),
                "\"ball-screw\" or \"linear-motor\"",
            ))
        }
    };
    Ok(match (ups, screw) {
        (true, true) => {
            parse_toml::<ModelFileOf<UpsLegsFile<BallScrewFile>>, ModelError>(text, path)?
                .map_legs(|l| LegsFile::Ups(l.map_drive(DriveFile::BallScrew)))
        }
        (true, false) => {
            parse_toml::<ModelFileOf<UpsLegsFile<LinearMotorFile>>, ModelError>(text, path)?
                .map_legs(|l| LegsFile::Ups(l.map_drive(DriveFile::LinearMotor)))
        }
        (false, true) => {
            parse_toml::<ModelFileOf<PusLegsFile<BallScrewFile>>, ModelError>(text, path)?
                .map_legs(|l| LegsFile::Pus(l.map_drive(DriveFile::BallScrew)))
        }
        (false, false) => {
            parse_toml::<ModelFileOf<PusLegsFile<LinearMotorFile>>, ModelError>(text, path)?
                .map_legs(|l| LegsFile::Pus(l.map_drive(DriveFile::LinearMotor)))
        }
    })
}

/// Raw file → validated model (its home pose not yet checked: `load.rs`).
pub(crate) fn validate(file: &ModelFile, path: &Path) -> Result<Model, ModelError> {
    let ck = Checker::new(path);
    if file.name.trim().is_empty() {
        return Err(ck.invalid("name", "\"\"", "a non-empty name"));
    }
    let gravity = ck.vector3(
        "gravity_m_s2",
        file.gravity_m_s2.unwrap_or([0.0, 0.0, -9.81]),
    )?;
    let platform = platform(&ck, &file.platform)?;
    let legs = match &file.legs {
        LegsFile::Ups(raw) => ups_legs(&ck, raw)?,
        LegsFile::Pus(raw) => pus_legs(&ck, raw)?,
    };

    // home pose
    let position = ck.vector3("home.position_m", file.home.position_m)?;
    let rpy_deg = ck.vector3("home.rpy_deg", file.home.rpy_deg.unwrap_or([0.0; 3]))?;
    let home = Pose::from_rpy(position, rpy_deg.map(f64::to_radians));

    // the RMS radius of the platform joints scales rotations in the Jacobian
    let characteristic_length_m = (legs
        .iter()
        .map(|leg| leg.platform_joint_p_m.norm_squared())
        .sum::<f64>()
        / LEGS as f64)
        .sqrt();
    if characteristic_length_m <= 0.0 {
        return Err(ck.invalid(
            "legs.platform_joints_m",
            "all at the {P} origin",
            "platform joints away from the {P} origin",
        ));
    }
    let layout = ParameterLayout::new(&legs);
    let passive_limits = match &file.passive_limits {
        Some(raw) => Some(passive_limits(&ck, raw, &legs)?),
        None => None,
    };
    Ok(Model {
        id: NEXT_MODEL_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
        name: file.name.clone(),
        description: file.description.clone(),
        source: path.to_path_buf(),
        gravity_b_m_s2: gravity,
        platform,
        legs,
        home,
        characteristic_length_m,
        layout,
        passive_limits,
    })
}

/// `[passive_limits]`: cones of 0 to 180° (exclusive), a positive radius;
/// the cones' axes are set from the home pose by `load.rs`.
fn passive_limits(
    ck: &Checker,
    raw: &PassiveLimitsFile,
    legs: &[Leg; LEGS],
) -> Result<PassiveLimits, ModelError> {
    let cone = |key: &str, deg: Option<f64>| -> Result<Option<f64>, ModelError> {
        match deg {
            None => Ok(None),
            Some(d) if d.is_finite() && d > 0.0 && d < 180.0 => Ok(Some(d.to_radians())),
            Some(d) => Err(ck.invalid(
                key,
                d,
                "a half-angle in degrees between 0 and 180 (exclusive)",
            )),
        }
    };
    let base_cone_rad = cone("passive_limits.base_cone_deg", raw.base_cone_deg)?;
    let platform_cone_rad = cone("passive_limits.platform_cone_deg", raw.platform_cone_deg)?;
    let link_radius_m = match raw.link_radius_m {
        None => None,
        Some(r) => Some(ck.positive("passive_limits.link_radius_m", r)?),
    };
    // legs that share a joint centre (a 6-3 platform's pairs) touch there by design
    let base_of = |leg: &Leg| match &leg.kind {
        LegKind::Ups(u) => Some(u.base_joint_b_m),
        LegKind::Pus(_) => None,
    };
    let mut pairs = Vec::new();
    for i in 0..LEGS {
        for j in i + 1..LEGS {
            let same = |a: Vector3<f64>, b: Vector3<f64>| (a - b).norm() <= 1e-9;
            let share_platform = same(legs[i].platform_joint_p_m, legs[j].platform_joint_p_m);
            let share_base =
                matches!((base_of(&legs[i]), base_of(&legs[j])), (Some(a), Some(b)) if same(a, b));
            if !(share_platform || share_base) {
                pairs.push((i, j));
            }
        }
    }
    Ok(PassiveLimits {
        base_cone_rad,
        platform_cone_rad,
        link_radius_m,
        base_axes_b: [Vector3::z(); LEGS],
        platform_axes_p: [Vector3::z(); LEGS],
        pairs,
    })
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
    ck.vector3("platform.com_m", body.com_m.into())?;
    if !body.inertia_com_kg_m2.iter().all(|x| x.is_finite()) {
        return Err(ck.invalid(
            "platform.inertia_kg_m2",
            "a tensor with non-finite entries",
            "finite moments of inertia",
        ));
    }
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

/// Six points given either as a list (`legs.{side}_joints_m` or
/// `legs.{side}_starts_m`) or in polar form (`_radius_m`, `_angles_deg`, `_z_m`).
struct PointsForm<'a> {
    list_key: &'a str,
    list: &'a Option<Vec<[f64; 3]>>,
    prefix: &'a str,
    radius: Option<f64>,
    angles_deg: &'a Option<Vec<f64>>,
    z: Option<f64>,
}

/// Six points, and the angles of the polar form if they were given so [rad].
struct Points {
    points: [Vector3<f64>; LEGS],
    angles_rad: Option<[f64; LEGS]>,
}

/// The six points of a [`PointsForm`].
fn points(ck: &Checker, form: &PointsForm) -> Result<Points, ModelError> {
    let key_list = format!("legs.{}", form.list_key);
    let key_radius = format!("legs.{}_radius_m", form.prefix);
    let key_angles = format!("legs.{}_angles_deg", form.prefix);
    let key_z = format!("legs.{}_z_m", form.prefix);
    let mut out = [Vector3::zeros(); LEGS];
    match (form.list, form.radius, form.angles_deg) {
        (Some(points), None, None) => {
            if form.z.is_some() {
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
            Ok(Points {
                points: out,
                angles_rad: None,
            })
        }
        (None, Some(r), Some(angles)) => {
            let r = ck.positive(&key_radius, r)?;
            let z = ck.finite(&key_z, form.z.unwrap_or(0.0))?;
            if angles.len() != LEGS {
                return Err(ck.invalid(
                    &key_angles,
                    format!("{} angles", angles.len()),
                    "6 angles",
                ));
            }
            let mut rad = [0.0; LEGS];
            for (i, a) in angles.iter().enumerate() {
                rad[i] = ck.finite(&format!("{key_angles}[{i}]"), *a)?.to_radians();
                out[i] = Vector3::new(r * rad[i].cos(), r * rad[i].sin(), z);
            }
            Ok(Points {
                points: out,
                angles_rad: Some(rad),
            })
        }
        _ => Err(ck.invalid(
            &format!("legs.{}_*", form.prefix),
            "an incomplete or doubled description",
            &format!("either `{key_list}` or both `{key_radius}` and `{key_angles}`"),
        )),
    }
}

/// Platform joints, shared by every kind.
fn platform_joints(
    ck: &Checker,
    list: &Option<Vec<[f64; 3]>>,
    radius: Option<f64>,
    angles_deg: &Option<Vec<f64>>,
    z: Option<f64>,
) -> Result<[Vector3<f64>; LEGS], ModelError> {
    let form = PointsForm {
        list_key: "platform_joints_m",
        list,
        prefix: "platform",
        radius,
        angles_deg,
        z,
    };
    Ok(points(ck, &form)?.points)
}

fn leg_body(ck: &Checker, key: &str, raw: &LegBodyFile) -> Result<LegBody, ModelError> {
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

/// `[legs.drive]`.
fn drive(ck: &Checker, raw: &DriveFile) -> Result<Drive, ModelError> {
    Ok(match raw {
        DriveFile::BallScrew(b) => Drive::BallScrew(BallScrew {
            screw_lead_m: ck.positive("legs.drive.screw_lead_m", b.screw_lead_m)?,
            peak_motor_torque_n_m: ck
                .positive("legs.drive.peak_motor_torque_n_m", b.peak_motor_torque_n_m)?,
            rotor_inertia_kg_m2: ck
                .non_negative("legs.drive.rotor_inertia_kg_m2", b.rotor_inertia_kg_m2)?,
        }),
        DriveFile::LinearMotor(m) => Drive::LinearMotor(LinearMotor {
            peak_force_n: ck.positive("legs.drive.peak_force_n", m.peak_force_n)?,
        }),
    })
}

/// `[legs.friction]`.
fn friction(ck: &Checker, raw: &FrictionFile) -> Result<JointFriction, ModelError> {
    let coulomb_n = ck.non_negative("legs.friction.coulomb_n", raw.coulomb_n)?;
    let static_n = ck.non_negative("legs.friction.static_n", raw.static_n.unwrap_or(coulomb_n))?;
    let stribeck_velocity_m_s = match raw.stribeck_velocity_m_s {
        Some(v) => ck.positive("legs.friction.stribeck_velocity_m_s", v)?,
        None if static_n != coulomb_n => {
            return Err(ck.invalid(
                "legs.friction.stribeck_velocity_m_s",
                "missing",
                "a Stribeck velocity: static_n differs from coulomb_n",
            ))
        }
        None => DEFAULT_STRIBECK_VELOCITY_M_S,
    };
    Ok(JointFriction {
        coulomb_n,
        static_n,
        stribeck_velocity_m_s,
        viscous_n_s_m: ck.non_negative("legs.friction.viscous_n_s_m", raw.viscous_n_s_m)?,
        smoothing_m_s: ck.non_negative(
            "legs.friction.smoothing_m_s",
            raw.smoothing_m_s.unwrap_or(0.0),
        )?,
    })
}

/// Six UPS legs: joints, stroke, bodies, drive, friction.
fn ups_legs(ck: &Checker, raw: &UpsLegsFile) -> Result<[Leg; LEGS], ModelError> {
    let base = points(
        ck,
        &PointsForm {
            list_key: "base_joints_m",
            list: &raw.base_joints_m,
            prefix: "base",
            radius: raw.base_radius_m,
            angles_deg: &raw.base_angles_deg,
            z: raw.base_z_m,
        },
    )?
    .points;
    let platform = platform_joints(
        ck,
        &raw.platform_joints_m,
        raw.platform_radius_m,
        &raw.platform_angles_deg,
        raw.platform_z_m,
    )?;
    // a leg must have a length: both of its joints distinct is checked at
    // home; here a leg that repeats another at both ends
    no_repeated_leg(
        ck,
        |i, j| (base[i] - base[j]).norm() + (platform[i] - platform[j]).norm(),
        "the same base and platform joints",
        "no two legs joining the same two points",
    )?;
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
    let drive = drive(ck, &raw.drive)?;
    let friction = friction(ck, &raw.friction)?;
    Ok(std::array::from_fn(|i| Leg {
        kind: LegKind::Ups(UpsLeg::new(
            base[i],
            lower,
            upper,
            drive.reflected_mass_kg(),
        )),
        platform_joint_p_m: platform[i],
        range: JointRange { min_m, max_m },
        drive,
        friction,
    }))
}

/// The first two legs `i < j` that `distance(i, j)` (a sum of the
/// distances between what places them) puts at one place, refused as
/// `legs {i} and {j} with {same}`.
fn no_repeated_leg(
    ck: &Checker,
    distance: impl Fn(usize, usize) -> f64,
    same: &str,
    expected: &str,
) -> Result<(), ModelError> {
    for i in 0..LEGS {
        for j in i + 1..LEGS {
            if distance(i, j) < 1e-9 {
                return Err(ck.invalid(
                    "legs",
                    format!("legs {} and {} with {same}", i + 1, j + 1),
                    expected,
                ));
            }
        }
    }
    Ok(())
}

/// Six PUS legs: rails, links, branches, bodies, drive, friction.
fn pus_legs(ck: &Checker, raw: &PusLegsFile) -> Result<[Leg; LEGS], ModelError> {
    // rails: a list of starts and directions, or a circle of starts with
    // directions inward and rising at an elevation
    let Points {
        points: starts,
        angles_rad: angles,
    } = points(
        ck,
        &PointsForm {
            list_key: "rail_starts_m",
            list: &raw.rail_starts_m,
            prefix: "rail",
            radius: raw.rail_radius_m,
            angles_deg: &raw.rail_angles_deg,
            z: raw.rail_z_m,
        },
    )?;
    let mut directions = [Vector3::zeros(); LEGS];
    match (angles, &raw.rail_directions, raw.rail_elevation_deg) {
        (None, Some(list), None) => {
            if list.len() != LEGS {
                return Err(ck.invalid(
                    "legs.rail_directions",
                    format!("{} directions", list.len()),
                    "6 directions",
                ));
            }
            for (i, d) in list.iter().enumerate() {
                let key = format!("legs.rail_directions[{i}]");
                let v = ck.vector3(&key, *d)?;
                if v.norm() < 1e-9 {
                    return Err(ck.invalid(&key, format!("{d:?}"), "a non-zero direction"));
                }
                directions[i] = v.normalize();
            }
        }
        (Some(phi), None, elevation) => {
            let e = ck
                .finite("legs.rail_elevation_deg", elevation.unwrap_or(0.0))?
                .to_radians();
            for i in 0..LEGS {
                directions[i] =
                    Vector3::new(-phi[i].cos() * e.cos(), -phi[i].sin() * e.cos(), e.sin());
            }
        }
        (None, None, _) => {
            return Err(ck.invalid(
                "legs.rail_directions",
                "missing",
                "six rail directions beside `legs.rail_starts_m`",
            ))
        }
        (None, Some(_), Some(_)) => {
            return Err(ck.invalid(
                "legs.rail_elevation_deg",
                "given",
                "no elevation beside `legs.rail_directions` (it belongs to the polar form)",
            ))
        }
        (Some(_), Some(_), _) => {
            return Err(ck.invalid(
                "legs.rail_directions",
                "given",
                "no directions with the polar form (`legs.rail_elevation_deg` sets them)",
            ))
        }
    }
    let rail_length_m = ck.positive("legs.rail_length_m", raw.rail_length_m)?;
    let link_length_m = ck.positive("legs.link_length_m", raw.link_length_m)?;
    if raw.branches.len() != LEGS {
        return Err(ck.invalid(
            "legs.branches",
            format!("{} branches", raw.branches.len()),
            "6 branches, each +1 or -1",
        ));
    }
    let mut branches = [0.0; LEGS];
    for (i, b) in raw.branches.iter().enumerate() {
        branches[i] = match b {
            1 => 1.0,
            -1 => -1.0,
            other => {
                return Err(ck.invalid(&format!("legs.branches[{i}]"), other, "+1 or -1"));
            }
        };
    }
    let margin_deg = raw
        .singularity_margin_deg
        .unwrap_or(DEFAULT_SINGULARITY_MARGIN_DEG);
    if !(margin_deg.is_finite() && (0.0..90.0).contains(&margin_deg)) {
        return Err(ck.invalid(
            "legs.singularity_margin_deg",
            margin_deg,
            "an angle from 0 up to 90 degrees",
        ));
    }
    let platform = platform_joints(
        ck,
        &raw.platform_joints_m,
        raw.platform_radius_m,
        &raw.platform_angles_deg,
        raw.platform_z_m,
    )?;
    // a leg that repeats another: the same rail (start and direction) and
    // the same platform joint
    no_repeated_leg(
        ck,
        |i, j| {
            (starts[i] - starts[j]).norm()
                + (directions[i] - directions[j]).norm()
                + (platform[i] - platform[j]).norm()
        },
        "the same rail and platform joint",
        "no two legs on the same rail joining the same platform point",
    )?;
    let slider_mass_kg = ck.non_negative("legs.slider.mass_kg", raw.slider.mass_kg)?;
    let cl = ck.non_negative(
        "legs.link.com_from_slider_joint_m",
        raw.link.com_from_slider_joint_m,
    )?;
    if cl > link_length_m {
        return Err(ck.invalid(
            "legs.link.com_from_slider_joint_m",
            cl,
            &format!("a point on the link (at most legs.link_length_m = {link_length_m})"),
        ));
    }
    let link = LinkBody {
        mass_kg: ck.non_negative("legs.link.mass_kg", raw.link.mass_kg)?,
        com_from_slider_joint_m: cl,
        transverse_inertia_kg_m2: ck.non_negative(
            "legs.link.transverse_inertia_kg_m2",
            raw.link.transverse_inertia_kg_m2,
        )?,
    };
    let drive = drive(ck, &raw.drive)?;
    let friction = friction(ck, &raw.friction)?;
    Ok(std::array::from_fn(|i| Leg {
        kind: LegKind::Pus(PusLeg::new(
            Rail {
                start_b_m: starts[i],
                direction_b: directions[i],
                length_m: rail_length_m,
            },
            link_length_m,
            branches[i],
            slider_mass_kg,
            link,
            drive.reflected_mass_kg(),
            margin_deg.to_radians(),
        )),
        platform_joint_p_m: platform[i],
        range: JointRange {
            min_m: 0.0,
            max_m: rail_length_m,
        },
        drive,
        friction,
    }))
}
