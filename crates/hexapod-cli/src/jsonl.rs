//! The batch loop: one JSON object per input line, one JSON line out for each.
//! A failing line gets `{"error": "..."}` and the loop goes on; the caller
//! learns whether any line failed.

use std::io::{BufRead, Write};

use anyhow::Context;
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::Outcome;

/// Run `handle` on every non-blank line of `input`, writing its result (or the
/// error) as one JSON line to `output`.
pub fn run<I, O, F>(
    input: impl BufRead,
    mut output: impl Write,
    mut handle: F,
) -> anyhow::Result<Outcome>
where
    I: DeserializeOwned,
    O: Serialize,
    F: FnMut(I) -> anyhow::Result<O>,
{
    let mut failed = false;
    for (n, line) in input.lines().enumerate() {
        let line = line.context("cannot read standard input")?;
        if line.trim().is_empty() {
            continue;
        }
        let result = serde_json::from_str::<I>(&line)
            .map_err(|e| anyhow::anyhow!("line {}: invalid input: {e}", n + 1))
            .and_then(|input| handle(input).map_err(|e| anyhow::anyhow!("line {}: {e:#}", n + 1)));
        let text = match result {
            Ok(out) => serde_json::to_string(&out)?,
            Err(err) => {
                failed = true;
                serde_json::json!({ "error": err.to_string() }).to_string()
            }
        };
        writeln!(output, "{text}").context("cannot write standard output")?;
    }
    output.flush().context("cannot write standard output")?;
    Ok(if failed {
        Outcome::SomeLinesFailed
    } else {
        Outcome::Success
    })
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
