//! What a controller needs to execute a grasp, and the versioned JSON envelope of every
//! report graspwell writes (`docs/output.md` documents each field).
//!
//! [`GraspReport`] is built from a placed and preloaded grasp ([`Grasp`] and
//! [`Preloaded`], docs/model.md sections 4.2 to 4.4) and its alpha_max results: the
//! joint posture at contact and after the preload, the servo set-points q_ref of (M10),
//! the joint torques tau = J^T f, every contact's point, normal and frame in O and in W
//! with its preload force, the object pose X_WO in W (the hand's base frame, docs/model.md
//! section 1.1), and per direction alpha_max with its binding constraint. Units are SI:
//! m, rad, N, N m. The command line (`graspwell evaluate`, `graspwell plan`) and the
//! Python package print the same report.

use nalgebra::{Isometry3, Matrix3, Matrix3xX, Point3, Vector3};
use serde::Serialize;

use crate::analysis::{Binding, ConstraintKind, Direction, Grasp, Preloaded, label};
use crate::error::{Error, Result};
use crate::hand::{
    HandData, HandModel, JointKind, for_each_angular_jacobian_column, forward_kinematics,
    point_jacobian,
};

/// Version of every JSON format graspwell writes (`"version"` beside `"format"`). It
/// rises when a field is removed, renamed or changes meaning or unit; adding a field
/// keeps it (readers must ignore fields they do not know). `docs/output.md` states the
/// policy.
pub const FORMAT_VERSION: u32 = 1;

/// A report with its format's name and version in front: `{"format":
/// "graspwell.<kind>", "version": 1, ...the report's own fields}`.
#[derive(Debug, Clone, Serialize)]
pub struct Versioned<T: Serialize> {
    /// `graspwell.<kind>`: which report this is (e.g. `graspwell.evaluate`).
    pub format: String,
    /// [`FORMAT_VERSION`].
    pub version: u32,
    /// The report's own fields, at the same level as `format` and `version`.
    #[serde(flatten)]
    pub body: T,
}

impl<T: Serialize> Versioned<T> {
    /// `body` as format `graspwell.<kind>`, at the current version.
    pub fn new(kind: &str, body: T) -> Self {
        Versioned {
            format: format!("graspwell.{kind}"),
            version: FORMAT_VERSION,
            body,
        }
    }
}

pub use crate::pose::Pose;

fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// One joint variable of the hand (an entry of q) at the grasp.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointState {
    /// URDF name of the joint (a mimic joint follows it: `graspwell hand --json`).
    pub name: String,
    /// Revolute (values rad, torques N m, gain N m/rad) or prismatic (m, N, N/m).
    pub kind: JointKind,
    /// The finger whose servo drives it (`None` for a joint no finger owns).
    pub finger: Option<String>,
    /// q at contact: the placement of docs/model.md section 4.2, pads touching the
    /// undeformed object, before the squeeze (rad or m).
    pub q_contact: f64,
    /// q after the preload: the equilibrium posture holding the squeeze, pads
    /// compressed (section 4.3; rad or m).
    pub q_preload: f64,
    /// The servo set-point to command, q_ref = q_preload + tau / k_p (M10) (rad or m).
    pub q_ref: f64,
    /// The torque (force, prismatic) the servo exerts at the preload, tau = J^T f
    /// (section 1.4), equal to k_p (q_ref - q_preload) (N m or N).
    pub tau: f64,
    /// The servo gain k_p used (N m/rad or N/m).
    pub kp: f64,
}

/// One contact at the end of the preload.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContactState {
    /// The finger touching it.
    pub finger: String,
    /// Its tip link (URDF), the frame T of `p_tc`.
    pub tip_link: String,
    /// The contact point p_OC in O (m), on the object's surface at the preload (it
    /// moves from the undeformed point by the object's deformation).
    pub p_oc: [f64; 3],
    /// The inward unit normal z_C in O: the direction the finger pushes.
    pub normal_oc: [f64; 3],
    /// R_OC, row-major; its columns are the contact frame's x, y (tangents) and z
    /// (inward normal) axes in O.
    pub r_oc: [[f64; 3]; 3],
    /// The contact point p_WC in W (m): X_WO p_OC.
    pub p_wc: [f64; 3],
    /// The inward unit normal in W.
    pub normal_wc: [f64; 3],
    /// R_WC = R_WO R_OC, row-major.
    pub r_wc: [[f64; 3]; 3],
    /// The pad's material point that touches the contact, in the tip link T (m;
    /// docs/model.md section 1.4). At `q_contact` it lies at p_WC; at `q_preload` at
    /// p_WC plus the pad's compression R_WC C_tip f.
    pub p_tc: [f64; 3],
    /// The preload force of the finger on the object in C (f_x, f_y tangential, f_z
    /// normal, pushing; N).
    pub force_c: [f64; 3],
    /// The same force in W (N): R_WC force_c.
    pub force_w: [f64; 3],
    /// A soft-finger contact's moment about its inward normal (N m, docs/model.md
    /// section 11.3), the fourth component of its wrench; 0 for a point contact, which
    /// transmits none.
    pub normal_moment: f64,
    /// Friction coefficient mu at this contact.
    pub mu: f64,
    /// The part of the pad's compression the finger could not follow (m,
    /// [`Preloaded::untracked`]).
    pub untracked: f64,
}

/// The binding constraint of one direction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BindingReport {
    /// Which constraint (docs/model.md section 5.1).
    pub kind: ConstraintKind,
    /// The contact it concerns (friction, contact lost, stress at a contact's section).
    pub contact: Option<usize>,
    /// That contact's finger.
    pub finger: Option<String>,
    /// The joint variable it concerns (joint limit, effort).
    pub joint: Option<usize>,
    /// That joint's URDF name.
    pub joint_name: Option<String>,
    /// In words, e.g. "friction at contact 1 (f2)".
    pub label: String,
}

/// alpha_max along one direction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DirectionState {
    /// The direction's name.
    pub name: String,
    /// d_W: (force N; moment N m about O's origin) in W per unit alpha.
    pub wrench_w: [f64; 6],
    /// alpha_max: N for a unit force direction, N m for a unit moment direction.
    pub alpha_max: f64,
    /// The largest load held, alpha_max d_W (N; N m about O's origin, in W).
    pub load_w: [f64; 6],
    /// The required magnitude s_j (a task's direction; same unit as alpha_max).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub required: Option<f64>,
    /// alpha_max / s_j (a task's direction).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub margin: Option<f64>,
    /// The constraint that binds at alpha_max.
    pub binding: BindingReport,
}

/// The preload as a whole.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PreloadSummary {
    /// Squeeze intensity lambda (N): the normal push of the finger that pushes hardest.
    pub lambda: f64,
    /// Elastic energy stored in the object (J).
    pub energy: f64,
    /// |G f| of the preload forces (N and N m together): internal forces carry none.
    pub net_wrench: f64,
    /// Rank of the grasp matrix G (6, or 5 for two point contacts).
    pub g_rank: usize,
    /// Placement (inverse kinematics) tolerance used (m).
    pub ik_tolerance: f64,
    /// Preload tracking tolerance used (m).
    pub track_tolerance: f64,
}

/// What a controller needs to execute a grasp (module docs). Frames: W is the hand's
/// base (the URDF root link), O the object, C_i contact i (docs/model.md section 1.1).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GraspReport {
    /// The hand's name (the URDF robot name).
    pub hand: String,
    /// `"continuation"` or `"linear"` (docs/model.md sections 2 and 2.8).
    pub mode: &'static str,
    /// X_WO, the object's pose in W before any disturbance.
    pub x_wo: Pose,
    /// Every joint variable of the hand, in the order of q.
    pub joints: Vec<JointState>,
    /// Every contact, in contact order.
    pub contacts: Vec<ContactState>,
    /// The preload as a whole.
    pub preload: PreloadSummary,
    /// alpha_max per direction, in the given order.
    pub directions: Vec<DirectionState>,
}

/// One direction's result, as [`GraspReport::new`] takes it.
#[derive(Debug, Clone, Copy)]
pub struct DirectionInput<'a> {
    /// Its name.
    pub name: &'a str,
    /// d_W.
    pub direction: &'a Direction,
    /// alpha_max along it.
    pub alpha_max: f64,
    /// The binding constraint.
    pub binding: &'a Binding,
    /// A task's required magnitude s_j, if any.
    pub required: Option<f64>,
}

/// The binding constraint `b` of a grasp of `hand` with contact fingers `fingers`.
pub fn binding_report(b: &Binding, hand: &HandModel, fingers: &[usize]) -> BindingReport {
    BindingReport {
        kind: b.kind,
        contact: b.contact,
        finger: b
            .contact
            .and_then(|c| fingers.get(c))
            .map(|&k| hand.fingers[k].name.clone()),
        joint: b.joint,
        joint_name: b
            .joint
            .and_then(|j| hand.joints.get(j))
            .map(|j| j.name.clone()),
        label: label(b, hand, fingers),
    }
}

impl GraspReport {
    /// The report of `grasp` preloaded as `pre`, evaluated in linear mode if `linear`,
    /// with the results `directions`.
    ///
    /// Errors ([`Error::Internal`]): a preload whose sizes do not match the grasp (the
    /// contact layout's components, 3 per point contact and 4 per soft one; one joint
    /// value per variable).
    pub fn new(
        grasp: &Grasp,
        pre: &Preloaded,
        linear: bool,
        directions: &[DirectionInput],
    ) -> Result<Self> {
        let hand = grasp.hand;
        let n = grasp.n_contacts();
        let nq = hand.nq();
        let q = &pre.state.q;
        let layout = &pre.layout;
        if layout.n() != n
            || pre.f_c.len() != layout.dim()
            || pre.frames.len() != n
            || pre.p_tc.len() != n
            || q.len() != nq
            || pre.q_ref.len() != nq
            || pre.q_placed.len() != nq
            || grasp.kp.len() != nq
        {
            return Err(Error::Internal(format!(
                "the preload does not fit its grasp ({n} contacts, {nq} joints): {} force components, {} frames, {} joint values",
                pre.f_c.len(),
                pre.frames.len(),
                q.len()
            )));
        }
        let x_wo = grasp.x_wo;
        let mut data = HandData::new(hand);
        forward_kinematics(hand, &mut data, q);
        let mut jac = Matrix3xX::zeros(nq);
        let mut tau = vec![0.0; nq];
        let mut contacts = Vec::with_capacity(n);
        for i in 0..n {
            let k = grasp.fingers[i];
            let finger = &hand.fingers[k];
            let x_oc = pre.frames[i];
            let x_wc = x_wo * x_oc;
            let f_c = layout.force(&pre.f_c, i);
            let f_w = x_wc.rotation * f_c;
            let m_n = layout.torsion(&pre.f_c, i);
            // tau = J^T f with J of the pad's material point (docs/model.md 1.4), at the
            // preloaded posture: the torque each servo holds, k_p (q_ref - q); a soft
            // contact's moment about the normal loads the revolute joints through the
            // tip link's angular Jacobian (section 11.3).
            point_jacobian(hand, &data, k, &pre.p_tc[i], &mut jac);
            for (j, t) in tau.iter_mut().enumerate() {
                *t += jac.column(j).dot(&f_w);
            }
            let m_w = x_wc.rotation * Vector3::z() * m_n;
            for_each_angular_jacobian_column(hand, &data, k, |v, w| tau[v] += w.dot(&m_w));
            let normal = |x: &Isometry3<f64>| arr(&(x.rotation * Vector3::z()));
            contacts.push(ContactState {
                finger: finger.name.clone(),
                tip_link: finger.tip_link.clone(),
                p_oc: x_oc.translation.vector.into(),
                normal_oc: normal(&x_oc),
                r_oc: rows(&x_oc.rotation.to_rotation_matrix().into_inner()),
                p_wc: arr(&(x_wc * Point3::origin()).coords),
                normal_wc: normal(&x_wc),
                r_wc: rows(&x_wc.rotation.to_rotation_matrix().into_inner()),
                p_tc: arr(&pre.p_tc[i]),
                force_c: arr(&f_c),
                force_w: arr(&f_w),
                normal_moment: m_n,
                mu: grasp.mu[i],
                untracked: pre.untracked.get(i).copied().unwrap_or(0.0),
            });
        }
        let owner = owners(hand);
        let joints = hand
            .joints
            .iter()
            .enumerate()
            .map(|(j, v)| JointState {
                name: v.name.clone(),
                kind: v.kind,
                finger: owner[j].map(|k| hand.fingers[k].name.clone()),
                q_contact: pre.q_placed[j],
                q_preload: q[j],
                q_ref: pre.q_ref[j],
                tau: tau[j],
                kp: grasp.kp[j],
            })
            .collect();
        // The object's compliance acts on the forces alone: a soft contact's moment about
        // the normal meets only the pad's torsional compliance (docs/model.md 11.3).
        let f = nalgebra::DVector::from_vec(pre.forces());
        let lambda = (0..n)
            .map(|i| layout.force(&pre.f_c, i).z)
            .fold(0.0, f64::max);
        let directions = directions
            .iter()
            .map(|d| {
                let w = d.direction.wrench_w;
                DirectionState {
                    name: d.name.to_string(),
                    wrench_w: std::array::from_fn(|r| w[r]),
                    alpha_max: d.alpha_max,
                    load_w: std::array::from_fn(|r| d.alpha_max * w[r]),
                    required: d.required,
                    margin: d.required.map(|s| d.alpha_max / s),
                    binding: binding_report(d.binding, hand, &grasp.fingers),
                }
            })
            .collect();
        Ok(GraspReport {
            hand: hand.name.clone(),
            mode: if linear { "linear" } else { "continuation" },
            x_wo: Pose::of(&x_wo),
            joints,
            contacts,
            preload: PreloadSummary {
                lambda,
                energy: grasp.object.energy(&f),
                net_wrench: pre.net_wrench,
                g_rank: pre.g_rank,
                ik_tolerance: pre.ik_tolerance,
                track_tolerance: pre.track_tolerance,
            },
            directions,
        })
    }

    /// The report of a plan's best grasp: `design` placed and preloaded once more
    /// (deterministic: the planner's own preload), with the plan's results along the
    /// task's directions `directions` (name, d_W, required) and `results` (alpha_max and
    /// binding, in the same order).
    pub fn of_design(
        scenario: &crate::io::Scenario,
        design: &crate::planner::Design,
        directions: &[crate::analysis::TaskDirection],
        results: &[crate::planner::DirectionResult],
    ) -> Result<Self> {
        let prepared = crate::planner::PreparedGrasp::new(scenario, design)?;
        let inputs: Vec<DirectionInput> = directions
            .iter()
            .zip(results)
            .map(|(d, r)| DirectionInput {
                name: &d.name,
                direction: &d.direction,
                alpha_max: r.alpha_max,
                binding: &r.binding,
                required: Some(r.required),
            })
            .collect();
        GraspReport::new(
            &prepared.grasp,
            &prepared.preloaded,
            scenario.linear,
            &inputs,
        )
    }
}

/// The finger that owns (holds the servo of) each joint variable, if any: the first
/// finger whose own variables hold it.
fn owners(model: &HandModel) -> Vec<Option<usize>> {
    let mut owner = vec![None; model.nq()];
    for (k, f) in model.fingers.iter().enumerate() {
        for &v in &f.own_vars {
            owner[v].get_or_insert(k);
        }
    }
    owner
}

/// The executable report of a plan's best grasp (`None` without a feasible grasp);
/// `directions` are the task's, in the plan's order.
pub fn best_grasp(
    scenario: &crate::io::Scenario,
    directions: &[crate::analysis::TaskDirection],
    result: &crate::planner::PlanResult,
) -> Result<Option<GraspReport>> {
    result
        .best
        .as_ref()
        .map(|b| GraspReport::of_design(scenario, &b.design, directions, &b.directions))
        .transpose()
}

/// `graspwell plan --json` (format `graspwell.plan`): the plan result's fields, and the
/// best grasp's executable report under `grasp` (absent without a feasible grasp).
#[derive(Debug, Serialize)]
pub struct PlanReport<'a> {
    /// `graspwell.plan`.
    pub format: &'static str,
    /// [`FORMAT_VERSION`].
    pub version: u32,
    /// The planner's result, its fields at this level.
    #[serde(flatten)]
    pub result: &'a crate::planner::PlanResult,
    /// The best grasp, executable.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub grasp: Option<&'a GraspReport>,
}

impl<'a> PlanReport<'a> {
    /// The report of `result` with its best grasp's `grasp`.
    pub fn new(result: &'a crate::planner::PlanResult, grasp: Option<&'a GraspReport>) -> Self {
        PlanReport {
            format: "graspwell.plan",
            version: FORMAT_VERSION,
            result,
            grasp,
        }
    }
}

/// Units of a plan file, stated in it.
pub const PLAN_UNITS: &str = "SI: lambda N, kp N m/rad (N/m prismatic), x m, alpha_max and required N per unit force direction, energy J";

/// The file `graspwell plan --out` writes (and `graspwell batch` per job), format
/// `graspwell.plan_out`: the status of the run, the best so far while it runs, and the
/// whole result with the best grasp's executable report once it has ended.
#[derive(Debug, Serialize)]
pub struct PlanOutFile<'a> {
    /// `graspwell.plan_out`.
    pub format: &'static str,
    /// [`FORMAT_VERSION`].
    pub version: u32,
    /// "running" (best so far, refreshed after each batch), "finished" or "interrupted".
    pub status: &'a str,
    /// [`PLAN_UNITS`].
    pub units: &'static str,
    /// Candidates evaluated so far.
    pub done: usize,
    /// The budget.
    pub total: usize,
    /// The best candidate so far (while running) ...
    #[serde(skip_serializing_if = "Option::is_none")]
    pub best_so_far: Option<&'a crate::planner::Candidate>,
    /// ... and the whole result at the end,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub result: Option<&'a crate::planner::PlanResult>,
    /// with the best grasp, executable (absent while running and without a feasible
    /// grasp).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub grasp: Option<&'a GraspReport>,
}

impl<'a> PlanOutFile<'a> {
    /// The file while the run goes on: `done` of `total` candidates, `best` so far.
    pub fn running(done: usize, total: usize, best: Option<&'a crate::planner::Candidate>) -> Self {
        PlanOutFile {
            format: "graspwell.plan_out",
            version: FORMAT_VERSION,
            status: "running",
            units: PLAN_UNITS,
            done,
            total,
            best_so_far: best,
            result: None,
            grasp: None,
        }
    }

    /// The file of a run that has ended (finished or interrupted), with its best
    /// grasp's report.
    pub fn ended(result: &'a crate::planner::PlanResult, grasp: Option<&'a GraspReport>) -> Self {
        PlanOutFile {
            format: "graspwell.plan_out",
            version: FORMAT_VERSION,
            status: if result.interrupted {
                "interrupted"
            } else {
                "finished"
            },
            units: PLAN_UNITS,
            done: result.counts.evaluated,
            total: result.budget,
            best_so_far: None,
            result: Some(result),
            grasp,
        }
    }
}
