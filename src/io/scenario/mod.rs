//! Scenario files: a hand, an object, where each finger touches it, the squeeze,
//! analysis settings and the disturbance directions. TOML, SI units (m, N, N m, rad,
//! Pa, J). See the README for every field.
//!
//! ```toml
//! hand = "../robots/paper_hand.toml"     # relative to this file
//!
//! [object]
//! kind = "beam"                          # "rigid", "matrix" or "beam"
//! position = [0.0, 0.0, 0.12]            # p_WO, m
//! rpy = [0.0, 0.0, 0.0]                  # R_WO, rad (URDF roll-pitch-yaw)
//! length = 0.3                           # beam length, m
//! diameter = 0.01                        # solid circle, m (or j_z = ..., m^4)
//! young_modulus = [15e9, 69e9]           # Pa, one column each (or material = ["wood", ...])
//! e_max = 0.05                           # J, optional
//!
//! [[contact]]
//! finger = "f2"
//! x = -0.1                               # beam: axial position in O, m
//! side = "-y"                            # beam: outward normal of the touched surface, in O
//!
//! [squeeze]
//! lambda = 20.0                          # N, the hardest push
//!
//! [[direction]]
//! name = "(-s,0,-s)"
//! force = [-0.7071067811865476, 0.0, -0.7071067811865476]   # N per unit alpha, in W
//! ```

use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;

use crate::analysis::validate::{
    ALPHA_TOLERANCE_MAX, PRELOAD_STEPS_MAX, STEP_TOLERANCE_MAX, STEP_TOLERANCE_MIN,
    direction_problem, gain_problem, normal_positive_problem, pattern_problem, show,
};
use crate::analysis::{Direction, Grasp, Settings, Squeeze};
use crate::error::FeRodError;
use crate::error::{Error, ObjectError, Result, Source};
use crate::fsio::read_text;
use crate::grasp::contact_frame;
use crate::hand::{LoadedHand, load_hand, parse_toml};
use crate::object::fe_rod::{ACCURACY_MIN, ELEMENTS_DEFAULT, POISSON_DEFAULT, RodSpec};
use crate::object::{ObjectModel, SectionShape, circle_second_moment, material_young_modulus};
use crate::shape::{
    BoxFace, End, MeshOptions, NormalMode, Repair, Shape, SurfacePoint, SurfaceTolerance,
    on_surface, project, read_mesh, surface_frame,
};

mod fe;
mod grasp;
mod surface;

pub use fe::beam_object;
use fe::*;
use surface::*;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    hand: PathBuf,
    object: ObjectEntry,
    #[serde(rename = "contact")]
    contacts: Vec<ContactEntry>,
    squeeze: SqueezeEntry,
    #[serde(default)]
    analysis: AnalysisEntry,
    #[serde(rename = "direction", default)]
    directions: Vec<DirectionEntry>,
    /// The planner's search space, read by `crate::io::search`.
    search: Option<toml::Value>,
    /// Study columns as named parameter overrides (replace the object's list).
    #[serde(rename = "variant", default)]
    variants: Vec<VariantEntry>,
}

/// `[[variant]]`: one column of a study, the parameters it overrides.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct VariantEntry {
    label: Option<String>,
    young_modulus: Option<f64>,
    material: Option<String>,
    lambda: Option<f64>,
    mu_scale: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum OneOrMany<T> {
    One(T),
    Many(Vec<T>),
}

impl<T: Clone> OneOrMany<T> {
    fn to_vec(&self) -> Vec<T> {
        match self {
            OneOrMany::One(v) => vec![v.clone()],
            OneOrMany::Many(v) => v.clone(),
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectEntry {
    kind: String,
    #[serde(default)]
    position: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
    length: Option<f64>,
    diameter: Option<f64>,
    j_z: Option<f64>,
    young_modulus: Option<OneOrMany<f64>>,
    material: Option<OneOrMany<String>>,
    e_max: Option<f64>,
    compliance: Option<Vec<Vec<f64>>>,
    contact_stiffness: Option<Vec<[[f64; 3]; 3]>>,
    shape: Option<String>,
    size: Option<[f64; 3]>,
    radius: Option<f64>,
    height: Option<f64>,
    file: Option<PathBuf>,
    scale: Option<Scale>,
    normals: Option<String>,
    // --- The finite-element rod (docs/model.md section 11.2), beams only. ---
    /// "fe" (default) or "paper".
    model: Option<String>,
    /// FE: element count.
    elements: Option<usize>,
    /// FE: target accuracy that picks the element count (relative change of C_obj).
    accuracy: Option<f64>,
    /// FE: Timoshenko elements (shear deformation).
    shear: Option<bool>,
    /// FE: a tube's inner diameter (m).
    inner_diameter: Option<f64>,
    /// FE: Poisson's ratio (G = E / (2 (1 + nu))).
    poisson_ratio: Option<f64>,
    /// FE: allowable stress, Pa, or "material" (each named material's documented value).
    allowable_stress: Option<AllowableEntry>,
}

/// A mesh's scale: one factor or one per axis.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(untagged)]
enum Scale {
    One(f64),
    PerAxis([f64; 3]),
}

/// `object.allowable_stress`: a stress (Pa) or "material".
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
enum AllowableEntry {
    Pa(f64),
    Named(String),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ContactEntry {
    finger: String,
    x: Option<f64>,
    side: Option<String>,
    point: Option<[f64; 3]>,
    normal: Option<[f64; 3]>,
    face: Option<String>,
    uv: Option<[f64; 2]>,
    angle: Option<f64>,
    h: Option<f64>,
    cap: Option<String>,
    r: Option<f64>,
    phi: Option<f64>,
    dome: Option<String>,
    azimuth: Option<f64>,
    elevation: Option<f64>,
    mu: Option<f64>,
    kp: Option<Vec<f64>>,
    contact: Option<String>,
    torsional_compliance: Option<f64>,
    friction_length: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SqueezeEntry {
    lambda: f64,
    pattern: Option<Vec<f64>>,
    steps: Option<usize>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct AnalysisEntry {
    mode: Option<String>,
    alpha_cap: Option<f64>,
    alpha_tolerance: Option<f64>,
    step_tolerance: Option<f64>,
    ik_tolerance: Option<f64>,
    track_tolerance: Option<f64>,
    q_start: Option<Vec<f64>>,
    /// Pads roll on the object's surface (docs/model.md 11.4).
    rolling: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DirectionEntry {
    name: Option<String>,
    force: Option<[f64; 3]>,
    wrench: Option<[f64; 6]>,
}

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

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Load and validate a scenario file (and the hand file it names).
pub fn load_scenario(path: &Path) -> Result<Scenario> {
    parse_scenario(&read_text(path)?, path)
}

/// Parse and validate the scenario `text` of the file `path` (named in errors; its
/// folder is where the hand path is resolved), loading the hand file it names.
pub fn parse_scenario(text: &str, path: &Path) -> Result<Scenario> {
    let file: ScenarioFile = parse_toml(text, path)?;
    let src = Source::from(path);
    let bad = |field: &str, msg: String| Error::input(src.clone(), field.to_string(), msg);
    let hand_path = path.parent().unwrap_or(Path::new(".")).join(&file.hand);
    // A hand file that cannot be read is this file's `hand` field's fault; errors inside
    // a hand file that exists name that file.
    let mut hand = load_hand(&hand_path).map_err(|e| match e {
        Error::Io { file, message } if file == hand_path => Error::input(
            src.clone(),
            "hand",
            format!("cannot read hand file {}: {message}", file.display()),
        ),
        other => other,
    })?;
    // A contact's own contact model (`contact`, `torsional_compliance`,
    // `friction_length`) overrides its finger's: each finger touches one contact, so
    // the scenario's copy of the finger takes it (an unknown or repeated finger is
    // reported with the contacts below).
    let mut overridden = vec![false; file.contacts.len()];
    for (i, c) in file.contacts.iter().enumerate() {
        let Some(k) = hand.model.finger_index(&c.finger) else {
            continue;
        };
        if let Some(m) = crate::hand::description::contact_override(
            &hand.model.fingers[k],
            c.contact.as_deref(),
            c.torsional_compliance,
            c.friction_length,
            &format!("contact[{i}]"),
        )
        .map_err(|(f, m)| bad(&f, m))?
        {
            hand.model.fingers[k].contact = m;
            overridden[i] = c.contact.is_some();
        }
    }
    let model = &hand.model;

    // Object pose.
    let o = &file.object;
    if !finite(&o.position) {
        return Err(bad("object.position", "must be finite (m)".into()));
    }
    if !finite(&o.rpy) {
        return Err(bad("object.rpy", "must be finite (rad)".into()));
    }
    let x_wo = Isometry3::from_parts(
        Translation3::new(o.position[0], o.position[1], o.position[2]),
        UnitQuaternion::from_euler_angles(o.rpy[0], o.rpy[1], o.rpy[2]),
    );
    let e_max = match o.e_max {
        None => f64::INFINITY,
        Some(e) if e.is_finite() && e > 0.0 => e,
        Some(e) => return Err(bad("object.e_max", format!("{e} J must be finite and > 0"))),
    };

    // Contacts.
    if file.contacts.is_empty() {
        return Err(bad("contact", "no [[contact]] entries".into()));
    }
    let kind = o.kind.as_str();
    if !matches!(kind, "rigid" | "matrix" | "beam") {
        return Err(bad(
            "object.kind",
            format!("unknown kind '{kind}': expected \"rigid\", \"matrix\" or \"beam\""),
        ));
    }
    // The shape (surface geometry) is independent of the mechanics (`kind`); a beam's
    // shape is the beam.
    let shape_name = match (kind, o.shape.as_deref()) {
        ("beam", None | Some("beam")) => Some("beam"),
        ("beam", Some(other)) => {
            return Err(bad(
                "object.shape",
                format!(
                    "'{other}': a beam object's shape is \"beam\" (its mechanics are the beam model); use kind = \"rigid\" or \"matrix\" for a {other}"
                ),
            ));
        }
        (_, None) => None,
        (_, Some(name)) if SHAPES.contains(&name) => Some(name),
        (_, Some(name)) => {
            return Err(bad(
                "object.shape",
                format!("unknown shape '{name}': expected one of {SHAPES:?}"),
            ));
        }
    };
    // A field of another kind of object would be silently ignored: refuse it, as an
    // unknown field is refused (a rigid object given a Young modulus is a mistake).
    let given = [
        ("length", o.length.is_some()),
        ("diameter", o.diameter.is_some()),
        ("size", o.size.is_some()),
        ("radius", o.radius.is_some()),
        ("height", o.height.is_some()),
        ("file", o.file.is_some()),
        ("scale", o.scale.is_some()),
        ("normals", o.normals.is_some()),
        ("j_z", o.j_z.is_some()),
        ("young_modulus", o.young_modulus.is_some()),
        ("material", o.material.is_some()),
        ("compliance", o.compliance.is_some()),
        ("contact_stiffness", o.contact_stiffness.is_some()),
        ("model", o.model.is_some()),
        ("elements", o.elements.is_some()),
        ("accuracy", o.accuracy.is_some()),
        ("shear", o.shear.is_some()),
        ("inner_diameter", o.inner_diameter.is_some()),
        ("poisson_ratio", o.poisson_ratio.is_some()),
        ("allowable_stress", o.allowable_stress.is_some()),
    ];
    let shape_fields: &[&str] = match shape_name {
        Some("box") => &["size"],
        Some("cylinder") | Some("capsule") => &["radius", "height"],
        Some("sphere") => &["radius"],
        Some("beam") => &["length", "diameter"],
        Some("mesh") => &["file", "scale", "normals"],
        _ => &[],
    };
    let model_fields: &[&str] = match kind {
        "beam" => &[
            "j_z",
            "young_modulus",
            "material",
            "model",
            "elements",
            "accuracy",
            "shear",
            "inner_diameter",
            "poisson_ratio",
            "allowable_stress",
        ],
        "matrix" => &["compliance", "contact_stiffness"],
        _ => &[],
    };
    let allowed: Vec<&str> = shape_fields.iter().chain(model_fields).copied().collect();
    if let Some((name, _)) = given
        .iter()
        .find(|(name, set)| *set && !allowed.contains(name))
    {
        let what = match shape_name {
            Some(sh) if kind != "beam" => format!("a {kind} object of shape \"{sh}\""),
            _ => format!("a {kind} object"),
        };
        return Err(bad(
            &format!("object.{name}"),
            format!(
                "does not apply to {what} (it takes {})",
                if allowed.is_empty() {
                    "no shape or stiffness fields".to_string()
                } else {
                    allowed.join(", ")
                }
            ),
        ));
    }
    // The shape of a rigid or matrix object, built before its contacts (which lie on
    // it); a beam object's shape is built with its mechanics below.
    let (shape, mesh_repairs) = match shape_name {
        Some(name) if kind != "beam" => {
            let (sh, rep) = object_shape(name, o, path, &bad)?;
            (Some(sh), rep)
        }
        _ => (None, Vec::new()),
    };
    let mut surface_points = Vec::new();
    let mut fingers = Vec::new();
    let mut x0_oc = Vec::new();
    let mut mu = Vec::new();
    let mut kp = model.kp.clone();
    for (i, c) in file.contacts.iter().enumerate() {
        let field = |f: &str| format!("contact[{i}].{f}");
        let k = model.finger_index(&c.finger).ok_or_else(|| {
            let names: Vec<&str> = model.fingers.iter().map(|f| f.name.as_str()).collect();
            bad(
                &field("finger"),
                format!("unknown finger '{}': the hand has {names:?}", c.finger),
            )
        })?;
        if fingers.contains(&k) {
            return Err(bad(
                &field("finger"),
                format!("finger '{}' is given two contacts", c.finger),
            ));
        }
        fingers.push(k);
        // Soft-finger contacts need an object whose frames do not turn with the
        // forces (docs/model.md section 11.3): the beam and the FE rod refuse them.
        if kind == "beam" && model.fingers[k].contact.is_soft() {
            let (name, whence) = if overridden[i] {
                ("contact", "contact = \"soft\" in this contact")
            } else {
                ("finger", "contact = \"soft\" in its hand file")
            };
            return Err(bad(
                &field(name),
                format!(
                    "finger '{}' has a soft-finger contact ({whence}), which the beam models (the paper's and the FE rod) do not support: use contact = \"point\" for it, or a rigid or matrix object",
                    c.finger
                ),
            ));
        }
        let frame = if kind == "beam" {
            if let Some(name) = coordinate_fields(c)
                .into_iter()
                .find(|n| !["x", "side", "angle", "point", "normal"].contains(n))
            {
                return Err(bad(
                    &field(name),
                    "a beam contact is given by x and side (or x and angle)".into(),
                ));
            }
            if c.point.is_some() || c.normal.is_some() {
                return Err(bad(
                    &field("point"),
                    "a beam contact is given by x and side (or x and angle), not point/normal"
                        .into(),
                ));
            }
            let x = c.x.ok_or_else(|| {
                bad(
                    &field("x"),
                    "missing: the axial position on the beam (m)".into(),
                )
            })?;
            let (out, angle) = beam_contact_direction(c, &field, &bad)?;
            let length = o.length.unwrap_or(f64::NAN);
            if !x.is_finite() {
                return Err(bad(&field("x"), format!("{x} is not finite")));
            }
            if length.is_finite() && x.abs() > 0.5 * length {
                return Err(bad(
                    &field("x"),
                    format!(
                        "x = {x} m is off the beam, whose length is {length} m (|x| <= {})",
                        0.5 * length
                    ),
                ));
            }
            let radius = 0.5 * o.diameter.unwrap_or(0.0);
            surface_points.push(SurfacePoint::Side { angle, h: x });
            contact_frame(
                Point3::from(Vector3::new(x, 0.0, 0.0) + out * radius),
                &-out,
                &Vector3::x(),
            )
        } else if let Some(sh) = &shape {
            let sp = surface_contact(sh, c, &field, &bad)?;
            surface_points.push(sp);
            surface_frame(sh, &sp).map_err(|e| relabel(e, &field("point"), &bad))?
        } else {
            if let Some(name) = coordinate_fields(c)
                .into_iter()
                .find(|n| !["x", "side", "point", "normal"].contains(n))
            {
                return Err(bad(
                    &field(name),
                    format!(
                        "surface coordinates need the object's shape (object.shape); without one a {kind} object's contact takes point and normal"
                    ),
                ));
            }
            if c.x.is_some() || c.side.is_some() {
                return Err(bad(
                    &field("x"),
                    format!(
                        "x/side describe beam contacts; a {kind} object's contact takes point and normal"
                    ),
                ));
            }
            let p = c
                .point
                .ok_or_else(|| bad(&field("point"), "missing: contact point in O (m)".into()))?;
            let n = c
                .normal
                .ok_or_else(|| bad(&field("normal"), "missing: inward unit normal in O".into()))?;
            if !finite(&p) {
                return Err(bad(&field("point"), "must be finite (m)".into()));
            }
            // Scaled by its largest component first, so that a normal of 1e200s does
            // not overflow to an infinite norm (and a zero frame).
            let nv = Vector3::from(n);
            let nv = nv / nv.amax().max(f64::MIN_POSITIVE);
            if !finite(&n) || nv.norm() < 1e-12 {
                return Err(bad(
                    &field("normal"),
                    "must be a finite, nonzero vector".into(),
                ));
            }
            let hint = if nv.normalize().x.abs() < 0.9 {
                Vector3::x()
            } else {
                Vector3::y()
            };
            contact_frame(Point3::from(p), &nv, &hint)
        };
        x0_oc.push(frame);
        let m = c.mu.unwrap_or(model.fingers[k].pad.mu);
        if !m.is_finite() || m < 0.0 {
            return Err(bad(&field("mu"), format!("{m} must be finite and >= 0")));
        }
        mu.push(m);
        if let Some(g) = &c.kp {
            let own = &model.fingers[k].own_vars;
            if g.len() != own.len() {
                return Err(bad(
                    &field("kp"),
                    format!("expected {} gains (N m/rad), got {}", own.len(), g.len()),
                ));
            }
            for (j, (&v, &gain)) in own.iter().zip(g).enumerate() {
                if let Some(m) = gain_problem(gain) {
                    return Err(bad(
                        &format!("{}[{j}]", field("kp")),
                        format!("{} N m/rad (N/m for prismatic) {m}", show(gain)),
                    ));
                }
                kp[v] = gain;
            }
        }
    }

    // Object model data and variants.
    let (object, variants) = match kind {
        "rigid" => (
            ObjectSpec::Rigid,
            vec![Variant {
                label: "rigid".into(),
                ..Variant::default()
            }],
        ),
        "matrix" => {
            let m = 3 * fingers.len();
            let c = if let Some(rows) = &o.compliance {
                if rows.len() != m || rows.iter().any(|r| r.len() != m) {
                    return Err(bad(
                        "object.compliance",
                        format!("must be {m} x {m} (3 per contact)"),
                    ));
                }
                DMatrix::from_fn(m, m, |r, s| rows[r][s])
            } else if let Some(ks) = &o.contact_stiffness {
                let blocks: Vec<Matrix3<f64>> = ks
                    .iter()
                    .map(|b| Matrix3::from_fn(|r, s| b[r][s]))
                    .collect();
                let om = ObjectModel::from_contact_stiffness(x0_oc.clone(), &blocks)
                    .map_err(|e| bad("object.contact_stiffness", e.to_string()))?;
                om.c_obj.expect("matrix object")
            } else {
                return Err(bad(
                    "object.compliance",
                    "a matrix object needs compliance or contact_stiffness".into(),
                ));
            };
            ObjectModel::matrix(x0_oc.clone(), c.clone())
                .map_err(|e| bad("object.compliance", e.to_string()))?;
            (
                ObjectSpec::Matrix(c),
                vec![Variant {
                    label: "matrix".into(),
                    ..Variant::default()
                }],
            )
        }
        _ => {
            // The diameter places the contacts on the surface; j_z, when given, sets the
            // bending stiffness (a section that is not a solid circle).
            let d = o.diameter.ok_or_else(|| {
                bad(
                    "object.diameter",
                    "a beam needs its diameter (m), also when j_z is given".into(),
                )
            })?;
            if !(d.is_finite() && d > 0.0) {
                return Err(bad(
                    "object.diameter",
                    format!("{d} m must be finite and > 0"),
                ));
            }
            let j_z = match o.j_z {
                None => circle_second_moment(d),
                Some(j) => match normal_positive_problem(j) {
                    None => j,
                    Some(m) => return Err(bad("object.j_z", format!("{} m^4 {m}", show(j)))),
                },
            };
            let length = o
                .length
                .ok_or_else(|| bad("object.length", "a beam needs its length (m)".into()))?;
            if !(length.is_finite() && length > 0.0) {
                return Err(bad(
                    "object.length",
                    format!("{length} m must be finite and > 0"),
                ));
            }
            let mut variants = Vec::new();
            if let Some(e) = &o.young_modulus {
                for (k, e) in e.to_vec().into_iter().enumerate() {
                    if let Some(m) = normal_positive_problem(e) {
                        return Err(bad(
                            &format!("object.young_modulus[{k}]"),
                            format!("{} Pa {m}", show(e)),
                        ));
                    }
                    variants.push(Variant {
                        label: format!("E = {} GPa", e / 1e9),
                        young_modulus: Some(e),
                        ..Variant::default()
                    });
                }
            }
            if let Some(ms) = &o.material {
                for (k, name) in ms.to_vec().into_iter().enumerate() {
                    let e = material_young_modulus(&name).ok_or_else(|| {
                        let known: Vec<&str> =
                            crate::object::MATERIALS.iter().map(|m| m.0).collect();
                        bad(
                            &format!("object.material[{k}]"),
                            format!("unknown material '{name}': known are {known:?}"),
                        )
                    })?;
                    variants.push(Variant {
                        label: format!("{name} (E = {} GPa)", e / 1e9),
                        young_modulus: Some(e),
                        ..Variant::default()
                    });
                }
            }
            if variants.is_empty() {
                return Err(bad(
                    "object.young_modulus",
                    "a beam needs young_modulus (Pa) or material".into(),
                ));
            }
            let fe = fe_rod_spec(o, d, length, &variants, &x0_oc, &bad)?;
            // The layout must be one the beam model covers, and every variant's beam
            // buildable: the same checks the library makes, named by this file's fields.
            let n_given = o.young_modulus.as_ref().map_or(0, |e| e.to_vec().len());
            for (k, v) in variants.iter().enumerate().filter(|_| fe.is_none()) {
                let e = v.young_modulus.unwrap_or(f64::NAN);
                if let Err(err) = ObjectModel::beam(x0_oc.clone(), e, j_z) {
                    let variant = if k < n_given {
                        format!("object.young_modulus[{k}]")
                    } else {
                        format!("object.material[{}]", k - n_given)
                    };
                    let section = if o.j_z.is_some() {
                        "object.j_z"
                    } else {
                        "object.diameter"
                    };
                    let field = match &err {
                        ObjectError::Layout(_) => "contact".to_string(),
                        ObjectError::SecondMoment { .. } => section.to_string(),
                        ObjectError::BendingStiffness { .. } => {
                            format!("{variant} (with {section})")
                        }
                        _ => variant,
                    };
                    return Err(bad(&field, err.to_string()));
                }
            }
            (ObjectSpec::Beam { j_z, length, fe }, variants)
        }
    };
    let variants = if file.variants.is_empty() {
        variants
    } else {
        variant_overrides(&file.variants, &object, &variants, &x0_oc, kind, &bad)?
    };
    let shape = match shape {
        Some(sh) => Some(sh),
        // The beam's diameter and length were checked above.
        None if kind == "beam" => Some(
            Shape::beam(
                0.5 * o.diameter.unwrap_or(f64::NAN),
                o.length.unwrap_or(f64::NAN),
            )
            .map_err(|e| relabel(e, "object.diameter", &bad))?,
        ),
        None => None,
    };

    // Squeeze and settings.
    let s = &file.squeeze;
    if !(s.lambda.is_finite() && s.lambda > 0.0) {
        return Err(bad(
            "squeeze.lambda",
            format!("{} N must be finite and > 0", s.lambda),
        ));
    }
    // The same rule as the library's check of a squeeze.
    if let Some(p) = &s.pattern
        && let Some(m) = pattern_problem(
            p,
            &crate::contact::ContactLayout::of_fingers(model, &fingers),
        )
    {
        return Err(bad("squeeze.pattern", m));
    }
    let mut settings = Settings::default();
    if let Some(n) = s.steps {
        if !(1..=PRELOAD_STEPS_MAX).contains(&n) {
            return Err(bad(
                "squeeze.steps",
                format!("{n} must lie in [1, {PRELOAD_STEPS_MAX}] (preload increments)"),
            ));
        }
        settings.preload_steps = n;
    }
    let a = &file.analysis;
    // Rolling needs the surface's curvature at each contact, and is not the paper's
    // model (docs/model.md 11.4).
    let rolling = a.rolling.unwrap_or(false);
    if rolling {
        if shape.is_none() {
            return Err(bad(
                "analysis.rolling",
                "rolling at the contacts needs the object's surface: give the object a shape (object.shape), or a beam".into(),
            ));
        }
        if matches!(object, ObjectSpec::Beam { fe: None, .. }) {
            return Err(bad(
                "analysis.rolling",
                "the paper's beam model (object.model = \"paper\") keeps each contact at one material point, as the paper does: rolling applies to the FE rod (object.model = \"fe\") and to objects with a shape".into(),
            ));
        }
    }
    let linear = match a.mode.as_deref() {
        None | Some("continuation") => false,
        Some("linear") => true,
        Some(m) => {
            return Err(bad(
                "analysis.mode",
                format!("'{m}' is not \"continuation\" or \"linear\""),
            ));
        }
    };
    // Ranges: crate::analysis::validate says why (a tolerance below round-off makes
    // the path endless, one near 1 is no control).
    for (name, v, slot, lo, hi) in [
        (
            "analysis.alpha_cap",
            a.alpha_cap,
            &mut settings.alpha_cap,
            f64::MIN_POSITIVE,
            f64::MAX,
        ),
        (
            "analysis.alpha_tolerance",
            a.alpha_tolerance,
            &mut settings.alpha_tolerance,
            f64::MIN_POSITIVE,
            ALPHA_TOLERANCE_MAX,
        ),
        (
            "analysis.step_tolerance",
            a.step_tolerance,
            &mut settings.step_tolerance,
            STEP_TOLERANCE_MIN,
            STEP_TOLERANCE_MAX,
        ),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(name, format!("{v} must be finite and > 0")));
            }
            if !(lo..=hi).contains(&v) {
                return Err(bad(name, format!("{v} must lie in [{lo:e}, {hi:e}]")));
            }
            *slot = v;
        }
    }
    // Physical tolerances (m): the floor is the round-off at this grasp's scale.
    let scale = crate::analysis::grasp_scale(&x_wo, &x0_oc);
    for (name, v, slot) in [
        (
            "analysis.ik_tolerance",
            a.ik_tolerance,
            &mut settings.ik_tolerance,
        ),
        (
            "analysis.track_tolerance",
            a.track_tolerance,
            &mut settings.track_tolerance,
        ),
    ] {
        if let Some(v) = v {
            if let Some(m) = crate::analysis::tolerance_problem(v, scale) {
                return Err(bad(name, m));
            }
            *slot = Some(v);
        }
    }
    let q_start = match &a.q_start {
        None => model.mid_configuration(),
        Some(q) => {
            crate::hand::check_configuration(model, q, true, src.clone(), "analysis.q_start")?;
            q.clone()
        }
    };

    // Directions.
    let mut directions = Vec::new();
    for (i, d) in file.directions.iter().enumerate() {
        let field = format!("direction[{i}]");
        let direction = match (d.force, d.wrench) {
            (Some(f), None) => Direction::force(f),
            (None, Some(w)) => Direction::wrench(w),
            _ => {
                return Err(bad(
                    &field,
                    "give exactly one of force (3 values, N) or wrench (6 values, N and N m)"
                        .into(),
                ));
            }
        };
        let w = direction.wrench_w;
        if let Some(m) = direction_problem(&direction, settings.alpha_cap) {
            return Err(bad(&field, m));
        }
        let name = d.name.clone().unwrap_or_else(|| {
            let v: Vec<String> = w
                .iter()
                .take(if d.force.is_some() { 3 } else { 6 })
                .map(|x| format!("{x:.3}"))
                .collect();
            format!("({})", v.join(", "))
        });
        directions.push(NamedDirection { name, direction });
    }

    let collision = match &shape {
        Some(_) => Some(std::sync::Arc::new(
            crate::planner::HandCollision::from_urdf(&hand.model, &hand.urdf_path)?,
        )),
        None => None,
    };

    Ok(Scenario {
        path: path.to_path_buf(),
        hand,
        object,
        x_wo,
        e_max,
        variants,
        fingers,
        x0_oc,
        shape,
        surface_points,
        mesh_repairs,
        collision,
        mu,
        kp,
        squeeze: Squeeze {
            lambda: s.lambda,
            pattern: s.pattern.clone(),
        },
        settings,
        linear,
        rolling,
        q_start,
        directions,
        search: file.search,
    })
}

/// The columns of `[[variant]]` tables: each overrides the named parameters of the
/// scenario (`young_modulus` or `material` for a beam of the paper's model, `lambda`,
/// `mu_scale`); `base` are the object's own columns, whose first gives the Young
/// modulus a variant does not override. Errors name `variant[k].<field>`.
fn variant_overrides(
    entries: &[VariantEntry],
    object: &ObjectSpec,
    base: &[Variant],
    x0_oc: &[Isometry3<f64>],
    kind: &str,
    bad: &dyn Fn(&str, String) -> Error,
) -> Result<Vec<Variant>> {
    let mut out = Vec::with_capacity(entries.len());
    for (k, v) in entries.iter().enumerate() {
        let field = |f: &str| format!("variant[{k}].{f}");
        let mut words = Vec::new();
        let mut e = base[0].young_modulus;
        let named = match (v.young_modulus, &v.material) {
            (Some(_), Some(_)) => {
                return Err(bad(
                    &field("material"),
                    "give young_modulus or material, not both".into(),
                ));
            }
            (Some(y), None) => {
                if let Some(m) = normal_positive_problem(y) {
                    return Err(bad(&field("young_modulus"), format!("{} Pa {m}", show(y))));
                }
                words.push(format!("E = {} GPa", y / 1e9));
                Some((y, "young_modulus"))
            }
            (None, Some(name)) => {
                let y = material_young_modulus(name).ok_or_else(|| {
                    let known: Vec<&str> = crate::object::MATERIALS.iter().map(|m| m.0).collect();
                    bad(
                        &field("material"),
                        format!("unknown material '{name}': known are {known:?}"),
                    )
                })?;
                words.push(format!("{name} (E = {} GPa)", y / 1e9));
                Some((y, "material"))
            }
            (None, None) => None,
        };
        if let Some((y, f)) = named {
            match object {
                ObjectSpec::Beam { j_z, fe: None, .. } => {
                    ObjectModel::beam(x0_oc.to_vec(), y, *j_z)
                        .map_err(|err| bad(&field(f), err.to_string()))?;
                }
                ObjectSpec::Beam { fe: Some(_), .. } => {
                    return Err(bad(
                        &field(f),
                        "the FE rod takes its moduli from object.young_modulus or object.material (one rod per modulus)".into(),
                    ));
                }
                _ => {
                    return Err(bad(
                        &field(f),
                        format!(
                            "a {kind} object has no Young modulus (only a beam's is a parameter)"
                        ),
                    ));
                }
            }
            e = Some(y);
        }
        if let Some(l) = v.lambda {
            if !(l.is_finite() && l > 0.0) {
                return Err(bad(
                    &field("lambda"),
                    format!("{l} N must be finite and > 0"),
                ));
            }
            words.push(format!("lambda = {l} N"));
        }
        if let Some(m) = v.mu_scale {
            if !(m.is_finite() && m >= 0.0) {
                return Err(bad(
                    &field("mu_scale"),
                    format!("{m} must be finite and >= 0"),
                ));
            }
            words.push(format!("mu x {m}"));
        }
        let label = match &v.label {
            Some(l) => l.clone(),
            None if words.is_empty() => base[0].label.clone(),
            None => words.join(", "),
        };
        out.push(Variant {
            label,
            young_modulus: e,
            lambda: v.lambda,
            mu_scale: v.mu_scale,
        });
    }
    Ok(out)
}

/// The shapes `object.shape` may name.
pub const SHAPES: [&str; 6] = ["box", "cylinder", "sphere", "capsule", "beam", "mesh"];

/// Most distance (as a fraction of the shape's size, [`Shape::size`]) from which a
/// contact given by a point alone is projected onto the surface: a point farther away
/// is more likely in the wrong frame or unit than meant.
pub const PROJECTION_REACH: f64 = 0.1;

type Bad<'a> = dyn Fn(&str, String) -> Error + 'a;
