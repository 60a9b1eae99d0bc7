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
