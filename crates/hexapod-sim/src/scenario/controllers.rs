//! `[controller]` and `[[controllers]]`: each table's `kind`, `label` and
//! `[belief]`, the rest handed to the controller's own reader with the
//! line its errors name.

use std::path::Path;

use std::ops::Range;
use std::sync::Arc;

use hexapod_control::{registry, ConfigError};

use super::error::Ck;
use super::file::BeliefFile;
use super::{ControllerEntry, ScenarioError};

/// The line (1-based) of `key` in the table whose header spans `span` of
/// `text` (its keys run to the next header), or the header's line.
fn key_line(text: &str, span: &Range<usize>, key: &str) -> usize {
    let start = span.start.min(text.len());
    let header_line = text[..start].matches('\n').count() + 1;
    let name = key.split(['.', '[']).next().unwrap_or("");
    text[start..]
        .lines()
        .enumerate()
        .skip(1)
        .take_while(|(_, l)| !l.trim_start().starts_with('['))
        .find(|(_, l)| {
            l.trim_start()
                .strip_prefix(name)
                .is_some_and(|rest| rest.trim_start().starts_with('='))
        })
        .map(|(k, _)| header_line + k)
        .unwrap_or(header_line)
}

/// One controller table: `kind` and `label`, its `[belief]`, and the rest
/// read by the controller itself. Errors name `key.` and the line.
pub(super) fn controller(
    path: &Path,
    text: &str,
    key: &str,
    spanned: &toml::Spanned<toml::Table>,
    model: &hexapod_core::Model,
) -> Result<ControllerEntry, ScenarioError> {
    let span = spanned.span();
    let mut table = spanned.get_ref().clone();
    let at = |inner: &str, value: String, expected: String| ScenarioError::Invalid {
        path: path.to_path_buf(),
        key: format!("{key}.{inner}"),
        line: Some(key_line(text, &span, inner)),
        value,
        expected,
    };
    let kind = match table.remove("kind") {
        Some(toml::Value::String(k)) => k,
        Some(other) => {
            return Err(at(
                "kind",
                other.to_string(),
                "a string naming the controller".into(),
            ))
        }
        None => {
            return Err(at(
                "kind",
                "missing".into(),
                "the kind of controller".into(),
            ))
        }
    };
    let label = match table.remove("label") {
        Some(toml::Value::String(l)) if !l.trim().is_empty() => Some(l),
        Some(other) => return Err(at("label", other.to_string(), "a non-empty label".into())),
        None => None,
    };
    let belief = match table.remove("belief") {
        Some(value) => belief(path, text, key, &span, value)?,
        None => hexapod_core::Belief::default(),
    };
    let config = registry::configure(&kind, &table)
        .and_then(|c| c.check(model).map(|()| c))
        .map_err(|e| match e {
            ConfigError::Invalid {
                key: inner,
                value,
                expected,
            } => at(&inner, value, expected),
            ConfigError::Parse {
                key: inner,
                message,
            } => ScenarioError::Parse {
                path: path.to_path_buf(),
                key: format!("{key}.{inner}").trim_end_matches('.').to_string(),
                message: format!(
                    "line {}: {}",
                    key_line(text, &span, &inner),
                    message.split_whitespace().collect::<Vec<_>>().join(" ")
                ),
            },
        })?;
    Ok(ControllerEntry {
        label: label.unwrap_or_else(|| config.name()),
        config: Arc::from(config),
        belief,
        cueing: None,
    })
}

/// A controller's `[belief]`, read with the line its errors name.
fn belief(
    path: &Path,
    text: &str,
    key: &str,
    span: &Range<usize>,
    value: toml::Value,
) -> Result<hexapod_core::Belief, ScenarioError> {
    let raw: BeliefFile =
        serde_path_to_error::deserialize(value).map_err(|e| ScenarioError::Parse {
            path: path.to_path_buf(),
            key: format!("{key}.belief.{}", e.path())
                .trim_end_matches(".")
                .to_string(),
            message: format!(
                "line {}: {}",
                key_line(text, span, "belief"),
                e.inner()
                    .to_string()
                    .split_whitespace()
                    .collect::<Vec<_>>()
                    .join(" ")
            ),
        })?;
    raw.check(&Ck::new(path), key)
}
