//! One candidate grasp: its design (contact placement, gains, squeeze) and what its
//! evaluation reports (the reason it is infeasible, its margins and contacts).

use nalgebra::Isometry3;
use serde::Serialize;

use crate::analysis::{Binding, Grasp};
use crate::error::{Error, FeRodError, ObjectError, Result, Source};
use crate::io::Scenario;
use crate::shape::{Shape, SurfacePoint};

#[cfg(doc)]
use super::{check_grasp, evaluate_candidate};

/// Where a contact is on the object.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Placement {
    /// Where the scenario's `[[contact]]` puts it (an object without a shape).
    Given,
    /// A point on the object's shape (`Scenario::shape`), by its surface coordinates;
    /// on a beam, [`SurfacePoint::Side`] with h the axial position x (m, in O) and the
    /// angle of a named side ([`crate::shape::BEAM_SIDES`]).
    Surface {
        /// Where on the surface.
        point: SurfacePoint,
    },
}

/// A grasp design: what the planner chooses.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Design {
    /// Placement of each contact of the scenario, in its `[[contact]]` order.
    pub placements: Vec<Placement>,
    /// Servo gain of every joint variable of the hand, in q order (N m/rad, or N/m for
    /// prismatic joints).
    pub kp: Vec<f64>,
    /// Squeeze intensity lambda (N): the push of the finger that pushes hardest.
    pub lambda: f64,
    /// X_WO: where the object sits in the hand frame W (the scenario's pose, unless
    /// the search moves it: [`super::PoseRange`]).
    #[serde(skip)]
    pub x_wo: Isometry3<f64>,
}

impl Design {
    /// The scenario's own grasp: its contacts (by their surface points when the object
    /// has a shape, the beam included), gains and squeeze.
    pub fn from_scenario(scenario: &Scenario) -> Self {
        let placements = (0..scenario.x0_oc.len())
            .map(
                |i| match (&scenario.shape, scenario.surface_points.get(i)) {
                    (Some(_), Some(&point)) => Placement::Surface { point },
                    _ => Placement::Given,
                },
            )
            .collect();
        Design {
            placements,
            kp: scenario.kp.clone(),
            lambda: scenario.squeeze.lambda,
            x_wo: scenario.x_wo,
        }
    }

    /// Whether the design fits the scenario (sizes, finite positive values, beam
    /// placements on the beam). Errors name the field of the design.
    pub fn check(&self, scenario: &Scenario) -> Result<()> {
        let bad = |f: String, m: String| Error::input(Source::Api, f, m);
        let n = scenario.fingers.len();
        if self.placements.len() != n {
            return Err(bad(
                "design.placements".into(),
                format!(
                    "expected {n} (one per contact), got {}",
                    self.placements.len()
                ),
            ));
        }
        let nq = scenario.hand.model.nq();
        if self.kp.len() != nq {
            return Err(bad(
                "design.kp".into(),
                format!(
                    "expected {nq} gains (one per joint variable), got {}",
                    self.kp.len()
                ),
            ));
        }
        for (j, &k) in self.kp.iter().enumerate() {
            if let Some(m) = crate::analysis::validate::gain_problem(k) {
                return Err(bad(
                    format!("design.kp[{j}]"),
                    format!("{} {m}", crate::analysis::validate::show(k)),
                ));
            }
        }
        let t = self.x_wo.translation.vector;
        let q = self.x_wo.rotation.coords;
        if !(t.iter().chain(q.iter()).all(|v| v.is_finite())) {
            return Err(bad(
                "design.x_wo".into(),
                "the object's pose must be finite".into(),
            ));
        }
        if !(self.lambda.is_finite() && self.lambda > 0.0) {
            return Err(bad(
                "design.lambda".into(),
                format!("{} N must be finite and > 0", self.lambda),
            ));
        }
        for (i, p) in self.placements.iter().enumerate() {
            let Placement::Surface { point } = p else {
                continue;
            };
            let shape = scenario.shape.as_ref().ok_or_else(|| {
                bad(
                    format!("design.placements[{i}]"),
                    "a surface placement on an object without a shape".into(),
                )
            })?;
            // The beam's chart names its axial coordinate x, as its [[contact]] does.
            if let (Shape::Beam { length, .. }, SurfacePoint::Side { h: x, .. }) = (shape, point)
                && !(x.is_finite() && x.abs() <= 0.5 * length)
            {
                return Err(bad(
                    format!("design.placements[{i}].x"),
                    format!("x = {x} m is off the beam (|x| <= {})", 0.5 * length),
                ));
            }
            crate::shape::check_point(shape, point).map_err(|e| match e {
                Error::Input { message, .. } => {
                    bad(format!("design.placements[{i}].point"), message)
                }
                other => other,
            })?;
        }
        Ok(())
    }

    /// The undeformed contact frames X0_OC (in O) of the design.
    /// Errors: a surface placement on an object without a shape, or off its surface.
    pub fn contact_frames(&self, scenario: &Scenario) -> Result<Vec<Isometry3<f64>>> {
        self.placements
            .iter()
            .zip(&scenario.x0_oc)
            .map(|(pl, x0)| match pl {
                Placement::Given => Ok(*x0),
                Placement::Surface { point } => {
                    let shape = scenario.shape.as_ref().ok_or_else(|| {
                        Error::input(
                            Source::Api,
                            "design.placements",
                            "a surface placement on an object without a shape",
                        )
                    })?;
                    crate::shape::surface_frame(shape, point)
                }
            })
            .collect()
    }

    /// The grasp of the design: the object model on its contacts (a beam with the
    /// scenario's first Young modulus), its gains, the scenario's friction and pose.
    /// Errors: a layout the object model does not cover.
    pub fn grasp<'s>(&self, scenario: &'s Scenario) -> Result<Grasp<'s>> {
        let x0 = self.contact_frames(scenario)?;
        let object =
            scenario
                .object
                .model(x0, scenario.variants[0].young_modulus, scenario.e_max)?;
        Ok(Grasp {
            hand: &scenario.hand.model,
            object,
            fingers: scenario.fingers.clone(),
            x_wo: self.x_wo,
            kp: self.kp.clone(),
            mu: scenario.mu.clone(),
        })
    }
}

/// Why a candidate is infeasible.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Reason {
    /// Inverse kinematics cannot reach a contact within the joint limits (at placement
    /// or while following the object during the preload).
    Unreachable,
    /// A finger is at a singular configuration at its contact.
    Singular,
    /// The preload stores more than E_max in the object.
    Energy,
    /// The object model does not cover the contact layout (for a beam: not two
    /// supports on one side and the load between them on the other).
    Layout,
    /// No squeezing grasp on these contacts (the pattern pulls or leaves a cone).
    NoSqueeze,
    /// The grasp stiffness is not positive definite.
    Unstable,
    /// A link of the hand other than a pad link intersects the object.
    Collision,
    /// Any other failure of the evaluation.
    Other,
}

impl Reason {
    /// Every reason, in the order of reports.
    pub const ALL: [Reason; 8] = [
        Reason::Unreachable,
        Reason::Singular,
        Reason::Energy,
        Reason::Layout,
        Reason::NoSqueeze,
        Reason::Unstable,
        Reason::Collision,
        Reason::Other,
    ];

    /// The reason of an evaluation error: an exhaustive match on the typed causes, so
    /// that a new error variant must be given its reason here (nothing falls through
    /// to a catch-all, and no message text is read).
    pub fn of(e: &Error) -> Reason {
        match e {
            Error::Unreachable { .. }
            | Error::ContactsUnreachable { .. }
            | Error::CannotFollow { .. } => Reason::Unreachable,
            Error::RigidFinger { .. } => Reason::Singular,
            Error::Collision { .. } => Reason::Collision,
            Error::PreloadEnergy { .. } => Reason::Energy,
            Error::Object(o) => match o {
                ObjectError::Layout(_) => Reason::Layout,
                ObjectError::Rolling { .. }
                | ObjectError::YoungModulus { .. }
                | ObjectError::SecondMoment { .. }
                | ObjectError::BendingStiffness { .. }
                | ObjectError::MatrixShape { .. }
                | ObjectError::MatrixNonFinite
                | ObjectError::MatrixNotSymmetric { .. }
                | ObjectError::MatrixNotPositiveSemiDefinite { .. }
                | ObjectError::StiffnessCount { .. }
                | ObjectError::RigidCoupling { .. }
                | ObjectError::StiffnessEntry { .. }
                | ObjectError::StiffnessNotPositiveDefinite { .. } => Reason::Other,
                // The FE rod: contacts that the rod cannot carry are the layout's fault.
                ObjectError::FeRod(r) => match r {
                    FeRodError::ContactCount { .. }
                    | FeRodError::OffRod { .. }
                    | FeRodError::OffSurface { .. }
                    | FeRodError::NotInwardNormal { .. }
                    | FeRodError::OneSided => Reason::Layout,
                    FeRodError::Size { .. }
                    | FeRodError::TubeInner { .. }
                    | FeRodError::Modulus { .. }
                    | FeRodError::PoissonRatio { .. }
                    | FeRodError::Elements { .. }
                    | FeRodError::AccuracyNotReached { .. }
                    | FeRodError::AllowableStress { .. }
                    | FeRodError::Singular
                    | FeRodError::Overflow => Reason::Other,
                },
            },
            Error::PatternNotInternal { .. }
            | Error::PatternPulls { .. }
            | Error::PatternOutsideCone { .. }
            | Error::NoPush => Reason::NoSqueeze,
            Error::ComplianceNotPositiveDefinite { .. }
            | Error::GraspStiffnessNotPositiveDefinite
            | Error::GeometricStiffnessCancels => Reason::Unstable,
            Error::SqueezeUnbounded { .. }
            | Error::FramesUnsettled { .. }
            | Error::Stalled { .. }
            | Error::RankChanged { .. }
            | Error::Io { .. }
            | Error::Input { .. }
            | Error::Output { .. }
            | Error::Environment(_)
            | Error::NonFinite { .. }
            | Error::Internal(_) => Reason::Other,
        }
    }

    /// Its name in reports and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Reason::Unreachable => "unreachable",
            Reason::Singular => "singular",
            Reason::Energy => "energy",
            Reason::Layout => "layout",
            Reason::NoSqueeze => "no_squeeze",
            Reason::Unstable => "unstable",
            Reason::Collision => "collision",
            Reason::Other => "other",
        }
    }
}

/// An infeasible candidate: the reason and the evaluator's message.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Infeasible {
    /// Why.
    pub reason: Reason,
    /// The evaluator's message.
    pub message: String,
}

impl Infeasible {
    pub(super) fn of(e: &Error) -> Self {
        Infeasible {
            reason: Reason::of(e),
            message: e.to_string(),
        }
    }
}

/// alpha_max along one task direction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DirectionResult {
    /// The task direction's name.
    pub name: String,
    /// alpha_max (units of the direction times alpha: N for a unit force).
    pub alpha_max: f64,
    /// The required magnitude s_j (same units).
    pub required: f64,
    /// alpha_max / s_j: at least 1 when the grasp withstands the requirement.
    pub margin: f64,
    /// The binding constraint.
    pub binding: Binding,
    /// The binding constraint in words, e.g. "friction at contact 1 (f2)".
    pub limit: String,
}

/// A contact of a candidate, in O.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContactReport {
    /// The finger touching it.
    pub finger: String,
    /// Beam: the axial position (m, in O).
    pub x: Option<f64>,
    /// Beam: the side touched (`"+y"`, `"-y"`, `"+z"`, `"-z"`: the outward normal in O).
    pub side: Option<&'static str>,
    /// An object with a shape other than the beam (and a beam contact off its four
    /// named sides): the contact's surface coordinates (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub surface: Option<SurfacePoint>,
    /// The undeformed contact point p_OC (m, in O).
    pub p_oc: [f64; 3],
    /// The inward unit normal z_C (in O): the direction the finger pushes.
    pub normal_oc: [f64; 3],
}

/// The gain of one joint variable.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointGain {
    /// The joint variable's URDF name.
    pub joint: String,
    /// Servo gain (N m/rad, or N/m for prismatic joints).
    pub kp: f64,
    /// The factor on the scenario's gain.
    pub scale: f64,
}

/// Where a candidate came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// The global quasi-random sampling.
    Global,
    /// The local refinement around the best candidates.
    Refine,
    /// A single evaluation ([`evaluate_candidate`]).
    Single,
}

/// A feasible, fully evaluated candidate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Candidate {
    /// Position in the planner's evaluation order (0 for a single evaluation); ties in
    /// score are broken by it, the earlier first.
    pub index: usize,
    /// Global sampling, refinement, or a single evaluation.
    pub phase: Phase,
    /// The worst-case margin min_j alpha_max(d_j) / s_j.
    pub score: f64,
    /// Index in `directions` of the direction that gives the score.
    pub worst: usize,
    /// Squeeze intensity lambda (N).
    pub lambda: f64,
    /// Elastic energy stored in the object at the end of the preload (J).
    pub energy: f64,
    /// Its contacts, in contact order.
    pub contacts: Vec<ContactReport>,
    /// Gains of every joint variable of the hand, in q order.
    pub gains: Vec<JointGain>,
    /// One result per task direction, in the task's order.
    pub directions: Vec<DirectionResult>,
    /// Contact forces at the end of the preload, per contact (f_x, f_y, f_z) in its
    /// contact frame (N).
    pub preload_forces: Vec<[f64; 3]>,
    /// Where the object sits in the hand, X_WO, when the search chose it
    /// (`[search.object_pose]`); absent otherwise (the scenario's pose, also in
    /// `design.x_wo`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub object_pose: Option<Box<crate::pose::Pose>>,
    /// The design, to re-check or execute the grasp ([`check_grasp`]); not serialised
    /// (`contacts`, `gains` and `lambda` carry it).
    #[serde(skip)]
    pub design: Design,
}

/// The outcome of evaluating a candidate.
// Not boxed: a feasible outcome is moved once into the ranking, and most outcomes of a
// run are feasible or pruned, so a box would only add an allocation per candidate.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum Outcome {
    /// Feasible and evaluated along every direction.
    Feasible(Candidate),
    /// Placement, preload or an evaluation failed.
    Infeasible(Infeasible),
    /// Feasible, but its evaluation stopped early: its margin along some direction
    /// (`bound`, an upper bound of its score) was already no better than the planner's
    /// ranking needs. Only the planner prunes.
    Pruned {
        /// An upper bound of its score (dimensionless).
        bound: f64,
    },
}

/// The result of checking a grasp against a list of directions.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// min_j alpha_max(d_j) / s_j.
    pub score: f64,
    /// Whether every direction's alpha_max reaches its required magnitude (score >= 1).
    pub holds: bool,
    /// One result per direction, in the order given.
    pub directions: Vec<DirectionResult>,
}
