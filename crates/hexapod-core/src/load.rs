//! Reading a model end to end: parse (`model::file`), validate
//! (`model::validate`), then check the home pose with the kinematics — which
//! is why this lives above `kinematics` rather than inside `model`.

use std::path::Path;

use crate::kinematics;
use crate::model::validate::{self, Checker};
use crate::model::{Model, ModelError};

/// A home pose whose scaled Jacobian has a larger condition number is singular.
const SINGULAR_CONDITION: f64 = 1e8;

impl Model {
    /// Read and validate a model file.
    pub fn load(path: impl AsRef<Path>) -> Result<Model, ModelError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| ModelError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml_str(&text, path)
    }

    /// Validate a model given as TOML text; `source` names it in error messages.
    pub fn from_toml_str(text: &str, source: impl AsRef<Path>) -> Result<Model, ModelError> {
        let source = source.as_ref();
        let file = validate::parse(text, source)?;
        let mut model = validate::validate(&file, source)?;
        check_home(&Checker::new(source), &model)?;
        if model.passive_limits().is_some() {
            let mut data = model.make_data();
            let home = *model.home();
            kinematics::inverse_position(&model, &mut data, &home).expect("home was just checked");
            let axes = data.legs.map(|l| l.axis_b);
            model.set_passive_axes(axes);
        }
        Ok(model)
    }
}

/// The home pose must be reachable by every leg, put every actuated joint
/// inside its range and be far from singular.
fn check_home(ck: &Checker, model: &Model) -> Result<(), ModelError> {
    let mut data = model.make_data();
    let home = *model.home();
    let q = *kinematics::inverse_position(model, &mut data, &home).map_err(|e| {
        ck.invalid(
            "home",
            format!("a pose where {e}"),
            "a pose every leg reaches",
        )
    })?;
    if let Some((i, q)) = kinematics::first_out_of_range(model, &q) {
        let range = model.legs()[i].range;
        return Err(ck.invalid(
            "home",
            format!("leg {} at q = {q:.6} m", i + 1),
            &format!(
                "every joint inside its range [{}, {}] m",
                range.min_m, range.max_m
            ),
        ));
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
