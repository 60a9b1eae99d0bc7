//! A controller's configuration: the table of a scenario file that selects it
//! (`kind = "…"`) and sets its gains. Each controller reads its own keys into
//! its own struct (`deny_unknown_fields`), with its defaults and checks beside
//! its law, and gives back a [`ControllerConfig`] that builds it. Errors name
//! the key inside the table; the scenario reader adds the file and the table's
//! place in it.

use std::fmt;
use std::path::Path;

use hexapod_core::input::InvalidInput;
use hexapod_core::Model;
use serde::de::DeserializeOwned;

use crate::controller::Controller;

/// What is wrong with a controller's table. Keys are paths inside the table.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A key is unknown, missing or of the wrong type.
    #[error("key `{key}`: {message}")]
    Parse {
        /// The key path inside the table (empty for the table itself).
        key: String,
        /// What the reader said.
        message: String,
    },
    /// A value is out of its range or does not fit with another.
    #[error("key `{key}` = {value}: expected {expected}")]
    Invalid {
        /// The key path inside the table.
        key: String,
        /// The value found.
        value: String,
        /// What it must be.
        expected: String,
    },
}

impl InvalidInput for ConfigError {
    fn invalid(_path: &Path, key: &str, value: String, expected: &str) -> Self {
        ConfigError::Invalid {
            key: key.to_string(),
            value,
            expected: expected.to_string(),
        }
    }

    fn parse(_path: &Path, key: String, message: String) -> Self {
        ConfigError::Parse { key, message }
    }
}

/// Range checks whose errors are [`ConfigError`]s.
pub type Checker = hexapod_core::input::Checker<'static, ConfigError>;

/// A checker for a controller's table.
pub fn checker() -> Checker {
    Checker::new(Path::new(""))
}

/// Read a controller's table into its raw struct `T`, with the key path of any
/// error (the struct should `deny_unknown_fields`).
pub fn read<T: DeserializeOwned>(table: &toml::Table) -> Result<T, ConfigError> {
    serde_path_to_error::deserialize(toml::Value::Table(table.clone())).map_err(|e| {
        let key = e.path().to_string();
        ConfigError::Parse {
            key: if key == "." { String::new() } else { key },
            message: e.inner().to_string(),
        }
    })
}

/// A value a controller needs and has no default for.
pub fn required<V>(key: &str, value: Option<V>, kind: &str) -> Result<V, ConfigError> {
    value.ok_or_else(|| ConfigError::Invalid {
        key: key.to_string(),
        value: "missing".to_string(),
        expected: format!("a value: a {kind} controller needs it"),
    })
}

/// An error for a key given where it has no meaning.
pub fn only_with(key: &str, with: &str) -> ConfigError {
    ConfigError::Invalid {
        key: key.to_string(),
        value: "given".to_string(),
        expected: format!("only with {with}"),
    }
}

/// One of a key's words, or an error listing them.
pub fn choice<T: Copy>(
    key: &str,
    given: Option<&str>,
    default: &str,
    words: &[(&str, T)],
) -> Result<T, ConfigError> {
    let word = given.unwrap_or(default);
    words
        .iter()
        .find(|(w, _)| *w == word)
        .map(|(_, v)| *v)
        .ok_or_else(|| ConfigError::Invalid {
            key: key.to_string(),
            value: format!("\"{word}\""),
            expected: words
                .iter()
                .map(|(w, _)| format!("\"{w}\""))
                .collect::<Vec<_>>()
                .join(" or "),
        })
}

/// A controller's validated settings: immutable, shared by every run that
/// uses them, and able to build a fresh controller for a model.
pub trait ControllerConfig: fmt::Debug + Send + Sync {
    /// The `kind` key that selects this controller.
    fn kind(&self) -> &'static str;
    /// The name a run of it goes by when the scenario gives no label.
    fn name(&self) -> String;
    /// A fresh controller that believes the mechanism is `model`.
    fn build(&self, model: &Model) -> Box<dyn Controller>;
    /// Whether these settings fit `model` (a law written for one kind of
    /// machine); the error names the key that does not fit.
    fn check(&self, model: &Model) -> Result<(), ConfigError> {
        let _ = model;
        Ok(())
    }
}
