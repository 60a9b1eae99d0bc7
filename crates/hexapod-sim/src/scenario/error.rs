//! Errors from reading and validating a scenario file.

use std::path::{Path, PathBuf};

use hexapod_core::input::{Checker, InvalidInput};
use hexapod_core::ModelError;

/// Why a scenario file could not be turned into a [`crate::Scenario`].
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read scenario file '{path}': {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// Not valid TOML, or a key is unknown, missing or of the wrong type.
    #[error("scenario file '{path}': {}{message}", if key.is_empty() || key == "." { String::new() } else { format!("key `{key}`: ") })]
    Parse {
        /// The file.
        path: PathBuf,
        /// The key path.
        key: String,
        /// What the TOML reader said.
        message: String,
    },
    /// A value is out of range or inconsistent.
    #[error("scenario file '{path}': key `{key}`{} = {value}: expected {expected}", line.map(|l| format!(" (line {l})")).unwrap_or_default())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The key path.
        key: String,
        /// The line of the key, where it is known.
        line: Option<usize>,
        /// The value found.
        value: String,
        /// What it must be.
        expected: String,
    },
    /// The model the scenario names is invalid.
    #[error("scenario file '{path}': key `model`: {source}")]
    Model {
        /// The scenario file.
        path: PathBuf,
        /// The model's own error.
        source: ModelError,
    },
}

/// The checker every section's reader uses: it names the file, the key,
/// the value and what was expected in a [`ScenarioError`].
pub(crate) type Ck<'a> = Checker<'a, ScenarioError>;

impl InvalidInput for ScenarioError {
    fn invalid(path: &Path, key: &str, value: String, expected: &str) -> Self {
        ScenarioError::Invalid {
            path: path.to_path_buf(),
            key: key.to_string(),
            line: None,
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
