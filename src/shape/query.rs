//! Point and ray queries: closest surface point, signed distance, the check of a
//! user-given contact point and normal, ray casts. parry does the geometry (its exact
//! point projections and ray casts on boxes, cylinders, balls, capsules and oriented
//! triangle meshes); this module turns parry's answer into a [`SurfacePoint`].

use nalgebra::{Point3, Vector3};
use parry3d_f64::math::Vector as PVec;
use parry3d_f64::query::{PointQuery, PointQueryWithLocation, Ray, RayCast};
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder};

use super::{BoxFace, End, Shape, SurfaceGeometry, SurfacePoint, eval_unchecked};
use crate::error::{Error, Result, Source};

/// The closest surface point to a query point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// The closest surface point.
    pub point: SurfacePoint,
    /// Position and normals there ([`super::surface_geometry`] of `point`).
    pub geometry: SurfaceGeometry,
    /// Whether the query point is inside the solid.
    pub inside: bool,
    /// Distance from the query point to the surface (m, >= 0).
    pub distance: f64,
}

/// How far a user-given contact may be from the surface: `distance` (m) between the
/// point and the surface, `angle` (rad) between the given and the surface's inward
/// normal. Default 1e-6 m and 1e-3 rad: a point typed with 6 significant digits in mm
/// passes, a normal typed to 3 digits passes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceTolerance {
    /// Largest distance from the surface (m).
    pub distance: f64,
    /// Largest angle between the normals (rad).
    pub angle: f64,
}

impl Default for SurfaceTolerance {
    fn default() -> Self {
        SurfaceTolerance {
            distance: 1e-6,
            angle: 1e-3,
        }
    }
}

fn pv(v: &Vector3<f64>) -> PVec {
    PVec::new(v.x, v.y, v.z)
}

fn nv(v: PVec) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

// parry's cylinder axis is y; these exact permutations (proper rotations) carry O's
// coordinates into that frame and back without rounding.
fn z_to_y(p: Vector3<f64>) -> Vector3<f64> {
    Vector3::new(p.x, p.z, -p.y)
}
fn y_to_z(p: Vector3<f64>) -> Vector3<f64> {
    Vector3::new(p.x, -p.z, p.y)
}
fn x_to_y(p: Vector3<f64>) -> Vector3<f64> {
    Vector3::new(p.y, p.x, -p.z)
}

/// parry's closest surface point (in O) and whether `q` is inside.
fn parry_project(shape: &Shape, q: &Vector3<f64>) -> (Vector3<f64>, bool, Option<SurfacePoint>) {
    match shape {
        Shape::Box { half_extents: h } => {
            let pr = Cuboid::new(PVec::new(h[0], h[1], h[2])).project_local_point(pv(q), false);
            (nv(pr.point), pr.is_inside, None)
        }
        Shape::Cylinder {
            radius,
            half_height,
        } => {
            let c = Cylinder::new(*half_height, *radius);
            let pr = c.project_local_point(pv(&z_to_y(*q)), false);
            (y_to_z(nv(pr.point)), pr.is_inside, None)
        }
        Shape::Beam { radius, length } => {
            let c = Cylinder::new(0.5 * length, *radius);
            let pr = c.project_local_point(pv(&x_to_y(*q)), false);
            (x_to_y(nv(pr.point)), pr.is_inside, None)
        }
        Shape::Sphere { radius } => {
            let pr = Ball::new(*radius).project_local_point(pv(q), false);
            (nv(pr.point), pr.is_inside, None)
        }
        Shape::Capsule {
            radius,
            half_height,
        } => {
            let pr = Capsule::new_z(*half_height, *radius).project_local_point(pv(q), false);
            (nv(pr.point), pr.is_inside, None)
        }
        Shape::Mesh(m) => {
            let (pr, (tri, loc)) = m
                .trimesh()
                .project_local_point_and_get_location(pv(q), false);
            let bary = loc.barycentric_coordinates().unwrap_or([1.0, 0.0, 0.0]);
            (
                nv(pr.point),
                pr.is_inside,
                Some(SurfacePoint::Mesh {
                    triangle: tri,
                    bary,
                }),
            )
        }
    }
}

fn angle_of(y: f64, x: f64) -> f64 {
    if x == 0.0 && y == 0.0 {
        0.0
    } else {
        y.atan2(x)
    }
}

/// Surface coordinates of a point `p` on (within `tol` of) a primitive's surface.
/// Where `p` lies on an edge between faces (a box's edges, a cylinder's rims), the
/// face whose outward normal is closest to `out_hint` is chosen.
fn locate(shape: &Shape, p: &Vector3<f64>, out_hint: &Vector3<f64>, tol: f64) -> SurfacePoint {
    match shape {
        Shape::Box { half_extents: h } => {
            let mut best: Option<(f64, BoxFace)> = None;
            let mut nearest = (f64::INFINITY, BoxFace::PlusX);
            for face in BoxFace::ALL {
                let (a, s) = face.axis_sign();
                let d = (p[a] - s * h[a]).abs();
                if d < nearest.0 {
                    nearest = (d, face);
                }
                if d <= tol {
                    let score = face.outward().dot(out_hint);
                    if best.is_none_or(|(b, _)| score > b) {
                        best = Some((score, face));
                    }
                }
            }
            let face = best.map_or(nearest.1, |b| b.1);
            let (iu, iv) = face.uv_axes();
            SurfacePoint::Face {
                face,
                u: p[iu].clamp(-h[iu], h[iu]),
                v: p[iv].clamp(-h[iv], h[iv]),
            }
        }
        Shape::Cylinder {
            radius,
            half_height,
        } => axial_locate(*radius, *half_height, p.x, p.y, p.z, out_hint.z, tol, |a| {
            Vector3::new(a.cos(), a.sin(), 0.0).dot(out_hint)
        }),
        Shape::Beam { radius, length } => {
            axial_locate(*radius, 0.5 * length, p.y, p.z, p.x, out_hint.x, tol, |a| {
                Vector3::new(0.0, a.cos(), a.sin()).dot(out_hint)
            })
        }
        Shape::Sphere { .. } => SurfacePoint::Sphere {
            azimuth: angle_of(p.y, p.x),
            elevation: (p.z / p.norm()).clamp(-1.0, 1.0).asin(),
        },
        Shape::Capsule { half_height, .. } => {
            if p.z.abs() <= *half_height {
                SurfacePoint::Side {
                    angle: angle_of(p.y, p.x),
                    h: p.z,
                }
            } else {
                let end = if p.z > 0.0 { End::Plus } else { End::Minus };
                let q = Vector3::new(p.x, p.y, p.z - end.sign() * half_height);
                SurfacePoint::Dome {
                    end,
                    azimuth: angle_of(q.y, q.x),
                    elevation: (q.z.abs() / q.norm()).clamp(0.0, 1.0).asin(),
                }
            }
        }
        Shape::Mesh(_) => unreachable!("meshes are located by parry"),
    }
}

/// `a`, `b`: the section's coordinates (the side angle is atan2(b, a)), `h` the axial
/// one; `hint_axial` the hint's axial component, `side_score` the hint's agreement with
/// the side's outward normal at an angle.
#[allow(clippy::too_many_arguments)]
fn axial_locate(
    radius: f64,
    half: f64,
    a: f64,
    b: f64,
    h: f64,
    hint_axial: f64,
    tol: f64,
    side_score: impl Fn(f64) -> f64,
) -> SurfacePoint {
    let rho = a.hypot(b);
    let angle = angle_of(b, a);
    let d_side = (rho - radius).abs();
    let end = if h >= 0.0 { End::Plus } else { End::Minus };
    let d_cap = (h.abs() - half).abs();
    let cap = SurfacePoint::Cap {
        end,
        r: rho.min(radius),
        phi: angle,
    };
    let side = SurfacePoint::Side {
        angle,
        h: h.clamp(-half, half),
    };
    match (d_side <= tol, d_cap <= tol) {
        (true, true) => {
            if end.sign() * hint_axial > side_score(angle) {
                cap
            } else {
                side
            }
        }
        (true, false) => side,
        (false, true) => cap,
        (false, false) => {
            if d_cap < d_side {
                cap
            } else {
                side
            }
        }
    }
}

fn project_with(
    shape: &Shape,
    q: &Point3<f64>,
    hint: Option<&Vector3<f64>>,
    tol: f64,
) -> Projection {
    let qv = q.coords;
    let (p, inside, mesh_point) = parry_project(shape, &qv);
    let distance = (qv - p).norm();
    let point = match mesh_point {
        Some(sp) => sp,
        None => {
            // Without a hint, the direction from the surface to the query point (out of
            // the solid) tells which face of an edge the point projects from.
            let d = qv - p;
            let out = match hint {
                Some(h) => *h,
                None if inside => -d,
                None => d,
            };
            locate(shape, &p, &out, tol)
        }
    };
    Projection {
        point,
        geometry: eval_unchecked(shape, &point),
        inside,
        distance,
    }
}

/// The closest surface point of `shape` to `q` (m, in O), inside or outside.
pub fn project(shape: &Shape, q: &Point3<f64>) -> Projection {
    project_with(shape, q, None, 1e-9 * shape.size())
}

/// Signed distance from `q` (m, in O) to the surface: negative inside the solid.
pub fn signed_distance(shape: &Shape, q: &Point3<f64>) -> f64 {
    let (p, inside, _) = parry_project(shape, &q.coords);
    let d = (q.coords - p).norm();
    if inside { -d } else { d }
}

/// Check a user-given contact: point `p` (m, in O) within `tol.distance` of the
/// surface and inward normal `n_in` (any length > 0) within `tol.angle` of the
/// surface's inward normal there. Returns the surface point. On an edge the face whose
/// normal matches `n_in` is taken. Errors name `field` with `origin`.
pub fn on_surface(
    shape: &Shape,
    p: &Point3<f64>,
    n_in: &Vector3<f64>,
    tol: &SurfaceTolerance,
    origin: &Source,
    field: &str,
) -> Result<SurfacePoint> {
    let fail = |m: String| Error::input(origin.clone(), field, m);
    if !(p.coords.iter().all(|c| c.is_finite())) {
        return Err(fail(format!("the point {p:?} is not finite")));
    }
    let len = n_in.norm();
    if !(len.is_finite() && len > 0.0) {
        return Err(fail(format!(
            "the normal ({}, {}, {}) is not a finite non-zero vector",
            n_in.x, n_in.y, n_in.z
        )));
    }
    let n = n_in / len;
    let pr = project_with(shape, p, Some(&-n), tol.distance);
    if pr.distance > tol.distance {
        return Err(fail(format!(
            "the point ({:.6}, {:.6}, {:.6}) m is {:.3e} m from the {}'s surface (tolerance {:.1e} m)",
            p.x,
            p.y,
            p.z,
            pr.distance,
            shape.kind(),
            tol.distance
        )));
    }
    let angle = n.dot(&pr.geometry.n_in).clamp(-1.0, 1.0).acos();
    if angle > tol.angle {
        let s = pr.geometry.n_in;
        return Err(fail(format!(
            "the inward normal ({:.6}, {:.6}, {:.6}) is {angle:.3e} rad from the surface's ({:.6}, {:.6}, {:.6}) at that point (tolerance {:.1e} rad)",
            n.x, n.y, n.z, s.x, s.y, s.z, tol.angle
        )));
    }
    Ok(pr.point)
}

/// First crossing of the surface by the ray `origin + t dir` (m, in O; `dir` of any
/// non-zero length, t in units of it) for t in [0, max_t]: t and the surface point. A
/// ray starting inside the solid returns its exit point.
pub fn ray_cast(
    shape: &Shape,
    origin: &Point3<f64>,
    dir: &Vector3<f64>,
    max_t: f64,
) -> Option<(f64, SurfacePoint)> {
    let o = origin.coords;
    let hit = |perm: fn(Vector3<f64>) -> Vector3<f64>, s: &dyn RayCast| {
        let ray = Ray::new(pv(&perm(o)), pv(&perm(*dir)));
        s.cast_local_ray(&ray, max_t, false)
    };
    let ident = |v| v;
    let t = match shape {
        Shape::Box { half_extents: h } => hit(ident, &Cuboid::new(PVec::new(h[0], h[1], h[2]))),
        Shape::Cylinder {
            radius,
            half_height,
        } => hit(z_to_y, &Cylinder::new(*half_height, *radius)),
        Shape::Beam { radius, length } => hit(x_to_y, &Cylinder::new(0.5 * length, *radius)),
        Shape::Sphere { radius } => hit(ident, &Ball::new(*radius)),
        Shape::Capsule {
            radius,
            half_height,
        } => hit(ident, &Capsule::new_z(*half_height, *radius)),
        Shape::Mesh(m) => hit(ident, m.trimesh()),
    }?;
    let p = o + dir * t;
    let point = match shape {
        Shape::Mesh(_) => project(shape, &p.into()).point,
        // Entering, the face met is the one facing the ray; leaving, the one it exits.
        _ => {
            let inside = signed_distance(shape, origin) < 0.0;
            let out = if inside { *dir } else { -dir };
            locate(shape, &p, &out, 1e-9 * shape.size())
        }
    };
    Some((t, point))
}
