//! The network as a Graphviz graph: one cluster per module instance (nested as the
//! instances are), inhibitory synapses with tee arrowheads, excitatory ones with normal
//! arrowheads, electrical ones dashed and undirected, sensors and muscles as boxes.
//! Deterministic: clusters, nodes and edges are written in name order.

use crate::check::CheckedNetwork;
use crate::graph::{Arrow, CtxKind, Network, NeuronId};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// A DOT string, quoted and escaped.
fn q(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for ch in s.chars() {
        match ch {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A cluster tree: instance name → (module, neurons directly inside, sub-instances).
#[derive(Default)]
struct Cluster {
    module: String,
    neurons: Vec<String>,
    children: BTreeMap<String, Cluster>,
}

fn write_cluster(out: &mut String, name: &str, c: &Cluster, depth: usize, next: &mut usize) {
    let pad = "  ".repeat(depth);
    let _ = writeln!(out, "{pad}subgraph {} {{", q(&format!("cluster_{next}")));
    *next += 1;
    let _ = writeln!(
        out,
        "{pad}  label={};",
        q(&format!("{name} : {}", c.module))
    );
    let _ = writeln!(out, "{pad}  style=rounded; color=gray50;");
    for n in &c.neurons {
        let _ = writeln!(out, "{pad}  {};", q(n));
    }
    for (child, cc) in &c.children {
        write_cluster(out, child, cc, depth + 1, next);
    }
    let _ = writeln!(out, "{pad}}}");
}

pub(crate) fn render(net: &Network) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "digraph {} {{", q(net.name()));
    out.push_str("  rankdir=LR;\n  node [shape=ellipse, fontname=\"Helvetica\"];\n  edge [fontname=\"Helvetica\"];\n");
    // Place neurons in their instance clusters.
    let mut root = Cluster::default();
    let mut names: Vec<(&str, NeuronId)> =
        net.neurons().map(|(id, n)| (n.name.as_str(), id)).collect();
    names.sort_unstable();
    for (name, id) in &names {
        let n = net.neuron(*id);
        let chain: Vec<(String, String)> = net
            .context_chain(n.ctx)
            .into_iter()
            .filter_map(|c| match &c.kind {
                CtxKind::Instance { name, module } => Some((name.clone(), module.clone())),
                _ => None,
            })
            .collect();
        let mut at = &mut root;
        for (inst, module) in chain.iter().rev() {
            at = at.children.entry(inst.clone()).or_default();
            at.module.clone_from(module);
        }
        at.neurons.push((*name).to_string());
    }
    for n in &root.neurons {
        let _ = writeln!(out, "  {};", q(n));
    }
    let mut next = 0;
    for (name, c) in &root.children {
        write_cluster(&mut out, name, c, 1, &mut next);
    }
    // Synapses, sorted by (pre, post, type, arrow).
    let mut edges: Vec<(&str, &str, &str, Arrow)> = net
        .synapses()
        .map(|s| {
            (
                net.neuron(s.pre()).name.as_str(),
                net.neuron(s.post()).name.as_str(),
                s.ty().name.as_str(),
                s.arrow(),
            )
        })
        .collect();
    edges.sort_unstable();
    for (a, b, ty, arrow) in edges {
        let attrs = match arrow {
            Arrow::Excitatory => format!("arrowhead=normal, color=\"#1f6f2f\", tooltip={}", q(ty)),
            Arrow::Inhibitory => format!("arrowhead=tee, color=\"#a02020\", tooltip={}", q(ty)),
            Arrow::Electrical => format!(
                "dir=none, style=dashed, color=\"#2040a0\", tooltip={}",
                q(ty)
            ),
        };
        let _ = writeln!(out, "  {} -> {} [{attrs}];", q(a), q(b));
    }
    // Bindings: sensors on the left, muscles on the right.
    let mut sensors: Vec<(&str, &str, &str)> = net
        .sensors()
        .iter()
        .map(|s| {
            (
                s.sensor.as_str(),
                net.neuron(s.neuron).name.as_str(),
                s.transfer.name(),
            )
        })
        .collect();
    sensors.sort_unstable();
    let mut seen = std::collections::BTreeSet::new();
    for (s, n, f) in &sensors {
        let id = format!("sensor:{s}");
        if seen.insert(id.clone()) {
            let _ = writeln!(
                out,
                "  {} [shape=box, style=filled, fillcolor=\"#fff3c0\", label={}];",
                q(&id),
                q(s)
            );
        }
        let _ = writeln!(
            out,
            "  {} -> {} [style=dotted, label={}];",
            q(&id),
            q(n),
            q(f)
        );
    }
    let mut motors: Vec<(&str, &str)> = net
        .motors()
        .iter()
        .map(|m| (net.neuron(m.neuron).name.as_str(), m.muscle.as_str()))
        .collect();
    motors.sort_unstable();
    for (n, m) in &motors {
        let id = format!("muscle:{m}");
        if seen.insert(id.clone()) {
            let _ = writeln!(
                out,
                "  {} [shape=box, style=filled, fillcolor=\"#e0e8ff\", label={}];",
                q(&id),
                q(m)
            );
        }
        let _ = writeln!(out, "  {} -> {} [style=bold];", q(n), q(&id));
    }
    out.push_str("}\n");
    out
}

/// The checked network as a DOT graph.
#[must_use]
pub fn to_dot(checked: &CheckedNetwork) -> String {
    render(checked.network())
}

/// How [`dot_to_svg`] laid the graph out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// Graphviz's `dot` program.
    Graphviz,
    /// The built-in layered layout (the `layout-rs` crate), when Graphviz is not installed:
    /// the same nodes and edges, without the module boxes.
    Builtin,
}

/// Renders DOT text to SVG with Graphviz's `dot` program when it is installed, else with
/// the built-in layout, so that `--format svg` works on a machine without Graphviz.
///
/// # Errors
/// When `dot` is installed but fails, or the built-in layout cannot read the text.
pub fn dot_to_svg(dot: &str) -> Result<(String, Layout), String> {
    match graphviz_svg(dot) {
        Err(Missing::NotInstalled) => builtin_svg(dot).map(|s| (s, Layout::Builtin)),
        Err(Missing::Failed(e)) => Err(e),
        Ok(s) => Ok((s, Layout::Graphviz)),
    }
}

/// The built-in layout of DOT text as SVG (deterministic: the same text gives the same
/// bytes on every machine).
///
/// # Errors
/// When the text is not DOT that the layout reads.
pub fn builtin_svg(dot: &str) -> Result<String, String> {
    use layout::backends::svg::SVGWriter;
    use layout::gv::{DotParser, GraphBuilder};
    let graph = DotParser::new(dot)
        .process()
        .map_err(|e| format!("the built-in layout cannot read the graph: {e}"))?;
    let mut builder = GraphBuilder::new();
    builder.visit_graph(&graph);
    let mut visual = builder.get();
    let mut svg = SVGWriter::new();
    visual.do_it(false, false, false, &mut svg);
    Ok(svg.finalize())
}

enum Missing {
    NotInstalled,
    Failed(String),
}

/// Renders DOT text to SVG with Graphviz's `dot` program.
fn graphviz_svg(dot: &str) -> Result<String, Missing> {
    use std::io::Write as _;
    use std::process::{Command, Stdio};
    let mut child = Command::new("dot")
        .arg("-Tsvg")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| match e.kind() {
            std::io::ErrorKind::NotFound => Missing::NotInstalled,
            _ => Missing::Failed(format!("cannot run Graphviz `dot`: {e}")),
        })?;
    let failed = |m: String| Missing::Failed(m);
    if let Some(mut stdin) = child.stdin.take() {
        stdin
            .write_all(dot.as_bytes())
            .map_err(|e| failed(format!("writing to `dot`: {e}")))?;
    }
    let out = child
        .wait_with_output()
        .map_err(|e| failed(format!("waiting for `dot`: {e}")))?;
    if !out.status.success() {
        return Err(failed(format!(
            "`dot` failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        )));
    }
    String::from_utf8(out.stdout).map_err(|_| failed("`dot` wrote invalid UTF-8".to_string()))
}
