//! The linearised grasp shared by the cone programme and its closed-form check: the
//! null-space basis, the linear-mode response per task direction, and the constraint
//! data (friction, energy factor, efforts, joint limits) at the preloaded state.

use nalgebra::{DMatrix, DVector, Vector3, Vector6};

use super::super::constraints::path::{EnergyPath, LinearPath, StartRule, first};
use super::super::constraints::roots::AtStart;
use super::super::constraints::stress::{SectionMaps, Sections};
use super::super::constraints::{Binding, ConstraintKind, energy, joint, stress_limited};
use super::super::evaluate::{Increment, Workspace, evaluate, respond};
use super::super::{Grasp, Preloaded, Settings, TaskDirection};

use crate::error::{Error, Result, Source};
use crate::grasp::null_space;

use super::LinearMargin;

/// Relative size below which a singular value of G counts as zero (as in the preload).
const RANK_TOL: f64 = 1e-9;
/// Relative tolerance with which the closed form accepts a constraint at alpha = 0 as
/// holding (the solver's optimum lies on its bounds to within its own tolerance).
const AT_BOUND: f64 = 1e-7;

pub(super) struct Linearised {
    pub(super) n: usize,
    /// Where each contact's components sit (3 per point contact, 4 per soft one).
    pub(super) layout: crate::contact::ContactLayout,
    /// N, orthonormal basis of null(G) at `pre` (m x (m - r), m the layout's size).
    pub(super) basis: DMatrix<f64>,
    /// df_1,j per direction (the layout's m components, contact frames, N per unit alpha).
    pub(super) df: Vec<DVector<f64>>,
    /// dq_1,j per direction (rad or m per unit alpha).
    pub(super) dq: Vec<Vec<f64>>,
    /// Directions with a component outside range(G).
    pub(super) uncontrollable: Vec<bool>,
    /// J at `pre` (m x n_q, contact frames).
    pub(super) j: DMatrix<f64>,
    /// Joint values at `pre`.
    pub(super) q: Vec<f64>,
    pub(super) mu: Vec<f64>,
    /// C_obj (m/N, embedded in the layout's m x m with zero torsional rows) and its
    /// factor F (r x m), C_obj = F^T F, when E_max is finite and C_obj is not zero.
    pub(super) energy: Option<(DMatrix<f64>, DMatrix<f64>)>,
    pub(super) e_max: f64,
    /// Joint variables of the fingers in contact with a finite effort: (k, effort).
    pub(super) efforts: Vec<(usize, f64)>,
    /// ... with a finite limit: (k, lower, upper).
    pub(super) limits: Vec<(usize, f64, f64)>,
    /// Per direction, the first alpha at which a joint reaches a limit,
    /// q_k + alpha dq_1,j,k = lower_k or upper_k (units of alpha; infinite if none, 0 if
    /// a limit is already passed at `pre` and the joint moves further out): the joint
    /// family's crossing (`joint::limit_crossing`), a rate at round-off level read as
    /// zero (`joint::carried_rate`; docs/model.md section 6).
    pub(super) joint_bound: Vec<f64>,
    pub(super) required: Vec<f64>,
    pub(super) names: Vec<String>,
    pub(super) alpha_cap: f64,
    /// The FE rod's stress limit (docs/model.md sections 6 and 11.2), when it has one.
    pub(super) stress: Option<SectionMaps>,
}

pub(super) fn bad(field: impl Into<String>, message: impl Into<String>) -> Error {
    Error::input(Source::Api, field, message)
}

pub(super) fn linearise(
    grasp: &Grasp,
    pre: &Preloaded,
    directions: &[TaskDirection],
    settings: &Settings,
    ws: &mut Workspace,
) -> Result<Linearised> {
    if directions.is_empty() {
        return Err(bad("directions", "the task has no direction"));
    }
    for (k, d) in directions.iter().enumerate() {
        let w = &d.direction.wrench_w;
        if w.iter().any(|v| !v.is_finite()) || w.norm() == 0.0 {
            return Err(bad(
                format!("directions[{k}].direction"),
                format!("direction '{}' must be finite and non-zero", d.name),
            ));
        }
        if !(d.required.is_finite() && d.required > 0.0) {
            return Err(bad(
                format!("directions[{k}].required"),
                format!(
                    "required magnitude {} of direction '{}' must be finite and > 0",
                    d.required, d.name
                ),
            ));
        }
    }
    if !(settings.alpha_cap.is_finite() && settings.alpha_cap > 0.0) {
        return Err(bad(
            "settings.alpha_cap",
            format!("alpha_cap {} must be finite and > 0", settings.alpha_cap),
        ));
    }
    let n = grasp.n_contacts();
    let nq = grasp.hand.nq();
    let ev = &mut ws.eval;
    ev.start_path(directions[0].direction, true);
    evaluate(grasp, &pre.p_tc, pre.g_rank, &pre.state, ev)?;
    let (basis, rank) = null_space(&ev.grasp.g, RANK_TOL)?;
    if rank != pre.g_rank {
        return Err(Error::RankChanged {
            rank,
            preload_rank: pre.g_rank,
        });
    }
    let r_ow = pre.state.x_wo.rotation.inverse();
    let layout = ev.grasp.layout.clone();
    let mut inc = Increment::new(&layout, nq);
    let mut df = Vec::with_capacity(directions.len());
    let mut dq = Vec::with_capacity(directions.len());
    let mut uncontrollable = Vec::with_capacity(directions.len());
    for d in directions {
        let w = &d.direction.wrench_w;
        let af = r_ow * Vector3::new(w[0], w[1], w[2]);
        let am = r_ow * Vector3::new(w[3], w[4], w[5]);
        let a_o = Vector6::new(af.x, af.y, af.z, am.x, am.y, am.z);
        let a = ev.project(&a_o);
        uncontrollable.push((a_o - a).norm() > 1e-9 * a_o.norm());
        respond(grasp, ev, &a, &mut inc)?;
        df.push(inc.df_c.clone());
        dq.push(inc.dq.clone());
    }
    let e_max = grasp.object.e_max;
    let c_obj = grasp
        .object
        .c_obj
        .as_ref()
        .map(|c| embed_object_compliance(&layout, c));
    let energy = match &c_obj {
        Some(c) if e_max.is_finite() => energy::factor(c).map(|f| (c.clone(), f)),
        _ => None,
    };
    let (limits, efforts) = joint::constrained(grasp);
    // A joint's deflection at round-off level does not carry the load: it bounds
    // neither alpha nor the recession cone (joint::carried_rate). A limit already
    // passed at `pre` allows alpha = 0 only if the joint moves further out.
    let q = &pre.state.q;
    let jm = &ev.grasp.j;
    let joint_bound: Vec<f64> = df
        .iter()
        .zip(&dq)
        .map(|(dfj, dqj)| {
            limits
                .iter()
                .map(|&(k, lo, hi)| {
                    let d = joint::carried_rate(jm, k, dfj, dqj[k]);
                    joint::limit_crossing(q[k], d, lo, hi, AtStart::Checked)
                })
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    // The stress maps at the frames of `pre`.
    let stress = stress_limited(grasp)
        .map(|fe| SectionMaps::new(fe, &grasp.object.x0_oc, &layout, &ev.frames));
    Ok(Linearised {
        stress,
        n,
        layout,
        basis,
        df,
        dq,
        uncontrollable,
        j: ev.grasp.j.clone(),
        q: pre.state.q.clone(),
        mu: grasp.mu.clone(),
        energy,
        e_max,
        efforts,
        limits,
        joint_bound,
        required: directions.iter().map(|d| d.required).collect(),
        names: directions.iter().map(|d| d.name.clone()).collect(),
        alpha_cap: settings.alpha_cap,
    })
}

// ---------------------------------------------------------------------------------
// Closed form for a fixed internal force.
// ---------------------------------------------------------------------------------

impl Linearised {
    /// alpha_max along direction `j` from contact forces `f0` at alpha = 0 (closed form,
    /// the programme's constraints), capped at alpha_cap, with what limits it.
    pub(super) fn alpha_closed_form(&self, f0: &DVector<f64>, j: usize) -> (f64, Binding) {
        if self.uncontrollable[j] {
            return (0.0, Binding::of(ConstraintKind::Uncontrollable));
        }
        let f1 = &self.df[j];
        let energy = self.energy.as_ref().map(|(c_obj, _)| {
            let cf1 = c_obj * f1;
            EnergyPath {
                e0: 0.5 * f0.dot(&(c_obj * f0)),
                e01: f0.dot(&cf1),
                e11: f1.dot(&cf1),
                e_max: self.e_max,
            }
        });
        let path = LinearPath {
            layout: &self.layout,
            mu: &self.mu,
            f0,
            df: f1,
            q0: &self.q,
            dq: &self.dq[j],
            j: &self.j,
            limits: &self.limits,
            efforts: &self.efforts,
            energy,
            stress: self.stress.as_ref().map(Sections::Maps),
            cap: self.alpha_cap,
            start: StartRule::Relative(AT_BOUND),
        };
        let mut found = Vec::new();
        path.crossings(&mut found);
        first(&found, self.alpha_cap, 1e-9)
    }

    pub(super) fn margin_closed_form(&self, f0: &DVector<f64>) -> LinearMargin {
        let (alpha, binding): (Vec<f64>, Vec<Binding>) = (0..self.df.len())
            .map(|j| self.alpha_closed_form(f0, j))
            .unzip();
        let margin = alpha
            .iter()
            .zip(&self.required)
            .map(|(a, s)| a / s)
            .fold(f64::INFINITY, f64::min);
        LinearMargin {
            margin,
            alpha,
            binding,
        }
    }
}

/// The linear margin of a FIXED internal force `f_int` (the layout's components,
/// `pre.layout`: 3 per point contact, 4 per soft one; contact i in C_i at `pre`,
/// N; used as given): per direction, the largest alpha in linear mode (geometry of
/// `pre` frozen, docs/model.md section 2) with f(alpha) = f_int + alpha df_1,j satisfying
/// the programme's constraints all the way from alpha = 0 (friction, f_z >= 0, energy,
/// joint limits, effort; docs/model.md section 5), capped at alpha_cap, in closed form (a
/// quadratic inequality per cone and for the energy); and min_j alpha_j / s_j.
///
/// With `f_int` the preload's own forces this is [`crate::analysis::alpha_max_linear`] along each
/// direction. A constraint violated at alpha = 0 gives alpha = 0 with that binding.
pub fn linear_margin(
    grasp: &Grasp,
    pre: &Preloaded,
    f_int: &[f64],
    directions: &[TaskDirection],
    settings: &Settings,
    ws: &mut Workspace,
) -> Result<LinearMargin> {
    let lin = linearise(grasp, pre, directions, settings, ws)?;
    let f0 = fixed_force(&lin, f_int)?;
    Ok(lin.margin_closed_form(&f0))
}

pub(super) fn fixed_force(lin: &Linearised, f: &[f64]) -> Result<DVector<f64>> {
    if f.len() != lin.layout.dim() {
        return Err(bad(
            "fixed_internal",
            format!(
                "the internal force has {} components, the grasp's {} contacts need {}",
                f.len(),
                lin.n,
                lin.layout.dim()
            ),
        ));
    }
    if f.iter().any(|v| !v.is_finite()) {
        return Err(bad("fixed_internal", "the internal force is not finite"));
    }
    Ok(DVector::from_column_slice(f))
}

/// C_obj (3n x 3n, force components) embedded in the layout's m x m: the object is
/// rigid in torsion at a contact, so a soft contact's moment row and column are zero.
pub(super) fn embed_object_compliance(
    layout: &crate::contact::ContactLayout,
    c: &DMatrix<f64>,
) -> DMatrix<f64> {
    if c.nrows() == layout.dim() {
        return c.clone();
    }
    let mut out = DMatrix::zeros(layout.dim(), layout.dim());
    for i in 0..layout.n() {
        for j in 0..layout.n() {
            out.fixed_view_mut::<3, 3>(layout.offset(i), layout.offset(j))
                .copy_from(&c.fixed_view::<3, 3>(3 * i, 3 * j));
        }
    }
    out
}
