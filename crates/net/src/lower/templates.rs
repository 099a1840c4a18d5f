//! Stage 4, connections and bindings: resolved after every neuron exists, and repeated
//! from a template where a module's instances make the same neurons.

// The lowerer's state and helpers are the parent module's.
use super::*;

impl<'a> Lowerer<'a> {
    /// Resolves one queued run: from its module's template when this instance made the
    /// same neurons as the one the template was recorded in, else item by item (recording
    /// a template in the first instance of a module).
    pub(super) fn resolve_run(&mut self, items: &'a [Item], env: u32) {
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
    pub(super) fn resolve_items(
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
    pub(super) fn same_instance(
        &mut self,
        env: u32,
        base: u32,
        end: u32,
        first: (u32, u32, usize),
    ) -> bool {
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
    pub(super) fn apply_template(&mut self, key: &(usize, usize, u32), base: u32, env: u32) {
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
}
