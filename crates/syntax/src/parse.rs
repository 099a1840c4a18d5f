//! Text → [`Ast`]. The only module that knows pest.
//!
//! Before pest sees the text, a linear pre-scan rejects inputs that are too large, nested
//! too deeply, or have an unterminated comment or string, so that the recursive descent
//! can never exhaust the stack and errors about those are precise. After a successful
//! pest parse the tree is turned into the owned AST; checks that need the tree (unit text,
//! fixed vocabularies, `other()` arguments) are collected as diagnostics, all of them, not
//! just the first.

use crate::ast::*;
use crate::diag::{Code, Diagnostic};
use crate::source::{FileId, Span};
use crate::units::{parse_unit, NamedDim, Quantity};
use pest::error::{ErrorVariant, InputLocation};
use pest::iterators::Pair;
use pest::Parser as _;

/// Largest accepted input, in bytes.
pub const MAX_INPUT_BYTES: usize = 16 * 1024 * 1024;
/// Deepest accepted nesting of brackets (`{`, `(`, `[`).
pub const MAX_NESTING: usize = 64;

#[derive(pest_derive::Parser)]
#[grammar = "../../grammar/spinal.pest"]
struct SnnParser;

/// Parses one file. On failure the diagnostics say what is wrong and where (all spans lie
/// within `text`); the AST is returned only when there is no error.
///
/// # Errors
/// The syntax errors found (at least one).
pub fn parse(file: FileId, text: &str) -> Result<Ast, Vec<Diagnostic>> {
    if let Some(d) = prescan(file, text) {
        return Err(vec![d]);
    }
    let pairs = match SnnParser::parse(Rule::file, text) {
        Ok(p) => p,
        Err(e) => return Err(vec![syntax_error(file, text, &e)]),
    };
    let mut b = Builder {
        file,
        text,
        diags: Vec::new(),
        loop_vars: Vec::new(),
    };
    let Some(root) = pairs.into_iter().next() else {
        return Err(vec![Diagnostic::new(
            Code::SYNTAX,
            Span::new(file, 0, 0),
            "empty parse",
        )]);
    };
    let ast = b.file(root);
    if b.diags.is_empty() {
        Ok(ast)
    } else {
        Err(b.diags)
    }
}

// ---- pre-scan ---------------------------------------------------------------------------

/// Rejects what pest should never see: oversized input, runaway nesting, unterminated
/// comments and strings. Linear in the input, no recursion.
fn prescan(file: FileId, text: &str) -> Option<Diagnostic> {
    if text.len() > MAX_INPUT_BYTES {
        return Some(
            Diagnostic::new(
                Code::INPUT_TOO_LARGE,
                Span::new(file, 0, 0),
                format!(
                    "file is too large ({} bytes; the limit is {} MiB)",
                    text.len(),
                    MAX_INPUT_BYTES / (1024 * 1024)
                ),
            )
            .with_help("split the network into files joined with `include`"),
        );
    }
    let bytes = text.as_bytes();
    let mut depth = 0usize;
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            b'/' if bytes.get(i + 1) == Some(&b'*') => {
                let start = i;
                match text[i + 2..].find("*/") {
                    Some(off) => i += 2 + off + 2,
                    None => {
                        return Some(
                            Diagnostic::new(
                                Code::UNTERMINATED,
                                Span::new(file, start, start + 2),
                                "unterminated block comment",
                            )
                            .with_label("this `/*` has no closing `*/`"),
                        );
                    }
                }
                continue;
            }
            b'"' => {
                let start = i;
                i += 1;
                loop {
                    match bytes.get(i) {
                        Some(b'"') => break,
                        Some(b'\\') => i += 2,
                        Some(b'\n') | None => {
                            return Some(
                                Diagnostic::new(
                                    Code::UNTERMINATED,
                                    Span::new(file, start, start + 1),
                                    "unterminated string",
                                )
                                .with_label("this `\"` has no closing `\"` on the same line"),
                            );
                        }
                        Some(_) => i += 1,
                    }
                }
            }
            b'{' | b'(' | b'[' => {
                depth += 1;
                if depth > MAX_NESTING {
                    return Some(
                        Diagnostic::new(
                            Code::SYNTAX_TOO_DEEP,
                            Span::new(file, i, i + 1),
                            format!("nesting is too deep (more than {MAX_NESTING} levels)"),
                        )
                        .with_label("this bracket"),
                    );
                }
            }
            b'}' | b')' | b']' => depth = depth.saturating_sub(1),
            _ => {}
        }
        i += 1;
    }
    None
}

// ---- pest errors in words -----------------------------------------------------------

/// Words for what a rule stands for, as they appear in "expected …".
fn rule_words(rule: Rule) -> Option<&'static str> {
    Some(match rule {
        Rule::EOI => "end of file",
        Rule::top_item => "a declaration or connection",
        Rule::body_item => {
            "a statement (`neuron`, `instance`, `for`, `sense`, `motor` or a connection)"
        }
        Rule::ident | Rule::reference => "a name",
        Rule::keyword => "a keyword",
        Rule::value => "a value (like `15 nA`, `0.5`, `true`, a name or `tune(…)`)",
        Rule::tune_arg | Rule::stp_arg => "a number or quantity",
        Rule::tune_call => "`tune(…)`",
        Rule::stp_call | Rule::stp_kind => "`depress(…)`, `facilitate(…)` or `facilitate_add(…)`",
        Rule::param => "a parameter (`name = value`)",
        Rule::param_block => "a parameter block `{ … }`",
        Rule::arg_list => "an argument list `( … )`",
        Rule::block => "a block `{ … }`",
        Rule::arrow => "an arrow (`->`, `-|` or `<->`)",
        Rule::sense_arrow => "`->`",
        Rule::excite => "`->`",
        Rule::inhibit => "`-|`",
        Rule::electrical => "`<->`",
        Rule::bad_arrow => return None,
        Rule::transfer => "a transfer function (`linear(…)`, `sigmoid(…)` or `window(…)`)",
        Rule::path | Rule::segment => "a neuron or sensor name",
        Rule::index | Rule::over => "an index `[…]`",
        Rule::other_index => "`other(…)`",
        Rule::string | Rule::string_inner => "a quoted path",
        Rule::number => "a number",
        Rule::quantity => "a quantity (number and unit)",
        Rule::unit | Rule::unit_text | Rule::unit_atom => "a unit",
        Rule::boolean => "`true` or `false`",
        Rule::module_param => "a module parameter (`name: type = default`)",
        Rule::body_iface => "a body interface `{ … }`",
        Rule::sensor_member => "`sensor`",
        Rule::muscle_member => "`muscle`",
        Rule::kw_network => "`network`",
        Rule::kw_body => "`body`",
        Rule::kw_sim => "`sim`",
        Rule::kw_include => "`include`",
        Rule::kw_index => "`index`",
        Rule::kw_params => "`params`",
        Rule::kw_synapse => "`synapse`",
        Rule::kw_module => "`module`",
        Rule::kw_instance => "`instance`",
        Rule::kw_neuron => "`neuron`",
        Rule::kw_for => "`for`",
        Rule::kw_in => "`in`",
        Rule::kw_sense => "`sense`",
        Rule::kw_motor => "`motor`",
        Rule::kw_sensor => "`sensor`",
        Rule::kw_muscle => "`muscle`",
        Rule::kw_tune => "`tune`",
        Rule::kw_other => "`other`",
        _ => return None,
    })
}

/// Joins alternatives: `a`, `a or b`, `a, b or c`.
fn one_of(words: &[String]) -> String {
    match words {
        [] => "something else".to_string(),
        [a] => a.clone(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

/// What stands at `pos`, for "found …".
fn found_at(text: &str, pos: usize) -> String {
    let rest = text.get(pos..).unwrap_or("");
    let Some(first) = rest.chars().next() else {
        return "end of file".to_string();
    };
    if first == '\n' || first == '\r' {
        return "end of line".to_string();
    }
    let word: String = if first.is_alphanumeric() || first == '_' {
        rest.chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == '.')
            .take(40)
            .collect()
    } else {
        rest.chars()
            .take_while(|c| !c.is_alphanumeric() && !c.is_whitespace())
            .take(3)
            .collect()
    };
    format!("`{word}`")
}

fn syntax_error(file: FileId, text: &str, e: &pest::error::Error<Rule>) -> Diagnostic {
    let pos = match e.location {
        InputLocation::Pos(p) => p,
        InputLocation::Span((s, _)) => s,
    }
    .min(text.len());
    let end = text[pos..]
        .chars()
        .next()
        .filter(|c| *c != '\n')
        .map_or(pos, |c| pos + c.len_utf8());
    let span = Span::new(file, pos, end);
    let mut expected: Vec<String> = Vec::new();
    match &e.variant {
        ErrorVariant::ParsingError { positives, .. } => {
            for r in positives {
                if let Some(w) = rule_words(*r) {
                    let w = w.to_string();
                    if !expected.contains(&w) {
                        expected.push(w);
                    }
                }
            }
        }
        ErrorVariant::CustomError { message } => {
            return Diagnostic::new(Code::SYNTAX, span, message.clone());
        }
    }
    // Literal punctuation (`}`, `=`, `:`) is not a rule; pest's detailed attempts know it.
    for tok in literal_tokens(text, pos) {
        if !expected.contains(&tok) {
            expected.push(tok);
        }
    }
    let found = found_at(text, pos);
    let message = if expected.is_empty() {
        format!("unexpected {found}")
    } else {
        format!("expected {}, found {found}", one_of(&expected))
    };
    let mut d = Diagnostic::new(Code::SYNTAX, span, message);
    if let Some(help) = hint(text, pos) {
        d = d.with_help(help);
    }
    d
}

/// Re-parses with pest's detailed error tracking (slower, so only on the error path) and
/// returns the literal tokens that would have been accepted at `pos`.
fn literal_tokens(text: &str, pos: usize) -> Vec<String> {
    pest::set_error_detail(true);
    let res = SnnParser::parse(Rule::file, text);
    pest::set_error_detail(false);
    let Err(e) = res else { return Vec::new() };
    let Some(att) = e.parse_attempts() else {
        return Vec::new();
    };
    if att.max_position != pos {
        return Vec::new();
    }
    let mut out = Vec::new();
    for t in att.expected_tokens() {
        // Displayed tokens: literal text as written; ranges and built-ins contain letters.
        {
            let token = t.to_string();
            // Keyword spellings are already covered by the rule words; keep punctuation.
            let punct = !token.is_empty()
                && token.chars().all(|c| {
                    !c.is_alphanumeric() && !c.is_whitespace() && c != '"' && c != '\u{feff}'
                });
            let useful = punct
                && !["//", "/*", "*/", "-", "+", "^", "*", "/", "\\"].contains(&token.as_str());
            if useful {
                out.push(format!("`{token}`"));
            }
        }
    }
    out.sort();
    out.dedup();
    out
}

/// A help line for mistakes that are easy to recognise from the text at the error.
fn hint(text: &str, pos: usize) -> Option<String> {
    let rest = text.get(pos..).unwrap_or("");
    if rest.starts_with(':') || rest.starts_with('=') {
        return None;
    }
    let word: String = rest
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect();
    let keywords = [
        "network", "body", "sim", "include", "index", "params", "synapse", "module", "instance",
        "neuron", "for", "in", "sense", "motor", "true", "false",
    ];
    if keywords.contains(&word.as_str()) {
        let before = text[..pos].trim_end();
        if before.ends_with("neuron")
            || before.ends_with("instance")
            || before.ends_with(':')
            || before.ends_with("->")
        {
            return Some(format!(
                "`{word}` is a keyword and cannot be used as a name"
            ));
        }
    }
    None
}

// ---- tree → AST ----------------------------------------------------------------------

struct Builder<'t> {
    file: FileId,
    text: &'t str,
    diags: Vec<Diagnostic>,
    /// Loop variables in scope, innermost last.
    loop_vars: Vec<String>,
}

/// One comment found between items: its text and byte range.
struct Gap {
    text: String,
    start: usize,
    end: usize,
}

impl<'t> Builder<'t> {
    fn span(&self, p: &Pair<'_, Rule>) -> Span {
        let s = p.as_span();
        Span::new(self.file, s.start(), s.end())
    }

    fn ident(&self, p: Pair<'_, Rule>) -> Ident {
        Ident::new(p.as_str(), self.span(&p))
    }

    fn file(&mut self, root: Pair<'_, Rule>) -> Ast {
        let span = Span::new(self.file, 0, self.text.len());
        let mut items = Vec::new();
        for p in root.into_inner() {
            if p.as_rule() == Rule::top_item {
                if let Some(inner) = unwrap_item(p) {
                    items.push(self.item(inner));
                }
            }
        }
        let end_comments = self.attach_trivia(&mut items, 0, self.text.len());
        Ast {
            file: self.file,
            items,
            end_comments,
            span,
        }
    }

    /// The span of `p` without the whitespace and comments pest's implicit skipping lets
    /// a rule that ends in an optional part swallow.
    fn tight(&self, p: &Pair<'_, Rule>) -> Span {
        let s = p.as_span();
        Span::new(self.file, s.start(), tight_end(self.text, p))
    }

    fn item(&mut self, p: Pair<'_, Rule>) -> Item {
        let span = self.tight(&p);
        let kind = match p.as_rule() {
            Rule::network_decl => {
                let mut it = p.into_inner().skip(1);
                match it.next() {
                    Some(n) => ItemKind::Network(self.ident(n)),
                    None => ItemKind::Network(Ident::new("", span)),
                }
            }
            Rule::body_decl => ItemKind::Body(self.body_decl(p, span)),
            Rule::sim_decl => {
                let settings = p
                    .into_inner()
                    .find(|q| q.as_rule() == Rule::param_block)
                    .map(|b| self.param_list(b))
                    .unwrap_or_default();
                self.check_sim(&settings);
                ItemKind::Sim(SimDecl { settings, span })
            }
            Rule::include_decl => {
                let s = p.into_inner().find(|q| q.as_rule() == Rule::string);
                let (path, path_span) = match s {
                    Some(s) => (unescape(s.as_str()), self.span(&s)),
                    None => (String::new(), span),
                };
                ItemKind::Include(Include { path, path_span })
            }
            Rule::index_decl => {
                let mut names = p
                    .into_inner()
                    .filter(|q| q.as_rule() == Rule::ident)
                    .map(|q| self.ident(q));
                let name = names.next().unwrap_or_else(|| Ident::new("", span));
                ItemKind::Index(IndexSet {
                    name,
                    elements: names.collect(),
                })
            }
            Rule::params_decl | Rule::synapse_decl => {
                let is_params = p.as_rule() == Rule::params_decl;
                let mut name = None;
                let mut base = None;
                let mut params = Vec::new();
                for q in p.into_inner() {
                    match q.as_rule() {
                        Rule::ident if name.is_none() => name = Some(self.ident(q)),
                        Rule::ident => base = Some(self.ident(q)),
                        Rule::param_block => params = self.param_list(q),
                        _ => {}
                    }
                }
                let name = name.unwrap_or_else(|| Ident::new("", span));
                let base = base.unwrap_or_else(|| Ident::new("", span));
                if is_params {
                    ItemKind::Params(ParamsDecl { name, base, params })
                } else {
                    ItemKind::Synapse(SynapseDecl { name, base, params })
                }
            }
            Rule::module_decl => ItemKind::Module(self.module_decl(p, span)),
            Rule::instance_decl => {
                let mut name = None;
                let mut index = None;
                let mut module = None;
                let mut args = Vec::new();
                for q in p.into_inner() {
                    match q.as_rule() {
                        Rule::ident if name.is_none() => name = Some(self.ident(q)),
                        Rule::ident => module = Some(self.ident(q)),
                        Rule::index => index = self.index(q),
                        Rule::arg_list => args = self.param_list(q),
                        _ => {}
                    }
                }
                ItemKind::Instance(InstanceDecl {
                    name: name.unwrap_or_else(|| Ident::new("", span)),
                    index,
                    module: module.unwrap_or_else(|| Ident::new("", span)),
                    args,
                })
            }
            Rule::neuron_decl => {
                let mut name = None;
                let mut index = None;
                let mut base = None;
                let mut params = Vec::new();
                for q in p.into_inner() {
                    match q.as_rule() {
                        Rule::ident if name.is_none() => name = Some(self.ident(q)),
                        Rule::ident => base = Some(self.ident(q)),
                        Rule::index => index = self.index(q),
                        Rule::param_block => params = self.param_list(q),
                        _ => {}
                    }
                }
                ItemKind::Neuron(NeuronDecl {
                    name: name.unwrap_or_else(|| Ident::new("", span)),
                    index,
                    base: base.unwrap_or_else(|| Ident::new("", span)),
                    params,
                })
            }
            Rule::for_loop => {
                let mut var = None;
                let mut set = None;
                let mut block = None;
                for q in p.into_inner() {
                    match q.as_rule() {
                        Rule::ident if var.is_none() => var = Some(self.ident(q)),
                        Rule::ident => set = Some(self.ident(q)),
                        Rule::block => block = Some(q),
                        _ => {}
                    }
                }
                let var = var.unwrap_or_else(|| Ident::new("", span));
                self.loop_vars.push(var.name.clone());
                let body = match block {
                    Some(b) => self.block(b),
                    None => empty_block(span),
                };
                self.loop_vars.pop();
                ItemKind::For(ForLoop {
                    var,
                    set: set.unwrap_or_else(|| Ident::new("", span)),
                    body,
                })
            }
            Rule::connection => {
                let mut paths = Vec::new();
                let mut arrow = Arrow {
                    kind: ArrowKind::Excite,
                    span,
                };
                let mut synapse = None;
                let mut params = Vec::new();
                for q in p.into_inner() {
                    match q.as_rule() {
                        Rule::path => paths.push(self.path(q)),
                        Rule::arrow => arrow = self.arrow(q),
                        Rule::ident => synapse = Some(self.ident(q)),
                        Rule::param_block => params = self.param_list(q),
                        _ => {}
                    }
                }
                let mut paths = paths.into_iter();
                let from = paths.next().unwrap_or_else(|| empty_path(span));
                let to = paths.next().unwrap_or_else(|| empty_path(span));
                ItemKind::Connection(Connection {
                    from,
                    arrow,
                    to,
                    synapse: synapse.unwrap_or_else(|| Ident::new("", span)),
                    params,
                })
            }
            Rule::sense_decl | Rule::motor_decl => {
                let is_sense = p.as_rule() == Rule::sense_decl;
                let mut paths = Vec::new();
                let mut transfer = None;
                for q in p.into_inner() {
                    match q.as_rule() {
                        Rule::path => paths.push(self.path(q)),
                        Rule::sense_arrow => self.check_sense_arrow(&q),
                        Rule::transfer => transfer = self.transfer(q),
                        _ => {}
                    }
                }
                let mut paths = paths.into_iter();
                let a = paths.next().unwrap_or_else(|| empty_path(span));
                let b = paths.next().unwrap_or_else(|| empty_path(span));
                if is_sense {
                    let transfer = transfer.unwrap_or(Transfer {
                        kind: TransferKind::Linear,
                        kind_span: span,
                        args: Vec::new(),
                        span,
                    });
                    ItemKind::Sense(SenseBinding {
                        sensor: a,
                        neuron: b,
                        transfer,
                    })
                } else {
                    ItemKind::Motor(MotorBinding {
                        neuron: a,
                        muscle: b,
                        transfer,
                    })
                }
            }
            other => {
                // The grammar admits no other item; report rather than panic if it ever does.
                self.diags.push(Diagnostic::new(
                    Code::SYNTAX,
                    span,
                    format!("unexpected {other:?}"),
                ));
                ItemKind::Network(Ident::new("", span))
            }
        };
        Item::new(kind, span)
    }

    fn body_decl(&mut self, p: Pair<'_, Rule>, span: Span) -> BodyDecl {
        let mut name = None;
        let mut interface = None;
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::ident => name = Some(self.ident(q)),
                Rule::body_iface => {
                    let mut members = Vec::new();
                    for m in q.into_inner() {
                        let mspan = self.span(&m);
                        let rule = m.as_rule();
                        let mut idents = Vec::new();
                        let mut over = None;
                        for r in m.into_inner() {
                            match r.as_rule() {
                                Rule::ident => idents.push(self.ident(r)),
                                Rule::over => {
                                    over = r.into_inner().next().map(|i| self.ident(i));
                                }
                                _ => {}
                            }
                        }
                        let mut idents = idents.into_iter();
                        let name = idents.next().unwrap_or_else(|| Ident::new("", mspan));
                        let kind = if rule == Rule::sensor_member {
                            let k = idents.next().unwrap_or_else(|| Ident::new("", mspan));
                            match SensorKind::from_keyword(&k.name) {
                                Some(sk) => BodyMemberKind::Sensor(sk),
                                None => {
                                    self.unknown_word(
                                        &k,
                                        "sensor kind",
                                        &SensorKind::ALL.map(SensorKind::keyword),
                                    );
                                    BodyMemberKind::Sensor(SensorKind::Force)
                                }
                            }
                        } else {
                            BodyMemberKind::Muscle
                        };
                        members.push(BodyMember {
                            kind,
                            name,
                            over,
                            span: mspan,
                        });
                    }
                    interface = Some(members);
                }
                _ => {}
            }
        }
        BodyDecl {
            name: name.unwrap_or_else(|| Ident::new("", span)),
            interface,
            span,
        }
    }

    fn module_decl(&mut self, p: Pair<'_, Rule>, span: Span) -> ModuleDecl {
        let mut name = None;
        let mut params = Vec::new();
        let mut body = None;
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::ident => name = Some(self.ident(q)),
                Rule::module_param => params.push(self.module_param(q)),
                Rule::block => body = Some(self.block(q)),
                _ => {}
            }
        }
        ModuleDecl {
            name: name.unwrap_or_else(|| Ident::new("", span)),
            params,
            body: body.unwrap_or_else(|| empty_block(span)),
        }
    }

    fn module_param(&mut self, p: Pair<'_, Rule>) -> ModuleParam {
        let span = self.span(&p);
        let mut idents = Vec::new();
        let mut default = None;
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::ident => idents.push(self.ident(q)),
                Rule::value => default = Some(self.value(q)),
                _ => {}
            }
        }
        let mut idents = idents.into_iter();
        let name = idents.next().unwrap_or_else(|| Ident::new("", span));
        let ty_ident = idents.next().unwrap_or_else(|| Ident::new("", span));
        let ty = match ParamType::from_keyword(&ty_ident.name) {
            Some(t) => t,
            None => {
                let mut words: Vec<&str> = NamedDim::ALL.iter().map(|d| d.keyword()).collect();
                words.push("bool");
                self.unknown_word(&ty_ident, "parameter type", &words);
                ParamType::Quantity(NamedDim::Dimensionless)
            }
        };
        if let (ParamType::Quantity(dim), Some(v)) = (ty, &default) {
            self.expect_dim(v, dim, &format!("the default of `{}`", name.name));
        }
        ModuleParam {
            name,
            ty,
            ty_span: ty_ident.span,
            default,
            span,
        }
    }

    fn block(&mut self, p: Pair<'_, Rule>) -> Block {
        let span = self.span(&p);
        let mut items = Vec::new();
        for q in p.into_inner() {
            if q.as_rule() == Rule::body_item {
                if let Some(inner) = unwrap_item(q) {
                    items.push(self.item(inner));
                }
            }
        }
        // Inside the braces: after `{`, before `}`.
        let start = span.start as usize + 1;
        let end = (span.end as usize).saturating_sub(1).max(start);
        let end_comments = self.attach_trivia(&mut items, start, end);
        Block {
            items,
            end_comments,
            span,
        }
    }

    /// The parameters of a `{ … }` or `( … )` list, with the comments between them.
    fn param_list(&mut self, p: Pair<'_, Rule>) -> Vec<Param> {
        let span = p.as_span();
        let (start, end) = (span.start() + 1, span.end().saturating_sub(1));
        let mut params: Vec<Param> = p
            .into_inner()
            .filter(|q| q.as_rule() == Rule::param)
            .map(|q| self.param(q))
            .collect();
        let mut cursor = start;
        for i in 0..params.len() {
            let (trailing, leading) =
                self.gap_trivia(cursor, params[i].span.start as usize, i == 0);
            if let (Some(t), Some(prev)) = (trailing, i.checked_sub(1)) {
                params[prev].trivia.trailing = Some(t);
            }
            params[i].trivia.leading = leading;
            cursor = params[i].span.end as usize;
        }
        if let Some(last) = params.last_mut() {
            let (trailing, mut rest) = self.gap_trivia(cursor, end.max(cursor), false);
            if trailing.is_some() {
                last.trivia.trailing = trailing;
            }
            while rest.last().is_some_and(String::is_empty) {
                rest.pop();
            }
            last.trivia.after = rest;
        }
        params
    }

    fn param(&mut self, p: Pair<'_, Rule>) -> Param {
        let span = self.span(&p);
        let mut name = None;
        let mut value = None;
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::ident => name = Some(self.ident(q)),
                Rule::value => value = Some(self.value(q)),
                _ => {}
            }
        }
        Param {
            name: name.unwrap_or_else(|| Ident::new("", span)),
            value: value.unwrap_or_else(|| Value::new(ValueKind::Bool(false), span)),
            span,
            trivia: ParamTrivia::default(),
        }
    }

    /// `value`, `tune_arg` or `stp_arg`: all wrap one alternative.
    fn value(&mut self, p: Pair<'_, Rule>) -> Value {
        let span = self.span(&p);
        match p.into_inner().next() {
            Some(inner) => self.value_inner(inner),
            None => Value::new(ValueKind::Bool(false), span),
        }
    }

    fn value_inner(&mut self, p: Pair<'_, Rule>) -> Value {
        let span = self.span(&p);
        let kind = match p.as_rule() {
            Rule::quantity => {
                let mut it = p.into_inner();
                let number = it.next().map(|n| self.number(&n));
                let unit = it.next();
                match (number, unit) {
                    (Some(number), Some(u)) => {
                        let unit_span = self.span(&u);
                        let unit_text = u.as_str().to_string();
                        let si = match parse_unit(&unit_text) {
                            Ok(unit) => Quantity::new(number.value, unit),
                            Err(err) => {
                                self.diags.push(
                                    Diagnostic::new(Code::UNKNOWN_UNIT, unit_span, err.to_string())
                                        .with_label("not a unit")
                                        .with_help(
                                            "units: V mV uV, A mA uA nA pA, S mS uS nS, F uF nF pF, \
                                             Ohm, s ms us, Hz, N, m cm mm, g kg, rad deg, \
                                             and quotients like nA/N or /mV",
                                        ),
                                );
                                Quantity::dimensionless(number.value)
                            }
                        };
                        ValueKind::Quantity(QuantityLit {
                            number,
                            unit: unit_text,
                            unit_span,
                            si,
                        })
                    }
                    (Some(number), None) => ValueKind::Number(number),
                    _ => ValueKind::Bool(false),
                }
            }
            Rule::number => ValueKind::Number(self.number(&p)),
            Rule::boolean => ValueKind::Bool(p.as_str() == "true"),
            Rule::reference => match p.into_inner().next() {
                Some(i) => ValueKind::Ref(self.ident(i)),
                None => ValueKind::Bool(false),
            },
            Rule::tune_call => {
                let args: Vec<Value> = p
                    .into_inner()
                    .filter(|q| q.as_rule() == Rule::tune_arg)
                    .map(|q| self.value(q))
                    .collect();
                let mut it = args.into_iter();
                let blank = || Value::new(ValueKind::Bool(false), span);
                ValueKind::Tune(Box::new(Tune {
                    init: it.next().unwrap_or_else(blank),
                    lo: it.next().unwrap_or_else(blank),
                    hi: it.next().unwrap_or_else(blank),
                }))
            }
            Rule::stp_call => {
                let mut kind = StpKind::Depress;
                let mut args = Vec::new();
                for q in p.into_inner() {
                    match q.as_rule() {
                        Rule::stp_kind if q.as_str() == "facilitate" => {
                            kind = StpKind::Facilitate;
                        }
                        Rule::stp_kind if q.as_str() == "facilitate_add" => {
                            kind = StpKind::FacilitateAdd;
                        }
                        Rule::stp_arg => args.push(self.value(q)),
                        _ => {}
                    }
                }
                let mut it = args.into_iter();
                let blank = || Value::new(ValueKind::Bool(false), span);
                let factor = it.next().unwrap_or_else(blank);
                let tau = it.next().unwrap_or_else(blank);
                self.expect_dim(
                    &tau,
                    NamedDim::Time,
                    &format!("the recovery time constant of `{}`", kind.keyword()),
                );
                ValueKind::Stp(Box::new(Stp { kind, factor, tau }))
            }
            // tune_arg / stp_arg nest one level.
            Rule::tune_arg | Rule::stp_arg | Rule::value => return self.value(p),
            other => {
                self.diags.push(Diagnostic::new(
                    Code::SYNTAX,
                    span,
                    format!("unexpected {other:?}"),
                ));
                ValueKind::Bool(false)
            }
        };
        Value::new(kind, span)
    }

    fn number(&mut self, p: &Pair<'_, Rule>) -> NumberLit {
        let text = p.as_str();
        let value = match text.parse::<f64>() {
            Ok(v) if v.is_finite() => v,
            _ => {
                self.diags.push(Diagnostic::new(
                    Code::SYNTAX,
                    self.span(p),
                    format!("number `{text}` is out of range"),
                ));
                0.0
            }
        };
        NumberLit {
            value,
            text: text.to_string(),
        }
    }

    /// E0003 where the grammar position fixes the dimension and a bare number was written.
    fn expect_dim(&mut self, v: &Value, dim: NamedDim, what: &str) {
        if dim == NamedDim::Dimensionless {
            return;
        }
        let (number, span) = match &v.kind {
            ValueKind::Number(n) => (n, v.span),
            ValueKind::Tune(t) => {
                for b in [&t.init, &t.lo, &t.hi] {
                    self.expect_dim(b, dim, what);
                }
                return;
            }
            _ => return,
        };
        self.diags.push(
            Diagnostic::new(
                Code::EXPECTED_UNIT,
                span,
                format!("expected a unit: {what} is {}", dim.describe()),
            )
            .with_label("a bare number")
            .with_help(format!(
                "write the unit, e.g. `{} {}`",
                number.text,
                example_unit(dim)
            )),
        );
    }

    fn check_sim(&mut self, settings: &[Param]) {
        for p in settings {
            if p.name.name == "dt" || p.name.name == "duration" {
                let what = format!("`{}`", p.name.name);
                self.expect_dim(&p.value, NamedDim::Time, &what);
            }
        }
    }

    fn check_sense_arrow(&mut self, p: &Pair<'_, Rule>) {
        if let Some(bad) = p
            .clone()
            .into_inner()
            .find(|q| q.as_rule() == Rule::bad_arrow)
        {
            let span = self.span(&bad);
            self.diags.push(
                Diagnostic::new(
                    Code::BAD_ARROW,
                    span,
                    format!("`{}` is not an arrow", bad.as_str()),
                )
                .with_help("bindings use `->`: `sense SENSOR -> NEURON`, `motor NEURON -> MUSCLE`"),
            );
        }
    }

    fn arrow(&mut self, p: Pair<'_, Rule>) -> Arrow {
        let span = self.span(&p);
        let kind = match p
            .into_inner()
            .next()
            .map(|q| (q.as_rule(), q.as_str().to_string()))
        {
            Some((Rule::inhibit, _)) => ArrowKind::Inhibit,
            Some((Rule::electrical, _)) => ArrowKind::Electrical,
            Some((Rule::bad_arrow, text)) => {
                let suggestion = match text.as_str() {
                    "-->" | "->>" | "=>" | "~>" => "did you mean `->` (excitatory)?",
                    "--|" | "|-" | "|->" => "did you mean `-|` (inhibitory)?",
                    "<=>" | "<-" | "<-|" => "did you mean `<->` (electrical)?",
                    _ => "arrows are `->`, `-|` and `<->`",
                };
                self.diags.push(
                    Diagnostic::new(Code::BAD_ARROW, span, format!("`{text}` is not an arrow"))
                        .with_label(suggestion)
                        .with_help(
                            "use `->` (excitatory), `-|` (inhibitory) or `<->` (electrical)",
                        ),
                );
                ArrowKind::Excite
            }
            _ => ArrowKind::Excite,
        };
        Arrow { kind, span }
    }

    fn transfer(&mut self, p: Pair<'_, Rule>) -> Option<Transfer> {
        let span = self.span(&p);
        let mut name = None;
        let mut args = Vec::new();
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::ident => name = Some(self.ident(q)),
                Rule::arg_list => args = self.param_list(q),
                _ => {}
            }
        }
        let name = name?;
        let kind = match TransferKind::from_keyword(&name.name) {
            Some(k) => k,
            None => {
                self.unknown_word(
                    &name,
                    "transfer function",
                    &TransferKind::ALL.map(TransferKind::keyword),
                );
                TransferKind::Linear
            }
        };
        Some(Transfer {
            kind,
            kind_span: name.span,
            args,
            span,
        })
    }

    fn path(&mut self, p: Pair<'_, Rule>) -> Path {
        let mut span = self.span(&p);
        let mut segments = Vec::new();
        for seg in p.into_inner() {
            let mut sspan = self.span(&seg);
            let mut name = None;
            let mut index = None;
            for q in seg.into_inner() {
                // pest's implicit whitespace after the name (looking for an index) belongs
                // to the segment's pair: the segment ends where its last part does.
                sspan.end = q.as_span().end() as u32;
                match q.as_rule() {
                    Rule::ident => name = Some(self.ident(q)),
                    Rule::index => index = self.index(q),
                    _ => {}
                }
            }
            span.end = sspan.end;
            segments.push(Segment {
                name: name.unwrap_or_else(|| Ident::new("", sspan)),
                index,
                span: sspan,
            });
        }
        Path { segments, span }
    }

    fn index(&mut self, p: Pair<'_, Rule>) -> Option<IndexExpr> {
        let outer = self.span(&p);
        // The span of the content, without the brackets.
        let span = Span::new(
            self.file,
            outer.start as usize + 1,
            (outer.end as usize)
                .saturating_sub(1)
                .max(outer.start as usize + 1),
        );
        let inner = p.into_inner().next()?;
        let kind = match inner.as_rule() {
            Rule::other_index => {
                let arg = inner.into_inner().find(|q| q.as_rule() == Rule::ident)?;
                let arg = self.ident(arg);
                if !self.loop_vars.contains(&arg.name) {
                    self.diags.push(
                        Diagnostic::new(
                            Code::OTHER_NEEDS_VAR,
                            arg.span,
                            format!("`other({})` needs a loop variable", arg.name),
                        )
                        .with_label("not a loop variable in scope")
                        .with_help(format!(
                            "inside `for s in Side {{ … }}` write `other(s)`; to name the other \
                             element directly, write it: `[{}]` → the element itself",
                            arg.name
                        )),
                    );
                }
                IndexKind::Other(arg)
            }
            _ => {
                let id = self.ident(inner);
                if self.loop_vars.contains(&id.name) {
                    IndexKind::Var(id)
                } else {
                    IndexKind::Literal(id)
                }
            }
        };
        Some(IndexExpr { kind, span })
    }

    fn unknown_word(&mut self, id: &Ident, what: &str, known: &[&str]) {
        let list: Vec<String> = known.iter().map(|w| format!("`{w}`")).collect();
        self.diags.push(
            Diagnostic::new(
                Code::UNKNOWN_KEYWORD,
                id.span,
                format!("unknown {what} `{}`", id.name),
            )
            .with_help(format!("expected {}", one_of(&list))),
        );
    }

    // ---- trivia -----------------------------------------------------------------------

    /// Distributes the comments and blank lines between `start` and `end` (the inside of a
    /// block, or the whole file) over `items`; returns those after the last item.
    fn attach_trivia(&self, items: &mut [Item], start: usize, end: usize) -> Vec<String> {
        let mut cursor = start;
        for i in 0..items.len() {
            let (trailing, leading) = self.gap_trivia(cursor, items[i].span.start as usize, i == 0);
            if let (Some(t), Some(prev)) = (trailing, i.checked_sub(1)) {
                items[prev].trivia.trailing = Some(t);
            }
            items[i].trivia.leading = leading;
            cursor = items[i].span.end as usize;
        }
        let (trailing, mut rest) = self.gap_trivia(cursor, end, items.is_empty());
        if let (Some(t), Some(last)) = (trailing, items.last_mut()) {
            last.trivia.trailing = Some(t);
        }
        // Blank lines at the very end carry nothing.
        while rest.last().is_some_and(String::is_empty) {
            rest.pop();
        }
        rest
    }

    /// Comments in `[from, to)`: returns (the comment on the line `from` is on, the rest as
    /// leading lines with blank-line markers). When `first`, `from` is a block start and
    /// nothing there is trailing; a blank line at the start is dropped.
    fn gap_trivia(&self, from: usize, to: usize, first: bool) -> (Option<String>, Vec<String>) {
        let gaps = scan_gap(self.text, from, to);
        let mut leading = Vec::new();
        let mut anchor = from;
        let mut trailing = None;
        let mut iter = gaps.into_iter().peekable();
        if !first {
            if let Some(Gap { start, end, text }) = iter.peek() {
                if !self.text[from..*start].contains('\n') {
                    trailing = Some(text.clone());
                    anchor = *end;
                    iter.next();
                }
            }
        }
        for Gap { text, start, end } in iter {
            let newlines = self.text[anchor..start].matches('\n').count();
            if newlines >= 2 && !(first && anchor == from) {
                leading.push(String::new());
            }
            leading.push(text);
            anchor = end;
        }
        let newlines = self.text[anchor..to].matches('\n').count();
        if newlines >= 2 && !(first && anchor == from) {
            leading.push(String::new());
        }
        (trailing, leading)
    }
}

/// The comments in a stretch of text that holds only whitespace and comments.
fn scan_gap(text: &str, from: usize, to: usize) -> Vec<Gap> {
    let mut out = Vec::new();
    let Some(s) = text.get(from..to) else {
        return out;
    };
    let mut i = 0;
    let b = s.as_bytes();
    while i < b.len() {
        if b[i] == b'/' && b.get(i + 1) == Some(&b'/') {
            let start = i;
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
            out.push(Gap {
                text: s[start..i].trim_end().to_string(),
                start: from + start,
                end: from + i,
            });
        } else if b[i] == b'/' && b.get(i + 1) == Some(&b'*') {
            let start = i;
            let end = s[i + 2..].find("*/").map_or(b.len(), |o| i + 2 + o + 2);
            out.push(Gap {
                text: s[start..end].to_string(),
                start: from + start,
                end: from + end,
            });
            i = end;
        } else {
            i += 1;
        }
    }
    out
}

/// End of `p` with trailing trivia removed (recursively through its last child).
fn tight_end(text: &str, p: &Pair<'_, Rule>) -> usize {
    let end = p.as_span().end();
    match p.clone().into_inner().last() {
        Some(last) => {
            let le = tight_end(text, &last);
            if le < end && only_trivia(text.get(le..end).unwrap_or("")) {
                le
            } else {
                end
            }
        }
        None => end,
    }
}

/// Whether `s` holds only whitespace and comments.
fn only_trivia(mut s: &str) -> bool {
    loop {
        s = s.trim_start();
        if s.is_empty() {
            return true;
        }
        if let Some(rest) = s.strip_prefix("//") {
            s = rest.find('\n').map_or("", |i| &rest[i..]);
        } else if let Some(rest) = s.strip_prefix("/*") {
            match rest.find("*/") {
                Some(i) => s = &rest[i + 2..],
                None => return false,
            }
        } else {
            return false;
        }
    }
}

/// The declaration inside `top_item` / `body_item` wrappers.
fn unwrap_item(mut p: Pair<'_, Rule>) -> Option<Pair<'_, Rule>> {
    while matches!(p.as_rule(), Rule::top_item | Rule::body_item) {
        p = p.into_inner().next()?;
    }
    Some(p)
}

fn unescape(quoted: &str) -> String {
    let inner = quoted
        .strip_prefix('"')
        .and_then(|s| s.strip_suffix('"'))
        .unwrap_or(quoted);
    let mut out = String::with_capacity(inner.len());
    let mut chars = inner.chars();
    while let Some(c) = chars.next() {
        if c == '\\' {
            if let Some(n) = chars.next() {
                out.push(n);
            }
        } else {
            out.push(c);
        }
    }
    out
}

fn empty_block(span: Span) -> Block {
    Block {
        items: Vec::new(),
        end_comments: Vec::new(),
        span,
    }
}

fn empty_path(span: Span) -> Path {
    Path {
        segments: Vec::new(),
        span,
    }
}

fn example_unit(dim: NamedDim) -> &'static str {
    match dim {
        NamedDim::Voltage => "mV",
        NamedDim::Current => "nA",
        NamedDim::Conductance => "uS",
        NamedDim::Capacitance => "nF",
        NamedDim::Time => "ms",
        NamedDim::Angle => "deg",
        other => other.si_unit(),
    }
}
