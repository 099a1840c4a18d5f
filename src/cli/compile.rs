//! `spinal compile FILE [--format text|json] [-o OUT]`: the canonical compiled network.

use super::{emit, report_diagnostics};
use crate::Front;
use std::path::PathBuf;

/// Output format of the compiled network.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum Format {
    /// Readable, sorted, SI units.
    Text,
    /// The same content as JSON (what `spinal diff` also reads).
    Json,
}

/// Arguments of `spinal compile`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// The network file.
    file: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Write to this file (atomically) instead of stdout.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

pub(crate) fn run(args: &Args) -> u8 {
    let front = Front::load(&args.file);
    report_diagnostics(&front.diagnostics, &front.sources);
    let Some(checked) = &front.checked else {
        return front.exit_code().max(1);
    };
    let compiled = spinal_net::Compiled::new(checked);
    let text = match args.format {
        Format::Text => compiled.to_text(),
        Format::Json => compiled.to_json(),
    };
    emit(args.output.as_deref(), &text)
}
