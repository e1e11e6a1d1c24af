//! Text inside HTML and SVG: the one escaping every page and drawing uses (names come from
//! input files, so any of them may hold markup characters).

/// `text` with the HTML/XML special characters escaped (`&`, `<`, `>`, `"`, `'`), safe in
/// element text and in double- or single-quoted attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_markup_character_is_escaped_and_the_rest_kept() {
        assert_eq!(
            super::escape("a<b>&\"c\"'d' δ"),
            "a&lt;b&gt;&amp;&quot;c&quot;&#39;d&#39; δ"
        );
    }
}
