//! `graspwell evaluate` (a table like the paper's Table 1) and `graspwell sweep`
//! (alpha_max against a parameter, as CSV and an SVG plot like its Figure 4).

use std::fmt::Write as _;
use std::path::Path;

use graspwell::analysis::{AlphaMax, UNCONTROLLABLE_REMEDY, label, result_label};
use graspwell::error::{Error, Result};
use graspwell::io::Scenario;
use graspwell::study::{SweepParam, Table};

/// One cell: alpha_max (N for unit force directions) and what binds, for people.
fn cell_text(sc: &Scenario, r: &AlphaMax) -> String {
    let what = result_label(r, sc.e_max, &sc.hand.model, &sc.fingers);
    format!("{:.3} ({what})", r.alpha_max)
}

/// The table as text (a row per direction, a column per object variant) or JSON.
pub fn render_table(sc: &Scenario, t: &Table, json: bool) -> Result<String> {
    // The table prints the same numbers as the JSON: check them once, on the JSON.
    let report = graspwell::study::TableReport::new(sc, t);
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
    for (v, g) in t.variants.iter().zip(&t.grasps) {
        out.push_str(&grasp_text(g, v));
    }
    Ok(out)
}

/// Fixed-point with `d` decimals, without a "-0" for round-off around zero.
fn fixed(v: f64, d: usize) -> String {
    let s = format!("{v:.d$}");
    if s.trim_start_matches('-')
        .bytes()
        .all(|b| b == b'0' || b == b'.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

fn vec_text(v: &[f64], d: usize) -> String {
    let parts: Vec<String> = v.iter().map(|x| fixed(*x, d)).collect();
    format!("({})", parts.join(", "))
}

/// The executable grasp as a compact block for people (`docs/output.md` has its JSON):
/// the object pose in W, per joint q at contact, after the preload, the set-point q_ref
/// and the torque, per contact the point, normal and preload force in W.
pub(super) fn grasp_text(g: &graspwell::report::GraspReport, what: &str) -> String {
    let mut s = String::new();
    let p = &g.x_wo;
    let _ = writeln!(
        s,
        "executable grasp ({what}; W = the hand's base): X_WO p = {} m, quaternion (w, x, y, z) = {}",
        vec_text(&p.position, 6),
        vec_text(&p.quaternion_wxyz, 6)
    );
    let w = g
        .joints
        .iter()
        .map(|j| j.name.chars().count())
        .fold("joint".len(), usize::max);
    let _ = writeln!(
        s,
        "  {:w$}  {:>11} {:>11} {:>11} {:>11}  (rad and N m; m and N for prismatic)",
        "joint", "q_contact", "q_preload", "q_ref", "tau"
    );
    for j in &g.joints {
        let _ = writeln!(
            s,
            "  {:w$}  {:>11} {:>11} {:>11} {:>11}",
            j.name,
            fixed(j.q_contact, 6),
            fixed(j.q_preload, 6),
            fixed(j.q_ref, 6),
            fixed(j.tau, 4)
        );
    }
    for (i, c) in g.contacts.iter().enumerate() {
        let _ = writeln!(
            s,
            "  contact {i} ({}): p_WC = {} m, normal {}, force {} N in W",
            c.finger,
            vec_text(&c.p_wc, 6),
            vec_text(&c.normal_wc, 4),
            vec_text(&c.force_w, 4)
        );
    }
    s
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

/// A unit prefix for an axis whose values reach `max_abs`: the factor to divide by and
/// the unit to print (GPa rather than `1.500e10` Pa).
pub fn engineering_unit(max_abs: f64, unit: &str) -> (f64, String) {
    if unit == "-" || unit.is_empty() {
        return (1.0, unit.to_string());
    }
    let (f, p) = if max_abs >= 1e9 {
        (1e9, "G")
    } else if max_abs >= 1e6 {
        (1e6, "M")
    } else if max_abs >= 1e3 {
        (1e3, "k")
    } else if max_abs > 0.0 && max_abs < 1e-3 {
        (1e-6, "u")
    } else if max_abs > 0.0 && max_abs < 1.0 {
        (1e-3, "m")
    } else {
        (1.0, "")
    };
    (f, format!("{p}{unit}"))
}

/// A tick label: at most 4 significant digits, no exponent, no trailing zeros.
pub fn tick_label(v: f64) -> String {
    let a = v.abs();
    let decimals = if a == 0.0 || a >= 1000.0 {
        0
    } else {
        (3 - a.log10().floor() as i32).clamp(0, 6) as usize
    };
    let t = format!("{v:.decimals$}");
    let t = if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    };
    if t == "-0" { "0".into() } else { t }
}

/// Where the binding constraint changes along a sweep, per direction, kept as the sweep
/// streams its points (memory: one label per direction, plus one per change).
///
/// Labels are [`graspwell::analysis::label`] of each point's binding constraint: the CSV's
/// labels without the stored-energy amounts [`result_label`] adds when the preload
/// alone exceeds E_max (those amounts change from point to point while the constraint
/// does not).
#[derive(Debug, Clone, Default)]
pub struct BindingChanges {
    /// Points seen so far.
    points: usize,
    /// Per direction: the label at the last point seen.
    last: Vec<String>,
    /// Per direction: (index of the first point with the new binding, its label).
    changes: Vec<Vec<(usize, String)>>,
}

impl BindingChanges {
    /// Take the next point's limit states (one per direction of `sc`, in order).
    pub fn push(&mut self, sc: &Scenario, results: &[AlphaMax]) {
        if self.points == 0 {
            self.last = vec![String::new(); results.len()];
            self.changes = vec![Vec::new(); results.len()];
        }
        for (k, r) in results.iter().enumerate() {
            let l = label(&r.binding, &sc.hand.model, &sc.fingers);
            if self.points > 0 && l != self.last[k] {
                self.changes[k].push((self.points, l.clone()));
            }
            self.last[k] = l;
        }
        self.points += 1;
    }

    /// Per direction: (index of the first point with the new binding, its label).
    pub fn changes(&self) -> &[Vec<(usize, String)>] {
        &self.changes
    }

    /// The label of direction `k` at the last point (empty before any point).
    pub fn last(&self, k: usize) -> &str {
        self.last.get(k).map_or("", String::as_str)
    }
}

/// Line colours of the sweep plot, one per direction in turn: Tableau 10, whose colours
/// stay apart on white and for most colour-blind readers (plotters' Palette99 starts
/// with a yellow that hardly shows on white).
const LINE_COLOURS: [(u8, u8, u8); 10] = [
    (0x1f, 0x77, 0xb4),
    (0xff, 0x7f, 0x0e),
    (0x2c, 0xa0, 0x2c),
    (0xd6, 0x27, 0x28),
    (0x94, 0x67, 0xbd),
    (0x8c, 0x56, 0x4b),
    (0xe3, 0x77, 0xc2),
    (0x7f, 0x7f, 0x7f),
    (0xbc, 0xbd, 0x22),
    (0x17, 0xbe, 0xcf),
];

/// Directions the sweep plot's legend lists one by one (36 px each beside a 520 px
/// plot); beyond, the last row says how many more there are.
const LEGEND_ROWS: usize = 12;

/// The last-drawn direction j > k whose curve lies within `tol` (N) of direction k's at
/// every value, so that it hides k's (`alpha[i * n + k]`: value i, direction k of n).
pub fn hidden_under(alpha: &[f64], n: usize, k: usize, tol: f64) -> Option<usize> {
    (k + 1..n).rev().find(|&j| {
        alpha
            .chunks_exact(n)
            .all(|row| (row[k] - row[j]).abs() <= tol)
    })
}

/// Plot alpha_max against the parameter, one line per direction, as SVG (the text;
/// `path`, the `--plot` file, names drawing errors): engineering units on the axis, a
/// ring (and the new label) where the binding constraint changes, and the legend beside
/// the plot, where it cannot cover a curve.
///
/// `values` are the parameter's values and `alpha` alpha_max (N for a unit force
/// direction) at each, direction by direction (`alpha[k * n + j]` for value k and
/// direction j of n), and `bindings` where the binding constraint changes: only what is
/// drawn is kept.
pub fn sweep_svg(
    sc: &Scenario,
    param: SweepParam,
    values: &[f64],
    alpha: &[f64],
    bindings: &BindingChanges,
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
    let (xf, xunit) = engineering_unit(x0.abs().max(x1.abs()), param.unit());
    let changes = bindings.changes();
    // Two curves closer than half a pixel everywhere (of the about 400 px of the plot's
    // height) draw as one: the legend says which one hides which.
    let coincide = 0.5 * (yhi - ylo) / 400.0;
    let n_changes: usize = changes.iter().map(|c| c.len()).sum();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
        let (plot, side) = root.split_horizontally(640);
        let file = sc.path.file_name().map_or_else(
            || sc.path.display().to_string(),
            |f| f.to_string_lossy().into_owned(),
        );
        let title = format!("alpha_max vs {} ({file})", param.name());
        let mut chart = ChartBuilder::on(&plot)
            .caption(title, ("sans-serif", 18))
            .margin(15)
            .margin_right(25)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, ylo..yhi)
            .map_err(|e| fail(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc(format!("{} ({xunit})", param.name()))
            .y_desc("alpha_max (N)")
            .x_label_formatter(&|v| tick_label(v / xf))
            .y_label_formatter(&|v| tick_label(*v))
            .draw()
            .map_err(|e| fail(e.to_string()))?;
        let color = |k: usize| {
            let (r, g, b) = LINE_COLOURS[k % LINE_COLOURS.len()];
            RGBColor(r, g, b).to_rgba()
        };
        for k in 0..n {
            let c = color(k);
            let series = values
                .iter()
                .enumerate()
                .map(|(i, &v)| (v, alpha[i * n + k]));
            chart
                .draw_series(LineSeries::new(series, c.stroke_width(2)))
                .map_err(|e| fail(e.to_string()))?;
            for (i, what) in changes.get(k).into_iter().flatten() {
                let pt = (values[*i], alpha[*i * n + k]);
                chart
                    .draw_series(std::iter::once(Circle::new(pt, 5, c.stroke_width(2))))
                    .map_err(|e| fail(e.to_string()))?;
                chart
                    .draw_series(std::iter::once(Text::new(
                        what.clone(),
                        pt,
                        ("sans-serif", 11).into_font().color(&c),
                    )))
                    .map_err(|e| fail(e.to_string()))?;
            }
        }
        // The legend, beside the plot: as many directions as fit, then how many more.
        let font = ("sans-serif", 13).into_font();
        let small = ("sans-serif", 10).into_font().color(&BLACK.mix(0.7));
        let shown = if n <= LEGEND_ROWS { n } else { LEGEND_ROWS - 1 };
        let mut y = 60;
        for (k, d) in sc.directions.iter().enumerate().take(shown) {
            let c = color(k);
            side.draw(&PathElement::new(vec![(5, y), (30, y)], c.stroke_width(2)))
                .map_err(|e| fail(e.to_string()))?;
            let binding = bindings.last(k);
            side.draw(&Text::new(d.name.clone(), (36, y - 7), font.clone()))
                .map_err(|e| fail(e.to_string()))?;
            let under = hidden_under(alpha, n, k, coincide)
                .map(|j| format!("; under {}", sc.directions[j].name))
                .unwrap_or_default();
            side.draw(&Text::new(
                format!("at the end: {binding}{under}"),
                (36, y + 8),
                small.clone(),
            ))
            .map_err(|e| fail(e.to_string()))?;
            y += 36;
        }
        if shown < n {
            side.draw(&Text::new(
                format!("and {} more directions", n - shown),
                (36, y - 7),
                font.clone(),
            ))
            .map_err(|e| fail(e.to_string()))?;
            side.draw(&Text::new(
                format!("(colours repeat every {})", LINE_COLOURS.len()),
                (36, y + 8),
                small.clone(),
            ))
            .map_err(|e| fail(e.to_string()))?;
            y += 36;
        }
        if n_changes > 0 {
            side.draw(&Circle::new((17, y), 5, BLACK.stroke_width(2)))
                .map_err(|e| fail(e.to_string()))?;
            side.draw(&Text::new("binding constraint", (36, y - 7), font.clone()))
                .map_err(|e| fail(e.to_string()))?;
            side.draw(&Text::new(
                "changes (to the label)",
                (36, y + 8),
                font.clone(),
            ))
            .map_err(|e| fail(e.to_string()))?;
        }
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
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/paper_table1.toml");
        let sc = graspwell::io::load_scenario(&path).unwrap();
        let mut t = graspwell::study::evaluate_table(&sc).unwrap();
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

    #[test]
    fn engineering_units_and_ticks_read_like_a_person_writes_them() {
        assert_eq!(engineering_unit(5e10, "Pa"), (1e9, "GPa".to_string()));
        assert_eq!(engineering_unit(80.0, "N"), (1.0, "N".to_string()));
        assert_eq!(engineering_unit(2.0, "-"), (1.0, "-".to_string()));
        assert_eq!(tick_label(15.0), "15");
        assert_eq!(tick_label(22.66), "22.66");
        assert_eq!(tick_label(0.125), "0.125");
        assert_eq!(tick_label(-0.0), "0");
    }
}
