//! What the laws' settings readers share: a key given in degrees read into
//! radians.

use serde::{Deserialize, Deserializer};

/// A value the file gives in degrees (a `_deg_s` key), in radians.
pub(crate) fn degrees<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    f64::deserialize(d).map(f64::to_radians)
}
