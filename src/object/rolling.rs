//! Rolling contact kinematics, first order (docs/model.md section 11.4; D. J. Montana,
//! The kinematics of contact and grasp, Int. J. Robotics Research 7(3), 1988).
//!
//! A spherical pad touches a curved object surface. When the pad turns relative to
//! the object by a small rotation vector theta without sliding, the contact point
//! moves on both surfaces and the common normal turns. With the contact frame of
//! docs/model.md section 1.1 (z the inward normal of the object, so n = -z points from
//! the object to the pad; x, y tangent), K_obj and K_pad the 2 x 2 curvature forms of
//! the two surfaces in (x, y) (1/m, positive for convex surfaces, each about its own
//! outward normal), and theta_t the tangential part of theta:
//!
//! ```text
//! d       = (K_obj + K_pad)^-1 (theta x n)_t      contact point's displacement (m),
//!                                                  the same arc on both surfaces
//! phi_obj = n x (K_obj d)                          the contact frame's turn relative
//!                                                  to the object (rad)
//! phi_pad = phi_obj - theta_t                      ... relative to the pad (rad)
//! ```
//!
//! The spin theta . n moves neither point. graspwell's analysis keeps each contact at
//! one material point of both bodies (docs/model.md section 1.4), i.e. d = 0 and
//! phi_obj = 0: this module gives what that leaves out, for every shape with a curved
//! surface ([`surface_curvature`]). With `[analysis] rolling = true` the analysis
//! uses it in every evaluation (src/analysis/rolling.rs, docs/model.md 11.4):
//! [`relative_rotation`] gives theta from the poses of the pad and of the surface, and
//! [`rolled_offset`] the contact frame it moves to.

use nalgebra::{Isometry3, Matrix2, Translation3, UnitQuaternion, Vector2, Vector3};

use crate::shape::{Shape, SurfacePoint};

/// The curvature form of a surface at a point, in the contact frame's tangent axes
/// (x, y) (1/m; positive for a convex surface, about its outward normal).
pub type Curvature = Matrix2<f64>;

/// A plane: no curvature.
pub fn plane() -> Curvature {
    Matrix2::zeros()
}

/// A sphere (or a spherical pad) of radius `r` (m): I / r.
pub fn sphere(r: f64) -> Curvature {
    Matrix2::identity() / r
}

/// A cylinder of radius `r` (m) whose axis makes the angle `axis_angle` (rad) with the
/// contact frame's x axis, in the tangent plane: 0 along the axis, 1 / r around it.
pub fn cylinder(r: f64, axis_angle: f64) -> Curvature {
    let (c, s) = (axis_angle.cos(), axis_angle.sin());
    // Curvature 1 / r along the direction across the axis, (-s, c).
    Matrix2::new(s * s, -s * c, -s * c, c * c) / r
}

/// The curvature of `shape`'s surface at `point` in the surface frame of
/// [`crate::shape::surface_frame`] (x along the axis on a side, tangent axes
/// otherwise), or `None` where it is not defined by the shape (a box's faces and a
/// mesh are flat or piecewise flat: [`plane`]; edges are not handled). Sides of a
/// cylinder, beam and capsule: [`cylinder`] with the axis along x; a sphere and a
/// capsule's domes: [`sphere`]; flat caps: [`plane`].
pub fn surface_curvature(shape: &Shape, point: &SurfacePoint) -> Option<Curvature> {
    match (shape, point) {
        (Shape::Sphere { radius }, _) => Some(sphere(*radius)),
        (Shape::Cylinder { radius, .. }, SurfacePoint::Side { .. })
        | (Shape::Capsule { radius, .. }, SurfacePoint::Side { .. }) => {
            Some(cylinder(*radius, 0.0))
        }
        (Shape::Beam { radius, .. }, SurfacePoint::Side { .. }) => Some(cylinder(*radius, 0.0)),
        (Shape::Capsule { radius, .. }, SurfacePoint::Dome { .. }) => Some(sphere(*radius)),
        (Shape::Cylinder { .. } | Shape::Beam { .. }, SurfacePoint::Cap { .. }) => Some(plane()),
        (Shape::Box { .. }, _) | (Shape::Mesh(_), _) => Some(plane()),
        _ => None,
    }
}

/// The first-order rolling motion for a relative rotation (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rolling {
    /// Displacement of the contact point on each surface, in the contact frame's
    /// tangent axes (m).
    pub d: Vector2<f64>,
    /// Rotation vector of the contact frame relative to the object, contact frame
    /// components (rad).
    pub phi_object: Vector3<f64>,
    /// Rotation vector of the contact frame relative to the pad (rad).
    pub phi_pad: Vector3<f64>,
}

/// Rolling without sliding of a pad of curvature `k_pad` on an object surface of
/// curvature `k_object` for the rotation `theta` of the pad relative to the object
/// (rad, contact frame, z the object's inward normal). `None` when K_obj + K_pad is
/// singular (two flat surfaces, or a cylinder on a cylinder with parallel axes along
/// the axis): the contact point is then not determined by the rotation.
pub fn roll(k_object: &Curvature, k_pad: &Curvature, theta: &Vector3<f64>) -> Option<Rolling> {
    let n = -Vector3::z();
    let rhs = theta.cross(&n);
    let d = (k_object + k_pad).try_inverse()? * Vector2::new(rhs.x, rhs.y);
    let kd = k_object * d;
    let phi_object = n.cross(&Vector3::new(kd.x, kd.y, 0.0));
    let phi_pad = phi_object - Vector3::new(theta.x, theta.y, 0.0);
    Some(Rolling {
        d,
        phi_object,
        phi_pad,
    })
}

/// The rotation vector theta of the pad relative to the object's surface since a
/// reference (rad, components in the surface frame S, i.e. the contact frame's axes
/// before rolling): with R_WS the surface's material frame in W (the object's pose
/// times its deformed contact frame, docs/model.md 11.2 (F5)), R_WT the pad's tip
/// link and `r_st0` = R_WS^T R_WT at the reference,
/// theta = log(R_WS^T R_WT R_ST0^T).
pub fn relative_rotation(
    r_ws: &UnitQuaternion<f64>,
    r_wt: &UnitQuaternion<f64>,
    r_st0: &UnitQuaternion<f64>,
) -> Vector3<f64> {
    (r_ws.inverse() * r_wt * r_st0.inverse()).scaled_axis()
}

/// The rolled contact frame X_SC in the surface's material frame S (m, rad) for a
/// spherical pad of radius `rho` (m) turned by `theta` (rad, S components, see
/// [`relative_rotation`]) on a surface of curvature `k_object`: the origin moved by
/// the tangential d of (R1) and the axes turned by phi_obj. First order in theta, like
/// (R1): the point stays in the tangent plane (it leaves a surface of radius R by
/// |d|^2 / (2 R)). `None` when K_obj + I / rho is singular, which a curvature that is
/// positive semi-definite ([`check_curvature`]) and rho > 0 rule out.
pub fn rolled_offset(
    k_object: &Curvature,
    rho: f64,
    theta: &Vector3<f64>,
) -> Option<Isometry3<f64>> {
    let r = roll(k_object, &sphere(rho), theta)?;
    Some(Isometry3::from_parts(
        Translation3::new(r.d.x, r.d.y, 0.0),
        UnitQuaternion::from_scaled_axis(r.phi_object),
    ))
}

/// What is wrong with a curvature form for rolling, if anything: it must be finite,
/// symmetric and positive semi-definite (a convex surface: the pad touches it from
/// outside, so K_obj + K_pad is positive definite for any pad).
pub fn check_curvature(k: &Curvature) -> Option<&'static str> {
    if k.iter().any(|v| !v.is_finite()) {
        return Some("has a non-finite entry");
    }
    let scale = k.abs().max().max(f64::MIN_POSITIVE);
    if (k[(0, 1)] - k[(1, 0)]).abs() > 1e-12 * scale {
        return Some("is not symmetric");
    }
    // A symmetric 2 x 2 matrix is positive semi-definite when its trace and its
    // determinant are >= 0.
    let tol = 1e-12 * scale;
    if k.trace() < -tol || k.determinant() < -tol * scale {
        return Some("is not positive semi-definite (a concave surface)");
    }
    None
}
