//! The loaded, validated scenario as the library uses it: the object's mechanics, the
//! study's columns, the disturbance directions, and the scenario itself (SI units,
//! frames in W and O).

use super::*;

/// How the object deforms, as the scenario gives it.
#[derive(Debug, Clone)]
pub enum ObjectSpec {
    /// A rigid object (C_obj = 0).
    Rigid,
    /// Compliance in contact frames, 3n x 3n (m/N).
    Matrix(DMatrix<f64>),
    /// A beam: second moment of area (m^4), length (m); the paper's model, or the FE
    /// rod when `fe` is given (`model = "fe"`).
    Beam {
        /// Second moment of area J_z (m^4), the paper's model's.
        j_z: f64,
        /// Length (m).
        length: f64,
        /// The FE rod (docs/model.md section 11.2), `None` for the paper's model.
        fe: Option<RodSpec>,
    },
}

impl ObjectSpec {
    /// The one checked constructor of the object model from the scenario's mechanics:
    /// the model on the undeformed contact frames `x0_oc` (in O), with the Young
    /// modulus `young_modulus` (Pa; used by a beam only, which refuses `None`) and
    /// E_max `e_max` (J). docs/model.md, "The object".
    pub fn model(
        &self,
        x0_oc: Vec<Isometry3<f64>>,
        young_modulus: Option<f64>,
        e_max: f64,
    ) -> std::result::Result<ObjectModel, ObjectError> {
        let mut object = match self {
            ObjectSpec::Rigid => ObjectModel::rigid(x0_oc),
            ObjectSpec::Matrix(c) => ObjectModel::matrix(x0_oc, c.clone())?,
            ObjectSpec::Beam { j_z, fe, .. } => {
                beam_object(x0_oc, young_modulus.unwrap_or(f64::NAN), *j_z, fe.as_ref())?
            }
        };
        object.e_max = e_max;
        Ok(object)
    }
}

/// One column of a study: a set of named parameter overrides of the scenario. A
/// scenario's columns are its `[[variant]]` tables, or else one per Young modulus (or
/// material) of a beam, or one column of the scenario as given.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Variant {
    /// Column label, e.g. "E = 15 GPa (wood)".
    pub label: String,
    /// Young modulus (Pa), for a beam: this column's, or the object's first when the
    /// variant does not override it.
    pub young_modulus: Option<f64>,
    /// Squeeze intensity lambda (N) of this column, `None`: the scenario's.
    pub lambda: Option<f64>,
    /// Factor on every contact's friction coefficient (>= 0), `None`: 1.
    pub mu_scale: Option<f64>,
}

/// A disturbance direction and its label.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedDirection {
    /// Row label (the scenario's `name`, or one made from the vector).
    pub name: String,
    /// The direction, wrench in W.
    pub direction: Direction,
}

/// A loaded, validated scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The scenario file.
    pub path: PathBuf,
    /// The hand it names.
    pub hand: LoadedHand,
    /// How the object deforms.
    pub object: ObjectSpec,
    /// X_WO before any load.
    pub x_wo: Isometry3<f64>,
    /// E_max (J), infinite when not given.
    pub e_max: f64,
    /// Object variants (table columns); one when the scenario gives none.
    pub variants: Vec<Variant>,
    /// Finger index of each contact.
    pub fingers: Vec<usize>,
    /// Undeformed contact frames X0_OC (z = inward normal).
    pub x0_oc: Vec<Isometry3<f64>>,
    /// The object's surface geometry in O, when the scenario gives a shape (`shape =
    /// ...`, or a beam); `None` for a bare list of contact points.
    pub shape: Option<Shape>,
    /// Where each contact is on `shape`, in `[[contact]]` order (empty without a
    /// shape); `x0_oc[i]` is the surface frame there (docs/model.md, "Shapes").
    pub surface_points: Vec<SurfacePoint>,
    /// Repairs made while reading the object's mesh (empty for primitives).
    pub mesh_repairs: Vec<Repair>,
    /// The hand's URDF collision geometry, when the object has a shape (a candidate
    /// whose links other than the pad links intersect the object is infeasible).
    pub collision: Option<std::sync::Arc<crate::planner::HandCollision>>,
    /// Friction coefficient per contact.
    pub mu: Vec<f64>,
    /// Servo gains of every joint variable after the scenario's overrides.
    pub kp: Vec<f64>,
    /// The squeeze (intensity lambda, N, and pattern).
    pub squeeze: Squeeze,
    /// Analysis settings (tolerances, caps, preload steps).
    pub settings: Settings,
    /// Analyse in linear mode (closed form) instead of the continuation.
    pub linear: bool,
    /// The pads roll on the object's surface (`analysis.rolling`, docs/model.md 11.4):
    /// every grasp of the scenario gets the surface curvatures of its contacts
    /// ([`crate::object::ObjectModel::with_rolling`]). Off for the paper's beam.
    pub rolling: bool,
    /// Where inverse kinematics starts (rad or m).
    pub q_start: Vec<f64>,
    /// The disturbance directions (table rows).
    pub directions: Vec<NamedDirection>,
    /// The `[search]` table, raw: the planner's search space (see `crate::planner`).
    pub search: Option<toml::Value>,
}
