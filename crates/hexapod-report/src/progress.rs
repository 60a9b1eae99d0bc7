//! How long work tells the person waiting how far it is. The library calls
//! a [`Progress`]; the command line's draws a bar on a terminal, Python's
//! and the tests' say nothing.

/// Where long work reports how far it is.
pub trait Progress: Sync {
    /// A stage of `total` steps named `what` begins.
    fn stage(&self, _what: &str, _total: u64) {}
    /// `n` more steps of the stage are done.
    fn advance(&self, _n: u64) {}
    /// The stage is over.
    fn finish(&self) {}
    /// Something the person should read (a resumed sweep's draws already
    /// done, say).
    fn note(&self, _message: &str) {}
}

/// Progress that nobody watches.
#[derive(Debug, Clone, Copy, Default)]
pub struct Quiet;

impl Progress for Quiet {}
