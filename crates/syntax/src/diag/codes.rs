//! The registry of diagnostic codes. Codes are stable: never renumber or reuse one.
//!
//! Ranges: `E00xx` syntax and files, `E01xx` names and modules, `E02xx` units,
//! `E03xx` values out of range, `E04xx` body bindings, `E05xx` includes and expansion,
//! `E07xx` AnimatLab import, `W0xxx` warnings.

use super::Severity;

/// A stable diagnostic code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Code(&'static str, &'static str);

impl Code {
    /// The code as printed, e.g. `E0101`.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        self.0
    }

    /// A one-line description of what the code means.
    #[must_use]
    pub fn summary(self) -> &'static str {
        self.1
    }

    /// Errors start with `E`, warnings with `W`.
    #[must_use]
    pub fn severity(self) -> Severity {
        if self.0.starts_with('W') {
            Severity::Warning
        } else {
            Severity::Error
        }
    }

    /// Looks a code up by its text.
    #[must_use]
    pub fn from_str(s: &str) -> Option<Code> {
        ALL.iter().copied().find(|c| c.0 == s)
    }
}

macro_rules! codes {
    ($($name:ident = $code:literal, $summary:literal;)*) => {
        impl Code {
            $(
                #[doc = $summary]
                pub const $name: Code = Code($code, $summary);
            )*
        }
        /// Every code, in registry order.
        pub(crate) const ALL: &[Code] = &[$(Code::$name),*];
    };
}

impl Code {
    /// Every registered code.
    #[must_use]
    pub fn all() -> &'static [Code] {
        ALL
    }
}

codes! {
    // E00xx: syntax and files
    SYNTAX = "E0001", "syntax error";
    IO = "E0002", "a file cannot be read";
    // E01xx: names and modules (lowering)
    // E02xx: units
    // E03xx: values out of range
    // E04xx: body bindings
    // E05xx: includes and expansion
    // E07xx: AnimatLab import
    IMPORT_MALFORMED = "E0701", "an imported file is not well-formed XML";
    IMPORT_LIMIT = "E0702", "an imported file exceeds a size, depth or entity limit";
    IMPORT_NOT_ANIMATLAB = "E0703", "an imported file is not an AnimatLab project or simulation";
    IMPORT_BAD_VALUE = "E0704", "an imported element is missing or has a bad value";
    IMPORT_UNKNOWN_SCALE = "E0705", "an imported scaled number has an unknown unit scale";
    IMPORT_DANGLING_ID = "E0706", "an imported element refers to an ID that does not exist";
    IMPORT_UNSUPPORTED = "E0707", "an imported element cannot be represented (strict import)";
    // W0xxx: warnings
}
