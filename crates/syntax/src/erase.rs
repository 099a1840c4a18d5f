//! Span erasure, for comparing trees "up to positions" (formatter round trips, importer
//! tests): every [`Span`] in the tree is set to `Span::default()`.

use crate::ast::*;
use crate::source::Span;

/// Returns a copy of `ast` with every span reset, so that two parses of differently laid
/// out text compare equal when they mean the same.
#[must_use]
pub fn strip_spans(ast: &Ast) -> Ast {
    let mut a = ast.clone();
    a.erase();
    a
}

/// Whether two trees are equal up to spans.
#[must_use]
pub fn same_modulo_spans(a: &Ast, b: &Ast) -> bool {
    strip_spans(a) == strip_spans(b)
}

/// Resets all spans in place.
pub trait EraseSpans {
    /// Sets every span inside `self` to `Span::default()`.
    fn erase(&mut self);
}

impl EraseSpans for Span {
    fn erase(&mut self) {
        *self = Span::default();
    }
}

impl<T: EraseSpans> EraseSpans for Vec<T> {
    fn erase(&mut self) {
        for x in self {
            x.erase();
        }
    }
}

impl<T: EraseSpans> EraseSpans for Option<T> {
    fn erase(&mut self) {
        if let Some(x) = self {
            x.erase();
        }
    }
}

impl<T: EraseSpans> EraseSpans for Box<T> {
    fn erase(&mut self) {
        (**self).erase();
    }
}

impl EraseSpans for Ast {
    fn erase(&mut self) {
        self.file = crate::source::FileId::default();
        self.items.erase();
        self.span.erase();
    }
}

impl EraseSpans for Ident {
    fn erase(&mut self) {
        self.span.erase();
    }
}

impl EraseSpans for Item {
    fn erase(&mut self) {
        self.span.erase();
        match &mut self.kind {
            ItemKind::Network(n) => n.erase(),
            ItemKind::Body(b) => {
                b.name.erase();
                b.span.erase();
                if let Some(ms) = &mut b.interface {
                    for m in ms {
                        m.name.erase();
                        m.over.erase();
                        m.span.erase();
                    }
                }
            }
            ItemKind::Sim(s) => {
                s.settings.erase();
                s.span.erase();
            }
            ItemKind::Include(i) => i.path_span.erase(),
            ItemKind::Index(s) => {
                s.name.erase();
                s.elements.erase();
            }
            ItemKind::Params(p) => {
                p.name.erase();
                p.base.erase();
                p.params.erase();
            }
            ItemKind::Synapse(s) => {
                s.name.erase();
                s.base.erase();
                s.params.erase();
            }
            ItemKind::Module(m) => {
                m.name.erase();
                for p in &mut m.params {
                    p.name.erase();
                    p.ty_span.erase();
                    p.default.erase();
                    p.span.erase();
                }
                m.body.erase();
            }
            ItemKind::Instance(i) => {
                i.name.erase();
                i.index.erase();
                i.module.erase();
                i.args.erase();
            }
            ItemKind::Neuron(n) => {
                n.name.erase();
                n.index.erase();
                n.base.erase();
                n.params.erase();
            }
            ItemKind::Connection(c) => {
                c.from.erase();
                c.arrow.span.erase();
                c.to.erase();
                c.synapse.erase();
                c.params.erase();
            }
            ItemKind::For(f) => {
                f.var.erase();
                f.set.erase();
                f.body.erase();
            }
            ItemKind::Sense(s) => {
                s.sensor.erase();
                s.neuron.erase();
                s.transfer.erase();
            }
            ItemKind::Motor(m) => {
                m.neuron.erase();
                m.muscle.erase();
                m.transfer.erase();
            }
        }
    }
}

impl EraseSpans for Block {
    fn erase(&mut self) {
        self.items.erase();
        self.span.erase();
    }
}

impl EraseSpans for Transfer {
    fn erase(&mut self) {
        self.kind_span.erase();
        self.args.erase();
        self.span.erase();
    }
}

impl EraseSpans for Path {
    fn erase(&mut self) {
        for s in &mut self.segments {
            s.name.erase();
            s.index.erase();
            s.span.erase();
        }
        self.span.erase();
    }
}

impl EraseSpans for IndexExpr {
    fn erase(&mut self) {
        match &mut self.kind {
            IndexKind::Var(v) | IndexKind::Literal(v) | IndexKind::Other(v) => v.erase(),
        }
        self.span.erase();
    }
}

impl EraseSpans for Param {
    fn erase(&mut self) {
        self.name.erase();
        self.value.erase();
        self.span.erase();
    }
}

impl EraseSpans for Value {
    fn erase(&mut self) {
        self.span.erase();
        match &mut self.kind {
            ValueKind::Quantity(q) => q.unit_span.erase(),
            ValueKind::Number(_) | ValueKind::Bool(_) => {}
            ValueKind::Ref(r) => r.erase(),
            ValueKind::Tune(t) => {
                t.init.erase();
                t.lo.erase();
                t.hi.erase();
            }
            ValueKind::Stp(s) => {
                s.factor.erase();
                s.tau.erase();
            }
        }
    }
}
