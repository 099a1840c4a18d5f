//! Names to neurons: a path flattened in its environment, and the neuron it names.

// The lowerer's state and helpers are the parent module's.
use super::*;

impl<'a> Lowerer<'a> {
    /// The flattened name of a path (`prefixed`: relative to the current instance).
    pub(super) fn flatten(&mut self, path: &Path, env: u32, prefixed: bool) -> Option<String> {
        let mut out = String::new();
        self.flatten_into(path, env, prefixed, &mut out)
            .then_some(out)
    }

    /// Writes the flattened name of `path` into `out` (cleared first); `false` after
    /// reporting a bad index.
    pub(super) fn flatten_into(
        &mut self,
        path: &Path,
        env: u32,
        prefixed: bool,
        out: &mut String,
    ) -> bool {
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
    pub(super) fn resolve_neuron(&mut self, path: &Path, env: u32) -> Option<NeuronId> {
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
}
