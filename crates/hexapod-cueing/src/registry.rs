//! Every cueing law a scenario can name, by its `law` key: one line each.
//! A law is its own file (the law, its settings with their defaults and
//! checks, its `config`) and one line here.

use std::sync::Arc;

use hexapod_core::input::TableError;

use crate::law::LawConfig;
use crate::{clairvoyant, mpc, optimal, washout};

/// A law's reader: its keys of a `[cueing]` table (the table without the
/// keys every law shares) and the law's step [s] in, its checked settings
/// out.
pub type ReadSettings = fn(&toml::Table, f64) -> Result<Box<dyn LawConfig>, TableError>;

/// A cueing law: its name and the reader of its settings.
pub struct Law {
    /// The `law` key.
    pub name: &'static str,
    /// Reads and checks the law's keys.
    pub config: ReadSettings,
}

/// The registry.
pub const LAWS: &[Law] = &[
    Law {
        name: washout::LAW,
        config: washout::config,
    },
    Law {
        name: optimal::LAW,
        config: optimal::config,
    },
    Law {
        name: mpc::LAW,
        config: mpc::config,
    },
    Law {
        name: clairvoyant::LAW,
        config: clairvoyant::config,
    },
];

/// The settings of law `law` from its keys, or an error naming the key
/// (`law` itself when no law has that name).
pub fn configure(
    law: &str,
    table: &toml::Table,
    step_s: f64,
) -> Result<Arc<dyn LawConfig>, TableError> {
    match LAWS.iter().find(|l| l.name == law) {
        Some(l) => (l.config)(table, step_s).map(Arc::from),
        None => Err(TableError::Invalid {
            key: "law".to_string(),
            value: format!("\"{law}\""),
            expected: format!(
                "one of {}",
                LAWS.iter()
                    .map(|l| format!("\"{}\"", l.name))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }),
    }
}
