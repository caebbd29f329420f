//! `graspwell show`: the grasp as an interactive HTML page, and as an SVG (and PNG)
//! picture with three orthographic views, from one [`crate::view::Scene`].

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result, Source};
use crate::view::{ShowOptions, build_scene, html, plan_file, svg};

/// Command-line options of `show`.
pub struct ShowArgs<'a> {
    pub scenario: &'a Path,
    pub plan: Option<&'a PathBuf>,
    pub direction: Option<usize>,
    pub exaggerate: Option<f64>,
    pub out: Option<&'a PathBuf>,
    pub svg: Option<&'a PathBuf>,
    pub png: Option<&'a PathBuf>,
}

/// Build the scene and write the files; returns the summary for stdout.
pub fn show(a: &ShowArgs) -> Result<String> {
    if let Some(f) = a.exaggerate {
        if !(f.is_finite() && f >= 1.0 && f <= 1e9) {
            return Err(Error::input(
                Source::CommandLine,
                "--exaggerate",
                format!("{f}: the factor on the deflection must lie in [1, 1e9]"),
            ));
        }
    }
    let sc = crate::io::load_scenario(a.scenario)?;
    let plan = a.plan.map(|p| plan_file::load_plan(p, &sc)).transpose()?;
    let scene = build_scene(
        &sc,
        plan.as_ref(),
        &ShowOptions {
            direction: a.direction,
            exaggeration: a.exaggerate,
        },
    )?;
    let default_out = PathBuf::from("grasp.html");
    let out = a.out.unwrap_or(&default_out);
    super::evaluate::write_atomic(out, &html::render(&scene)?)?;
    let mut s = String::new();
    let _ = writeln!(s, "wrote {}", out.display());
    let svg_text = svg::render(&scene);
    if let Some(p) = a.svg {
        super::evaluate::write_atomic(p, &svg_text)?;
        let _ = writeln!(s, "wrote {}", p.display());
    }
    if let Some(p) = a.png {
        to_png(&svg_text, p)?;
        let _ = writeln!(s, "wrote {}", p.display());
    }
    match &scene.direction {
        Some(d) => {
            let _ = writeln!(
                s,
                "direction {} '{}': alpha_max = {} N, limited by {}",
                d.index, d.name, d.alpha_max, d.binding.label
            );
        }
        None => {
            let _ = writeln!(s, "no disturbance direction: the preload only");
        }
    }
    for n in &scene.notes {
        let _ = writeln!(s, "note: {n}");
    }
    Ok(s)
}

/// Convert the SVG to PNG with rsvg-convert (librsvg) or ImageMagick, whichever is
/// installed; a picture is not worth a rasteriser of our own.
fn to_png(svg_text: &str, png: &Path) -> Result<()> {
    let io = |m: String| Error::Io {
        file: png.to_path_buf(),
        message: m,
    };
    let dir = png
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = png
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "grasp.png".into());
    let tmp_svg = dir.join(format!(".{name}.{}.svg", std::process::id()));
    let tmp_png = dir.join(format!(".{name}.{}.png", std::process::id()));
    std::fs::write(&tmp_svg, svg_text).map_err(|e| io(format!("cannot write: {e}")))?;
    let tools: [(&str, Vec<std::ffi::OsString>); 2] = [
        (
            "rsvg-convert",
            vec![
                "-b".into(),
                "white".into(),
                "-o".into(),
                tmp_png.clone().into(),
                tmp_svg.clone().into(),
            ],
        ),
        (
            "magick",
            vec![tmp_svg.clone().into(), tmp_png.clone().into()],
        ),
    ];
    let mut done = false;
    for (tool, args) in &tools {
        match std::process::Command::new(tool).args(args).output() {
            Ok(o) if o.status.success() && tmp_png.exists() => {
                done = true;
                break;
            }
            _ => continue,
        }
    }
    let _ = std::fs::remove_file(&tmp_svg);
    if !done {
        let _ = std::fs::remove_file(&tmp_png);
        return Err(io(
            "cannot make a PNG: no SVG converter found (rsvg-convert, from Debian's librsvg2-bin, or ImageMagick's magick); write the SVG with --svg instead".into(),
        ));
    }
    std::fs::rename(&tmp_png, png).map_err(|e| io(format!("cannot write: {e}")))
}
