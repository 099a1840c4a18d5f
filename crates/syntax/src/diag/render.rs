//! The one renderer: `FILE:LINE:COL: error[E0xx]: message`, then a source excerpt.

use super::{Diagnostic, Severity};
use crate::source::SourceMap;
use std::fmt::Write as _;

/// Renders one diagnostic as plain text (no colour), ending in a newline.
#[must_use]
pub fn render(d: &Diagnostic, sources: &SourceMap) -> String {
    let sev = match d.severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    };
    let mut out = String::new();
    match d.primary_span() {
        Some(span) if (span.file.0 as usize) < sources.len() => {
            let file = sources.file(span.file);
            let (line, col) = file.line_col(span.start);
            let _ = writeln!(
                out,
                "{}:{line}:{col}: {sev}[{}]: {}",
                file.name,
                d.code.as_str(),
                d.message
            );
            for label in &d.labels {
                if (label.span.file.0 as usize) >= sources.len() {
                    continue;
                }
                let f = sources.file(label.span.file);
                let (l, c) = f.line_col(label.span.start);
                let text = f.line_text(l);
                let (l_end, c_end) = f.line_col(label.span.end);
                let width = if l_end == l {
                    (c_end.saturating_sub(c)).max(1)
                } else {
                    1
                };
                let gutter = l.to_string().len();
                let mark = if label.primary { '^' } else { '-' };
                if !label.primary {
                    let _ = writeln!(out, "{:gutter$}--> {}:{l}:{c}", "", f.name);
                }
                let _ = writeln!(out, "{:gutter$} |", "");
                let _ = writeln!(out, "{l} | {text}");
                let pad: String = text
                    .chars()
                    .take(c as usize - 1)
                    .map(|ch| if ch == '\t' { '\t' } else { ' ' })
                    .collect();
                let marks: String = std::iter::repeat_n(mark, width as usize).collect();
                let sep = if label.message.is_empty() { "" } else { " " };
                let _ = writeln!(out, "{:gutter$} | {pad}{marks}{sep}{}", "", label.message);
            }
        }
        _ => {
            let _ = writeln!(out, "{sev}[{}]: {}", d.code.as_str(), d.message);
        }
    }
    for note in &d.notes {
        let _ = writeln!(out, "  = note: {note}");
    }
    if let Some(help) = &d.help {
        let _ = writeln!(out, "  = help: {help}");
    }
    out
}

/// Renders many diagnostics, separated by blank lines.
#[must_use]
pub fn render_all(ds: &[Diagnostic], sources: &SourceMap) -> String {
    ds.iter()
        .map(|d| render(d, sources))
        .collect::<Vec<_>>()
        .join("\n")
}
