//! Lowering repeats a module's plain connections from the first instance's resolution
//! (a template) in every later instance. These tests compare networks whose instances
//! share one module with the same networks written with one copy of the module per
//! instance, where nothing is shared: the compiled forms must be the same.

mod common;

use std::fmt::Write as _;
use std::path::Path;

const HEADER: &str = "network templates
body none {}
sim { dt = 0.1 ms  duration = 1 s  seed = 2 }
index Side = { L, R }
params cell : lif { C = 10 nF  g_leak = 1 uS  E_rest = -60 mV  V_th = -50 mV  t_ref = 2 ms  I = 12 nA }
synapse inh : spiking { E_syn = -80 mV  g_max = 1 uS  tau = 10 ms  stp = depress(0.95, 1000 ms) }
synapse exc : spiking { E_syn = 0 mV  g_max = 0.5 uS  tau = 5 ms  delay = 1 ms }
";

/// A module `pair{tag}` and a module `quad{tag}` that nests it, directly, at a literal
/// index and in a loop, with plain connections between runs and an override.
fn modules(tag: &str) -> String {
    format!(
        "module pair{tag}(g: conductance = 1 uS) {{
  neuron a : cell
  neuron b : cell
  b -> a : exc
  a -> b : exc
  a -| b : inh {{ g_max = g }}
  b -| a : inh
}}
module quad{tag}() {{
  neuron x[L] : cell
  neuron x[R] : cell
  x[L] -> x[R] : exc
  instance p = pair{tag}()
  x[R] -> p.a : exc
  p.b -| x[L] : inh
  for s in Side {{
    instance q[s] = pair{tag}(g = 2 uS)
    q[s].a -> x[s] : exc
    x[other(s)] -> q[s].b : exc
  }}
  p.a -> q[L].b : exc
  p.b -> p.a : inh
}}
module top{tag}() {{
  instance u = quad{tag}()
  neuron hub : cell
  hub -> u.x[L] : exc
  u.p.a -> hub : exc
}}
"
    )
}

/// Instances of the modules at depths 1 to 3; `shared`: all of one module set, else one
/// module set per top-level instance.
fn program(shared: bool) -> String {
    let mut s = String::from(HEADER);
    let tags: Vec<String> = (0..5)
        .map(|i| {
            if shared {
                String::new()
            } else {
                format!("_{i}")
            }
        })
        .collect();
    let mut done = Vec::new();
    for t in &tags {
        if !done.contains(t) {
            s.push_str(&modules(t));
            done.push(t.clone());
        }
    }
    let _ = writeln!(s, "instance t1 = top{}()", tags[0]);
    let _ = writeln!(s, "instance t2 = top{}()", tags[1]);
    let _ = writeln!(s, "instance solo = quad{}()", tags[2]);
    let _ = writeln!(s, "instance pp = pair{}()", tags[3]);
    let _ = writeln!(s, "instance deep = top{}()", tags[4]);
    s.push_str(
        "t1.hub -> t2.hub : exc
t2.hub -> pp.a : exc
deep.u.p.b -> solo.x[R] : exc
",
    );
    s
}

#[test]
fn shared_modules_compile_as_separate_copies_do() {
    let path = Path::new("templates.snn");
    let shared = common::run_text(path, program(true));
    let copies = common::run_text(path, program(false));
    assert!(shared.checked.is_some(), "{}", shared.rendered());
    assert!(copies.checked.is_some(), "{}", copies.rendered());
    let (a, b) = (shared.compiled(), copies.compiled());
    assert_eq!(a.to_text(), b.to_text());
    let ka = spinal_net::compile(shared.checked.as_ref().expect("checks"));
    let kb = spinal_net::compile(copies.checked.as_ref().expect("checks"));
    assert_eq!(ka, kb);
    // Four synapses per pair (3 pairs per quad), 9 of its own per quad, 2 per top.
    let quad = 3 * 4 + 9;
    assert_eq!(ka.spec.spiking.len(), 3 * (quad + 2) + quad + 4 + 3);
}

#[test]
fn an_error_in_one_module_is_reported_for_every_instance_form_alike() {
    let body =
        "neuron a : cell\n  neuron b : cell\n  a -> b : exc\n  b -> c : exc\n  b -> a : exc\n";
    let shared = format!(
        "{HEADER}module m() {{\n  {body}}}\ninstance i1 = m()\ninstance i2 = m()\ninstance i3 = m()\n"
    );
    let out = common::run_text(Path::new("errors.snn"), shared);
    assert!(out.checked.is_none());
    let text = out.rendered();
    // Reported once, at the declaration (deduplicated across instances).
    assert_eq!(text.matches("unknown neuron `i1.c`").count(), 1, "{text}");
}
