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

/// The first problem found in the URDF `text`, as "line N: what".
pub(crate) fn diagnose(text: &str) -> Option<String> {
    let mut stack: Vec<(String, usize)> = Vec::new();
    let mut pos = 0;
    while let Some(off) = text[pos..].find('<') {
        let start = pos + off;
        let line = line_of(text, start);
        let rest = &text[start..];
        // Skip what is not an element tag.
        let skip = [
            ("<!--", "-->"),
            ("<![CDATA[", "]]>"),
            ("<?", "?>"),
            ("<!", ">"),
        ]
        .iter()
        .find(|(open, _)| rest.starts_with(open));
        if let Some((_, close)) = skip {
            match rest.find(close) {
                Some(e) => {
                    pos = start + e + close.len();
                    continue;
                }
                None => return Some(format!("line {line}: '{}' is never closed", &rest[..2])),
            }
        }
        let Some(end) = tag_end(rest) else {
            return Some(format!("line {line}: tag is never closed with '>'"));
        };
        let tag = &rest[1..end];
        pos = start + end + 1;
        if let Some(name) = tag.strip_prefix('/') {
            let name = name.trim();
            match stack.pop() {
                Some((open, _)) if open == name => {}
                Some((open, at)) => {
                    return Some(format!(
                        "line {line}: </{name}> closes <{open}>, opened at line {at}; elements must nest"
                    ));
                }
                None => return Some(format!("line {line}: </{name}> closes nothing")),
            }
            continue;
        }
        let self_closing = tag.ends_with('/');
        let body = tag.trim_end_matches('/');
        let name: String = body.chars().take_while(|c| !c.is_whitespace()).collect();
        if let Some(msg) = bad_number(&name, &body[name.len()..]) {
            return Some(format!("line {line}: {msg}"));
        }
        if !self_closing {
            stack.push((name, line));
        }
    }
    stack
        .pop()
        .map(|(name, at)| format!("line {at}: <{name}> is never closed"))
}

fn line_of(text: &str, byte: usize) -> usize {
    text[..byte].matches('\n').count() + 1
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
    use super::diagnose;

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
