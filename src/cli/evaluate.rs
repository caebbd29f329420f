//! `graspwell evaluate` (a table like the paper's Table 1) and `graspwell sweep`
//! (alpha_max against a parameter, as CSV and an SVG plot like its Figure 4).

use std::fmt::Write as _;
use std::path::Path;

use crate::analysis::{AlphaMax, UNCONTROLLABLE_REMEDY, result_label};
use crate::error::{Error, Result};
use crate::io::Scenario;
use crate::study::{SweepParam, Table};

/// One cell: alpha_max (N for unit force directions) and what binds, for people.
fn cell_text(sc: &Scenario, r: &AlphaMax) -> String {
    let what = result_label(r, sc.e_max, &sc.hand.model, &sc.fingers);
    format!("{:.3} ({what})", r.alpha_max)
}

/// The table as text (a row per direction, a column per object variant) or JSON.
pub fn render_table(sc: &Scenario, t: &Table, json: bool) -> Result<String> {
    // The table prints the same numbers as the JSON: check them once, on the JSON.
    let report = TableJson::new(sc, t);
    super::output::check_finite(&report, &sc.path.display().to_string())?;
    if json {
        return super::to_json(&report);
    }
    let mut out = String::new();
    let mode = if sc.linear {
        "linear mode"
    } else {
        "continuation with geometry updates"
    };
    let _ = writeln!(
        out,
        "{}: alpha_max in N (N m for moment directions), {mode}",
        sc.path.display()
    );
    let _ = writeln!(
        out,
        "squeeze lambda = {} N, hand {}",
        sc.squeeze.lambda, sc.hand.model.name
    );
    // Fingers that followed the preload in the least-squares sense only (fewer than
    // three degrees of freedom at their contact): what they left to the pad.
    for (i, &k) in sc.fingers.iter().enumerate() {
        let u = t.preload_untracked.iter().map(|c| c[i]).fold(0.0, f64::max);
        if u > t.tolerances[0] {
            let _ = writeln!(
                out,
                "preload: finger '{}' (contact {i}) follows the object in the least-squares sense; {u:.3e} m of its pad's compression is left untracked and taken up by the pad (tracking tolerance {:.3e} m)",
                sc.hand.model.fingers[k].name, t.tolerances[1]
            );
        }
    }
    let texts: Vec<Vec<String>> = t
        .cells
        .iter()
        .map(|row| row.iter().map(|c| cell_text(sc, c)).collect())
        .collect();
    let w0 = t
        .directions
        .iter()
        .map(|d| d.len())
        .max()
        .unwrap_or(9)
        .max(9);
    let widths: Vec<usize> = (0..t.variants.len())
        .map(|c| {
            texts
                .iter()
                .map(|r| r[c].len())
                .chain([t.variants[c].len()])
                .max()
                .unwrap_or(10)
        })
        .collect();
    let _ = write!(out, "{:w0$}", "direction");
    for (v, w) in t.variants.iter().zip(&widths) {
        let _ = write!(out, "  {v:w$}");
    }
    out.push('\n');
    for (d, row) in t.directions.iter().zip(&texts) {
        let _ = write!(out, "{d:w0$}");
        for (c, w) in row.iter().zip(&widths) {
            let _ = write!(out, "  {c:w$}");
        }
        out.push('\n');
    }
    if t.cells.iter().flatten().any(|c| c.unresisted.is_some()) {
        let _ = writeln!(out, "{UNCONTROLLABLE_REMEDY}");
    }
    Ok(out)
}

#[derive(serde::Serialize)]
struct TableJson<'a> {
    scenario: String,
    units: &'static str,
    mode: &'static str,
    lambda: f64,
    directions: &'a [String],
    variants: &'a [String],
    /// cells[row][col] with the binding constraint's label added.
    cells: Vec<Vec<CellJson<'a>>>,
    preload_forces: &'a [Vec<[f64; 3]>],
    /// Per column and contact, the pad compression its finger could not follow (m).
    preload_untracked: &'a [Vec<f64>],
    /// Placement (IK) tolerance used (m).
    ik_tolerance: f64,
    /// Preload tracking tolerance used (m).
    track_tolerance: f64,
}

#[derive(serde::Serialize)]
struct CellJson<'a> {
    binding_label: String,
    #[serde(flatten)]
    result: &'a AlphaMax,
}

impl<'a> TableJson<'a> {
    fn new(sc: &Scenario, t: &'a Table) -> Self {
        TableJson {
            scenario: sc.path.display().to_string(),
            units: "SI: alpha_max in N per unit force direction (N m for moments), forces N, q rad, energy and work J",
            mode: if sc.linear { "linear" } else { "continuation" },
            lambda: sc.squeeze.lambda,
            directions: &t.directions,
            variants: &t.variants,
            cells: t
                .cells
                .iter()
                .map(|row| {
                    row.iter()
                        .map(|c| CellJson {
                            binding_label: match c.unresisted {
                                Some(_) => format!(
                                    "{}; {UNCONTROLLABLE_REMEDY}",
                                    result_label(c, sc.e_max, &sc.hand.model, &sc.fingers)
                                ),
                                None => result_label(c, sc.e_max, &sc.hand.model, &sc.fingers),
                            },
                            result: c,
                        })
                        .collect()
                })
                .collect(),
            preload_forces: &t.preload_forces,
            preload_untracked: &t.preload_untracked,
            ik_tolerance: t.tolerances[0],
            track_tolerance: t.tolerances[1],
        }
    }
}

/// The header of the sweep CSV: the parameter with its unit, then per direction its
/// alpha_max and binding columns.
pub fn sweep_csv_header(sc: &Scenario, param: SweepParam) -> String {
    let mut out = String::new();
    let _ = write!(out, "{}_{}", param.name(), param.unit());
    for d in &sc.directions {
        let name = d.name.replace(',', ";");
        let _ = write!(out, ",alpha_max {name},binding {name}");
    }
    out.push('\n');
    out
}

/// One row of the sweep CSV into `out`: the value, then per direction alpha_max and the
/// binding constraint.
pub fn sweep_csv_row(out: &mut String, sc: &Scenario, value: f64, results: &[AlphaMax]) {
    let _ = write!(out, "{value:e}");
    for r in results {
        let _ = write!(
            out,
            ",{:.12e},{}",
            r.alpha_max,
            result_label(r, sc.e_max, &sc.hand.model, &sc.fingers).replace(',', ";")
        );
    }
    out.push('\n');
}

/// Plot alpha_max against the parameter, one line per direction: the SVG text (`path`,
/// the `--plot` file, names drawing errors).
///
/// `values` are the parameter's values and `alpha` alpha_max at each, direction by
/// direction (`alpha[k * n + j]` for value k and direction j of n): only what is drawn
/// is kept.
pub fn sweep_svg(
    sc: &Scenario,
    param: SweepParam,
    values: &[f64],
    alpha: &[f64],
    path: &Path,
) -> Result<String> {
    let n = sc.directions.len();
    use plotters::prelude::*;
    // Drawing into a string has no environment to fail on: a failure is a bug.
    let fail = |e: String| {
        Error::Internal(format!(
            "--plot {}: cannot draw the plot: {e}",
            path.display()
        ))
    };
    let (x0, x1) = (
        values.first().copied().unwrap_or(0.0),
        values.last().copied().unwrap_or(1.0),
    );
    // Fit the axis to the data: the variation with the parameter is the point.
    let all = || alpha.iter().copied();
    let (ymin, ymax) = (
        all().fold(f64::INFINITY, f64::min),
        all().fold(0.0, f64::max),
    );
    let pad = (0.1 * (ymax - ymin)).max(1e-3 * ymax.abs()).max(1e-9);
    let (ylo, yhi) = ((ymin - pad).max(0.0), ymax + pad);
    let (x0, x1) = if x1 > x0 {
        (x0, x1)
    } else {
        (x0 - 0.5, x0 + 0.5)
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
        let title = format!("alpha_max against {} ({})", param.name(), sc.path.display());
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(15)
            .margin_right(45)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, ylo..yhi)
            .map_err(|e| fail(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc(format!("{} ({})", param.name(), param.unit()))
            .y_desc("alpha_max (N)")
            .x_label_formatter(&|v| format!("{v:.3e}"))
            .draw()
            .map_err(|e| fail(e.to_string()))?;
        for (k, d) in sc.directions.iter().enumerate() {
            let color = Palette99::pick(k).to_rgba();
            let series = values
                .iter()
                .enumerate()
                .map(|(i, &v)| (v, alpha[i * n + k]));
            chart
                .draw_series(LineSeries::new(series, color.stroke_width(2)))
                .map_err(|e| fail(e.to_string()))?
                .label(d.name.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| fail(e.to_string()))?;
        root.present().map_err(|e| fail(e.to_string()))?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's Table 1 with one alpha_max made NaN, as a broken evaluator would
    /// leave it: neither the table nor the JSON may print it.
    #[test]
    fn a_nan_in_a_rendered_table_is_refused_naming_the_cell_and_the_scenario() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/paper_table1.toml");
        let sc = crate::io::load_scenario(&path).unwrap();
        let mut t = crate::study::evaluate_table(&sc).unwrap();
        assert!(render_table(&sc, &t, false).is_ok());
        t.cells[2][1].alpha_max = f64::NAN;
        for json in [false, true] {
            match render_table(&sc, &t, json) {
                Err(Error::NonFinite {
                    input,
                    field,
                    value,
                }) => {
                    assert_eq!(input, path.display().to_string());
                    assert_eq!(field, "cells[2][1].alpha_max");
                    assert!(value.is_nan());
                }
                other => panic!("json {json}: {other:?}"),
            }
        }
        t.cells[2][1].alpha_max = 1.0;
        t.cells[0][0].limit.energy = f64::INFINITY;
        let e = render_table(&sc, &t, true).unwrap_err();
        assert!(e.to_string().contains("cells[0][0].limit.energy"), "{e}");
    }
}
