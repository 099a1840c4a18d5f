//! "Did you mean" suggestions.

/// The closest candidate to `name`, if one is close enough to be a likely typo.
/// Ties go to the alphabetically first candidate, so the suggestion is deterministic.
pub fn suggest<'c>(name: &str, candidates: impl Iterator<Item = &'c str>) -> Option<&'c str> {
    let mut best: Option<(f64, &str)> = None;
    for c in candidates {
        if c == name {
            continue;
        }
        let score = strsim::jaro_winkler(name, c);
        let lev = strsim::levenshtein(name, c);
        // Close in edits, or sharing most of its letters in order.
        let limit = (name.chars().count().max(c.chars().count()) / 3).max(1);
        if lev > limit && score < 0.88 {
            continue;
        }
        match best {
            Some((s, b)) if s > score || (s == score && b <= c) => {}
            _ => best = Some((score, c)),
        }
    }
    best.map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::suggest;

    #[test]
    fn suggests_close_names_only() {
        let names = ["lif_base", "motoneuron", "inh", "exc"];
        assert_eq!(suggest("lif_bsae", names.iter().copied()), Some("lif_base"));
        assert_eq!(
            suggest("motoneuorn", names.iter().copied()),
            Some("motoneuron")
        );
        assert_eq!(suggest("zzzzzz", names.iter().copied()), None);
        assert_eq!(suggest("inb", names.iter().copied()), Some("inh"));
    }
}
