//! What the laws' settings readers share: a key given in degrees read into
//! radians, and an error's key put inside its table.

use hexapod_core::input::TableError;
use serde::{Deserialize, Deserializer};

/// A value the file gives in degrees (a `_deg_s` key), in radians.
pub(crate) fn degrees<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    f64::deserialize(d).map(f64::to_radians)
}

/// `e` with its key inside table `table` (`mpc.horizon_s` for `horizon_s`).
pub(crate) fn within(table: &str, e: TableError) -> TableError {
    let inner = |key: String| {
        if key.is_empty() {
            table.to_string()
        } else {
            format!("{table}.{key}")
        }
    };
    match e {
        TableError::Parse { key, message } => TableError::Parse {
            key: inner(key),
            message,
        },
        TableError::Invalid {
            key,
            value,
            expected,
        } => TableError::Invalid {
            key: inner(key),
            value,
            expected,
        },
    }
}
