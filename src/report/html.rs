//! `report.html`: one self-contained page (inline SVG and CSS, no script, nothing fetched),
//! readable offline. The walk animation is the body's own SVG (SMIL), inlined like the
//! figures.

use super::svg::esc;
use serde_json::Value;
use std::fmt::Write as _;

/// A figure of the page: a caption and an SVG document.
#[derive(Clone, Copy, Debug)]
pub struct Figure<'a> {
    /// Caption shown above the figure.
    pub caption: &'a str,
    /// An SVG document (an XML prolog, if any, is dropped when it is inlined).
    pub svg: &'a str,
}

/// What the page shows.
#[derive(Clone, Copy, Debug)]
pub struct ReportPage<'a> {
    /// Page title (e.g. the network file's name).
    pub title: &'a str,
    /// A line under the title (e.g. the command that produced it).
    pub subtitle: &'a str,
    /// The run's summary; objects are flattened into `a.b` rows, in key order.
    pub summary: &'a Value,
    /// An animation of the walk (an SVG document), if there is one.
    pub animation: Option<&'a str>,
    /// The figures, in order.
    pub figures: &'a [Figure<'a>],
}

const STYLE: &str = "body{font-family:Helvetica,Arial,sans-serif;margin:24px auto;max-width:960px;\
color:#222}h1{font-size:22px;margin-bottom:4px}p.sub{color:#666;margin-top:0}\
table{border-collapse:collapse;margin:12px 0}td,th{border:1px solid #ccc;padding:3px 10px;\
text-align:left;font-size:13px}td.v{text-align:right;font-family:monospace}\
figure{margin:24px 0}figcaption{font-weight:bold;margin-bottom:6px}svg{max-width:100%;height:auto}";

/// Renders the page.
#[must_use]
pub fn report_html(page: &ReportPage<'_>) -> String {
    let mut out = String::with_capacity(64 * 1024);
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n\
         <title>{t}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{t}</h1>\n\
         <p class=\"sub\">{s}</p>\n",
        t = esc(page.title),
        s = esc(page.subtitle),
    );
    out.push_str("<h2>Summary</h2>\n<table>\n<tr><th>quantity</th><th>value</th></tr>\n");
    let mut rows = Vec::new();
    flatten("", page.summary, &mut rows);
    for (k, v) in rows {
        let _ = writeln!(
            out,
            "<tr><td>{}</td><td class=\"v\">{}</td></tr>",
            esc(&k),
            esc(&v)
        );
    }
    out.push_str("</table>\n");
    if let Some(anim) = page.animation {
        out.push_str("<figure>\n<figcaption>The walk</figcaption>\n");
        out.push_str(strip_prolog(anim));
        out.push_str("\n</figure>\n");
    }
    for f in page.figures {
        let _ = writeln!(out, "<figure>\n<figcaption>{}</figcaption>", esc(f.caption));
        out.push_str(strip_prolog(f.svg));
        out.push_str("\n</figure>\n");
    }
    out.push_str("</body>\n</html>\n");
    out
}

/// Flattens a JSON value into `(dotted key, shown value)` rows in key order.
fn flatten(prefix: &str, v: &Value, rows: &mut Vec<(String, String)>) {
    match v {
        Value::Object(map) => {
            // Sorted here so the page's order never depends on how the map was built.
            let mut keys: Vec<&String> = map.keys().collect();
            keys.sort();
            for k in keys {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&key, &map[k], rows);
            }
        }
        Value::Array(items) if items.iter().all(|i| !i.is_object() && !i.is_array()) => {
            let shown: Vec<String> = items.iter().map(show).collect();
            rows.push((prefix.to_owned(), shown.join(", ")));
        }
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                flatten(&format!("{prefix}[{i}]"), item, rows);
            }
        }
        other => rows.push((prefix.to_owned(), show(other))),
    }
}

/// A scalar as shown in the table: numbers with at most 4 decimals.
fn show(v: &Value) -> String {
    match v {
        Value::Null => "–".to_owned(),
        Value::Bool(b) => b.to_string(),
        Value::String(s) => s.clone(),
        Value::Number(n) => match (n.as_i64(), n.as_u64(), n.as_f64()) {
            (Some(i), _, _) => i.to_string(),
            (_, Some(u), _) => u.to_string(),
            (_, _, Some(f)) => {
                let s = format!("{f:.4}");
                let s = s.trim_end_matches('0').trim_end_matches('.');
                if s == "-0" {
                    "0".to_owned()
                } else {
                    s.to_owned()
                }
            }
            _ => n.to_string(),
        },
        other => other.to_string(),
    }
}

/// Drops an XML prolog (`<?xml …?>`) and doctype before the root element.
fn strip_prolog(svg: &str) -> &str {
    match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    }
}
