//! What the readers of hexapod's input files share (model files here,
//! scenario files in hexapod-sim): TOML parsing that reports the key path and
//! the line, and range checks whose errors name the file, the key, the value
//! found and what was expected.

use std::marker::PhantomData;
use std::path::Path;

use nalgebra::{Vector3, Vector6};
use serde::de::DeserializeOwned;

/// An error type that can say which input was wrong and how.
pub trait InvalidInput: Sized {
    /// A value out of its range: `key` = `value`, expected `expected`.
    fn invalid(path: &Path, key: &str, value: String, expected: &str) -> Self;
    /// Not valid TOML, or a key unknown, missing or of the wrong type.
    fn parse(path: &Path, key: String, message: String) -> Self;
}

/// Parse TOML text into the raw structs `T`, with the key path of any error.
pub fn parse_toml<T: DeserializeOwned, E: InvalidInput>(text: &str, path: &Path) -> Result<T, E> {
    let de = toml::Deserializer::parse(text)
        .map_err(|e| E::parse(path, String::new(), one_line(&e.to_string())))?;
    serde_path_to_error::deserialize(de)
        .map_err(|e| E::parse(path, e.path().to_string(), one_line(&e.inner().to_string())))
}

/// TOML errors draw the offending line under the message; keep them on one
/// line of the form "TOML parse error at line L, column C: message".
fn one_line(message: &str) -> String {
    let mut lines = message.lines().map(str::trim).filter(|l| !l.is_empty());
    let mut out = lines.next().unwrap_or("").to_string();
    // skip the source excerpt ("3 | mass = x", "  |      ^") and keep the words
    for line in lines.filter(|l| !l.contains('|')) {
        out.push_str(": ");
        out.push_str(line);
    }
    out
}

/// The largest magnitude a value of the key's unit may have, by the suffix
/// of the path's last name (an index like `[2]` ignored), and the unit.
pub fn plausible_bound(key: &str) -> Option<(f64, &'static str)> {
    // the last name of the path, without its index: `faults[0].noise_m`
    // and `sensors.encoder_noise_m` are the same quantity
    let last = key.rsplit('.').next().unwrap_or(key);
    let key = last.split('[').next().unwrap_or(last);
    // longest suffixes first
    const BOUNDS: [(&str, f64, &str); 13] = [
        ("_kg_m2", 1e7, "kg·m²"),
        ("_n_s_m", 1e9, "N·s/m"),
        ("_m_s2", 1e4, "m/s²"),
        ("_m_s", 1e3, "m/s"),
        ("_n_m", 1e9, "N/m or N·m"),
        ("_kg", 1e6, "kg"),
        ("_deg", 1e5, "°"),
        ("_hz", 1e7, "Hz"),
        ("_m", 1e3, "m"),
        ("_n", 1e8, "N"),
        ("_rad_s2", 1e6, "rad/s²"),
        ("_rad_s", 1e4, "rad/s"),
        ("_s", 1e9, "s"),
    ];
    BOUNDS
        .iter()
        .find(|(suffix, _, _)| key.ends_with(suffix))
        .map(|(_, b, u)| (*b, *u))
}

/// What is expected of `x` where its magnitude is past the plausible bound
/// of `key`'s unit ([`plausible_bound`]), for the error that names it;
/// `None` where it is plausible or the key's unit has no bound.
pub fn implausible(key: &str, x: f64) -> Option<String> {
    match plausible_bound(key) {
        Some((bound, unit)) if x.abs() > bound => Some(format!(
            "a plausible value, at most {bound:e} {unit} in magnitude"
        )),
        _ => None,
    }
}

/// A number as an error message shows it: as written where it reads so
/// (`-2`, `0.25`), with an exponent where its digits would run on (`1e-300`,
/// not three hundred zeros).
pub fn number(x: f64) -> String {
    let a = x.abs();
    if x != 0.0 && x.is_finite() && !(1e-4..1e9).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A value as an error message shows it: numbers by [`number`], text as
/// it is.
pub trait Shown {
    /// The value's text.
    fn shown(&self) -> String;
}

impl Shown for f64 {
    fn shown(&self) -> String {
        number(*self)
    }
}

macro_rules! shown_as_written {
    ($($t:ty),*) => {$(
        impl Shown for $t {
            fn shown(&self) -> String {
                self.to_string()
            }
        }
    )*};
}

shown_as_written!(i64, u64, usize, i32, u32, str, String, bool);

impl<T: Shown + ?Sized> Shown for &T {
    fn shown(&self) -> String {
        (**self).shown()
    }
}

/// Range checks on the values of one file, with errors of type `E`.
pub struct Checker<'a, E> {
    path: &'a Path,
    error: PhantomData<fn() -> E>,
}

impl<'a, E: InvalidInput> Checker<'a, E> {
    /// Checks on values read from `path`.
    pub fn new(path: &'a Path) -> Self {
        Self {
            path,
            error: PhantomData,
        }
    }

    /// The file checked.
    pub fn path(&self) -> &'a Path {
        self.path
    }

    /// The error for `key` = `value`, expected `expected`.
    pub fn invalid(&self, key: &str, value: impl Shown, expected: &str) -> E {
        E::invalid(self.path, key, value.shown(), expected)
    }

    /// `x` if it is finite and of a size the key's unit can physically have.
    pub fn finite(&self, key: &str, x: f64) -> Result<f64, E> {
        if !x.is_finite() {
            return Err(self.invalid(key, number(x), "a finite number"));
        }
        self.plausible(key, x)
    }

    /// `x` if it is finite, above zero and plausible.
    pub fn positive(&self, key: &str, x: f64) -> Result<f64, E> {
        if x.is_finite() && x > 0.0 {
            self.plausible(key, x)
        } else {
            Err(self.invalid(key, number(x), "a positive number"))
        }
    }

    /// `x` if it is finite, not negative and plausible.
    pub fn non_negative(&self, key: &str, x: f64) -> Result<f64, E> {
        if x.is_finite() && x >= 0.0 {
            self.plausible(key, x)
        } else {
            Err(self.invalid(key, number(x), "a number >= 0"))
        }
    }

    /// `x` unless its magnitude is past what its unit (the key's suffix) can
    /// be on a machine of this kind: a mass of 1e300 kg or a stroke of 1e6 m
    /// is a slip of the keyboard, not a design.
    fn plausible(&self, key: &str, x: f64) -> Result<f64, E> {
        match implausible(key, x) {
            Some(expected) => Err(self.invalid(key, format!("{x:e}"), &expected)),
            None => Ok(x),
        }
    }

    /// `v` if every entry is finite; an error names the entry as `key[i]`.
    pub fn array<const N: usize>(&self, key: &str, v: [f64; N]) -> Result<[f64; N], E> {
        for (i, x) in v.iter().enumerate() {
            self.finite(&format!("{key}[{i}]"), *x)?;
        }
        Ok(v)
    }

    /// A finite 3-vector.
    pub fn vector3(&self, key: &str, v: [f64; 3]) -> Result<Vector3<f64>, E> {
        Ok(Vector3::from(self.array(key, v)?))
    }

    /// A finite 6-vector.
    pub fn vector6(&self, key: &str, v: [f64; 6]) -> Result<Vector6<f64>, E> {
        Ok(Vector6::from(self.array(key, v)?))
    }
}

/// What is wrong with a table of settings that a part reads for itself (a
/// controller's, a cueing law's): keys are paths inside the table; the file's
/// reader adds the file and the table's place in it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TableError {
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

impl TableError {
    /// The same error with its key inside table `table` (`mpc.horizon_s`
    /// for `horizon_s` inside `mpc`; `mpc` for the table itself).
    pub fn within(self, table: &str) -> Self {
        let inner = |key: String| {
            if key.is_empty() {
                table.to_string()
            } else {
                format!("{table}.{key}")
            }
        };
        match self {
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

    /// The key path inside the table.
    pub fn key(&self) -> &str {
        match self {
            TableError::Parse { key, .. } | TableError::Invalid { key, .. } => key,
        }
    }
}

impl InvalidInput for TableError {
    fn invalid(_path: &Path, key: &str, value: String, expected: &str) -> Self {
        TableError::Invalid {
            key: key.to_string(),
            value,
            expected: expected.to_string(),
        }
    }

    fn parse(_path: &Path, key: String, message: String) -> Self {
        TableError::Parse { key, message }
    }
}

/// Range checks whose errors are [`TableError`]s.
pub type TableChecker = Checker<'static, TableError>;

/// A checker for a table of settings.
pub fn table_checker() -> TableChecker {
    Checker::new(Path::new(""))
}

/// Read a table of settings into its struct `T`, with the key path of any
/// error (the struct should `deny_unknown_fields`).
pub fn read_table<T: DeserializeOwned>(table: &toml::Table) -> Result<T, TableError> {
    serde_path_to_error::deserialize(toml::Value::Table(table.clone())).map_err(|e| {
        let key = e.path().to_string();
        TableError::Parse {
            key: if key == "." { String::new() } else { key },
            message: e.inner().to_string(),
        }
    })
}
