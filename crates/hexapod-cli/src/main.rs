//! The `hexapod` command. This file is the only place that turns results into
//! exit codes and prints error chains.

mod args;
mod commands;
mod input;
mod jsonl;

use std::process::ExitCode;

use clap::Parser;

use args::{Cli, Command, DynamicsCommand};

/// What a command reports back when it did not fail outright.
pub enum Outcome {
    /// Everything went through.
    Success,
    /// Some batch lines failed (each got its `{"error": …}` line), or a
    /// simulation stopped early (its outputs are written all the same).
    SomeLinesFailed,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Check(a) => commands::check::run(&a),
        Command::Ik(a) => commands::ik::run(&a),
        Command::Fk(a) => commands::fk::run(&a),
        Command::Simulate(a) => commands::simulate::run(&a),
        Command::Reproduce(a) => commands::reproduce::run(&a),
        Command::Dynamics { command } => match command {
            DynamicsCommand::Forward(a) => commands::dynamics::forward(&a),
            DynamicsCommand::Inverse(a) => commands::dynamics::inverse(&a),
        },
    };
    match result {
        Ok(Outcome::Success) => ExitCode::SUCCESS,
        Ok(Outcome::SomeLinesFailed) => ExitCode::from(1),
        Err(err) => {
            eprintln!("hexapod: error: {err:#}");
            ExitCode::from(1)
        }
    }
}
