//! Imports AnimatLab 2 neural models (`.aproj` projects and `.asim` engine files) as
//! spinal source.
//!
//! The import runs in two stages:
//! 1. [`read_model`]: XML → [`model::Model`], a typed record of the IntegrateFireSim and
//!    FiringRateSim content (neurons, synapse types, connections, firing-rate neurons and
//!    synapses, adapters, current stimuli) in SI units,
//!    with every ID checked and every element that is left out listed in an
//!    [`ImportReport`].
//! 2. [`import`]: the model → a `spinal_syntax` AST and its canonical text (the network
//!    then goes through the same pipeline as hand-written source).
//!
//! Limits against hostile input: the text size is capped ([`ImportOptions::max_bytes`]),
//! DTDs and entities are refused, and element nesting is capped
//! ([`ImportOptions::max_depth`]).

mod aproj;
mod asim;
mod assemble;
mod body;
mod emit;
mod error;
pub mod model;
mod read;
mod report;
mod stimulus;
mod xml;

pub use error::{ErrorKind, ImportError};
pub use report::{Disposition, ImportCounts, ImportReport, ItemKind, ReportItem};

/// How to import.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ImportOptions {
    /// Fail when anything that changes the network's behaviour cannot be imported.
    pub strict: bool,
    /// Largest accepted file, in bytes.
    pub max_bytes: usize,
    /// Deepest accepted element nesting.
    pub max_depth: usize,
}

impl Default for ImportOptions {
    fn default() -> Self {
        Self {
            strict: false,
            max_bytes: 64 * 1024 * 1024,
            max_depth: 256,
        }
    }
}

/// The result of an import.
#[derive(Debug, Clone)]
pub struct Imported {
    /// The network as a syntax tree (spans are `Span::default()`; provenance is in the
    /// ID comments and in [`Imported::model`]).
    pub ast: spinal_syntax::ast::Ast,
    /// The tree printed by the canonical printer: the `.snn` source.
    pub text: String,
    /// The intermediate model the tree was made from.
    pub model: model::Model,
    /// What was imported and what was not.
    pub report: ImportReport,
}

/// Imports an AnimatLab file as spinal source.
///
/// `path_name` is the file name as given (it names the network of an `.asim` and appears
/// in the report); `text` is the file's content.
///
/// # Errors
/// As [`read_model`].
pub fn import(path_name: &str, text: &str, opts: &ImportOptions) -> Result<Imported, ImportError> {
    let named = |mut e: ImportError| {
        e.file = path_name.to_string();
        e
    };
    let (model, mut report) = read(path_name, text, opts).map_err(named)?;
    let ast = emit::emit(&model, path_name, &mut report);
    report.sort();
    if opts.strict {
        strict(&report).map_err(named)?;
    }
    let text = spinal_syntax::print(&ast);
    Ok(Imported {
        ast,
        text,
        model,
        report,
    })
}

/// Reads the neural content of an AnimatLab file into the intermediate model.
///
/// `path_name` is the file name as the user gave it (used in the report and for the model
/// name of an `.asim`); `text` is its content. The format is told by the root element.
///
/// # Errors
/// Malformed XML, a limit exceeded, a missing or unreadable value, an unknown unit scale
/// or a dangling ID, each with the element path and line:column; with
/// [`ImportOptions::strict`], anything reported as [`Disposition::Lost`].
pub fn read_model(
    path_name: &str,
    text: &str,
    opts: &ImportOptions,
) -> Result<(model::Model, ImportReport), ImportError> {
    let named = |mut e: ImportError| {
        e.file = path_name.to_string();
        e
    };
    let (model, report) = read(path_name, text, opts).map_err(named)?;
    if opts.strict {
        strict(&report).map_err(named)?;
    }
    Ok((model, report))
}

fn read(
    path_name: &str,
    text: &str,
    opts: &ImportOptions,
) -> Result<(model::Model, ImportReport), ImportError> {
    xml::reset_lines();
    let doc = xml::parse(text, opts.max_bytes, opts.max_depth)?;
    let mut report = ImportReport::new(path_name);
    let stem = file_stem(path_name);
    let root = doc.root_element();
    let model = match root.tag_name().name() {
        "Simulation" => asim::read(&doc, &stem, &mut report)?,
        "Project" => aproj::read(&doc, &stem, &mut report)?,
        other => {
            return Err(ImportError::at(
                ErrorKind::NotAnimatLab,
                format!(
                    "the root element is <{other}>; an AnimatLab project has <Project> and a simulation <Simulation>"
                ),
                root,
            ))
        }
    };
    report.sort();
    Ok((model, report))
}

/// Fails on the first item that changes the network's behaviour.
fn strict(report: &ImportReport) -> Result<(), ImportError> {
    let Some(item) = report.lost().next() else {
        return Ok(());
    };
    let n = report.lost().count();
    let mut e = ImportError::new(
        ErrorKind::Unsupported,
        format!(
            "strict import: {n} element(s) cannot be represented; the first: {}",
            item.reason
        ),
    );
    e.element = Some(item.element.path.clone());
    e.line = item.element.line;
    e.column = 1;
    Err(e)
}

/// The file name without directories and extension.
fn file_stem(path_name: &str) -> String {
    let base = path_name.rsplit(['/', '\\']).next().unwrap_or(path_name);
    match base.rfind('.') {
        Some(i) if i > 0 => base[..i].to_string(),
        _ => base.to_string(),
    }
}
