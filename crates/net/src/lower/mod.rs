//! Lowering: the ASTs of a program (the root file and the files it includes) → a
//! [`Network`].
//!
//! Stages, each reporting every problem it finds rather than stopping at the first:
//! 1. collect declarations from every file (index sets, params sets, synapse types,
//!    modules, `network`, `body`, `sim`); declarations are order-independent;
//! 2. resolve params sets and synapse types through their inheritance chains;
//! 3. count what the expansion would make (neurons, synapses, nesting) *before* making
//!    anything, so a recursive or enormous program is refused quickly and without
//!    running out of memory;
//! 4. expand the top level: module instances with their arguments, `for` loops, neurons;
//!    connections and bindings are resolved after every neuron exists, so they may name
//!    neurons declared later;
//! 5. give tunables their paths and sort them by path.
//!
//! Names inside a module body are relative to the instance (`a` in instance `rg` is
//! `rg.a`); sensor and muscle names are the body's and never prefixed.
//!
//! Codes reported here: E0101–E0109 (names and modules), E0201–E0204 (units), E0305,
//! E0307–E0309 (values known to be wrong before checking), E0405 (body), E0501–E0503
//! (expansion). Their documentation is in `check/doc.rs`.

mod names;
mod value;

use crate::fx::FxHashMap;
pub(crate) use names::suggest;
pub(crate) use value::canon;
use value::{Args, Typed, Val};

use crate::biped;
use crate::graph::params::{self, neuron_param_names, syn_param_names};
use crate::graph::{
    Arrow, Body, Context, CtxId, CtxKind, Model, MotorBinding, Network, Neuron, NeuronId,
    NeuronParam, Override, SensorBinding, SensorKind, Sim, SynKind, SynParam, SynType, SynTypeId,
    SynapseData, SynapseId, Transfer, TransferDim, Tunable, TuneId, TuneUse, Ty, N_NEURON_PARAMS,
    N_SYN_PARAMS,
};
use spinal_syntax::ast::{
    self, Ast, BodyMemberKind, IndexKind, IndexSet, Item, ItemKind, ModuleDecl, ParamType,
    ParamsDecl, Path, SynapseDecl,
};
use spinal_syntax::diag::{Code, Diagnostic, Diagnostics};
use spinal_syntax::source::{SourceMap, Span};
use spinal_syntax::units::Dim;
use std::collections::{BTreeSet, HashMap, HashSet};
use std::rc::Rc;

/// Most neurons one program may expand to.
pub(crate) const MAX_NEURONS: u64 = 1_000_000;
/// Most synapses one program may expand to (about 40 bytes each while lowering).
pub(crate) const MAX_SYNAPSES: u64 = 50_000_000;
/// Deepest nesting of module instances.
pub(crate) const MAX_DEPTH: u32 = 32;

/// Lowers a program: `asts[0]` is the root file, the rest the files it includes.
pub(crate) fn lower(asts: &[&Ast], sources: &SourceMap) -> (Option<Network>, Diagnostics) {
    let mut l = Lowerer::new(sources);
    let net = l.run(asts);
    let mut diags = Diagnostics::new();
    // The same problem inside a module is found once per instance; report it once.
    let mut seen = HashSet::new();
    for d in l.diags {
        let key = (d.code, d.primary_span(), d.message.clone());
        if seen.insert(key) {
            diags.push(d);
        }
    }
    let net = net.map(|mut n| {
        n.had_errors = diags.has_errors();
        n
    });
    (net, diags)
}

/// A resolved params set: its model and the values it (and its ancestors) set.
#[derive(Debug, Clone)]
struct ParamSet {
    model: Model,
    values: [Option<Typed>; N_NEURON_PARAMS],
}

/// The scope an item is expanded in.
#[derive(Debug, Clone)]
struct Env<'a> {
    ctx: CtxId,
    /// Prefix of names declared here (`hip[L].`), empty at the top level.
    prefix: String,
    /// Loop variables in scope, innermost last: (variable, set, element index).
    vars: Vec<(&'a str, &'a IndexSet, usize)>,
    args: Rc<Args>,
    depth: u32,
    /// Inside a module instance: the id of the first neuron the instance made. Every
    /// instance of a module makes its neurons in the same order, so a path in the module
    /// body names the neuron at the same offset from it in each (see [`Lowerer::hints`]).
    inst_base: Option<u32>,
    /// In the environment of a module body itself (not a loop in it): one past the last
    /// neuron the instance made, known once it is expanded.
    inst_end: Option<u32>,
}

/// One connection of a [`Template`]: pre offset, post offset, type, arrow, declaration.
type TemplateEdge = (u32, u32, SynTypeId, Arrow, Span);

/// The connections of one run of a module body as the first instance resolved them, to be
/// made again for every other instance of the module at the same depth without resolving
/// a name: ends as offsets from the instance's first neuron.
#[derive(Debug)]
struct Template {
    /// The first instance: its first neuron, one past its last, its prefix's length.
    base: u32,
    end: u32,
    prefix_len: usize,
    /// (pre offset, post offset, type, arrow, declaration) per connection, in order.
    edges: Vec<TemplateEdge>,
}

/// Items resolved once every neuron exists: a run of a block's items whose connections
/// and bindings are resolved in order (its other items are skipped), in an environment.
/// One entry per run rather than per connection keeps this list small when a module of
/// ten thousand connections is instantiated a thousand times.
type Pending<'a> = (&'a [Item], u32);

/// A name declared in the instance namespace.
#[derive(Debug, Clone, Copy)]
enum Entity {
    Neuron(NeuronId),
    Instance(Span),
}

/// What expanding a module or block makes.
#[derive(Debug, Clone, Copy, Default)]
struct Size {
    neurons: u64,
    synapses: u64,
}

impl Size {
    fn add(self, o: Size) -> Size {
        Size {
            neurons: self.neurons.saturating_add(o.neurons),
            synapses: self.synapses.saturating_add(o.synapses),
        }
    }
    fn times(self, k: u64) -> Size {
        Size {
            neurons: self.neurons.saturating_mul(k),
            synapses: self.synapses.saturating_mul(k),
        }
    }
}

pub(crate) struct Lowerer<'a> {
    sources: &'a SourceMap,
    diags: Vec<Diagnostic>,
    sets: HashMap<&'a str, &'a IndexSet>,
    elements: BTreeSet<&'a str>,
    params_decls: HashMap<&'a str, &'a ParamsDecl>,
    syn_decls: HashMap<&'a str, &'a SynapseDecl>,
    modules: HashMap<&'a str, &'a ModuleDecl>,
    param_sets: HashMap<&'a str, Option<Rc<ParamSet>>>,
    syn_ids: FxHashMap<&'a str, Option<SynTypeId>>,
    /// Modules that cannot be expanded (recursive).
    bad_modules: HashSet<&'a str>,
    module_sizes: HashMap<&'a str, Size>,
    net: Network,
    names: FxHashMap<String, Entity>,
    /// Where a path in a module body (by address) led the last time it was resolved: the
    /// neuron's offset from its instance's first neuron. Checked against the neuron's name
    /// before use, so a hint that does not fit costs one comparison and is never wrong.
    hints: FxHashMap<usize, u32>,
    /// Connection templates by (run address, run length, depth); `None`: the run has
    /// something a template cannot repeat (a binding, an override, a diagnostic).
    templates: FxHashMap<(usize, usize, u32), Option<Template>>,
    /// Instance environments checked to have made the same neurons as the first instance
    /// of their module (by relative name, in order).
    same_as_first: FxHashMap<(u32, u32), bool>,
    decl_spans: HashMap<NeuronId, Span>,
    tune_by_span: HashMap<Span, TuneId>,
    envs: Vec<Env<'a>>,
    pending: Vec<Pending<'a>>,
    sensor_kinds: HashMap<String, SensorKind>,
    /// Scratch space for flattened names.
    buf: String,
    /// Flattening a body name (sensor, muscle): its literal indices are the body's
    /// (`heel_contact[L]`), checked against the body, not against the index sets.
    body_name: bool,
}

impl<'a> Lowerer<'a> {
    fn new(sources: &'a SourceMap) -> Self {
        Self {
            sources,
            diags: Vec::new(),
            sets: HashMap::new(),
            elements: BTreeSet::new(),
            params_decls: HashMap::new(),
            syn_decls: HashMap::new(),
            modules: HashMap::new(),
            param_sets: HashMap::new(),
            syn_ids: FxHashMap::default(),
            bad_modules: HashSet::new(),
            module_sizes: HashMap::new(),
            net: Network {
                name: String::new(),
                graph: Default::default(),
                syn_types: Vec::new(),
                overrides: Vec::new(),
                contexts: vec![Context {
                    kind: CtxKind::Root,
                    at: Span::default(),
                    parent: CtxId::ROOT,
                }],
                sensors: Vec::new(),
                motors: Vec::new(),
                body: Body::Biped,
                body_span: None,
                sim: Sim::default(),
                tunables: Vec::new(),
                had_errors: false,
            },
            names: FxHashMap::default(),
            hints: FxHashMap::default(),
            templates: FxHashMap::default(),
            same_as_first: FxHashMap::default(),
            decl_spans: HashMap::new(),
            tune_by_span: HashMap::new(),
            envs: Vec::new(),
            pending: Vec::new(),
            sensor_kinds: HashMap::new(),
            buf: String::new(),
            body_name: false,
        }
    }

    pub(crate) fn diag(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    /// Reports `d` with secondary labels naming the instances it was expanded in.
    fn diag_in(&mut self, mut d: Diagnostic, env: u32) {
        let mut ctx = self.envs[env as usize].ctx;
        let mut n = 0;
        while let Some(c) = self.net.contexts.get(ctx.0 as usize) {
            match &c.kind {
                CtxKind::Root => break,
                CtxKind::Instance { name, .. } => {
                    d = d.with_secondary(c.at, format!("in instance `{name}`"));
                }
                CtxKind::Loop { var, value } => {
                    d = d.with_secondary(c.at, format!("when `{var}` = `{value}`"));
                }
            }
            n += 1;
            if n >= 3 {
                break;
            }
            ctx = c.parent;
        }
        self.diags.push(d);
    }

    fn run(&mut self, asts: &[&'a Ast]) -> Option<Network> {
        let root = asts.first()?;
        self.net.name = match root.network_name() {
            Some(n) => n.name.clone(),
            None => file_stem(&self.file_name(root)),
        };
        for &ast in asts {
            self.collect(ast);
        }
        self.resolve_types();
        // Size before expansion: refuse recursion and blow-ups without building anything.
        let top: Vec<&'a Item> = asts.iter().flat_map(|&a| a.items.iter()).collect();
        let mut total = Size::default();
        let mut biggest: Option<(Size, Span)> = None;
        for item in &top {
            let s = self.item_size(item, &mut Vec::new());
            total = total.add(s);
            if biggest.is_none_or(|(b, _)| s.neurons + s.synapses > b.neurons + b.synapses) {
                biggest = Some((s, item.span));
            }
        }
        if total.neurons > MAX_NEURONS || total.synapses > MAX_SYNAPSES {
            let span = biggest.map_or(root.span, |(_, s)| s);
            self.diag(
                Diagnostic::new(
                    Code::EXPANSION_TOO_LARGE,
                    span,
                    format!(
                        "the program expands to {} neurons and {} synapses",
                        total.neurons, total.synapses
                    ),
                )
                .with_label("the largest part is made here")
                .with_note(format!(
                    "the limits are {MAX_NEURONS} neurons and {MAX_SYNAPSES} synapses"
                ))
                .with_help("make fewer instances, or split the network"),
            );
            return None;
        }
        self.net.graph.reserve_nodes(total.neurons as usize);
        self.net.graph.reserve_edges(total.synapses as usize);
        let env = self.push_env(Env {
            ctx: CtxId::ROOT,
            prefix: String::new(),
            vars: Vec::new(),
            args: Rc::new(Vec::new()),
            depth: 0,
            inst_base: None,
            inst_end: None,
        });
        for &ast in asts {
            self.expand_block(&ast.items, env);
        }
        let pending = std::mem::take(&mut self.pending);
        for (items, env) in pending {
            self.resolve_run(items, env);
        }
        self.finish_tunables();
        Some(std::mem::replace(
            &mut self.net,
            Network {
                name: String::new(),
                graph: Default::default(),
                syn_types: Vec::new(),
                overrides: Vec::new(),
                contexts: Vec::new(),
                sensors: Vec::new(),
                motors: Vec::new(),
                body: Body::Biped,
                body_span: None,
                sim: Sim::default(),
                tunables: Vec::new(),
                had_errors: false,
            },
        ))
    }

    /// Resolves one queued run: from its module's template when this instance made the
    /// same neurons as the one the template was recorded in, else item by item (recording
    /// a template in the first instance of a module).
    fn resolve_run(&mut self, items: &'a [Item], env: u32) {
        let e = &self.envs[env as usize];
        let inst = match (e.inst_base, e.inst_end) {
            (Some(base), Some(end)) => {
                Some(((items.as_ptr() as usize, items.len(), e.depth), base, end))
            }
            _ => None,
        };
        let Some((key, base, end)) = inst else {
            self.resolve_items(items, env, None);
            return;
        };
        match self.templates.get(&key) {
            Some(Some(t)) => {
                let (tb, te, tp) = (t.base, t.end, t.prefix_len);
                if self.same_instance(env, base, end, (tb, te, tp)) {
                    self.apply_template(&key, base, env);
                } else {
                    self.resolve_items(items, env, None);
                }
            }
            Some(None) => {
                self.resolve_items(items, env, None);
            }
            None => {
                let mut edges = Vec::new();
                let ok = self.resolve_items(items, env, Some((base, end, &mut edges)));
                let t = ok.then(|| Template {
                    base,
                    end,
                    prefix_len: self.envs[env as usize].prefix.len(),
                    edges,
                });
                self.templates.insert(key, t);
            }
        }
    }

    /// Resolves a run item by item. With `record`, also collects its connections as
    /// offsets from the instance's first neuron, and says whether the whole run can be
    /// repeated that way: plain connections only, each made without a diagnostic.
    fn resolve_items(
        &mut self,
        items: &'a [Item],
        env: u32,
        mut record: Option<(u32, u32, &mut Vec<TemplateEdge>)>,
    ) -> bool {
        let mut ok = true;
        for item in items {
            let n_diags = self.diags.len();
            let n_edges = self.net.graph.edge_count();
            match &item.kind {
                ItemKind::Connection(c) => self.connect(c, item.span, env),
                ItemKind::Sense(s) => {
                    ok = false;
                    self.sense(s, item.span, env);
                }
                ItemKind::Motor(m) => {
                    ok = false;
                    self.motor(m, item.span, env);
                }
                _ => continue,
            }
            let Some((base, end, edges)) = record.as_mut() else {
                continue;
            };
            if !ok {
                continue;
            }
            let plain = matches!(&item.kind, ItemKind::Connection(c) if c.params.is_empty());
            if !plain || self.diags.len() != n_diags || self.net.graph.edge_count() != n_edges + 1 {
                ok = false;
                continue;
            }
            let e = petgraph::graph::EdgeIndex::new(n_edges);
            let Some((a, b)) = self.net.graph.edge_endpoints(e) else {
                ok = false;
                continue;
            };
            let (a, b) = (a.index() as u32, b.index() as u32);
            if a < *base || a >= *end || b < *base || b >= *end {
                ok = false;
                continue;
            }
            let w = &self.net.graph[e];
            edges.push((a - *base, b - *base, w.ty, w.arrow, w.decl));
        }
        ok
    }

    /// Whether the instance of `env` (neurons `base..end`) made, in order, neurons of the
    /// same relative names as the first instance (`first`: its base, end, prefix length).
    /// Then every name in the module body resolves to the same offset in both.
    fn same_instance(&mut self, env: u32, base: u32, end: u32, first: (u32, u32, usize)) -> bool {
        let (fb, fe, fp) = first;
        if let Some(same) = self.same_as_first.get(&(env, fb)) {
            return *same;
        }
        let prefix = &self.envs[env as usize].prefix;
        let node = |i: u32| &self.net.graph[petgraph::graph::NodeIndex::new(i as usize)].name;
        let same = end - base == fe - fb
            && (0..end - base).all(|i| {
                let (n, f) = (node(base + i), node(fb + i));
                n.starts_with(prefix.as_str()) && f.get(fp..) == n.get(prefix.len()..)
            });
        self.same_as_first.insert((env, fb), same);
        same
    }

    /// Makes the connections of a template in the instance whose first neuron is `base`.
    fn apply_template(&mut self, key: &(usize, usize, u32), base: u32, env: u32) {
        let Some(Some(t)) = self.templates.get(key) else {
            return;
        };
        let ctx = self.envs[env as usize].ctx;
        let ovr_start = self.net.overrides.len() as u32;
        for &(a, b, ty, arrow, decl) in &t.edges {
            self.net.graph.add_edge(
                petgraph::graph::NodeIndex::new((base + a) as usize),
                petgraph::graph::NodeIndex::new((base + b) as usize),
                SynapseData {
                    ty,
                    ovr_start,
                    ovr_len: 0,
                    arrow,
                    decl,
                    ctx,
                },
            );
        }
    }

    fn file_name(&self, ast: &Ast) -> String {
        if (ast.file.0 as usize) < self.sources.len() {
            self.sources.file(ast.file).name.clone()
        } else {
            "network".to_string()
        }
    }

    fn push_env(&mut self, env: Env<'a>) -> u32 {
        self.envs.push(env);
        (self.envs.len() - 1) as u32
    }

    // ----------------------------------------------------------------- declarations

    fn duplicate(&mut self, what: &str, name: &ast::Ident, first: Span) {
        self.diag(
            Diagnostic::new(
                Code::DUPLICATE_NAME,
                name.span,
                format!("{what} `{}` is declared twice", name.name),
            )
            .with_label("declared again here")
            .with_secondary(first, "first declared here")
            .with_help("rename one of them"),
        );
    }

    fn collect(&mut self, ast: &'a Ast) {
        let mut seen_sim = false;
        for item in &ast.items {
            match &item.kind {
                ItemKind::Index(set) => {
                    if let Some(prev) = self.sets.get(set.name.name.as_str()) {
                        let first = prev.name.span;
                        self.duplicate("index set", &set.name, first);
                        continue;
                    }
                    let mut seen: HashMap<&str, Span> = HashMap::new();
                    for e in &set.elements {
                        if let Some(first) = seen.insert(&e.name, e.span) {
                            self.duplicate("index element", e, first);
                        }
                        self.elements.insert(&e.name);
                    }
                    self.sets.insert(&set.name.name, set);
                }
                ItemKind::Params(p) => {
                    if let Some(prev) = self.params_decls.get(p.name.name.as_str()) {
                        let first = prev.name.span;
                        self.duplicate("params set", &p.name, first);
                    } else if Model::from_name(&p.name.name).is_some() {
                        self.diag(
                            Diagnostic::new(
                                Code::DUPLICATE_NAME,
                                p.name.span,
                                format!("`{}` is the name of a model", p.name.name),
                            )
                            .with_help("give the params set another name"),
                        );
                    } else {
                        self.params_decls.insert(&p.name.name, p);
                    }
                }
                ItemKind::Synapse(s) => {
                    if let Some(prev) = self.syn_decls.get(s.name.name.as_str()) {
                        let first = prev.name.span;
                        self.duplicate("synapse type", &s.name, first);
                    } else if SynKind::from_name(&s.name.name).is_some() {
                        self.diag(
                            Diagnostic::new(
                                Code::DUPLICATE_NAME,
                                s.name.span,
                                format!("`{}` is the name of a synapse kind", s.name.name),
                            )
                            .with_help("give the synapse type another name"),
                        );
                    } else {
                        self.syn_decls.insert(&s.name.name, s);
                    }
                }
                ItemKind::Module(m) => {
                    if let Some(prev) = self.modules.get(m.name.name.as_str()) {
                        let first = prev.name.span;
                        self.duplicate("module", &m.name, first);
                    } else {
                        self.modules.insert(&m.name.name, m);
                    }
                }
                ItemKind::Body(b) => self.body(b),
                ItemKind::Sim(s) => {
                    if seen_sim || self.net.sim.dt_span.is_some() {
                        self.diag(
                            Diagnostic::new(
                                Code::DUPLICATE_NAME,
                                item.span,
                                "a second `sim` block",
                            )
                            .with_help("merge the settings into one `sim { ... }`"),
                        );
                    }
                    seen_sim = true;
                    self.sim(s);
                }
                _ => {}
            }
        }
    }

    fn body(&mut self, b: &'a ast::BodyDecl) {
        if let Some(first) = self.net.body_span {
            self.diag(
                Diagnostic::new(Code::DUPLICATE_NAME, b.span, "a second `body` declaration")
                    .with_secondary(first, "first declared here"),
            );
            return;
        }
        self.net.body_span = Some(b.span);
        match &b.interface {
            None if b.name.name == "biped" => {
                self.net.body = Body::Biped;
            }
            None => {
                self.diag(
                    Diagnostic::new(
                        Code::UNKNOWN_BODY,
                        b.name.span,
                        format!("unknown body `{}`", b.name.name),
                    )
                    .with_label("not a known body")
                    .with_help(
                        "the known body is `biped`; declare another one as `body NAME { sensor ...: KIND  muscle ... }`",
                    ),
                );
            }
            Some(members) => {
                let mut sensors = Vec::new();
                let mut muscles = Vec::new();
                let mut seen: HashMap<String, Span> = HashMap::new();
                for m in members {
                    let names: Vec<String> = match &m.over {
                        None => vec![m.name.name.clone()],
                        Some(set) => match self.sets.get(set.name.as_str()) {
                            Some(s) => s
                                .elements
                                .iter()
                                .map(|e| format!("{}[{}]", m.name.name, e.name))
                                .collect(),
                            None => {
                                self.unknown_set(set);
                                continue;
                            }
                        },
                    };
                    for n in names {
                        if let Some(first) = seen.insert(n.clone(), m.span) {
                            self.diag(
                                Diagnostic::new(
                                    Code::DUPLICATE_NAME,
                                    m.name.span,
                                    format!("body member `{n}` is declared twice"),
                                )
                                .with_secondary(first, "first declared here"),
                            );
                            continue;
                        }
                        match m.kind {
                            BodyMemberKind::Sensor(k) => {
                                sensors.push((n, sensor_kind(k), m.span));
                            }
                            BodyMemberKind::Muscle => muscles.push((n, m.span)),
                        }
                    }
                }
                self.net.body = Body::Interface {
                    name: b.name.name.clone(),
                    sensors,
                    muscles,
                };
            }
        }
    }

    fn unknown_set(&mut self, set: &ast::Ident) {
        let mut d = Diagnostic::new(
            Code::UNKNOWN_NAME,
            set.span,
            format!("unknown index set `{}`", set.name),
        )
        .with_label("not declared");
        let cands: Vec<&str> = self.sorted_keys_sets();
        if let Some(s) = suggest(&set.name, cands.into_iter()) {
            d = d.with_help(format!("did you mean `{s}`?"));
        } else {
            d = d.with_help(format!("declare it: `index {} = {{ L, R }}`", set.name));
        }
        self.diag(d);
    }

    fn sorted_keys_sets(&self) -> Vec<&'a str> {
        let mut v: Vec<&'a str> = self.sets.keys().copied().collect();
        v.sort_unstable();
        v
    }

    fn sim(&mut self, s: &'a ast::SimDecl) {
        let mut seen: HashMap<&str, Span> = HashMap::new();
        let empty = Vec::new();
        for p in &s.settings {
            if let Some(first) = seen.insert(&p.name.name, p.span) {
                self.dup_param(&p.name, first);
                continue;
            }
            let Some(val) = self.eval(&p.value, &empty) else {
                continue;
            };
            match p.name.name.as_str() {
                "dt" | "duration" => {
                    let Some(t) = self.expect(&val, Ty::Q(Dim::TIME), &p.name.name, p.value.span)
                    else {
                        continue;
                    };
                    if t.v <= 0.0 {
                        self.diag(
                            Diagnostic::new(
                                Code::BAD_SIM_SETTING,
                                p.value.span,
                                format!("`{}` must be positive", p.name.name),
                            )
                            .with_label("not positive"),
                        );
                        continue;
                    }
                    if p.name.name == "dt" {
                        self.net.sim.dt = t.v;
                        self.net.sim.dt_span = Some(p.value.span);
                    } else {
                        self.net.sim.duration = t.v;
                        self.net.sim.duration_span = Some(p.value.span);
                    }
                }
                "seed" => {
                    let Some(t) =
                        self.expect(&val, Ty::Q(Dim::DIMENSIONLESS), "seed", p.value.span)
                    else {
                        continue;
                    };
                    if t.v < 0.0 || t.v.fract() != 0.0 || t.v > 9_007_199_254_740_992.0 {
                        self.diag(
                            Diagnostic::new(
                                Code::BAD_SIM_SETTING,
                                p.value.span,
                                "`seed` must be a whole number from 0 to 2^53",
                            )
                            .with_label("not a whole non-negative number"),
                        );
                        continue;
                    }
                    self.net.sim.seed = t.v as u64;
                }
                other => {
                    let mut d = Diagnostic::new(
                        Code::UNKNOWN_PARAM,
                        p.name.span,
                        format!("unknown simulation setting `{other}`"),
                    );
                    d = match suggest(other, ["dt", "duration", "seed"].into_iter()) {
                        Some(s) => d.with_help(format!("did you mean `{s}`?")),
                        None => d.with_help("the settings are `dt`, `duration` and `seed`"),
                    };
                    self.diag(d);
                }
            }
        }
        if self.net.sim.duration < self.net.sim.dt {
            let span = self.net.sim.duration_span.unwrap_or(s.span);
            self.diag(
                Diagnostic::new(
                    Code::BAD_SIM_SETTING,
                    span,
                    "the duration is shorter than one time step",
                )
                .with_label("shorter than `dt`"),
            );
        }
    }

    fn dup_param(&mut self, name: &ast::Ident, first: Span) {
        self.diag(
            Diagnostic::new(
                Code::DUPLICATE_PARAM,
                name.span,
                format!("`{}` is set twice", name.name),
            )
            .with_label("set again here")
            .with_secondary(first, "first set here")
            .with_help("remove one of them"),
        );
    }

    // ----------------------------------------------------------- params and types

    fn resolve_types(&mut self) {
        let mut names: Vec<&'a str> = self.params_decls.keys().copied().collect();
        names.sort_unstable_by_key(|n| self.params_decls[n].name.span);
        for n in names {
            self.param_set(n, &mut Vec::new());
        }
        let mut names: Vec<&'a str> = self.syn_decls.keys().copied().collect();
        names.sort_unstable_by_key(|n| self.syn_decls[n].name.span);
        for n in names {
            self.syn_type(n, &mut Vec::new());
        }
    }

    /// Resolves a params set through its parents (memoised; `None` after an error).
    fn param_set(&mut self, name: &'a str, visiting: &mut Vec<&'a str>) -> Option<Rc<ParamSet>> {
        if let Some(done) = self.param_sets.get(name) {
            return done.clone();
        }
        let decl = *self.params_decls.get(name)?;
        if visiting.contains(&name) {
            self.diag(
                Diagnostic::new(
                    Code::INHERITANCE_CYCLE,
                    decl.base.span,
                    format!("params set `{name}` inherits from itself"),
                )
                .with_note(format!("the chain is {} → {name}", visiting.join(" → ")))
                .with_help("make the chain end in a model (`lif` or `graded`)"),
            );
            self.param_sets.insert(name, None);
            return None;
        }
        let parent = if let Some(m) = Model::from_name(&decl.base.name) {
            Some(Rc::new(ParamSet {
                model: m,
                values: [None; N_NEURON_PARAMS],
            }))
        } else if self.params_decls.contains_key(decl.base.name.as_str()) {
            visiting.push(name);
            let p = self.param_set(&decl.base.name, visiting);
            visiting.pop();
            p
        } else {
            self.unknown_base(&decl.base);
            None
        };
        let result = parent.map(|p| {
            let mut set = (*p).clone();
            let empty = Vec::new();
            let mut seen: HashMap<&str, Span> = HashMap::new();
            for param in &decl.params {
                if let Some(first) = seen.insert(&param.name.name, param.span) {
                    self.dup_param(&param.name, first);
                    continue;
                }
                let Some(np) = self.neuron_param(&param.name, set.model) else {
                    continue;
                };
                let Some(val) = self.eval(&param.value, &empty) else {
                    continue;
                };
                if let Some(t) = self.expect(&val, np.ty(), np.name(), param.value.span) {
                    set.values[np as usize] = Some(t);
                }
            }
            Rc::new(set)
        });
        self.param_sets.insert(name, result.clone());
        result
    }

    fn unknown_base(&mut self, base: &ast::Ident) {
        let mut cands: Vec<&str> = self.params_decls.keys().copied().collect();
        cands.extend(["lif", "graded"]);
        cands.sort_unstable();
        let mut d = Diagnostic::new(
            Code::UNKNOWN_NAME,
            base.span,
            format!("unknown model or params set `{}`", base.name),
        )
        .with_label("not declared");
        d = match suggest(&base.name, cands.into_iter()) {
            Some(s) => d.with_help(format!("did you mean `{s}`?")),
            None => d.with_help("the models are `lif` and `graded`; params sets are declared with `params NAME : MODEL { ... }`"),
        };
        self.diag(d);
    }

    /// A neuron parameter by name, reporting unknown names and ones the model lacks.
    fn neuron_param(&mut self, name: &ast::Ident, model: Model) -> Option<NeuronParam> {
        match NeuronParam::from_name(&name.name) {
            Some(p) if p.applies_to(model) => Some(p),
            Some(p) => {
                self.diag(
                    Diagnostic::new(
                        Code::UNKNOWN_PARAM,
                        name.span,
                        format!("a {} neuron has no parameter `{}`", model.name(), p.name()),
                    )
                    .with_label("only spiking neurons have it")
                    .with_help("remove it, or make the neuron `lif`"),
                );
                None
            }
            None => {
                let mut d = Diagnostic::new(
                    Code::UNKNOWN_PARAM,
                    name.span,
                    format!("unknown neuron parameter `{}`", name.name),
                )
                .with_label(format!("not a parameter of a {} neuron", model.name()));
                if let Some(s) = suggest(&name.name, neuron_param_names(model)) {
                    d = d.with_help(format!("did you mean `{s}`?"));
                }
                self.diag(d);
                None
            }
        }
    }

    /// Resolves a synapse type through its parents (memoised; `None` after an error).
    fn syn_type(&mut self, name: &'a str, visiting: &mut Vec<&'a str>) -> Option<SynTypeId> {
        if let Some(done) = self.syn_ids.get(name) {
            return *done;
        }
        let decl = *self.syn_decls.get(name)?;
        if visiting.contains(&name) {
            self.diag(
                Diagnostic::new(
                    Code::INHERITANCE_CYCLE,
                    decl.base.span,
                    format!("synapse type `{name}` inherits from itself"),
                )
                .with_note(format!("the chain is {} → {name}", visiting.join(" → ")))
                .with_help("make the chain end in a kind (`spiking`, `graded` or `electrical`)"),
            );
            self.syn_ids.insert(name, None);
            return None;
        }
        let parent: Option<SynType> = if let Some(kind) = SynKind::from_name(&decl.base.name) {
            let mut params = [0.0; N_SYN_PARAMS];
            for p in SynParam::ALL {
                params[*p as usize] = p.default();
            }
            Some(SynType {
                name: String::new(),
                kind,
                params,
                set_spans: Vec::new(),
                tuned: Vec::new(),
                decl: decl.name.span,
            })
        } else if self.syn_decls.contains_key(decl.base.name.as_str()) {
            visiting.push(name);
            let p = self.syn_type(&decl.base.name, visiting);
            visiting.pop();
            p.map(|id| self.net.syn_types[id.0 as usize].clone())
        } else {
            let mut cands: Vec<&str> = self.syn_decls.keys().copied().collect();
            cands.extend(["spiking", "graded", "electrical"]);
            cands.sort_unstable();
            let mut d = Diagnostic::new(
                Code::UNKNOWN_NAME,
                decl.base.span,
                format!("unknown synapse kind or type `{}`", decl.base.name),
            )
            .with_label("not declared");
            d = match suggest(&decl.base.name, cands.into_iter()) {
                Some(s) => d.with_help(format!("did you mean `{s}`?")),
                None => d.with_help("the kinds are `spiking`, `graded` and `electrical`"),
            };
            self.diag(d);
            None
        };
        let Some(mut ty) = parent else {
            self.syn_ids.insert(name, None);
            return None;
        };
        ty.name = name.to_string();
        ty.decl = decl.name.span;
        let empty = Vec::new();
        let mut seen: HashMap<&str, Span> = HashMap::new();
        for param in &decl.params {
            if let Some(first) = seen.insert(&param.name.name, param.span) {
                self.dup_param(&param.name, first);
                continue;
            }
            let Some(val) = self.eval(&param.value, &empty) else {
                continue;
            };
            for (p, t) in self.syn_values(&param.name, &val, ty.kind, param.value.span) {
                ty.params[p as usize] = t.v;
                ty.set_spans.retain(|(q, _)| *q != p);
                ty.set_spans.push((p, t.span));
                ty.tuned.retain(|(q, _)| *q != p);
                if let Some(id) = t.tune {
                    ty.tuned.push((p, id));
                }
            }
        }
        let id = SynTypeId(self.net.syn_types.len() as u32);
        for (p, t) in &ty.tuned {
            self.tune_use(*t, TuneUse::SynType(id, *p));
        }
        self.net.syn_types.push(ty);
        self.syn_ids.insert(name, Some(id));
        Some(id)
    }

    /// The synapse parameters one `name = value` sets (`stp` sets three: factor, time
    /// constant and mode).
    fn syn_values(
        &mut self,
        name: &ast::Ident,
        val: &Val,
        kind: SynKind,
        at: Span,
    ) -> Vec<(SynParam, Typed)> {
        if name.name == "stp" && kind == SynKind::Spiking {
            return match self.expect_stp(val, at) {
                Some((f, t, add)) => vec![
                    (SynParam::StpFactor, f),
                    (SynParam::StpTau, t),
                    (SynParam::StpAdd, add),
                ],
                None => Vec::new(),
            };
        }
        match SynParam::from_name(&name.name) {
            Some(p) if p.applies_to(kind) && p.in_source() => self
                .expect(val, p.ty(), p.name(), at)
                .map(|t| vec![(p, t)])
                .unwrap_or_default(),
            _ => {
                let mut d = Diagnostic::new(
                    Code::UNKNOWN_PARAM,
                    name.span,
                    format!("a {} synapse has no parameter `{}`", kind.name(), name.name),
                )
                .with_label("unknown parameter");
                if let Some(s) = suggest(&name.name, syn_param_names(kind)) {
                    d = d.with_help(format!("did you mean `{s}`?"));
                } else {
                    let all: Vec<&str> = syn_param_names(kind).collect();
                    d = d.with_help(format!("its parameters are {}", all.join(", ")));
                }
                self.diag(d);
                Vec::new()
            }
        }
    }

    // ----------------------------------------------------------------- tunables

    pub(crate) fn tunable(&mut self, span: Span, init: f64, lo: f64, hi: f64, dim: Dim) -> TuneId {
        if let Some(id) = self.tune_by_span.get(&span) {
            return *id;
        }
        let id = TuneId(self.net.tunables.len() as u32);
        self.net.tunables.push(Tunable {
            path: String::new(),
            init,
            lo,
            hi,
            unit: if dim.is_dimensionless() {
                String::new()
            } else {
                dim.si_symbol()
            },
            span,
            uses: Vec::new(),
        });
        self.tune_by_span.insert(span, id);
        id
    }

    fn tune_use(&mut self, id: TuneId, u: TuneUse) {
        if let Some(t) = self.net.tunables.get_mut(id.0 as usize) {
            t.uses.push(u);
        }
    }

    /// Paths from uses (the smallest, so reordering the source keeps it), then sorted by
    /// path; tunables nothing uses are dropped.
    fn finish_tunables(&mut self) {
        let net = &self.net;
        let mut paths = Vec::with_capacity(net.tunables.len());
        for t in &net.tunables {
            let p = t.uses.iter().map(|u| use_path(net, *u)).min();
            paths.push(p);
        }
        let mut order: Vec<usize> = (0..net.tunables.len())
            .filter(|&i| paths[i].is_some())
            .collect();
        order.sort_by(|&a, &b| {
            paths[a]
                .cmp(&paths[b])
                .then(net.tunables[a].span.cmp(&net.tunables[b].span))
        });
        let mut remap = vec![None; net.tunables.len()];
        for (new, &old) in order.iter().enumerate() {
            remap[old] = Some(TuneId(new as u32));
        }
        let old = std::mem::take(&mut self.net.tunables);
        let mut slots: Vec<Option<Tunable>> = old.into_iter().map(Some).collect();
        for &i in &order {
            if let Some(mut t) = slots[i].take() {
                t.path = paths[i].clone().unwrap_or_default();
                self.net.tunables.push(t);
            }
        }
        let map = |id: TuneId| remap[id.0 as usize].unwrap_or(id);
        for n in self.net.graph.node_weights_mut() {
            for (_, t) in &mut n.tuned {
                *t = map(*t);
            }
        }
        for ty in &mut self.net.syn_types {
            for (_, t) in &mut ty.tuned {
                *t = map(*t);
            }
        }
        for o in &mut self.net.overrides {
            if let Some(t) = &mut o.tune {
                *t = map(*t);
            }
        }
        for s in &mut self.net.sensors {
            for (_, t) in &mut s.tuned {
                *t = map(*t);
            }
        }
        for m in &mut self.net.motors {
            for (_, t) in &mut m.tuned {
                *t = map(*t);
            }
        }
    }

    // ---------------------------------------------------------------- size analysis

    fn item_size(&mut self, item: &'a Item, stack: &mut Vec<&'a str>) -> Size {
        match &item.kind {
            ItemKind::Neuron(_) => Size {
                neurons: 1,
                synapses: 0,
            },
            ItemKind::Connection(_) => Size {
                neurons: 0,
                synapses: 1,
            },
            ItemKind::For(f) => {
                let n = self
                    .sets
                    .get(f.set.name.as_str())
                    .map_or(0, |s| s.elements.len()) as u64;
                let mut s = Size::default();
                for i in &f.body.items {
                    s = s.add(self.item_size(i, stack));
                }
                s.times(n)
            }
            ItemKind::Instance(inst) => {
                let name = inst.module.name.as_str();
                let Some(m) = self.modules.get(name).copied() else {
                    return Size::default();
                };
                if let Some(s) = self.module_sizes.get(name) {
                    return *s;
                }
                if self.bad_modules.contains(name) {
                    return Size::default();
                }
                if let Some(pos) = stack.iter().position(|n| *n == name) {
                    let cycle: Vec<&str> = stack[pos..].to_vec();
                    for &c in &cycle {
                        self.bad_modules.insert(c);
                    }
                    let chain = cycle
                        .iter()
                        .chain(std::iter::once(&name))
                        .copied()
                        .collect::<Vec<_>>()
                        .join(" → ");
                    self.diag(
                        Diagnostic::new(
                            Code::MODULE_RECURSION,
                            item.span,
                            format!("module `{name}` instantiates itself"),
                        )
                        .with_label("this instance closes the cycle")
                        .with_note(format!("the cycle is {chain}"))
                        .with_help("a module may instantiate only other modules"),
                    );
                    return Size::default();
                }
                stack.push(m.name.name.as_str());
                let mut s = Size::default();
                for i in &m.body.items {
                    s = s.add(self.item_size(i, stack));
                }
                stack.pop();
                if !self.bad_modules.contains(name) {
                    self.module_sizes.insert(m.name.name.as_str(), s);
                }
                s
            }
            _ => Size::default(),
        }
    }

    // --------------------------------------------------------------------- expansion

    fn expand_block(&mut self, items: &'a [Item], env: u32) {
        // Start of the current run of items to resolve later; a run ends where an item
        // that may queue runs of its own (an instance, a loop) begins, so the queue keeps
        // source order.
        let mut run: Option<usize> = None;
        for (i, item) in items.iter().enumerate() {
            match &item.kind {
                ItemKind::Connection(_) | ItemKind::Sense(_) | ItemKind::Motor(_) => {
                    run.get_or_insert(i);
                }
                ItemKind::Instance(_) | ItemKind::For(_) => {
                    if let Some(s) = run.take() {
                        self.pending.push((&items[s..i], env));
                    }
                }
                _ => {}
            }
            match &item.kind {
                ItemKind::Neuron(d) => self.declare_neuron(d, item.span, env),
                ItemKind::Instance(d) => self.instantiate(d, item.span, env),
                ItemKind::For(f) => {
                    let Some(set) = self.sets.get(f.set.name.as_str()).copied() else {
                        self.unknown_set(&f.set);
                        continue;
                    };
                    let header = f.var.span.to(f.set.span);
                    for (i, e) in set.elements.iter().enumerate() {
                        let parent = self.envs[env as usize].clone();
                        let ctx = self.push_ctx(
                            CtxKind::Loop {
                                var: f.var.name.clone(),
                                value: e.name.clone(),
                            },
                            header,
                            parent.ctx,
                        );
                        let mut vars = parent.vars.clone();
                        vars.push((f.var.name.as_str(), set, i));
                        let child = self.push_env(Env {
                            ctx,
                            prefix: parent.prefix,
                            vars,
                            args: parent.args,
                            depth: parent.depth,
                            inst_base: parent.inst_base,
                            inst_end: None,
                        });
                        self.expand_block(&f.body.items, child);
                    }
                }
                // Declarations were collected before expansion; connections and bindings
                // are queued by runs.
                _ => {}
            }
        }
        if let Some(s) = run {
            self.pending.push((&items[s..], env));
        }
    }

    fn push_ctx(&mut self, kind: CtxKind, at: Span, parent: CtxId) -> CtxId {
        self.net.contexts.push(Context { kind, at, parent });
        CtxId((self.net.contexts.len() - 1) as u32)
    }

    /// `name[index]` with the index evaluated, or `None` after reporting.
    fn indexed(
        &mut self,
        name: &str,
        index: Option<&ast::IndexExpr>,
        env: u32,
        out: &mut String,
    ) -> bool {
        out.push_str(name);
        if let Some(ix) = index {
            let Some(e) = self.index_value(ix, env) else {
                return false;
            };
            out.push('[');
            out.push_str(&e);
            out.push(']');
        }
        true
    }

    /// The set and element index a loop variable is bound to.
    fn var_elem(&self, env: u32, v: &ast::Ident) -> Option<(&'a IndexSet, usize)> {
        self.envs[env as usize]
            .vars
            .iter()
            .rev()
            .find(|(n, _, _)| *n == v.name)
            .map(|(_, s, i)| (*s, *i))
    }

    fn index_value(&mut self, ix: &ast::IndexExpr, env: u32) -> Option<String> {
        match &ix.kind {
            IndexKind::Literal(id) => {
                if self.body_name || self.elements.contains(id.name.as_str()) {
                    Some(id.name.clone())
                } else {
                    let mut d = Diagnostic::new(
                        Code::BAD_INDEX,
                        id.span,
                        format!("`{}` is not an element of any index set", id.name),
                    )
                    .with_label("unknown index");
                    let cands: Vec<&str> = self.elements.iter().copied().collect();
                    if let Some(s) = suggest(&id.name, cands.into_iter()) {
                        d = d.with_help(format!("did you mean `{s}`?"));
                    }
                    self.diag_in(d, env);
                    None
                }
            }
            IndexKind::Var(v) => match self.var_elem(env, v) {
                Some((s, i)) => Some(s.elements[i].name.clone()),
                None => {
                    self.diag_in(
                        Diagnostic::new(
                            Code::UNKNOWN_NAME,
                            v.span,
                            format!("unknown loop variable `{}`", v.name),
                        ),
                        env,
                    );
                    None
                }
            },
            IndexKind::Other(v) => match self.var_elem(env, v) {
                Some((s, i)) if s.elements.len() == 2 => Some(s.elements[1 - i].name.clone()),
                Some((s, _)) => {
                    self.diag_in(
                        Diagnostic::new(
                            Code::OTHER_NOT_PAIR,
                            ix.span,
                            format!(
                                "`other({})` needs a set of two elements, but `{}` has {}",
                                v.name,
                                s.name.name,
                                s.elements.len()
                            ),
                        )
                        .with_secondary(s.name.span, "the set is declared here")
                        .with_help("name the element directly instead"),
                        env,
                    );
                    None
                }
                None => {
                    self.diag_in(
                        Diagnostic::new(
                            Code::UNKNOWN_NAME,
                            v.span,
                            format!("unknown loop variable `{}`", v.name),
                        )
                        .with_help("`other(s)` takes the variable of an enclosing `for s in Set`"),
                        env,
                    );
                    None
                }
            },
        }
    }

    /// Declares a name in the instance namespace; reports a duplicate.
    fn declare_name(&mut self, name: &str, ent: Entity, span: Span, env: u32) -> bool {
        if let Some(prev) = self.names.get(name) {
            let first = match prev {
                Entity::Neuron(id) => self.decl_spans.get(id).copied().unwrap_or(span),
                Entity::Instance(s) => *s,
            };
            self.diag_in(
                Diagnostic::new(
                    Code::DUPLICATE_NAME,
                    span,
                    format!("`{name}` is declared twice"),
                )
                .with_label("declared again here")
                .with_secondary(first, "first declared here")
                .with_help("rename one of them"),
                env,
            );
            return false;
        }
        self.names.insert(name.to_string(), ent);
        true
    }

    fn declare_neuron(&mut self, d: &'a ast::NeuronDecl, span: Span, env: u32) {
        let mut name = self.envs[env as usize].prefix.clone();
        if !self.indexed(&d.name.name, d.index.as_ref(), env, &mut name) {
            return;
        }
        let base: Option<Rc<ParamSet>> = if let Some(m) = Model::from_name(&d.base.name) {
            Some(Rc::new(ParamSet {
                model: m,
                values: [None; N_NEURON_PARAMS],
            }))
        } else if self.params_decls.contains_key(d.base.name.as_str()) {
            // Resolved (or reported) already; `None` after an error there.
            self.param_sets.get(d.base.name.as_str()).cloned().flatten()
        } else {
            self.unknown_base(&d.base);
            None
        };
        let Some(base) = base else {
            // Keep the name so that connections to it do not cascade into more errors.
            let id = self.add_placeholder(&name, d, span, env);
            let _ = id;
            return;
        };
        let mut values = base.values;
        let args = self.envs[env as usize].args.clone();
        let mut seen: HashMap<&str, Span> = HashMap::new();
        for param in &d.params {
            if let Some(first) = seen.insert(&param.name.name, param.span) {
                self.dup_param(&param.name, first);
                continue;
            }
            let Some(np) = self.neuron_param(&param.name, base.model) else {
                continue;
            };
            let Some(val) = self.eval(&param.value, &args) else {
                continue;
            };
            match self.expect(&val, np.ty(), np.name(), param.value.span) {
                Some(t) => values[np as usize] = Some(t),
                None => {
                    let d = self.diags.pop();
                    if let Some(d) = d {
                        self.diag_in(d, env);
                    }
                }
            }
        }
        let mut set = params::unset_neuron_params();
        let mut set_spans = Vec::new();
        let mut tuned = Vec::new();
        for p in NeuronParam::ALL {
            if let Some(t) = values[*p as usize] {
                set[*p as usize] = Some(t.v);
                set_spans.push((*p, t.span));
                if let Some(id) = t.tune {
                    tuned.push((*p, id));
                }
            }
        }
        let e = &self.envs[env as usize];
        let neuron = Neuron {
            name: name.clone(),
            model: base.model,
            params: params::resolve_defaults(&set),
            set_spans,
            tuned: tuned.clone(),
            decl: d.name.span,
            ctx: e.ctx,
        };
        let id = NeuronId(self.net.graph.node_count() as u32);
        if !self.declare_name(&name, Entity::Neuron(id), d.name.span, env) {
            return;
        }
        let _ = span;
        self.net.graph.add_node(neuron);
        self.decl_spans.insert(id, d.name.span);
        for (p, t) in tuned {
            self.tune_use(t, TuneUse::Neuron(id, p));
        }
    }

    /// A neuron whose base could not be resolved: it exists (so that references to it do
    /// not report again) with the lif defaults; the network is marked as having errors.
    fn add_placeholder(
        &mut self,
        name: &str,
        d: &'a ast::NeuronDecl,
        _span: Span,
        env: u32,
    ) -> Option<NeuronId> {
        let id = NeuronId(self.net.graph.node_count() as u32);
        if !self.declare_name(name, Entity::Neuron(id), d.name.span, env) {
            return None;
        }
        let ctx = self.envs[env as usize].ctx;
        self.net.graph.add_node(Neuron {
            name: name.to_string(),
            model: Model::Lif,
            params: params::resolve_defaults(&params::unset_neuron_params()),
            set_spans: Vec::new(),
            tuned: Vec::new(),
            decl: d.name.span,
            ctx,
        });
        self.decl_spans.insert(id, d.name.span);
        Some(id)
    }

    fn instantiate(&mut self, d: &'a ast::InstanceDecl, span: Span, env: u32) {
        let mut name = self.envs[env as usize].prefix.clone();
        if !self.indexed(&d.name.name, d.index.as_ref(), env, &mut name) {
            return;
        }
        let Some(m) = self.modules.get(d.module.name.as_str()).copied() else {
            let mut cands: Vec<&str> = self.modules.keys().copied().collect();
            cands.sort_unstable();
            let mut diag = Diagnostic::new(
                Code::UNKNOWN_NAME,
                d.module.span,
                format!("unknown module `{}`", d.module.name),
            )
            .with_label("not declared");
            if let Some(s) = suggest(&d.module.name, cands.into_iter()) {
                diag = diag.with_help(format!("did you mean `{s}`?"));
            }
            self.diag(diag);
            self.declare_name(&name, Entity::Instance(d.name.span), d.name.span, env);
            return;
        };
        if self.bad_modules.contains(m.name.name.as_str()) {
            return;
        }
        let depth = self.envs[env as usize].depth + 1;
        if depth > MAX_DEPTH {
            self.diag_in(
                Diagnostic::new(
                    Code::NESTING_TOO_DEEP,
                    span,
                    format!("module instances are nested more than {MAX_DEPTH} deep"),
                )
                .with_label("this instance is too deep")
                .with_help("flatten the module hierarchy"),
                env,
            );
            return;
        }
        if !self.declare_name(&name, Entity::Instance(d.name.span), d.name.span, env) {
            return;
        }
        // Arguments: evaluated in the caller's scope, typed by the module's signature.
        let caller_args = self.envs[env as usize].args.clone();
        let mut args: Args = Vec::new();
        let mut seen: HashMap<&str, Span> = HashMap::new();
        for a in &d.args {
            if let Some(first) = seen.insert(&a.name.name, a.span) {
                self.dup_param(&a.name, first);
                continue;
            }
            let Some(mp) = m.params.iter().find(|p| p.name.name == a.name.name) else {
                let mut diag = Diagnostic::new(
                    Code::MODULE_ARGS,
                    a.name.span,
                    format!(
                        "module `{}` has no parameter `{}`",
                        m.name.name, a.name.name
                    ),
                )
                .with_label("unknown argument")
                .with_secondary(m.name.span, "module declared here");
                if let Some(s) =
                    suggest(&a.name.name, m.params.iter().map(|p| p.name.name.as_str()))
                {
                    diag = diag.with_help(format!("did you mean `{s}`?"));
                }
                self.diag_in(diag, env);
                continue;
            };
            if let Some(v) = self.eval(&a.value, &caller_args) {
                if self
                    .expect(&v, param_ty(mp.ty), &mp.name.name, a.value.span)
                    .is_some()
                {
                    args.push((mp.name.name.clone(), v));
                } else if let Some(diag) = self.diags.pop() {
                    args.push((mp.name.name.clone(), Val::Poison(a.value.span)));
                    let diag = diag.with_secondary(mp.span, "parameter declared here");
                    self.diag_in(diag, env);
                }
            }
        }
        let empty = Vec::new();
        for mp in &m.params {
            if args.iter().any(|(n, _)| *n == mp.name.name)
                || seen.contains_key(mp.name.name.as_str())
            {
                continue;
            }
            match &mp.default {
                Some(def) => {
                    if let Some(v) = self.eval(def, &empty) {
                        if self
                            .expect(&v, param_ty(mp.ty), &mp.name.name, def.span)
                            .is_some()
                        {
                            args.push((mp.name.name.clone(), v));
                        }
                    }
                }
                None => {
                    args.push((mp.name.name.clone(), Val::Poison(mp.span)));
                    self.diag_in(
                        Diagnostic::new(
                            Code::MODULE_ARGS,
                            d.module.span,
                            format!(
                                "missing argument `{}` of module `{}`",
                                mp.name.name, m.name.name
                            ),
                        )
                        .with_label(format!("`{}` is not given", mp.name.name))
                        .with_secondary(mp.span, "it has no default")
                        .with_help(format!("write `{}(… {} = …)`", m.name.name, mp.name.name)),
                        env,
                    );
                }
            }
        }
        let parent_ctx = self.envs[env as usize].ctx;
        let ctx = self.push_ctx(
            CtxKind::Instance {
                name: name.clone(),
                module: m.name.name.clone(),
            },
            span,
            parent_ctx,
        );
        name.push('.');
        let child = self.push_env(Env {
            ctx,
            prefix: name,
            vars: Vec::new(),
            args: Rc::new(args),
            depth,
            inst_base: Some(self.net.graph.node_count() as u32),
            inst_end: None,
        });
        self.expand_block(&m.body.items, child);
        self.envs[child as usize].inst_end = Some(self.net.graph.node_count() as u32);
    }

    // ---------------------------------------------------------- connections, bindings

    /// The flattened name of a path (`prefixed`: relative to the current instance).
    fn flatten(&mut self, path: &Path, env: u32, prefixed: bool) -> Option<String> {
        let mut out = String::new();
        self.flatten_into(path, env, prefixed, &mut out)
            .then_some(out)
    }

    /// Writes the flattened name of `path` into `out` (cleared first); `false` after
    /// reporting a bad index.
    fn flatten_into(&mut self, path: &Path, env: u32, prefixed: bool, out: &mut String) -> bool {
        out.clear();
        if prefixed {
            out.push_str(&self.envs[env as usize].prefix);
        }
        self.body_name = !prefixed;
        let mut ok = true;
        for (i, seg) in path.segments.iter().enumerate() {
            if i > 0 {
                out.push('.');
            }
            if !self.indexed(&seg.name.name, seg.index.as_ref(), env, out) {
                ok = false;
                break;
            }
        }
        self.body_name = false;
        ok
    }

    #[allow(clippy::iter_over_hash_type)] // the suggestion does not depend on the order
    fn resolve_neuron(&mut self, path: &Path, env: u32) -> Option<NeuronId> {
        // The common case (a declared neuron) allocates nothing: one reused buffer.
        let mut buf = std::mem::take(&mut self.buf);
        let ok = self.flatten_into(path, env, true, &mut buf);
        // In a module body, a path without loop variables names the same neuron relative
        // to every instance: try where it led last time before hashing the whole name.
        let hint = match self.envs[env as usize].inst_base {
            Some(base) if ok && !path_uses_vars(path) => Some((base, path as *const Path as usize)),
            _ => None,
        };
        if let Some((base, key)) = hint {
            if let Some(off) = self.hints.get(&key) {
                let id = base.wrapping_add(*off);
                let hit = self
                    .net
                    .graph
                    .node_weight(petgraph::graph::NodeIndex::new(id as usize))
                    .is_some_and(|n| n.name == buf);
                if hit {
                    self.buf = buf;
                    return Some(NeuronId(id));
                }
            }
        }
        let found = if ok {
            self.names.get(buf.as_str()).copied()
        } else {
            None
        };
        if let Some(Entity::Neuron(id)) = found {
            if let Some((base, key)) = hint {
                if let Some(off) = id.0.checked_sub(base) {
                    self.hints.insert(key, off);
                }
            }
            self.buf = buf;
            return Some(id);
        }
        if !ok {
            self.buf = buf;
            return None;
        }
        let name = buf.clone();
        self.buf = buf;
        match self.names.get(&name) {
            Some(Entity::Neuron(id)) => Some(*id),
            Some(Entity::Instance(decl)) => {
                let decl = *decl;
                self.diag_in(
                    Diagnostic::new(
                        Code::KIND_MISMATCH,
                        path.span,
                        format!("`{name}` is a module instance, not a neuron"),
                    )
                    .with_label("an instance")
                    .with_secondary(decl, "instantiated here")
                    .with_help(format!("name one of its neurons, e.g. `{name}.NEURON`")),
                    env,
                );
                None
            }
            None => {
                let mut d = Diagnostic::new(
                    Code::UNKNOWN_NAME,
                    path.span,
                    format!("unknown neuron `{name}`"),
                )
                .with_label("not declared");
                let mut best: Option<&str> = None;
                {
                    let cands = self
                        .names
                        .iter()
                        .filter(|(_, e)| matches!(e, Entity::Neuron(_)))
                        .map(|(n, _)| n.as_str());
                    if let Some(s) = suggest(&name, cands) {
                        best = Some(s);
                    }
                }
                if let Some(s) = best {
                    d = d.with_help(format!("did you mean `{s}`?"));
                }
                self.diag_in(d, env);
                None
            }
        }
    }

    fn connect(&mut self, c: &'a ast::Connection, span: Span, env: u32) {
        let pre = self.resolve_neuron(&c.from, env);
        let post = self.resolve_neuron(&c.to, env);
        let ty = match self.syn_ids.get(c.synapse.name.as_str()) {
            Some(t) => *t,
            None => {
                let mut cands: Vec<&str> = self.syn_decls.keys().copied().collect();
                cands.sort_unstable();
                let mut d = Diagnostic::new(
                    Code::UNKNOWN_NAME,
                    c.synapse.span,
                    format!("unknown synapse type `{}`", c.synapse.name),
                )
                .with_label("not declared");
                d = match suggest(&c.synapse.name, cands.into_iter()) {
                    Some(s) => d.with_help(format!("did you mean `{s}`?")),
                    None => d.with_help(format!(
                        "declare it: `synapse {} : spiking {{ E_syn = … g_max = … tau = … }}`",
                        c.synapse.name
                    )),
                };
                self.diag_in(d, env);
                None
            }
        };
        let (Some(pre), Some(post), Some(ty)) = (pre, post, ty) else {
            return;
        };
        let kind = self.net.syn_types[ty.0 as usize].kind;
        let arrow = match c.arrow.kind {
            ast::ArrowKind::Excite => Arrow::Excitatory,
            ast::ArrowKind::Inhibit => Arrow::Inhibitory,
            ast::ArrowKind::Electrical => Arrow::Electrical,
        };
        if (arrow == Arrow::Electrical) != (kind == SynKind::Electrical) {
            let help = if kind == SynKind::Electrical {
                "an electrical synapse is written `a <-> b : TYPE`"
            } else {
                "`<->` needs an electrical synapse type; chemical synapses are written `->` or `-|`"
            };
            let tdecl = self.net.syn_types[ty.0 as usize].decl;
            self.diag_in(
                Diagnostic::new(
                    Code::KIND_MISMATCH,
                    c.arrow.span,
                    format!(
                        "arrow `{}` does not fit the {} synapse type `{}`",
                        c.arrow.kind.symbol(),
                        kind.name(),
                        c.synapse.name
                    ),
                )
                .with_secondary(tdecl, "type declared here")
                .with_help(help),
                env,
            );
            return;
        }
        let ovr_start = self.net.overrides.len() as u32;
        let edge_id = SynapseId(self.net.graph.edge_count() as u32);
        if !c.params.is_empty() {
            let args = self.envs[env as usize].args.clone();
            let mut seen: HashMap<&str, Span> = HashMap::new();
            for param in &c.params {
                if let Some(first) = seen.insert(&param.name.name, param.span) {
                    self.dup_param(&param.name, first);
                    continue;
                }
                let Some(val) = self.eval(&param.value, &args) else {
                    continue;
                };
                let n_before = self.diags.len();
                let vals = self.syn_values(&param.name, &val, kind, param.value.span);
                if self.diags.len() > n_before {
                    if let Some(d) = self.diags.pop() {
                        self.diag_in(d, env);
                    }
                }
                for (p, t) in vals {
                    let idx = self.net.overrides.len() as u32;
                    self.net.overrides.push(Override {
                        param: p,
                        value: t.v,
                        span: t.span,
                        tune: t.tune,
                    });
                    if let Some(id) = t.tune {
                        self.tune_use(id, TuneUse::Override(idx, edge_id));
                    }
                }
            }
        }
        let ovr_len = (self.net.overrides.len() as u32 - ovr_start).min(u32::from(u16::MAX)) as u16;
        let e = &self.envs[env as usize];
        let data = SynapseData {
            ty,
            ovr_start,
            ovr_len,
            arrow,
            decl: span,
            ctx: e.ctx,
        };
        self.net.graph.add_edge(
            petgraph::graph::NodeIndex::new(pre.0 as usize),
            petgraph::graph::NodeIndex::new(post.0 as usize),
            data,
        );
    }

    fn sensor_kind_of(&mut self, name: &str) -> Option<SensorKind> {
        if self.sensor_kinds.is_empty() {
            let list: Vec<(String, SensorKind)> = match &self.net.body {
                Body::Biped => biped::sensors(),
                Body::Interface { sensors, .. } => {
                    sensors.iter().map(|(n, k, _)| (n.clone(), *k)).collect()
                }
            };
            self.sensor_kinds.extend(list);
        }
        self.sensor_kinds.get(name).copied()
    }

    /// Evaluates a transfer function's arguments for readings of dimension `x` (unknown:
    /// `None`) into values of dimension `y`.
    fn transfer(
        &mut self,
        t: &'a ast::Transfer,
        x: Option<Dim>,
        y: Dim,
        env: u32,
    ) -> Option<(Transfer, Vec<(u8, TuneId)>)> {
        let name = t.kind.keyword();
        let sig = Transfer::signature(name)?;
        let args = self.envs[env as usize].args.clone();
        let mut values = vec![None; sig.len()];
        let mut tuned = Vec::new();
        let mut ok = true;
        let mut seen: HashMap<&str, Span> = HashMap::new();
        for a in &t.args {
            if let Some(first) = seen.insert(&a.name.name, a.span) {
                self.dup_param(&a.name, first);
                ok = false;
                continue;
            }
            let Some(i) = sig.iter().position(|(n, _, _)| *n == a.name.name) else {
                let mut d = Diagnostic::new(
                    Code::MODULE_ARGS,
                    a.name.span,
                    format!("`{name}` has no parameter `{}`", a.name.name),
                )
                .with_label("unknown argument");
                d = match suggest(&a.name.name, sig.iter().map(|(n, _, _)| *n)) {
                    Some(s) => d.with_help(format!("did you mean `{s}`?")),
                    None => d.with_help(format!(
                        "its parameters are {}",
                        sig.iter()
                            .map(|(n, _, _)| *n)
                            .collect::<Vec<_>>()
                            .join(", ")
                    )),
                };
                self.diag_in(d, env);
                ok = false;
                continue;
            };
            let Some(val) = self.eval(&a.value, &args) else {
                ok = false;
                continue;
            };
            let want = x.map(|x| match sig[i].1 {
                TransferDim::X => x,
                TransferDim::Y => y,
                TransferDim::YPerX => y.div(x),
                TransferDim::PerX => Dim::DIMENSIONLESS.div(x),
            });
            let typed = match (want, &val) {
                (Some(w), _) => self.expect(&val, Ty::Q(w), &a.name.name, a.value.span),
                (None, Val::Q { v, span, tune, .. }) => Some(Typed {
                    v: *v,
                    span: *span,
                    tune: *tune,
                }),
                (None, _) => {
                    self.expect(&val, Ty::Q(Dim::DIMENSIONLESS), &a.name.name, a.value.span)
                }
            };
            match typed {
                Some(tv) => {
                    values[i] = Some(tv.v);
                    if let Some(id) = tv.tune {
                        tuned.push((i as u8, id));
                    }
                }
                None => ok = false,
            }
        }
        for (i, (n, _, optional)) in sig.iter().enumerate() {
            if values[i].is_none() && *optional {
                values[i] = Some(0.0);
            } else if values[i].is_none() && ok {
                self.diag_in(
                    Diagnostic::new(Code::MODULE_ARGS, t.span, format!("`{name}` needs `{n}`"))
                        .with_label(format!("`{n}` is missing")),
                    env,
                );
                ok = false;
            }
        }
        if !ok {
            return None;
        }
        let v: Vec<f64> = values.into_iter().map(|v| v.unwrap_or(0.0)).collect();
        Transfer::from_values(name, &v).map(|t| (t, tuned))
    }

    fn sense(&mut self, s: &'a ast::SenseBinding, _span: Span, env: u32) {
        let sensor = self.flatten(&s.sensor, env, false);
        let neuron = self.resolve_neuron(&s.neuron, env);
        let Some(sensor) = sensor else { return };
        let kind = self.sensor_kind_of(&sensor);
        let x = kind.map(sensor_dim);
        let Some((transfer, tuned)) = self.transfer(&s.transfer, x, Dim::CURRENT, env) else {
            return;
        };
        let Some(neuron) = neuron else { return };
        let idx = self.net.sensors.len() as u32;
        for (i, id) in &tuned {
            self.tune_use(*id, TuneUse::Sense(idx, *i));
        }
        let ctx = self.envs[env as usize].ctx;
        self.net.sensors.push(SensorBinding {
            sensor,
            neuron,
            transfer,
            kind,
            sensor_span: s.sensor.span,
            tuned,
            ctx,
        });
    }

    fn motor(&mut self, m: &'a ast::MotorBinding, span: Span, env: u32) {
        let muscle = self.flatten(&m.muscle, env, false);
        let neuron = self.resolve_neuron(&m.neuron, env);
        let transfer = match &m.transfer {
            Some(t) => match self.transfer(t, Some(Dim::VOLTAGE), Dim::DIMENSIONLESS, env) {
                Some(t) => Some(t),
                None => return,
            },
            None => None,
        };
        let (Some(muscle), Some(neuron)) = (muscle, neuron) else {
            return;
        };
        let idx = self.net.motors.len() as u32;
        let (transfer, tuned) = match transfer {
            Some((t, tuned)) => (Some(t), tuned),
            None => (None, Vec::new()),
        };
        for (i, id) in &tuned {
            self.tune_use(*id, TuneUse::Motor(idx, *i));
        }
        let ctx = self.envs[env as usize].ctx;
        self.net.motors.push(MotorBinding {
            neuron,
            muscle,
            transfer,
            span,
            muscle_span: m.muscle.span,
            tuned,
            ctx,
        });
    }
}

/// Whether an index of `path` is a loop variable (`x[s]`, `x[other(s)]`), so that the
/// name it flattens to depends on the iteration.
fn path_uses_vars(path: &Path) -> bool {
    path.segments.iter().any(|seg| {
        seg.index
            .as_ref()
            .is_some_and(|ix| !matches!(ix.kind, IndexKind::Literal(_)))
    })
}

/// The type a module parameter's signature asks for.
fn param_ty(t: ParamType) -> Ty {
    match t {
        ParamType::Quantity(d) => Ty::Q(d.dim()),
        ParamType::Bool => Ty::Flag,
    }
}

fn sensor_kind(k: ast::SensorKind) -> SensorKind {
    match k {
        ast::SensorKind::Force => SensorKind::Force,
        ast::SensorKind::Angle => SensorKind::Angle,
        ast::SensorKind::Velocity => SensorKind::Velocity,
        ast::SensorKind::Length => SensorKind::Length,
        ast::SensorKind::Tension => SensorKind::Tension,
    }
}

pub(crate) fn sensor_dim(k: SensorKind) -> Dim {
    match k {
        SensorKind::Force | SensorKind::Tension => Dim::FORCE,
        SensorKind::Angle => Dim::ANGLE,
        SensorKind::Velocity => Dim::ANGULAR_VELOCITY,
        SensorKind::Length => Dim::LENGTH,
    }
}

/// The file name without directories and extension.
fn file_stem(name: &str) -> String {
    let base = name.rsplit(['/', '\\']).next().unwrap_or(name);
    base.strip_suffix(".snn").unwrap_or(base).to_string()
}

/// A readable path for one use of a tunable.
pub(crate) fn use_path(net: &Network, u: TuneUse) -> String {
    match u {
        TuneUse::Neuron(n, p) => format!("{}.{}", net.neuron(n).name, p.name()),
        TuneUse::SynType(t, p) => format!("{}.{}", net.syn_types[t.0 as usize].name, p.name()),
        TuneUse::Override(i, s) => {
            let syn = net.synapse(s);
            let p = net
                .overrides
                .get(i as usize)
                .map_or("?", |o| o.param.name());
            format!(
                "{}{}{}:{}.{}",
                net.neuron(syn.pre()).name,
                syn.arrow().symbol(),
                net.neuron(syn.post()).name,
                syn.ty().name,
                p
            )
        }
        TuneUse::Sense(b, i) => {
            let s = &net.sensors[b as usize];
            let p = s.transfer.values().get(i as usize).map_or("?", |(n, _)| *n);
            format!("{}->{}.{}", s.sensor, net.neuron(s.neuron).name, p)
        }
        TuneUse::Motor(b, i) => {
            let m = &net.motors[b as usize];
            let p = m
                .transfer
                .as_ref()
                .and_then(|t| t.values().get(i as usize).map(|(n, _)| *n))
                .unwrap_or("?");
            format!("{}->{}.{}", net.neuron(m.neuron).name, m.muscle, p)
        }
    }
}
