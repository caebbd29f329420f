//! The one closed form (docs/model.md section 2.8): the first crossing of every
//! constraint of docs/model.md section 5 on a linear path f(alpha) = f0 + alpha df,
//! q(alpha) = q0 + alpha dq, the geometry frozen. Linear mode
//! ([`crate::analysis::alpha_max_linear`]) and the cone programme's closed-form check
//! ([`crate::analysis::linear_margin`]) both describe their path as a [`LinearPath`] and
//! take its [`LinearPath::crossings`] and [`first`]; each family's crossing is in its
//! own file. Stability is not here: it cannot change with the geometry frozen, and
//! linear mode checks it at alpha = 0.

use nalgebra::{DMatrix, DVector};

use super::roots::AtStart;
use super::{Binding, ConstraintKind, contact, energy, friction, joint, stress};
use crate::contact::ContactLayout;

/// How a constraint's excess at alpha = 0 is read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum StartRule {
    /// The caller has checked every margin at alpha = 0 (linear mode): an excess there
    /// is round-off, and the constraint counts as on its bound.
    Checked,
    /// The start comes from a solver (the cone programme's optimum, on its bounds to
    /// within the solver's tolerance): an excess up to this fraction of the
    /// constraint's own scale counts as on the bound, beyond it the constraint is
    /// violated at alpha = 0 (crossing 0). The scales: f_scale = max(|f0|, 1e-9 N) for
    /// the contact and the friction cone's normal force (N), f_scale^2 for the cone's
    /// quadratic (N^2), E_max (J), 1 for the stress ratio, the effort (N m or N); joint
    /// values start where the preload left them, not at a solver's output, so a joint
    /// limit has no tolerance.
    Relative(f64),
}

/// The object energy along the path, E(alpha) = e0 + alpha e01 + alpha^2 e11 / 2 (J,
/// J per unit alpha, J per unit alpha^2), and its limit E_max (J).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EnergyPath {
    /// 1/2 f0^T C_obj f0 (J).
    pub e0: f64,
    /// f0^T C_obj df.
    pub e01: f64,
    /// df^T C_obj df.
    pub e11: f64,
    /// E_max (J).
    pub e_max: f64,
}

/// A linear path of the grasp's state, as plain data: what the constraints need to
/// find their first crossings. Each caller computes the quantities its own way (they
/// are its numbers); [`LinearPath::crossings`] only finds the roots.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LinearPath<'a> {
    /// Where each contact's components sit, and its contact model.
    pub layout: &'a ContactLayout,
    /// Friction coefficient per contact.
    pub mu: &'a [f64],
    /// f0: contact forces at alpha = 0 (the layout's m components, contact frames, N
    /// and N m).
    pub f0: &'a DVector<f64>,
    /// df: their rate (N per unit alpha).
    pub df: &'a DVector<f64>,
    /// Joint values at alpha = 0 (rad or m), all n_q.
    pub q0: &'a [f64],
    /// Their rate dq (rad or m per unit alpha), all n_q.
    pub dq: &'a [f64],
    /// J (m x n_q, contact frames): the torques are tau = J^T f.
    pub j: &'a DMatrix<f64>,
    /// The joint limits that apply: (k, lower, upper) (rad or m), in order.
    pub limits: &'a [(usize, f64, f64)],
    /// The efforts that apply: (k, effort) (N m or N), in order.
    pub efforts: &'a [(usize, f64)],
    /// The object energy, when its limit applies (E_max finite, C_obj not zero).
    pub energy: Option<EnergyPath>,
    /// The FE rod's stress sections, when it has an allowable stress.
    pub stress: Option<stress::Sections<'a>>,
    /// Upper end of the stress bisection (units of alpha).
    pub cap: f64,
    /// How an excess at alpha = 0 is read.
    pub start: StartRule,
}

impl LinearPath<'_> {
    /// The first crossing (units of alpha; infinite if none, 0 if violated at the
    /// start) of every constraint, appended to `out` with what it is, in the order of
    /// the continuation's constraints (per contact its contact and friction, the
    /// energy, the stress sections, the joint limits, the efforts).
    pub(crate) fn crossings(&self, out: &mut Vec<(f64, Binding)>) {
        let (f0, f1) = (self.f0, self.df);
        let (s_f, s_q, s_e, s_r, s_joint, s_effort) = match self.start {
            StartRule::Checked => (
                AtStart::Checked,
                AtStart::Checked,
                AtStart::Checked,
                AtStart::Checked,
                AtStart::Checked,
                None,
            ),
            StartRule::Relative(rel) => {
                let f_scale = f0.norm().max(1e-9);
                let tol_f = rel * f_scale;
                (
                    AtStart::Within(tol_f),
                    AtStart::Within(tol_f * f_scale),
                    AtStart::Within(self.energy.map_or(0.0, |e| rel * e.e_max)),
                    AtStart::Within(rel),
                    AtStart::Within(0.0),
                    Some(rel),
                )
            }
        };
        let at = |kind, contact, joint| Binding {
            kind,
            contact,
            joint,
        };
        for c in 0..self.layout.n() {
            let (r, model) = (self.layout.range(c), self.layout.model(c));
            let (c0, c1) = (&f0.as_slice()[r.clone()], &f1.as_slice()[r]);
            out.push((
                contact::crossing(c0, c1, s_f),
                at(ConstraintKind::Contact, Some(c), None),
            ));
            // The cone of the contact's model (docs/model.md sections 2.8, 11.3).
            out.push((
                friction::crossing(model, self.mu[c], c0, c1, s_q, s_f),
                at(ConstraintKind::Friction, Some(c), None),
            ));
        }
        if let Some(e) = self.energy {
            out.push((
                energy::crossing(e.e0, e.e01, e.e11, e.e_max, s_e),
                Binding::of(ConstraintKind::Energy),
            ));
        }
        if let Some(sections) = &self.stress {
            for k in 0..sections.count() {
                out.push((
                    stress::crossing(sections, k, f0, f1, self.cap, s_r),
                    at(ConstraintKind::Stress, sections.contact(k), None),
                ));
            }
        }
        for &(k, lo, hi) in self.limits {
            out.push((
                joint::limit_crossing(self.q0[k], self.dq[k], lo, hi, s_joint),
                at(ConstraintKind::JointLimit, None, Some(k)),
            ));
        }
        for &(k, e) in self.efforts {
            let col = self.j.column(k);
            let start = s_effort.map_or(AtStart::Checked, |rel| AtStart::Within(rel * e));
            out.push((
                joint::effort_crossing(col.dot(f0), col.dot(f1), e, start),
                at(ConstraintKind::Effort, None, Some(k)),
            ));
        }
    }
}

/// The first of the crossings `found` (units of alpha), capped at `cap`, and the
/// constraint that binds there: [`ConstraintKind::Cap`] beyond the cap, else among
/// the crossings within `tie` (relative) of the first, the first listed of the lowest
/// kind (the kinds' order breaks ties).
pub(crate) fn first(found: &[(f64, Binding)], cap: f64, tie: f64) -> (f64, Binding) {
    let alpha = found.iter().map(|f| f.0).fold(f64::INFINITY, f64::min);
    if alpha > cap {
        return (cap, Binding::of(ConstraintKind::Cap));
    }
    let binding = active(found, alpha, tie)
        .first()
        .copied()
        .unwrap_or(Binding::of(ConstraintKind::Cap));
    (alpha, binding)
}

/// The constraints of `found` whose crossing is within `tie` (relative) of `alpha`,
/// sorted by kind (stable: in their listed order within a kind).
pub(crate) fn active(found: &[(f64, Binding)], alpha: f64, tie: f64) -> Vec<Binding> {
    let tie = tie * alpha.max(f64::MIN_POSITIVE);
    let mut active: Vec<Binding> = found
        .iter()
        .filter(|f| f.0 <= alpha + tie)
        .map(|f| f.1)
        .collect();
    active.sort_by_key(|b| b.kind);
    active
}
