//! Comments as the lexer sees them, for the formatter's guarantee that it loses none: the
//! printer keeps comments where the AST has trivia for them, and `spinal fmt` compares the
//! comments of its output with those of its input before it writes anything.

use std::collections::BTreeMap;

/// One comment: its byte range in the text and its text (trailing blanks trimmed).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Comment {
    /// Byte offset of the `//` or `/*`.
    pub start: usize,
    /// Byte offset just past the comment.
    pub end: usize,
    /// The comment as written.
    pub text: String,
}

/// Every comment in `text`, in order; `//` inside a string is not a comment. An unterminated
/// block comment runs to the end (the parser reports it).
#[must_use]
pub fn comments(text: &str) -> Vec<Comment> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'/' if b.get(i + 1) == Some(&b'/') => {
                let start = i;
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
                out.push(Comment {
                    start,
                    end: i,
                    text: text[start..i].trim_end().to_string(),
                });
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                let start = i;
                i = text[i + 2..].find("*/").map_or(b.len(), |o| i + 2 + o + 2);
                out.push(Comment {
                    start,
                    end: i,
                    text: text[start..i].to_string(),
                });
            }
            b'"' => {
                i += 1;
                while i < b.len() && b[i] != b'"' && b[i] != b'\n' {
                    i += if b[i] == b'\\' { 2 } else { 1 };
                }
                i += 1;
            }
            _ => i += 1,
        }
    }
    out
}

/// The comments of `original` that `formatted` does not have (as many times as written).
#[must_use]
pub fn dropped(original: &str, formatted: &str) -> Vec<Comment> {
    let mut kept: BTreeMap<String, usize> = BTreeMap::new();
    for c in comments(formatted) {
        *kept.entry(c.text).or_default() += 1;
    }
    let mut lost = Vec::new();
    for c in comments(original) {
        match kept.get_mut(&c.text) {
            Some(n) if *n > 0 => *n -= 1,
            _ => lost.push(c),
        }
    }
    lost
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_line_and_block_comments_but_not_strings() {
        let t = "include \"a//b.snn\" // one\n/* two */ x // three  \n";
        let c: Vec<String> = comments(t).into_iter().map(|c| c.text).collect();
        assert_eq!(c, ["// one", "/* two */", "// three"]);
    }

    #[test]
    fn dropped_counts_repeats() {
        let lost = dropped("// a\n// a\n// b\n", "// a\n// b\n");
        assert_eq!(lost.len(), 1);
        assert_eq!(lost[0].text, "// a");
        assert_eq!(lost[0].start, 5);
        assert!(dropped("// a /* not */\n", "// a /* not */\n").is_empty());
    }
}
