//! Optimal internal forces (MODEL.md section 6): a second-order cone programme, solved
//! with clarabel, for the squeeze that maximises the worst-case linear margin over a
//! task's directions.
//!
//! # Formulation
//!
//! The geometry of the preloaded state is fixed: G, J, K, K_O, the contact frames, the
//! joint values and the load's frame are those of `pre` (linear mode, MODEL.md
//! section 2). N (3n x m) is an orthonormal basis of null(G) at `pre`
//! ([`crate::grasp::null_space`]); for task direction j, df_1,j (3n, contact frames,
//! N per unit alpha) and dq_1,j (rad or m per unit alpha) are the linear-mode response
//! per unit load along d_j: df_1,j = -K G^T K_O^-1 d_O,j, dq_1,j = -C_q J^T df_1,j, as
//! [`super::alpha_max_linear`] computes them.
//!
//! Variables: y (m, N: the internal force's null-space coordinates), alpha_j (one per
//! direction, units of alpha: N for a unit force direction) and the margin t
//! (dimensionless: alpha over the required magnitude s_j). The internal force is
//! f_int = N y (3n, contact frames, N) and the contact forces along direction j are
//! f_j(alpha_j) = N y + alpha_j df_1,j. The programme maximises t subject to:
//!
//! * margin: alpha_j >= t s_j (N), t >= 0 (MODEL.md section 6, 7: s_j = `required`);
//! * friction (MODEL.md section 5, item 1): ||(f_x, f_y)_i|| <= mu_i f_z,i (N), a
//!   second-order cone of dimension 3 per contact i;
//! * contact (section 5, item 2): f_z,i >= 0 (N);
//! * object energy (section 5, item 3, paper eq. 15): 1/2 f^T C_obj f <= E_max (J),
//!   written as the cone ||F f|| <= sqrt(2 E_max) (sqrt(J)) with C_obj = F^T F from the
//!   eigen-decomposition of the positive semi-definite C_obj (m/N); only when E_max is
//!   finite and C_obj is not zero;
//! * joint effort (section 5, item 5): |(J^T f)_k| <= effort_k (N m or N), two linear
//!   rows per joint variable of the fingers in contact with a finite URDF effort;
//! * joint limits (section 5, item 5): q_k + alpha_j dq_1,j,k within the URDF limits
//!   (rad or m), linear in alpha_j alone (the fingers start where the preload left them;
//!   a limit already violated at `pre` allows alpha_j = 0 only);
//! * the ceiling (section 5, item 6): alpha_j <= alpha_cap.
//!
//! Every force constraint is imposed at alpha = 0 (the internal force alone) and at
//! alpha = alpha_j for every direction; f_j is affine in alpha and every constraint set
//! is convex, so they then hold along the whole ramp [0, alpha_j], as section 5 asks.
//! All rows are affine in (y, alpha, t): the programme is a second-order cone programme.
//!
//! Options ([`SqueezeOptions`]): a floor `min_push` (N) and a ceiling `max_push` (N) on
//! every internal normal force f_int,z,i, and a fixed internal force (then y is absent
//! and the programme gives that force's linear margin: the check against the closed
//! form of [`super::alpha_max_linear`] and [`linear_margin`]).
//!
//! # Outcomes
//!
//! * t below the ceiling t_cap = alpha_cap / max_j s_j: [`SqueezeStatus::Optimal`].
//! * t at t_cap: the margin is at least the ceiling. A second programme over the
//!   recession cone of the feasible set (every constant set to zero, the ceiling
//!   replaced by t <= 1) decides whether the margin is truly unbounded
//!   ([`SqueezeStatus::Unbounded`]: some squeeze pattern scales without limit) or only
//!   beyond the ceiling ([`SqueezeStatus::Capped`]); a third picks, among the squeezes
//!   that reach the ceiling, the one of least total normal force, so the reported
//!   f_int is bounded and meaningful.
//! * No feasible internal force (the floor `min_push` against the energy or effort
//!   limits, or the friction cones): [`Infeasibility::NoSqueeze`], the reason found by
//!   re-solving with the energy and effort limits dropped in turn.
//! * t = 0 at the optimum: no internal force resists some direction (for instance a
//!   tangential load on frictionless contacts): [`Infeasibility::NoMargin`], naming the
//!   directions whose own programme (that direction alone) has a zero margin.
//! * A direction with a component outside range(G) (MODEL.md section 5, item 4):
//!   [`Infeasibility::Uncontrollable`].

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
    SupportedConeT::{NonnegativeConeT, SecondOrderConeT},
};
use nalgebra::{DMatrix, DVector, Vector3, Vector6};

use super::constraints::{Binding, ConstraintKind};
use super::evaluate::{Increment, Workspace, evaluate, respond};
use super::{Grasp, Preloaded, Settings, TaskDirection};
use crate::error::{Error, Result, Source};
use crate::grasp::null_space;

/// Relative size below which a singular value of G counts as zero (as in the preload).
const RANK_TOL: f64 = 1e-9;
/// Eigenvalues of C_obj below this fraction of the largest are dropped from its factor.
const FACTOR_TOL: f64 = 1e-12;
/// A margin t below this fraction of the ceiling t_cap counts as no margin.
const NO_MARGIN: f64 = 1e-7;
/// A margin t above (1 - CAP_TOL) t_cap counts as at the ceiling.
const CAP_TOL: f64 = 1e-6;
/// Relative tolerance with which the closed form accepts a constraint at alpha = 0 as
/// holding (the solver's optimum lies on its bounds to within its own tolerance).
const AT_BOUND: f64 = 1e-7;

/// Options of the cone programme.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SqueezeOptions {
    /// Use this internal force (3n, contact frames, N) as given instead of optimising
    /// it: the programme then gives its linear margin. It is not projected onto null(G).
    pub fixed_internal: Option<Vec<f64>>,
    /// Floor on every contact's internal normal force f_int,z,i (N), >= 0. Default 0:
    /// the constraint f_z >= 0 of MODEL.md section 5 alone. Ignored with a fixed force.
    pub min_push: f64,
    /// Ceiling on every contact's internal normal force f_int,z,i (N), >= `min_push`.
    /// Ignored with a fixed force.
    pub max_push: Option<f64>,
}

/// A task direction named in a report: its index in the list given and its name.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct DirectionRef {
    pub index: usize,
    pub name: String,
}

/// Why the programme has no squeeze with a positive margin.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Infeasibility {
    /// No internal force satisfies the constraints at alpha = 0 (the floor `min_push`,
    /// the ceiling, the friction cones, the energy or effort limits); `reason` says
    /// which limits conflict.
    NoSqueeze { reason: String },
    /// The optimal margin is zero: no internal force resists these directions, each
    /// even alone; or, with `jointly`, each alone has a positive margin but no single
    /// internal force gives all of them one (then every direction is listed).
    NoMargin {
        directions: Vec<DirectionRef>,
        jointly: bool,
    },
    /// These directions have a component outside range(G) (MODEL.md section 5,
    /// item 4): no contact force resists it, alpha_max = 0.
    Uncontrollable { directions: Vec<DirectionRef> },
}

impl std::fmt::Display for Infeasibility {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let names = |d: &[DirectionRef]| {
            d.iter()
                .map(|d| format!("'{}'", d.name))
                .collect::<Vec<_>>()
                .join(", ")
        };
        match self {
            Infeasibility::NoSqueeze { reason } => write!(f, "{reason}"),
            Infeasibility::NoMargin {
                directions,
                jointly: false,
            } => write!(
                f,
                "no internal force resists direction {}: the largest margin is zero",
                names(directions)
            ),
            Infeasibility::NoMargin {
                directions,
                jointly: true,
            } => write!(
                f,
                "no single internal force resists directions {} together: the largest margin is zero",
                names(directions)
            ),
            Infeasibility::Uncontrollable { directions } => write!(
                f,
                "direction {} has a component outside range(G): uncontrollable",
                names(directions)
            ),
        }
    }
}

/// The outcome of the programme.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SqueezeStatus {
    /// Solved (clarabel `Solved`); the margin is below the ceiling.
    Optimal,
    /// Solved to clarabel's reduced accuracy (`AlmostSolved`).
    AlmostOptimal,
    /// The margin reached the ceiling alpha_cap / max_j s_j and is bounded beyond it:
    /// "not reached", as [`ConstraintKind::Cap`] for alpha_max. The result is the least
    /// squeeze reaching the ceiling (or the fixed one).
    Capped,
    /// The constraints allow an unbounded margin (the feasible set has a recession
    /// direction with t > 0); the result is the least squeeze (least total normal
    /// force) reaching the ceiling, or the fixed one.
    Unbounded,
    /// No squeeze with a positive margin, and why.
    Infeasible(Infeasibility),
    /// clarabel stopped without a solution or a certificate (its status).
    SolverFailed(String),
}

impl SqueezeStatus {
    /// Whether the result carries a solution (margin, alpha, f_int). `NoMargin` has one
    /// (t = 0 with a feasible squeeze).
    pub fn has_solution(&self) -> bool {
        match self {
            SqueezeStatus::Optimal
            | SqueezeStatus::AlmostOptimal
            | SqueezeStatus::Capped
            | SqueezeStatus::Unbounded => true,
            SqueezeStatus::Infeasible(Infeasibility::NoMargin { .. }) => true,
            SqueezeStatus::Infeasible(_) | SqueezeStatus::SolverFailed(_) => false,
        }
    }
}

/// What the solver reported, for the record.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SolverReport {
    /// clarabel's status of the main programme, e.g. "Solved".
    pub status: String,
    /// Interior-point iterations of the main programme.
    pub iterations: u32,
    /// Wall time of all solves (s).
    pub solve_time: f64,
    /// Programmes solved (1, more for the ceiling and infeasibility diagnoses).
    pub solves: usize,
}

/// The optimal squeeze of MODEL.md section 6. When `status.has_solution()` is false,
/// `margin`, `lambda` and `energy` are 0, the vectors are zero (of their usual
/// lengths) and `binding` is empty.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OptimalSqueeze {
    pub status: SqueezeStatus,
    /// The optimal margin t = min_j alpha_j / s_j (dimensionless).
    pub margin: f64,
    /// The programme's alpha_j (units of alpha: N for a unit force direction):
    /// alpha_j >= t s_j, equal on the directions that bind; elsewhere a feasible value,
    /// not necessarily the largest (see `alpha_linear`).
    pub alpha: Vec<f64>,
    /// The largest alpha along each direction with `f_int` (closed form, the same
    /// constraints: [`linear_margin`]), units of alpha; >= `alpha` up to the solver's
    /// tolerance.
    pub alpha_linear: Vec<f64>,
    /// What limits `alpha_linear` along each direction.
    pub binding: Vec<Binding>,
    /// The internal force f_int = N y (3n, contact i in C_i at `pre`, N).
    pub f_int: Vec<f64>,
    /// Its null-space coordinates y (N), N the orthonormal basis of null(G) at `pre`
    /// (with a fixed internal force: N^T f_int).
    pub y: Vec<f64>,
    /// Intensity lambda: the largest normal component of f_int (N), MODEL.md section 4.
    pub lambda: f64,
    /// Elastic energy of the object under f_int alone, 1/2 f^T C_obj f (J).
    pub energy: f64,
    /// What clarabel reported.
    pub solver: SolverReport,
}

/// The linear margin of a fixed internal force ([`linear_margin`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LinearMargin {
    /// min_j alpha_j / s_j (dimensionless).
    pub margin: f64,
    /// The largest alpha along each direction (units of alpha), capped at alpha_cap.
    pub alpha: Vec<f64>,
    /// What limits it (`Cap` when alpha_cap is reached).
    pub binding: Vec<Binding>,
}

/// The linearised grasp at `pre`: everything the programme and the closed form share.
struct Linearised {
    n: usize,
    /// N, orthonormal basis of null(G) at `pre` (3n x m).
    basis: DMatrix<f64>,
    /// df_1,j per direction (3n, contact frames, N per unit alpha).
    df: Vec<DVector<f64>>,
    /// dq_1,j per direction (rad or m per unit alpha).
    dq: Vec<Vec<f64>>,
    /// Directions with a component outside range(G).
    uncontrollable: Vec<bool>,
    /// J at `pre` (3n x n_q, contact frames).
    j: DMatrix<f64>,
    /// Joint values at `pre`.
    q: Vec<f64>,
    mu: Vec<f64>,
    /// C_obj (m/N) and its factor F (r x 3n), C_obj = F^T F, when E_max is finite and
    /// C_obj is not zero.
    energy: Option<(DMatrix<f64>, DMatrix<f64>)>,
    e_max: f64,
    /// Joint variables of the fingers in contact with a finite effort: (k, effort).
    efforts: Vec<(usize, f64)>,
    /// ... with a finite limit: (k, lower, upper).
    limits: Vec<(usize, f64, f64)>,
    /// Per direction, the first alpha at which a joint reaches a limit,
    /// q_k + alpha dq_1,j,k = lower_k or upper_k (units of alpha; infinite if none, 0 if
    /// a limit is already passed at `pre` and the joint moves further out).
    joint_bound: Vec<f64>,
    required: Vec<f64>,
    names: Vec<String>,
    alpha_cap: f64,
}

fn bad(field: impl Into<String>, message: impl Into<String>) -> Error {
    Error::input(Source::Api, field, message)
}

fn linearise(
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
        return Err(Error::Numerical(format!(
            "the grasp matrix at the preloaded state has rank {rank}, the preload found {}",
            pre.g_rank
        )));
    }
    let r_ow = pre.state.x_wo.rotation.inverse();
    let mut inc = Increment::new(n, nq);
    let mut df = Vec::with_capacity(directions.len());
    let mut dq = Vec::with_capacity(directions.len());
    let mut uncontrollable = Vec::with_capacity(directions.len());
    for d in directions {
        let w = &d.direction.wrench_w;
        let af = r_ow * Vector3::new(w[0], w[1], w[2]);
        let am = r_ow * Vector3::new(w[3], w[4], w[5]);
        let a_o = Vector6::new(af.x, af.y, af.z, am.x, am.y, am.z);
        let a = ev.p_range * a_o;
        uncontrollable.push((a_o - a).norm() > 1e-9 * a_o.norm());
        respond(grasp, ev, &a, &mut inc)?;
        df.push(inc.df_c.clone());
        dq.push(inc.dq.clone());
    }
    let e_max = grasp.object.e_max;
    let energy = match &grasp.object.c_obj {
        Some(c) if e_max.is_finite() => {
            let eig = c.clone().symmetric_eigen();
            let top = eig.eigenvalues.iter().copied().fold(0.0, f64::max);
            let keep: Vec<usize> = (0..c.nrows())
                .filter(|&k| top > 0.0 && eig.eigenvalues[k] > FACTOR_TOL * top)
                .collect();
            if keep.is_empty() {
                None
            } else {
                let f = DMatrix::from_fn(keep.len(), c.ncols(), |r, col| {
                    eig.eigenvalues[keep[r]].sqrt() * eig.eigenvectors[(col, keep[r])]
                });
                Some((c.clone(), f))
            }
        }
        _ => None,
    };
    let mut used = vec![false; nq];
    for &k in &grasp.fingers {
        for jt in &grasp.hand.fingers[k].joints {
            used[jt.var] = true;
        }
    }
    let joints = &grasp.hand.joints;
    let efforts = (0..nq)
        .filter(|&k| used[k] && joints[k].effort.is_finite())
        .map(|k| (k, joints[k].effort))
        .collect();
    let limits: Vec<(usize, f64, f64)> = (0..nq)
        .filter(|&k| used[k] && (joints[k].lower.is_finite() || joints[k].upper.is_finite()))
        .map(|k| (k, joints[k].lower, joints[k].upper))
        .collect();
    // A joint's deflection rate dq_1,j,k = -(J^T df_1,j)_k / kp_k at round-off level
    // (|J_k . df| <= 1e-12 |J_k| |df|: the joint does not carry this load) counts as
    // zero, so that it bounds neither alpha nor the recession cone.
    let q = &pre.state.q;
    let jm = &ev.grasp.j;
    let joint_bound = df
        .iter()
        .zip(&dq)
        .map(|(dfj, dqj)| {
            limits
                .iter()
                .map(|&(k, lo, hi)| {
                    let col = jm.column(k);
                    let d = if col.dot(dfj).abs() <= 1e-12 * col.norm() * dfj.norm() {
                        0.0
                    } else {
                        dqj[k]
                    };
                    if d > 0.0 && hi.is_finite() {
                        (hi - q[k]).max(0.0) / d
                    } else if d < 0.0 && lo.is_finite() {
                        (q[k] - lo).max(0.0) / -d
                    } else {
                        f64::INFINITY
                    }
                })
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    Ok(Linearised {
        n,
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

/// The largest a >= 0 such that p(x) = qa x^2 + qb x + qc <= 0 on [0, a] (infinite
/// if p stays <= 0). p(0) within `tol` above zero counts as on the bound; above that
/// the constraint is violated at 0 and the answer is 0.
fn quad_limit(qa: f64, qb: f64, qc: f64, tol: f64) -> f64 {
    if qc > tol {
        return 0.0;
    }
    let qc = qc.min(0.0);
    let scale = qa.abs().max(qb.abs()).max(qc.abs());
    if scale == 0.0 {
        return f64::INFINITY;
    }
    let (a, b, c) = (qa / scale, qb / scale, qc / scale);
    if c == 0.0 {
        // p(x) = x (a x + b): on the bound at 0.
        return if b > 0.0 || (b == 0.0 && a > 0.0) {
            0.0
        } else if a > 0.0 {
            -b / a
        } else {
            f64::INFINITY
        };
    }
    if a == 0.0 {
        return if b > 0.0 { -c / b } else { f64::INFINITY };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return f64::INFINITY;
    }
    let qq = -0.5 * (b + b.signum() * disc.sqrt());
    let r2 = if qq != 0.0 { c / qq } else { f64::INFINITY };
    [qq / a, r2]
        .into_iter()
        .filter(|r| *r > 0.0)
        .fold(f64::INFINITY, f64::min)
}

impl Linearised {
    /// alpha_max along direction `j` from contact forces `f0` at alpha = 0 (closed form,
    /// the programme's constraints), capped at alpha_cap, with what limits it.
    fn alpha_closed_form(&self, f0: &DVector<f64>, j: usize) -> (f64, Binding) {
        if self.uncontrollable[j] {
            return (0.0, Binding::of(ConstraintKind::Uncontrollable));
        }
        let f1 = &self.df[j];
        let f_scale = f0.norm().max(1e-9);
        let tol_f = AT_BOUND * f_scale;
        let mut found: Vec<(f64, Binding)> = Vec::new();
        for c in 0..self.n {
            let (x0, y0, z0) = (f0[3 * c], f0[3 * c + 1], f0[3 * c + 2]);
            let (x1, y1, z1) = (f1[3 * c], f1[3 * c + 1], f1[3 * c + 2]);
            let at = |kind| Binding {
                contact: Some(c),
                ..Binding::of(kind)
            };
            found.push((
                quad_limit(0.0, -z1, -z0, tol_f),
                at(ConstraintKind::Contact),
            ));
            let mu2 = self.mu[c] * self.mu[c];
            let cone = quad_limit(
                x1 * x1 + y1 * y1 - mu2 * z1 * z1,
                2.0 * (x0 * x1 + y0 * y1 - mu2 * z0 * z1),
                x0 * x0 + y0 * y0 - mu2 * z0 * z0,
                AT_BOUND * f_scale * f_scale,
            );
            // The cone's quadratic also holds on the opposite nappe (f_z < 0).
            let zero = if self.mu[c] > 0.0 {
                quad_limit(0.0, -z1, -z0, tol_f)
            } else {
                f64::INFINITY
            };
            found.push((cone.min(zero), at(ConstraintKind::Friction)));
        }
        if let Some((c_obj, _)) = &self.energy {
            let cf1 = c_obj * f1;
            let e0 = 0.5 * f0.dot(&(c_obj * f0));
            found.push((
                quad_limit(
                    0.5 * f1.dot(&cf1),
                    f0.dot(&cf1),
                    e0 - self.e_max,
                    AT_BOUND * self.e_max,
                ),
                Binding::of(ConstraintKind::Energy),
            ));
        }
        for &(k, lo, hi) in &self.limits {
            let (q, d) = (self.q[k], self.dq[j][k]);
            let b = Binding {
                joint: Some(k),
                ..Binding::of(ConstraintKind::JointLimit)
            };
            let up = if hi.is_finite() {
                quad_limit(0.0, d, q - hi, 0.0)
            } else {
                f64::INFINITY
            };
            let down = if lo.is_finite() {
                quad_limit(0.0, -d, lo - q, 0.0)
            } else {
                f64::INFINITY
            };
            found.push((up.min(down), b));
        }
        for &(k, e) in &self.efforts {
            let col = self.j.column(k);
            let (t0, t1) = (col.dot(f0), col.dot(f1));
            let tol = AT_BOUND * e;
            found.push((
                quad_limit(0.0, t1, t0 - e, tol).min(quad_limit(0.0, -t1, -t0 - e, tol)),
                Binding {
                    joint: Some(k),
                    ..Binding::of(ConstraintKind::Effort)
                },
            ));
        }
        let alpha = found.iter().map(|f| f.0).fold(f64::INFINITY, f64::min);
        if alpha > self.alpha_cap {
            return (self.alpha_cap, Binding::of(ConstraintKind::Cap));
        }
        let tie = 1e-9 * alpha.max(f64::MIN_POSITIVE);
        let binding = found
            .iter()
            .filter(|f| f.0 <= alpha + tie)
            .map(|f| f.1)
            .min_by_key(|b| b.kind)
            .unwrap_or(Binding::of(ConstraintKind::Cap));
        (alpha, binding)
    }

    fn margin_closed_form(&self, f0: &DVector<f64>) -> LinearMargin {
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

/// The linear margin of a FIXED internal force `f_int` (3n, contact i in C_i at `pre`,
/// N; used as given): per direction, the largest alpha in linear mode (geometry of
/// `pre` frozen, MODEL.md section 2) with f(alpha) = f_int + alpha df_1,j satisfying
/// the programme's constraints all the way from alpha = 0 (friction, f_z >= 0, energy,
/// joint limits, effort; MODEL.md section 5), capped at alpha_cap, in closed form (a
/// quadratic inequality per cone and for the energy); and min_j alpha_j / s_j.
///
/// With `f_int` the preload's own forces this is [`super::alpha_max_linear`] along each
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

fn fixed_force(lin: &Linearised, f: &[f64]) -> Result<DVector<f64>> {
    if f.len() != 3 * lin.n {
        return Err(bad(
            "fixed_internal",
            format!(
                "the internal force has {} components, the grasp's {} contacts need {}",
                f.len(),
                lin.n,
                3 * lin.n
            ),
        ));
    }
    if f.iter().any(|v| !v.is_finite()) {
        return Err(bad("fixed_internal", "the internal force is not finite"));
    }
    Ok(DVector::from_column_slice(f))
}

// ---------------------------------------------------------------------------------
// The programme.
// ---------------------------------------------------------------------------------

/// An affine expression c + a . x over the programme's variables.
#[derive(Debug, Clone)]
struct Aff {
    c: f64,
    a: Vec<f64>,
}

impl Aff {
    fn zero(nx: usize) -> Self {
        Aff {
            c: 0.0,
            a: vec![0.0; nx],
        }
    }

    fn var(nx: usize, k: usize, coef: f64, c: f64) -> Self {
        let mut e = Aff::zero(nx);
        e.a[k] = coef;
        e.c = c;
        e
    }

    fn axpy(&mut self, s: f64, o: &Aff) {
        self.c += s * o.c;
        for (x, y) in self.a.iter_mut().zip(&o.a) {
            *x += s * y;
        }
    }

    fn scaled(&self, s: f64) -> Aff {
        Aff {
            c: self.c * s,
            a: self.a.iter().map(|v| v * s).collect(),
        }
    }
}

/// Rows of A x + s = b, s in the cones (clarabel's standard form): a row holding the
/// affine expression e(x) = c + a . x as its slack has b = c, A = -a.
#[derive(Default)]
struct Rows {
    ii: Vec<usize>,
    jj: Vec<usize>,
    vv: Vec<f64>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
}

impl Rows {
    fn push(&mut self, e: &Aff, homogeneous: bool) {
        let r = self.b.len();
        for (j, &v) in e.a.iter().enumerate() {
            if v != 0.0 {
                self.ii.push(r);
                self.jj.push(j);
                self.vv.push(-v);
            }
        }
        self.b.push(if homogeneous { 0.0 } else { e.c });
    }

    fn nonneg(&mut self, es: &[Aff], homogeneous: bool) {
        if es.is_empty() {
            return;
        }
        for e in es {
            self.push(e, homogeneous);
        }
        self.cones.push(NonnegativeConeT(es.len()));
    }

    fn soc(&mut self, es: &[Aff], homogeneous: bool) {
        for e in es {
            self.push(e, homogeneous);
        }
        self.cones.push(SecondOrderConeT(es.len()));
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Goal {
    /// Maximise t.
    Margin,
    /// Minimise the total internal normal force with t >= t_min.
    LeastSqueeze { t_min: f64 },
    /// Maximise t over the recession cone (constants zero, t <= 1).
    Recession,
    /// Is there an internal force satisfying the constraints at alpha = 0?
    Squeeze,
}

#[derive(Debug, Clone, Copy)]
struct Config {
    goal: Goal,
    energy: bool,
    effort: bool,
}

struct Problem<'a> {
    lin: &'a Linearised,
    /// The fixed internal force, if any.
    fixed: Option<DVector<f64>>,
    min_push: f64,
    max_push: Option<f64>,
    /// Number of y variables (0 with a fixed force).
    ny: usize,
    /// The task directions in this programme (indices into `lin`'s).
    dirs: Vec<usize>,
}

struct Solved {
    status: SolverStatus,
    x: Vec<f64>,
    iterations: u32,
    time: f64,
}

impl Problem<'_> {
    fn nd(&self) -> usize {
        self.dirs.len()
    }

    fn nx(&self) -> usize {
        self.ny + self.nd() + 1
    }

    fn t_index(&self) -> usize {
        self.ny + self.nd()
    }

    /// The contact forces f = f_const + N y + alpha_j df_1,j (3n affine expressions);
    /// `dir` None: the internal force alone (alpha = 0).
    fn forces(&self, dir: Option<usize>) -> Vec<Aff> {
        let nx = self.nx();
        let m = 3 * self.lin.n;
        (0..m)
            .map(|k| {
                let mut e = Aff::zero(nx);
                if let Some(f) = &self.fixed {
                    e.c = f[k];
                }
                for l in 0..self.ny {
                    e.a[l] = self.lin.basis[(k, l)];
                }
                if let Some(j) = dir {
                    e.a[self.ny + j] = self.lin.df[self.dirs[j]][k];
                }
                e
            })
            .collect()
    }

    /// The force constraints of one state (MODEL.md section 5 items 1, 2, 3, 5) into
    /// `rows`; `floor` (N) on the normal forces.
    fn force_rows(&self, f: &[Aff], floor: f64, cfg: &Config, rows: &mut Rows, hom: bool) {
        let lin = self.lin;
        let n = lin.n;
        // Contact: f_z,i - floor >= 0 (N). With mu_i > 0 and no floor the friction cone
        // implies it (mu_i f_z,i >= ||f_t,i|| >= 0), so the row is left out.
        let push: Vec<Aff> = (0..n)
            .filter(|&i| floor > 0.0 || lin.mu[i] <= 0.0)
            .map(|i| {
                let mut e = f[3 * i + 2].clone();
                e.c -= floor;
                e
            })
            .collect();
        rows.nonneg(&push, hom);
        // Friction: (mu_i f_z,i, f_x,i, f_y,i) in the second-order cone (N).
        for i in 0..n {
            let cone = [
                f[3 * i + 2].scaled(lin.mu[i]),
                f[3 * i].clone(),
                f[3 * i + 1].clone(),
            ];
            rows.soc(&cone, hom);
        }
        // Energy: (sqrt(2 E_max), F f) in the second-order cone (sqrt(J)).
        if cfg.energy
            && let Some((_, fac)) = &lin.energy
        {
            let nx = self.nx();
            let mut cone = vec![Aff {
                c: (2.0 * lin.e_max).sqrt(),
                a: vec![0.0; nx],
            }];
            for r in 0..fac.nrows() {
                let mut e = Aff::zero(nx);
                for k in 0..fac.ncols() {
                    if fac[(r, k)] != 0.0 {
                        e.axpy(fac[(r, k)], &f[k]);
                    }
                }
                cone.push(e);
            }
            rows.soc(&cone, hom);
        }
        // Effort: effort_k -/+ (J^T f)_k >= 0 (N m or N).
        if cfg.effort {
            let mut lim = Vec::with_capacity(2 * lin.efforts.len());
            for &(k, eff) in &lin.efforts {
                let mut tau = Aff::zero(self.nx());
                for (r, fr) in f.iter().enumerate() {
                    let jv = lin.j[(r, k)];
                    if jv != 0.0 {
                        tau.axpy(jv, fr);
                    }
                }
                let mut up = tau.scaled(-1.0);
                up.c += eff;
                let mut down = tau;
                down.c += eff;
                lim.push(up);
                lim.push(down);
            }
            rows.nonneg(&lim, hom);
        }
    }

    fn build(&self, cfg: &Config) -> (Vec<f64>, Rows) {
        let lin = self.lin;
        let nx = self.nx();
        let ti = self.t_index();
        let hom = cfg.goal == Goal::Recession;
        let mut rows = Rows::default();
        let free = self.fixed.is_none();

        // The internal force alone (alpha = 0), with the floor and ceiling on its
        // normal forces (N).
        let f0 = self.forces(None);
        let floor = if free { self.min_push } else { 0.0 };
        self.force_rows(&f0, floor, cfg, &mut rows, hom);
        if free && let Some(cap) = self.max_push {
            let ceil: Vec<Aff> = (0..lin.n)
                .map(|i| {
                    let mut e = f0[3 * i + 2].scaled(-1.0);
                    e.c += cap;
                    e
                })
                .collect();
            rows.nonneg(&ceil, hom);
        }

        // Linear rows in (alpha, t); the flag keeps the constant on the recession cone.
        let mut lin_rows: Vec<(Aff, bool)> = Vec::new();
        if cfg.goal == Goal::Squeeze {
            // No direction: keep alpha and t bounded, 0 <= alpha_j, t <= 1.
            for k in self.ny..nx {
                lin_rows.push((Aff::var(nx, k, 1.0, 0.0), false));
                lin_rows.push((Aff::var(nx, k, -1.0, 1.0), false));
            }
        } else {
            for (j, &dj) in self.dirs.iter().enumerate() {
                let fj = self.forces(Some(j));
                self.force_rows(&fj, 0.0, cfg, &mut rows, hom);
                let aj = self.ny + j;
                // Margin: alpha_j - s_j t >= 0.
                let mut m = Aff::var(nx, aj, 1.0, 0.0);
                m.a[ti] = -lin.required[dj];
                lin_rows.push((m, false));
                // Ceiling and joint limits: alpha_j <= min(alpha_cap, joint bound), the
                // joint bound being the first alpha at which q_k + alpha dq_1,j,k
                // reaches a limit (one row: they all bound alpha_j alone). On the
                // recession cone the ceiling is dropped and a joint bound leaves
                // alpha_j <= 0.
                let jb = lin.joint_bound[dj];
                if !hom {
                    lin_rows.push((Aff::var(nx, aj, -1.0, lin.alpha_cap.min(jb)), false));
                } else if jb.is_finite() {
                    lin_rows.push((Aff::var(nx, aj, -1.0, 0.0), false));
                }
            }
            // t >= 0.
            lin_rows.push((Aff::var(nx, ti, 1.0, 0.0), false));
            match cfg.goal {
                // The recession cone's normalisation t <= 1 keeps its constant.
                Goal::Recession => lin_rows.push((Aff::var(nx, ti, -1.0, 1.0), true)),
                Goal::LeastSqueeze { t_min } => {
                    lin_rows.push((Aff::var(nx, ti, 1.0, -t_min), false))
                }
                _ => {}
            }
        }
        for (e, keep) in &lin_rows {
            rows.push(e, hom && !keep);
        }
        if !lin_rows.is_empty() {
            rows.cones.push(NonnegativeConeT(lin_rows.len()));
        }

        let mut q = vec![0.0; nx];
        match cfg.goal {
            Goal::Margin | Goal::Recession => q[ti] = -1.0,
            Goal::LeastSqueeze { .. } => {
                for (l, ql) in q.iter_mut().enumerate().take(self.ny) {
                    *ql = (0..lin.n).map(|i| lin.basis[(3 * i + 2, l)]).sum();
                }
            }
            Goal::Squeeze => {}
        }
        (q, rows)
    }

    fn solve(&self, cfg: Config) -> Result<Solved> {
        let nx = self.nx();
        let (q, rows) = self.build(&cfg);
        let m = rows.b.len();
        let p = CscMatrix::<f64>::zeros((nx, nx));
        let a = CscMatrix::new_from_triplets(m, nx, rows.ii, rows.jj, rows.vv);
        let settings = DefaultSettings {
            verbose: false,
            ..DefaultSettings::default()
        };
        let mut solver = DefaultSolver::new(&p, &q, &a, &rows.b, &rows.cones, settings)
            .map_err(|e| Error::Internal(format!("the cone programme is malformed: {e}")))?;
        solver.solve();
        let sol = &solver.solution;
        Ok(Solved {
            status: sol.status,
            x: sol.x.clone(),
            iterations: sol.iterations,
            time: sol.solve_time,
        })
    }

    fn internal_force(&self, x: &[f64]) -> DVector<f64> {
        let mut f = match &self.fixed {
            Some(f) => f.clone(),
            None => DVector::zeros(3 * self.lin.n),
        };
        for l in 0..self.ny {
            f.axpy(x[l], &self.lin.basis.column(l), 1.0);
        }
        f
    }
}

fn solved(s: SolverStatus) -> bool {
    matches!(s, SolverStatus::Solved | SolverStatus::AlmostSolved)
}

fn infeasible(s: SolverStatus) -> bool {
    matches!(
        s,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible
    )
}

/// The optimal squeeze for `grasp` preloaded as `pre` against `directions` (MODEL.md
/// section 6; the formulation is in this module's documentation), with default
/// [`SqueezeOptions`]: internal forces optimised over null(G), no floor or ceiling on
/// their normal components beyond f_z >= 0. `settings.alpha_cap` is the ceiling on
/// every alpha_j.
///
/// Errors (never a panic or NaN): bad input (no direction, a zero or non-finite
/// direction, s_j <= 0, a bad option), or an unstable grasp (K_O not positive
/// definite on range(G)). Infeasible and unbounded programmes are results, with
/// [`SqueezeStatus`] saying which and why.
pub fn optimal_squeeze(
    grasp: &Grasp,
    pre: &Preloaded,
    directions: &[TaskDirection],
    settings: &Settings,
    ws: &mut Workspace,
) -> Result<OptimalSqueeze> {
    optimal_squeeze_with(
        grasp,
        pre,
        directions,
        settings,
        &SqueezeOptions::default(),
        ws,
    )
}

/// [`optimal_squeeze`] with options: a floor and a ceiling on the internal normal
/// forces (N), or a fixed internal force whose linear margin the programme then gives.
pub fn optimal_squeeze_with(
    grasp: &Grasp,
    pre: &Preloaded,
    directions: &[TaskDirection],
    settings: &Settings,
    options: &SqueezeOptions,
    ws: &mut Workspace,
) -> Result<OptimalSqueeze> {
    if !(options.min_push.is_finite() && options.min_push >= 0.0) {
        return Err(bad(
            "min_push",
            format!("{} N must be finite and >= 0", options.min_push),
        ));
    }
    if let Some(c) = options.max_push
        && !(c.is_finite() && c >= options.min_push)
    {
        return Err(bad(
            "max_push",
            format!(
                "{c} N must be finite and >= min_push ({} N)",
                options.min_push
            ),
        ));
    }
    let lin = linearise(grasp, pre, directions, settings, ws)?;
    let fixed = match &options.fixed_internal {
        Some(f) => Some(fixed_force(&lin, f)?),
        None => None,
    };
    let ny = if fixed.is_some() {
        0
    } else {
        lin.basis.ncols()
    };
    let nd = directions.len();
    let m3 = 3 * lin.n;
    let refs = |idx: &mut dyn Iterator<Item = usize>| -> Vec<DirectionRef> {
        idx.map(|j| DirectionRef {
            index: j,
            name: lin.names[j].clone(),
        })
        .collect()
    };
    let empty = |status: SqueezeStatus, solver: SolverReport| OptimalSqueeze {
        status,
        margin: 0.0,
        alpha: vec![0.0; nd],
        alpha_linear: vec![0.0; nd],
        binding: Vec::new(),
        f_int: vec![0.0; m3],
        y: vec![0.0; lin.basis.ncols()],
        lambda: 0.0,
        energy: 0.0,
        solver,
    };
    if lin.uncontrollable.iter().any(|u| *u) {
        let dirs = refs(&mut (0..nd).filter(|&j| lin.uncontrollable[j]));
        return Ok(empty(
            SqueezeStatus::Infeasible(Infeasibility::Uncontrollable { directions: dirs }),
            SolverReport {
                status: "not run".into(),
                iterations: 0,
                solve_time: 0.0,
                solves: 0,
            },
        ));
    }
    let prob = Problem {
        lin: &lin,
        fixed,
        min_push: options.min_push,
        max_push: options.max_push,
        ny,
        dirs: (0..nd).collect(),
    };
    let all = Config {
        goal: Goal::Margin,
        energy: true,
        effort: true,
    };
    let main = prob.solve(all)?;
    let mut report = SolverReport {
        status: format!("{:?}", main.status),
        iterations: main.iterations,
        solve_time: main.time,
        solves: 1,
    };
    let mut extra = |s: &Solved, r: &mut SolverReport| {
        r.solve_time += s.time;
        r.solves += 1;
    };

    if infeasible(main.status) {
        let reason = diagnose(&prob, &mut report, &mut extra)?;
        return Ok(empty(
            SqueezeStatus::Infeasible(Infeasibility::NoSqueeze { reason }),
            report,
        ));
    }
    if !solved(main.status) {
        let status = match main.status {
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                "dual infeasible (unbounded) although every alpha_j is capped: numerical failure"
                    .to_string()
            }
            s => format!("clarabel stopped: {s:?}"),
        };
        return Ok(empty(SqueezeStatus::SolverFailed(status), report));
    }

    let ti = prob.t_index();
    let t_cap = lin.alpha_cap / lin.required.iter().copied().fold(0.0, f64::max);
    let mut x = main.x.clone();
    let mut t = x[ti].max(0.0);
    let status = if t >= (1.0 - CAP_TOL) * t_cap {
        let rec = prob.solve(Config {
            goal: Goal::Recession,
            ..all
        })?;
        extra(&rec, &mut report);
        let unbounded = solved(rec.status) && rec.x[ti] > 0.5;
        if ny > 0 {
            let least = prob.solve(Config {
                goal: Goal::LeastSqueeze {
                    t_min: (1.0 - CAP_TOL) * t,
                },
                ..all
            })?;
            extra(&least, &mut report);
            if solved(least.status) {
                x = least.x;
                t = x[ti].max(0.0);
            }
        }
        if unbounded {
            SqueezeStatus::Unbounded
        } else {
            SqueezeStatus::Capped
        }
    } else if main.status == SolverStatus::AlmostSolved {
        SqueezeStatus::AlmostOptimal
    } else {
        SqueezeStatus::Optimal
    };

    let f_int = prob.internal_force(&x);
    let closed = lin.margin_closed_form(&f_int);
    let status = if t <= NO_MARGIN * t_cap {
        // Which directions no internal force resists even alone: one programme each.
        let mut zero = Vec::new();
        for j in 0..nd {
            let one = Problem {
                fixed: prob.fixed.clone(),
                dirs: vec![j],
                ..prob
            };
            let s = one.solve(all)?;
            extra(&s, &mut report);
            let tj = if solved(s.status) {
                s.x[one.t_index()]
            } else {
                0.0
            };
            if tj <= NO_MARGIN * lin.alpha_cap / lin.required[j] {
                zero.push(j);
            }
        }
        let jointly = zero.is_empty();
        if jointly {
            zero = (0..nd).collect();
        }
        SqueezeStatus::Infeasible(Infeasibility::NoMargin {
            directions: refs(&mut zero.into_iter()),
            jointly,
        })
    } else {
        status
    };
    let y = lin.basis.transpose() * &f_int;
    let lambda = (0..lin.n)
        .map(|i| f_int[3 * i + 2])
        .fold(f64::NEG_INFINITY, f64::max);
    Ok(OptimalSqueeze {
        status,
        margin: t,
        alpha: (0..nd).map(|j| x[ny + j].max(0.0)).collect(),
        alpha_linear: closed.alpha,
        binding: closed.binding,
        energy: grasp.object.energy(&f_int),
        f_int: f_int.iter().copied().collect(),
        y: y.iter().copied().collect(),
        lambda,
        solver: report,
    })
}

/// Why no internal force satisfies the constraints at alpha = 0: re-solve the
/// alpha = 0 constraints with the energy and effort limits dropped in turn.
fn diagnose(
    prob: &Problem,
    report: &mut SolverReport,
    extra: &mut dyn FnMut(&Solved, &mut SolverReport),
) -> Result<String> {
    let mut feasible = |energy: bool, effort: bool| -> Result<bool> {
        let s = prob.solve(Config {
            goal: Goal::Squeeze,
            energy,
            effort,
        })?;
        extra(&s, report);
        Ok(solved(s.status))
    };
    let what = match &prob.fixed {
        Some(_) => "the given internal force violates".to_string(),
        None => {
            let mut w = format!(
                "no internal force in null(G) pushes every contact with at least {} N",
                prob.min_push
            );
            if let Some(c) = prob.max_push {
                w.push_str(&format!(" and at most {c} N"));
            }
            w
        }
    };
    let has_energy = prob.lin.energy.is_some();
    let has_effort = !prob.lin.efforts.is_empty();
    let no_energy = has_energy && feasible(false, true)?;
    let no_effort = has_effort && feasible(true, false)?;
    let neither = (has_energy || has_effort) && !no_energy && !no_effort && feasible(false, false)?;
    let limit = if no_energy && !no_effort {
        format!("the energy limit E_max = {:.6e} J", prob.lin.e_max)
    } else if no_effort && !no_energy {
        "the joint effort limits".to_string()
    } else if no_energy && no_effort {
        format!(
            "the energy limit E_max = {:.6e} J or the joint effort limits (either alone)",
            prob.lin.e_max
        )
    } else if neither {
        format!(
            "the energy limit E_max = {:.6e} J and the joint effort limits together",
            prob.lin.e_max
        )
    } else {
        "the friction cones".to_string()
    };
    Ok(match &prob.fixed {
        Some(_) => format!("{what} {limit} at alpha = 0"),
        None => format!("{what} within {limit}"),
    })
}

#[cfg(test)]
mod tests {
    use super::quad_limit;

    #[test]
    fn quadratic_limits() {
        // (x - 2)(x + 1): negative at 0, limit 2.
        assert!((quad_limit(1.0, -1.0, -2.0, 0.0) - 2.0).abs() < 1e-15);
        // Violated at 0.
        assert_eq!(quad_limit(1.0, 0.0, 1.0, 0.0), 0.0);
        // On the bound at 0 and leaving it: 0; entering it: the other root.
        assert_eq!(quad_limit(1.0, 1.0, 0.0, 0.0), 0.0);
        assert!((quad_limit(1.0, -3.0, 0.0, 0.0) - 3.0).abs() < 1e-15);
        // Never reached.
        assert!(quad_limit(-1.0, 0.0, -1.0, 0.0).is_infinite());
        // Linear 2x - 4.
        assert!((quad_limit(0.0, 2.0, -4.0, 0.0) - 2.0).abs() < 1e-15);
    }
}
