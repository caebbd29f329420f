//! Placement charts and search regions: a region of a shape's surface, and a map from
//! the unit square [0, 1]^2 (what the planner's Halton sampler produces) to surface
//! points that is area-uniform over the region.
//!
//! A [`Region`] is a list of [`Patch`]es. [`PreparedRegion::new`] checks each against the
//! shape and refuses a region with no surface in it; [`PreparedRegion::sample`] is then
//! a pure function of (s0, s1), with no allocation, so that results are the same for
//! any thread count. s0 picks the patch (or mesh piece) by cumulative area and, rescaled,
//! is the first coordinate inside it; s1 is the second.
//!
//! Mesh regions (`WithinBox`, `WithinBall`): the triangles inside the volume, weighted
//! by area. A triangle crossing the volume's boundary is split in four (midpoints of its
//! edges) up to [`SUBDIVISION_DEPTH`] times; pieces with all three corners inside are
//! kept (the volume is convex, so they lie inside whole), pieces wholly outside are
//! dropped, and the pieces still crossing at the last level are dropped and their area
//! reported in [`PreparedRegion::missed_area`]: every sample lies inside the volume, and
//! the part of the surface left out is a band along the boundary whose width halves per
//! level.

use nalgebra::{Point3, Vector3};

use super::{BoxFace, End, Shape, SurfacePoint};
use crate::error::{Error, Result, Source};

/// How many times a mesh triangle crossing a region's boundary is split.
pub const SUBDIVISION_DEPTH: u32 = 6;

/// A piece of a shape's surface, in its surface coordinates (ranges [min, max]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "patch", rename_all = "snake_case")]
pub enum Patch {
    /// Box: a rectangle of a face, (u, v) in m ([`super::SurfacePoint::Face`]).
    Face {
        /// The face.
        face: BoxFace,
        /// Range of u (m).
        u: [f64; 2],
        /// Range of v (m).
        v: [f64; 2],
    },
    /// Cylinder, capsule or beam side: angle (rad, width at most 2 pi) and axial
    /// position h (m).
    Side {
        /// Range of the angle (rad).
        angle: [f64; 2],
        /// Range of the axial position (m).
        h: [f64; 2],
    },
    /// Cylinder or beam end disc: radius r (m) and polar angle phi (rad) ranges.
    Cap {
        /// Which end disc.
        end: End,
        /// Range of the distance from the axis (m).
        r: [f64; 2],
        /// Range of the polar angle (rad).
        phi: [f64; 2],
    },
    /// Capsule dome: elevation (rad, within [0, pi/2]) and azimuth ranges.
    Dome {
        /// Which end.
        end: End,
        /// Range of the elevation (rad).
        elevation: [f64; 2],
        /// Range of the azimuth (rad).
        azimuth: [f64; 2],
    },
    /// Sphere: the directions within `half_angle` (rad, in (0, pi]) of `axis` (any
    /// non-zero length).
    Cone {
        /// Axis of the cone in O.
        axis: [f64; 3],
        /// Half angle (rad).
        half_angle: f64,
    },
    /// Mesh: the surface inside an axis-aligned box of O (m).
    WithinBox {
        /// Lower corner in O (m).
        min: [f64; 3],
        /// Upper corner in O (m).
        max: [f64; 3],
    },
    /// Mesh: the surface inside a ball of O (m).
    WithinBall {
        /// Centre in O (m).
        centre: [f64; 3],
        /// Radius (m).
        radius: f64,
    },
}

/// A search region: the union of its patches (overlapping patches are sampled twice).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Region {
    /// The patches (at least one).
    pub patches: Vec<Patch>,
}

#[derive(Debug, Clone, PartialEq)]
enum Piece {
    Face {
        face: BoxFace,
        u: [f64; 2],
        v: [f64; 2],
    },
    Side {
        angle: [f64; 2],
        h: [f64; 2],
    },
    Cap {
        end: End,
        r2: [f64; 2],
        phi: [f64; 2],
    },
    /// sin(elevation) range: area-uniform on a dome.
    Dome {
        end: End,
        sin_el: [f64; 2],
        azimuth: [f64; 2],
    },
    /// Cone: unit axis, two unit tangents, 1 - cos(half angle).
    Cone {
        axis: Vector3<f64>,
        e1: Vector3<f64>,
        e2: Vector3<f64>,
        one_minus_cos: f64,
    },
    /// A triangle piece: its corners in barycentric coordinates of mesh triangle t.
    Tri {
        t: u32,
        b: [[f64; 3]; 3],
    },
}

/// A region checked against its shape, ready to sample.
#[derive(Debug, Clone)]
pub struct PreparedRegion {
    pieces: Vec<Piece>,
    /// Cumulative areas, cumulative[i] = area of pieces[..=i] (m^2).
    cumulative: Vec<f64>,
    missed: f64,
}

fn fail(origin: &Source, field: &str, m: String) -> Error {
    Error::input(origin.clone(), field, m)
}

fn range(origin: &Source, field: &str, what: &str, r: [f64; 2], lo: f64, hi: f64) -> Result<()> {
    let slack = 1e-12 * hi.abs().max(lo.abs()).max(1.0);
    if !(r[0].is_finite() && r[1].is_finite() && r[0] <= r[1]) {
        return Err(fail(
            origin,
            field,
            format!(
                "{what} range [{}, {}] must be finite with min <= max",
                r[0], r[1]
            ),
        ));
    }
    if r[0] < lo - slack || r[1] > hi + slack {
        return Err(fail(
            origin,
            field,
            format!(
                "{what} range [{}, {}] reaches outside the surface's [{lo}, {hi}]",
                r[0], r[1]
            ),
        ));
    }
    Ok(())
}

fn angle_range(origin: &Source, field: &str, what: &str, r: [f64; 2]) -> Result<()> {
    range(origin, field, what, r, r[0], r[0] + std::f64::consts::TAU)
}

impl PreparedRegion {
    /// Check `region` against `shape` and prepare it. Errors name `field` (e.g.
    /// `search.contact[1].region`) and the patch: a patch of another shape's kind,
    /// ranges outside the surface, reversed or non-finite, and a region or patch with
    /// no surface in it (zero area).
    pub fn new(shape: &Shape, region: &Region, origin: &Source, field: &str) -> Result<Self> {
        use std::f64::consts::{FRAC_PI_2, PI};
        if region.patches.is_empty() {
            return Err(fail(origin, field, "the region has no patches".into()));
        }
        let mut pieces = Vec::new();
        let mut areas = Vec::new();
        let mut missed = 0.0;
        for (k, patch) in region.patches.iter().enumerate() {
            let f = format!("{field}[{k}]");
            let f = f.as_str();
            let before = pieces.len();
            let wrong = || {
                fail(
                    origin,
                    f,
                    format!("this kind of patch does not apply to a {}", shape.kind()),
                )
            };
            match (shape, patch) {
                (Shape::Box { half_extents: h }, Patch::Face { face, u, v }) => {
                    let (iu, iv) = face.uv_axes();
                    range(origin, f, "u", *u, -h[iu], h[iu])?;
                    range(origin, f, "v", *v, -h[iv], h[iv])?;
                    areas.push((u[1] - u[0]) * (v[1] - v[0]));
                    pieces.push(Piece::Face {
                        face: *face,
                        u: *u,
                        v: *v,
                    });
                }
                (
                    Shape::Cylinder {
                        radius,
                        half_height: hh,
                    }
                    | Shape::Capsule {
                        radius,
                        half_height: hh,
                    },
                    Patch::Side { angle, h },
                ) => {
                    angle_range(origin, f, "angle", *angle)?;
                    range(origin, f, "h", *h, -hh, *hh)?;
                    areas.push(radius * (angle[1] - angle[0]) * (h[1] - h[0]));
                    pieces.push(Piece::Side {
                        angle: *angle,
                        h: *h,
                    });
                }
                (Shape::Beam { radius, length }, Patch::Side { angle, h }) => {
                    angle_range(origin, f, "angle", *angle)?;
                    range(origin, f, "x", *h, -0.5 * length, 0.5 * length)?;
                    areas.push(radius * (angle[1] - angle[0]) * (h[1] - h[0]));
                    pieces.push(Piece::Side {
                        angle: *angle,
                        h: *h,
                    });
                }
                (
                    Shape::Cylinder { radius, .. } | Shape::Beam { radius, .. },
                    Patch::Cap { end, r, phi },
                ) => {
                    range(origin, f, "r", *r, 0.0, *radius)?;
                    angle_range(origin, f, "phi", *phi)?;
                    let r2 = [r[0] * r[0], r[1] * r[1]];
                    areas.push(0.5 * (phi[1] - phi[0]) * (r2[1] - r2[0]));
                    pieces.push(Piece::Cap {
                        end: *end,
                        r2,
                        phi: *phi,
                    });
                }
                (
                    Shape::Capsule { radius, .. },
                    Patch::Dome {
                        end,
                        elevation,
                        azimuth,
                    },
                ) => {
                    range(origin, f, "elevation", *elevation, 0.0, FRAC_PI_2)?;
                    angle_range(origin, f, "azimuth", *azimuth)?;
                    let sin_el = [elevation[0].sin(), elevation[1].sin()];
                    areas.push(
                        radius * radius * (azimuth[1] - azimuth[0]) * (sin_el[1] - sin_el[0]),
                    );
                    pieces.push(Piece::Dome {
                        end: *end,
                        sin_el,
                        azimuth: *azimuth,
                    });
                }
                (Shape::Sphere { radius }, Patch::Cone { axis, half_angle }) => {
                    let a = Vector3::from(*axis);
                    let len = a.norm();
                    if !(len.is_finite() && len > 0.0) {
                        return Err(fail(
                            origin,
                            f,
                            format!("the cone's axis {axis:?} must be a finite non-zero vector"),
                        ));
                    }
                    if !(half_angle.is_finite() && *half_angle > 0.0 && *half_angle <= PI) {
                        return Err(fail(
                            origin,
                            f,
                            format!(
                                "the cone's half angle must be in (0, pi] rad, got {half_angle}"
                            ),
                        ));
                    }
                    let axis = a / len;
                    let hint = if axis.x.abs() < 0.9 {
                        Vector3::x()
                    } else {
                        Vector3::y()
                    };
                    let e1 = (hint - axis * axis.dot(&hint)).normalize();
                    let e2 = axis.cross(&e1);
                    let one_minus_cos = 1.0 - half_angle.cos();
                    areas.push(std::f64::consts::TAU * radius * radius * one_minus_cos);
                    pieces.push(Piece::Cone {
                        axis,
                        e1,
                        e2,
                        one_minus_cos,
                    });
                }
                (Shape::Mesh(m), Patch::WithinBox { min, max }) => {
                    let (lo, hi) = (Vector3::from(*min), Vector3::from(*max));
                    if !(lo.iter().chain(hi.iter()).all(|c| c.is_finite())
                        && (0..3).all(|i| lo[i] < hi[i]))
                    {
                        return Err(fail(
                            origin,
                            f,
                            format!(
                                "the box [{min:?}, {max:?}] must be finite with min < max on every axis"
                            ),
                        ));
                    }
                    let inside = |p: &Vector3<f64>| (0..3).all(|i| p[i] >= lo[i] && p[i] <= hi[i]);
                    // A piece on one side of a face plane (touching it at most) is outside.
                    let outside = |c: &[Vector3<f64>; 3]| {
                        (0..3).any(|i| {
                            c.iter().all(|p| p[i] <= lo[i]) || c.iter().all(|p| p[i] >= hi[i])
                        })
                    };
                    missed += mesh_pieces(m, &inside, &outside, &mut pieces, &mut areas);
                }
                (Shape::Mesh(m), Patch::WithinBall { centre, radius }) => {
                    let c = Vector3::from(*centre);
                    if !(c.iter().all(|x| x.is_finite()) && radius.is_finite() && *radius > 0.0) {
                        return Err(fail(
                            origin,
                            f,
                            format!(
                                "the ball (centre {centre:?}, radius {radius}) must be finite with a positive radius"
                            ),
                        ));
                    }
                    let inside = |p: &Vector3<f64>| (p - c).norm() <= *radius;
                    // Conservative: a piece whose bounding box misses the ball is outside.
                    let outside = |t: &[Vector3<f64>; 3]| {
                        let lo = t[0].inf(&t[1]).inf(&t[2]);
                        let hi = t[0].sup(&t[1]).sup(&t[2]);
                        let nearest = c.sup(&lo).inf(&hi);
                        (nearest - c).norm() >= *radius
                    };
                    missed += mesh_pieces(m, &inside, &outside, &mut pieces, &mut areas);
                }
                _ => return Err(wrong()),
            }
            let area: f64 = areas[before..].iter().sum();
            // NaN-safe: a NaN area is refused too.
            if area.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                return Err(fail(
                    origin,
                    f,
                    format!(
                        "the patch contains no surface of the {} (zero area): give ranges with min < max that meet the surface",
                        shape.kind()
                    ),
                ));
            }
        }
        let mut cumulative = Vec::with_capacity(areas.len());
        let mut acc = 0.0;
        for a in &areas {
            acc += a;
            cumulative.push(acc);
        }
        Ok(PreparedRegion {
            pieces,
            cumulative,
            missed,
        })
    }

    /// Area of the region (m^2; for meshes the pieces kept).
    pub fn area(&self) -> f64 {
        *self
            .cumulative
            .last()
            .expect("a prepared region has pieces")
    }

    /// Area of mesh triangle pieces still crossing the region's boundary at the last
    /// subdivision level, left out (m^2; 0 for primitives).
    pub fn missed_area(&self) -> f64 {
        self.missed
    }

    /// The surface point at `s` in [0, 1]^2 (values outside are clamped), area-uniform
    /// over the region when `s` is uniform. No allocation.
    pub fn sample(&self, shape: &Shape, s: [f64; 2]) -> SurfacePoint {
        let s0 = s[0].clamp(0.0, 1.0);
        let s1 = s[1].clamp(0.0, 1.0);
        let total = self.area();
        let target = s0 * total;
        let k = self
            .cumulative
            .partition_point(|c| *c <= target)
            .min(self.pieces.len() - 1);
        let start = if k == 0 { 0.0 } else { self.cumulative[k - 1] };
        let width = self.cumulative[k] - start;
        let a = if width > 0.0 {
            ((target - start) / width).clamp(0.0, 1.0)
        } else {
            0.5
        };
        let lerp = |r: [f64; 2], t: f64| r[0] + t * (r[1] - r[0]);
        match &self.pieces[k] {
            Piece::Face { face, u, v } => SurfacePoint::Face {
                face: *face,
                u: lerp(*u, a),
                v: lerp(*v, s1),
            },
            Piece::Side { angle, h } => SurfacePoint::Side {
                angle: lerp(*angle, a),
                h: lerp(*h, s1),
            },
            Piece::Cap { end, r2, phi } => SurfacePoint::Cap {
                end: *end,
                r: lerp(*r2, a).max(0.0).sqrt(),
                phi: lerp(*phi, s1),
            },
            Piece::Dome {
                end,
                sin_el,
                azimuth,
            } => SurfacePoint::Dome {
                end: *end,
                elevation: lerp(*sin_el, a).clamp(0.0, 1.0).asin(),
                azimuth: lerp(*azimuth, s1),
            },
            Piece::Cone {
                axis,
                e1,
                e2,
                one_minus_cos,
            } => {
                let _ = shape;
                let cos_t = 1.0 - a * one_minus_cos;
                let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
                let phi = std::f64::consts::TAU * s1;
                let d = axis * cos_t + (e1 * phi.cos() + e2 * phi.sin()) * sin_t;
                SurfacePoint::Sphere {
                    azimuth: if d.x == 0.0 && d.y == 0.0 {
                        0.0
                    } else {
                        d.y.atan2(d.x)
                    },
                    elevation: d.z.clamp(-1.0, 1.0).asin(),
                }
            }
            Piece::Tri { t, b } => {
                // Area-uniform on a triangle: sqrt of the first coordinate.
                let r = a.sqrt();
                let w = [1.0 - r, r * (1.0 - s1), r * s1];
                let mut bary = [0.0; 3];
                for i in 0..3 {
                    bary[i] = w[0] * b[0][i] + w[1] * b[1][i] + w[2] * b[2][i];
                }
                SurfacePoint::Mesh { triangle: *t, bary }
            }
        }
    }
}

/// Append the pieces of `m` inside a convex volume; returns the area left out at the
/// boundary.
fn mesh_pieces(
    m: &super::Mesh,
    inside: &dyn Fn(&Vector3<f64>) -> bool,
    outside: &dyn Fn(&[Vector3<f64>; 3]) -> bool,
    pieces: &mut Vec<Piece>,
    areas: &mut Vec<f64>,
) -> f64 {
    let mut missed = 0.0;
    let unit = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut stack: Vec<([[f64; 3]; 3], u32)> = Vec::new();
    for t in 0..m.triangles().len() {
        let corners: [Point3<f64>; 3] = m.corners(t);
        let at = |b: &[f64; 3]| {
            corners[0].coords * b[0] + corners[1].coords * b[1] + corners[2].coords * b[2]
        };
        let tri_area = m.area(t);
        stack.push((unit, 0));
        while let Some((b, depth)) = stack.pop() {
            let p = [at(&b[0]), at(&b[1]), at(&b[2])];
            let area = tri_area / 4f64.powi(depth as i32);
            if p.iter().all(inside) {
                pieces.push(Piece::Tri { t: t as u32, b });
                areas.push(area);
            } else if outside(&p) {
            } else if depth == SUBDIVISION_DEPTH {
                missed += area;
            } else {
                let mid = |i: usize, j: usize| {
                    let mut r = [0.0; 3];
                    for k in 0..3 {
                        r[k] = 0.5 * (b[i][k] + b[j][k]);
                    }
                    r
                };
                let (m01, m12, m20) = (mid(0, 1), mid(1, 2), mid(2, 0));
                // Pushed in reverse so that pieces come out in a fixed order.
                stack.push(([m01, m12, m20], depth + 1));
                stack.push(([m20, m12, b[2]], depth + 1));
                stack.push(([m01, b[1], m12], depth + 1));
                stack.push(([b[0], m01, m20], depth + 1));
            }
        }
    }
    missed
}
