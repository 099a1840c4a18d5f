//! The diagnostics fixtures: `tests/fixtures/err/<CODE>_<slug>.snn` reports its code (and
//! the rendering is snapshot), `tests/fixtures/ok/*.snn` checks clean, and every code this
//! crate owns has a fixture.

mod common;

use spinal_syntax::diag::Code;
use std::path::PathBuf;

fn fixtures(dir: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(common::repo().join("tests/fixtures").join(dir))
        .expect("fixtures directory")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "snn"))
        .collect();
    v.sort();
    v
}

/// Codes owned here: E01xx–E05xx and W0xxx.
fn owned(code: &str) -> bool {
    code.starts_with("W0")
        || ["E01", "E02", "E03", "E04", "E05"]
            .iter()
            .any(|p| code.starts_with(p))
}

fn code_of(path: &std::path::Path) -> String {
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or_default();
    stem.split('_').next().unwrap_or_default().to_string()
}

#[test]
fn every_owned_code_has_a_fixture() {
    let have: Vec<String> = fixtures("err").iter().map(|p| code_of(p)).collect();
    let missing: Vec<&str> = Code::all()
        .iter()
        .map(|c| c.as_str())
        .filter(|c| owned(c) && !have.iter().any(|h| h == c))
        .collect();
    assert!(
        missing.is_empty(),
        "codes without a fixture in tests/fixtures/err: {missing:?}"
    );
}

#[test]
fn err_fixtures_report_their_code() {
    let mut failures = Vec::new();
    for path in fixtures("err") {
        let code = code_of(&path);
        if !owned(&code) {
            continue;
        }
        let out = common::run(&path);
        let rendered = out.rendered();
        if !out.diags.iter().any(|d| d.code.as_str() == code) {
            failures.push(format!("{}: no {code} in\n{rendered}", path.display()));
        }
        // Errors never yield a checked network; warnings alone do.
        if code.starts_with('E') && out.checked.is_some() {
            failures.push(format!("{}: checked despite {code}", path.display()));
        }
        if code.starts_with('W') && out.checked.is_none() {
            failures.push(format!(
                "{}: a warning fixture must check\n{rendered}",
                path.display()
            ));
        }
        let name = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default()
            .to_string();
        insta::assert_snapshot!(name, rendered);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn ok_fixtures_are_clean() {
    for path in fixtures("ok") {
        let out = common::run(&path);
        assert!(
            out.diags.is_empty(),
            "{}:\n{}",
            path.display(),
            out.rendered()
        );
        assert!(out.checked.is_some());
    }
}
