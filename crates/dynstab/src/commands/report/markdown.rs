//! The Markdown subset of docs/conventions.md as HTML, for the report's Conventions section:
//! ATX headings, paragraphs, `- ` bullet lists (continuation lines indented), pipe tables with
//! a `|---|` separator row, fenced code blocks, and inline `code` and **bold**. Everything is
//! HTML-escaped first, so no text of the file can become markup. Anything else is rendered
//! as paragraph text (never dropped); the one file it renders is checked by a test
//! (`commands::report::markdown::tests`).

use super::html::escape;

/// Inline markup of one line, escaped: `code` spans, then **bold** outside them.
fn inline(text: &str) -> String {
    let escaped = escape(text);
    let mut pieces: Vec<&str> = escaped.split('`').collect();
    // An odd number of backticks: the last one is literal.
    let tail = if pieces.len().is_multiple_of(2) {
        pieces.pop()
    } else {
        None
    };
    let mut out = String::with_capacity(escaped.len() + 16);
    for (k, piece) in pieces.iter().enumerate() {
        if k % 2 == 1 {
            out.push_str("<code>");
            out.push_str(piece);
            out.push_str("</code>");
        } else {
            out.push_str(&bold(piece));
        }
    }
    if let Some(t) = tail {
        out.push('`');
        out.push_str(&bold(t));
    }
    out
}

/// `**x**` as `<strong>x</strong>` (an unmatched `**` stays literal).
fn bold(text: &str) -> String {
    let pieces: Vec<&str> = text.split("**").collect();
    if pieces.len() < 3 {
        return text.to_string();
    }
    let mut out = String::new();
    let pairs = (pieces.len() - 1) / 2;
    for (k, piece) in pieces.iter().enumerate() {
        if k > 0 {
            if k <= 2 * pairs {
                out.push_str(if k % 2 == 1 { "<strong>" } else { "</strong>" });
            } else {
                out.push_str("**");
            }
        }
        out.push_str(piece);
    }
    out
}

/// The cells of a table row `| a | b |`.
fn cells(line: &str) -> Vec<&str> {
    let t = line.trim();
    let t = t.strip_prefix('|').unwrap_or(t);
    let t = t.strip_suffix('|').unwrap_or(t);
    t.split('|').map(str::trim).collect()
}

fn is_separator(line: &str) -> bool {
    let t = line.trim();
    t.starts_with('|') && t.chars().all(|c| matches!(c, '|' | '-' | ':' | ' '))
}

/// `markdown` as HTML. A level-1 heading is left out (the section has its own title); level
/// 2 and 3 headings become `h3` and `h4`.
pub fn to_html(markdown: &str) -> String {
    let lines: Vec<&str> = markdown.lines().collect();
    let mut html = String::with_capacity(markdown.len() * 2);
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        let trimmed = line.trim_start();
        if trimmed.is_empty() {
            i += 1;
        } else if trimmed.starts_with("```") {
            html.push_str("<pre>");
            i += 1;
            while i < lines.len() && !lines[i].trim_start().starts_with("```") {
                html.push_str(&escape(lines[i]));
                html.push('\n');
                i += 1;
            }
            html.push_str("</pre>\n");
            i += 1;
        } else if trimmed.starts_with('#') {
            let level = trimmed.chars().take_while(|&c| c == '#').count();
            let text = trimmed[level..].trim();
            if level >= 2 {
                let h = (level + 1).min(6);
                html.push_str(&format!("<h{h}>{}</h{h}>\n", inline(text)));
            }
            i += 1;
        } else if trimmed.starts_with('|') && i + 1 < lines.len() && is_separator(lines[i + 1]) {
            html.push_str("<table class=\"conventions\">\n<tr>");
            for c in cells(line) {
                html.push_str(&format!("<th>{}</th>", inline(c)));
            }
            html.push_str("</tr>\n");
            i += 2;
            while i < lines.len() && lines[i].trim_start().starts_with('|') {
                html.push_str("<tr>");
                for c in cells(lines[i]) {
                    html.push_str(&format!("<td>{}</td>", inline(c)));
                }
                html.push_str("</tr>\n");
                i += 1;
            }
            html.push_str("</table>\n");
        } else if trimmed.starts_with("- ") {
            html.push_str("<ul>\n");
            while i < lines.len() && lines[i].trim_start().starts_with("- ") {
                let mut item = lines[i].trim_start()[2..].trim().to_string();
                i += 1;
                // Continuation lines: indented, not a new item, not blank.
                while i < lines.len()
                    && lines[i].starts_with(' ')
                    && !lines[i].trim().is_empty()
                    && !lines[i].trim_start().starts_with("- ")
                {
                    item.push(' ');
                    item.push_str(lines[i].trim());
                    i += 1;
                }
                html.push_str(&format!("<li>{}</li>\n", inline(&item)));
            }
            html.push_str("</ul>\n");
        } else {
            let mut paragraph = trimmed.trim().to_string();
            i += 1;
            while i < lines.len() {
                let next = lines[i].trim_start();
                if next.is_empty()
                    || next.starts_with('#')
                    || next.starts_with("- ")
                    || next.starts_with('|')
                    || next.starts_with("```")
                {
                    break;
                }
                paragraph.push(' ');
                paragraph.push_str(next.trim());
                i += 1;
            }
            html.push_str(&format!("<p>{}</p>\n", inline(&paragraph)));
        }
    }
    html
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::CONVENTIONS;

    #[test]
    fn the_subset_renders_and_stays_escaped() {
        let md = "# Title\n\n## Signs\n- **Body axes**: x `--speed` <b>\n  more\n- two\n\n\
                  para one\nline two\n\n| a | b |\n|---|---|\n| `x` | y |\n";
        let html = to_html(md);
        assert_eq!(
            html,
            "<h3>Signs</h3>\n<ul>\n<li><strong>Body axes</strong>: x <code>--speed</code> \
             &lt;b&gt; more</li>\n<li>two</li>\n</ul>\n<p>para one line two</p>\n\
             <table class=\"conventions\">\n<tr><th>a</th><th>b</th></tr>\n\
             <tr><td><code>x</code></td><td>y</td></tr>\n</table>\n"
        );
        // Unmatched markers stay literal.
        assert_eq!(inline("a ` b"), "a ` b");
        assert_eq!(inline("2**3"), "2**3");
    }

    #[test]
    fn the_conventions_file_has_no_markdown_left() {
        let html = to_html(CONVENTIONS);
        // Every table of the file is a table; no heading, bold or table row is left raw.
        assert_eq!(
            html.matches("<table").count(),
            CONVENTIONS
                .lines()
                .filter(|l| l.trim_start().starts_with("|---"))
                .count()
        );
        assert!(html.contains("<h3>Axes and angles</h3>"), "{html}");
        for raw in ["**", "\n## ", "\n|", "|---", "\n- "] {
            assert!(!html.contains(raw), "raw {raw:?} left in {html}");
        }
        assert_eq!(html.matches("<ul>").count(), html.matches("</ul>").count());
    }
}
