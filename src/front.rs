//! The front of the pipeline as one call: load (with includes), lower, check.

use spinal_syntax::diag::{Code, Diagnostic, Severity};
use spinal_syntax::source::SourceMap;
use std::path::Path;

pub use spinal_net::CheckedNetwork;

/// A network file taken through parse, lower and check, with everything that was said.
#[derive(Debug)]
pub struct Front {
    /// Every file read, for rendering diagnostics.
    pub sources: SourceMap,
    /// Errors and warnings, sorted by position.
    pub diagnostics: Vec<Diagnostic>,
    /// The checked network, when there was no error.
    pub checked: Option<CheckedNetwork>,
}

impl Front {
    /// Loads `path` and everything it includes, lowers and checks it.
    #[must_use]
    pub fn load(path: &Path) -> Front {
        let mut sources = SourceMap::new();
        let (program, mut diagnostics) = spinal_syntax::load(path, &mut sources);
        let mut checked = None;
        if let Some(program) = program {
            let (network, lowered) = spinal_net::lower(&program, &sources);
            diagnostics.extend(lowered.items().iter().cloned());
            if let Some(network) = network {
                match spinal_net::check(network) {
                    Ok(c) => {
                        diagnostics.extend(c.warnings().iter().cloned());
                        checked = Some(c);
                    }
                    Err(ds) => diagnostics.extend(ds.items().iter().cloned()),
                }
            }
        }
        let has_errors = diagnostics.iter().any(|d| d.severity == Severity::Error);
        if has_errors {
            checked = None;
        }
        let mut sink = spinal_syntax::diag::Diagnostics::new();
        sink.extend(diagnostics);
        let mut diagnostics = sink.into_sorted();
        diagnostics.dedup();
        Front {
            sources,
            diagnostics,
            checked,
        }
    }

    /// The exit code of `spinal check`: 2 when a file could not be read, 1 on errors, else 0.
    #[must_use]
    pub fn exit_code(&self) -> u8 {
        if self.diagnostics.iter().any(|d| d.code == Code::IO) {
            2
        } else if self
            .diagnostics
            .iter()
            .any(|d| d.severity == Severity::Error)
        {
            1
        } else {
            0
        }
    }
}
