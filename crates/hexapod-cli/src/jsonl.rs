//! The batch loop: one JSON object per input line, one JSON line out for each.
//! A failing line gets `{"error": "..."}` and the loop goes on; the caller
//! learns whether any line failed.

use std::io::{BufRead, Write};

use anyhow::Context;
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::Outcome;

/// Run `handle` on every non-blank line of `input`, writing its result (or the
/// error) as one JSON line to `output`. Lines are decoded one by one: a line
/// that is not UTF-8, not JSON, not an object or not of the command's shape
/// gets its own error line and the batch goes on; so does a result that is
/// not finite (JSON has no NaN: it would print as `null`).
pub fn run<I, O, F>(
    mut input: impl BufRead,
    mut output: impl Write,
    mut handle: F,
) -> anyhow::Result<Outcome>
where
    I: DeserializeOwned,
    O: Serialize,
    F: FnMut(I) -> anyhow::Result<O>,
{
    let mut failed = false;
    let mut bytes = Vec::new();
    let mut n = 0;
    loop {
        bytes.clear();
        let read = input
            .read_until(b'\n', &mut bytes)
            .context("cannot read standard input")?;
        if read == 0 {
            break;
        }
        n += 1;
        let result = match std::str::from_utf8(&bytes) {
            Err(e) => Err(anyhow::anyhow!(
                "line {n}: not UTF-8 text (a bad byte at column {})",
                e.valid_up_to() + 1
            )),
            Ok(line) if line.trim().is_empty() => continue,
            // a byte-order mark before the first line (Windows editors
            // write one) is not part of the JSON
            Ok(line) => parse::<I>(if n == 1 {
                line.trim_start_matches('\u{feff}')
            } else {
                line
            })
            .map_err(|e| anyhow::anyhow!("line {n}: {e}"))
            .and_then(|input| handle(input).map_err(|e| anyhow::anyhow!("line {n}: {e:#}")))
            .and_then(|out| finite_json(&out).map_err(|e| anyhow::anyhow!("line {n}: {e}"))),
        };
        let text = match result {
            Ok(json) => json,
            Err(err) => {
                failed = true;
                serde_json::json!({ "error": err.to_string() }).to_string()
            }
        };
        writeln!(output, "{text}").map_err(crate::output::write_error)?;
    }
    output.flush().map_err(crate::output::write_error)?;
    Ok(if failed {
        Outcome::SomeLinesFailed
    } else {
        Outcome::Success
    })
}

/// One line as the command's input: JSON, an object, of the command's
/// shape; the error names the key and the shape expected.
fn parse<I: DeserializeOwned>(line: &str) -> anyhow::Result<I> {
    let mut reader = serde_json::Deserializer::from_str(line);
    let value = match serde_path_to_error::deserialize::<_, Strict>(&mut reader) {
        Ok(Strict(value)) => value,
        Err(e) => {
            let key = e.path().to_string();
            let inner = e.into_inner();
            match inner.to_string().strip_prefix(TWICE) {
                Some(rest) => {
                    let name = rest.split(" at line ").next().unwrap_or(rest);
                    let full = if key == "." {
                        name.to_string()
                    } else {
                        format!("{key}.{name}")
                    };
                    anyhow::bail!("key \"{full}\" given twice (each key once: which one is meant?)")
                }
                None => anyhow::bail!("not JSON: {inner}"),
            }
        }
    };
    reader.end().map_err(|e| anyhow::anyhow!("not JSON: {e}"))?;
    let kind = match &value {
        serde_json::Value::Object(_) => None,
        serde_json::Value::Array(_) => Some("an array"),
        serde_json::Value::String(_) => Some("a string"),
        serde_json::Value::Number(_) => Some("a number"),
        serde_json::Value::Bool(_) => Some("true or false"),
        serde_json::Value::Null => Some("null"),
    };
    if let Some(kind) = kind {
        anyhow::bail!("expected a JSON object {{…}} on each line, got {kind}");
    }
    serde_path_to_error::deserialize(value).map_err(|e| {
        let key = e.path().to_string();
        let message = plain_shape(&e.inner().to_string());
        if key == "." {
            anyhow::anyhow!("{message}")
        } else {
            anyhow::anyhow!("key \"{key}\": {message}")
        }
    })
}

/// What [`Strict`] says of a repeated key, before its name.
const TWICE: &str = "repeated key ";

/// A JSON value read with every object's keys checked for repeats:
/// `serde_json` keeps the last of a repeated key, silently.
struct Strict(serde_json::Value);

impl<'de> serde::Deserialize<'de> for Strict {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(StrictVisitor)
    }
}

struct StrictVisitor;

impl<'de> serde::de::Visitor<'de> for StrictVisitor {
    type Value = Strict;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_bool<E>(self, v: bool) -> Result<Strict, E> {
        Ok(Strict(v.into()))
    }

    fn visit_i64<E>(self, v: i64) -> Result<Strict, E> {
        Ok(Strict(v.into()))
    }

    fn visit_u64<E>(self, v: u64) -> Result<Strict, E> {
        Ok(Strict(v.into()))
    }

    fn visit_f64<E>(self, v: f64) -> Result<Strict, E> {
        Ok(Strict(
            serde_json::Number::from_f64(v).map_or(serde_json::Value::Null, Into::into),
        ))
    }

    fn visit_str<E>(self, v: &str) -> Result<Strict, E> {
        Ok(Strict(v.into()))
    }

    fn visit_unit<E>(self) -> Result<Strict, E> {
        Ok(Strict(serde_json::Value::Null))
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Strict, A::Error> {
        let mut out = Vec::new();
        while let Some(Strict(v)) = seq.next_element()? {
            out.push(v);
        }
        Ok(Strict(out.into()))
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Strict, A::Error> {
        let mut out = serde_json::Map::new();
        while let Some(key) = map.next_key::<String>()? {
            if out.contains_key(&key) {
                return Err(serde::de::Error::custom(format!("{TWICE}{key}")));
            }
            let Strict(v) = map.next_value()?;
            out.insert(key, v);
        }
        Ok(Strict(out.into()))
    }
}

/// serde's words for a wrong array length, as a person says them.
fn plain_shape(message: &str) -> String {
    // "invalid length 2, expected an array of length 3" (too few) and
    // "invalid length 4, expected fewer elements in array" (too many)
    if let Some(rest) = message.strip_prefix("invalid length ") {
        if let Some((got, want)) = rest.split_once(", expected an array of length ") {
            return format!("expected {want} numbers, got {got}");
        }
        if let Some((got, _)) = rest.split_once(", expected fewer elements in array") {
            return format!("got {got} numbers, more than this key takes");
        }
    }
    message.to_string()
}

/// `out` as JSON, or an error if a number in it is not finite (serde_json
/// writes those as `null`).
fn finite_json<O: Serialize>(out: &O) -> anyhow::Result<String> {
    let value = serde_json::to_value(out)?;
    fn find(v: &serde_json::Value, path: &str) -> Option<String> {
        match v {
            serde_json::Value::Null => Some(path.to_string()),
            serde_json::Value::Array(a) => a
                .iter()
                .enumerate()
                .find_map(|(i, x)| find(x, &format!("{path}[{i}]"))),
            serde_json::Value::Object(o) => o.iter().find_map(|(k, x)| {
                find(
                    x,
                    &if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    },
                )
            }),
            _ => None,
        }
    }
    if let Some(path) = find(&value, "") {
        anyhow::bail!("the result \"{path}\" is not finite: the inputs overflow floating point");
    }
    // the struct itself, so that its keys keep their order
    Ok(serde_json::to_string(out)?)
}

/// Run a batch command over standard input and output.
pub fn run_stdio<I, O, F>(handle: F) -> anyhow::Result<Outcome>
where
    I: DeserializeOwned,
    O: Serialize,
    F: FnMut(I) -> anyhow::Result<O>,
{
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    run(stdin.lock(), std::io::BufWriter::new(stdout.lock()), handle)
}
