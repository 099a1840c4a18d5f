//! Snapshot testing of compiled networks, for users' own test suites.
//!
//! A network's canonical compiled text is sorted, in SI units, with every parameter
//! explicit and a content hash, so a snapshot of it changes exactly when the network's
//! meaning changes — not when its file is reformatted or reordered. With
//! [insta](https://insta.rs):
//!
//! ```no_run
//! #[test]
//! fn controller_is_unchanged() {
//!     insta::assert_snapshot!(spinal::snapshot("networks/biped.snn"));
//! }
//! ```
//!
//! `cargo insta review` then shows a changed conductance as a one-line diff.

use crate::Front;
use std::path::Path;

/// The canonical compiled text of the network at `path`; when it does not check, the
/// rendered diagnostics instead (so a snapshot also pins the errors a fixture must give).
#[must_use]
pub fn snapshot(path: impl AsRef<Path>) -> String {
    let front = Front::load(path.as_ref());
    match &front.checked {
        Some(checked) => spinal_net::Compiled::new(checked).to_text(),
        None => spinal_syntax::diag::render_all(&front.diagnostics, &front.sources),
    }
}
