//! `docs/scenario-format.md` against the scenario file's raw structs
//! (`scenario/file.rs`, and each cueing law's settings): every key a struct reads is named in its section of
//! the page, and every key a section's tables list is read by one of the
//! section's structs. The keys come from serde's own derive, so a field added
//! or renamed without its row fails here.

use std::collections::BTreeSet;
use std::fmt;

use hexapod_cueing::{clairvoyant, mpc, optimal, prediction, washout};
use hexapod_sim::scenario::file::*;
use serde::de::{self, DeserializeOwned, Visitor};

/// What the recording deserializer stops with: the struct's field names.
#[derive(Debug)]
enum Stop {
    Fields(&'static [&'static str]),
    Other(String),
}

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Stop::Fields(fields) => write!(f, "fields {fields:?}"),
            Stop::Other(message) => f.write_str(message),
        }
    }
}

impl std::error::Error for Stop {}

impl de::Error for Stop {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Stop::Other(msg.to_string())
    }
}

/// A deserializer that answers nothing: asked for a struct, it stops with
/// the struct's field names.
struct Fields;

impl<'de> de::Deserializer<'de> for Fields {
    type Error = Stop;

    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Stop> {
        Err(Stop::Other("not a struct".into()))
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        fields: &'static [&'static str],
        _: V,
    ) -> Result<V::Value, Stop> {
        Err(Stop::Fields(fields))
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
        bytes byte_buf option unit unit_struct newtype_struct seq tuple
        tuple_struct map enum identifier ignored_any
    }
}

/// The keys serde reads into `T`.
fn fields<T: DeserializeOwned>() -> Vec<&'static str> {
    match T::deserialize(Fields) {
        Err(Stop::Fields(f)) => f.to_vec(),
        other => panic!(
            "{}: not a struct ({:?})",
            std::any::type_name::<T>(),
            other.err()
        ),
    }
}

/// The page's sections by heading: the heading's line and the text under it
/// up to the next heading.
fn sections(page: &str) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    for line in page.lines() {
        if line.starts_with('#') {
            out.push((line.to_string(), String::new()));
        } else if let Some((_, body)) = out.last_mut() {
            body.push_str(line);
            body.push('\n');
        }
    }
    out
}

/// Every word inside the backticks of `text`: the keys of `key = value`,
/// the tables of `[[section.table]]`, the names of a row.
fn named(text: &str) -> BTreeSet<String> {
    text.split('`')
        .skip(1)
        .step_by(2)
        .flat_map(|span| {
            span.split(|c: char| !(c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_'))
                .filter(|w| !w.is_empty())
                .map(str::to_string)
                .collect::<Vec<_>>()
        })
        .collect()
}

/// The keys a section's tables list in their first column: each backticked
/// span there that is a key's name (a table of kinds lists values instead,
/// `"encoder-freeze"`, which are not).
fn listed(text: &str) -> BTreeSet<String> {
    text.lines()
        .filter(|l| l.starts_with("| `"))
        .flat_map(|l| {
            let cell = l.split('|').nth(1).unwrap_or("").to_string();
            cell.split('`')
                .skip(1)
                .step_by(2)
                .filter(|w| {
                    !w.is_empty()
                        && w.chars()
                            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
                })
                .map(str::to_string)
                .collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn every_scenario_key_is_documented_and_every_documented_key_exists() {
    let page = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/scenario-format.md"
    ))
    .unwrap();
    let sections = sections(&page);
    let headings: String = sections.iter().map(|(h, _)| h.as_str()).collect();
    let section = |start: &str| -> &str {
        &sections
            .iter()
            .find(|(h, _)| h.starts_with(start))
            .unwrap_or_else(|| panic!("no section `{start}` in scenario-format.md"))
            .1
    };
    let cases: Vec<(&str, Vec<&'static str>)> = vec![
        ("## Top level", fields::<ScenarioFile>()),
        ("## `[rates]`", fields::<RatesFile>()),
        (
            "## `[trajectory]`",
            [
                fields::<TrajectoryFile>(),
                fields::<SineFile>(),
                fields::<CircleFile>(),
                fields::<StepFile>(),
                fields::<ConstantFile>(),
            ]
            .concat(),
        ),
        (
            "## `[cueing]`",
            [
                fields::<CueingFile>(),
                fields::<CueSignalFile>(),
                // each law's own keys, read by the law
                fields::<washout::ClassicalConfig>(),
                fields::<washout::WashoutParams>(),
                fields::<optimal::OptimalConfig>(),
                fields::<optimal::OptimalParams>(),
                fields::<mpc::MpcParams>(),
                fields::<prediction::PredictionParams>(),
                fields::<clairvoyant::ClairvoyantConfig>(),
            ]
            .concat(),
        ),
        ("## `[evaluation]`", fields::<EvaluationFile>()),
        ("### `[controllers.belief]`", fields::<BeliefFile>()),
        (
            "## `[plant]`",
            [
                fields::<PlantFile>(),
                fields::<PayloadFile>(),
                fields::<PlantFrictionFile>(),
                fields::<ActuatorFile>(),
                fields::<WrenchFile>(),
            ]
            .concat(),
        ),
        ("## `[sensors]`", fields::<SensorsFile>()),
        ("## `[[faults]]`", fields::<FaultFile>()),
        ("## `[supervisor]`", fields::<SupervisorFile>()),
        ("## `[initial]`", fields::<InitialFile>()),
        ("## `[limits]`", fields::<LimitsFile>()),
    ];
    let mut missing = Vec::new();
    let mut unknown = Vec::new();
    for (start, keys) in &cases {
        let text = section(start);
        let words = named(text);
        for key in keys {
            // a key that is a table of its own is documented by its heading
            let heading = headings.contains(&format!("[{key}]"))
                || headings.contains(&format!("[[{key}]]"))
                || headings.contains(&format!(".{key}]"));
            if !words.contains(*key) && !heading {
                missing.push(format!("{start}: `{key}`"));
            }
        }
        for key in listed(text) {
            if !keys.contains(&key.as_str()) {
                unknown.push(format!("{start}: `{key}`"));
            }
        }
    }
    assert!(
        missing.is_empty() && unknown.is_empty(),
        "keys the structs read that the page does not name: {missing:?}; keys the page lists that no struct reads: {unknown:?}"
    );
}
