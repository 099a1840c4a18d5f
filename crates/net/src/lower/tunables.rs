//! Stage 5 and the `tune(...)` values met on the way: tunables, their uses, their paths.

// The lowerer's state and helpers are the parent module's.
use super::*;

impl<'a> Lowerer<'a> {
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

    pub(super) fn tune_use(&mut self, id: TuneId, u: TuneUse) {
        if let Some(t) = self.net.tunables.get_mut(id.0 as usize) {
            t.uses.push(u);
        }
    }

    /// Paths from uses (the smallest, so reordering the source keeps it), then sorted by
    /// path; tunables nothing uses are dropped.
    pub(super) fn finish_tunables(&mut self) {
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
}
