//! Semantic diff of two compiled networks.
//!
//! Neurons are matched by name, bindings by (sensor, neuron) and (muscle, neuron),
//! tunables by path, synapses by identity (pre, post, kind, type). Several synapses with
//! one identity (multi-edges) are paired in canonical order, first with first; the
//! surplus on either side is added or removed. An arrow change is a changed field.

use super::{neuron_unit, show, syn_unit, transfer_unit, CSynapse, CTransfer, Compiled};
use std::collections::BTreeMap;
use std::fmt;

/// One difference.
#[derive(Debug, Clone, PartialEq)]
pub enum Change {
    /// Something exists only in the second network (`what`: `neuron`, `synapse`, ...).
    Added {
        /// Kind of entity.
        what: &'static str,
        /// Its description (name, or `a -| b : inh`).
        name: String,
    },
    /// Something exists only in the first network.
    Removed {
        /// Kind of entity.
        what: &'static str,
        /// Its description.
        name: String,
    },
    /// A numeric value changed.
    Value {
        /// Kind of entity.
        what: &'static str,
        /// Its description.
        name: String,
        /// The parameter.
        param: String,
        /// Old value, SI.
        old: f64,
        /// New value, SI.
        new: f64,
        /// SI unit.
        unit: String,
    },
    /// A non-numeric field changed (model, arrow, transfer function, body).
    Field {
        /// Kind of entity.
        what: &'static str,
        /// Its description.
        name: String,
        /// The field.
        field: String,
        /// Old text.
        old: String,
        /// New text.
        new: String,
    },
}

/// The differences between two networks, in a deterministic order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Diff {
    /// The changes.
    pub changes: Vec<Change>,
}

impl Diff {
    /// Whether the networks mean the same.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.changes.is_empty()
    }
}

impl fmt::Display for Diff {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for c in &self.changes {
            match c {
                Change::Added { what, name } => writeln!(f, "+ {what} {name}")?,
                Change::Removed { what, name } => writeln!(f, "- {what} {name}")?,
                Change::Value {
                    what,
                    name,
                    param,
                    old,
                    new,
                    unit,
                } => {
                    let (mut a, mut b) = (show(*old, unit), show(*new, unit));
                    // Shown with a prefix, both are rounded to 12 digits; a change past
                    // them is written in full, in SI, so the two never read the same.
                    if a == b {
                        (a, b) = (exact(*old, unit), exact(*new, unit));
                    }
                    writeln!(f, "~ {what} {name}: {param} {a} → {b}")?;
                }
                Change::Field {
                    what,
                    name,
                    field,
                    old,
                    new,
                } => {
                    writeln!(f, "~ {what} {name}: {field} {old} → {new}")?;
                }
            }
        }
        Ok(())
    }
}

/// A value as the shortest text that reads back as it, with its SI unit.
fn exact(v: f64, unit: &str) -> String {
    let si = spinal_syntax::units::parse_unit(unit)
        .ok()
        .filter(|u| u.factor == 1.0)
        .map(|u| u.dim.si_symbol());
    match si {
        Some(u) if !u.is_empty() && u != "1" => format!("{v} {u}"),
        _ if unit.is_empty() => format!("{v}"),
        _ => format!("{v} {unit}"),
    }
}

fn params(
    out: &mut Vec<Change>,
    what: &'static str,
    name: &str,
    a: &BTreeMap<String, f64>,
    b: &BTreeMap<String, f64>,
    unit: &dyn Fn(&str) -> String,
) {
    let keys: std::collections::BTreeSet<&String> = a.keys().chain(b.keys()).collect();
    for k in keys {
        match (a.get(k), b.get(k)) {
            (Some(x), Some(y)) if x.to_bits() != y.to_bits() => out.push(Change::Value {
                what,
                name: name.to_string(),
                param: k.clone(),
                old: *x,
                new: *y,
                unit: unit(k),
            }),
            (Some(x), None) => out.push(Change::Field {
                what,
                name: name.to_string(),
                field: k.clone(),
                old: show(*x, &unit(k)),
                new: "(none)".into(),
            }),
            (None, Some(y)) => out.push(Change::Field {
                what,
                name: name.to_string(),
                field: k.clone(),
                old: "(none)".into(),
                new: show(*y, &unit(k)),
            }),
            _ => {}
        }
    }
}

fn transfers(
    out: &mut Vec<Change>,
    what: &'static str,
    name: &str,
    a: Option<&CTransfer>,
    b: Option<&CTransfer>,
) {
    match (a, b) {
        (Some(x), Some(y)) if x.function == y.function => {
            params(out, what, name, &x.params, &y.params, &|k| {
                transfer_unit(x, k)
            });
        }
        (x, y) if x != y => out.push(Change::Field {
            what,
            name: name.to_string(),
            field: "transfer".into(),
            old: x.map_or("(default)".into(), |t| t.function.clone()),
            new: y.map_or("(default)".into(), |t| t.function.clone()),
        }),
        _ => {}
    }
}

fn syn_name(s: &CSynapse) -> String {
    let arrow = match s.arrow.as_str() {
        "inhibitory" => "-|",
        "electrical" => "<->",
        _ => "->",
    };
    format!("{} {arrow} {} : {}", s.pre, s.post, s.ty)
}

/// Synapse identity: (pre, post, kind, type).
type Key<'k> = (&'k str, &'k str, &'k str, &'k str);

fn group(c: &Compiled) -> BTreeMap<Key<'_>, Vec<&CSynapse>> {
    let mut m: BTreeMap<Key<'_>, Vec<&CSynapse>> = BTreeMap::new();
    for s in &c.synapses {
        m.entry((
            s.pre.as_str(),
            s.post.as_str(),
            s.kind.as_str(),
            s.ty.as_str(),
        ))
        .or_default()
        .push(s);
    }
    m
}

/// What changed from `a` to `b`.
#[must_use]
pub fn diff(a: &Compiled, b: &Compiled) -> Diff {
    let mut out = Vec::new();
    for (field, x, y) in [
        ("dt", a.sim.dt, b.sim.dt),
        ("duration", a.sim.duration, b.sim.duration),
    ] {
        if x.to_bits() != y.to_bits() {
            out.push(Change::Value {
                what: "sim",
                name: String::new(),
                param: field.into(),
                old: x,
                new: y,
                unit: "s".into(),
            });
        }
    }
    if a.sim.seed != b.sim.seed {
        out.push(Change::Field {
            what: "sim",
            name: String::new(),
            field: "seed".into(),
            old: a.sim.seed.to_string(),
            new: b.sim.seed.to_string(),
        });
    }
    if a.body != b.body {
        out.push(Change::Field {
            what: "body",
            name: String::new(),
            field: "interface".into(),
            old: a.body.name.clone(),
            new: b.body.name.clone(),
        });
    }
    // Neurons by name.
    let na: BTreeMap<&str, _> = a.neurons.iter().map(|n| (n.name.as_str(), n)).collect();
    let nb: BTreeMap<&str, _> = b.neurons.iter().map(|n| (n.name.as_str(), n)).collect();
    for (name, x) in &na {
        match nb.get(name) {
            None => out.push(Change::Removed {
                what: "neuron",
                name: name.to_string(),
            }),
            Some(y) => {
                if x.model != y.model {
                    out.push(Change::Field {
                        what: "neuron",
                        name: name.to_string(),
                        field: "model".into(),
                        old: x.model.clone(),
                        new: y.model.clone(),
                    });
                }
                params(&mut out, "neuron", name, &x.params, &y.params, &neuron_unit);
            }
        }
    }
    for name in nb.keys().filter(|n| !na.contains_key(*n)) {
        out.push(Change::Added {
            what: "neuron",
            name: name.to_string(),
        });
    }
    // Synapses by identity; multi-edges paired in canonical order.
    let (ga, gb) = (group(a), group(b));
    let keys: std::collections::BTreeSet<&Key<'_>> = ga.keys().chain(gb.keys()).collect();
    let empty = Vec::new();
    for k in keys {
        let xs = ga.get(k).unwrap_or(&empty);
        let ys = gb.get(k).unwrap_or(&empty);
        for i in 0..xs.len().max(ys.len()) {
            match (xs.get(i), ys.get(i)) {
                (Some(x), Some(y)) => {
                    let name = syn_name(x);
                    if x.arrow != y.arrow {
                        out.push(Change::Field {
                            what: "synapse",
                            name: name.clone(),
                            field: "arrow".into(),
                            old: x.arrow.clone(),
                            new: y.arrow.clone(),
                        });
                    }
                    params(&mut out, "synapse", &name, &x.params, &y.params, &syn_unit);
                }
                (Some(x), None) => out.push(Change::Removed {
                    what: "synapse",
                    name: syn_name(x),
                }),
                (None, Some(y)) => out.push(Change::Added {
                    what: "synapse",
                    name: syn_name(y),
                }),
                (None, None) => {}
            }
        }
    }
    // Sensor bindings by (sensor, neuron).
    let sa: BTreeMap<(&str, &str), _> = a
        .sensors
        .iter()
        .map(|s| ((s.sensor.as_str(), s.neuron.as_str()), s))
        .collect();
    let sb: BTreeMap<(&str, &str), _> = b
        .sensors
        .iter()
        .map(|s| ((s.sensor.as_str(), s.neuron.as_str()), s))
        .collect();
    for (k, x) in &sa {
        let name = format!("{} -> {}", k.0, k.1);
        match sb.get(k) {
            None => out.push(Change::Removed {
                what: "sense",
                name,
            }),
            Some(y) => transfers(
                &mut out,
                "sense",
                &name,
                Some(&x.transfer),
                Some(&y.transfer),
            ),
        }
    }
    for k in sb.keys().filter(|k| !sa.contains_key(*k)) {
        out.push(Change::Added {
            what: "sense",
            name: format!("{} -> {}", k.0, k.1),
        });
    }
    let ma: BTreeMap<(&str, &str), _> = a
        .motors
        .iter()
        .map(|m| ((m.muscle.as_str(), m.neuron.as_str()), m))
        .collect();
    let mb: BTreeMap<(&str, &str), _> = b
        .motors
        .iter()
        .map(|m| ((m.muscle.as_str(), m.neuron.as_str()), m))
        .collect();
    for (k, x) in &ma {
        let name = format!("{} -> {}", k.1, k.0);
        match mb.get(k) {
            None => out.push(Change::Removed {
                what: "motor",
                name,
            }),
            Some(y) => transfers(
                &mut out,
                "motor",
                &name,
                x.transfer.as_ref(),
                y.transfer.as_ref(),
            ),
        }
    }
    for k in mb.keys().filter(|k| !ma.contains_key(*k)) {
        out.push(Change::Added {
            what: "motor",
            name: format!("{} -> {}", k.1, k.0),
        });
    }
    let ta: BTreeMap<&str, _> = a.tunables.iter().map(|t| (t.path.as_str(), t)).collect();
    let tb: BTreeMap<&str, _> = b.tunables.iter().map(|t| (t.path.as_str(), t)).collect();
    for (k, x) in &ta {
        match tb.get(k) {
            None => out.push(Change::Removed {
                what: "tune",
                name: k.to_string(),
            }),
            Some(y) => {
                for (p, u, v) in [
                    ("init", x.init, y.init),
                    ("lo", x.lo, y.lo),
                    ("hi", x.hi, y.hi),
                ] {
                    if u.to_bits() != v.to_bits() {
                        out.push(Change::Value {
                            what: "tune",
                            name: k.to_string(),
                            param: p.into(),
                            old: u,
                            new: v,
                            unit: x.unit.clone(),
                        });
                    }
                }
            }
        }
    }
    for k in tb.keys().filter(|k| !ta.contains_key(*k)) {
        out.push(Change::Added {
            what: "tune",
            name: k.to_string(),
        });
    }
    Diff { changes: out }
}
