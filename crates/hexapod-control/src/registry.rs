//! Every controller a scenario can name, by its `kind` key: one line each.
//! A controller is its own file (law, configuration, signals, estimates,
//! figures) and one line here.

use crate::config::{ConfigError, ControllerConfig};
use crate::{
    adaptive_feedforward, adaptive_sliding, computed_torque, direct_sliding_mode, pd,
    robust_adaptive_joint,
};

/// A kind of controller: its `kind` key and the reader of its table.
pub struct Kind {
    /// The `kind` key.
    pub name: &'static str,
    /// Reads and checks the rest of the table.
    pub config: fn(&toml::Table) -> Result<Box<dyn ControllerConfig>, ConfigError>,
}

/// The registry.
pub const KINDS: &[Kind] = &[
    Kind {
        name: "joint-pd",
        config: pd::config,
    },
    Kind {
        name: "computed-torque",
        config: computed_torque::config,
    },
    Kind {
        name: "direct-sliding-mode",
        config: direct_sliding_mode::config,
    },
    Kind {
        name: "adaptive-sliding",
        config: adaptive_sliding::config,
    },
    Kind {
        name: "robust-adaptive-joint",
        config: robust_adaptive_joint::config,
    },
    Kind {
        name: "adaptive-feedforward",
        config: adaptive_feedforward::config,
    },
];

/// The configuration of a controller of kind `kind` from its table (without
/// the `kind` key), or an error naming the key.
pub fn configure(
    kind: &str,
    table: &toml::Table,
) -> Result<Box<dyn ControllerConfig>, ConfigError> {
    match KINDS.iter().find(|k| k.name == kind) {
        Some(k) => (k.config)(table),
        None => Err(ConfigError::Invalid {
            key: "kind".to_string(),
            value: format!("\"{kind}\""),
            expected: KINDS
                .iter()
                .map(|k| format!("\"{}\"", k.name))
                .collect::<Vec<_>>()
                .join(", "),
        }),
    }
}
