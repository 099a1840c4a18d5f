//! Body bindings (E0401–E0404, W0008).
//!
//! **What it checks.** E0401: `sense` names a sensor the body does not have. E0402:
//! `motor` names a muscle the body does not have. E0403: a muscle that no motoneuron
//! drives, in a network that drives muscles at all (a network with no `motor` binding is
//! a standalone circuit for `spinal sim` and drives none). E0404: a muscle driven by two
//! motoneurons or more. W0008: a sensor of a declared body interface that nothing reads.
//! E0102: an interface sensor named `time`, the clock every body has.
//!
//! **Why it matters.** The body reads exactly one activation per muscle: an undriven
//! muscle is limp (the leg folds), and two drivers of one muscle is ambiguous. An unknown
//! name is a typo that would otherwise silently disconnect a reflex.
//!
//! **Example.**
//! ```text
//! sense heel_contakt[L] -> heel_sn[L] : linear(gain = 0.05 nA/N)
//! motor mn_a -> hip_flexor[L]
//! motor mn_b -> hip_flexor[L]
//! ```
//!
//! **Instead.** `heel_contact[L]`, one motoneuron per muscle, and a motoneuron for every
//! muscle of the body.

use super::Emitter;
use crate::biped;
use crate::graph::{Body, Network};
use crate::lower::suggest;
use spinal_syntax::diag::{Code, Diagnostic};
use std::collections::{BTreeMap, BTreeSet};

pub(super) fn check(net: &Network, e: &mut Emitter<'_>) {
    let (sensors, muscles): (
        Vec<String>,
        Vec<(String, Option<spinal_syntax::source::Span>)>,
    ) = match net.body() {
        Body::Biped => (
            biped::sensors().into_iter().map(|(n, _)| n).collect(),
            biped::muscles().into_iter().map(|m| (m, None)).collect(),
        ),
        Body::Interface {
            sensors, muscles, ..
        } => (
            sensors.iter().map(|(n, _, _)| n.clone()).collect(),
            muscles.iter().map(|(n, s)| (n.clone(), Some(*s))).collect(),
        ),
    };
    let body_name = match net.body() {
        Body::Biped => "biped".to_string(),
        Body::Interface { name, .. } => name.clone(),
    };
    let sensor_set: BTreeSet<&str> = sensors.iter().map(String::as_str).collect();
    let mut read: BTreeSet<&str> = BTreeSet::new();
    for s in net.sensors() {
        if s.sensor == crate::CLOCK_SENSOR {
            continue;
        }
        if sensor_set.contains(s.sensor.as_str()) {
            read.insert(s.sensor.as_str());
            continue;
        }
        let mut d = Diagnostic::new(
            Code::UNKNOWN_SENSOR,
            s.sensor_span,
            format!("the {body_name} body has no sensor `{}`", s.sensor),
        )
        .with_label("unknown sensor");
        d = match suggest(&s.sensor, sensors.iter().map(String::as_str)) {
            Some(c) => d.with_help(format!("did you mean `{c}`?")),
            None => d.with_help(match net.body() {
                Body::Biped => "the biped's sensors are heel_contact, toe_contact, {hip,knee,ankle}_angle, {hip,knee,ankle}_velocity and MUSCLE_length/MUSCLE_tension, each [L] or [R], and `time`, the clock".to_string(),
                Body::Interface { .. } => "declare it in the body interface: `sensor NAME : KIND`".to_string(),
            }),
        };
        e.entity(d, &s.sensor, &s.sensor, s.ctx);
    }
    let muscle_set: BTreeSet<&str> = muscles.iter().map(|(m, _)| m.as_str()).collect();
    let mut drivers: BTreeMap<&str, Vec<usize>> = BTreeMap::new();
    for (i, m) in net.motors().iter().enumerate() {
        if muscle_set.contains(m.muscle.as_str()) {
            drivers.entry(m.muscle.as_str()).or_default().push(i);
            continue;
        }
        let mut d = Diagnostic::new(
            Code::UNKNOWN_MUSCLE,
            m.muscle_span,
            format!("the {body_name} body has no muscle `{}`", m.muscle),
        )
        .with_label("unknown muscle");
        d = match suggest(&m.muscle, muscles.iter().map(|(n, _)| n.as_str())) {
            Some(c) => d.with_help(format!("did you mean `{c}`?")),
            None => d.with_help(format!(
                "its muscles are {}",
                muscles
                    .iter()
                    .map(|(n, _)| n.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
        };
        e.entity(d, &m.muscle, &m.muscle, m.ctx);
    }
    for (muscle, idx) in &drivers {
        if idx.len() < 2 {
            continue;
        }
        let first = &net.motors()[idx[0]];
        for &i in &idx[1..] {
            let m = &net.motors()[i];
            let d = Diagnostic::new(
                Code::MUSCLE_DRIVEN_TWICE,
                m.span,
                format!("muscle `{muscle}` is driven by more than one motoneuron"),
            )
            .with_label(format!("`{}` drives it here", net.neuron(m.neuron).name))
            .with_secondary(
                first.span,
                format!("`{}` drives it already", net.neuron(first.neuron).name),
            )
            .with_help(
                "give each muscle one motoneuron; combine inputs at that motoneuron instead",
            );
            e.entity(d, muscle, muscle, m.ctx);
        }
    }
    if !net.motors().is_empty() {
        let undriven: Vec<&(String, Option<spinal_syntax::source::Span>)> = muscles
            .iter()
            .filter(|(m, _)| !drivers.contains_key(m.as_str()))
            .collect();
        // A muscle declared in an interface is named where it was declared; the biped's
        // own muscles have no declaration, so those undriven are one diagnostic, not one
        // each (a network that binds two muscles would otherwise get ten errors).
        let (declared, builtin): (Vec<_>, Vec<_>) =
            undriven.into_iter().partition(|(_, span)| span.is_some());
        for (m, span) in declared {
            let Some(anchor) = *span else { continue };
            e.plain(
                Diagnostic::new(
                    Code::MUSCLE_UNDRIVEN,
                    anchor,
                    format!("no motoneuron drives muscle `{m}`"),
                )
                .with_label("declared here")
                .with_help(format!("add `motor NEURON -> {m}`")),
            );
        }
        let anchor = net
            .body_span
            .or_else(|| net.motors().first().map(|b| b.span));
        if let (Some(anchor), false) = (anchor, builtin.is_empty()) {
            let names: Vec<&str> = builtin.iter().map(|(m, _)| m.as_str()).collect();
            let (message, help) = match names.as_slice() {
                [one] => (
                    format!("no motoneuron drives muscle `{one}`"),
                    format!("add `motor NEURON -> {one}`"),
                ),
                many => (
                    format!(
                        "no motoneuron drives {} of the biped's {} muscles: {}",
                        many.len(),
                        muscles.len(),
                        many.join(", ")
                    ),
                    "add a `motor NEURON -> MUSCLE` line for each".to_string(),
                ),
            };
            let d = Diagnostic::new(Code::MUSCLE_UNDRIVEN, anchor, message).with_help(help);
            e.plain(if net.body_span.is_some() {
                d.with_label("the biped has these muscles")
            } else {
                d.with_label("the network drives the biped's muscles here")
                    .with_note("the biped body is the default")
            });
        }
    }
    if let Body::Interface { sensors, .. } = net.body() {
        for (name, _, span) in sensors {
            if name == crate::CLOCK_SENSOR {
                e.plain(
                    Diagnostic::new(
                        Code::DUPLICATE_NAME,
                        *span,
                        format!("every body has a sensor `{name}` already: the clock"),
                    )
                    .with_label("declared again here")
                    .with_help("give this sensor another name"),
                );
                continue;
            }
            if !read.contains(name.as_str()) {
                e.plain(
                    Diagnostic::new(
                        Code::UNUSED_SENSOR,
                        *span,
                        format!("sensor `{name}` is declared but nothing reads it"),
                    )
                    .with_help(format!(
                        "bind it with `sense {name} -> NEURON : linear(gain = ...)`, or remove it"
                    )),
                );
            }
        }
    }
}
