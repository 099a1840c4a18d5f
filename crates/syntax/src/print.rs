//! The canonical formatter: [`Ast`] → text.
//!
//! Layout rules (deterministic, so formatting is idempotent): two-space indentation; one
//! item per line; a `{ … }` parameter list stays on one line, its parameters separated by
//! two spaces, when the line fits in [`WIDTH`] columns, else one parameter per line;
//! numbers and units are printed as written; comments and blank lines come from the
//! items' [`Trivia`](crate::ast::Trivia), so `parse(print(ast))` equals `ast` up to spans.

use crate::ast::*;
use std::fmt::Write as _;

/// The line width the formatter tries to stay within.
pub const WIDTH: usize = 100;
const INDENT: &str = "  ";

/// Formats a whole file. The output ends in a newline.
#[must_use]
pub fn print(ast: &Ast) -> String {
    let mut p = Printer { out: String::new() };
    p.items(&ast.items, 0);
    p.comments(&ast.end_comments, 0);
    p.out
}

struct Printer {
    out: String,
}

impl Printer {
    fn line(&mut self, depth: usize, text: &str) {
        for _ in 0..depth {
            self.out.push_str(INDENT);
        }
        self.out.push_str(text);
        self.out.push('\n');
    }

    fn comments(&mut self, lines: &[String], depth: usize) {
        for l in lines {
            if l.is_empty() {
                self.out.push('\n');
            } else {
                self.line(depth, l);
            }
        }
    }

    fn items(&mut self, items: &[Item], depth: usize) {
        for item in items {
            self.comments(&item.trivia.leading, depth);
            let start = self.out.len();
            self.item(item, depth);
            if let Some(t) = &item.trivia.trailing {
                // Put the comment at the end of the item's last line.
                if self.out.ends_with('\n') && self.out.len() > start {
                    self.out.pop();
                }
                let _ = writeln!(self.out, "  {t}");
            }
        }
    }

    fn item(&mut self, item: &Item, depth: usize) {
        let ind = depth * INDENT.len();
        match &item.kind {
            ItemKind::Network(n) => self.line(depth, &format!("network {}", n.name)),
            ItemKind::Body(b) => match &b.interface {
                None => self.line(depth, &format!("body {}", b.name.name)),
                Some(members) if members.is_empty() => {
                    self.line(depth, &format!("body {} {{}}", b.name.name));
                }
                Some(members) => {
                    self.line(depth, &format!("body {} {{", b.name.name));
                    for m in members {
                        let over = m
                            .over
                            .as_ref()
                            .map(|o| format!("[{}]", o.name))
                            .unwrap_or_default();
                        let text = match m.kind {
                            BodyMemberKind::Sensor(k) => {
                                format!("sensor {}{over} : {}", m.name.name, k.keyword())
                            }
                            BodyMemberKind::Muscle => format!("muscle {}{over}", m.name.name),
                        };
                        self.line(depth + 1, &text);
                    }
                    self.line(depth, "}");
                }
            },
            ItemKind::Sim(s) => self.with_block(depth, "sim".to_string(), &s.settings, true),
            ItemKind::Include(i) => {
                let escaped = i.path.replace('\\', "\\\\").replace('"', "\\\"");
                self.line(depth, &format!("include \"{escaped}\""));
            }
            ItemKind::Index(s) => {
                let els: Vec<&str> = s.elements.iter().map(|e| e.name.as_str()).collect();
                self.line(
                    depth,
                    &format!("index {} = {{ {} }}", s.name.name, els.join(", ")),
                );
            }
            ItemKind::Params(p) => self.with_block(
                depth,
                format!("params {} : {}", p.name.name, p.base.name),
                &p.params,
                false,
            ),
            ItemKind::Synapse(s) => self.with_block(
                depth,
                format!("synapse {} : {}", s.name.name, s.base.name),
                &s.params,
                false,
            ),
            ItemKind::Module(m) => {
                let params: Vec<String> = m
                    .params
                    .iter()
                    .map(|p| match &p.default {
                        Some(d) => format!("{}: {} = {}", p.name.name, p.ty.keyword(), value(d)),
                        None => format!("{}: {}", p.name.name, p.ty.keyword()),
                    })
                    .collect();
                let one_line = format!("module {}({}) {{", m.name.name, params.join(", "));
                if ind + one_line.len() <= WIDTH || params.is_empty() {
                    self.line(depth, &one_line);
                } else {
                    self.line(depth, &format!("module {}(", m.name.name));
                    for p in &params {
                        self.line(depth + 1, &format!("{p},"));
                    }
                    self.line(depth, ") {");
                }
                self.block_body(&m.body, depth);
            }
            ItemKind::Instance(i) => {
                let head = format!(
                    "instance {}{} = {}",
                    i.name.name,
                    index_opt(i.index.as_ref()),
                    i.module.name
                );
                self.call(depth, &head, &i.args);
            }
            ItemKind::Neuron(n) => self.with_block(
                depth,
                format!(
                    "neuron {}{} : {}",
                    n.name.name,
                    index_opt(n.index.as_ref()),
                    n.base.name
                ),
                &n.params,
                false,
            ),
            ItemKind::Connection(c) => self.with_block(
                depth,
                format!(
                    "{} {} {} : {}",
                    path(&c.from),
                    c.arrow.kind.symbol(),
                    path(&c.to),
                    c.synapse.name
                ),
                &c.params,
                false,
            ),
            ItemKind::For(f) => {
                self.line(depth, &format!("for {} in {} {{", f.var.name, f.set.name));
                self.block_body(&f.body, depth);
            }
            ItemKind::Sense(s) => {
                let head = format!(
                    "sense {} -> {} : {}",
                    path(&s.sensor),
                    path(&s.neuron),
                    s.transfer.kind.keyword()
                );
                self.call(depth, &head, &s.transfer.args);
            }
            ItemKind::Motor(m) => {
                let head = format!("motor {} -> {}", path(&m.neuron), path(&m.muscle));
                match &m.transfer {
                    None => self.line(depth, &head),
                    Some(t) => {
                        let head = format!("{head} : {}", t.kind.keyword());
                        self.call(depth, &head, &t.args);
                    }
                }
            }
        }
    }

    /// Items of a `{ … }` body, its end comments and the closing brace (the opening line is
    /// written by the caller).
    fn block_body(&mut self, b: &Block, depth: usize) {
        self.items(&b.items, depth + 1);
        self.comments(&b.end_comments, depth + 1);
        self.line(depth, "}");
    }

    /// `head { a = 1  b = 2 }`; nothing after `head` when there are no parameters, unless
    /// `always` (the braces are required, as for `sim`).
    fn with_block(&mut self, depth: usize, head: String, params: &[Param], always: bool) {
        if params.is_empty() {
            if always {
                self.line(depth, &format!("{head} {{}}"));
            } else {
                self.line(depth, &head);
            }
            return;
        }
        let parts: Vec<String> = params.iter().map(param).collect();
        let one = format!("{head} {{ {} }}", parts.join("  "));
        let quiet = params.iter().all(|p| p.trivia.is_empty());
        if quiet && depth * INDENT.len() + one.len() <= WIDTH {
            self.line(depth, &one);
        } else {
            self.line(depth, &format!("{head} {{"));
            self.params(depth + 1, params, &parts, "");
            self.line(depth, "}");
        }
    }

    /// One parameter per line, each with its comments; `sep` ends each parameter.
    fn params(&mut self, depth: usize, params: &[Param], parts: &[String], sep: &str) {
        for (p, text) in params.iter().zip(parts) {
            self.comments(&p.trivia.leading, depth);
            match &p.trivia.trailing {
                Some(t) => self.line(depth, &format!("{text}{sep}  {t}")),
                None => self.line(depth, &format!("{text}{sep}")),
            }
            self.comments(&p.trivia.after, depth);
        }
    }

    /// `head(a = 1, b = 2)`, broken one argument per line when too long.
    fn call(&mut self, depth: usize, head: &str, args: &[Param]) {
        let parts: Vec<String> = args.iter().map(param).collect();
        let one = format!("{head}({})", parts.join(", "));
        let quiet = args.iter().all(|p| p.trivia.is_empty());
        if (quiet && depth * INDENT.len() + one.len() <= WIDTH) || parts.is_empty() {
            self.line(depth, &one);
        } else {
            self.line(depth, &format!("{head}("));
            self.params(depth + 1, args, &parts, ",");
            self.line(depth, ")");
        }
    }
}

fn param(p: &Param) -> String {
    format!("{} = {}", p.name.name, value(&p.value))
}

/// A value as it is written in source.
#[must_use]
pub fn value(v: &Value) -> String {
    match &v.kind {
        ValueKind::Quantity(q) => format!("{} {}", q.number.text, q.unit),
        ValueKind::Number(n) => n.text.clone(),
        ValueKind::Bool(b) => b.to_string(),
        ValueKind::Ref(r) => r.name.clone(),
        ValueKind::Tune(t) => format!(
            "tune({}, {} .. {})",
            value(&t.init),
            value(&t.lo),
            value(&t.hi)
        ),
        ValueKind::Stp(s) => format!(
            "{}({}, {})",
            s.kind.keyword(),
            value(&s.factor),
            value(&s.tau)
        ),
    }
}

/// A path as it is written in source: `hip[other(s)].ext`.
#[must_use]
pub fn path(p: &Path) -> String {
    let segs: Vec<String> = p
        .segments
        .iter()
        .map(|s| format!("{}{}", s.name.name, index_opt(s.index.as_ref())))
        .collect();
    segs.join(".")
}

fn index_opt(i: Option<&IndexExpr>) -> String {
    match i {
        None => String::new(),
        Some(i) => match &i.kind {
            IndexKind::Var(v) | IndexKind::Literal(v) => format!("[{}]", v.name),
            IndexKind::Other(v) => format!("[other({})]", v.name),
        },
    }
}
