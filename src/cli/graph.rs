//! `spinal graph FILE [--format dot|svg] [-o OUT]`: the network as a graph. SVG is laid out
//! by Graphviz's `dot` program (Debian package `graphviz`) when it is installed, else by the
//! built-in layout.

use super::{emit, report_diagnostics};
use crate::Front;
use std::path::PathBuf;

/// Output format of the graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum Format {
    /// Graphviz DOT text.
    Dot,
    /// SVG, laid out by Graphviz.
    Svg,
}

/// Arguments of `spinal graph`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// The network file.
    file: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Dot)]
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
    let dot = spinal_net::to_dot(checked);
    let text = match args.format {
        Format::Dot => dot,
        Format::Svg => match spinal_net::dot_to_svg(&dot) {
            Ok((svg, spinal_net::Layout::Graphviz)) => svg,
            Ok((svg, spinal_net::Layout::Builtin)) => {
                eprintln!("note: Graphviz `dot` is not installed: laid out by the built-in layout, without the module boxes (Debian: `apt-get install graphviz` for those)");
                svg
            }
            Err(e) => {
                eprintln!("error: {e}");
                return 1;
            }
        },
    };
    emit(args.output.as_deref(), &text)
}
