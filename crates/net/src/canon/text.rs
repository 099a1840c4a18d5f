//! The canonical text form: one line per entity, in the order of [`Compiled`], values
//! with SI-prefixed units. Deterministic; meant for people and for snapshot tests.

use super::{neuron_unit, show, syn_unit, transfer_unit, CTransfer, Compiled};
use crate::fx::FxHashMap;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Values as shown, by parameter name and value bits: a network of millions of synapses
/// has a handful of distinct values, each formatted once.
type Shown = FxHashMap<String, FxHashMap<u64, String>>;

fn params(
    out: &mut String,
    p: &BTreeMap<String, f64>,
    unit: impl Fn(&str) -> String,
    memo: &mut Shown,
) {
    out.push_str(" {");
    for (k, v) in p {
        if !memo.contains_key(k.as_str()) {
            memo.insert(k.clone(), FxHashMap::default());
        }
        let by_value = memo.get_mut(k.as_str()).expect("inserted above");
        let shown = by_value
            .entry(v.to_bits())
            .or_insert_with(|| show(*v, &unit(k)));
        out.push(' ');
        out.push_str(k);
        out.push_str(" = ");
        out.push_str(shown);
    }
    out.push_str(" }");
}

fn transfer(out: &mut String, t: &CTransfer) {
    let _ = write!(out, " : {}(", t.function);
    let mut first = true;
    for (k, v) in &t.params {
        if !first {
            out.push_str(", ");
        }
        first = false;
        let _ = write!(out, "{k} = {}", show(*v, &transfer_unit(t, k)));
    }
    out.push(')');
}

pub(super) fn render(c: &Compiled) -> String {
    // About 150 bytes a synapse line, 600 a neuron line.
    let mut out = String::with_capacity(c.synapses.len() * 150 + c.neurons.len() * 600 + 4096);
    let (mut neuron_memo, mut syn_memo) = (Shown::default(), Shown::default());
    let _ = writeln!(out, "# {}", c.format);
    let _ = writeln!(out, "network {}", c.network);
    let _ = writeln!(out, "hash {}", c.hash);
    let _ = writeln!(
        out,
        "sim {{ dt = {}  duration = {}  seed = {} }}",
        show(c.sim.dt, "s"),
        show(c.sim.duration, "s"),
        c.sim.seed
    );
    if c.body.sensors.is_empty() && c.body.muscles.is_empty() {
        let _ = writeln!(out, "body {}", c.body.name);
    } else {
        let _ = writeln!(out, "body {} {{", c.body.name);
        for (s, k) in &c.body.sensors {
            let _ = writeln!(out, "  sensor {s} : {k}");
        }
        for m in &c.body.muscles {
            let _ = writeln!(out, "  muscle {m}");
        }
        out.push_str("}\n");
    }
    let _ = writeln!(
        out,
        "# {} neurons, {} synapses, {} sensors, {} motors, {} tunables",
        c.neurons.len(),
        c.synapses.len(),
        c.sensors.len(),
        c.motors.len(),
        c.tunables.len()
    );
    for n in &c.neurons {
        let _ = write!(out, "neuron {} : {}", n.name, n.model);
        params(&mut out, &n.params, neuron_unit, &mut neuron_memo);
        out.push('\n');
    }
    for s in &c.synapses {
        let arrow = match s.arrow.as_str() {
            "inhibitory" => "-|",
            "electrical" => "<->",
            _ => "->",
        };
        for part in [
            "synapse ",
            s.pre.as_str(),
            " ",
            arrow,
            " ",
            s.post.as_str(),
            " : ",
            s.ty.as_str(),
            " (",
            s.kind.as_str(),
            ")",
        ] {
            out.push_str(part);
        }
        params(&mut out, &s.params, syn_unit, &mut syn_memo);
        out.push('\n');
    }
    for s in &c.sensors {
        let _ = write!(out, "sense {} -> {}", s.sensor, s.neuron);
        transfer(&mut out, &s.transfer);
        out.push('\n');
    }
    for m in &c.motors {
        let _ = write!(out, "motor {} -> {}", m.neuron, m.muscle);
        if let Some(t) = &m.transfer {
            transfer(&mut out, t);
        }
        out.push('\n');
    }
    for t in &c.tunables {
        let _ = writeln!(
            out,
            "tune {} = {} in {} .. {}",
            t.path,
            show(t.init, &t.unit),
            show(t.lo, &t.unit),
            show(t.hi, &t.unit)
        );
    }
    out
}
