//! The static picture of a [`Scene`]: three orthographic views (front x-z, side y-z,
//! top x-y, all of W) with the same elements as the HTML page, as SVG for reports.
//! Convex primitives (boxes, cylinders, spheres, cones) are drawn as the convex hull
//! of their projected outline points, back to front (painter's order), at one scale
//! for the three views so that lengths compare.
//!
//! Here: the colours, the page's layout and [`render`], which fits the three views at
//! one scale and writes the SVG. What is drawn, as items in W, is in `items.rs`; the
//! three views, and the 2-D convex hull a primitive's outline is drawn as, in
//! `views.rs`; the legend's lines in `legend.rs`.

mod items;
mod legend;
mod views;

use std::fmt::Write as _;

use nalgebra::Vector3;

use super::Scene;
use items::{Item, depth, extent_points, items};
use legend::legend;
use views::{hull, views};

/// Colours, shared in meaning with the HTML page: forces at the end of the preload.
pub const PRELOAD: &str = "#1f5fbf";
/// Forces at the limit state.
pub const LIMIT: &str = "#d62728";
/// The disturbance direction.
pub const DIRECTION: &str = "#2a9d2a";
/// The binding contact.
pub const BINDING: &str = "#ff7f0e";
/// A flexible object's deflected axis (exaggerated).
pub const DEFORMED: &str = "#8e44ad";

const PANEL: f64 = 400.0;
const MARGIN: f64 = 24.0;
const LINE_H: f64 = 19.0;

/// Escape text for SVG.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The SVG text of the scene.
pub fn render(scene: &Scene) -> String {
    let all = items(scene);
    let vs = views();
    // One scale for the three views: the tightest fit.
    let mut boxes = Vec::new();
    let mut scale = f64::INFINITY;
    for v in &vs {
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for it in &all {
            for p in extent_points(it) {
                let (x, y) = (p.dot(&v.right), p.dot(&v.up));
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
        if !x0.is_finite() {
            (x0, x1, y0, y1) = (-0.1, 0.1, -0.1, 0.1);
        }
        let inner = PANEL - 2.0 * MARGIN;
        scale = scale
            .min(inner / (x1 - x0).max(1e-3))
            .min((inner - 20.0) / (y1 - y0).max(1e-3));
        boxes.push((x0, x1, y0, y1));
    }
    let lines = legend(scene);
    let width = 3.0 * PANEL;
    // Panels as tall as the tallest view needs (a beam grasp is wide and flat).
    let tallest = boxes.iter().map(|b| b.3 - b.2).fold(0.0, f64::max);
    let panel_h = (tallest * scale + 2.0 * MARGIN + 40.0).min(PANEL);
    let height = panel_h + 20.0 + LINE_H * lines.len() as f64;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(s, r#"<title>{}</title>"#, esc(&scene.title));
    let _ = writeln!(
        s,
        r#"<rect width="{width}" height="{height}" fill="white"/>"#
    );
    let _ = writeln!(
        s,
        r##"<defs>{}</defs>"##,
        [PRELOAD, LIMIT, DIRECTION]
            .iter()
            .map(|c| format!(
                r#"<marker id="head{}" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="5" markerHeight="5" orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" fill="{c}"/></marker>"#,
                &c[1..]
            ))
            .collect::<String>()
    );
    for (k, v) in vs.iter().enumerate() {
        let (x0, x1, y0, y1) = boxes[k];
        let ox = k as f64 * PANEL + 0.5 * PANEL - 0.5 * (x0 + x1) * scale;
        let oy = 0.5 * panel_h + 5.0 + 0.5 * (y0 + y1) * scale;
        let px = |p: &Vector3<f64>| (ox + p.dot(&v.right) * scale, oy - p.dot(&v.up) * scale);
        let _ = writeln!(
            s,
            r##"<g><rect x="{}" y="0" width="{PANEL}" height="{panel_h:.1}" fill="none" stroke="#ccc"/><text x="{}" y="18" font-weight="bold">{}</text>"##,
            k as f64 * PANEL,
            k as f64 * PANEL + 8.0,
            esc(v.name)
        );
        let mut order: Vec<usize> = (0..all.len()).collect();
        order.sort_by(|&a, &b| {
            let (da, db) = (depth(&all[a], &v.toward), depth(&all[b], &v.toward));
            da.0.cmp(&db.0).then(da.1.total_cmp(&db.1))
        });
        for i in order {
            match &all[i] {
                Item::Hull {
                    pts,
                    fill,
                    stroke,
                    opacity,
                } => {
                    let h = hull(pts.iter().map(px).collect());
                    let d: Vec<String> = h.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
                    let _ = writeln!(
                        s,
                        r#"<polygon points="{}" fill="{fill}" fill-opacity="{opacity}" stroke="{stroke}" stroke-width="0.8"/>"#,
                        d.join(" ")
                    );
                }
                Item::Circle {
                    c,
                    r,
                    fill,
                    stroke,
                    width,
                    opacity,
                } => {
                    let (x, y) = px(c);
                    let rr = (r * scale).max(2.0);
                    let _ = writeln!(
                        s,
                        r#"<circle cx="{x:.1}" cy="{y:.1}" r="{rr:.1}" fill="{fill}" fill-opacity="{opacity}" stroke="{stroke}" stroke-width="{width}"/>"#
                    );
                }
                Item::Line {
                    pts,
                    stroke,
                    width,
                    dash,
                } => {
                    let d: Vec<String> = pts
                        .iter()
                        .map(px)
                        .map(|(x, y)| format!("{x:.1},{y:.1}"))
                        .collect();
                    let _ = writeln!(
                        s,
                        r#"<polyline points="{}" fill="none" stroke="{stroke}" stroke-width="{width}"{}/>"#,
                        d.join(" "),
                        if *dash {
                            r#" stroke-dasharray="6,3""#
                        } else {
                            ""
                        }
                    );
                }
                Item::Arrow {
                    from,
                    to,
                    stroke,
                    width,
                } => {
                    let (a, b) = (px(from), px(to));
                    if (a.0 - b.0).hypot(a.1 - b.1) < 1.0 {
                        continue; // seen end-on: nothing to show in this view
                    }
                    let _ = writeln!(
                        s,
                        r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{stroke}" stroke-width="{width}" marker-end="url(#head{})"/>"#,
                        a.0,
                        a.1,
                        b.0,
                        b.1,
                        &stroke[1..]
                    );
                }
            }
        }
        // A 20 mm scale bar.
        let bx = k as f64 * PANEL + 12.0;
        let by = panel_h - 14.0;
        let _ = writeln!(
            s,
            r##"<line x1="{bx}" y1="{by}" x2="{:.1}" y2="{by}" stroke="#000" stroke-width="2"/><text x="{:.1}" y="{:.1}">20 mm</text></g>"##,
            bx + 0.02 * scale,
            bx + 0.02 * scale + 6.0,
            by + 4.0
        );
    }
    for (i, (c, t)) in lines.iter().enumerate() {
        let y = panel_h + 22.0 + LINE_H * i as f64;
        if let Some(c) = c {
            let _ = writeln!(
                s,
                r#"<line x1="12" y1="{:.1}" x2="36" y2="{:.1}" stroke="{c}" stroke-width="4"/>"#,
                y - 4.0,
                y - 4.0
            );
        }
        let _ = writeln!(s, r#"<text x="44" y="{y:.1}">{}</text>"#, esc(t));
    }
    s.push_str("</svg>\n");
    s
}
