//! The canonical text form: one line per entity, in the order of [`Compiled`], values
//! with SI-prefixed units. Deterministic; meant for people and for snapshot tests.

use super::{neuron_unit, show, syn_unit, transfer_unit, CTransfer, Compiled};
use std::collections::BTreeMap;
use std::fmt::Write as _;

fn params(out: &mut String, p: &BTreeMap<String, f64>, unit: impl Fn(&str) -> String) {
    out.push_str(" {");
    for (k, v) in p {
        let _ = write!(out, " {k} = {}", show(*v, &unit(k)));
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
    let mut out = String::new();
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
        params(&mut out, &n.params, neuron_unit);
        out.push('\n');
    }
    for s in &c.synapses {
        let arrow = match s.arrow.as_str() {
            "inhibitory" => "-|",
            "electrical" => "<->",
            _ => "->",
        };
        let _ = write!(
            out,
            "synapse {} {arrow} {} : {} ({})",
            s.pre, s.post, s.ty, s.kind
        );
        params(&mut out, &s.params, syn_unit);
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
