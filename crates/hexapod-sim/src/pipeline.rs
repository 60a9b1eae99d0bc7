//! The one way a scenario's entry is run: the run's scenario (a cueing law's
//! reference made for it), its controller built on what it believes, the
//! loop recording to memory, the summary and, unless asked not to, the
//! figures that depend on the scenario and the controller. The command
//! line's `simulate` and `reproduce`, Python's `simulate`, the sweeps and
//! the tests all run through [`run_entry`].

use std::sync::atomic::AtomicBool;

use crate::record::MemorySink;
use crate::run::{run_until, Outcome};
use crate::scenario::{ControllerEntry, Scenario};
use crate::summary::Summary;

/// How much of the summary a run computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Detail {
    /// The loop's figures only (tracking, forces, saturation): what a
    /// sweep's table needs, for thousands of draws.
    Basic,
    /// Everything `summary.json` holds: estimates against the truth,
    /// joint-space and forward-kinematics figures, the controller's own.
    Full,
}

/// One finished run of a scenario entry, recorded in memory.
#[derive(Debug)]
pub struct Run {
    /// The run's label (the entry's).
    pub label: String,
    /// How the loop ended and its running figures.
    pub outcome: Outcome,
    /// Every tick's row.
    pub records: MemorySink,
    /// Its `summary.json`.
    pub summary: Summary,
}

/// Run `entry` of `scenario` to its end, or until `interrupt` is set
/// (`Outcome::stop` then says so and what was recorded is kept).
/// `progress(done, total)` follows the ticks. A run that goes wrong
/// (its cueing law cannot be made, a leg out of stroke) stops with its
/// reason in `Outcome::stop`.
pub fn run_entry(
    scenario: &Scenario,
    entry: &ControllerEntry,
    detail: Detail,
    progress: &mut dyn FnMut(usize, usize),
    interrupt: &AtomicBool,
) -> Run {
    let mut controller = entry.build(&scenario.model);
    let mut records = MemorySink::with_capacity(scenario.ticks());
    let outcome = run_until(
        scenario,
        entry,
        controller.as_mut(),
        &mut records,
        progress,
        interrupt,
    );
    let mut summary = Summary::new(scenario, entry, &outcome);
    if detail == Detail::Full {
        summary.add_extras(scenario, entry, controller.as_ref(), &records);
    }
    Run {
        label: entry.label.clone(),
        outcome,
        records,
        summary,
    }
}
