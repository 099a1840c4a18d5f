//! The network graph: neurons are nodes, synapses are edges of a petgraph graph that no
//! other module sees.
//!
//! Invariants:
//! - names are flattened and unique (`hip[L].ext`, `rg.a`, `heel_sn[R]`);
//! - every parameter is explicit and in SI base units, after inheritance from params sets,
//!   module arguments and per-neuron or per-synapse overrides;
//! - a synapse stores its type by reference plus a (usually empty) run of overrides, so a
//!   network of ten million synapses stays small; [`Network::synapse_param`] gives the
//!   effective value;
//! - every entity keeps the span of its declaration and its expansion context, from which
//!   its [`Origin`] is made on demand.

pub(crate) mod params;

pub(crate) use params::{Model, NeuronParam, SynKind, SynParam, Ty, N_NEURON_PARAMS, N_SYN_PARAMS};

use petgraph::graph::{DiGraph, EdgeIndex, NodeIndex};
use petgraph::visit::EdgeRef;
use spinal_syntax::source::Span;

/// A neuron of a [`Network`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) struct NeuronId(pub u32);

/// A synapse of a [`Network`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) struct SynapseId(pub u32);

/// A synapse type (`synapse inh : spiking { ... }`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) struct SynTypeId(pub u32);

/// A tunable value (one `tune(...)` in the source, shared by every expansion of it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) struct TuneId(pub u32);

/// An expansion context: a module instance or one iteration of a `for` loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) struct CtxId(pub(crate) u32);

impl CtxId {
    /// The top level of the program: entities made there are plain `Origin::Source`.
    pub(crate) const ROOT: CtxId = CtxId(0);
}

/// Why an expansion context exists.
#[derive(Debug, Clone)]
pub(crate) enum CtxKind {
    /// The top level.
    Root,
    /// A module instance; `name` is its flattened name (`hip[L]`).
    Instance { name: String, module: String },
    /// One iteration of `for var in Set`.
    Loop { var: String, value: String },
}

/// One expansion context.
#[derive(Debug, Clone)]
pub(crate) struct Context {
    pub(crate) kind: CtxKind,
    /// The instantiation or the loop header.
    pub(crate) at: Span,
    pub(crate) parent: CtxId,
}

/// Where a value came from: the expression that set it, if the source set it.
pub(crate) type ValueSpan = Option<Span>;

/// A neuron with every parameter explicit.
#[derive(Debug, Clone)]
pub(crate) struct Neuron {
    /// Flattened unique name.
    pub(crate) name: String,
    /// The model.
    pub(crate) model: Model,
    /// Every parameter in SI, indexed by `NeuronParam as usize`.
    pub(crate) params: [f64; N_NEURON_PARAMS],
    /// Spans of the values the source gave (not defaults), for diagnostics.
    pub(crate) set_spans: Vec<(NeuronParam, Span)>,
    /// Parameters bound to a tunable.
    pub(crate) tuned: Vec<(NeuronParam, TuneId)>,
    pub(crate) decl: Span,
    pub(crate) ctx: CtxId,
}

impl Neuron {
    /// The value of one parameter (SI).
    #[must_use]
    pub(crate) fn param(&self, p: NeuronParam) -> f64 {
        self.params[p as usize]
    }

    /// The span of the expression that set `p`, if the source set it.
    pub(crate) fn value_span(&self, p: NeuronParam) -> ValueSpan {
        self.set_spans
            .iter()
            .find(|(q, _)| *q == p)
            .map(|(_, s)| *s)
    }
}

/// A synapse type with every parameter explicit.
#[derive(Debug, Clone)]
pub(crate) struct SynType {
    /// The type's name.
    pub(crate) name: String,
    /// Its kind.
    pub(crate) kind: SynKind,
    /// Parameters in SI, indexed by `SynParam as usize` (only those of `kind` matter).
    pub(crate) params: [f64; N_SYN_PARAMS],
    pub(crate) set_spans: Vec<(SynParam, Span)>,
    pub(crate) tuned: Vec<(SynParam, TuneId)>,
    pub(crate) decl: Span,
}

/// The arrow a synapse was written with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum Arrow {
    /// `->`
    Excitatory,
    /// `-|`
    Inhibitory,
    /// `<->`
    Electrical,
}

impl Arrow {
    /// The arrow as written.
    #[must_use]
    pub(crate) fn symbol(self) -> &'static str {
        match self {
            Arrow::Excitatory => "->",
            Arrow::Inhibitory => "-|",
            Arrow::Electrical => "<->",
        }
    }

    /// The word used in the compiled form.
    #[must_use]
    pub(crate) fn word(self) -> &'static str {
        match self {
            Arrow::Excitatory => "excitatory",
            Arrow::Inhibitory => "inhibitory",
            Arrow::Electrical => "electrical",
        }
    }
}

/// One per-synapse override of a type parameter.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Override {
    pub(crate) param: SynParam,
    pub(crate) value: f64,
    pub(crate) span: Span,
    pub(crate) tune: Option<TuneId>,
}

/// The edge weight: kept small, since a network may have ten million of them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SynapseData {
    pub(crate) ty: SynTypeId,
    /// First override in [`Network::overrides`].
    pub(crate) ovr_start: u32,
    pub(crate) ovr_len: u16,
    pub(crate) arrow: Arrow,
    pub(crate) decl: Span,
    pub(crate) ctx: CtxId,
}

/// The kind of a body sensor, which fixes its unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum SensorKind {
    /// N
    Force,
    /// rad
    Angle,
    /// rad/s
    Velocity,
    /// m
    Length,
    /// N
    Tension,
    /// s: the clock every body has ([`crate::CLOCK_SENSOR`]).
    Time,
}

impl SensorKind {
    /// The keyword.
    #[must_use]
    pub(crate) fn name(self) -> &'static str {
        match self {
            SensorKind::Force => "force",
            SensorKind::Angle => "angle",
            SensorKind::Velocity => "velocity",
            SensorKind::Length => "length",
            SensorKind::Tension => "tension",
            SensorKind::Time => "time",
        }
    }

    /// The SI unit of the sensor's reading.
    #[must_use]
    pub(crate) fn unit(self) -> &'static str {
        match self {
            SensorKind::Force | SensorKind::Tension => "N",
            SensorKind::Angle => "rad",
            SensorKind::Velocity => "rad/s",
            SensorKind::Length => "m",
            SensorKind::Time => "s",
        }
    }
}

/// A transfer function `y = f(x)`: for a sensor, `x` is the reading (its SI unit) and `y`
/// a current (A); for a motor, `x` is the membrane potential (V) and `y` an activation (1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Transfer {
    /// `y = gain * x + offset`.
    Linear {
        /// y per x.
        gain: f64,
        /// y.
        offset: f64,
    },
    /// `y = gain` while `lo <= x <= hi`, else 0.
    Window {
        /// x.
        lo: f64,
        /// x.
        hi: f64,
        /// y.
        gain: f64,
    },
    /// `y = gain` during the first `width` of every `period` from `lo`, while
    /// `lo <= x <= hi`; else 0: a pulse train (of the clock, a repetitive stimulus).
    Pulses {
        /// x.
        lo: f64,
        /// x.
        hi: f64,
        /// x.
        period: f64,
        /// x.
        width: f64,
        /// y.
        gain: f64,
    },
    /// `y = max / (1 + exp(-slope (x - mid)))`.
    Sigmoid {
        /// y.
        max: f64,
        /// x.
        mid: f64,
        /// Per x.
        slope: f64,
    },
}

/// Where a transfer parameter's value lives relative to x and y.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum TransferDim {
    X,
    Y,
    YPerX,
    PerX,
}

impl Transfer {
    /// The function's name.
    #[must_use]
    pub(crate) fn name(&self) -> &'static str {
        match self {
            Transfer::Linear { .. } => "linear",
            Transfer::Window { .. } => "window",
            Transfer::Pulses { .. } => "pulses",
            Transfer::Sigmoid { .. } => "sigmoid",
        }
    }

    /// Parameter names of a function, in [`Transfer::values`] order, with their dimension
    /// relative to x and y, and whether they may be left out (then 0).
    pub(crate) fn signature(name: &str) -> Option<&'static [(&'static str, TransferDim, bool)]> {
        use TransferDim::{PerX, YPerX, X, Y};
        match name {
            "linear" => Some(&[("gain", YPerX, false), ("offset", Y, true)]),
            "window" => Some(&[("lo", X, false), ("hi", X, false), ("gain", Y, false)]),
            "pulses" => Some(&[
                ("lo", X, false),
                ("hi", X, false),
                ("period", X, false),
                ("width", X, false),
                ("gain", Y, false),
            ]),
            "sigmoid" => Some(&[("max", Y, false), ("mid", X, false), ("slope", PerX, false)]),
            _ => None,
        }
    }

    /// Builds a function from its values in signature order.
    pub(crate) fn from_values(name: &str, v: &[f64]) -> Option<Transfer> {
        Some(match (name, v) {
            ("linear", [gain, offset]) => Transfer::Linear {
                gain: *gain,
                offset: *offset,
            },
            ("window", [lo, hi, gain]) => Transfer::Window {
                lo: *lo,
                hi: *hi,
                gain: *gain,
            },
            ("pulses", [lo, hi, period, width, gain]) => Transfer::Pulses {
                lo: *lo,
                hi: *hi,
                period: *period,
                width: *width,
                gain: *gain,
            },
            ("sigmoid", [max, mid, slope]) => Transfer::Sigmoid {
                max: *max,
                mid: *mid,
                slope: *slope,
            },
            _ => return None,
        })
    }

    /// Its values in signature order.
    #[must_use]
    pub(crate) fn values(&self) -> Vec<(&'static str, f64)> {
        match *self {
            Transfer::Linear { gain, offset } => vec![("gain", gain), ("offset", offset)],
            Transfer::Window { lo, hi, gain } => vec![("lo", lo), ("hi", hi), ("gain", gain)],
            Transfer::Pulses {
                lo,
                hi,
                period,
                width,
                gain,
            } => vec![
                ("lo", lo),
                ("hi", hi),
                ("period", period),
                ("width", width),
                ("gain", gain),
            ],
            Transfer::Sigmoid { max, mid, slope } => {
                vec![("max", max), ("mid", mid), ("slope", slope)]
            }
        }
    }

    /// Sets the value with index `i` in signature order.
    pub(crate) fn set(&mut self, i: usize, v: f64) {
        match (self, i) {
            (Transfer::Linear { gain, .. }, 0) => *gain = v,
            (Transfer::Linear { offset, .. }, 1) => *offset = v,
            (Transfer::Window { lo, .. }, 0) => *lo = v,
            (Transfer::Window { hi, .. }, 1) => *hi = v,
            (Transfer::Window { gain, .. }, 2) => *gain = v,
            (Transfer::Pulses { lo, .. }, 0) => *lo = v,
            (Transfer::Pulses { hi, .. }, 1) => *hi = v,
            (Transfer::Pulses { period, .. }, 2) => *period = v,
            (Transfer::Pulses { width, .. }, 3) => *width = v,
            (Transfer::Pulses { gain, .. }, 4) => *gain = v,
            (Transfer::Sigmoid { max, .. }, 0) => *max = v,
            (Transfer::Sigmoid { mid, .. }, 1) => *mid = v,
            (Transfer::Sigmoid { slope, .. }, 2) => *slope = v,
            _ => {}
        }
    }
}

/// `sense SENSOR -> NEURON : transfer(...)`.
#[derive(Debug, Clone)]
pub(crate) struct SensorBinding {
    /// Flattened sensor name (`heel_contact[L]`).
    pub(crate) sensor: String,
    /// The neuron it drives.
    pub(crate) neuron: NeuronId,
    /// How the reading becomes a current.
    pub(crate) transfer: Transfer,
    /// Where the transfer function is written.
    pub(crate) transfer_span: Span,
    /// The sensor's kind, `None` when the body has no such sensor (E0401).
    pub(crate) kind: Option<SensorKind>,
    pub(crate) sensor_span: Span,
    /// Transfer parameters bound to a tunable (index in signature order).
    pub(crate) tuned: Vec<(u8, TuneId)>,
    pub(crate) ctx: CtxId,
}

/// `motor NEURON -> MUSCLE`.
#[derive(Debug, Clone)]
pub(crate) struct MotorBinding {
    /// The motoneuron.
    pub(crate) neuron: NeuronId,
    /// Flattened muscle name.
    pub(crate) muscle: String,
    /// Potential → activation; `None`: the body's default mapping.
    pub(crate) transfer: Option<Transfer>,
    /// Where the transfer function is written, if one is.
    pub(crate) transfer_span: Option<Span>,
    pub(crate) span: Span,
    pub(crate) muscle_span: Span,
    pub(crate) tuned: Vec<(u8, TuneId)>,
    pub(crate) ctx: CtxId,
}

/// The body a network is written for.
#[derive(Debug, Clone)]
pub(crate) enum Body {
    /// The built-in biped.
    Biped,
    /// A declared interface.
    Interface {
        /// Its name.
        name: String,
        /// Sensors: name, kind, declaration span.
        sensors: Vec<(String, SensorKind, Span)>,
        /// Muscles: name, declaration span.
        muscles: Vec<(String, Span)>,
    },
}

/// Simulation settings (SI).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sim {
    /// Time step, s (default 0.1 ms).
    pub(crate) dt: f64,
    /// Duration, s (default 10 s).
    pub(crate) duration: f64,
    /// Random seed (default 0).
    pub(crate) seed: u64,
    pub(crate) dt_span: ValueSpan,
    pub(crate) duration_span: ValueSpan,
}

impl Default for Sim {
    fn default() -> Self {
        Self {
            dt: 1e-4,
            duration: 10.0,
            seed: 0,
            dt_span: None,
            duration_span: None,
        }
    }
}

/// Where a tunable is used.
#[derive(Debug, Clone, Copy)]
pub(crate) enum TuneUse {
    Neuron(NeuronId, NeuronParam),
    SynType(SynTypeId, SynParam),
    /// An override (index into [`Network::overrides`]) of a synapse.
    Override(u32, SynapseId),
    /// A sensor binding's transfer parameter (binding, index in signature order).
    Sense(u32, u8),
    /// A motor binding's transfer parameter.
    Motor(u32, u8),
}

/// A value marked `tune(init, lo .. hi)`.
#[derive(Debug, Clone)]
pub(crate) struct Tunable {
    /// A readable path of its first use (`rg.a.I`, `hip[L].flx->hip[R].ext:exc.g_max`).
    pub(crate) path: String,
    /// Initial value, SI.
    pub(crate) init: f64,
    /// Lower bound, SI.
    pub(crate) lo: f64,
    /// Upper bound, SI.
    pub(crate) hi: f64,
    /// SI unit of the value (empty for a bare number).
    pub(crate) unit: String,
    pub(crate) span: Span,
    pub(crate) uses: Vec<TuneUse>,
}

/// A lowered network: names resolved, modules expanded, units normalised.
#[derive(Debug, Clone)]
pub struct Network {
    pub(crate) name: String,
    pub(crate) graph: DiGraph<Neuron, SynapseData, u32>,
    pub(crate) syn_types: Vec<SynType>,
    pub(crate) overrides: Vec<Override>,
    pub(crate) contexts: Vec<Context>,
    pub(crate) sensors: Vec<SensorBinding>,
    pub(crate) motors: Vec<MotorBinding>,
    pub(crate) body: Body,
    pub(crate) body_span: ValueSpan,
    pub(crate) sim: Sim,
    pub(crate) tunables: Vec<Tunable>,
    /// Lowering reported errors: the network is incomplete and must not be compiled.
    pub(crate) had_errors: bool,
}

/// A synapse seen through the network: its ends, type and effective parameters.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SynapseRef<'a> {
    net: &'a Network,
    pre: NeuronId,
    post: NeuronId,
    data: &'a SynapseData,
}

impl<'a> SynapseRef<'a> {
    /// Presynaptic neuron.
    #[must_use]
    pub(crate) fn pre(&self) -> NeuronId {
        self.pre
    }
    /// Postsynaptic neuron.
    #[must_use]
    pub(crate) fn post(&self) -> NeuronId {
        self.post
    }
    /// The arrow.
    #[must_use]
    pub(crate) fn arrow(&self) -> Arrow {
        self.data.arrow
    }
    /// The type.
    #[must_use]
    pub(crate) fn ty(&self) -> &'a SynType {
        &self.net.syn_types[self.data.ty.0 as usize]
    }
    /// The type's id.
    #[must_use]
    pub(crate) fn ty_id(&self) -> SynTypeId {
        self.data.ty
    }
    /// The effective value of a parameter (override, else the type's).
    #[must_use]
    pub(crate) fn param(&self, p: SynParam) -> f64 {
        let v = self
            .overrides()
            .iter()
            .rev()
            .find(|o| o.param == p)
            .map_or(self.ty().params[p as usize], |o| o.value);
        // An unset `g_hi` means "no rectification": the junction's `g`.
        if p == SynParam::GHi && v.is_nan() {
            self.param(SynParam::G)
        } else {
            v
        }
    }
    /// The span of the expression that set `p`: an override, else the type's.
    pub(crate) fn value_span(&self, p: SynParam) -> ValueSpan {
        self.overrides()
            .iter()
            .rev()
            .find(|o| o.param == p)
            .map(|o| o.span)
            .or_else(|| {
                self.ty()
                    .set_spans
                    .iter()
                    .find(|(q, _)| *q == p)
                    .map(|(_, s)| *s)
            })
    }
    pub(crate) fn overrides(&self) -> &'a [Override] {
        let s = self.data.ovr_start as usize;
        &self.net.overrides[s..s + self.data.ovr_len as usize]
    }
    pub(crate) fn data(&self) -> &'a SynapseData {
        self.data
    }
}

impl Network {
    /// The network's name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of neurons.
    #[must_use]
    pub fn neuron_count(&self) -> usize {
        self.graph.node_count()
    }

    /// Number of synapses.
    #[must_use]
    pub fn synapse_count(&self) -> usize {
        self.graph.edge_count()
    }

    /// One neuron.
    ///
    /// # Panics
    /// When the id is not from this network (a bug).
    #[must_use]
    pub(crate) fn neuron(&self, id: NeuronId) -> &Neuron {
        &self.graph[NodeIndex::new(id.0 as usize)]
    }

    pub(crate) fn neuron_mut(&mut self, id: NeuronId) -> &mut Neuron {
        &mut self.graph[NodeIndex::new(id.0 as usize)]
    }

    /// All neurons with their ids, in id order (the order of lowering).
    pub(crate) fn neurons(&self) -> impl Iterator<Item = (NeuronId, &Neuron)> {
        self.graph
            .node_indices()
            .map(move |i| (NeuronId(i.index() as u32), &self.graph[i]))
    }

    /// All synapses, in id order.
    pub(crate) fn synapses(&self) -> impl Iterator<Item = SynapseRef<'_>> {
        self.graph.edge_references().map(move |e| SynapseRef {
            net: self,
            pre: NeuronId(e.source().index() as u32),
            post: NeuronId(e.target().index() as u32),
            data: e.weight(),
        })
    }

    /// One synapse.
    ///
    /// # Panics
    /// When the id is not from this network (a bug).
    #[must_use]
    pub(crate) fn synapse(&self, id: SynapseId) -> SynapseRef<'_> {
        let e = EdgeIndex::new(id.0 as usize);
        let (a, b) = self
            .graph
            .edge_endpoints(e)
            .expect("synapse id of this network");
        SynapseRef {
            net: self,
            pre: NeuronId(a.index() as u32),
            post: NeuronId(b.index() as u32),
            data: &self.graph[e],
        }
    }

    /// The synapse types.
    #[must_use]
    pub(crate) fn syn_types(&self) -> &[SynType] {
        &self.syn_types
    }

    /// Sensor bindings, in source order.
    #[must_use]
    pub(crate) fn sensors(&self) -> &[SensorBinding] {
        &self.sensors
    }

    /// Motor bindings, in source order.
    #[must_use]
    pub(crate) fn motors(&self) -> &[MotorBinding] {
        &self.motors
    }

    /// The body.
    #[must_use]
    pub(crate) fn body(&self) -> &Body {
        &self.body
    }

    /// Simulation settings.
    #[must_use]
    pub(crate) fn sim(&self) -> &Sim {
        &self.sim
    }

    /// The tunables, in the order of their first use.
    #[must_use]
    pub(crate) fn tunables(&self) -> &[Tunable] {
        &self.tunables
    }

    /// The chain of expansion contexts from `ctx` outwards (innermost first), root excluded.
    pub(crate) fn context_chain(&self, mut ctx: CtxId) -> Vec<&Context> {
        let mut out = Vec::new();
        while let Some(c) = self.contexts.get(ctx.0 as usize) {
            if matches!(c.kind, CtxKind::Root) || out.len() > 64 {
                break;
            }
            out.push(c);
            ctx = c.parent;
        }
        out
    }
}
