//! Raw scenario file → [`Scenario`]; every check names the file, the key, the
//! value and what was expected.

use std::path::Path;

use hexapod_core::input::parse_toml;
use hexapod_core::Model;
use nalgebra::Vector6;

use super::controllers::controller;
use super::error::Ck;
use super::file::ScenarioFile;
use super::reference_check::{check_reference_in_range, check_start};
use super::section::faults;
use super::{ControllerEntry, Scenario, ScenarioError};
use crate::trajectory::Trajectory;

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
    let (control_hz, substeps) = file.rates.check(&ck, duration_s)?;

    let (trajectory, cueings) = match (&file.trajectory, &file.cueing) {
        (Some(t), None) => (t.check(&ck, &model, 1.0 / control_hz)?, Vec::new()),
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
            (at_home, plans)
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
    check_reference_in_range(&ck, &model, &trajectory, duration_s, 1.0 / control_hz)?;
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
    // a cueing scenario: a run for each law and controller, named by the
    // law where there are several laws
    if !cueings.is_empty() {
        let several_laws = cueings.len() > 1;
        let several = controllers.len() > 1;
        controllers = cueings
            .iter()
            .flat_map(|c| {
                controllers.iter().map(move |e| ControllerEntry {
                    label: match (several_laws, several) {
                        (false, _) => e.label.clone(),
                        (true, false) => c.label.clone(),
                        (true, true) => format!("{} / {}", c.label, e.label),
                    },
                    cueing: Some(c.clone()),
                    ..e.clone()
                })
            })
            .collect();
    }
    // each section checked by its own reader (`section/`)
    let plant_phases = file.plant.payloads(&ck, &model)?;
    let friction = file.plant.friction.check(&ck, &model)?;
    let actuator = file.plant.actuator.check(&ck, &model)?;
    let wrenches = file.plant.wrenches(&ck)?;
    let sensors = file.sensors.check(&ck, &model)?;
    let initial_offset = file.initial.check(&ck)?;
    check_start(&ck, &plant_phases[0].1, &trajectory, &initial_offset)?;
    let limits = file.limits.check(&ck)?;
    let evaluation_s = file.evaluation.check(&ck, duration_s)?;
    let faults = faults::faults(&ck, &file.faults, duration_s, &actuator.limit_n)?;
    let supervisor = file
        .supervisor
        .as_ref()
        .map(|s| s.check(&ck, &model))
        .transpose()?;

    Ok(Scenario {
        name,
        description: file.description.clone(),
        path: path.to_path_buf(),
        model,
        duration_s,
        seed: file.seed,
        control_hz,
        substeps,
        trajectory,
        cueings,
        controllers,
        comparison: file.comparison,
        plant_phases,
        friction,
        actuator,
        wrenches,
        sensors,
        initial_offset,
        initial_at_rest: file.initial.at_rest,
        limits,
        evaluation_s,
        faults,
        supervisor,
    })
}
