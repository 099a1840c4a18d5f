//! The front end of `spinal`: source files, diagnostics, units, the `.snn` grammar,
//! its AST, the parser and the canonical printer. Only this crate knows pest.

pub mod ast;
pub mod diag;
pub mod source;
pub mod units;
