//! The command-line interface: one file per command. Each command returns the exit code
//! of the contract in ARCHITECTURE.md; usage errors are clap's (exit 2).

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod output;

pub(crate) use output::write_atomic;

/// spinal — compile and simulate declarative spiking neural controllers.
#[derive(Debug, Parser)]
#[command(name = "spinal", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {}

/// Runs the command line and returns the process exit code.
#[must_use]
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // clap prints help/version to stdout with exit 0, usage errors to stderr with 2.
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    let code: u8 = match cli.command {};
    ExitCode::from(code)
}
