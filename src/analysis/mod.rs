//! Stability analysis (docs/model.md sections 2, 4 and 5): the preload, the quasi-static
//! response to a disturbance ramp, and alpha_max.
//!
//! The constant problem is a [`Grasp`] (hand, object, which finger touches which
//! contact, gains, friction, the object's pose). [`preload`] squeezes it and returns
//! the [`Preloaded`] starting state; [`alpha_max`] ramps a disturbance along a
//! [`Direction`] from there on a preallocated [`Workspace`], and [`alpha_max_linear`]
//! gives the closed form of linear mode (geometry frozen), the oracle for the
//! continuation.

mod constraints;
mod continuation;
mod crossing;
mod dopri;
mod evaluate;
mod linear;
mod optimal;
mod preload;
mod rolling;
pub mod validate;

pub use constraints::{
    Binding, ConstraintKind, UNCONTROLLABLE_REMEDY, describe_wrench, label, result_label,
};
pub use continuation::{AlphaMax, LimitState, Stepping, alpha_max, integrate_to};
#[doc(hidden)]
pub use evaluate::evaluate_preloaded;
pub use evaluate::{State, Workspace};
pub use linear::alpha_max_linear;
pub use optimal::{
    DirectionRef, Infeasibility, LinearMargin, OptimalSqueeze, SolverReport, SqueezeOptions,
    SqueezeStatus, linear_margin, optimal_squeeze, optimal_squeeze_with,
};
pub use preload::{Preloaded, Squeeze, preload};

use nalgebra::{Isometry3, Vector6};

use crate::hand::{HandModel, IkSettings};
use crate::object::ObjectModel;

/// The constant data of one grasp.
#[derive(Debug, Clone)]
pub struct Grasp<'h> {
    /// The hand holding the object.
    pub hand: &'h HandModel,
    /// The object model on this grasp's contact layout (holds the undeformed contact
    /// frames X0_OC, C_obj and E_max).
    pub object: ObjectModel,
    /// `fingers[i]` is the finger touching contact i.
    pub fingers: Vec<usize>,
    /// X_WO: pose of the object in W before any load (m).
    pub x_wo: Isometry3<f64>,
    /// Servo gain of every joint variable (N m/rad, or N/m for prismatic).
    pub kp: Vec<f64>,
    /// Friction coefficient at each contact.
    pub mu: Vec<f64>,
}

impl Grasp<'_> {
    /// Number of contacts n.
    pub fn n_contacts(&self) -> usize {
        self.fingers.len()
    }
}

/// A disturbance direction d_W: a wrench (force N; moment N m about O's origin) in W,
/// used as given (not normalised). alpha scales it: w_ext,W = alpha d_W.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Direction {
    /// (force N; moment N m about O's origin) in W per unit alpha.
    pub wrench_w: Vector6<f64>,
}

impl Direction {
    /// A pure force direction (N per unit alpha) in W.
    pub fn force(f: [f64; 3]) -> Self {
        Direction {
            wrench_w: Vector6::new(f[0], f[1], f[2], 0.0, 0.0, 0.0),
        }
    }

    /// A wrench direction (force; moment) in W.
    pub fn wrench(w: [f64; 6]) -> Self {
        Direction {
            wrench_w: Vector6::from_row_slice(&w),
        }
    }
}

/// A direction of a task with the magnitude the grasp must withstand along it.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskDirection {
    /// Name for reports.
    pub name: String,
    /// Unit (or as given) direction, wrench in W.
    pub direction: Direction,
    /// Required magnitude s_j (units of alpha: N for a unit force direction), > 0.
    /// A grasp's margin along this direction is alpha_max / s_j.
    pub required: f64,
}

/// Settings of the analysis.
#[derive(Debug, Clone, Copy)]
pub struct Settings {
    /// Geometry updated along the path (docs/model.md section 2). `false` freezes G, J, K
    /// and the load's frame at the preloaded state: the continuation then follows
    /// linear mode exactly.
    pub update_geometry: bool,
    /// Search ceiling alpha_cap (units of the direction: N for a unit force).
    pub alpha_cap: f64,
    /// Relative tolerance on alpha_max (the final bracket's width over alpha).
    pub alpha_tolerance: f64,
    /// Step control: the largest allowed local error of a step, relative to the
    /// largest preload contact force (dimensionless). The estimate is that of the
    /// embedded fourth-order result while the path advances with the fifth-order one
    /// (the Dormand-Prince pair, docs/model.md sections 2.6 and 2.7). The default 1e-7
    /// keeps the error in alpha_max, the bracket's included, at <= 5e-7 relative on
    /// every benchmark set of tests/accuracy_tight.rs (worst 1.6e-7, on the LEAP hand's
    /// sphere, which turns as it is loaded).
    pub step_tolerance: f64,
    /// Number of preload increments (docs/model.md section 4).
    pub preload_steps: usize,
    /// Inverse kinematics used for placement and preload: its iteration counts and
    /// restarts. Its `tolerance` is not used by the analysis, which takes
    /// [`Settings::ik_tolerance`] (placement) and [`Settings::track_tolerance`]
    /// (preload) instead, both tied to the grasp's scale by default.
    pub ik: IkSettings,
    /// Placement tolerance (m): each pad centre within this distance of its target.
    /// `None`: [`IK_TOLERANCE_REL`] times the grasp's scale L ([`grasp_scale`]), 1e-10
    /// m for a grasp 0.1 m from the palm's origin. A value below the round-off at the
    /// grasp's scale ([`min_ik_tolerance`]) is refused.
    pub ik_tolerance: Option<f64>,
    /// Preload tracking tolerance (m): as the squeeze compresses the pads, each pad's
    /// material point must follow its target (the deformed contact plus the pad's
    /// compression) to within this distance. A finger with fewer than three degrees
    /// of freedom follows in the least-squares sense; what it cannot follow (at most
    /// this) is taken up by the pad and reported ([`Preloaded::untracked`]). `None`:
    /// [`TRACK_TOLERANCE_REL`] times the pad deformation at the squeeze,
    /// lambda max_i (c_n,i + c_s,i), and at least the placement tolerance.
    pub track_tolerance: Option<f64>,
}

/// Default placement tolerance relative to the grasp's scale L (m/m).
pub const IK_TOLERANCE_REL: f64 = 1e-9;

/// Default preload tracking tolerance relative to the pad deformation at the squeeze.
pub const TRACK_TOLERANCE_REL: f64 = 1e-2;

/// Scale of a grasp (m): the largest distance of a contact from W's origin, at least
/// 1 mm. Positions of that size carry a round-off of about 1e-16 L, which bounds the
/// tolerances that inverse kinematics can meet.
pub fn grasp_scale(x_wo: &Isometry3<f64>, x_oc: &[Isometry3<f64>]) -> f64 {
    x_oc.iter()
        .map(|x| (x_wo * x).translation.vector.norm())
        .fold(1e-3, f64::max)
}

/// The smallest placement or tracking tolerance (m) that inverse kinematics can meet at
/// the grasp scale `scale` (m): 1000 ulps of the coordinates, since forward kinematics
/// through a chain of a few links accumulates several ulps per link.
pub fn min_ik_tolerance(scale: f64) -> f64 {
    1e3 * f64::EPSILON * scale
}

impl Settings {
    /// The placement tolerance for a grasp at scale `scale` (m, [`grasp_scale`]): the
    /// given [`Settings::ik_tolerance`], or the default. Errors when the given value is
    /// not finite and positive or is below [`min_ik_tolerance`], with the smallest that
    /// works.
    pub fn placement_tolerance(&self, scale: f64) -> crate::Result<f64> {
        match self.ik_tolerance {
            None => Ok(IK_TOLERANCE_REL * scale),
            Some(t) => tolerance_problem(t, scale).map_or(Ok(t), |m| {
                Err(validate::api_error("settings.ik_tolerance", m))
            }),
        }
    }

    /// Inverse kinematics settings of placement for a grasp at scale `scale` (m).
    pub fn placement_ik(&self, scale: f64) -> crate::Result<IkSettings> {
        Ok(IkSettings {
            tolerance: self.placement_tolerance(scale)?,
            ..self.ik
        })
    }
}

/// What is wrong with a placement or tracking tolerance `t` (m) at grasp scale `scale`
/// (m), if anything.
pub fn tolerance_problem(t: f64, scale: f64) -> Option<String> {
    let floor = min_ik_tolerance(scale);
    if !(t.is_finite() && t > 0.0) {
        Some(format!("{t} must be a finite length > 0 (m)"))
    } else if t < floor {
        Some(format!(
            "{t:e} m is below the round-off of positions at this grasp's scale ({scale:.3} m from the palm's origin): the smallest value that works is {floor:.3e} m"
        ))
    } else if t > scale {
        Some(format!(
            "{t:e} m is larger than the grasp itself ({scale:.3} m from the palm's origin)"
        ))
    } else {
        None
    }
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            update_geometry: true,
            alpha_cap: 1.0e4,
            alpha_tolerance: 1.0e-6,
            step_tolerance: 1.0e-7,
            preload_steps: 10,
            ik: IkSettings::default(),
            ik_tolerance: None,
            track_tolerance: None,
        }
    }
}
