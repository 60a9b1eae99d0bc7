//! Raw scenario file → [`Scenario`]; every check names the file, the key, the
//! value and what was expected.

use std::path::Path;

use hexapod_core::input::parse_toml;
use hexapod_core::model::JointFriction;
use hexapod_core::Model;
use nalgebra::Vector6;

use super::controllers::controller;
use super::error::Ck;
use super::faults::{faults, supervisor};
use super::file::ScenarioFile;
use super::plant::{payloads, sensors};
use super::reference_check::{check_reference_in_range, check_start, trajectory};
use super::{ControllerEntry, Limits, Scenario, ScenarioError};
use crate::actuator::ActuatorModel;
use crate::friction::PlantFriction;
use crate::plant::WrenchEvent;
use crate::trajectory::Trajectory;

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
            for table in super::cueing::tables(&ck, c)? {
                let key = &table.key;
                let plan = super::cueing::plan(&ck, &table, path)?;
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
                if !plan.config.plans_ahead() {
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
