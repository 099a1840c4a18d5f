//! Stage 4: the expansion of module instances, `for` loops and neurons.

// The lowerer's state and helpers are the parent module's.
use super::*;

impl<'a> Lowerer<'a> {
    pub(super) fn expand_block(&mut self, items: &'a [Item], env: u32) {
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

    pub(super) fn push_ctx(&mut self, kind: CtxKind, at: Span, parent: CtxId) -> CtxId {
        self.net.contexts.push(Context { kind, at, parent });
        CtxId((self.net.contexts.len() - 1) as u32)
    }

    /// `name[index]` with the index evaluated, or `None` after reporting.
    pub(super) fn indexed(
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
    pub(super) fn var_elem(&self, env: u32, v: &ast::Ident) -> Option<(&'a IndexSet, usize)> {
        self.envs[env as usize]
            .vars
            .iter()
            .rev()
            .find(|(n, _, _)| *n == v.name)
            .map(|(_, s, i)| (*s, *i))
    }

    pub(super) fn index_value(&mut self, ix: &ast::IndexExpr, env: u32) -> Option<String> {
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
    pub(super) fn declare_name(&mut self, name: &str, ent: Entity, span: Span, env: u32) -> bool {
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

    pub(super) fn declare_neuron(&mut self, d: &'a ast::NeuronDecl, span: Span, env: u32) {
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
    pub(super) fn add_placeholder(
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

    pub(super) fn instantiate(&mut self, d: &'a ast::InstanceDecl, span: Span, env: u32) {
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
}
