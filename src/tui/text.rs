//! Text for panels: wrapping that keeps indentation, so a line broken in
//! a narrow panel still reads as one item.

/// `text` broken into rows of at most `width` characters, at spaces
/// where it can; its leading spaces are kept, and continuation rows are
/// indented two more.
pub fn wrap(text: &str, width: usize) -> Vec<String> {
    let width = width.max(4);
    let lead = text.len() - text.trim_start_matches(' ').len();
    let indent = " ".repeat(lead);
    let mut out = Vec::new();
    let mut cur = indent.clone();
    for word in text[lead..].split(' ') {
        let fresh = cur.trim().is_empty();
        let need = cur.chars().count() + usize::from(!fresh) + word.chars().count();
        if need > width && !fresh {
            out.push(std::mem::take(&mut cur));
            cur = format!("{indent}  ");
        }
        if !cur.trim().is_empty() {
            cur.push(' ');
        }
        cur.push_str(word);
        while cur.chars().count() > width {
            let head: String = cur.chars().take(width).collect();
            cur = format!("{indent}  {}", cur.chars().skip(width).collect::<String>());
            out.push(head);
        }
    }
    if !cur.trim().is_empty() || out.is_empty() {
        out.push(cur);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::wrap;

    #[test]
    fn wraps_at_spaces_and_splits_long_words() {
        assert_eq!(wrap("a bb ccc", 5), vec!["a bb", "  ccc"]);
        assert_eq!(wrap("abcdefghij", 4), vec!["abcd", "  ef", "  gh", "  ij"]);
        assert_eq!(wrap("", 5), vec![""]);
        assert_eq!(wrap("  x yy zz", 6), vec!["  x yy", "    zz"]);
    }
}
