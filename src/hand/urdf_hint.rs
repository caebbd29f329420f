//! Where a malformed URDF goes wrong, for people.
//!
//! urdf-rs reports XML and number errors without a position ("Elements not properly
//! nested", "invalid float literal"), and it re-serialises the document before parsing,
//! so its offsets would not match the file anyway. When it refuses a file, this scanner
//! reads the text once more and points at the first line it can blame: a tag closed out
//! of order or never closed, or a numeric attribute that is not a number. It is a hint,
//! not a parser: it returns `None` when it finds nothing.

/// Attributes whose values are lists of numbers in URDF.
const NUMERIC: [&str; 20] = [
    "xyz",
    "rpy",
    "lower",
    "upper",
    "effort",
    "velocity",
    "multiplier",
    "offset",
    "value",
    "radius",
    "length",
    "size",
    "scale",
    "ixx",
    "ixy",
    "ixz",
    "iyy",
    "iyz",
    "izz",
    "damping",
];

/// Deepest element nesting accepted in a URDF. Real URDFs nest 4 to 8 deep
/// (`robot` > `link` > `visual` > `geometry` > `mesh`, a few more in `gazebo`
/// extensions); the XML reader behind urdf-rs builds and drops its element tree by
/// recursion, so a hostile file nested 50,000 deep would overflow the stack.
pub(crate) const MAX_DEPTH: usize = 100;

/// Line numbers of byte offsets visited in increasing order, counting each newline
/// once: asking for every tag's line from the start of the text would make a scan of
/// a large file quadratic.
struct Lines<'a> {
    text: &'a str,
    at: usize,
    line: usize,
}

impl<'a> Lines<'a> {
    fn new(text: &'a str) -> Self {
        Lines {
            text,
            at: 0,
            line: 1,
        }
    }

    /// The line of byte `byte`, which must not precede the previous call's.
    fn of(&mut self, byte: usize) -> usize {
        debug_assert!(byte >= self.at);
        self.line += self.text.as_bytes()[self.at..byte]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        self.at = byte;
        self.line
    }
}

/// One step of the scan: an element tag, or the end of what can be scanned.
enum Step<'a> {
    /// `<name ...>` or `<name .../>`: the name, the attribute text, whether it closes
    /// itself, and where the scan goes on.
    Open(&'a str, &'a str, bool, usize),
    /// `</name>`, and where the scan goes on.
    Close(&'a str, usize),
    /// A comment, CDATA section, processing instruction or declaration, skipped.
    Skip(usize),
    /// A comment, CDATA section, processing instruction or declaration never closed,
    /// as the message to show.
    Unclosed(String),
    /// A tag with no '>' before the next '<' or the end of the text.
    OpenTag,
}

/// The tag starting at byte `start` of `text` (where a '<' is).
fn step(text: &str, start: usize) -> Step<'_> {
    let rest = &text[start..];
    let skip = [
        ("<!--", "-->"),
        ("<![CDATA[", "]]>"),
        ("<?", "?>"),
        ("<!", ">"),
    ]
    .iter()
    .find(|(open, _)| rest.starts_with(open));
    if let Some((_, close)) = skip {
        return match rest.find(close) {
            Some(e) => Step::Skip(start + e + close.len()),
            None => Step::Unclosed(format!("'{}' is never closed", &rest[..2])),
        };
    }
    let Some(end) = tag_end(rest) else {
        return Step::OpenTag;
    };
    let tag = &rest[1..end];
    let next = start + end + 1;
    if let Some(name) = tag.strip_prefix('/') {
        return Step::Close(name.trim(), next);
    }
    let self_closing = tag.ends_with('/');
    let body = tag.trim_end_matches('/');
    let name_len = body.find(char::is_whitespace).unwrap_or(body.len());
    Step::Open(&body[..name_len], &body[name_len..], self_closing, next)
}

/// Refuse a URDF `text` nested deeper than [`MAX_DEPTH`], as "line N: what", before
/// any XML parser sees it. One pass; a tag the scan cannot read is stepped over (the
/// scan goes on at the next '<'), so a malformed tag cannot hide deep nesting after it.
pub(crate) fn too_deep(text: &str) -> Option<String> {
    let mut lines = Lines::new(text);
    let mut depth = 0usize;
    let mut pos = 0;
    while let Some(off) = text[pos..].find('<') {
        let start = pos + off;
        pos = match step(text, start) {
            Step::Open(name, _, self_closing, next) => {
                if !self_closing {
                    depth += 1;
                    if depth > MAX_DEPTH {
                        return Some(format!(
                            "line {}: <{name}> is nested {depth} elements deep; a URDF may nest at most {MAX_DEPTH}",
                            lines.of(start)
                        ));
                    }
                }
                next
            }
            Step::Close(_, next) => {
                depth = depth.saturating_sub(1);
                next
            }
            Step::Skip(next) => next,
            // Whatever follows an unclosed comment is comment to a parser too.
            Step::Unclosed(_) => return None,
            Step::OpenTag => start + 1,
        };
    }
    None
}

/// The first problem found in the URDF `text`, as "line N: what". One pass over the
/// text: linear in its size.
pub(crate) fn diagnose(text: &str) -> Option<String> {
    let mut lines = Lines::new(text);
    let mut stack: Vec<(&str, usize)> = Vec::new();
    let mut pos = 0;
    while let Some(off) = text[pos..].find('<') {
        let start = pos + off;
        match step(text, start) {
            Step::Skip(next) => pos = next,
            Step::Unclosed(what) => return Some(format!("line {}: {what}", lines.of(start))),
            Step::OpenTag => {
                return Some(format!(
                    "line {}: tag is never closed with '>'",
                    lines.of(start)
                ));
            }
            Step::Close(name, next) => {
                pos = next;
                match stack.pop() {
                    Some((open, _)) if open == name => {}
                    Some((open, at)) => {
                        return Some(format!(
                            "line {}: </{name}> closes <{open}>, opened at line {at}; elements must nest",
                            lines.of(start)
                        ));
                    }
                    None => {
                        return Some(format!(
                            "line {}: </{name}> closes nothing",
                            lines.of(start)
                        ));
                    }
                }
            }
            Step::Open(name, attrs, self_closing, next) => {
                pos = next;
                if let Some(msg) = bad_number(name, attrs) {
                    return Some(format!("line {}: {msg}", lines.of(start)));
                }
                if !self_closing {
                    stack.push((name, lines.of(start)));
                }
            }
        }
    }
    stack
        .pop()
        .map(|(name, at)| format!("line {at}: <{name}> is never closed"))
}

/// Index of the '>' ending the tag that starts `s`, outside quoted attribute values.
fn tag_end(s: &str) -> Option<usize> {
    let mut quote = None;
    for (i, c) in s.char_indices().skip(1) {
        match (quote, c) {
            (None, '"' | '\'') => quote = Some(c),
            (Some(q), _) if c == q => quote = None,
            (None, '>') => return Some(i),
            (None, '<') => return None,
            _ => {}
        }
    }
    None
}

/// A numeric attribute of element `elem` (attributes text `attrs`) that does not parse.
fn bad_number(elem: &str, attrs: &str) -> Option<String> {
    let mut rest = attrs;
    while let Some(eq) = rest.find('=') {
        let key = rest[..eq].trim();
        let after = rest[eq + 1..].trim_start();
        let q = after.chars().next()?;
        if q != '"' && q != '\'' {
            return None;
        }
        let close = after[1..].find(q)?;
        let value = &after[1..1 + close];
        rest = &after[close + 2..];
        if NUMERIC.contains(&key) {
            if let Some(w) = value.split_whitespace().find(|w| w.parse::<f64>().is_err()) {
                return Some(format!("<{elem} {key}=\"{value}\">: '{w}' is not a number"));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::{MAX_DEPTH, diagnose, too_deep};

    #[test]
    fn nesting_is_bounded_and_counted_past_comments_and_bad_tags() {
        let nest = |n: usize| format!("{}{}", "<a>\n".repeat(n), "</a>".repeat(n));
        assert_eq!(too_deep(&nest(MAX_DEPTH)), None);
        let d = too_deep(&nest(MAX_DEPTH + 1)).unwrap();
        assert!(
            d.starts_with(&format!("line {}: <a>", MAX_DEPTH + 1))
                && d.contains(&format!("{} elements deep", MAX_DEPTH + 1)),
            "{d}"
        );
        // Self-closing tags, comments and quoted '>' open nothing.
        let flat = "<r x=\"a>b\"><!-- <a><a> --><b/><b/></r>".repeat(500);
        assert_eq!(too_deep(&flat), None);
        // A tag with no '>' before the next '<' does not stop the count.
        let hidden = format!("<r><x {}</r>", nest(MAX_DEPTH + 5));
        assert!(too_deep(&hidden).is_some());
    }

    #[test]
    fn finds_nesting_and_number_errors() {
        let ok = "<?xml version=\"1.0\"?>\n<!-- a <b> -->\n<robot name=\"r\">\n<link name=\"a\"/>\n</robot>\n";
        assert_eq!(diagnose(ok), None);
        let nest = "<robot name=\"r\">\n<link name=\"a\">\n</robot>\n";
        let d = diagnose(nest).unwrap();
        assert!(
            d.starts_with("line 3:") && d.contains("opened at line 2"),
            "{d}"
        );
        let open = "<robot name=\"r\">\n<link name=\"a\"/>\n";
        assert!(diagnose(open).unwrap().starts_with("line 1: <robot>"));
        let num = "<robot name=\"r\">\n<joint name=\"j\">\n<limit lower=\"0\" upper=\"one\"/>\n</joint>\n</robot>";
        let d = diagnose(num).unwrap();
        assert!(d.starts_with("line 3:") && d.contains("'one'"), "{d}");
        // Names are not numbers even when the attribute is called "name".
        assert_eq!(diagnose("<robot name=\"1 x\"></robot>"), None);
    }

    /// No false alarms on real hands (skipped when the shared robots are absent).
    #[test]
    fn real_urdfs_are_clean() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/robots");
        let Ok(entries) = std::fs::read_dir(&dir) else {
            eprintln!("skipping: {} is absent", dir.display());
            return;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.extension().is_some_and(|x| x == "urdf") {
                let text = std::fs::read_to_string(&p).unwrap();
                assert_eq!(diagnose(&text), None, "{}", p.display());
            }
        }
    }
}
