//! The scene as plain, serialisable data, so the HTML page and the SVG draw from one
//! value and a test can check it as JSON. Units SI (m, N, rad), in W unless named otherwise.

use nalgebra::Isometry3;
use serde::Serialize;

use crate::analysis::{ConstraintKind, LimitState};

/// A pose X_WA: p_WA (m) and R_WA, row-major (`rotation[i][j]` = row i, column j).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Pose {
    /// p_WA (m).
    pub translation: [f64; 3],
    /// R_WA, row-major.
    pub rotation: [[f64; 3]; 3],
}

impl Pose {
    /// The pose of an isometry.
    pub fn of(x: &Isometry3<f64>) -> Self {
        let r = x.rotation.to_rotation_matrix();
        let m = r.matrix();
        let t = x.translation.vector;
        Pose {
            translation: [t.x, t.y, t.z],
            rotation: [
                [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
                [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
                [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
            ],
        }
    }
}

/// Visual geometry of a URDF `<visual>`, in its own visual frame V (URDF conventions:
/// a box centred on V, a cylinder and a capsule along V's z, centred on V). m.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "shape", rename_all = "snake_case")]
pub enum Geometry {
    /// A box centred on V.
    Box {
        /// Edge lengths along V's x, y, z (m).
        size: [f64; 3],
    },
    /// A cylinder along V's z, centred on V.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length along V's z (m).
        length: f64,
    },
    /// A capsule (a cylinder with hemispherical ends) along V's z, centred on V.
    Capsule {
        /// Radius of the cylinder and its end caps (m).
        radius: f64,
        /// Length of the cylindrical part along V's z (m).
        length: f64,
    },
    /// A sphere centred on V.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A mesh file, named as in the URDF (`package://` paths are looked for below the
    /// URDF's folder and its parents). STL files are read: `mesh` holds the triangles
    /// in V, scaled; a file that is absent, unreadable or of another format is not
    /// drawn (`drawn` false, `reason` says why, and so does the legend).
    Mesh {
        /// The filename as the URDF gives it.
        filename: String,
        /// The URDF's scale factors along V's x, y, z (dimensionless).
        scale: [f64; 3],
        /// Whether the mesh was read and is drawn.
        drawn: bool,
        /// The triangles in V (m, scaled), when read.
        mesh: Option<TriMesh>,
        /// Why the mesh is not drawn, when it is not.
        reason: Option<String>,
    },
}

/// One visual element of a link: its pose X_WV and its geometry.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Visual {
    /// X_WV, the visual frame in W.
    pub x_wv: Pose,
    /// The geometry, in V.
    pub geometry: Geometry,
}

/// A URDF link that has visual geometry, at the preloaded posture.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinkView {
    /// The URDF link's name.
    pub name: String,
    /// The finger whose chain the link lies on (None for the palm and other links).
    pub finger: Option<String>,
    /// X_WL, the link frame in W.
    pub x_wl: Pose,
    /// The link's visual elements.
    pub visuals: Vec<Visual>,
}

/// A finger's pad in contact: a sphere fixed in its tip link.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PadView {
    /// The finger's name (as in the hand file).
    pub finger: String,
    /// Pad centre p_W at the preloaded posture (m).
    pub centre: [f64; 3],
    /// m.
    pub radius: f64,
}

/// A triangle mesh in O: vertices (m) and triangles (vertex indices, counter-clockwise
/// seen from outside). For objects whose shape is given as a triangulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TriMesh {
    /// Vertex positions (m).
    pub vertices: Vec<[f64; 3]>,
    /// Triangles: three indices into `vertices` each.
    pub triangles: Vec<[u32; 3]>,
}

/// The object as drawn.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObjectView {
    /// "beam", "rigid" or "matrix".
    pub kind: &'static str,
    /// X_WO at the preload (the scenario's pose: the object is held where it is put).
    pub x_wo: Pose,
    /// X_WO at the limit state (the preload pose moved by the limit's displacement and
    /// rotation), None without a direction.
    pub x_wo_limit: Option<Pose>,
    /// A beam: a solid cylinder along O's x, centred on O (m).
    pub cylinder: Option<BeamShape>,
    /// A triangulated shape in O: the object's shape (box, cylinder, sphere, capsule,
    /// mesh) where the scenario gives one.
    pub mesh: Option<TriMesh>,
    /// A flexible beam's deflected axis at the limit state, in W (m), with the
    /// deflection multiplied by `exaggeration`; empty when there is nothing to show.
    pub deformed_axis: Vec<[f64; 3]>,
    /// Factor on the deflection in `deformed_axis`.
    pub exaggeration: f64,
    /// Largest true deflection of the axis from the supports' chord at the limit (m).
    pub max_deflection: f64,
    /// What of the object is and is not drawn, for the legend.
    pub note: String,
}

/// A beam's cylinder.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BeamShape {
    /// Length along O's x (m).
    pub length: f64,
    /// Radius of the cross-section (m).
    pub radius: f64,
}

/// A contact, its friction cone and forces.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContactView {
    /// Index of the contact (its row block in G and J).
    pub index: usize,
    /// The finger that makes it.
    pub finger: String,
    /// Friction coefficient (dimensionless).
    pub mu: f64,
    /// X_WC at the preload: origin on the object's surface, z the inward normal.
    pub x_wc: Pose,
    /// Friction cone half-angle atan(mu) (rad), about z of X_WC, apex at its origin,
    /// opening into the object (the side a finger's force points to).
    pub cone_half_angle: f64,
    /// Force of the finger on the object at the end of the preload: components in C
    /// (N, exactly `preload_forces` of `graspwell evaluate --json`) and in W.
    pub f_c_preload: [f64; 3],
    /// The preload force in W (N).
    pub f_w_preload: [f64; 3],
    /// The same at the limit state (exactly the limit's `f_c`), None without a direction.
    pub f_c_limit: Option<[f64; 3]>,
    /// The limit force in W (N).
    pub f_w_limit: Option<[f64; 3]>,
    /// Contact point p_WC at the limit state (m).
    pub p_w_limit: Option<[f64; 3]>,
    /// This contact is the binding constraint's (friction or contact loss).
    pub binding: bool,
}

/// The binding constraint of the shown direction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BindingView {
    /// What binds.
    pub kind: ConstraintKind,
    /// The label `graspwell evaluate` prints for it.
    pub label: String,
    /// The contact, for friction or contact loss.
    pub contact: Option<usize>,
    /// The joint variable's name, for a joint limit or effort limit.
    pub joint: Option<String>,
}

/// The disturbance direction shown, and its result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DirectionView {
    /// Index of the direction among the scenario's (or the plan task's).
    pub index: usize,
    /// The direction's name.
    pub name: String,
    /// d_W: force (N) and moment about O's origin (N m) per unit alpha, in W.
    pub wrench: [f64; 6],
    /// Required magnitude s_j (units of alpha; 1 for a scenario's own directions).
    pub required: f64,
    /// alpha_max along it (N for a unit force direction).
    pub alpha_max: f64,
    /// The constraint that binds at alpha_max.
    pub binding: BindingView,
    /// The library's limit state, as `graspwell evaluate --json` reports it.
    pub limit: LimitState,
}

/// One line of the table of every direction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DirectionSummary {
    /// Index of the direction.
    pub index: usize,
    /// The direction's name.
    pub name: String,
    /// alpha_max along it (N for a unit force direction).
    pub alpha_max: f64,
    /// Required magnitude s_j (units of alpha; 1 for a scenario's own directions).
    pub required: f64,
    /// What binds at alpha_max, as `graspwell evaluate` labels it.
    pub binding_label: String,
}

/// Drawing scales shared by the HTML page and the SVG, so both show the same picture.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Scales {
    /// Length of a force arrow per newton (m/N).
    pub force: f64,
    /// Height of a friction cone along its axis (m).
    pub cone_height: f64,
    /// Length of the disturbance direction's arrow (m).
    pub direction: f64,
}

/// How many of each element the scene holds (what the browser test checks).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Counts {
    /// Links with at least one visual.
    pub links: usize,
    /// Visual elements drawn (meshes not read are not counted).
    pub visuals: usize,
    /// Contacts drawn.
    pub contacts: usize,
    /// Friction cones drawn (one per contact).
    pub cones: usize,
}

/// Everything `graspwell show` draws, in W. Serialised as JSON into the HTML page.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scene {
    /// The page's title: the scenario and, for a plan, the plan file.
    pub title: String,
    /// The scenario file.
    pub scenario: String,
    /// The plan file whose best grasp is shown, if any.
    pub plan: Option<String>,
    /// The hand description file.
    pub hand: String,
    /// The object variant (a beam's Young modulus): the scenario's first column.
    pub variant: String,
    /// "continuation" or "linear": how alpha_max was computed (docs/model.md sections
    /// 2.6 and 2.8).
    pub mode: &'static str,
    /// Squeeze lambda (N).
    pub lambda: f64,
    /// The units of every number in the scene, for the legend.
    pub units: &'static str,
    /// Names of the joint variables, the order of `q`.
    pub joint_order: Vec<String>,
    /// The preloaded posture the links are drawn at (rad or m).
    pub q: Vec<f64>,
    /// The URDF's links with visual geometry, at the preloaded posture.
    pub links: Vec<LinkView>,
    /// The fingers' pads.
    pub pads: Vec<PadView>,
    /// The object.
    pub object: ObjectView,
    /// The contacts, their cones and forces.
    pub contacts: Vec<ContactView>,
    /// The direction whose limit state is shown, if the scenario has any.
    pub direction: Option<DirectionView>,
    /// Every direction's result, for the legend's table.
    pub directions: Vec<DirectionSummary>,
    /// Drawing scales.
    pub scales: Scales,
    /// Element counts.
    pub counts: Counts,
    /// Things the legend must say (what is not drawn, and why).
    pub notes: Vec<String>,
}
