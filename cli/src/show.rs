//! `graspwell show`: the grasp as an interactive HTML page, and as an SVG (and PNG)
//! picture with three orthographic views, from one [`graspwell::view::Scene`].
//!
//! Every file goes through [`super::output`]: the paths are checked before the scene is
//! computed (never over an input, no directory, a directory that takes a new file), and
//! the scene (every number the page, the picture and the summary print) through the
//! non-finite backstop before anything is written.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::output::{self, Output};
use graspwell::error::{Error, Result, Source};
use graspwell::view::{Geometry, ShowOptions, build_scene, html, plan_file, resolve_mesh, svg};

/// Command-line options of `show`.
pub struct ShowArgs<'a> {
    /// The scenario file (.toml).
    pub scenario: &'a Path,
    /// A plan's JSON (`graspwell plan --out` or `--json`) whose best grasp is shown.
    pub plan: Option<&'a PathBuf>,
    /// Index of the direction whose limit state is shown (None: the smallest margin).
    pub direction: Option<usize>,
    /// Factor on a flexible object's deflection (None: the default of
    /// [`ShowOptions::exaggeration`]).
    pub exaggerate: Option<f64>,
    /// The HTML page (None: `grasp.html`).
    pub out: Option<&'a PathBuf>,
    /// The three-view SVG, if wanted.
    pub svg: Option<&'a PathBuf>,
    /// The three views as PNG, if wanted (needs an SVG converter).
    pub png: Option<&'a PathBuf>,
}

/// Build the scene and write the files; returns the summary for stdout (the shown
/// direction's alpha_max in N and what binds). "wrote F" and the scene's notes go to
/// stderr, as for the other commands.
pub fn show(a: &ShowArgs) -> Result<String> {
    if let Some(f) = a.exaggerate {
        if !(f.is_finite() && (1.0..=1e9).contains(&f)) {
            return Err(Error::input(
                Source::CommandLine,
                "--exaggerate",
                format!("{f}: the factor on the deflection must lie in [1, 1e9]"),
            ));
        }
    }
    let sc = graspwell::io::load_scenario(a.scenario)?;
    // Before the scene is computed, so a bad path costs nothing.
    let mut sources: Vec<&Path> = vec![sc.path.as_path(), &sc.hand.path, &sc.hand.urdf_path];
    if let Some(p) = a.plan {
        sources.push(p);
    }
    let default_out = PathBuf::from("grasp.html");
    let wanted: Vec<(&'static str, &Path)> = [
        ("--out", Some(a.out.unwrap_or(&default_out))),
        ("--svg", a.svg),
        ("--png", a.png),
    ]
    .into_iter()
    .filter_map(|(o, p)| p.map(|p| (o, p.as_path())))
    .collect();
    let outs = prepare_all(&wanted, &sources)?;

    let plan = a.plan.map(|p| plan_file::load_plan(p, &sc)).transpose()?;
    let scene = build_scene(
        &sc,
        plan.as_ref(),
        &ShowOptions {
            direction: a.direction,
            exaggeration: a.exaggerate,
        },
    )?;
    // The mesh files read are inputs too: checked again now that they are known.
    let urdf_dir = sc.hand.urdf_path.parent().unwrap_or(Path::new("."));
    let meshes: Vec<PathBuf> = scene
        .links
        .iter()
        .flat_map(|l| &l.visuals)
        .filter_map(|v| match &v.geometry {
            Geometry::Mesh {
                filename,
                drawn: true,
                ..
            } => resolve_mesh(urdf_dir, filename),
            _ => None,
        })
        .collect();
    if !meshes.is_empty() {
        sources.extend(meshes.iter().map(PathBuf::as_path));
        prepare_all(&wanted, &sources)?;
    }
    let mut input = super::inputs(&[&sc.path]);
    if let Some(p) = a.plan {
        let _ = write!(input, ", {}", p.display());
    }
    output::check_finite(&scene, &input)?;

    let page = html::render(&scene)?;
    let svg_text = svg::render(&scene);
    // outs is in the order of `wanted`: the page, then the SVG and the PNG if asked.
    let mut outs = outs.iter();
    let mut files: Vec<(&Output, Vec<u8>)> = Vec::with_capacity(3);
    files.extend(outs.next().map(|o| (o, page.into_bytes())));
    if a.svg.is_some() {
        files.extend(outs.next().map(|o| (o, svg_text.as_bytes().to_vec())));
    }
    if a.png.is_some() {
        if let Some(o) = outs.next() {
            files.push((o, to_png(&svg_text, o)?));
        }
    }
    for (o, bytes) in &files {
        o.write(bytes)?;
        output::note(format_args!("wrote {}", o.path().display()));
    }
    for n in &scene.notes {
        output::note(format_args!("note: {n}"));
    }
    let mut s = String::new();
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
    Ok(s)
}

/// [`output::prepare`] each wanted file, and refuse two options naming one file.
fn prepare_all(wanted: &[(&'static str, &Path)], sources: &[&Path]) -> Result<Vec<Output>> {
    let outs = wanted
        .iter()
        .map(|(o, p)| output::prepare(o, p, sources))
        .collect::<Result<Vec<_>>>()?;
    for (i, a) in outs.iter().enumerate() {
        for b in &outs[i + 1..] {
            output::distinct(a, b)?;
        }
    }
    Ok(outs)
}

/// Convert the SVG to PNG bytes with rsvg-convert (librsvg) or ImageMagick, whichever is
/// installed (a picture is not worth a rasteriser of our own), in a temporary folder;
/// `png` is the `--png` file the bytes are for, named in errors.
fn to_png(svg_text: &str, png: &Output) -> Result<Vec<u8>> {
    let io = |m: String| Error::Io {
        file: png.path().to_path_buf(),
        message: m,
    };
    let dir =
        tempfile::tempdir().map_err(|e| io(format!("cannot make a temporary folder: {e}")))?;
    let tmp_svg = dir.path().join("grasp.svg");
    let tmp_png = dir.path().join("grasp.png");
    std::fs::write(&tmp_svg, svg_text)
        .map_err(|e| io(format!("cannot write a temporary SVG: {e}")))?;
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
    for (tool, args) in &tools {
        if let Ok(o) = std::process::Command::new(tool).args(args).output() {
            if o.status.success() {
                if let Ok(bytes) = std::fs::read(&tmp_png) {
                    return Ok(bytes);
                }
            }
        }
    }
    Err(io(
        "cannot make a PNG: no SVG converter found (rsvg-convert, from Debian's librsvg2-bin, or ImageMagick's magick); write the SVG with --svg instead".into(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The backstop sees every number of the scene: the alpha_max printed on stdout and
    /// those the page and the picture draw, nested in options and arrays.
    #[test]
    fn a_non_finite_number_in_the_scene_is_refused_naming_its_field() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/paper_table1.toml");
        let sc = graspwell::io::load_scenario(&path).unwrap();
        let scene = build_scene(&sc, None, &ShowOptions::default()).unwrap();
        assert!(output::check_finite(&scene, "t").is_ok());
        let refused = |s: &graspwell::view::Scene| match output::check_finite(s, "t") {
            Err(Error::NonFinite { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        let mut s = scene.clone();
        s.direction.as_mut().unwrap().alpha_max = f64::NAN;
        assert_eq!(refused(&s), "direction.alpha_max");
        let mut s = scene.clone();
        s.contacts[1].f_w_limit.as_mut().unwrap()[2] = f64::INFINITY;
        assert_eq!(refused(&s), "contacts[1].f_w_limit[2]");
        let mut s = scene;
        s.object.deformed_axis[3][0] = f64::NEG_INFINITY;
        assert_eq!(refused(&s), "object.deformed_axis[3][0]");
    }
}
