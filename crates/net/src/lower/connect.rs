//! Connections, sensor and motor bindings, and their transfer functions.

// The lowerer's state and helpers are the parent module's.
use super::*;

impl<'a> Lowerer<'a> {
    pub(super) fn connect(&mut self, c: &'a ast::Connection, span: Span, env: u32) {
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

    pub(super) fn sensor_kind_of(&mut self, name: &str) -> Option<SensorKind> {
        if name == crate::CLOCK_SENSOR {
            return Some(SensorKind::Time);
        }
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
    pub(super) fn transfer(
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

    pub(super) fn sense(&mut self, s: &'a ast::SenseBinding, _span: Span, env: u32) {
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
            transfer_span: s.transfer.span,
            kind,
            sensor_span: s.sensor.span,
            tuned,
            ctx,
        });
    }

    pub(super) fn motor(&mut self, m: &'a ast::MotorBinding, span: Span, env: u32) {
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
            transfer_span: m.transfer.as_ref().map(|t| t.span),
            span,
            muscle_span: m.muscle.span,
            tuned,
            ctx,
        });
    }
}
