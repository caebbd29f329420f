//! The constant kinematic model of a hand: fingers as serial chains from the URDF root
//! (frame W, the palm) to a tip link, and the independent joint variables q.
//!
//! Built once from a URDF ([`crate::hand::urdf`]) and never changed by the algorithms;
//! the per-configuration quantities live in [`crate::hand::HandData`].

use nalgebra::{Isometry3, Unit, Vector3};

/// How a joint moves its child link.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JointKind {
    /// Rotation about the axis by the joint value (rad). URDF `revolute` and
    /// `continuous` (the latter with infinite limits).
    Revolute,
    /// Translation along the axis by the joint value (m).
    Prismatic,
}

/// One independent joint variable: an entry of q. A URDF joint that mimics another is
/// not a variable of its own; it follows its source's variable.
#[derive(Debug, Clone, serde::Serialize)]
pub struct JointVar {
    /// URDF name of the (source) joint.
    pub name: String,
    /// Revolute (rad) or prismatic (m).
    pub kind: JointKind,
    /// Lower limit (rad or m); -infinity for a continuous joint. Where mimic joints
    /// follow this variable, their own limits are intersected in.
    pub lower: f64,
    /// Upper limit (rad or m); +infinity for a continuous joint, intersected likewise.
    pub upper: f64,
    /// URDF effort limit (N m or N); infinite when the URDF gives none.
    pub effort: f64,
    /// URDF velocity limit (rad/s or m/s), informative only.
    pub velocity: f64,
}

impl JointVar {
    /// Whether `value` lies within the limits, with a tolerance `tol` (rad or m).
    pub fn within_limits(&self, value: f64, tol: f64) -> bool {
        value >= self.lower - tol && value <= self.upper + tol
    }
}

/// A movable URDF joint on a finger's chain.
#[derive(Debug, Clone)]
pub struct ChainJoint {
    /// URDF joint name (for a mimic joint, its own name, not the source's).
    pub name: String,
    /// Fixed transform from the previous chain frame (W for the first joint, else the
    /// child frame of the previous movable joint) to this joint's frame, including every
    /// fixed joint in between.
    pub x_prev_j: Isometry3<f64>,
    /// Unit joint axis in the joint frame.
    pub axis_j: Unit<Vector3<f64>>,
    /// Revolute (rad) or prismatic (m).
    pub kind: JointKind,
    /// Index of the variable in q that drives this joint.
    pub var: usize,
    /// Joint value = `multiplier * q[var] + offset` (1 and 0 unless the joint is a mimic).
    pub multiplier: f64,
    /// Offset of a mimic joint (rad or m).
    pub offset: f64,
}

/// The pad at the end of a finger: a sphere fixed in the tip link.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Pad {
    /// Pad centre in the tip-link frame T (m).
    pub p_tpad: [f64; 3],
    /// Pad radius rho (m).
    pub radius: f64,
    /// Structural compliance of the pad along the contact normal, c_n (m/N).
    pub c_normal: f64,
    /// Structural compliance of the pad along each tangent, c_t (m/N).
    pub c_tangential: f64,
    /// Coulomb friction coefficient mu at the pad.
    pub mu: f64,
}

impl Default for Pad {
    fn default() -> Self {
        Pad {
            p_tpad: [0.0; 3],
            radius: 0.0,
            c_normal: 0.0,
            c_tangential: 0.0,
            mu: 0.0,
        }
    }
}

/// A finger: the serial chain from W to its tip link, and its pad.
#[derive(Debug, Clone)]
pub struct Finger {
    /// Finger name, unique in the hand.
    pub name: String,
    /// URDF link the finger is mounted on (S_k).
    pub base_link: String,
    /// URDF tip link (T_k).
    pub tip_link: String,
    /// Movable joints from W to the tip, in chain order (base to tip).
    pub joints: Vec<ChainJoint>,
    /// Fixed transform from the last movable joint's child frame (or W when the chain
    /// has none) to the tip link frame.
    pub x_last_t: Isometry3<f64>,
    /// Variables whose source joint lies on this finger's chain below the base, in chain
    /// order: the joints this finger's servo gains belong to.
    pub own_vars: Vec<usize>,
    /// The pad at its tip.
    pub pad: Pad,
    /// Structural compliance of the finger (links, transmission), m/N: an isotropic
    /// compliance c_s in series between the joints and the pad, so that C_tip of its
    /// contact is diag(c_t, c_t, c_n) + c_s I (docs/model.md section 1). 0 (rigid links)
    /// unless the hand file gives `structural_compliance`.
    pub structural_compliance: f64,
    /// What the finger's contact transmits (docs/model.md section 11.3): a point
    /// contact (the default) or a soft-finger contact with a torsional compliance and a
    /// torsional friction length (the hand file's `contact`, `torsional_compliance`,
    /// `friction_length`).
    pub contact: crate::contact::ContactModel,
}

/// A hand: fingers and joint variables. Frame W is the URDF root link.
#[derive(Debug, Clone)]
pub struct HandModel {
    /// The URDF's robot name.
    pub name: String,
    /// Fingers in the hand file's order.
    pub fingers: Vec<Finger>,
    /// The independent joint variables, in the order of q: finger by finger in the
    /// hand's finger order, each finger's joints from base to tip, each variable at its
    /// first occurrence.
    pub joints: Vec<JointVar>,
    /// Default servo gain k_p of each variable (N m/rad, or N/m for prismatic);
    /// NaN where no gain was given (a bare URDF).
    pub kp: Vec<f64>,
    /// Largest number of movable joints on one finger's chain (workspace sizing).
    pub max_chain_len: usize,
}

impl HandModel {
    /// Number of joint variables, n_q.
    pub fn nq(&self) -> usize {
        self.joints.len()
    }

    /// Index of the finger called `name`.
    pub fn finger_index(&self, name: &str) -> Option<usize> {
        self.fingers.iter().position(|f| f.name == name)
    }

    /// Index of the joint variable called `name` (a mimic joint's name resolves to its
    /// source's variable).
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        if let Some(i) = self.joints.iter().position(|j| j.name == name) {
            return Some(i);
        }
        self.fingers
            .iter()
            .flat_map(|f| f.joints.iter())
            .find(|j| j.name == name)
            .map(|j| j.var)
    }

    /// Mount the hand at the pose `x_wr` of its URDF root R in the world W: afterwards
    /// every chain, and so every tip pose, pad centre and Jacobian, is expressed in a W
    /// in which the palm sits at X_WR (X_WT becomes X_WR X_RT). The analysis works in W,
    /// so this is how a scene puts the hand somewhere other than the world origin (a
    /// hand on an arm, or a whole scene moved rigidly). Joint variables, limits and
    /// gains do not change.
    pub fn mount(&mut self, x_wr: &Isometry3<f64>) {
        for f in &mut self.fingers {
            // Each chain starts at the root: its first fixed transform is from R (or,
            // for a chain without movable joints, the tip's).
            match f.joints.first_mut() {
                Some(j) => j.x_prev_j = x_wr * j.x_prev_j,
                None => f.x_last_t = x_wr * f.x_last_t,
            }
        }
    }

    /// The centre of every joint's range (0 for an unbounded side), a configuration
    /// safely inside the limits.
    pub fn mid_configuration(&self) -> Vec<f64> {
        self.joints
            .iter()
            .map(|j| match (j.lower.is_finite(), j.upper.is_finite()) {
                (true, true) => 0.5 * (j.lower + j.upper),
                (true, false) => j.lower.max(0.0),
                (false, true) => j.upper.min(0.0),
                (false, false) => 0.0,
            })
            .collect()
    }
}

/// Largest length accepted in a hand model, m: joint origins (each coordinate), pad
/// centres and radii. A hand spans centimetres; a value beyond a kilometre is a unit
/// or typing error, and bounding it keeps every product and sum of the kinematics
/// finite (coordinates near 1e308 overflow to infinity in the first addition).
pub const MAX_LENGTH: f64 = 1e3;

/// Largest joint value accepted, rad or m: joint limits, mimic offsets and the joint
/// values of a configuration. 1000 rad is 159 turns (a joint that needs more is
/// `continuous`) and 1000 m no finger's stroke; the bound keeps FK finite.
pub const MAX_JOINT_VALUE: f64 = 1e3;

/// Range of the magnitude of a mimic joint's multiplier, composed along a chain of
/// mimics (value = multiplier * source + offset). Real hands use 0.01 to 10; 1e-6 and
/// 1e6 are far out, and keep the composed multiplier, the mimic's limits divided by it
/// and its Jacobian columns finite.
pub const MIMIC_MULTIPLIER_RANGE: (f64, f64) = (1e-6, 1e6);

/// Longest chain of mimics (a mimic of a mimic of ...) followed: real hands have one
/// level, rarely two. Bounding it keeps resolving a joint constant-time.
pub const MAX_MIMIC_DEPTH: usize = 16;

/// Most fingers a hand may have. Hands have 2 to 5; a grasp analysis with more than a
/// few dozen contacts is not what this library is for, and the bound keeps the checks
/// between fingers (names, shared joints) and the per-finger walks of the URDF small.
pub const MAX_FINGERS: usize = 64;
