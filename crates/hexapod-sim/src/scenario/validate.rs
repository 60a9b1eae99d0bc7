//! Raw scenario file → [`Scenario`]; every check names the file, the key, the
//! value and what was expected.

use std::path::Path;

use std::ops::Range;
use std::sync::Arc;

use hexapod_control::{registry, ConfigError};
use hexapod_core::dynamics;
use hexapod_core::input::parse_toml;
use hexapod_core::kinematics::{inverse_position, out_of_range};
use hexapod_core::model::{JointFriction, RigidInertia};
use hexapod_core::Model;
use nalgebra::{Matrix3, Vector3, Vector6};

use super::error::Ck;
use super::file::{BeliefFile, ScenarioFile, TrajectoryFile};
use super::{ControllerEntry, Limits, Scenario, ScenarioError};
use crate::actuator::ActuatorModel;
use crate::fault::{Fault, FaultKind};
use crate::friction::PlantFriction;
use crate::plant::WrenchEvent;
use crate::sensor::{PoseEstimate, SensorSpec, VelocityEstimate};
use crate::supervisor::{Reaction, SupervisorSpec};
use crate::trajectory::{Component, Plane, Trajectory, Window};

/// Time step at which the reference is checked against the joint ranges [s].
const RANGE_CHECK_STEP_S: f64 = 1e-3;

/// The reference is checked at no more than this many instants (for runs
/// longer than 1000 s, every `duration/RANGE_CHECK_SAMPLES`), so that the
/// check stays within about a second; the loop checks every step anyway.
const RANGE_CHECK_SAMPLES: f64 = 1e6;

/// The most memory a run's recording may take [bytes]: every tick's row is
/// kept until the run ends.
const MAX_RECORDING_BYTES: f64 = 4.0 * 1024.0 * 1024.0 * 1024.0;

/// Columns a row holds beyond the standard ones, at most, for the estimate
/// (a controller's signals).
const SIGNAL_COLUMNS_ESTIMATE: usize = 64;

pub(super) fn parse(text: &str, path: &Path) -> Result<ScenarioFile, ScenarioError> {
    parse_toml(text, path)
}

pub(super) fn validate(
    file: &ScenarioFile,
    path: &Path,
    text: &str,
) -> Result<Scenario, ScenarioError> {
    let ck = Ck::new(path);
    let name = match &file.name {
        Some(n) => n.clone(),
        None => path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scenario".to_string()),
    };
    // the name becomes a folder: letters, digits, `.`, `_`, `-`, not
    // starting with a dot (no `..`, no separators, no absolute path)
    let safe = !name.is_empty()
        && name.len() <= 100
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-'));
    if !safe {
        return Err(ck.invalid(
            "name",
            format!("{name:?}"),
            "a name for the output folder: up to 100 letters, digits, '.', '_' or '-', not starting with '.'",
        ));
    }

    // the model, relative to the scenario file
    let model_path = path.parent().unwrap_or(Path::new(".")).join(&file.model);
    let model = Model::load(&model_path).map_err(|source| ScenarioError::Model {
        path: path.to_path_buf(),
        source,
    })?;

    let duration_s = ck.positive("duration_s", file.duration_s)?;
    let control_hz = ck.positive("rates.control_hz", file.rates.control_hz.unwrap_or(1000.0))?;
    let substeps = file.rates.substeps.unwrap_or(1);
    if !(1..=1000).contains(&substeps) {
        return Err(ck.invalid("rates.substeps", substeps, "a whole number from 1 to 1000"));
    }
    if (duration_s * control_hz).round() < 1.0 {
        return Err(ck.invalid("duration_s", duration_s, "at least one control period"));
    }
    // every row is kept until the run ends: bound the run before it starts
    let ticks = (duration_s * control_hz).round();
    let row_bytes = (8 * (crate::columns::Columns::STANDARD + SIGNAL_COLUMNS_ESTIMATE)) as f64;
    if ticks * row_bytes > MAX_RECORDING_BYTES {
        return Err(ck.invalid(
            "duration_s",
            format!(
                "{duration_s} s at rates.control_hz = {control_hz} Hz, {ticks:.3e} ticks needing about {:.1} GB to record",
                ticks * row_bytes / 1e9
            ),
            &format!(
                "a run of at most {:.3e} ticks (duration_s × control_hz), whose recording fits in {:.1} GB",
                (MAX_RECORDING_BYTES / row_bytes).floor(),
                MAX_RECORDING_BYTES / 1e9
            ),
        ));
    }

    let (trajectory, cueing, cueings) = match (&file.trajectory, &file.cueing) {
        (Some(t), None) => (trajectory(&ck, t, &model)?, None, Vec::new()),
        (None, Some(c)) => {
            let mut plans = Vec::new();
            for (key, table) in super::cueing::tables(&ck, c)? {
                let plan = super::cueing::plan(&ck, &key, &table, path)?;
                if let Some(other) = plans.iter().find(|p: &&crate::scenario::CueingSpec| {
                    p.label == plan.label || super::slug(&p.label) == super::slug(&plan.label)
                }) {
                    return Err(ck.invalid(
                        &format!("{key}.label"),
                        format!("\"{}\"", plan.label),
                        &format!(
                            "a label no other cueing table has, nor one naming the same folder (\"{}\")",
                            other.label
                        ),
                    ));
                }
                plans.push(plan);
            }
            // every law made once, not stepped, so that one that cannot be
            // is refused now (the clairvoyant reference's plan of the whole
            // run is made when its run starts); each runs in its run's loop
            for (i, plan) in plans.iter().enumerate() {
                if plan.law != "clairvoyant" {
                    crate::reference::build_law(plan, &model, duration_s).map_err(|e| {
                        ck.invalid(&format!("cueing[{i}]"), e.to_string(), "a law that can run")
                    })?;
                }
            }
            // the reference until the law's first cue: home, at rest
            let home = model.home();
            let (p, rpy) = (home.position_m, home.rpy_rad());
            let at_home = Trajectory {
                base: Vector6::new(p.x, p.y, p.z, rpy.x, rpy.y, rpy.z),
                components: Vec::new(),
            };
            (at_home, Some(plans[0].clone()), plans)
        }
        (Some(_), Some(_)) => {
            return Err(ck.invalid(
                "cueing",
                "a [cueing] table beside [trajectory]",
                "either a [trajectory] or a [cueing] table: the cueing law makes the reference",
            ))
        }
        (None, None) => {
            return Err(ck.invalid(
                "trajectory",
                "missing",
                "a [trajectory] table, or a [cueing] table whose law makes the reference",
            ))
        }
    };
    check_reference_in_range(&ck, &model, &trajectory, duration_s)?;
    let tables: Vec<(String, &toml::Spanned<toml::Table>)> =
        match (&file.controller, &file.controllers) {
            (Some(c), None) => vec![("controller".to_string(), c)],
            (None, Some(list)) if !list.is_empty() => list
                .iter()
                .enumerate()
                .map(|(k, c)| (format!("controllers[{k}]"), c))
                .collect(),
            _ => {
                return Err(ck.invalid(
                    "controller",
                    "missing or doubled",
                    "one `[controller]` table or a non-empty `[[controllers]]` list",
                ))
            }
        };
    let mut controllers: Vec<ControllerEntry> = Vec::new();
    for (key, table) in tables {
        let entry = controller(path, text, &key, table, &model)?;
        if entry.slug().is_empty() {
            return Err(ck.invalid(
                &format!("{key}.label"),
                format!("\"{}\"", entry.label),
                "a label with a letter or a digit (it names the run's folder)",
            ));
        }
        if let Some(other) = controllers
            .iter()
            .find(|e| e.label == entry.label || e.slug() == entry.slug())
        {
            return Err(ck.invalid(
                &format!("{key}.label"),
                format!("\"{}\"", entry.label),
                &format!(
                    "a label no other controller has, nor one that names the same folder \
                     (\"{}\" and this one both write to '{}')",
                    other.label,
                    entry.slug()
                ),
            ));
        }
        controllers.push(entry);
    }
    // several cueing laws: a run for each law and controller
    if cueings.len() > 1 {
        let several = controllers.len() > 1;
        controllers = cueings
            .iter()
            .enumerate()
            .flat_map(|(i, c)| {
                controllers.iter().map(move |e| ControllerEntry {
                    label: if several {
                        format!("{} / {}", c.label, e.label)
                    } else {
                        c.label.clone()
                    },
                    cueing: Some(i),
                    ..e.clone()
                })
            })
            .collect();
    }
    let plant_phases = payloads(&ck, file, &model)?;

    // friction: the model's law, each coefficient replaceable
    let fr = &file.plant.friction;
    let mut joints = [JointFriction {
        coulomb_n: 0.0,
        static_n: 0.0,
        stribeck_velocity_m_s: 1.0,
        viscous_n_s_m: 0.0,
        smoothing_m_s: 0.0,
    }; 6];
    let scale = ck.non_negative("plant.friction.scale", fr.scale.unwrap_or(1.0))?;
    for (joint, leg) in joints.iter_mut().zip(model.legs()) {
        let m = leg.friction;
        let coulomb_n = ck.non_negative(
            "plant.friction.coulomb_n",
            fr.coulomb_n.unwrap_or(m.coulomb_n),
        )?;
        // a Coulomb force given without a static one keeps the model's rise
        let static_default = m.static_n - m.coulomb_n + coulomb_n;
        *joint = JointFriction {
            coulomb_n,
            static_n: ck.non_negative(
                "plant.friction.static_n",
                fr.static_n.unwrap_or(static_default),
            )?,
            stribeck_velocity_m_s: ck.positive(
                "plant.friction.stribeck_velocity_m_s",
                fr.stribeck_velocity_m_s.unwrap_or(m.stribeck_velocity_m_s),
            )?,
            viscous_n_s_m: ck.non_negative(
                "plant.friction.viscous_n_s_m",
                fr.viscous_n_s_m.unwrap_or(m.viscous_n_s_m),
            )?,
            smoothing_m_s: ck.non_negative(
                "plant.friction.smoothing_m_s",
                fr.smoothing_m_s.unwrap_or(m.smoothing_m_s),
            )?,
        };
        joint.coulomb_n *= scale;
        joint.static_n *= scale;
        joint.viscous_n_s_m *= scale;
    }
    let drift_amplitude = ck.non_negative(
        "plant.friction.drift_amplitude",
        fr.drift_amplitude.unwrap_or(0.0),
    )?;
    if drift_amplitude >= 1.0 {
        return Err(ck.invalid(
            "plant.friction.drift_amplitude",
            drift_amplitude,
            "a fraction below 1",
        ));
    }
    let friction = PlantFriction {
        joints,
        drift_amplitude,
        drift_period_s: ck.positive(
            "plant.friction.drift_period_s",
            fr.drift_period_s.unwrap_or(1.0),
        )?,
    };

    // actuators
    let limited = file.plant.actuator.force_limit.unwrap_or(true);
    let actuator = ActuatorModel {
        limit_n: Vector6::from_fn(|i, _| {
            if limited {
                model.legs()[i].drive.peak_force_n()
            } else {
                f64::INFINITY
            }
        }),
        lag_s: ck.non_negative(
            "plant.actuator.lag_s",
            file.plant.actuator.lag_s.unwrap_or(0.0),
        )?,
    };

    // wrenches
    let mut wrenches = Vec::new();
    for (k, w) in file.plant.wrench.iter().enumerate() {
        let key = format!("plant.wrench[{k}]");
        let f = ck.array(&format!("{key}.force_n"), w.force_n.unwrap_or([0.0; 3]))?;
        let m = ck.array(
            &format!("{key}.moment_n_m"),
            w.moment_n_m.unwrap_or([0.0; 3]),
        )?;
        wrenches.push(WrenchEvent {
            start_s: ck.non_negative(&format!("{key}.start_s"), w.start_s)?,
            duration_s: ck.positive(&format!("{key}.duration_s"), w.duration_s)?,
            wrench: Vector6::new(f[0], f[1], f[2], m[0], m[1], m[2]),
        });
    }

    let sensors = sensors(&ck, file)?;
    let initial_offset = ck.vector6("initial.offset", file.initial.offset.unwrap_or([0.0; 6]))?;
    check_start(&ck, &plant_phases[0].1, &trajectory, &initial_offset)?;
    let limits = Limits {
        max_position_error_m: file
            .limits
            .max_position_error_m
            .map(|x| ck.positive("limits.max_position_error_m", x))
            .transpose()?,
        max_orientation_error_rad: file
            .limits
            .max_orientation_error_rad
            .map(|x| ck.positive("limits.max_orientation_error_rad", x))
            .transpose()?,
        max_force_n: file
            .limits
            .max_force_n
            .map(|x| ck.positive("limits.max_force_n", x))
            .transpose()?,
    };

    let from_s = ck.non_negative("evaluation.from_s", file.evaluation.from_s.unwrap_or(0.0))?;
    let to_s = ck.positive(
        "evaluation.to_s",
        file.evaluation.to_s.unwrap_or(duration_s),
    )?;
    if from_s >= to_s || to_s > duration_s {
        return Err(ck.invalid(
            "evaluation",
            format!("[{from_s}, {to_s}) s"),
            &format!("a window with from_s < to_s ≤ duration_s = {duration_s} s"),
        ));
    }

    let faults = faults(&ck, file, duration_s)?;
    let supervisor = supervisor(&ck, file)?;

    Ok(Scenario {
        name,
        description: file.description.clone(),
        path: path.to_path_buf(),
        model,
        duration_s,
        seed: file.seed,
        control_hz,
        substeps: substeps as usize,
        trajectory,
        cueing,
        cueings,
        controllers,
        comparison: file.comparison,
        plant_phases,
        friction,
        actuator,
        wrenches,
        sensors,
        initial_offset,
        initial_at_rest: file.initial.at_rest.unwrap_or(false),
        limits,
        evaluation_s: (from_s, to_s),
        faults,
        supervisor,
    })
}

fn trajectory(ck: &Ck, t: &TrajectoryFile, model: &Model) -> Result<Trajectory, ScenarioError> {
    let home = model.home();
    let p = match t.base_position_m {
        Some(p) => ck.array("trajectory.base_position_m", p)?,
        None => home.position_m.into(),
    };
    let rpy = match t.base_rpy_deg {
        Some(r) => ck.array("trajectory.base_rpy_deg", r)?.map(f64::to_radians),
        None => home.rpy_rad().into(),
    };
    let mut components = Vec::new();
    for (k, s) in t.sine.iter().enumerate() {
        let key = format!("trajectory.sine[{k}]");
        let window = match (s.start_s, s.end_s, s.ramp_s) {
            (None, None, None) => None,
            (Some(start), Some(end), ramp) => {
                let start_s = ck.non_negative(&format!("{key}.start_s"), start)?;
                let end_s = ck.positive(&format!("{key}.end_s"), end)?;
                let ramp_s = ck.non_negative(&format!("{key}.ramp_s"), ramp.unwrap_or(0.0))?;
                if end_s <= start_s || 2.0 * ramp_s > end_s - start_s {
                    return Err(ck.invalid(
                        &format!("{key}.end_s"),
                        end_s,
                        &format!(
                            "an end after start_s = {start_s} s by at least twice ramp_s = {ramp_s} s"
                        ),
                    ));
                }
                Some(Window {
                    start_s,
                    end_s,
                    ramp_s,
                })
            }
            _ => {
                return Err(ck.invalid(
                    &format!("{key}.start_s"),
                    "one of start_s, end_s alone or ramp_s without them",
                    "both start_s and end_s (and optionally ramp_s), or none of them",
                ))
            }
        };
        components.push(Component::Sine {
            amplitude: ck.vector6(&format!("{key}.amplitude"), s.amplitude)?,
            period_s: ck.positive(&format!("{key}.period_s"), s.period_s)?,
            phase_rad: ck
                .vector6(&format!("{key}.phase_deg"), s.phase_deg.unwrap_or([0.0; 6]))?
                .map(f64::to_radians),
            window,
        });
    }
    for (k, c) in t.circle.iter().enumerate() {
        let key = format!("trajectory.circle[{k}]");
        let plane = match c.plane.as_deref().unwrap_or("xy") {
            "xy" => Plane::Xy,
            "xz" => Plane::Xz,
            "yz" => Plane::Yz,
            other => {
                return Err(ck.invalid(
                    &format!("{key}.plane"),
                    format!("\"{other}\""),
                    "\"xy\", \"xz\" or \"yz\"",
                ))
            }
        };
        components.push(Component::Circle {
            radius_m: ck.positive(&format!("{key}.radius_m"), c.radius_m)?,
            period_s: ck.positive(&format!("{key}.period_s"), c.period_s)?,
            plane,
            phase_rad: ck
                .finite(&format!("{key}.phase_deg"), c.phase_deg.unwrap_or(0.0))?
                .to_radians(),
            start_s: ck.non_negative(&format!("{key}.start_s"), c.start_s.unwrap_or(0.0))?,
            ramp_s: ck.non_negative(&format!("{key}.ramp_s"), c.ramp_s.unwrap_or(0.0))?,
        });
    }
    for (k, s) in t.step.iter().enumerate() {
        let key = format!("trajectory.step[{k}]");
        components.push(Component::Step {
            offset: ck.vector6(&format!("{key}.offset"), s.offset)?,
            start_s: ck.non_negative(&format!("{key}.start_s"), s.start_s)?,
            duration_s: ck.positive(&format!("{key}.duration_s"), s.duration_s)?,
        });
    }
    for (k, c) in t.constant.iter().enumerate() {
        components.push(Component::Constant {
            offset: ck.vector6(&format!("trajectory.constant[{k}].offset"), c.offset)?,
        });
    }
    Ok(Trajectory {
        base: Vector6::new(p[0], p[1], p[2], rpy[0], rpy[1], rpy[2]),
        components,
    })
}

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
fn check_start(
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

/// The line (1-based) of `key` in the table whose header spans `span` of
/// `text` (its keys run to the next header), or the header's line.
fn key_line(text: &str, span: &Range<usize>, key: &str) -> usize {
    let start = span.start.min(text.len());
    let header_line = text[..start].matches('\n').count() + 1;
    let name = key.split(['.', '[']).next().unwrap_or("");
    text[start..]
        .lines()
        .enumerate()
        .skip(1)
        .take_while(|(_, l)| !l.trim_start().starts_with('['))
        .find(|(_, l)| {
            l.trim_start()
                .strip_prefix(name)
                .is_some_and(|rest| rest.trim_start().starts_with('='))
        })
        .map(|(k, _)| header_line + k)
        .unwrap_or(header_line)
}

/// One controller table: `kind` and `label`, its `[belief]`, and the rest
/// read by the controller itself. Errors name `key.` and the line.
fn controller(
    path: &Path,
    text: &str,
    key: &str,
    spanned: &toml::Spanned<toml::Table>,
    model: &hexapod_core::Model,
) -> Result<ControllerEntry, ScenarioError> {
    let span = spanned.span();
    let mut table = spanned.get_ref().clone();
    let at = |inner: &str, value: String, expected: String| ScenarioError::Invalid {
        path: path.to_path_buf(),
        key: format!("{key}.{inner}"),
        line: Some(key_line(text, &span, inner)),
        value,
        expected,
    };
    let kind = match table.remove("kind") {
        Some(toml::Value::String(k)) => k,
        Some(other) => {
            return Err(at(
                "kind",
                other.to_string(),
                "a string naming the controller".into(),
            ))
        }
        None => {
            return Err(at(
                "kind",
                "missing".into(),
                "the kind of controller".into(),
            ))
        }
    };
    let label = match table.remove("label") {
        Some(toml::Value::String(l)) if !l.trim().is_empty() => Some(l),
        Some(other) => return Err(at("label", other.to_string(), "a non-empty label".into())),
        None => None,
    };
    let belief = match table.remove("belief") {
        Some(value) => belief(path, text, key, &span, value)?,
        None => hexapod_core::Belief::default(),
    };
    let config = registry::configure(&kind, &table)
        .and_then(|c| c.check(model).map(|()| c))
        .map_err(|e| match e {
            ConfigError::Invalid {
                key: inner,
                value,
                expected,
            } => at(&inner, value, expected),
            ConfigError::Parse {
                key: inner,
                message,
            } => ScenarioError::Parse {
                path: path.to_path_buf(),
                key: format!("{key}.{inner}").trim_end_matches('.').to_string(),
                message: format!(
                    "line {}: {}",
                    key_line(text, &span, &inner),
                    message.split_whitespace().collect::<Vec<_>>().join(" ")
                ),
            },
        })?;
    Ok(ControllerEntry {
        label: label.unwrap_or_else(|| config.name()),
        config: Arc::from(config),
        belief,
        cueing: None,
    })
}

/// A controller's `[belief]`: factors in [0, 10] on what its model holds.
fn belief(
    path: &Path,
    text: &str,
    key: &str,
    span: &Range<usize>,
    value: toml::Value,
) -> Result<hexapod_core::Belief, ScenarioError> {
    let raw: BeliefFile =
        serde_path_to_error::deserialize(value).map_err(|e| ScenarioError::Parse {
            path: path.to_path_buf(),
            key: format!("{key}.belief.{}", e.path())
                .trim_end_matches(".")
                .to_string(),
            message: format!(
                "line {}: {}",
                key_line(text, span, "belief"),
                e.inner()
                    .to_string()
                    .split_whitespace()
                    .collect::<Vec<_>>()
                    .join(" ")
            ),
        })?;
    let ck = Ck::new(path);
    let factor = |name: &str, v: Option<f64>| -> Result<f64, ScenarioError> {
        let k = format!("{key}.belief.{name}");
        let x = ck.non_negative(&k, v.unwrap_or(1.0))?;
        if x > 10.0 {
            return Err(ck.invalid(&k, x, "a factor from 0 to 10"));
        }
        Ok(x)
    };
    Ok(hexapod_core::Belief {
        mass_scale: factor("mass_scale", raw.mass_scale)?,
        com_scale: factor("com_scale", raw.com_scale)?,
        inertia_scale: factor("inertia_scale", raw.inertia_scale)?,
        legs_scale: factor("legs_scale", raw.legs_scale)?,
    })
}

fn payloads(
    ck: &Ck,
    file: &ScenarioFile,
    model: &Model,
) -> Result<Vec<(f64, Model)>, ScenarioError> {
    let mut phases = vec![(0.0, model.clone())];
    let mut last_t = -1.0;
    for (k, p) in file.plant.payload.iter().enumerate() {
        let key = format!("plant.payload[{k}]");
        let at = ck.non_negative(&format!("{key}.at_s"), p.at_s)?;
        if at <= last_t {
            return Err(ck.invalid(&format!("{key}.at_s"), at, "times in increasing order"));
        }
        last_t = at;
        let base = model.platform();
        let inertia = match p.inertia_kg_m2 {
            Some(d) => {
                let d = ck.array(&format!("{key}.inertia_kg_m2"), d)?;
                Matrix3::from_diagonal(&Vector3::from(d))
            }
            None => base.inertia_com_kg_m2,
        } * ck.positive(
            &format!("{key}.inertia_scale"),
            p.inertia_scale.unwrap_or(1.0),
        )?;
        let body = RigidInertia {
            mass_kg: p.mass_kg.unwrap_or(base.mass_kg),
            com_m: match p.com_m {
                Some(c) => Vector3::from(ck.array(&format!("{key}.com_m"), c)?),
                None => base.com_m,
            },
            inertia_com_kg_m2: inertia,
        };
        let true_model = model
            .with_platform(body)
            .map_err(|e| ck.invalid(&key, "a platform", &format!("a physical platform ({e})")))?;
        if at == 0.0 {
            phases[0] = (0.0, true_model);
        } else {
            phases.push((at, true_model));
        }
    }
    Ok(phases)
}

fn sensors(ck: &Ck, file: &ScenarioFile) -> Result<SensorSpec, ScenarioError> {
    let s = &file.sensors;
    let velocity = match s.velocity.as_deref().unwrap_or("ideal") {
        "ideal" => VelocityEstimate::Ideal,
        "difference" => VelocityEstimate::Difference,
        "filtered" => VelocityEstimate::Filtered {
            cutoff_hz: ck.positive(
                "sensors.velocity_cutoff_hz",
                s.velocity_cutoff_hz.unwrap_or(100.0),
            )?,
        },
        other => {
            return Err(ck.invalid(
                "sensors.velocity",
                format!("\"{other}\""),
                "\"ideal\", \"difference\" or \"filtered\"",
            ))
        }
    };
    if !matches!(velocity, VelocityEstimate::Filtered { .. }) && s.velocity_cutoff_hz.is_some() {
        return Err(ck.invalid(
            "sensors.velocity_cutoff_hz",
            "given",
            "only with velocity = \"filtered\"",
        ));
    }
    let pose = match s.pose.as_deref().unwrap_or("ideal") {
        "ideal" => PoseEstimate::Ideal,
        "forward-kinematics" => PoseEstimate::ForwardKinematics,
        other => {
            return Err(ck.invalid(
                "sensors.pose",
                format!("\"{other}\""),
                "\"ideal\" or \"forward-kinematics\"",
            ))
        }
    };
    Ok(SensorSpec {
        resolution_m: ck.non_negative(
            "sensors.encoder_resolution_m",
            s.encoder_resolution_m.unwrap_or(0.0),
        )?,
        noise_m: ck.non_negative("sensors.encoder_noise_m", s.encoder_noise_m.unwrap_or(0.0))?,
        velocity,
        pose,
    })
}

/// `[[faults]]`: each kind with its own keys, legs 1-based in the file.
fn faults(ck: &Ck, file: &ScenarioFile, duration_s: f64) -> Result<Vec<Fault>, ScenarioError> {
    let mut out = Vec::new();
    for (k, f) in file.faults.iter().enumerate() {
        let key = format!("faults[{k}]");
        let from_s = ck.non_negative(&format!("{key}.at_s"), f.at_s)?;
        if from_s >= duration_s {
            return Err(ck.invalid(
                &format!("{key}.at_s"),
                from_s,
                &format!("a time inside the run (duration_s = {duration_s} s)"),
            ));
        }
        let to_s = match f.duration_s {
            Some(d) => from_s + ck.positive(&format!("{key}.duration_s"), d)?,
            None => f64::INFINITY,
        };
        let leg = || -> Result<usize, ScenarioError> {
            match f.leg {
                Some(l @ 1..=6) => Ok(l as usize - 1),
                Some(l) => Err(ck.invalid(&format!("{key}.leg"), l, "a leg from 1 to 6")),
                None => Err(ck.invalid(
                    &format!("{key}.leg"),
                    "missing",
                    "the leg (1 to 6) that fails",
                )),
            }
        };
        let need = |name: &str, v: Option<f64>| -> Result<f64, ScenarioError> {
            v.ok_or_else(|| {
                ck.invalid(
                    &format!("{key}.{name}"),
                    "missing",
                    &format!("a value: a \"{}\" fault needs it", f.kind),
                )
            })
        };
        let given: [(&str, bool); 6] = [
            ("leg", f.leg.is_some()),
            ("offset_m", f.offset_m.is_some()),
            ("noise_m", f.noise_m.is_some()),
            ("fraction", f.fraction.is_some()),
            ("limit_n", f.limit_n.is_some()),
            ("delay_s", f.delay_s.is_some()),
        ];
        let (kind, uses): (FaultKind, &[&str]) = match f.kind.as_str() {
            "encoder-freeze" => (FaultKind::EncoderFreeze { leg: leg()? }, &["leg"]),
            "encoder-jump" => (
                FaultKind::EncoderJump {
                    leg: leg()?,
                    offset_m: ck.finite(&format!("{key}.offset_m"), need("offset_m", f.offset_m)?)?,
                },
                &["leg", "offset_m"],
            ),
            "encoder-dropout" => (FaultKind::EncoderDropout { leg: leg()? }, &["leg"]),
            "noise-burst" => (
                FaultKind::NoiseBurst {
                    noise_m: ck.positive(&format!("{key}.noise_m"), need("noise_m", f.noise_m)?)?,
                },
                &["noise_m"],
            ),
            "drive-loss" => {
                let fraction = ck.non_negative(&format!("{key}.fraction"), f.fraction.unwrap_or(0.0))?;
                if fraction >= 1.0 {
                    return Err(ck.invalid(&format!("{key}.fraction"), fraction, "a share from 0 to below 1"));
                }
                (FaultKind::DriveLoss { leg: leg()?, fraction }, &["leg", "fraction"])
            }
            "drive-saturation" => (
                FaultKind::DriveSaturation {
                    leg: leg()?,
                    limit_n: ck.non_negative(&format!("{key}.limit_n"), need("limit_n", f.limit_n)?)?,
                },
                &["leg", "limit_n"],
            ),
            "command-delay" => {
                let delay_s = ck.positive(&format!("{key}.delay_s"), need("delay_s", f.delay_s)?)?;
                if delay_s > duration_s {
                    return Err(ck.invalid(
                        &format!("{key}.delay_s"),
                        delay_s,
                        &format!("a delay no longer than the run (duration_s = {duration_s} s)"),
                    ));
                }
                (FaultKind::CommandDelay { delay_s }, &["delay_s"])
            }
            other => {
                return Err(ck.invalid(
                    &format!("{key}.kind"),
                    format!("\"{other}\""),
                    "\"encoder-freeze\", \"encoder-jump\", \"encoder-dropout\", \"noise-burst\", \"drive-loss\", \"drive-saturation\" or \"command-delay\"",
                ))
            }
        };
        if let Some((name, _)) = given.iter().find(|(n, g)| *g && !uses.contains(n)) {
            return Err(ck.invalid(
                &format!("{key}.{name}"),
                "given",
                &format!("only with the faults that use it, not with \"{}\"", f.kind),
            ));
        }
        out.push(Fault { kind, from_s, to_s });
    }
    Ok(out)
}

/// `[supervisor]`.
fn supervisor(ck: &Ck, file: &ScenarioFile) -> Result<Option<SupervisorSpec>, ScenarioError> {
    let Some(s) = &file.supervisor else {
        return Ok(None);
    };
    let reaction = match s.reaction.as_str() {
        "hold" => Reaction::Hold,
        "home" => Reaction::Home,
        "cut" => Reaction::Cut,
        other => {
            return Err(ck.invalid(
                "supervisor.reaction",
                format!("\"{other}\""),
                "\"hold\", \"home\" or \"cut\"",
            ))
        }
    };
    let loop_key = |name: &str, v: Option<f64>| -> Result<f64, ScenarioError> {
        match (reaction, v) {
            (Reaction::Cut, None) => Ok(0.0),
            (Reaction::Cut, Some(_)) => Err(ck.invalid(
                &format!("supervisor.{name}"),
                "given",
                "only with reaction = \"hold\" or \"home\"",
            )),
            (_, Some(x)) => ck.positive(&format!("supervisor.{name}"), x),
            (_, None) => Err(ck.invalid(
                &format!("supervisor.{name}"),
                "missing",
                "a value: holding or going home closes a loop on the joints",
            )),
        }
    };
    Ok(Some(SupervisorSpec {
        soft_margin_m: ck
            .non_negative("supervisor.soft_margin_m", s.soft_margin_m.unwrap_or(0.02))?,
        braking_m_s2: ck.positive("supervisor.braking_m_s2", s.braking_m_s2.unwrap_or(5.0))?,
        max_joint_speed_m_s: s
            .max_joint_speed_m_s
            .map(|v| ck.positive("supervisor.max_joint_speed_m_s", v))
            .transpose()?,
        max_force_rate_n_s: s
            .max_force_rate_n_s
            .map(|v| ck.positive("supervisor.max_force_rate_n_s", v))
            .transpose()?,
        max_following_error_m: s
            .max_following_error_m
            .map(|v| ck.positive("supervisor.max_following_error_m", v))
            .transpose()?,
        watchdog: s.watchdog.unwrap_or(true),
        reaction,
        stiffness_n_m: loop_key("stiffness_n_m", s.stiffness_n_m)?,
        damping_n_s_m: loop_key("damping_n_s_m", s.damping_n_s_m)?,
        home_time_s: ck.positive("supervisor.home_time_s", s.home_time_s.unwrap_or(3.0))?,
    }))
}
