//! Exact JSON for the command-line tests: every number kept as the text the binary
//! printed, so that a comparison checks every bit.

use serde_json::Value;

/// Parse JSON with every number token turned into a JSON string of its text:
/// serde_json's default float parsing may be off by one ulp, and these tests check
/// that the output carries every bit. Read numbers with [`num`]. Two documents written
/// by serde_json (shortest round-trip float form) compare equal this way exactly when
/// all their numbers are equal bit for bit.
pub fn exact_json(json: &str) -> Value {
    serde_json::from_str(&quote_numbers(json)).unwrap_or_else(|e| panic!("not JSON ({e}):\n{json}"))
}

/// JSON text with every number token wrapped in quotes.
pub fn quote_numbers(json: &str) -> String {
    let mut out = String::with_capacity(json.len() + json.len() / 4);
    let (mut in_str, mut escaped, mut in_num) = (false, false, false);
    for c in json.chars() {
        if in_str {
            in_str = escaped || c != '"';
            escaped = !escaped && c == '\\';
        } else if in_num && !matches!(c, '0'..='9' | '-' | '+' | '.' | 'e' | 'E') {
            out.push('"');
            in_num = false;
        } else if !in_num && matches!(c, '0'..='9' | '-') {
            out.push('"');
            in_num = true;
        } else if c == '"' {
            in_str = true;
        }
        out.push(c);
    }
    if in_num {
        out.push('"');
    }
    out
}

/// A number of an [`exact_json`] document, parsed exactly.
pub fn num(v: &Value) -> f64 {
    v.as_str()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("not a number: {v}"))
}
