//! The `hexapod` command. This file is the only place that turns results into
//! exit codes and prints error chains.

mod args;
mod commands;
mod input;
mod jsonl;
mod output;
mod progress;

use std::process::ExitCode;

use clap::Parser;

use args::{Cli, Command, DynamicsCommand, ExportCommand};

/// What a command reports back when it did not fail outright.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Everything went through.
    Success,
    /// Some batch lines failed (each got its `{"error": …}` line), or a
    /// simulation stopped early (its outputs are written all the same).
    SomeLinesFailed,
    /// The user interrupted a simulation (its outputs so far are written).
    Interrupted,
}

/// Set by the first Ctrl-C (or SIGTERM): simulations stop at their next
/// tick and write what they have. A second one ends the program at once.
pub static INTERRUPT: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

fn on_interrupt() {
    use std::sync::atomic::Ordering;
    if INTERRUPT.swap(true, Ordering::SeqCst) {
        std::process::exit(130);
    }
    output::warn(
        "hexapod: stopping at the next tick and writing what the runs have (again to quit at once)",
    );
}

/// The error and its causes, each said once: a library error that prints
/// its cause in its own message (`cannot read 'x': No such file…`) is not
/// followed by that cause again.
fn causes(err: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in err.chain() {
        let text = cause.to_string();
        if out.contains(&text) {
            continue;
        }
        if !out.is_empty() {
            out.push_str(": ");
        }
        out.push_str(&text);
    }
    out
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // without a handler (another one installed, say) Ctrl-C simply ends the program
    let _ = ctrlc::set_handler(on_interrupt);
    let result = match cli.command {
        Command::Check(a) => commands::check::run(&a),
        Command::Ik(a) => commands::ik::run(&a),
        Command::Fk(a) => commands::fk::run(&a),
        Command::Simulate(a) => commands::simulate::run(&a),
        Command::Reproduce(a) => commands::reproduce::run(&a),
        Command::Sweep(a) => commands::sweep::run(&a),
        Command::Workspace(a) => commands::design::workspace(&a),
        Command::Sizing(a) => commands::design::sizing(&a),
        Command::Export { command } => match command {
            ExportCommand::Mjcf(a) => commands::export::mjcf(&a),
        },
        Command::Dynamics { command } => match command {
            DynamicsCommand::Forward(a) => commands::dynamics::forward(&a),
            DynamicsCommand::Inverse(a) => commands::dynamics::inverse(&a),
        },
    };
    match result {
        Ok(Outcome::Success) => ExitCode::SUCCESS,
        Ok(Outcome::SomeLinesFailed) => ExitCode::from(1),
        Ok(Outcome::Interrupted) => ExitCode::from(130),
        // the reader closed our output: it has what it wanted
        Err(err) if output::is_closed_pipe(&err) => ExitCode::from(output::CLOSED_PIPE_STATUS),
        Err(err) => {
            output::warn(format_args!("hexapod: error: {}", causes(&err)));
            ExitCode::from(1)
        }
    }
}
