//! Short-term plasticity forms: `depress` and `facilitate` multiply the relative
//! transmission per spike, `facilitate_add` adds `factor − 1` (AnimatLab's rule); each
//! reaches the kernel's class with its mode.

mod common;

use spinal_kernel::StpMode;
use std::path::Path;

fn program(types: &str) -> String {
    format!(
        "network stp
body none {{}}
sim {{ dt = 0.1 ms  duration = 1 s }}
params cell : lif {{ C = 10 nF  g_leak = 1 uS  E_rest = -60 mV  V_th = -50 mV  I = 12 nA }}
{types}
neuron a : cell
neuron b : cell
neuron c : cell
a -> b : fac
b -> c : dep
c -> a : plain
"
    )
}

const TYPES: &str = "synapse fac : spiking { E_syn = 0 mV  g_max = 1 nS  tau = 5 ms  stp = facilitate_add(1.5, 100 ms) }
synapse dep : spiking { E_syn = 0 mV  g_max = 1 nS  tau = 5 ms  stp = depress(0.9, 1 s) }
synapse plain : spiking { E_syn = 0 mV  g_max = 1 nS  tau = 5 ms }";

#[test]
fn facilitate_add_compiles_to_the_additive_mode() {
    let out = common::run_text(Path::new("stp.snn"), program(TYPES));
    let checked = out
        .checked
        .as_ref()
        .unwrap_or_else(|| panic!("{}", out.rendered()));
    let spec = spinal_net::compile(checked).spec;
    let mut modes: Vec<(f64, StpMode)> = spec
        .classes
        .iter()
        .filter_map(|c| c.stp.map(|s| (s.factor, s.mode)))
        .collect();
    modes.sort_by(|x, y| x.0.total_cmp(&y.0));
    assert_eq!(
        modes,
        vec![(0.9, StpMode::Multiplicative), (1.5, StpMode::Additive)]
    );
    // The compiled form names the mode only where it is additive.
    let text = spinal_net::Compiled::new(checked).to_text();
    assert_eq!(text.matches("stp_additive = 1").count(), 1, "{text}");
    assert!(!text.contains("stp_additive = 0"), "{text}");
}

#[test]
fn a_multiplicative_rule_replaces_an_inherited_additive_one() {
    let types = format!("{TYPES}\nsynapse fac2 : fac {{ stp = facilitate(1.5, 100 ms) }}\n");
    let text = program(&types).replace("a -> b : fac", "a -> b : fac2");
    let out = common::run_text(Path::new("stp.snn"), text);
    let checked = out
        .checked
        .as_ref()
        .unwrap_or_else(|| panic!("{}", out.rendered()));
    let text = spinal_net::Compiled::new(checked).to_text();
    assert!(!text.contains("stp_additive"), "{text}");
    // And per synapse: an override back to additive splits the class.
    let text = program(TYPES).replace(
        "b -> c : dep",
        "b -> c : dep { stp = facilitate_add(1.5, 100 ms) }",
    );
    let out = common::run_text(Path::new("stp.snn"), text);
    let checked = out
        .checked
        .as_ref()
        .unwrap_or_else(|| panic!("{}", out.rendered()));
    let spec = spinal_net::compile(checked).spec;
    let additive = spec
        .classes
        .iter()
        .filter_map(|c| c.stp)
        .filter(|s| s.mode == StpMode::Additive)
        .count();
    assert_eq!(additive, 1, "both additive synapses share one class");
}

#[test]
fn facilitate_add_below_one_and_the_internal_flag_are_refused() {
    let text = program(&TYPES.replace("facilitate_add(1.5", "facilitate_add(0.5"));
    let out = common::run_text(Path::new("stp.snn"), text);
    assert!(out.checked.is_none());
    let r = out.rendered();
    assert!(
        r.contains("error[E0309]: facilitation factor 0.5 is below 1"),
        "{r}"
    );
    let text = program(&TYPES.replace("tau = 5 ms }", "tau = 5 ms  stp_additive = true }"));
    let out = common::run_text(Path::new("stp.snn"), text);
    assert!(out.checked.is_none());
    let r = out.rendered();
    assert!(r.contains("has no parameter `stp_additive`"), "{r}");
}

#[test]
fn facilitate_add_prints_as_written() {
    let src = program(TYPES);
    let ast = spinal_syntax::parse(spinal_syntax::source::FileId(0), &src).expect("parses");
    let printed = spinal_syntax::print(&ast);
    assert!(
        printed.contains("stp = facilitate_add(1.5, 100 ms)"),
        "{printed}"
    );
    // `facilitate_addx` is not the keyword followed by junk: it is no plasticity rule.
    let bad = src.replace("facilitate_add(", "facilitate_addx(");
    assert!(spinal_syntax::parse(spinal_syntax::source::FileId(0), &bad).is_err());
}
