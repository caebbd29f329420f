//! The shape layer: an object's surface geometry, apart from its mechanical model.
//!
//! Plain shape types in the object frame O (SI, m) and free queries on them, in the
//! manner of parry: the contact frame at a surface point ([`surface_frame`]), the
//! closest surface point ([`project`]), a check of a user-given point and normal
//! ([`on_surface`]), signed distance and ray casts, the placement chart and search
//! regions ([`Region`], [`PreparedRegion`]), triangulation ([`to_mesh`]) and collision
//! between shapes ([`intersects`], [`distance`]). Meshes are read from STL and OBJ and
//! validated ([`read_mesh`]).
//!
//! Shapes, all in O:
//! - [`Shape::Box`]: half extents along x, y, z of O, centred on O's origin.
//! - [`Shape::Cylinder`]: axis z of O, centred, caps included.
//! - [`Shape::Sphere`]: centred on O's origin.
//! - [`Shape::Capsule`]: axis z of O; a segment from -h to +h on z swept by a ball.
//! - [`Shape::Beam`]: a long cylinder with its axis along x of O and O at the middle of
//!   the axis (docs/model.md's beam frames), end discs included.
//! - [`Shape::Mesh`]: a closed, consistently outward-oriented triangle mesh.
//!
//! One [`SurfacePoint`] type names a point on any of them by its surface coordinates.
//! Tangent convention of contact frames (z is always the INWARD normal): on a box the
//! face's u direction; on the side of a cylinder, capsule or beam the axis direction (+z,
//! or +x for the beam, as docs/model.md's beam frames, so that the beam's frames are those the
//! paper's beam model was validated with, bit for bit); on flat caps the outward radial direction;
//! on a sphere or a capsule's domes the "north" tangent (direction of increasing
//! elevation, which is +z on the equator and so continues the side's convention); on a
//! mesh O's x axis projected on the tangent plane (O's y axis where x is normal).

mod collision;
mod mesh;
mod query;
mod region;
mod tessellate;

pub use collision::{Collider, collider, distance, from_urdf_geometry, intersects};
pub use mesh::{
    MAX_MESH_FILE_BYTES, MAX_MESH_TRIANGLES, Mesh, MeshOptions, NormalMode, Repair, read_mesh,
};
pub use query::{Projection, SurfaceTolerance, on_surface, project, ray_cast, signed_distance};
pub use region::{Patch, PreparedRegion, Region, SUBDIVISION_DEPTH};
pub use tessellate::to_mesh;

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Vector3};

use crate::error::{Error, Result, Source};
use crate::grasp::contact_frame;

/// A shape in the object frame O. Sizes in m; build with the checked constructors
/// ([`Shape::cuboid`], ...) or check a hand-built value with [`Shape::validate`].
#[derive(Debug, Clone)]
pub enum Shape {
    /// A box centred on O's origin with these half extents along x, y, z of O (m).
    Box {
        /// Half extents along x, y, z of O (m, > 0).
        half_extents: [f64; 3],
    },
    /// A cylinder of `radius` (m) around the z axis of O, from z = -half_height to
    /// +half_height (m), caps included.
    Cylinder {
        /// Radius (m, > 0).
        radius: f64,
        /// Half the height along z of O (m, > 0).
        half_height: f64,
    },
    /// A sphere of `radius` (m) centred on O's origin.
    Sphere {
        /// Radius (m, > 0).
        radius: f64,
    },
    /// A capsule: the segment z in [-half_height, half_height] of O's z axis swept by a
    /// ball of `radius` (m); total length 2 (half_height + radius).
    Capsule {
        /// Radius of the swept ball (m, > 0).
        radius: f64,
        /// Half the length of the segment along z of O (m, > 0).
        half_height: f64,
    },
    /// A beam: a cylinder of `radius` (m) whose axis is the x axis of O, from
    /// x = -length/2 to +length/2 (m), O at the middle of the axis (docs/model.md).
    Beam {
        /// Radius (m, > 0).
        radius: f64,
        /// Length along x of O (m, > 0).
        length: f64,
    },
    /// A validated closed triangle mesh (shared: meshes are large and immutable).
    Mesh(Arc<Mesh>),
}

/// A face of a box, named by its outward normal in O (serialised as `"+x"`, ...).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BoxFace {
    /// Outward normal +x.
    PlusX,
    /// Outward normal -x.
    MinusX,
    /// Outward normal +y.
    PlusY,
    /// Outward normal -y.
    MinusY,
    /// Outward normal +z.
    PlusZ,
    /// Outward normal -z.
    MinusZ,
}

impl BoxFace {
    /// The six faces, +x, -x, +y, -y, +z, -z.
    pub const ALL: [BoxFace; 6] = [
        BoxFace::PlusX,
        BoxFace::MinusX,
        BoxFace::PlusY,
        BoxFace::MinusY,
        BoxFace::PlusZ,
        BoxFace::MinusZ,
    ];

    /// `"+x"`, `"-x"`, ... `"-z"`.
    pub fn name(self) -> &'static str {
        match self {
            BoxFace::PlusX => "+x",
            BoxFace::MinusX => "-x",
            BoxFace::PlusY => "+y",
            BoxFace::MinusY => "-y",
            BoxFace::PlusZ => "+z",
            BoxFace::MinusZ => "-z",
        }
    }

    /// Parse `"+x"`, `"-x"`, ... `"-z"`.
    pub fn parse(s: &str) -> Option<BoxFace> {
        BoxFace::ALL.into_iter().find(|f| f.name() == s)
    }

    /// Index of the normal axis (0 = x) and the sign of the outward normal along it.
    pub fn axis_sign(self) -> (usize, f64) {
        match self {
            BoxFace::PlusX => (0, 1.0),
            BoxFace::MinusX => (0, -1.0),
            BoxFace::PlusY => (1, 1.0),
            BoxFace::MinusY => (1, -1.0),
            BoxFace::PlusZ => (2, 1.0),
            BoxFace::MinusZ => (2, -1.0),
        }
    }

    /// Indices of the axes the face's (u, v) run along, chosen so that e_u x e_v is the
    /// outward normal: +x: (y, z), -x: (z, y), +y: (z, x), -y: (x, z), +z: (x, y),
    /// -z: (y, x).
    pub fn uv_axes(self) -> (usize, usize) {
        match self {
            BoxFace::PlusX => (1, 2),
            BoxFace::MinusX => (2, 1),
            BoxFace::PlusY => (2, 0),
            BoxFace::MinusY => (0, 2),
            BoxFace::PlusZ => (0, 1),
            BoxFace::MinusZ => (1, 0),
        }
    }

    /// The outward unit normal in O.
    pub fn outward(self) -> Vector3<f64> {
        let (a, s) = self.axis_sign();
        let mut n = Vector3::zeros();
        n[a] = s;
        n
    }
}

impl serde::Serialize for BoxFace {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// Which end of an axial shape (cylinder, capsule, beam): the one at +axis or -axis
/// (serialised as `"plus"`, `"minus"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum End {
    /// The end at +axis.
    Plus,
    /// The end at -axis.
    Minus,
}

impl End {
    /// +1 or -1.
    pub fn sign(self) -> f64 {
        match self {
            End::Plus => 1.0,
            End::Minus => -1.0,
        }
    }
}

/// A point on a shape's surface, by surface coordinates. Which variants a shape takes:
/// box: `Face`; cylinder and beam: `Side`, `Cap`; sphere: `Sphere`; capsule: `Side`,
/// `Dome`; mesh: `Mesh`. A beam's four named sides +y, +z, -y, -z are `Side` angles 0,
/// pi/2, pi, -pi/2 ([`BEAM_SIDES`]); the planner places every contact on every shape,
/// the beam included, by this one type.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "surface", rename_all = "snake_case")]
pub enum SurfacePoint {
    /// Box face and centred coordinates (m) along its (u, v) axes
    /// ([`BoxFace::uv_axes`]), |u|, |v| at most the half extents.
    Face {
        /// The face.
        face: BoxFace,
        /// Coordinate along the face's u axis (m).
        u: f64,
        /// Coordinate along the face's v axis (m).
        v: f64,
    },
    /// Lateral surface of a cylinder, capsule or beam: `angle` (rad) around the axis
    /// and axial position `h` (m). Outward normal (cos a, sin a, 0) for a cylinder or
    /// capsule (angle from +x towards +y), (0, cos a, sin a) for a beam (angle from +y
    /// towards +z); h is z, or x for the beam.
    Side {
        /// Angle around the axis (rad).
        angle: f64,
        /// Axial position (m).
        h: f64,
    },
    /// Flat end disc of a cylinder or beam: polar coordinates `r` (m, 0 to the radius)
    /// and `phi` (rad, measured like `Side`'s angle).
    Cap {
        /// Which end disc.
        end: End,
        /// Distance from the axis (m).
        r: f64,
        /// Polar angle (rad).
        phi: f64,
    },
    /// Sphere: `azimuth` (rad, from +x towards +y) and `elevation` (rad, from the xy
    /// plane towards +z, in [-pi/2, pi/2]).
    Sphere {
        /// Azimuth (rad).
        azimuth: f64,
        /// Elevation (rad).
        elevation: f64,
    },
    /// Hemispherical end of a capsule: `azimuth` as a sphere's and `elevation` (rad, in
    /// [0, pi/2]) from the equator towards that end's pole.
    Dome {
        /// Which end.
        end: End,
        /// Azimuth (rad).
        azimuth: f64,
        /// Elevation from the equator towards the pole (rad).
        elevation: f64,
    },
    /// Mesh: triangle index and barycentric coordinates (each >= 0, sum 1) on its
    /// three vertices.
    Mesh {
        /// Triangle index (after validation).
        triangle: u32,
        /// Barycentric coordinates on the triangle's vertices.
        bary: [f64; 3],
    },
}

/// The beam's four named sides (docs/model.md, the beam's frames): the outward normal
/// in O of the touched surface, and the [`SurfacePoint::Side`] angle (rad) that names
/// the same points on a [`Shape::Beam`], in the order +y, -y, +z, -z.
pub const BEAM_SIDES: [(&str, f64); 4] = [
    ("+y", 0.0),
    ("-y", std::f64::consts::PI),
    ("+z", std::f64::consts::FRAC_PI_2),
    ("-z", -std::f64::consts::FRAC_PI_2),
];

/// The [`SurfacePoint::Side`] angle (rad) of a beam side named `"+y"`, `"-y"`, `"+z"`
/// or `"-z"` ([`BEAM_SIDES`]).
pub fn beam_side_angle(name: &str) -> Option<f64> {
    BEAM_SIDES.iter().find(|(n, _)| *n == name).map(|(_, a)| *a)
}

/// The name of the beam side at `angle` (rad, exactly one of [`BEAM_SIDES`]'s angles;
/// -pi names -y too), `None` for any other angle.
pub fn beam_side_name(angle: f64) -> Option<&'static str> {
    if angle == -std::f64::consts::PI {
        return Some("-y");
    }
    BEAM_SIDES
        .iter()
        .find(|(_, a)| *a == angle)
        .map(|(n, _)| *n)
}

/// A point of a beam's surface by its axial position `x` (m, in O) and named side
/// ([`BEAM_SIDES`]): the beam's own chart, as a scenario's `[[contact]]` gives it.
pub fn beam_point(x: f64, side: &str) -> Option<SurfacePoint> {
    beam_side_angle(side).map(|angle| SurfacePoint::Side { angle, h: x })
}

/// A surface point evaluated: position and normals in O.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceGeometry {
    /// The point on the surface, p_OS (m, in O).
    pub p_o: Point3<f64>,
    /// Inward unit normal (in O): the direction a finger pushes, the contact frame's z.
    pub n_in: Vector3<f64>,
    /// The tangent the contact frame's x is built from (in O; the module docs state the
    /// convention).
    pub x_hint: Vector3<f64>,
}

/// Relative slack on coordinate bounds, so that a sampler's `lo + s (hi - lo)` at s = 1
/// (which may round one ulp past `hi`) is not refused.
const COORD_SLACK: f64 = 1e-12;

fn bad(field: &str, message: String) -> Error {
    Error::input(Source::Api, field, message)
}

fn positive(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(bad(
            field,
            format!("must be a positive finite length in m, got {v}"),
        ))
    }
}

impl Shape {
    /// A box with half extents `h` (m, > 0) along x, y, z of O.
    pub fn cuboid(h: [f64; 3]) -> Result<Shape> {
        let s = Shape::Box { half_extents: h };
        s.validate()?;
        Ok(s)
    }

    /// A cylinder around O's z axis of radius `radius` and half height `half_height`
    /// (m, > 0).
    pub fn cylinder(radius: f64, half_height: f64) -> Result<Shape> {
        let s = Shape::Cylinder {
            radius,
            half_height,
        };
        s.validate()?;
        Ok(s)
    }

    /// A sphere of radius `radius` (m, > 0).
    pub fn sphere(radius: f64) -> Result<Shape> {
        let s = Shape::Sphere { radius };
        s.validate()?;
        Ok(s)
    }

    /// A capsule around O's z axis (m, > 0).
    pub fn capsule(radius: f64, half_height: f64) -> Result<Shape> {
        let s = Shape::Capsule {
            radius,
            half_height,
        };
        s.validate()?;
        Ok(s)
    }

    /// A beam along O's x axis of radius `radius` and length `length` (m, > 0).
    pub fn beam(radius: f64, length: f64) -> Result<Shape> {
        let s = Shape::Beam { radius, length };
        s.validate()?;
        Ok(s)
    }

    /// The shape's kind as a word for messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Box { .. } => "box",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Sphere { .. } => "sphere",
            Shape::Capsule { .. } => "capsule",
            Shape::Beam { .. } => "beam",
            Shape::Mesh(_) => "mesh",
        }
    }

    /// Check that every size is a positive finite length. Errors name the field as
    /// `<kind>.<size>` with [`Source::Api`]; a scenario loader re-labels them.
    pub fn validate(&self) -> Result<()> {
        match self {
            Shape::Box { half_extents } => {
                let names = [
                    "box.half_extents[0]",
                    "box.half_extents[1]",
                    "box.half_extents[2]",
                ];
                for (name, h) in names.iter().zip(half_extents) {
                    positive(name, *h)?;
                }
                Ok(())
            }
            Shape::Cylinder {
                radius,
                half_height,
            } => {
                positive("cylinder.radius", *radius)?;
                positive("cylinder.half_height", *half_height)
            }
            Shape::Sphere { radius } => positive("sphere.radius", *radius),
            Shape::Capsule {
                radius,
                half_height,
            } => {
                positive("capsule.radius", *radius)?;
                positive("capsule.half_height", *half_height)
            }
            Shape::Beam { radius, length } => {
                positive("beam.radius", *radius)?;
                positive("beam.length", *length)
            }
            Shape::Mesh(_) => Ok(()),
        }
    }

    /// A length scale of the shape (m): the largest half extent of its bounding box.
    pub fn size(&self) -> f64 {
        match self {
            Shape::Box { half_extents: h } => h[0].max(h[1]).max(h[2]),
            Shape::Cylinder {
                radius,
                half_height,
            } => radius.max(*half_height),
            Shape::Sphere { radius } => *radius,
            Shape::Capsule {
                radius,
                half_height,
            } => radius + half_height,
            Shape::Beam { radius, length } => radius.max(0.5 * length),
            Shape::Mesh(m) => m.size(),
        }
    }
}

/// cos and sin, exact at the multiples of pi/2 the beam's four sides use, so that
/// `Side` angles reproduce the sides' frames bit for bit.
fn cos_sin(a: f64) -> (f64, f64) {
    use std::f64::consts::{FRAC_PI_2, PI};
    if a == 0.0 {
        (1.0, 0.0)
    } else if a == FRAC_PI_2 {
        (0.0, 1.0)
    } else if a == PI || a == -PI {
        (-1.0, 0.0)
    } else if a == -FRAC_PI_2 {
        (0.0, -1.0)
    } else {
        (a.cos(), a.sin())
    }
}

fn within(field: &str, what: &str, v: f64, lo: f64, hi: f64, scale: f64) -> Result<()> {
    let slack = COORD_SLACK * scale.max(1.0);
    if v.is_finite() && v >= lo - slack && v <= hi + slack {
        Ok(())
    } else {
        Err(bad(
            field,
            format!("{what} = {v} is outside the surface's range [{lo}, {hi}]"),
        ))
    }
}

fn finite_angle(field: &str, what: &str, a: f64) -> Result<()> {
    if a.is_finite() {
        Ok(())
    } else {
        Err(bad(
            field,
            format!("{what} must be a finite angle in rad, got {a}"),
        ))
    }
}

fn wrong_kind(shape: &Shape, sp: &SurfacePoint) -> Error {
    let which = match sp {
        SurfacePoint::Face { .. } => "box face coordinates",
        SurfacePoint::Side { .. } => "side coordinates (angle, h)",
        SurfacePoint::Cap { .. } => "cap coordinates (r, phi)",
        SurfacePoint::Sphere { .. } => "sphere coordinates (azimuth, elevation)",
        SurfacePoint::Dome { .. } => "capsule dome coordinates",
        SurfacePoint::Mesh { .. } => "mesh coordinates (triangle, barycentric)",
    };
    bad(
        "surface point",
        format!("{which} do not apply to a {}", shape.kind()),
    )
}

/// Check that `sp` is a point of `shape`'s surface: the variant fits the shape and the
/// coordinates lie within their ranges (relative slack 1e-12). Angles around an axis
/// may take any finite value (they are periodic).
pub fn check_point(shape: &Shape, sp: &SurfacePoint) -> Result<()> {
    let f = "surface point";
    match (shape, sp) {
        (Shape::Box { half_extents: h }, SurfacePoint::Face { face, u, v }) => {
            let (a, b) = face.uv_axes();
            within(f, "u", *u, -h[a], h[a], h[a])?;
            within(f, "v", *v, -h[b], h[b], h[b])
        }
        (
            Shape::Cylinder {
                half_height: hh, ..
            }
            | Shape::Capsule {
                half_height: hh, ..
            },
            SurfacePoint::Side { angle, h },
        ) => {
            finite_angle(f, "angle", *angle)?;
            within(f, "h", *h, -hh, *hh, *hh)
        }
        (Shape::Cylinder { radius, .. }, SurfacePoint::Cap { r, phi, .. }) => {
            finite_angle(f, "phi", *phi)?;
            within(f, "r", *r, 0.0, *radius, *radius)
        }
        (
            Shape::Capsule { .. },
            SurfacePoint::Dome {
                azimuth, elevation, ..
            },
        ) => {
            finite_angle(f, "azimuth", *azimuth)?;
            within(
                f,
                "elevation",
                *elevation,
                0.0,
                std::f64::consts::FRAC_PI_2,
                1.0,
            )
        }
        (Shape::Sphere { .. }, SurfacePoint::Sphere { azimuth, elevation }) => {
            finite_angle(f, "azimuth", *azimuth)?;
            let q = std::f64::consts::FRAC_PI_2;
            within(f, "elevation", *elevation, -q, q, 1.0)
        }
        (Shape::Beam { length, .. }, SurfacePoint::Side { angle, h }) => {
            finite_angle(f, "angle", *angle)?;
            within(f, "x", *h, -0.5 * length, 0.5 * length, *length)
        }
        (Shape::Beam { radius, .. }, SurfacePoint::Cap { r, phi, .. }) => {
            finite_angle(f, "phi", *phi)?;
            within(f, "r", *r, 0.0, *radius, *radius)
        }
        (Shape::Mesh(m), SurfacePoint::Mesh { triangle, bary }) => m.check_point(*triangle, bary),
        _ => Err(wrong_kind(shape, sp)),
    }
}

/// Position, inward normal and tangent hint at `sp`, which must be valid for `shape`
/// (checked: [`check_point`]).
pub fn surface_geometry(shape: &Shape, sp: &SurfacePoint) -> Result<SurfaceGeometry> {
    check_point(shape, sp)?;
    Ok(eval_unchecked(shape, sp))
}

/// The contact frame X_OC at `sp`: origin on the surface, z the inward normal, x the
/// tangent of the module's convention, y = z x x. Checks `sp` first.
pub fn surface_frame(shape: &Shape, sp: &SurfacePoint) -> Result<Isometry3<f64>> {
    let g = surface_geometry(shape, sp)?;
    Ok(contact_frame(g.p_o, &g.n_in, &g.x_hint))
}

/// Evaluation after [`check_point`] (a mismatched variant yields the shape's first
/// surface point's value never: callers check first).
pub(crate) fn eval_unchecked(shape: &Shape, sp: &SurfacePoint) -> SurfaceGeometry {
    match (shape, sp) {
        (Shape::Box { half_extents: h }, SurfacePoint::Face { face, u, v }) => {
            let (a, s) = face.axis_sign();
            let (iu, iv) = face.uv_axes();
            let mut p = Vector3::zeros();
            p[a] = s * h[a];
            p[iu] = *u;
            p[iv] = *v;
            let mut x = Vector3::zeros();
            x[iu] = 1.0;
            SurfaceGeometry {
                p_o: p.into(),
                n_in: -face.outward(),
                x_hint: x,
            }
        }
        (Shape::Beam { radius, .. }, SurfacePoint::Side { angle, h }) => {
            // The construction of the paper's beam frames (x + r out, z = -out, x hint +x),
            // kept operation for operation so the beam's results stay bit for bit.
            let (c, s) = cos_sin(*angle);
            let out = Vector3::new(0.0, c, s);
            SurfaceGeometry {
                p_o: Point3::from(Vector3::new(*h, 0.0, 0.0) + out * *radius),
                n_in: -out,
                x_hint: Vector3::x(),
            }
        }
        (Shape::Beam { length, .. }, SurfacePoint::Cap { end, r, phi }) => {
            let (c, s) = cos_sin(*phi);
            let e = end.sign();
            SurfaceGeometry {
                p_o: Point3::new(e * 0.5 * length, r * c, r * s),
                n_in: Vector3::new(-e, 0.0, 0.0),
                x_hint: Vector3::new(0.0, c, s),
            }
        }
        (
            Shape::Cylinder { radius, .. } | Shape::Capsule { radius, .. },
            SurfacePoint::Side { angle, h },
        ) => {
            let (c, s) = cos_sin(*angle);
            let out = Vector3::new(c, s, 0.0);
            SurfaceGeometry {
                p_o: Point3::from(Vector3::new(0.0, 0.0, *h) + out * *radius),
                n_in: -out,
                x_hint: Vector3::z(),
            }
        }
        (Shape::Cylinder { half_height, .. }, SurfacePoint::Cap { end, r, phi }) => {
            let (c, s) = cos_sin(*phi);
            let e = end.sign();
            SurfaceGeometry {
                p_o: Point3::new(r * c, r * s, e * half_height),
                n_in: Vector3::new(0.0, 0.0, -e),
                x_hint: Vector3::new(c, s, 0.0),
            }
        }
        (Shape::Sphere { radius }, SurfacePoint::Sphere { azimuth, elevation }) => {
            sphere_geometry(Vector3::zeros(), *radius, *azimuth, *elevation)
        }
        (
            Shape::Capsule {
                radius,
                half_height,
            },
            SurfacePoint::Dome {
                end,
                azimuth,
                elevation,
            },
        ) => {
            let e = end.sign();
            sphere_geometry(
                Vector3::new(0.0, 0.0, e * half_height),
                *radius,
                *azimuth,
                e * elevation,
            )
        }
        (Shape::Mesh(m), SurfacePoint::Mesh { triangle, bary }) => m.geometry(*triangle, bary),
        _ => unreachable!("eval_unchecked after check_point"),
    }
}

/// Point on a sphere of `radius` about `centre` at (azimuth, elevation), inward normal
/// and the north tangent.
fn sphere_geometry(centre: Vector3<f64>, radius: f64, az: f64, el: f64) -> SurfaceGeometry {
    let (ca, sa) = cos_sin(az);
    let (ce, se) = cos_sin(el);
    let out = Vector3::new(ce * ca, ce * sa, se);
    SurfaceGeometry {
        p_o: Point3::from(centre + out * radius),
        n_in: -out,
        x_hint: Vector3::new(-se * ca, -se * sa, ce),
    }
}
