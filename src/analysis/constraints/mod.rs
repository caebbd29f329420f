//! The constraints of docs/model.md section 5 as margins: each is >= 0 while it holds, is
//! dimensionless, and is continuous along the path, so the first crossing of any of
//! them is the root of their minimum.
//!
//! One file per family gives its margin, its first crossing on a linear path (through
//! the one quadratic-root routine of [`roots`]), its rows of the cone programme where
//! it has them (as the plain data of [`rows`]), and its label: [`contact`],
//! [`friction`] (point and soft cones), [`energy`], [`stress`], [`stability`], [`joint`]
//! (limits and efforts). [`path`] is the one closed form that walks them all on a
//! linear path, for linear mode and the cone programme's closed-form check alike. This
//! file holds the set of constraints of a grasp that the continuation evaluates, and
//! the labels of results. A new cone or limit is a new family file, a kind here, and
//! a line in [`path::LinearPath::crossings`] and in the programme's assembly.

pub(crate) mod contact;
pub(crate) mod energy;
pub(crate) mod friction;
pub(crate) mod joint;
pub(crate) mod path;
pub(crate) mod roots;
pub(crate) mod rows;
pub(crate) mod stability;
pub(crate) mod stress;

use super::Grasp;
use super::continuation::AlphaMax;
use super::evaluate::{Evaluation, joint_torques, object_energy};
use crate::hand::HandModel;

/// What limits alpha, in the order that breaks ties.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ConstraintKind {
    /// A contact's normal force reaches zero (the finger lets go).
    Contact,
    /// A contact force leaves its friction cone (slip).
    Friction,
    /// The object stores E_max.
    Energy,
    /// The FE rod's largest bending plus axial stress reaches its allowable stress
    /// (docs/model.md section 11.2), at a contact's section or at O's.
    Stress,
    /// K_O loses positive definiteness on range(G) (G loses rank).
    Stability,
    /// A joint reaches a URDF limit.
    JointLimit,
    /// A joint torque reaches the URDF effort limit.
    Effort,
    /// The disturbance has a component G cannot resist (alpha_max = 0).
    Uncontrollable,
    /// alpha reached the search ceiling alpha_cap: the limit was not reached.
    Cap,
}

impl ConstraintKind {
    /// A short human-readable name.
    pub fn describe(self) -> &'static str {
        match self {
            ConstraintKind::Contact => contact::LABEL,
            ConstraintKind::Friction => friction::LABEL,
            ConstraintKind::Energy => energy::LABEL,
            ConstraintKind::Stress => stress::LABEL,
            ConstraintKind::Stability => stability::LABEL,
            ConstraintKind::JointLimit => joint::LIMIT_LABEL,
            ConstraintKind::Effort => joint::EFFORT_LABEL,
            ConstraintKind::Uncontrollable => "uncontrollable direction",
            ConstraintKind::Cap => "not reached",
        }
    }
}

/// One constraint: its kind and the contact or joint it concerns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Binding {
    /// Which constraint.
    pub kind: ConstraintKind,
    /// Contact index (contact, friction).
    pub contact: Option<usize>,
    /// Joint variable index (joint limit, effort).
    pub joint: Option<usize>,
}

impl Binding {
    pub(crate) fn of(kind: ConstraintKind) -> Self {
        Binding {
            kind,
            contact: None,
            joint: None,
        }
    }

    /// Human-readable label, e.g. "friction at contact 2 (finger f2)".
    pub fn label(&self, grasp: &Grasp) -> String {
        label(self, grasp.hand, &grasp.fingers)
    }
}

/// Label of a binding for a hand and contact-to-finger map.
pub fn label(b: &Binding, hand: &HandModel, fingers: &[usize]) -> String {
    match (b.contact, b.joint) {
        (Some(c), _) => format!(
            "{} at contact {c} ({})",
            b.kind.describe(),
            hand.fingers[fingers[c]].name
        ),
        (_, Some(j)) => format!("{} of joint {}", b.kind.describe(), hand.joints[j].name),
        _ => b.kind.describe().to_string(),
    }
}

/// Label of a result for people: the binding constraint's [`label`], and, when the
/// preload alone already stores more than E_max (alpha_max = 0, bound by the object's
/// energy), the amounts, so that the reader sees by how much the squeeze overshoots:
/// "object energy: the preload stores 1.2e-1 J, above E_max = 5e-2 J". `e_max` is the
/// object's E_max (J).
pub fn result_label(r: &AlphaMax, e_max: f64, hand: &HandModel, fingers: &[usize]) -> String {
    let base = label(&r.binding, hand, fingers);
    if let (ConstraintKind::Uncontrollable, Some(u)) = (r.binding.kind, &r.unresisted) {
        return format!("{base}: no contact force resists {}", describe_wrench(u));
    }
    if r.binding.kind == ConstraintKind::Energy && r.alpha_max == 0.0 && r.limit.energy > e_max {
        format!(
            "{base}: the preload stores {:.3e} J, above E_max = {e_max:.3e} J",
            r.limit.energy
        )
    } else {
        base
    }
}

/// What to do about an uncontrollable direction (printed once under a table, and
/// appended to the JSON `binding_label` of such a cell).
pub const UNCONTROLLABLE_REMEDY: &str = "remedy for an uncontrollable direction: soft-finger contacts (a pad patch that also transmits a moment about its normal) or another contact layout (a contact off the line through the others, so that G has rank 6)";

/// A unit wrench (force; moment about O's origin) in W for people: a moment about an
/// axis, a force along one, or both.
pub fn describe_wrench(u: &[f64; 6]) -> String {
    let f = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    let m = (u[3] * u[3] + u[4] * u[4] + u[5] * u[5]).sqrt();
    let axis = |a: &[f64]| {
        let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        // Rounded first, so that a component of -1e-17 prints as 0.000, not -0.000.
        let c = |v: f64| (v / n * 1e3).round() / 1e3 + 0.0;
        format!("({:.3}, {:.3}, {:.3})", c(a[0]), c(a[1]), c(a[2]))
    };
    if f <= 1e-6 * m {
        format!("the moment about {} (W) through O's origin", axis(&u[3..6]))
    } else if m <= 1e-6 * f {
        format!("the force along {} (W)", axis(&u[0..3]))
    } else {
        format!(
            "the wrench with force {:.3} along {} and moment {:.3} about {} (W, about O's origin)",
            f,
            axis(&u[0..3]),
            m,
            axis(&u[3..6])
        )
    }
}

/// The constraints that apply to a grasp, in a fixed order, with their margin buffer.
#[derive(Debug, Clone)]
pub(crate) struct Constraints {
    pub ids: Vec<Binding>,
    pub margin: Vec<f64>,
    torques: Vec<f64>,
    /// Index in `ids` of the first stress section (stress sections are consecutive).
    pub first_stress: usize,
}

pub(crate) use stress::stress_limited;

impl Constraints {
    pub fn new(grasp: &Grasp) -> Self {
        // At most: two per contact, the energy, the stress sections, the stability,
        // and a limit and an effort per joint variable (one allocation per path).
        let n_c = grasp.n_contacts();
        let mut ids = Vec::with_capacity(
            2 * n_c + 2 + crate::object::FeContacts::sections(n_c) + 2 * grasp.hand.nq(),
        );
        for c in 0..grasp.n_contacts() {
            ids.push(Binding {
                contact: Some(c),
                ..Binding::of(ConstraintKind::Contact)
            });
            ids.push(Binding {
                contact: Some(c),
                ..Binding::of(ConstraintKind::Friction)
            });
        }
        if grasp.object.e_max.is_finite() {
            ids.push(Binding::of(ConstraintKind::Energy));
        }
        // The FE rod's stress limit: one constraint per section where the stress can
        // peak (a contact's, O's from either side; docs/model.md section 11.2).
        if let Some(fe) = stress_limited(grasp) {
            let n = grasp.n_contacts();
            for k in 0..crate::object::FeContacts::sections(n) {
                let (_, _, contact) = fe.stress_at(
                    k,
                    &grasp.object.x0_oc,
                    &grasp.object.x0_oc,
                    &vec![0.0; 3 * n],
                );
                ids.push(Binding {
                    contact,
                    ..Binding::of(ConstraintKind::Stress)
                });
            }
        }
        ids.push(Binding::of(ConstraintKind::Stability));
        let (limits, efforts) = joint::constrained(grasp);
        for &(j, _, _) in &limits {
            ids.push(Binding {
                joint: Some(j),
                ..Binding::of(ConstraintKind::JointLimit)
            });
        }
        for &(j, _) in &efforts {
            ids.push(Binding {
                joint: Some(j),
                ..Binding::of(ConstraintKind::Effort)
            });
        }
        let n = ids.len();
        let first_stress = ids
            .iter()
            .position(|b| b.kind == ConstraintKind::Stress)
            .unwrap_or(n);
        Constraints {
            ids,
            margin: vec![0.0; n],
            torques: vec![0.0; grasp.hand.nq()],
            first_stress,
        }
    }

    /// Fill `self.margin` at the evaluated state; returns the smallest margin.
    /// `f_scale` (N) normalises the force margins and must stay fixed along a path.
    pub fn evaluate(&mut self, grasp: &Grasp, ws: &Evaluation, q: &[f64], f_scale: f64) -> f64 {
        joint_torques(ws, &mut self.torques);
        let mut min = f64::INFINITY;
        for (k, id) in self.ids.iter().enumerate() {
            let m = match id.kind {
                ConstraintKind::Contact => {
                    let c = id.contact.unwrap_or(0);
                    let f = &ws.f_c.as_slice()[ws.grasp.layout.range(c)];
                    contact::margin(f, f_scale)
                }
                // The contact's own cone: Coulomb's for a point contact, the elliptic
                // soft-finger cone for a soft one (docs/model.md sections 5, 11.3).
                ConstraintKind::Friction => {
                    let c = id.contact.unwrap_or(0);
                    let lay = &ws.grasp.layout;
                    let f = &ws.f_c.as_slice()[lay.range(c)];
                    friction::margin(lay.model(c), grasp.mu[c], f, f_scale)
                }
                ConstraintKind::Energy => {
                    energy::margin(object_energy(grasp, ws), grasp.object.e_max)
                }
                ConstraintKind::Stress => stress::margin(grasp, k - self.first_stress, ws),
                ConstraintKind::Stability => stability::margin(ws.stability, ws.path_det),
                ConstraintKind::JointLimit => {
                    let j = id.joint.unwrap_or(0);
                    joint::limit_margin(&grasp.hand.joints[j], q[j])
                }
                ConstraintKind::Effort => {
                    let j = id.joint.unwrap_or(0);
                    joint::effort_margin(self.torques[j], grasp.hand.joints[j].effort)
                }
                ConstraintKind::Uncontrollable | ConstraintKind::Cap => f64::INFINITY,
            };
            self.margin[k] = m;
            min = min.min(m);
        }
        min
    }

    /// The binding constraint among the violated ones: first by kind order, then the
    /// most violated.
    pub fn binding(&self) -> Option<Binding> {
        let mut best: Option<(Binding, f64)> = None;
        for (id, &m) in self.ids.iter().zip(&self.margin) {
            if m < 0.0 {
                let better = match best {
                    None => true,
                    Some((b, bm)) => id.kind < b.kind || (id.kind == b.kind && m < bm),
                };
                if better {
                    best = Some((*id, m));
                }
            }
        }
        best.map(|b| b.0)
    }

    /// Joint torques of the last evaluation (N m or N).
    pub fn torques(&self) -> &[f64] {
        &self.torques
    }
}
