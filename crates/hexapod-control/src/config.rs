//! A controller's configuration: the table of a scenario file that selects it
//! (`kind = "…"`) and sets its gains. Each controller reads its own keys into
//! its own struct (`deny_unknown_fields`), with its defaults and checks beside
//! its law, and gives back a [`ControllerConfig`] that builds it. Errors name
//! the key inside the table; the scenario reader adds the file and the table's
//! place in it.

use hexapod_core::Model;
use serde::de::DeserializeOwned;
use std::fmt;

use crate::controller::Controller;

/// What is wrong with a controller's table. Keys are paths inside the table.
pub use hexapod_core::input::TableError as ConfigError;

/// Range checks whose errors are [`ConfigError`]s.
pub type Checker = hexapod_core::input::TableChecker;

/// A checker for a controller's table.
pub fn checker() -> Checker {
    hexapod_core::input::table_checker()
}

/// Read a controller's table into its raw struct `T`, with the key path of any
/// error (the struct should `deny_unknown_fields`).
pub fn read<T: DeserializeOwned>(table: &toml::Table) -> Result<T, ConfigError> {
    hexapod_core::input::read_table(table)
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
