//! What the picture draws, as items in W (m): the links' visuals, the pads, the object
//! (its cylinder or mesh hull and its deflected axis), the contacts' friction cones,
//! the forces at the preload and at the limit state (arrows scaled by the scene's
//! force scale), the binding contact and the disturbance direction; and, per item, its
//! depth toward a viewer and the points it spans.

use nalgebra::{Matrix3, Vector3};

use super::{BINDING, DEFORMED, DIRECTION, LIMIT, PRELOAD};
use crate::view::{Geometry, Pose, Scene};

/// Something to draw: a filled hull of points, a polyline or an arrow, at a depth.
pub(super) enum Item {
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

/// At most about 2000 of a mesh's vertices (in its own frame, m), evenly through the
/// list, placed by `x` into W: enough for the outline hull of a static picture.
fn hull_sample(vertices: &[[f64; 3]], x: &Pose) -> Vec<Vector3<f64>> {
    let step = (vertices.len() / 2000).max(1);
    vertices
        .iter()
        .step_by(step)
        .map(|p| at(x, Vector3::from(*p)))
        .collect()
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

pub(super) fn items(scene: &Scene) -> Vec<Item> {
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
                    out.push(Item::Hull {
                        pts: hull_sample(&m.vertices, &v.x_wv),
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
        // As the link meshes: the convex hull of its vertices.
        out.push(Item::Hull {
            pts: hull_sample(&m.vertices, &scene.object.x_wo),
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
pub(super) fn depth(it: &Item, toward: &Vector3<f64>) -> (u8, f64) {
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

/// Every W point an item spans (for the fit).
pub(super) fn extent_points(it: &Item) -> Vec<Vector3<f64>> {
    match it {
        Item::Hull { pts, .. } | Item::Line { pts, .. } => pts.clone(),
        Item::Circle { c, r, .. } => vec![c - Vector3::repeat(*r), c + Vector3::repeat(*r)],
        Item::Arrow { from, to, .. } => vec![*from, *to],
    }
}
