//! The static picture of a [`Scene`]: three orthographic views (front x-z, side y-z,
//! top x-y, all of W) with the same elements as the HTML page, as SVG for reports.
//! Convex primitives (boxes, cylinders, spheres, cones) are drawn as the convex hull
//! of their projected outline points, back to front (painter's order), at one scale
//! for the three views so that lengths compare.

use std::fmt::Write as _;

use nalgebra::{Matrix3, Vector3};

use super::{Geometry, Pose, Scene};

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

/// A view: which axes of W go right and up, and which comes towards the viewer.
struct View {
    name: &'static str,
    right: Vector3<f64>,
    up: Vector3<f64>,
    toward: Vector3<f64>,
}

fn views() -> [View; 3] {
    [
        View {
            name: "front (x-z), seen from -y",
            right: Vector3::x(),
            up: Vector3::z(),
            toward: -Vector3::y(),
        },
        View {
            name: "side (y-z), seen from +x",
            right: Vector3::y(),
            up: Vector3::z(),
            toward: Vector3::x(),
        },
        View {
            name: "top (x-y), seen from +z",
            right: Vector3::x(),
            up: Vector3::y(),
            toward: Vector3::z(),
        },
    ]
}

/// Something to draw: a filled hull of points, a polyline or an arrow, at a depth.
enum Item {
    Hull {
        pts: Vec<Vector3<f64>>,
        fill: String,
        stroke: String,
        opacity: f64,
    },
    Circle {
        c: Vector3<f64>,
        r: f64,
        fill: String,
        stroke: String,
        width: f64,
        opacity: f64,
    },
    Line {
        pts: Vec<Vector3<f64>>,
        stroke: String,
        width: f64,
        dash: bool,
    },
    Arrow {
        from: Vector3<f64>,
        to: Vector3<f64>,
        stroke: String,
        width: f64,
    },
}

fn rot(p: &Pose) -> Matrix3<f64> {
    let r = &p.rotation;
    Matrix3::new(
        r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
    )
}

fn at(p: &Pose, local: Vector3<f64>) -> Vector3<f64> {
    rot(p) * local + Vector3::from(p.translation)
}

/// Outline points of a circle of radius `r` about axis `z` (unit, a column of R) at `c`.
fn ring(c: Vector3<f64>, ex: Vector3<f64>, ey: Vector3<f64>, r: f64) -> Vec<Vector3<f64>> {
    (0..24)
        .map(|k| {
            let t = k as f64 * std::f64::consts::TAU / 24.0;
            c + (ex * t.cos() + ey * t.sin()) * r
        })
        .collect()
}

/// Points of a cylinder of radius `r` and length `l` along the local axis `axis`
/// (0 = x, 2 = z) of pose `p`, centred.
fn cylinder_pts(p: &Pose, axis: usize, r: f64, l: f64) -> Vec<Vector3<f64>> {
    let m = rot(p);
    let a = m.column(axis).into_owned();
    let (e1, e2) = (
        m.column((axis + 1) % 3).into_owned(),
        m.column((axis + 2) % 3).into_owned(),
    );
    let c = Vector3::from(p.translation);
    let mut v = ring(c + a * (0.5 * l), e1, e2, r);
    v.extend(ring(c - a * (0.5 * l), e1, e2, r));
    v
}

fn items(scene: &Scene) -> Vec<Item> {
    let mut out = Vec::new();
    for l in &scene.links {
        for v in &l.visuals {
            let fill = if l.finger.is_some() {
                "#b8c2cc"
            } else {
                "#8a949e"
            }
            .to_string();
            let stroke = "#4a545e".to_string();
            match &v.geometry {
                Geometry::Box { size } => {
                    let mut pts = Vec::new();
                    for sx in [-0.5, 0.5] {
                        for sy in [-0.5, 0.5] {
                            for sz in [-0.5, 0.5] {
                                pts.push(at(
                                    &v.x_wv,
                                    Vector3::new(sx * size[0], sy * size[1], sz * size[2]),
                                ));
                            }
                        }
                    }
                    out.push(Item::Hull {
                        pts,
                        fill,
                        stroke,
                        opacity: 0.9,
                    });
                }
                Geometry::Cylinder { radius, length } => out.push(Item::Hull {
                    pts: cylinder_pts(&v.x_wv, 2, *radius, *length),
                    fill,
                    stroke,
                    opacity: 0.9,
                }),
                Geometry::Capsule { radius, length } => out.push(Item::Hull {
                    pts: cylinder_pts(&v.x_wv, 2, *radius, length + 2.0 * radius),
                    fill,
                    stroke,
                    opacity: 0.9,
                }),
                Geometry::Sphere { radius } => out.push(Item::Circle {
                    c: Vector3::from(v.x_wv.translation),
                    r: *radius,
                    fill,
                    stroke,
                    width: 1.0,
                    opacity: 0.9,
                }),
                Geometry::Mesh { mesh: Some(m), .. } => {
                    // The convex hull of the mesh's vertices: an outline, enough for a
                    // static picture (the page draws the triangles).
                    let step = (m.vertices.len() / 2000).max(1);
                    out.push(Item::Hull {
                        pts: m
                            .vertices
                            .iter()
                            .step_by(step)
                            .map(|p| at(&v.x_wv, Vector3::from(*p)))
                            .collect(),
                        fill,
                        stroke,
                        opacity: 0.9,
                    });
                }
                Geometry::Mesh { .. } => {}
            }
        }
    }
    for p in &scene.pads {
        out.push(Item::Circle {
            c: Vector3::from(p.centre),
            r: p.radius,
            fill: "#e8d9a8".into(),
            stroke: "#7a6a3a".into(),
            width: 1.0,
            opacity: 0.8,
        });
    }
    if let Some(b) = &scene.object.cylinder {
        out.push(Item::Hull {
            pts: cylinder_pts(&scene.object.x_wo, 0, b.radius, b.length),
            fill: "#c8a165".into(),
            stroke: "#6b4f2a".into(),
            opacity: 0.85,
        });
    }
    if let Some(m) = &scene.object.mesh {
        // As the link meshes: the convex hull of (at most about 2000 of) its vertices.
        let step = (m.vertices.len() / 2000).max(1);
        out.push(Item::Hull {
            pts: m
                .vertices
                .iter()
                .step_by(step)
                .map(|p| at(&scene.object.x_wo, Vector3::from(*p)))
                .collect(),
            fill: "#c8a165".into(),
            stroke: "#6b4f2a".into(),
            opacity: 0.85,
        });
    }
    if scene.object.deformed_axis.len() > 1 {
        out.push(Item::Line {
            pts: scene
                .object
                .deformed_axis
                .iter()
                .map(|p| Vector3::from(*p))
                .collect(),
            stroke: DEFORMED.into(),
            width: 2.0,
            dash: true,
        });
    }
    let h = scene.scales.cone_height;
    for c in &scene.contacts {
        let m = rot(&c.x_wc);
        let apex = Vector3::from(c.x_wc.translation);
        let z = m.column(2).into_owned();
        let r = h * c.cone_half_angle.tan().min(3.0);
        let mut pts = ring(
            apex + z * h,
            m.column(0).into_owned(),
            m.column(1).into_owned(),
            r,
        );
        pts.push(apex);
        out.push(Item::Hull {
            pts,
            fill: if c.binding { BINDING } else { "#9ecae1" }.into(),
            stroke: if c.binding { BINDING } else { "#3182bd" }.into(),
            opacity: 0.35,
        });
    }
    let s = scene.scales.force;
    for c in &scene.contacts {
        let p = Vector3::from(c.x_wc.translation);
        out.push(Item::Arrow {
            from: p,
            to: p + Vector3::from(c.f_w_preload) * s,
            stroke: PRELOAD.into(),
            width: 2.5,
        });
        if let (Some(f), Some(pl)) = (c.f_w_limit, c.p_w_limit) {
            let pl = Vector3::from(pl);
            out.push(Item::Arrow {
                from: pl,
                to: pl + Vector3::from(f) * s,
                stroke: LIMIT.into(),
                width: 2.0,
            });
        }
        out.push(Item::Circle {
            c: p,
            r: 0.0015,
            fill: if c.binding { BINDING } else { "#222" }.into(),
            stroke: if c.binding { BINDING } else { "#222" }.into(),
            width: if c.binding { 3.0 } else { 1.0 },
            opacity: 1.0,
        });
    }
    if let Some(d) = &scene.direction {
        let o = Vector3::from(scene.object.x_wo.translation);
        let f = Vector3::new(d.wrench[0], d.wrench[1], d.wrench[2]);
        let m = Vector3::new(d.wrench[3], d.wrench[4], d.wrench[5]);
        let (v, dash) = if f.norm() > 0.0 {
            (f, false)
        } else {
            (m, true)
        };
        if v.norm() > 0.0 {
            let to = o + v.normalize() * scene.scales.direction;
            if dash {
                out.push(Item::Line {
                    pts: vec![o, to],
                    stroke: DIRECTION.into(),
                    width: 2.5,
                    dash: true,
                });
            } else {
                out.push(Item::Arrow {
                    from: o,
                    to,
                    stroke: DIRECTION.into(),
                    width: 3.0,
                });
            }
        }
    }
    out
}

/// Depth of an item toward the viewer (mean of its points), for painter's order;
/// arrows and lines are drawn over the solids.
fn depth(it: &Item, toward: &Vector3<f64>) -> (u8, f64) {
    let mean = |pts: &[Vector3<f64>]| {
        pts.iter().map(|p| p.dot(toward)).sum::<f64>() / pts.len().max(1) as f64
    };
    match it {
        Item::Hull { pts, .. } => (0, mean(pts)),
        Item::Circle { c, r, .. } if *r > 0.002 => (0, c.dot(toward)),
        Item::Circle { c, .. } => (2, c.dot(toward)),
        Item::Line { pts, .. } => (1, mean(pts)),
        Item::Arrow { from, to, .. } => (1, 0.5 * (from + to).dot(toward)),
    }
}

/// Convex hull of 2-D points (Andrew's monotone chain), counter-clockwise.
fn hull(mut p: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut lower: Vec<(f64, f64)> = Vec::new();
    for &q in &p {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], q) <= 0.0 {
            lower.pop();
        }
        lower.push(q);
    }
    let mut upper: Vec<(f64, f64)> = Vec::new();
    for &q in p.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], q) <= 0.0 {
            upper.pop();
        }
        upper.push(q);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// Escape text for SVG.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Every W point an item spans (for the fit).
fn extent_points(it: &Item) -> Vec<Vector3<f64>> {
    match it {
        Item::Hull { pts, .. } | Item::Line { pts, .. } => pts.clone(),
        Item::Circle { c, r, .. } => vec![c - Vector3::repeat(*r), c + Vector3::repeat(*r)],
        Item::Arrow { from, to, .. } => vec![*from, *to],
    }
}

/// Short engineering text of a number with its unit.
fn qty(v: f64, unit: &str) -> String {
    format!("{} {unit}", super::html::sig(v, 4))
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

/// The legend's lines: a colour key (if any) and a text.
fn legend(scene: &Scene) -> Vec<(Option<&'static str>, String)> {
    let mut lines: Vec<(Option<&'static str>, String)> = Vec::new();
    lines.push((None, scene.title.clone()));
    lines.push((
        None,
        format!(
            "hand {}, {}, squeeze lambda = {}, {} mode",
            scene.hand,
            scene.variant,
            qty(scene.lambda, "N"),
            scene.mode
        ),
    ));
    match &scene.direction {
        Some(d) => lines.push((
            Some(DIRECTION),
            format!(
                "disturbance d = {} (direction {} of {}), at O's origin: alpha_max = {}, limited by {}",
                d.name,
                d.index,
                scene.directions.len(),
                qty(d.alpha_max, "N"),
                d.binding.label
            ),
        )),
        None => lines.push((None, "no disturbance direction: preload only".into())),
    }
    lines.push((
        Some(PRELOAD),
        format!(
            "contact forces at the preload (finger on object), arrows 1 N = {} mm",
            super::html::sig(scene.scales.force * 1e3, 3)
        ),
    ));
    if scene.direction.is_some() {
        lines.push((
            Some(LIMIT),
            "contact forces at the limit state (alpha = alpha_max)".into(),
        ));
    }
    lines.push((
        Some(BINDING),
        "binding contact (its cone and point); cones: friction cones, half-angle atan(mu), apex at the contact".into(),
    ));
    if scene.object.deformed_axis.len() > 1 {
        lines.push((
            Some(DEFORMED),
            format!(
                "beam axis deflected at the limit, exaggerated x{} (largest true deflection {})",
                super::html::sig(scene.object.exaggeration, 3),
                qty(scene.object.max_deflection * 1e3, "mm")
            ),
        ));
    }
    lines.push((None, format!("object: {}", scene.object.note)));
    for n in &scene.notes {
        if *n != scene.object.note {
            lines.push((None, n.clone()));
        }
    }
    lines.push((None, "units: m, N; all in W (the palm frame)".into()));
    lines
}

#[cfg(test)]
mod tests {
    use super::hull;

    #[test]
    fn hull_of_a_square_with_an_inner_point_is_its_corners() {
        let h = hull(vec![
            (0.0, 0.0),
            (1.0, 0.0),
            (1.0, 1.0),
            (0.0, 1.0),
            (0.5, 0.5),
        ]);
        assert_eq!(h.len(), 4);
        assert!(!h.contains(&(0.5, 0.5)));
    }
}
