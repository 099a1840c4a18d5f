//! `spinal check FILE...`: parse, lower and validate; every diagnostic, errors and warnings.

use super::report_diagnostics;
use crate::Front;
use std::path::PathBuf;

/// Arguments of `spinal check`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// Network files to check.
    #[arg(required = true)]
    files: Vec<PathBuf>,
}

pub(crate) fn run(args: &Args) -> u8 {
    let mut code = 0u8;
    for path in &args.files {
        let front = Front::load(path);
        report_diagnostics(&front.diagnostics, &front.sources);
        code = code.max(front.exit_code());
    }
    code
}
