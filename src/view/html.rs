//! The interactive page of a [`Scene`]: one self-contained HTML file (no server, no
//! network) holding the Scene as JSON, three.js (bundled, `assets/README.md`) and
//! graspwell's viewer script, which builds the 3-D scene from the JSON.

use super::Scene;
use crate::error::{Error, Result};

/// three.js 0.187.0 with OrbitControls, as one minified script (global `THREE`).
const THREE: &str = include_str!("assets/three-bundle.min.js");
/// three.js's licence, carried into the page beside the code it covers.
const THREE_LICENSE: &str = include_str!("assets/LICENSE-three");
/// graspwell's viewer.
const VIEWER: &str = include_str!("assets/viewer.js");

/// `v` with `digits` significant digits, without a trailing exponent for everyday
/// magnitudes (for legends: 19.39, 0.002, 1.5e10).
pub fn sig(v: f64, digits: usize) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let e = v.abs().log10().floor() as i32;
    if !(-4..6).contains(&e) {
        return format!("{:.*e}", digits.saturating_sub(1), v);
    }
    let decimals = (digits as i32 - 1 - e).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// JSON inside a `<script>` element must neither close it (`</script`) nor open an
/// HTML comment (`<!--`, which changes how the browser looks for the end): every `<`
/// becomes `\u003c`, the same character to JSON.parse (a `<` in JSON is always
/// inside a string, where that escape is valid).
fn script_safe(json: &str) -> String {
    json.replace('<', "\\u003c")
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The HTML page of the scene.
pub fn render(scene: &Scene) -> Result<String> {
    let json = serde_json::to_string(scene)
        .map_err(|e| Error::Internal(format!("cannot serialize the scene: {e}")))?;
    let license = THREE_LICENSE.replace("*/", "* /");
    Ok(format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>graspwell show: {title}</title>
<style>
html, body {{ margin: 0; height: 100%; overflow: hidden; font-family: sans-serif; background: #f4f4f2; }}
#view {{ position: absolute; left: 0; top: 0; right: 360px; bottom: 0; }}
#legend {{ position: absolute; right: 0; top: 0; width: 344px; bottom: 0; overflow: auto; padding: 8px; font-size: 13px; background: #fff; border-left: 1px solid #ccc; }}
#legend h1 {{ font-size: 15px; margin: 4px 0 8px; }}
#legend table {{ border-collapse: collapse; width: 100%; }}
#legend td {{ padding: 1px 3px; vertical-align: top; }}
.key {{ display: inline-block; width: 22px; height: 4px; margin-right: 6px; vertical-align: middle; }}
.sel {{ font-weight: bold; }}
</style>
</head>
<body>
<div id="view"></div>
<div id="legend"><h1>{title}</h1><noscript>This page needs JavaScript to draw the grasp.</noscript></div>
<div id="graspwell-status" data-state="loading" hidden></div>
<script>
// Errors anywhere on the page are recorded for the browser test (and shown).
window.graspwellErrors = [];
window.addEventListener('error', function (e) {{ window.graspwellErrors.push(String(e.message)); }});
(function () {{
  var orig = console.error;
  console.error = function () {{
    window.graspwellErrors.push(Array.prototype.join.call(arguments, ' '));
    orig.apply(console, arguments);
  }};
}})();
</script>
<script id="scene-data" type="application/json">{json}</script>
<script>/* three.js, https://threejs.org, bundled with its OrbitControls:
{license}*/
{three}</script>
<script>
{viewer}</script>
<script>
(function () {{
  // After every script: what failed, for the browser test.
  var st = document.getElementById('graspwell-status');
  st.dataset.errors = window.graspwellErrors.length;
  st.dataset.errorText = window.graspwellErrors.join(' | ');
}})();
</script>
</body>
</html>
"#,
        title = esc(&scene.title),
        json = script_safe(&json),
        license = license,
        three = THREE,
        viewer = VIEWER,
    ))
}

#[cfg(test)]
mod tests {
    use super::{THREE, VIEWER, script_safe, sig};

    #[test]
    fn embedded_scripts_cannot_close_their_script_element() {
        // They are embedded as they are: a `</script` inside would end the element.
        for s in [THREE, VIEWER] {
            assert!(!s.to_ascii_lowercase().contains("</script"));
        }
    }

    #[test]
    fn json_in_the_page_holds_no_angle_bracket_and_parses_back_to_the_same_text() {
        let name = "a </script><!--<script> b";
        let json = serde_json::to_string(&serde_json::json!({ "name": name })).unwrap();
        let safe = script_safe(&json);
        assert!(!safe.contains('<'), "{safe}");
        let back: serde_json::Value = serde_json::from_str(&safe).unwrap();
        assert_eq!(back["name"], name);
    }

    #[test]
    fn sig_rounds_to_significant_digits() {
        assert_eq!(sig(19.391234, 4), "19.39");
        assert_eq!(sig(0.002, 3), "0.002");
        assert_eq!(sig(1.5e10, 3), "1.50e10");
        assert_eq!(sig(200.0, 3), "200");
    }
}
