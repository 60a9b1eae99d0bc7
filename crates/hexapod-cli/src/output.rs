//! Everything the program prints goes through here, checked: a write that
//! fails is an error, and a closed pipe (`hexapod check MODEL | head`) is
//! told apart so that `main` can end quietly with the conventional status.

use std::fmt;
use std::io::{self, Write};

/// The status a program ends with when its output pipe closed (128 + SIGPIPE).
pub const CLOSED_PIPE_STATUS: u8 = 141;

/// The output pipe was closed by the reader.
#[derive(Debug)]
pub struct ClosedPipe;

impl fmt::Display for ClosedPipe {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("the reader of standard output closed it")
    }
}

impl std::error::Error for ClosedPipe {}

/// An error for a failed write to standard output.
pub fn write_error(e: io::Error) -> anyhow::Error {
    if e.kind() == io::ErrorKind::BrokenPipe {
        anyhow::Error::new(ClosedPipe)
    } else {
        anyhow::Error::new(e).context("cannot write standard output")
    }
}

/// Print one line on standard output.
pub fn line(text: impl fmt::Display) -> anyhow::Result<()> {
    let mut out = io::stdout().lock();
    writeln!(out, "{text}").map_err(write_error)?;
    out.flush().map_err(write_error)
}

/// Whether `err` is (caused by) a closed output pipe.
pub fn is_closed_pipe(err: &anyhow::Error) -> bool {
    err.chain().any(|e| {
        e.is::<ClosedPipe>()
            || e.downcast_ref::<io::Error>()
                .is_some_and(|io| io.kind() == io::ErrorKind::BrokenPipe)
    })
}

/// Print a line on standard error; a failure there has nowhere to go.
pub fn warn(text: impl fmt::Display) {
    let _ = writeln!(io::stderr().lock(), "{text}");
}
