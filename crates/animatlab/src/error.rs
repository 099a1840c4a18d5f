//! Import errors: what went wrong, the XML element it is about, and where it is.

use std::fmt;

use roxmltree::Node;
use spinal_syntax::diag::{Code, Diagnostic};
use spinal_syntax::source::{FileId, Span};

/// What kind of failure an [`ImportError`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ErrorKind {
    /// The text is not well-formed XML.
    Malformed,
    /// The file is larger than the configured limit.
    TooLarge,
    /// A DTD, an entity loop or nesting beyond the depth limit.
    Limit,
    /// The root element is neither `<Project>` (.aproj) nor `<Simulation>` (.asim).
    NotAnimatLab,
    /// A required element is absent.
    Missing,
    /// A value cannot be read (not a number, not a boolean, out of range).
    BadValue,
    /// A ScaledNumber has a `Scale` name AnimatLab does not define.
    UnknownScale,
    /// An ID refers to nothing (a synapse to a missing neuron, an OffPage to nothing).
    DanglingId,
    /// With [`crate::ImportOptions::strict`], something could not be imported.
    Unsupported,
}

impl ErrorKind {
    /// The diagnostic code for this kind.
    #[must_use]
    pub fn code(self) -> Code {
        match self {
            ErrorKind::Malformed => Code::IMPORT_MALFORMED,
            ErrorKind::TooLarge | ErrorKind::Limit => Code::IMPORT_LIMIT,
            ErrorKind::NotAnimatLab => Code::IMPORT_NOT_ANIMATLAB,
            ErrorKind::Missing | ErrorKind::BadValue => Code::IMPORT_BAD_VALUE,
            ErrorKind::UnknownScale => Code::IMPORT_UNKNOWN_SCALE,
            ErrorKind::DanglingId => Code::IMPORT_DANGLING_ID,
            ErrorKind::Unsupported => Code::IMPORT_UNSUPPORTED,
        }
    }
}

/// A failed import. `line`/`column` are 1-based (0 when the error is about the whole file).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ImportError {
    /// The imported file's name as given (set by [`crate::import`] and [`crate::read_model`]).
    pub file: String,
    /// What went wrong, as a category.
    pub kind: ErrorKind,
    /// What went wrong, in words.
    pub message: String,
    /// The element path, e.g. `Simulation/Environment/.../Neuron[3]`.
    pub element: Option<String>,
    /// 1-based line.
    pub line: u32,
    /// 1-based column.
    pub column: u32,
    /// Byte offset of the element in the file (for a source span).
    pub offset: usize,
}

impl ImportError {
    /// An error about the whole file.
    pub(crate) fn new(kind: ErrorKind, message: impl Into<String>) -> Self {
        Self {
            file: String::new(),
            kind,
            message: message.into(),
            element: None,
            line: 0,
            column: 0,
            offset: 0,
        }
    }

    /// An error about one element.
    pub(crate) fn at(kind: ErrorKind, message: impl Into<String>, node: Node<'_, '_>) -> Self {
        let (line, column) = crate::xml::pos(node);
        Self {
            file: String::new(),
            kind,
            message: message.into(),
            element: Some(crate::xml::path(node)),
            line,
            column,
            offset: node.range().start,
        }
    }

    /// The error as a diagnostic in `file` (the imported XML added to a `SourceMap`).
    #[must_use]
    pub fn diagnostic(&self, file: FileId) -> Diagnostic {
        let mut d = if self.line == 0 {
            Diagnostic::unplaced(self.kind.code(), self.message.clone())
        } else if self.offset == 0 && self.line > 1 {
            Diagnostic::unplaced(self.kind.code(), self.message.clone())
                .with_note(format!("at line {}", self.line))
        } else {
            Diagnostic::new(
                self.kind.code(),
                Span::new(file, self.offset, self.offset + 1),
                self.message.clone(),
            )
        };
        if let Some(e) = &self.element {
            d = d.with_note(format!("in element {e}"));
        }
        d
    }
}

impl fmt::Display for ImportError {
    /// `FILE:LINE:COL: error[E07xx]: message (in element path)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.file.is_empty() {
            write!(f, "{}:", self.file)?;
        }
        if self.line > 0 {
            write!(f, "{}:{}:", self.line, self.column)?;
        }
        if !self.file.is_empty() || self.line > 0 {
            f.write_str(" ")?;
        }
        write!(f, "error[{}]: {}", self.kind.code().as_str(), self.message)?;
        if let Some(e) = &self.element {
            write!(f, " (in {e})")?;
        }
        Ok(())
    }
}

impl std::error::Error for ImportError {}
