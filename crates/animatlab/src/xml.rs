//! A thin, bounded layer over `roxmltree`: parsing with limits, element paths, positions,
//! and typed reads of child values that fail with an error naming the element.
//!
//! Limits: the text is refused above [`crate::ImportOptions::max_bytes`] before parsing,
//! DTDs (and so entity expansion) are refused by the parser, and the element nesting depth
//! is checked iteratively after parsing, so no later walk can overflow the stack.

use std::cell::RefCell;

use roxmltree::{Document, Node, ParsingOptions};

use crate::error::{ErrorKind, ImportError};

/// Parses `text` as XML within the given limits.
pub(crate) fn parse(
    text: &str,
    max_bytes: usize,
    max_depth: usize,
) -> Result<Document<'_>, ImportError> {
    if text.len() > max_bytes {
        return Err(ImportError::new(
            ErrorKind::TooLarge,
            format!(
                "the file is {} bytes; the import limit is {} bytes",
                text.len(),
                max_bytes
            ),
        ));
    }
    prescan_depth(text, max_depth)?;
    let options = ParsingOptions {
        allow_dtd: false,
        ..ParsingOptions::default()
    };
    let doc = Document::parse_with_options(text, options).map_err(|e| {
        let pos = e.pos();
        let (kind, message) = match e {
            roxmltree::Error::DtdDetected => (
                ErrorKind::Limit,
                "a DTD is not allowed in an AnimatLab file (entity expansion is refused)"
                    .to_string(),
            ),
            roxmltree::Error::EntityReferenceLoop(_) => (
                ErrorKind::Limit,
                "entity references nest too deeply".to_string(),
            ),
            other => (ErrorKind::Malformed, format!("malformed XML: {other}")),
        };
        let mut err = ImportError::new(kind, message);
        err.line = pos.row;
        err.column = pos.col;
        err
    })?;
    check_depth(&doc, max_depth)?;
    Ok(doc)
}

/// Fails when start tags nest deeper than `max_depth`, scanning the text before the parser
/// sees it (the parser recurses per level, so very deep input must not reach it). Comments,
/// CDATA sections, processing instructions and declarations are skipped; quoted attribute
/// values may hold `>`. The count can only err high on malformed input, which the parser
/// rejects anyway.
fn prescan_depth(text: &str, max_depth: usize) -> Result<(), ImportError> {
    let b = text.as_bytes();
    let mut depth = 0usize;
    let mut i = 0;
    let skip_to = |from: usize, end: &[u8]| -> usize {
        b[from..]
            .windows(end.len())
            .position(|w| w == end)
            .map_or(b.len(), |p| from + p + end.len())
    };
    while let Some(off) = b[i..].iter().position(|&c| c == b'<') {
        let at = i + off;
        let rest = &b[at..];
        if rest.starts_with(b"<!--") {
            i = skip_to(at + 4, b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_to(at + 9, b"]]>");
        } else if rest.starts_with(b"<?") {
            i = skip_to(at + 2, b"?>");
        } else if rest.starts_with(b"<!") {
            i = skip_to(at + 2, b">");
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i = skip_to(at + 2, b">");
        } else {
            // A start tag: find its end outside quotes; `/>` closes it at once.
            let mut j = at + 1;
            let mut quote: Option<u8> = None;
            while j < b.len() {
                match (quote, b[j]) {
                    (None, b'"' | b'\'') => quote = Some(b[j]),
                    (Some(q), c) if c == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                j += 1;
            }
            let self_closing = j > at + 1 && b.get(j - 1) == Some(&b'/');
            if !self_closing {
                depth += 1;
                if depth > max_depth {
                    let line = text[..at].matches('\n').count() as u32 + 1;
                    let col = text[..at].rfind('\n').map_or(at, |n| at - n - 1) as u32 + 1;
                    let mut e = ImportError::new(
                        ErrorKind::Limit,
                        format!("elements nest deeper than {max_depth} levels"),
                    );
                    e.line = line;
                    e.column = col;
                    e.offset = at;
                    return Err(e);
                }
            }
            i = j + 1;
        }
        if i >= b.len() {
            break;
        }
    }
    Ok(())
}

/// Fails when elements nest deeper than `max_depth`. Nodes come in document order, so a
/// parent's depth is known before its children's; no recursion is involved.
fn check_depth(doc: &Document<'_>, max_depth: usize) -> Result<(), ImportError> {
    let mut depth: Vec<u32> = Vec::new();
    for n in doc.root().descendants() {
        let i = n.id().get_usize();
        if depth.len() <= i {
            depth.resize(i + 1, 0);
        }
        let parent = n.parent().map_or(0, |p| depth[p.id().get_usize()]);
        let d = parent + u32::from(n.is_element());
        depth[i] = d;
        if d as usize > max_depth {
            return Err(ImportError::at(
                ErrorKind::Limit,
                format!("elements nest deeper than {max_depth} levels"),
                n,
            ));
        }
    }
    Ok(())
}

thread_local! {
    /// Line starts of the document being read, keyed by its text's address and length.
    /// Reset by [`reset_lines`] at the start of every read, so a key cannot go stale.
    static LINES: RefCell<(usize, usize, Vec<usize>)> = const { RefCell::new((0, 0, Vec::new())) };
}

/// Forgets the line table (called before each read).
pub(crate) fn reset_lines() {
    LINES.with(|c| *c.borrow_mut() = (0, 0, Vec::new()));
}

/// 1-based line and column (in characters) of the start of a node. Lines come from a
/// table built once per document: positions are asked for every imported element.
pub(crate) fn pos(node: Node<'_, '_>) -> (u32, u32) {
    let text = node.document().input_text();
    let off = node.range().start.min(text.len());
    LINES.with(|c| {
        let mut c = c.borrow_mut();
        let key = (text.as_ptr() as usize, text.len());
        if (c.0, c.1) != key || c.2.is_empty() {
            let mut starts = vec![0usize];
            starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
            *c = (key.0, key.1, starts);
        }
        let line = match c.2.binary_search(&off) {
            Ok(i) => i,
            Err(i) => i.saturating_sub(1),
        };
        let start = c.2[line];
        let col = text.get(start..off).map_or(0, |s| s.chars().count());
        (line as u32 + 1, col as u32 + 1)
    })
}

/// The element path of a node, e.g. `Simulation/Environment/Organisms/Organism[2]/Name`.
/// A `[k]` (1-based) is added where the parent has more than one child of that name.
pub(crate) fn path(node: Node<'_, '_>) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut cur = Some(node);
    while let Some(n) = cur {
        if n.is_element() {
            let name = n.tag_name().name();
            let (index, count) = match n.parent() {
                Some(p) => {
                    let mut index = 0;
                    let mut count = 0;
                    for s in p
                        .children()
                        .filter(|s| s.is_element() && s.tag_name().name() == name)
                    {
                        count += 1;
                        if s == n {
                            index = count;
                        }
                    }
                    (index, count)
                }
                None => (1, 1),
            };
            if count > 1 {
                parts.push(format!("{name}[{index}]"));
            } else {
                parts.push(name.to_string());
            }
        }
        cur = n.parent();
    }
    parts.reverse();
    parts.join("/")
}

/// The first child element called `name`.
pub(crate) fn child<'a, 'i>(node: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    node.children()
        .find(|c| c.is_element() && c.tag_name().name() == name)
}

/// All child elements called `name`, in document order.
pub(crate) fn children<'a, 'i: 'a>(
    node: Node<'a, 'i>,
    name: &'a str,
) -> impl Iterator<Item = Node<'a, 'i>> + 'a {
    node.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == name)
}

/// Follows a `/`-separated chain of child names.
pub(crate) fn descend<'a, 'i>(node: Node<'a, 'i>, chain: &str) -> Option<Node<'a, 'i>> {
    chain.split('/').try_fold(node, |n, name| child(n, name))
}

/// The trimmed text of an element (empty for `<X/>`).
pub(crate) fn own_text<'a>(node: Node<'a, '_>) -> &'a str {
    node.text().map_or("", str::trim)
}

/// The child `name`, or an error naming the parent.
pub(crate) fn req<'a, 'i>(node: Node<'a, 'i>, name: &str) -> Result<Node<'a, 'i>, ImportError> {
    child(node, name).ok_or_else(|| {
        ImportError::at(
            ErrorKind::Missing,
            format!("<{}> has no <{name}>", node.tag_name().name()),
            node,
        )
    })
}

/// The trimmed text of child `name` (required).
pub(crate) fn text<'a>(node: Node<'a, '_>, name: &str) -> Result<&'a str, ImportError> {
    req(node, name).map(own_text)
}

/// The trimmed text of child `name`, if present.
pub(crate) fn opt_text<'a>(node: Node<'a, '_>, name: &str) -> Option<&'a str> {
    child(node, name).map(own_text)
}

/// A plain number (AnimatLab writes `1e-008`, `-0.0515`, `5e+010`).
pub(crate) fn number(node: Node<'_, '_>) -> Result<f64, ImportError> {
    let t = own_text(node);
    parse_f64(t).ok_or_else(|| {
        ImportError::at(
            ErrorKind::BadValue,
            format!("<{}> is not a number: {t:?}", node.tag_name().name()),
            node,
        )
    })
}

/// Parses a finite number.
pub(crate) fn parse_f64(t: &str) -> Option<f64> {
    t.trim().parse::<f64>().ok().filter(|v| v.is_finite())
}

/// The number in child `name` (required).
pub(crate) fn num(node: Node<'_, '_>, name: &str) -> Result<f64, ImportError> {
    number(req(node, name)?)
}

/// The number in child `name`, `None` when the child is absent.
pub(crate) fn opt_num(node: Node<'_, '_>, name: &str) -> Result<Option<f64>, ImportError> {
    child(node, name).map(number).transpose()
}

/// A `True`/`False` element.
pub(crate) fn boolean(node: Node<'_, '_>) -> Result<bool, ImportError> {
    let t = own_text(node);
    if t.eq_ignore_ascii_case("true") || t == "1" {
        Ok(true)
    } else if t.eq_ignore_ascii_case("false") || t == "0" {
        Ok(false)
    } else {
        Err(ImportError::at(
            ErrorKind::BadValue,
            format!("<{}> is not True or False: {t:?}", node.tag_name().name()),
            node,
        ))
    }
}

/// The boolean in child `name` (required).
pub(crate) fn flag(node: Node<'_, '_>, name: &str) -> Result<bool, ImportError> {
    boolean(req(node, name)?)
}

/// The boolean in child `name`, or `default` when the child is absent.
pub(crate) fn flag_or(node: Node<'_, '_>, name: &str, default: bool) -> Result<bool, ImportError> {
    child(node, name).map_or(Ok(default), boolean)
}

/// The power of ten of a ScaledNumber `Scale` name (`ScaledNumber.vb`'s enum).
pub(crate) fn scale_exponent(name: &str) -> Option<i32> {
    Some(match name {
        "Tera" => 12,
        "Giga" => 9,
        "Mega" => 6,
        "Kilo" => 3,
        "None" => 0,
        "centi" => -2,
        "milli" => -3,
        "micro" => -6,
        "nano" => -9,
        "pico" => -12,
        "femto" => -15,
        _ => return None,
    })
}

/// The multiplier for a power of ten. A table, not `powi`, so that a value read as
/// `Value="-60" Scale="milli"` and one read as `-60` mV give the same bits.
pub(crate) fn ten_to(exp: i32) -> f64 {
    match exp {
        12 => 1e12,
        9 => 1e9,
        6 => 1e6,
        3 => 1e3,
        0 => 1.0,
        -2 => 1e-2,
        -3 => 1e-3,
        -6 => 1e-6,
        -9 => 1e-9,
        -12 => 1e-12,
        -15 => 1e-15,
        other => 10f64.powi(other),
    }
}

/// A ScaledNumber element `<X Value=".." Scale=".." Actual=".."/>`: `Value · 10^Scale`.
/// The GUI reloads from Value and Scale, so this does too; an unknown Scale is an error.
pub(crate) fn scaled_value(node: Node<'_, '_>) -> Result<f64, ImportError> {
    let name = node.tag_name().name();
    let Some(value) = node.attribute("Value") else {
        return Err(ImportError::at(
            ErrorKind::BadValue,
            format!("<{name}> is not a scaled number (it has no Value attribute)"),
            node,
        ));
    };
    let Some(v) = parse_f64(value) else {
        return Err(ImportError::at(
            ErrorKind::BadValue,
            format!("<{name}> Value is not a number: {value:?}"),
            node,
        ));
    };
    let scale = node.attribute("Scale").unwrap_or("None");
    let Some(exp) = scale_exponent(scale) else {
        return Err(ImportError::at(
            ErrorKind::UnknownScale,
            format!(
                "<{name}> has an unknown unit scale {scale:?} (known: Tera Giga Mega Kilo None centi milli micro nano pico femto)"
            ),
            node,
        ));
    };
    Ok(v * ten_to(exp))
}

/// The ScaledNumber in child `name` (required).
pub(crate) fn scaled(node: Node<'_, '_>, name: &str) -> Result<f64, ImportError> {
    scaled_value(req(node, name)?)
}

/// The ScaledNumber in child `name`, `None` when the child is absent.
pub(crate) fn opt_scaled(node: Node<'_, '_>, name: &str) -> Result<Option<f64>, ImportError> {
    child(node, name).map(scaled_value).transpose()
}
