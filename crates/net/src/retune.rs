//! Writing tuned values back into the source: every `tune(init, lo .. hi)` whose value the
//! tuner changed gets a new `init`, written in the unit the author used, and the file is
//! printed with the canonical printer. Bounds and everything else stay as written.

use crate::check::CheckedNetwork;
use spinal_syntax::ast::{
    Ast, Block, Item, ItemKind, NumberLit, Param, QuantityLit, Value, ValueKind,
};
use spinal_syntax::source::Span;

fn visit_value(v: &mut Value, f: &mut dyn FnMut(&mut Value)) {
    f(v);
    match &mut v.kind {
        ValueKind::Tune(t) => {
            visit_value(&mut t.init, f);
            visit_value(&mut t.lo, f);
            visit_value(&mut t.hi, f);
        }
        ValueKind::Stp(s) => {
            visit_value(&mut s.factor, f);
            visit_value(&mut s.tau, f);
        }
        _ => {}
    }
}

fn visit_params(ps: &mut [Param], f: &mut dyn FnMut(&mut Value)) {
    for p in ps {
        visit_value(&mut p.value, f);
    }
}

fn visit_block(b: &mut Block, f: &mut dyn FnMut(&mut Value)) {
    visit_items(&mut b.items, f);
}

fn visit_items(items: &mut [Item], f: &mut dyn FnMut(&mut Value)) {
    for item in items {
        match &mut item.kind {
            ItemKind::Sim(s) => visit_params(&mut s.settings, f),
            ItemKind::Params(p) => visit_params(&mut p.params, f),
            ItemKind::Synapse(s) => visit_params(&mut s.params, f),
            ItemKind::Module(m) => {
                for p in &mut m.params {
                    if let Some(d) = &mut p.default {
                        visit_value(d, f);
                    }
                }
                visit_block(&mut m.body, f);
            }
            ItemKind::Instance(i) => visit_params(&mut i.args, f),
            ItemKind::Neuron(n) => visit_params(&mut n.params, f),
            ItemKind::Connection(c) => visit_params(&mut c.params, f),
            ItemKind::For(l) => visit_block(&mut l.body, f),
            ItemKind::Sense(s) => visit_params(&mut s.transfer.args, f),
            ItemKind::Motor(m) => {
                if let Some(t) = &mut m.transfer {
                    visit_params(&mut t.args, f);
                }
            }
            ItemKind::Network(_)
            | ItemKind::Body(_)
            | ItemKind::Include(_)
            | ItemKind::Index(_) => {}
        }
    }
}

/// A literal for `si` written like `old` (same unit, or a bare number): 13 significant
/// digits in that unit ([`QuantityLit::from_si`]), so it reads back as
/// [`as_written`]`(si, factor)`.
fn literal_like(old: &Value, si: f64) -> Option<ValueKind> {
    match &old.kind {
        ValueKind::Quantity(q) => {
            let mut lit = QuantityLit::from_si(si, &q.unit).ok()?;
            lit.unit_span = q.unit_span;
            Some(ValueKind::Quantity(lit))
        }
        ValueKind::Number(_) => Some(ValueKind::Number(NumberLit::new(round13(si)))),
        _ => None,
    }
}

fn round13(x: f64) -> f64 {
    format!("{x:.12e}").parse().unwrap_or(x)
}

/// The SI value a file holds after [`retune`] has written `si` into a literal whose unit has
/// `factor` (1 for a bare number) and the file is read again. A search that scores
/// candidates at these values writes a file that reproduces its result exactly: the closed
/// loop is chaotic, and a last-digit difference in one conductance can turn a 30 s walk into
/// a fall.
#[must_use]
pub fn as_written(si: f64, factor: f64) -> f64 {
    // The lowering reads every literal as `canon(number * factor)`.
    crate::lower::canon(round13(si / factor) * factor)
}

/// For each tunable of `checked` (in [`crate::CompiledKernel::tunables`] order), the factor
/// of the unit its initial value is written in, 1 for a bare number: the `factor` of
/// [`as_written`].
///
/// # Errors
/// As [`retune`]: a tunable whose `tune(...)` is not in `asts`, or whose initial value is
/// not a literal.
pub fn written_factors(asts: &[Ast], checked: &CheckedNetwork) -> Result<Vec<f64>, String> {
    let tun = checked.network().tunables();
    let mut factors: Vec<Option<f64>> = vec![None; tun.len()];
    let mut asts = asts.to_vec();
    for ast in &mut asts {
        visit_items(&mut ast.items, &mut |v: &mut Value| {
            let Some(i) = tun.iter().position(|t| t.span == v.span) else {
                return;
            };
            if let ValueKind::Tune(t) = &v.kind {
                factors[i] = match &t.init.kind {
                    ValueKind::Quantity(q) => spinal_syntax::units::parse_unit(&q.unit)
                        .ok()
                        .map(|u| u.factor),
                    ValueKind::Number(_) => Some(1.0),
                    _ => None,
                };
            }
        });
    }
    factors
        .iter()
        .zip(tun)
        .map(|(f, t)| {
            f.ok_or_else(|| format!("the initial value of `{}` is not a literal here", t.path))
        })
        .collect()
}

/// Sets the initial value of every tunable of `checked` to `values` (SI, in
/// [`crate::CompiledKernel::tunables`] order) in the ASTs it was lowered from. Returns how
/// many `tune(...)` were rewritten.
///
/// # Errors
/// When `values` does not fit the tunables (length, bounds), or a tunable's `tune(...)`
/// is not in `asts` (they are not the ASTs the network was lowered from) or its initial
/// value is not a literal (a module parameter; it cannot be rewritten in place).
pub fn retune(asts: &mut [Ast], checked: &CheckedNetwork, values: &[f64]) -> Result<usize, String> {
    crate::compile::with_values(checked.network(), values).map_err(|e| e.to_string())?;
    let tun = checked.network().tunables();
    let wanted: Vec<(Span, f64, &str)> = tun
        .iter()
        .zip(values)
        .map(|(t, v)| (t.span, *v, t.path.as_str()))
        .collect();
    let mut done = vec![false; wanted.len()];
    let mut bad: Option<String> = None;
    for ast in asts.iter_mut() {
        visit_items(&mut ast.items, &mut |v: &mut Value| {
            let Some(i) = wanted.iter().position(|(s, _, _)| *s == v.span) else {
                return;
            };
            if let ValueKind::Tune(t) = &mut v.kind {
                match literal_like(&t.init, wanted[i].1) {
                    Some(k) => {
                        t.init.kind = k;
                        done[i] = true;
                    }
                    None => {
                        bad.get_or_insert_with(|| {
                            format!("the initial value of `{}` is not a literal", wanted[i].2)
                        });
                    }
                }
            }
        });
    }
    if let Some(b) = bad {
        return Err(b);
    }
    if let Some(i) = done.iter().position(|d| !d) {
        return Err(format!(
            "`tune(...)` of `{}` is not in the given files",
            wanted[i].2
        ));
    }
    Ok(done.len())
}

/// [`retune`], then the canonical text of each file (in the order of `asts`).
///
/// # Errors
/// As [`retune`].
pub fn retune_source(
    asts: &[Ast],
    checked: &CheckedNetwork,
    values: &[f64],
) -> Result<Vec<String>, String> {
    let mut asts = asts.to_vec();
    retune(&mut asts, checked, values)?;
    Ok(asts.iter().map(spinal_syntax::print).collect())
}
