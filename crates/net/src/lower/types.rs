//! Stage 2: params sets and synapse types resolved through their inheritance chains.

// The lowerer's state and helpers are the parent module's.
use super::*;

impl<'a> Lowerer<'a> {
    pub(super) fn resolve_types(&mut self) {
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
    pub(super) fn param_set(
        &mut self,
        name: &'a str,
        visiting: &mut Vec<&'a str>,
    ) -> Option<Rc<ParamSet>> {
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

    pub(super) fn unknown_base(&mut self, base: &ast::Ident) {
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
    pub(super) fn neuron_param(&mut self, name: &ast::Ident, model: Model) -> Option<NeuronParam> {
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
                d = match suggest(&name.name, neuron_param_names(model)) {
                    Some(s) => d.with_help(format!("did you mean `{s}`?")),
                    None => d.with_help(format!(
                        "a {} neuron's parameters are {}",
                        model.name(),
                        neuron_param_names(model).collect::<Vec<_>>().join(", ")
                    )),
                };
                self.diag(d);
                None
            }
        }
    }

    /// Resolves a synapse type through its parents (memoised; `None` after an error).
    pub(super) fn syn_type(
        &mut self,
        name: &'a str,
        visiting: &mut Vec<&'a str>,
    ) -> Option<SynTypeId> {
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
    pub(super) fn syn_values(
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
}
