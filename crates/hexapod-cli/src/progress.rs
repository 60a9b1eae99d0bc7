//! The library's progress as a bar on a terminal (hidden when stderr is
//! not one), its notes as warnings on stderr.

use indicatif::{ProgressBar, ProgressStyle};

/// A progress bar of `len` steps named `prefix`.
pub fn bar(len: u64, prefix: &str) -> ProgressBar {
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:40}] {percent:>3}% {elapsed_precise}")
            .expect("a fixed template parses")
            .progress_chars("=> "),
    );
    bar.set_prefix(prefix.to_string());
    bar
}

/// One bar, started anew at each of the library's stages.
pub struct Bar(ProgressBar);

impl Bar {
    /// A bar with no stage yet.
    pub fn new() -> Self {
        Self(bar(0, ""))
    }
}

impl hexapod_report::progress::Progress for Bar {
    fn stage(&self, what: &str, total: u64) {
        self.0.reset();
        self.0.set_length(total);
        self.0.set_prefix(what.to_string());
    }

    fn advance(&self, n: u64) {
        self.0.inc(n);
    }

    fn finish(&self) {
        self.0.finish_and_clear();
    }

    fn note(&self, message: &str) {
        self.0
            .suspend(|| crate::output::warn(format_args!("hexapod: {message}")));
    }
}
