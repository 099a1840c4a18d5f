//! What the parser makes of individual constructs, and what it says about mistakes.

use spinal_syntax::ast::*;
use spinal_syntax::diag::render;
use spinal_syntax::source::{FileId, SourceMap};
use spinal_syntax::units::Dim;
use spinal_syntax::{parse, print};

fn ok(src: &str) -> Ast {
    match parse(FileId(0), src) {
        Ok(a) => a,
        Err(ds) => panic!("does not parse: {ds:#?}"),
    }
}

fn err(src: &str) -> (String, String) {
    let ds = parse(FileId(0), src).expect_err("should not parse");
    let mut sm = SourceMap::new();
    sm.add("t.snn", src);
    (ds[0].code.as_str().to_string(), render(&ds[0], &sm))
}

fn items(a: &Ast) -> Vec<&ItemKind> {
    a.items.iter().map(|i| &i.kind).collect()
}

#[test]
fn arrows_have_their_kinds() {
    let a = ok("a -> b : e\na -| b : i\na <-> b : g");
    let kinds: Vec<ArrowKind> = a
        .items
        .iter()
        .filter_map(|i| match &i.kind {
            ItemKind::Connection(c) => Some(c.arrow.kind),
            _ => None,
        })
        .collect();
    assert_eq!(
        kinds,
        [ArrowKind::Excite, ArrowKind::Inhibit, ArrowKind::Electrical]
    );
}

#[test]
fn loop_variables_are_told_from_literal_elements() {
    let a = ok("for s in Side { hip[s].flx -> hip[other(s)].ext : exc\n rg[L] -> x[s] : exc }");
    let ItemKind::For(f) = items(&a)[0] else {
        panic!("a loop")
    };
    let ItemKind::Connection(c) = &f.body.items[0].kind else {
        panic!("a connection")
    };
    assert!(
        matches!(&c.from.segments[0].index.as_ref().unwrap().kind, IndexKind::Var(v) if v.name == "s")
    );
    assert!(
        matches!(&c.to.segments[0].index.as_ref().unwrap().kind, IndexKind::Other(v) if v.name == "s")
    );
    assert_eq!(c.to.segments[1].name.name, "ext");
    let ItemKind::Connection(c) = &f.body.items[1].kind else {
        panic!("a connection")
    };
    assert!(
        matches!(&c.from.segments[0].index.as_ref().unwrap().kind, IndexKind::Literal(v) if v.name == "L")
    );
}

#[test]
fn quantities_keep_text_and_si_value() {
    let a = ok("neuron a : lif { I = 15 nA  V_th = -50mV  gain_x = 0.95  tau = 1e3 ms  on = true  k = 0.05 nA/N }");
    let ItemKind::Neuron(n) = items(&a)[0] else {
        panic!()
    };
    let q = |i: usize| match &n.params[i].value.kind {
        ValueKind::Quantity(q) => q.clone(),
        other => panic!("{other:?}"),
    };
    assert_eq!(q(0).unit, "nA");
    assert_eq!(q(0).number.text, "15");
    assert!((q(0).si.value_si - 15e-9).abs() < 1e-20);
    assert_eq!(q(0).si.dim, Dim::CURRENT);
    assert_eq!(q(1).unit, "mV");
    assert!((q(1).si.value_si + 0.05).abs() < 1e-15);
    // The unit of 0.95 is not `tau`: `tau` is the next parameter.
    assert!(matches!(&n.params[2].value.kind, ValueKind::Number(x) if x.value == 0.95));
    assert_eq!(n.params[3].name.name, "tau");
    assert!((q(3).si.value_si - 1.0).abs() < 1e-12);
    assert!(matches!(n.params[4].value.kind, ValueKind::Bool(true)));
    assert_eq!(q(5).si.dim, Dim::CURRENT.div(Dim::FORCE));
}

#[test]
fn tune_and_plasticity() {
    let a = ok("synapse s : spiking { g_max = tune(0.5 uS, 0.1 uS .. 2 uS)  stp = depress(tune(0.95, 0.9 .. 0.99), 1000 ms) }");
    let ItemKind::Synapse(s) = items(&a)[0] else {
        panic!()
    };
    let ValueKind::Tune(t) = &s.params[0].value.kind else {
        panic!()
    };
    assert_eq!(print_value_of(&t.hi), "2 uS");
    let ValueKind::Stp(p) = &s.params[1].value.kind else {
        panic!()
    };
    assert_eq!(p.kind, StpKind::Depress);
    assert!(matches!(p.factor.kind, ValueKind::Tune(_)));
    assert!((p.tau.as_quantity().unwrap().value_si - 1.0).abs() < 1e-12);
}

fn print_value_of(v: &Value) -> String {
    spinal_syntax::print_value(v)
}

#[test]
fn modules_bodies_and_bindings() {
    let src = "body rat { sensor hip : angle; sensor heel[Side] : force; muscle m }\n\
               module hco(drive: current = 15 nA, g: conductance, on: bool = true) {\n\
                 neuron a : base { I = drive }\n}\n\
               instance rg = hco(drive = 10 nA)\n\
               sense hip -> rg.a : window(lo = 10 deg, hi = 40 deg, gain = 10 nA)\n\
               motor rg.a -> m";
    let a = ok(src);
    let k = items(&a);
    let ItemKind::Body(b) = k[0] else { panic!() };
    let m = b.interface.as_ref().unwrap();
    assert_eq!(m.len(), 3);
    assert_eq!(m[1].over.as_ref().unwrap().name, "Side");
    assert_eq!(m[0].kind, BodyMemberKind::Sensor(SensorKind::Angle));
    let ItemKind::Module(md) = k[1] else { panic!() };
    assert_eq!(md.params.len(), 3);
    assert_eq!(md.params[2].ty, ParamType::Bool);
    assert!(md.params[1].default.is_none());
    let ItemKind::Instance(i) = k[2] else {
        panic!()
    };
    assert_eq!(i.module.name, "hco");
    let ItemKind::Sense(s) = k[3] else { panic!() };
    assert_eq!(s.transfer.kind, TransferKind::Window);
    assert_eq!(s.transfer.args.len(), 3);
    let ItemKind::Motor(mb) = k[4] else { panic!() };
    assert!(mb.transfer.is_none());
    // And back.
    let printed = print(&a);
    assert!(
        printed.contains("module hco(drive: current = 15 nA, g: conductance, on: bool = true) {"),
        "{printed}"
    );
}

#[test]
fn keywords_need_a_boundary() {
    // `neuronx` is a name, so this is a connection from `neuronx`.
    let a = ok("neuronx -> b : e");
    assert!(matches!(items(&a)[0], ItemKind::Connection(_)));
}

#[test]
fn syntax_errors_say_what_was_expected() {
    let (code, text) = err("neuron a lif");
    assert_eq!(code, "E0001");
    assert!(
        text.starts_with("t.snn:1:10: error[E0001]: expected "),
        "{text}"
    );
    assert!(text.contains("`:`"), "{text}");
    assert!(text.contains("found `lif`"), "{text}");

    let (code, text) = err("neuron a : lif { I = }");
    assert_eq!(code, "E0001");
    assert!(text.contains("expected a value"), "{text}");

    let (_, text) = err("networkx y");
    assert!(text.contains("t.snn:1:10:"), "{text}");
}

#[test]
fn predictable_mistakes_get_their_own_codes() {
    assert_eq!(err("a => b : e").0, "E0005");
    assert_eq!(err("a --> b : e").0, "E0005");
    assert_eq!(err("a <- b : e").0, "E0005");
    assert_eq!(err("sense x => b : linear(gain = 1 nA/N)").0, "E0005");
    assert_eq!(err("neuron a : lif { I = 3 nX }").0, "E0004");
    assert_eq!(err("module m(d: current = 3) { }").0, "E0003");
    assert_eq!(err("sim { dt = 0.1 }").0, "E0003");
    assert_eq!(
        err("synapse s : spiking { stp = depress(0.9, 100) }").0,
        "E0003"
    );
    assert_eq!(err("module m(d: volts) { }").0, "E0010");
    assert_eq!(err("body b { sensor s : pressure }").0, "E0010");
    assert_eq!(err("a -> b[other(L)] : e").0, "E0012");
    assert_eq!(err("/* open").0, "E0011");
    assert_eq!(err("include \"open").0, "E0011");
    assert_eq!(err("neuron a : lif { I = 1e999 nA }").0, "E0001");
}

#[test]
fn all_errors_are_reported_not_just_the_first() {
    let ds = parse(
        FileId(0),
        "a => b : e\nc --> d : e\nneuron x : lif { I = 1 nQ }",
    )
    .expect_err("bad");
    let codes: Vec<&str> = ds.iter().map(|d| d.code.as_str()).collect();
    assert_eq!(codes, ["E0005", "E0005", "E0004"]);
}

#[test]
fn empty_file_is_an_empty_network() {
    let a = ok("");
    assert!(a.items.is_empty());
    let a = ok("// only a comment\n");
    assert_eq!(a.end_comments, ["// only a comment"]);
    assert_eq!(print(&a), "// only a comment\n");
}

#[test]
fn long_parameter_lists_break_one_per_line() {
    let src = "params p : lif { C = 10 nF  g_leak = 1 uS  E_rest = -60 mV  V_reset = -60 mV  V_th = -50 mV  t_ref = 2 ms  I = 1 nA }";
    let out = print(&ok(src));
    assert!(
        out.starts_with("params p : lif {\n  C = 10 nF\n  g_leak = 1 uS\n"),
        "{out}"
    );
    assert_eq!(print(&ok(&out)), out);
}

/// A bare number followed by a parameter whose name starts with a unit's letters
/// (`0  h_init`, `10  g_leak`) was read as a quantity in that unit.
#[test]
fn a_unit_does_not_run_into_the_next_name() {
    let a = ok("neuron a : lif { m_init = 0  h_init = 1  C = 10 nF }");
    let ItemKind::Neuron(n) = items(&a)[0] else {
        panic!()
    };
    let names: Vec<&str> = n.params.iter().map(|p| p.name.name.as_str()).collect();
    assert_eq!(names, ["m_init", "h_init", "C"]);
    assert!(matches!(&n.params[0].value.kind, ValueKind::Number(x) if x.value == 0.0));
    assert!(matches!(&n.params[1].value.kind, ValueKind::Number(x) if x.value == 1.0));
}
