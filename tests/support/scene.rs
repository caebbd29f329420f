//! Random grasps of the paper's layout for the property and robustness tests: the
//! bundled three-finger `robots/paper_hand` holding an object at three contacts, one
//! load contact on O's +y side between two supports on the -y side (the layout the
//! beam model covers, docs/model.md section 3), so that the same contacts can be given to a
//! rigid, a compliance-matrix or a beam object.
//!
//! Everything is built in code (no scenario file), so that each property can change one
//! quantity (mu, the squeeze, the compliances, where the whole scene sits) and keep the
//! rest. Only what a grasp needs to be *valid* is constrained here (contacts within the
//! paper hand's reach, gains and compliances of the orders of robots/README.md); whether
//! a drawn grasp is valid is decided by the library (typed errors), see [`Invalid`].

// Each test binary uses part of this module.
#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::OnceLock;

use graspwell::Error;
use graspwell::analysis::{Direction, Grasp, Preloaded, Settings, Squeeze, State, preload};
use graspwell::grasp::contact_frame;
use graspwell::hand::{HandModel, load_hand};
use graspwell::object::{ObjectModel, circle_second_moment};
use nalgebra::{DMatrix, Isometry3, Point3, Translation3, UnitQuaternion, Vector3, Vector6};

/// Beam radius (m): the paper's 10 mm rod.
pub const RADIUS: f64 = 0.005;

/// The paper hand as loaded from `robots/paper_hand.toml` (once per test binary).
pub fn paper_hand() -> &'static HandModel {
    static HAND: OnceLock<HandModel> = OnceLock::new();
    HAND.get_or_init(|| {
        let path = repo_root().join("robots/paper_hand.toml");
        load_hand(&path)
            .expect("robots/paper_hand.toml loads")
            .model
    })
}

/// Which object model holds the contacts.
#[derive(Debug, Clone, PartialEq)]
pub enum ObjectSpec {
    Rigid,
    /// C_obj = diag(d) + coupling, in contact frames (m/N); `coupling` (81 entries in
    /// [-1, 1]) is B, and the coupling term is 0.5 min(d) B B^T / 9, positive
    /// semi-definite whatever B, so the whole C_obj is symmetric positive definite.
    Matrix {
        diag: Vec<f64>,
        coupling: Vec<f64>,
    },
    /// The paper's beam of diameter 2 RADIUS and Young modulus `e` (Pa).
    Beam {
        e: f64,
    },
}

/// Everything that defines one grasp and its disturbance directions.
#[derive(Debug, Clone)]
pub struct Scene {
    /// Axial positions (m, in O) of the load contact x1 and of the supports x2 < x3.
    pub x: [f64; 3],
    /// p_WO (m) and a roll of O about its own x (the beam axis, rad).
    pub p_wo: [f64; 3],
    pub roll: f64,
    pub object: ObjectSpec,
    /// Servo gain of each of the nine joints (N m/rad).
    pub kp: Vec<f64>,
    /// Pad compliance (normal, tangential) of each finger (m/N).
    pub pads: [[f64; 2]; 3],
    pub mu: [f64; 3],
    /// Squeeze lambda (N).
    pub lambda: f64,
    /// Factor on the URDF's joint effort limits (5 N m on the paper hand), 1 for the
    /// hand as bundled; smaller makes the motors, not friction, the limit of some grasps.
    pub effort: f64,
    /// Disturbance wrench directions (N; N m about O's origin) in W.
    pub dirs: Vec<[f64; 6]>,
}

/// A hand with this scene's pads (the gains live in the [`Grasp`]).
pub fn scene_hand(sc: &Scene) -> HandModel {
    let mut h = paper_hand().clone();
    for (k, p) in sc.pads.iter().enumerate() {
        h.fingers[k].pad.c_normal = p[0];
        h.fingers[k].pad.c_tangential = p[1];
    }
    for j in &mut h.joints {
        j.effort *= sc.effort;
    }
    h
}

/// Undeformed contact frames in O: C_1 (finger f1) the load on +y pushing -y, C_2, C_3
/// (f2, f3) the supports on -y pushing +y; x of every frame along the beam axis.
pub fn contact_frames(x: [f64; 3]) -> Vec<Isometry3<f64>> {
    let ax = Vector3::x();
    vec![
        contact_frame(Point3::new(x[0], RADIUS, 0.0), &-Vector3::y(), &ax),
        contact_frame(Point3::new(x[1], -RADIUS, 0.0), &Vector3::y(), &ax),
        contact_frame(Point3::new(x[2], -RADIUS, 0.0), &Vector3::y(), &ax),
    ]
}

/// The object model of a scene on its contacts, no energy limit.
pub fn object_model(sc: &Scene) -> ObjectModel {
    let frames = contact_frames(sc.x);
    match &sc.object {
        ObjectSpec::Rigid => ObjectModel::rigid(frames),
        ObjectSpec::Matrix { diag, coupling } => {
            let b = DMatrix::from_row_slice(9, 9, coupling);
            let dmin = diag.iter().copied().fold(f64::INFINITY, f64::min);
            let c = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(diag))
                + (&b * b.transpose()) * (0.5 * dmin / 9.0);
            ObjectModel::matrix(frames, c)
                .expect("C_obj is symmetric positive definite by construction")
        }
        ObjectSpec::Beam { e } => ObjectModel::beam(frames, *e, circle_second_moment(2.0 * RADIUS))
            .expect("the two-against-one layout is a beam layout"),
    }
}

/// X_WO of a scene.
pub fn x_wo(sc: &Scene) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(sc.p_wo[0], sc.p_wo[1], sc.p_wo[2]),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), sc.roll),
    )
}

/// The grasp of a scene on `hand` (from [`scene_hand`]).
pub fn grasp<'h>(sc: &Scene, hand: &'h HandModel) -> Grasp<'h> {
    Grasp {
        hand,
        object: object_model(sc),
        fingers: vec![0, 1, 2],
        x_wo: x_wo(sc),
        kp: sc.kp.clone(),
        mu: sc.mu.to_vec(),
    }
}

pub fn squeeze(lambda: f64) -> Squeeze {
    Squeeze {
        lambda,
        pattern: None,
    }
}

pub fn directions(sc: &Scene) -> Vec<Direction> {
    sc.dirs.iter().map(|d| Direction::wrench(*d)).collect()
}

/// Why a drawn grasp is not a valid one: the library's typed refusals. Anything else
/// (another error, a panic) is a failure of the test.
#[derive(Debug)]
pub struct Invalid(pub String);

/// Whether `e` is one of the library's named reasons for a grasp that cannot be made:
/// contacts out of reach, a finger that cannot follow the preload, a singular finger,
/// a squeeze pattern without push or outside a cone, a compliance that is not positive
/// definite, an unstable grasp.
pub fn is_named_refusal(e: &Error) -> bool {
    matches!(
        e,
        Error::Unreachable { .. }
            | Error::ContactsUnreachable { .. }
            | Error::CannotFollow { .. }
            | Error::RigidFinger { .. }
            | Error::FramesUnsettled { .. }
            | Error::PatternPulls { .. }
            | Error::PatternOutsideCone { .. }
            | Error::NoPush
            | Error::ComplianceNotPositiveDefinite { .. }
            | Error::GraspStiffnessNotPositiveDefinite
            | Error::GeometricStiffnessCancels
    )
}

/// Preload a grasp; a named refusal is [`Invalid`], any other error panics (a bug).
pub fn try_preload(g: &Grasp, lambda: f64, settings: &Settings) -> Result<Preloaded, Invalid> {
    try_preload_with(g, &squeeze(lambda), settings)
}

/// [`try_preload`] with a given squeeze (intensity and pattern).
pub fn try_preload_with(
    g: &Grasp,
    squeeze: &Squeeze,
    settings: &Settings,
) -> Result<Preloaded, Invalid> {
    let q0 = g.hand.mid_configuration();
    match preload(g, squeeze, &q0, settings) {
        Ok(p) => Ok(p),
        Err(e) if is_named_refusal(&e) => Err(Invalid(e.to_string())),
        Err(e) => panic!("preload failed with an error that names no physical cause: {e}"),
    }
}

/// Net wrench (F; M about O's origin, in O) of the contact forces of a state, computed
/// here from scratch: the contact points from the object model at the state's forces
/// and load (the beam bends under both), the wrench of each force summed contact by
/// contact, plus the world-fixed load alpha d rotated into the state's O. For a state
/// in equilibrium it is zero (docs/model.md section 2: G f + w_ext,O = 0).
pub fn equilibrium_residual(g: &Grasp, dir: &Direction, s: &State) -> (Vector6<f64>, f64) {
    let r_ow = s.x_wo.rotation.inverse();
    let d = dir.wrench_w;
    let wf = r_ow * Vector3::new(d[0], d[1], d[2]) * s.alpha;
    let wm = r_ow * Vector3::new(d[3], d[4], d[5]) * s.alpha;
    let mut frames = g.object.x0_oc.clone();
    g.object.contact_frames(&s.f_o, &wf, &mut frames);
    let (mut rf, mut rm) = (wf, wm);
    // Scale of the terms summed: what round-off is relative to.
    let mut scale = wf.norm() + wm.norm();
    for (x, f) in frames.iter().zip(&s.f_o) {
        rf += f;
        let m = x.translation.vector.cross(f);
        rm += m;
        scale += f.norm() + m.norm();
    }
    (Vector6::new(rf.x, rf.y, rf.z, rm.x, rm.y, rm.z), scale)
}

/// The repository root: the manifest directory of the test's package, whose tests are
/// either the library's (the root) or the command line's (`cli/`, one level down).
fn repo_root() -> PathBuf {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    if manifest.ends_with("cli") {
        manifest.parent().expect("cli/ has a parent").to_path_buf()
    } else {
        manifest
    }
}
