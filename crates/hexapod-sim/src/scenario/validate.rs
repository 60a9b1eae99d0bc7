//! Raw scenario file → [`Scenario`]; every check names the file, the key, the
//! value and what was expected.

use std::path::Path;

use hexapod_control::adaptive_sliding::Adaptation;
use hexapod_control::identification::LeastSquaresSettings;
use hexapod_control::{
    AdaptiveSlidingGains, ComputedTorqueGains, DirectSlidingModeGains, JointPdGains, Switching,
};
use hexapod_core::dynamics::{self, FrictionMode};
use hexapod_core::input::{parse_toml, Checker, InvalidInput};
use hexapod_core::kinematics::{inverse_position, out_of_range};
use hexapod_core::model::{JointFriction, RigidInertia};
use hexapod_core::Model;
use nalgebra::{Matrix3, Vector3, Vector6};

use super::file::{ControllerFile, ScenarioFile, TrajectoryFile};
use super::{ControllerSpec, Limits, Scenario, ScenarioError};
use crate::actuator::ActuatorModel;
use crate::friction::PlantFriction;
use crate::plant::WrenchEvent;
use crate::sensor::{PoseEstimate, SensorSpec, VelocityEstimate};
use crate::trajectory::{Component, Plane, Trajectory};

/// Time step at which the reference is checked against the joint ranges [s].
const RANGE_CHECK_STEP_S: f64 = 1e-3;

pub(super) fn parse(text: &str, path: &Path) -> Result<ScenarioFile, ScenarioError> {
    parse_toml(text, path)
}

type Ck<'a> = Checker<'a, ScenarioError>;

impl InvalidInput for ScenarioError {
    fn invalid(path: &Path, key: &str, value: String, expected: &str) -> Self {
        ScenarioError::Invalid {
            path: path.to_path_buf(),
            key: key.to_string(),
            value,
            expected: expected.to_string(),
        }
    }

    fn parse(path: &Path, key: String, message: String) -> Self {
        ScenarioError::Parse {
            path: path.to_path_buf(),
            key,
            message,
        }
    }
}

/// A gain a controller kind cannot do without.
fn required(ck: &Ck, key: &str, v: Option<f64>, kind: &str) -> Result<f64, ScenarioError> {
    let x = v.ok_or_else(|| {
        ck.invalid(
            key,
            "missing",
            &format!("a value: a {kind} controller needs it"),
        )
    })?;
    ck.positive(key, x)
}

pub(super) fn validate(file: &ScenarioFile, path: &Path) -> Result<Scenario, ScenarioError> {
    let ck = Ck::new(path);
    let name = match &file.name {
        Some(n) if !n.trim().is_empty() => n.clone(),
        Some(_) => return Err(ck.invalid("name", "\"\"", "a non-empty name")),
        None => path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scenario".to_string()),
    };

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

    let trajectory = trajectory(&ck, &file.trajectory, &model)?;
    check_reference_in_range(&ck, &model, &trajectory, duration_s)?;
    let raw_controllers: Vec<(String, &ControllerFile)> =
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
    let mut controllers = Vec::new();
    for (key, c) in raw_controllers {
        let spec = controller(&ck, &key, c)?;
        let label = match &c.label {
            Some(l) if !l.trim().is_empty() => l.clone(),
            Some(_) => {
                return Err(ck.invalid(&format!("{key}.label"), "\"\"", "a non-empty label"))
            }
            None => spec.build(&model).name().to_string(),
        };
        if controllers
            .iter()
            .any(|e: &super::ControllerEntry| e.label == label)
        {
            return Err(ck.invalid(
                &format!("{key}.label"),
                format!("\"{label}\""),
                "a label no other controller has",
            ));
        }
        controllers.push(super::ControllerEntry { label, spec });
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
        controllers,
        plant_phases,
        friction,
        actuator,
        wrenches,
        sensors,
        initial_offset,
        initial_at_rest: file.initial.at_rest.unwrap_or(false),
        limits,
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
        components.push(Component::Sine {
            amplitude: ck.vector6(&format!("{key}.amplitude"), s.amplitude)?,
            period_s: ck.positive(&format!("{key}.period_s"), s.period_s)?,
            phase_rad: ck
                .vector6(&format!("{key}.phase_deg"), s.phase_deg.unwrap_or([0.0; 6]))?
                .map(f64::to_radians),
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

/// The pose of pose coordinates `x = [p; rpy]`.
fn pose_of(x: &Vector6<f64>) -> hexapod_core::Pose {
    hexapod_core::Pose::from_rpy(
        Vector3::new(x[0], x[1], x[2]),
        Vector3::new(x[3], x[4], x[5]),
    )
}

/// The reference must be reachable by every leg and keep every joint inside
/// its range for the whole run.
fn check_reference_in_range(
    ck: &Ck,
    model: &Model,
    traj: &Trajectory,
    duration_s: f64,
) -> Result<(), ScenarioError> {
    let mut data = model.make_data();
    let steps = (duration_s / RANGE_CHECK_STEP_S).ceil() as usize;
    for k in 0..=steps {
        let t = (k as f64 * RANGE_CHECK_STEP_S).min(duration_s);
        let (x, _, _) = traj.evaluate(t);
        if let Err(e) = inverse_position(model, &mut data, &pose_of(&x)) {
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
    let pose = pose_of(&(x0 + offset));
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

/// The keys a controller table may hold beside `kind` and `label`, and
/// whether each is set.
fn given_keys(c: &ControllerFile) -> [(&'static str, bool); 24] {
    [
        ("stiffness_n_m", c.stiffness_n_m.is_some()),
        ("damping_n_s_m", c.damping_n_s_m.is_some()),
        ("gravity_compensation", c.gravity_compensation.is_some()),
        ("natural_frequency_hz", c.natural_frequency_hz.is_some()),
        ("damping_ratio", c.damping_ratio.is_some()),
        ("hold_compensation", c.hold_compensation.is_some()),
        ("friction_compensation", c.friction_compensation.is_some()),
        ("lambda_per_s", c.lambda_per_s.is_some()),
        ("switching_gain", c.switching_gain.is_some()),
        ("switching", c.switching.is_some()),
        ("boundary_layer", c.boundary_layer.is_some()),
        ("friction_bound_n", c.friction_bound_n.is_some()),
        ("disturbance_bound", c.disturbance_bound.is_some()),
        ("reaching", c.reaching.is_some()),
        ("damping", c.damping.is_some()),
        ("adaptation_gain", c.adaptation_gain.is_some()),
        ("sigma", c.sigma.is_some()),
        ("robust", c.robust.is_some()),
        ("identification_damping", c.identification_damping.is_some()),
        (
            "identification_duration_s",
            c.identification_duration_s.is_some(),
        ),
        ("initial_estimates", c.initial_estimates.is_some()),
        ("adaptation", c.adaptation.is_some()),
        (
            "identification_filter_hz",
            c.identification_filter_hz.is_some(),
        ),
        ("initial_covariance", c.initial_covariance.is_some()),
    ]
}

fn controller(ck: &Ck, key: &str, c: &ControllerFile) -> Result<ControllerSpec, ScenarioError> {
    let k = |name: &str| format!("{key}.{name}");
    let allowed: &[&str] = match c.kind.as_str() {
        "joint-pd" => &["stiffness_n_m", "damping_n_s_m", "gravity_compensation"],
        "computed-torque" => &[
            "natural_frequency_hz",
            "damping_ratio",
            "hold_compensation",
            "friction_compensation",
        ],
        "direct-sliding-mode" => &[
            "lambda_per_s",
            "switching_gain",
            "switching",
            "boundary_layer",
        ],
        "adaptive-sliding" => &[
            "lambda_per_s",
            "boundary_layer",
            "friction_bound_n",
            "disturbance_bound",
            "reaching",
            "damping",
            "adaptation_gain",
            "sigma",
            "robust",
            "identification_damping",
            "identification_duration_s",
            "initial_estimates",
            "adaptation",
            "identification_filter_hz",
            "initial_covariance",
        ],
        other => return Err(ck.invalid(
            &k("kind"),
            format!("\"{other}\""),
            "\"joint-pd\", \"computed-torque\", \"direct-sliding-mode\" or \"adaptive-sliding\"",
        )),
    };
    let kind = c.kind.as_str();
    for (name, set) in given_keys(c) {
        if set && !allowed.contains(&name) {
            return Err(ck.invalid(
                &k(name),
                "given",
                &format!("no such key for a {kind} controller"),
            ));
        }
    }
    let opt =
        |name: &str, v: Option<f64>, default: f64| ck.positive(&k(name), v.unwrap_or(default));
    let spec = match kind {
        "joint-pd" => ControllerSpec::JointPd(JointPdGains {
            stiffness_n_m: required(ck, &k("stiffness_n_m"), c.stiffness_n_m, kind)?,
            damping_n_s_m: ck.non_negative(
                &k("damping_n_s_m"),
                c.damping_n_s_m.ok_or_else(|| {
                    ck.invalid(
                        &k("damping_n_s_m"),
                        "missing",
                        "a value: a joint-pd controller needs it",
                    )
                })?,
            )?,
            gravity_compensation: c.gravity_compensation.unwrap_or(true),
        }),
        "computed-torque" => ControllerSpec::ComputedTorque(ComputedTorqueGains {
            natural_frequency_hz: required(
                ck,
                &k("natural_frequency_hz"),
                c.natural_frequency_hz,
                kind,
            )?,
            damping_ratio: opt("damping_ratio", c.damping_ratio, 1.0)?,
            hold_compensation: c.hold_compensation.unwrap_or(true),
            friction: if c.friction_compensation.unwrap_or(true) {
                FrictionMode::Included
            } else {
                FrictionMode::Excluded
            },
        }),
        "direct-sliding-mode" => {
            let switching = match c.switching.as_deref().unwrap_or("sat") {
                "sign" => {
                    if c.boundary_layer.is_some() {
                        return Err(ck.invalid(
                            &k("boundary_layer"),
                            "given",
                            "no boundary layer with switching = \"sign\"",
                        ));
                    }
                    Switching::Sign
                }
                "sat" => Switching::Saturation {
                    boundary_layer: opt("boundary_layer", c.boundary_layer, 0.01)?,
                },
                other => {
                    return Err(ck.invalid(
                        &k("switching"),
                        format!("\"{other}\""),
                        "\"sign\" or \"sat\"",
                    ))
                }
            };
            ControllerSpec::DirectSlidingMode(DirectSlidingModeGains {
                lambda: required(ck, &k("lambda_per_s"), c.lambda_per_s, kind)?,
                switching_gain: required(ck, &k("switching_gain"), c.switching_gain, kind)?,
                switching,
            })
        }
        _ => {
            let paper = AdaptiveSlidingGains::paper();
            let identification = match (c.identification_damping, c.identification_duration_s) {
                (Some(d), Some(t)) => Some((
                    ck.positive(&k("identification_damping"), d)?,
                    ck.positive(&k("identification_duration_s"), t)?,
                )),
                (None, None) => None,
                _ => {
                    return Err(ck.invalid(
                        &k("identification_damping"),
                        "one of the pair",
                        "both identification_damping and identification_duration_s, or neither",
                    ))
                }
            };
            let p0 = ck.vector6(
                &k("initial_estimates"),
                c.initial_estimates.unwrap_or([0.0; 6]),
            )?;
            let adaptation = match c.adaptation.as_deref().unwrap_or("paper") {
                "paper" => {
                    for (name, set) in [
                        (
                            "identification_filter_hz",
                            c.identification_filter_hz.is_some(),
                        ),
                        ("initial_covariance", c.initial_covariance.is_some()),
                    ] {
                        if set {
                            return Err(ck.invalid(
                                &k(name),
                                "given",
                                "only with adaptation = \"least-squares\"",
                            ));
                        }
                    }
                    Adaptation::Paper
                }
                "least-squares" => Adaptation::LeastSquares(LeastSquaresSettings {
                    filter_hz: opt("identification_filter_hz", c.identification_filter_hz, 2.0)?,
                    initial_covariance: opt("initial_covariance", c.initial_covariance, 1e4)?,
                }),
                other => {
                    return Err(ck.invalid(
                        &k("adaptation"),
                        format!("\"{other}\""),
                        "\"paper\" or \"least-squares\"",
                    ))
                }
            };
            ControllerSpec::AdaptiveSliding(
                AdaptiveSlidingGains {
                    lambda: opt("lambda_per_s", c.lambda_per_s, paper.lambda)?,
                    boundary_layer: opt("boundary_layer", c.boundary_layer, paper.boundary_layer)?,
                    friction_bound_n: ck.non_negative(
                        &k("friction_bound_n"),
                        c.friction_bound_n.unwrap_or(paper.friction_bound_n),
                    )?,
                    disturbance_bound: ck.non_negative(
                        &k("disturbance_bound"),
                        c.disturbance_bound.unwrap_or(paper.disturbance_bound),
                    )?,
                    reaching: ck
                        .non_negative(&k("reaching"), c.reaching.unwrap_or(paper.reaching))?,
                    damping: opt("damping", c.damping, paper.damping)?,
                    adaptation_gain: ck.non_negative(
                        &k("adaptation_gain"),
                        c.adaptation_gain.unwrap_or(paper.adaptation_gain),
                    )?,
                    sigma: ck.non_negative(&k("sigma"), c.sigma.unwrap_or(paper.sigma))?,
                    robust: c.robust.unwrap_or(true),
                    identification,
                    adaptation,
                },
                p0,
            )
        }
    };
    Ok(spec)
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
        };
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
