//! The example networks and the syntax fixtures: AST snapshots, formatter round trips,
//! rendered diagnostics.

use spinal_syntax::diag::render_all;
use spinal_syntax::source::SourceMap;
use spinal_syntax::{load, parse, print, strip_spans};
use std::path::{Path, PathBuf};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// `.snn` files directly in `dir` (and in `dir/lib` when `lib`), sorted.
fn snn_files(dir: &Path, lib: bool) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut dirs = vec![dir.to_path_buf()];
    if lib {
        dirs.push(dir.join("lib"));
    }
    for d in dirs {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.extension().is_some_and(|x| x == "snn") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

fn networks() -> Vec<PathBuf> {
    let files = snn_files(&Path::new(ROOT).join("networks"), true);
    assert!(
        files.len() >= 4,
        "expected the example networks, found {files:?}"
    );
    files
}

/// A snapshot name from the path below the repository root: `networks/lib/x.snn` → `networks__lib__x`.
fn snap_name(p: &Path) -> String {
    let rel = p.strip_prefix(ROOT).unwrap_or(p);
    rel.with_extension("")
        .to_string_lossy()
        .replace(['/', '\\'], "__")
        .trim_start_matches("__")
        .to_string()
}

fn parse_file(p: &Path) -> spinal_syntax::ast::Ast {
    let text = std::fs::read_to_string(p).expect("readable fixture");
    let mut sm = SourceMap::new();
    let id = sm.add(p.display().to_string(), text.clone());
    match parse(id, &text) {
        Ok(ast) => ast,
        Err(ds) => panic!("{} does not parse:\n{}", p.display(), render_all(&ds, &sm)),
    }
}

#[test]
fn every_network_parses_and_matches_its_snapshot() {
    for p in networks() {
        let ast = parse_file(&p);
        insta::assert_json_snapshot!(snap_name(&p), ast);
    }
}

#[test]
fn every_network_loads_with_its_includes() {
    for p in snn_files(&Path::new(ROOT).join("networks"), false) {
        let mut sm = SourceMap::new();
        let (prog, ds) = load(&p, &mut sm);
        assert!(ds.is_empty(), "{}:\n{}", p.display(), render_all(&ds, &sm));
        let prog = prog.expect("program");
        assert!(!prog.items().is_empty());
    }
}

fn round_trip(p: &Path) {
    let ast = parse_file(p);
    let printed = print(&ast);
    let mut sm = SourceMap::new();
    let id = sm.add("printed", printed.clone());
    let again = match parse(id, &printed) {
        Ok(a) => a,
        Err(ds) => panic!(
            "printed {} does not parse:\n{}\n{printed}",
            p.display(),
            render_all(&ds, &sm)
        ),
    };
    assert_eq!(
        strip_spans(&ast),
        strip_spans(&again),
        "round trip changed {}:\n{printed}",
        p.display()
    );
    assert_eq!(
        print(&again),
        printed,
        "printing is not idempotent for {}",
        p.display()
    );
}

#[test]
fn networks_round_trip_through_the_formatter() {
    for p in networks() {
        round_trip(&p);
    }
}

#[test]
fn ok_fixtures_round_trip_through_the_formatter() {
    for p in snn_files(&Path::new(ROOT).join("tests/fixtures/ok"), false) {
        round_trip(&p);
    }
}

#[test]
fn formatter_keeps_comments_and_blank_lines() {
    let src = "// header\nnetwork n  // the name\n\n\n// a neuron\nneuron a : lif { I = 1 nA }\n\
               for s in Side {\n  // inside\n  neuron b[s] : lif\n  // at the end\n}\n// last\n";
    let ast = parse(spinal_syntax::source::FileId(0), src).expect("parses");
    let out = print(&ast);
    assert_eq!(
        out,
        "// header\nnetwork n  // the name\n\n// a neuron\nneuron a : lif { I = 1 nA }\n\
         for s in Side {\n  // inside\n  neuron b[s] : lif\n  // at the end\n}\n// last\n"
    );
}

/// The rendered diagnostics of every syntax fixture `E00xx_*.snn`; each must report its code.
#[test]
fn syntax_error_fixtures_render_as_snapshotted() {
    let dir = Path::new(ROOT).join("tests/fixtures/err");
    let files: Vec<PathBuf> = snn_files(&dir, false)
        .into_iter()
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("E00"))
        })
        .collect();
    assert!(
        files.len() >= 8,
        "expected the E00xx fixtures, found {}",
        files.len()
    );
    for p in files {
        let name = p
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default()
            .to_string();
        let code = &name[..5];
        // Relative to the crate, so that snapshots do not hold machine paths.
        let rel = PathBuf::from("../../tests/fixtures/err").join(&name);
        let mut sm = SourceMap::new();
        let (prog, ds) = load(&rel, &mut sm);
        assert!(prog.is_none(), "{name} loaded without error");
        assert!(
            ds.iter().any(|d| d.code.as_str() == code),
            "{name} does not report {code}: {:?}",
            ds.iter().map(|d| d.code.as_str()).collect::<Vec<_>>()
        );
        for d in &ds {
            for l in &d.labels {
                let f = sm.file(l.span.file);
                assert!(l.span.start <= l.span.end && l.span.end as usize <= f.text.len());
            }
        }
        let rendered = render_all(&ds, &sm);
        let first = rendered.lines().next().unwrap_or_default();
        assert!(
            first.contains(&format!(": error[{code}]: ")),
            "{name}: first line is `{first}`"
        );
        insta::assert_snapshot!(format!("err__{}", &name[..name.len() - 4]), rendered);
    }
}
