//! Shared helpers: load, lower, check and render a `.snn` file.

#![allow(dead_code)]

use spinal_net::{CheckedNetwork, Compiled};
use spinal_syntax::diag::{render_all, Diagnostic};
use spinal_syntax::source::SourceMap;
use std::path::{Path, PathBuf};

/// The repository root.
pub fn repo() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// Everything a run of the front half of the pipeline says about one file.
pub struct Outcome {
    pub sources: SourceMap,
    pub diags: Vec<Diagnostic>,
    pub checked: Option<CheckedNetwork>,
}

impl Outcome {
    pub fn rendered(&self) -> String {
        render_all(&self.diags, &self.sources)
    }
    pub fn compiled(&self) -> Compiled {
        Compiled::new(self.checked.as_ref().expect("the network checks"))
    }
}

/// Loads, lowers and checks `path`; diagnostics sorted as printed, with file names
/// relative to the repository root so snapshots do not depend on where it lives.
pub fn run(path: &Path) -> Outcome {
    let text = std::fs::read_to_string(path).expect("fixture readable");
    run_text(path, text)
}

/// [`run`] on text held in memory (as if it were the file at `path`).
pub fn run_text(path: &Path, text: String) -> Outcome {
    let mut sources = SourceMap::new();
    let name = path
        .strip_prefix(repo())
        .unwrap_or(path)
        .display()
        .to_string()
        .replace('\\', "/");
    let (program, mut diags) = spinal_syntax::load_source(&name, text, path, &mut sources);
    let mut checked = None;
    if let Some(program) = program {
        let (net, d) = spinal_net::lower(&program, &sources);
        diags.extend(d.into_sorted());
        if let Some(net) = net {
            match spinal_net::check(net) {
                Ok(c) => {
                    diags.extend(c.warnings().iter().cloned());
                    checked = Some(c);
                }
                Err(d) => diags.extend(d.into_sorted()),
            }
        }
    }
    let mut all = spinal_syntax::diag::Diagnostics::new();
    all.extend(diags);
    Outcome {
        sources,
        diags: all.into_sorted(),
        checked,
    }
}
