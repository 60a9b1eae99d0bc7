//! One file per subcommand.

pub mod check;
pub mod design;
pub mod dynamics;
pub mod export;
pub mod fk;
pub mod ik;
pub mod reproduce;
pub mod simulate;
pub mod sweep;

use anyhow::{Context, Result};
use hexapod_core::Model;
use std::path::Path;

/// Load a model; the error already names the file and key.
pub fn load(path: &Path) -> Result<Model> {
    Model::load(path).context("invalid model")
}

/// Whether `path` is a scenario file (it names a model).
pub(crate) fn is_scenario(path: &Path) -> Result<bool> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read '{}'", path.display()))?;
    let table: toml::Table = match toml::from_str(&text) {
        Ok(t) => t,
        // not TOML at all: let the model reader say what is wrong
        Err(_) => return Ok(false),
    };
    Ok(table.contains_key("model"))
}
