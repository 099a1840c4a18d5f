//! The canonical compiled form: snapshots of every example network, hash invariance,
//! determinism, the semantic diff, and the module-based twin of a hand-expanded network.

mod common;

use spinal_net::{diff, Change, Compiled};
use std::path::{Path, PathBuf};

fn networks() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(common::repo().join("networks"))
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    v.retain(|p| p.extension().is_some_and(|x| x == "snn"));
    v.sort();
    v
}

fn ok(name: &str) -> PathBuf {
    common::repo().join("tests/fixtures/ok").join(name)
}

fn compiled_text(path: &Path, text: &str) -> Compiled {
    let out = common::run_text(path, text.to_string());
    assert!(
        out.checked.is_some(),
        "{}:\n{}",
        path.display(),
        out.rendered()
    );
    out.compiled()
}

#[test]
fn example_networks_snapshot() {
    let nets = networks();
    if nets.is_empty() {
        println!("no networks/*.snn yet; nothing to snapshot");
    }
    for path in nets {
        let out = common::run(&path);
        let Some(checked) = &out.checked else {
            panic!("{} does not check:\n{}", path.display(), out.rendered());
        };
        let c = Compiled::new(checked);
        let name = format!(
            "network_{}",
            path.file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or_default()
        );
        insta::assert_snapshot!(name, c.to_text());
    }
}

/// Parses `path`, applies `edit` to its AST, prints it back.
fn reprint(path: &Path, edit: impl Fn(&mut spinal_syntax::ast::Ast)) -> String {
    let text = std::fs::read_to_string(path).expect("readable");
    let mut ast = spinal_syntax::parse(spinal_syntax::source::FileId(0), &text).expect("parses");
    edit(&mut ast);
    spinal_syntax::print(&ast)
}

#[test]
fn hash_ignores_formatting_and_order() {
    let mut files: Vec<PathBuf> = networks();
    files.extend([ok("bindings.snn"), ok("twin_modules.snn")]);
    for path in files {
        let text = std::fs::read_to_string(&path).expect("readable");
        if text.contains("include ") {
            continue; // reprinting moves the file; includes would not resolve
        }
        let base = compiled_text(&path, &text);
        let printed = reprint(&path, |_| {});
        assert_eq!(
            compiled_text(&path, &printed).hash,
            base.hash,
            "{}: reformatted",
            path.display()
        );
        let reversed = reprint(&path, |a| a.items.reverse());
        let c = compiled_text(&path, &reversed);
        assert_eq!(c.hash, base.hash, "{}: reordered", path.display());
        assert!(diff(&base, &c).is_empty());
        // Comments and blank lines are not meaning either.
        let spaced = text.replace('\n', "\n\n// a comment\n");
        assert_eq!(
            compiled_text(&path, &spaced).hash,
            base.hash,
            "{}: spaced",
            path.display()
        );
    }
}

#[test]
fn one_conductance_changes_the_hash_and_the_diff_names_it() {
    let path = ok("twin_modules.snn");
    let text = std::fs::read_to_string(&path).expect("readable");
    let a = compiled_text(&path, &text);
    let changed = text.replace(
        "rg.b -> leg[R].a : exc { g_max = 0.6 uS }",
        "rg.b -> leg[R].a : exc { g_max = 0.61 uS }",
    );
    assert_ne!(changed, text);
    let b = compiled_text(&path, &changed);
    assert_ne!(a.hash, b.hash);
    let d = diff(&a, &b);
    assert_eq!(d.changes.len(), 1, "{d}");
    match &d.changes[0] {
        Change::Value {
            what,
            name,
            param,
            old,
            new,
            unit,
        } => {
            assert_eq!(*what, "synapse");
            assert_eq!(name, "rg.b -> leg[R].a : exc");
            assert_eq!(param, "g_max");
            assert!((old - 0.6e-6).abs() < 1e-18 && (new - 0.61e-6).abs() < 1e-18);
            assert_eq!(unit, "S");
        }
        other => panic!("unexpected change {other:?}"),
    }
    assert_eq!(
        d.to_string(),
        "~ synapse rg.b -> leg[R].a : exc: g_max 600 nS → 610 nS\n"
    );
}

/// A change past the twelve digits that a prefixed value shows is written in full, so that
/// the old and new values never read the same.
#[test]
fn a_change_in_the_last_digits_is_written_in_full() {
    let path = ok("twin_modules.snn");
    let text = std::fs::read_to_string(&path).expect("readable");
    let a = compiled_text(&path, &text);
    let changed = text.replace(
        "rg.b -> leg[R].a : exc { g_max = 0.6 uS }",
        "rg.b -> leg[R].a : exc { g_max = 0.60000000000001 uS }",
    );
    assert_ne!(changed, text);
    let d = diff(&a, &compiled_text(&path, &changed)).to_string();
    let line = d.lines().next().expect("one change");
    let (old, new) = line.split_once(" → ").expect("old → new");
    let (old, new) = (old.rsplit(' ').nth(1), new.split(' ').next());
    assert_ne!(old, new, "{d}");
    assert!(d.ends_with(" S\n"), "{d}");
}

#[test]
fn compiling_twice_gives_identical_bytes_and_json_round_trips() {
    for path in [ok("bindings.snn"), ok("twin_modules.snn")] {
        let a = common::run(&path).compiled();
        let b = common::run(&path).compiled();
        assert_eq!(a.to_json(), b.to_json());
        assert_eq!(a.to_text(), b.to_text());
        let back = Compiled::from_json(&a.to_json()).expect("reads back");
        assert_eq!(back, a);
        assert!(diff(&back, &a).is_empty());
        // A hand-edited file is refused.
        let edited = a.to_json().replacen("\"seed\": ", "\"seed\": 1", 1);
        assert!(Compiled::from_json(&edited).is_err());
    }
}

#[test]
fn diff_reports_added_and_removed() {
    let path = ok("twin_modules.snn");
    let text = std::fs::read_to_string(&path).expect("readable");
    let a = compiled_text(&path, &text);
    let more = format!(
        "{text}\nneuron extra : cell {{ I = 15 nA }}\nextra -> rg.a : exc\nrg.a -> extra : exc\n"
    );
    let b = compiled_text(&path, &more);
    let d = diff(&a, &b);
    let s = d.to_string();
    assert!(s.contains("+ neuron extra"), "{s}");
    assert!(s.contains("+ synapse extra -> rg.a : exc"), "{s}");
    assert!(s.contains("+ synapse rg.a -> extra : exc"), "{s}");
    assert_eq!(d.changes.len(), 3, "{s}");
    let back = diff(&b, &a).to_string();
    assert!(back.contains("- neuron extra"), "{back}");
}

#[test]
fn multi_edges_pair_deterministically() {
    let path = ok("twin_modules.snn");
    let text = std::fs::read_to_string(&path).expect("readable");
    let two = format!("{text}\nrg.a -> rg.b : exc {{ g_max = 0.1 uS }}\nrg.a -> rg.b : exc {{ g_max = 0.2 uS }}\n");
    let three = format!("{text}\nrg.a -> rg.b : exc {{ g_max = 0.2 uS }}\nrg.a -> rg.b : exc {{ g_max = 0.3 uS }}\nrg.a -> rg.b : exc {{ g_max = 0.1 uS }}\n");
    let (a, b) = (compiled_text(&path, &two), compiled_text(&path, &three));
    let d = diff(&a, &b);
    // Paired in value order: 0.1 ↔ 0.1, 0.2 ↔ 0.2; 0.3 is the added one.
    assert_eq!(d.changes.len(), 1, "{d}");
    assert!(
        matches!(
            &d.changes[0],
            Change::Added {
                what: "synapse",
                ..
            }
        ),
        "{d}"
    );
}

/// Flattens module names the way the hand-expanded twin writes them.
fn flat(name: &str) -> String {
    name.replace("].", "_")
        .replace(['[', '.'], "_")
        .replace(']', "")
}

#[test]
fn module_based_network_equals_its_hand_expanded_twin() {
    let modular = common::run(&ok("twin_modules.snn")).compiled();
    let hand = common::run(&ok("twin_flat.snn")).compiled();
    let mut renamed = modular.clone();
    for n in &mut renamed.neurons {
        n.name = flat(&n.name);
    }
    for s in &mut renamed.synapses {
        s.pre = flat(&s.pre);
        s.post = flat(&s.post);
    }
    renamed.neurons.sort_by(|a, b| a.name.cmp(&b.name));
    renamed
        .synapses
        .sort_by(|a, b| (&a.pre, &a.post).cmp(&(&b.pre, &b.post)));
    renamed.hash = renamed.compute_hash();
    let d = diff(&renamed, &hand);
    assert!(d.is_empty(), "{d}");
    assert_eq!(renamed.hash, hand.hash);
    assert_eq!(renamed.neurons.len(), 6);
    assert_eq!(renamed.synapses.len(), 10);
}
