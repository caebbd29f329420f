//! The ranges a search space is made of: a closed interval of one parameter, the range
//! of the object's pose in the hand (p_WO in m, a rotation vector in rad, both in W),
//! how gain scales are grouped, and the placement range of one contact (on a beam, an
//! axial interval in O, m, and a choice of sides, rad; on another shape, a region of
//! its surface).

use serde::Serialize;

use crate::io::Scenario;
use crate::shape::{Region, beam_side_name};

/// Serialise beam side angles (rad) by their names (`"+y"`, ...), as a `[search]`
/// table spells them.
fn side_names<S: serde::Serializer>(
    sides: &Option<Vec<f64>>,
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    match sides {
        None => s.serialize_none(),
        Some(v) => s.collect_seq(v.iter().map(|&a| beam_side_name(a).unwrap_or("?"))),
    }
}

/// A closed interval [min, max].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Interval {
    /// Lower end.
    pub min: f64,
    /// Upper end (>= min).
    pub max: f64,
}

impl Interval {
    /// [min, max].
    pub fn new(min: f64, max: f64) -> Self {
        Interval { min, max }
    }

    /// A single value.
    pub fn fixed(v: f64) -> Self {
        Interval { min: v, max: v }
    }

    /// Whether the interval has width (so that it is a dimension of the search).
    pub fn varies(&self) -> bool {
        self.max > self.min
    }
}

/// The range of the object's pose in the hand frame W that the planner searches
/// (docs/model.md section 7): a box of positions p_WO (m) and a box of rotation vectors
/// r (rad, in W), `R_WO = exp([r]x) R_WO0` with R_WO0 the scenario's orientation (a
/// rotation about O's origin, along W's axes). Contacts given in O move with the object;
/// reach and collision are checked for each candidate's pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PoseRange {
    /// Ranges of p_WO along x, y, z of W (m).
    pub position: [Interval; 3],
    /// Ranges of the rotation vector's components along x, y, z of W (rad, each
    /// within [-pi, pi]).
    pub rotation: [Interval; 3],
}

impl PoseRange {
    /// The fixed pose of `scenario` (nothing varies): its position, no rotation.
    pub fn fixed(scenario: &Scenario) -> Self {
        let p = scenario.x_wo.translation.vector;
        PoseRange {
            position: [
                Interval::fixed(p.x),
                Interval::fixed(p.y),
                Interval::fixed(p.z),
            ],
            rotation: [Interval::fixed(0.0); 3],
        }
    }

    /// X_WO at position `p` (m) and rotation vector `r` (rad) about the orientation of
    /// `x_wo0`.
    pub fn pose(
        x_wo0: &nalgebra::Isometry3<f64>,
        p: [f64; 3],
        r: [f64; 3],
    ) -> nalgebra::Isometry3<f64> {
        let rot = if r == [0.0; 3] {
            x_wo0.rotation
        } else {
            nalgebra::UnitQuaternion::from_scaled_axis(nalgebra::Vector3::from(r)) * x_wo0.rotation
        };
        nalgebra::Isometry3::from_parts(nalgebra::Translation3::new(p[0], p[1], p[2]), rot)
    }
}

/// How gain scales are assigned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GainMode {
    /// One scale per finger in contact, on all of its own joints.
    PerFinger,
    /// One scale per joint of every finger in contact.
    PerJoint,
}

/// The placement range of one contact, by finger name.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContactRange {
    /// The finger whose contact this is (a finger of the scenario's contacts).
    pub finger: String,
    /// Beam: axial interval in O (m); `None` keeps the scenario's x.
    pub x: Option<Interval>,
    /// Beam: the sides allowed, as [`SurfacePoint::Side`] angles of the beam (rad, one
    /// of [`crate::shape::BEAM_SIDES`]: +y 0, -y pi, +z pi/2, -z -pi/2); `None` keeps
    /// the scenario's side. Serialised by name.
    ///
    /// [`SurfacePoint::Side`]: crate::shape::SurfacePoint::Side
    #[serde(serialize_with = "side_names")]
    pub sides: Option<Vec<f64>>,
    /// An object with a shape (not a beam): the region of its surface the contact is
    /// sampled in, area-uniformly; `None` keeps the scenario's contact.
    pub region: Option<Region>,
}
