//! Stage 3: what an item would expand to, counted before anything is made.

// The lowerer's state and helpers are the parent module's.
use super::*;

impl<'a> Lowerer<'a> {
    pub(super) fn item_size(&mut self, item: &'a Item, stack: &mut Vec<&'a str>) -> Size {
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
}
