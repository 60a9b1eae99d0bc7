//! Errors from reading and validating a model file.

use std::path::PathBuf;

/// Why a model file could not be turned into a [`crate::Model`]. Every variant
/// names the file; parse and validation errors also name the key.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The file could not be read.
    #[error("cannot read model file '{path}': {source}")]
    Io {
        /// The file that was asked for.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The file is not valid TOML, or a key is unknown, missing or of the wrong type.
    #[error("model file '{path}': {}{message}", key_prefix(key))]
    Parse {
        /// The file.
        path: PathBuf,
        /// The key path, such as `legs.lower.mass_kg` (empty for syntax errors).
        key: String,
        /// What the TOML reader said, with line and column where it knows them.
        message: String,
    },
    /// A value is out of its range or the mechanism it describes is unusable.
    #[error("model file '{path}': key `{key}` = {value}: expected {expected}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The key path, such as `platform.inertia_kg_m2`.
        key: String,
        /// The value found, as written or as computed from it.
        value: String,
        /// What the value must be.
        expected: String,
    },
}

fn key_prefix(key: &str) -> String {
    if key.is_empty() || key == "." {
        String::new()
    } else {
        format!("key `{key}`: ")
    }
}
