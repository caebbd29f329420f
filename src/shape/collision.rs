//! Collision between shapes through parry3d-f64, and shapes from URDF geometry.
//!
//! parry treats convex shapes as solids but a triangle mesh as its surface only; so
//! that a link wholly inside a mesh object counts as colliding, [`intersects`] and
//! [`distance`] also test whether a surface point of one shape lies inside a mesh
//! (parry's oriented point query; meshes here are closed and outward by construction).

use std::path::Path;
use std::sync::Arc;

use nalgebra::{Isometry3, Point3};
use parry3d_f64::math::{Pose, Rotation, Vector as PVec};
use parry3d_f64::query;
use parry3d_f64::shape::SharedShape;

use super::{Mesh, MeshOptions, NormalMode, Repair, Shape, SurfacePoint, eval_unchecked};
use super::{mesh::resolve, read_mesh, signed_distance};
use crate::error::{Error, Result, Source};

/// A shape as parry sees it: parry's shape and the pose X_OS of parry's local frame S
/// in O (a cylinder's axis is y in parry, z in O; x for the beam).
#[derive(Clone)]
pub struct Collider {
    /// parry's shape, in its local frame S.
    pub shape: SharedShape,
    /// X_OS: the pose of S in O.
    pub x_os: Pose,
}

/// The parry form of `shape`.
pub fn collider(shape: &Shape) -> Collider {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let id = Pose::IDENTITY;
    match shape {
        Shape::Box { half_extents: h } => Collider {
            shape: SharedShape::cuboid(h[0], h[1], h[2]),
            x_os: id,
        },
        Shape::Cylinder {
            radius,
            half_height,
        } => Collider {
            shape: SharedShape::cylinder(*half_height, *radius),
            // A quarter turn about x takes parry's y axis to O's z.
            x_os: Pose::from_parts(PVec::ZERO, Rotation::from_xyzw(s, 0.0, 0.0, s)),
        },
        Shape::Beam { radius, length } => Collider {
            shape: SharedShape::cylinder(0.5 * length, *radius),
            // A quarter turn about -z takes parry's y axis to O's x.
            x_os: Pose::from_parts(PVec::ZERO, Rotation::from_xyzw(0.0, 0.0, -s, s)),
        },
        Shape::Sphere { radius } => Collider {
            shape: SharedShape::ball(*radius),
            x_os: id,
        },
        Shape::Capsule {
            radius,
            half_height,
        } => Collider {
            shape: SharedShape::capsule_z(*half_height, *radius),
            x_os: id,
        },
        Shape::Mesh(m) => Collider {
            shape: m.parry().clone(),
            x_os: id,
        },
    }
}

fn pose(x: &Isometry3<f64>) -> Pose {
    let t = x.translation.vector;
    let q = x.rotation.coords; // (i, j, k, w)
    Pose::from_parts(
        PVec::new(t.x, t.y, t.z),
        Rotation::from_xyzw(q[0], q[1], q[2], q[3]),
    )
}

fn unsupported(a: &Shape, b: &Shape) -> Error {
    Error::input(
        Source::Api,
        "shape",
        format!(
            "parry has no query between a {} and a {}",
            a.kind(),
            b.kind()
        ),
    )
}

/// A point of `shape`'s surface, in O.
fn any_surface_point(shape: &Shape) -> Point3<f64> {
    let sp = match shape {
        Shape::Box { .. } => SurfacePoint::Face {
            face: super::BoxFace::PlusX,
            u: 0.0,
            v: 0.0,
        },
        Shape::Cylinder { .. } | Shape::Capsule { .. } | Shape::Beam { .. } => {
            SurfacePoint::Side { angle: 0.0, h: 0.0 }
        }
        Shape::Sphere { .. } => SurfacePoint::Sphere {
            azimuth: 0.0,
            elevation: 0.0,
        },
        Shape::Mesh(_) => SurfacePoint::Mesh {
            triangle: 0,
            bary: [1.0, 0.0, 0.0],
        },
    };
    eval_unchecked(shape, &sp).p_o
}

/// Whether `inner` (pose X_WI) has a surface point inside mesh shape `outer` (X_WM).
fn inside_mesh(outer: &Shape, x_wm: &Isometry3<f64>, inner: &Shape, x_wi: &Isometry3<f64>) -> bool {
    matches!(outer, Shape::Mesh(_)) && {
        let p_w = x_wi * any_surface_point(inner);
        signed_distance(outer, &(x_wm.inverse() * p_w)) < 0.0
    }
}

/// Whether shapes `a` at X_WA and `b` at X_WB overlap (touching counts). Any pair of
/// shapes, meshes included.
pub fn intersects(
    a: &Shape,
    x_wa: &Isometry3<f64>,
    b: &Shape,
    x_wb: &Isometry3<f64>,
) -> Result<bool> {
    let (ca, cb) = (collider(a), collider(b));
    let hit = query::intersection_test(
        &(pose(x_wa) * ca.x_os),
        ca.shape.as_ref(),
        &(pose(x_wb) * cb.x_os),
        cb.shape.as_ref(),
    )
    .map_err(|_| unsupported(a, b))?
    .intersecting;
    Ok(hit || inside_mesh(a, x_wa, b, x_wb) || inside_mesh(b, x_wb, a, x_wa))
}

/// Distance between shapes `a` at X_WA and `b` at X_WB (m): 0 when they overlap.
pub fn distance(a: &Shape, x_wa: &Isometry3<f64>, b: &Shape, x_wb: &Isometry3<f64>) -> Result<f64> {
    if inside_mesh(a, x_wa, b, x_wb) || inside_mesh(b, x_wb, a, x_wa) {
        return Ok(0.0);
    }
    let (ca, cb) = (collider(a), collider(b));
    Ok(query::distance(
        &(pose(x_wa) * ca.x_os),
        ca.shape.as_ref(),
        &(pose(x_wb) * cb.x_os),
        cb.shape.as_ref(),
    )
    .map_err(|_| unsupported(a, b))?
    .distance)
}

/// The shape of a URDF `<geometry>`: box (size = full edge lengths), cylinder and
/// capsule (axis z, `length` the cylinder part's), sphere, or mesh (`scale` per axis,
/// default 1). A mesh path is relative to the URDF file's folder unless absolute;
/// `file://` paths are taken as absolute; `package://` URIs are refused, since no ROS
/// package path is known here (give the path relative to the URDF instead). Errors
/// name `urdf` and `field`.
pub fn from_urdf_geometry(
    geometry: &urdf_rs::Geometry,
    urdf: &Path,
    field: &str,
    normals: NormalMode,
) -> Result<(Shape, Vec<Repair>)> {
    let relabel = |e: Error| match e {
        Error::Input {
            message, field: f, ..
        } => Error::input(urdf, format!("{field}.{f}"), message),
        other => other,
    };
    let shape = match geometry {
        urdf_rs::Geometry::Box { size } => {
            Shape::cuboid([0.5 * size[0], 0.5 * size[1], 0.5 * size[2]]).map_err(relabel)?
        }
        urdf_rs::Geometry::Cylinder { radius, length } => {
            Shape::cylinder(*radius, 0.5 * length).map_err(relabel)?
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            Shape::capsule(*radius, 0.5 * length).map_err(relabel)?
        }
        urdf_rs::Geometry::Sphere { radius } => Shape::sphere(*radius).map_err(relabel)?,
        urdf_rs::Geometry::Mesh { filename, scale } => {
            if filename.starts_with("package://") {
                return Err(Error::input(
                    urdf,
                    format!("{field}.mesh.filename"),
                    format!(
                        "'{filename}': package:// URIs are not resolved (no ROS package path here); give the mesh path relative to the URDF file"
                    ),
                ));
            }
            let file = filename.strip_prefix("file://").unwrap_or(filename);
            let path = resolve(urdf, file);
            let options = MeshOptions {
                scale: scale.map(|s| s.0).unwrap_or([1.0; 3]),
                normals,
            };
            let (mesh, repairs): (Mesh, Vec<Repair>) = read_mesh(&path, &options)?;
            return Ok((Shape::Mesh(Arc::new(mesh)), repairs));
        }
    };
    Ok((shape, Vec::new()))
}
