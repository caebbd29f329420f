//! Optimal internal forces (docs/model.md section 6): a second-order cone programme, solved
//! with clarabel, for the squeeze that maximises the worst-case linear margin over a
//! task's directions.
//!
//! # Formulation
//!
//! The geometry of the preloaded state is fixed: G, J, K, K_O, the contact frames, the
//! joint values and the load's frame are those of `pre` (linear mode, docs/model.md
//! section 2). N (3n x m) is an orthonormal basis of null(G) at `pre`
//! ([`crate::grasp::null_space`]); for task direction j, df_1,j (3n, contact frames,
//! N per unit alpha) and dq_1,j (rad or m per unit alpha) are the linear-mode response
//! per unit load along d_j: df_1,j = -K G^T K_O^-1 d_O,j, dq_1,j = -C_q J^T df_1,j, as
//! [`super::alpha_max_linear`] computes them.
//!
//! Variables: y (m, N: the internal force's null-space coordinates), alpha_j (one per
//! direction, units of alpha: N for a unit force direction) and the margin t
//! (dimensionless: alpha over the required magnitude s_j). The internal force is
//! f_int = N y (the contact layout's components: 3 per point contact, 4 per soft one; contact frames, N and N m) and the contact forces along direction j are
//! f_j(alpha_j) = N y + alpha_j df_1,j. The programme maximises t subject to:
//!
//! * margin: alpha_j >= t s_j (N), t >= 0 (docs/model.md section 6, 7: s_j = `required`);
//! * friction (docs/model.md section 5, item 1): ||(f_x, f_y)_i|| <= mu_i f_z,i (N), a
//!   second-order cone of dimension 3 per contact i;
//! * contact (section 5, item 2): f_z,i >= 0 (N);
//! * object energy (section 5, item 3, paper eq. 15): 1/2 f^T C_obj f <= E_max (J),
//!   written as the cone ||F f|| <= sqrt(2 E_max) (sqrt(J)) with C_obj = F^T F from the
//!   eigen-decomposition of the positive semi-definite C_obj (m/N); only when E_max is
//!   finite and C_obj is not zero;
//! * FE rod stress (docs/model.md section 11.2, (F6)), when the rod has an allowable
//!   stress sigma_allow: at every checked section the section forces (N, M_y, M_z) are
//!   a linear map of the contact forces at the frames of `pre`
//!   ([`crate::object::FeContacts::section_map`]), and |N| / A + ||(M_y, M_z)|| c / I <=
//!   sigma_allow (round section) is exactly the two cones
//!   (1 - N / (A sigma_allow), M c / (I sigma_allow)) and (1 + N / (A sigma_allow), ...)
//!   of dimension 3; any other section's |N| / A + |M_y| c_z / I_y + |M_z| c_y / I_z <=
//!   sigma_allow is exactly eight linear rows (dimensionless). Torsion is not in (F6);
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
//! * No feasible internal force (the floor `min_push` against the energy, effort or stress
//!   limits, or the friction cones): [`Infeasibility::NoSqueeze`], the reason found by
//!   re-solving with the energy, effort and stress limits dropped in turn.
//! * t = 0 at the optimum: no internal force resists some direction (for instance a
//!   tangential load on frictionless contacts): [`Infeasibility::NoMargin`], naming the
//!   directions whose own programme (that direction alone) has a zero margin.
//! * A direction with a component outside range(G) (docs/model.md section 5, item 4):
//!   [`Infeasibility::Uncontrollable`].

use clarabel::solver::SolverStatus;

use super::constraints::Binding;
use super::evaluate::Workspace;
use super::{Grasp, Preloaded, Settings, TaskDirection};
use crate::error::Result;

/// A margin t below this fraction of the ceiling t_cap counts as no margin.
const NO_MARGIN: f64 = 1e-7;
/// A margin t above (1 - CAP_TOL) t_cap counts as at the ceiling.
const CAP_TOL: f64 = 1e-6;

/// Options of the cone programme.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SqueezeOptions {
    /// Use this internal force (3n, contact frames, N) as given instead of optimising
    /// it: the programme then gives its linear margin. It is not projected onto null(G).
    pub fixed_internal: Option<Vec<f64>>,
    /// Floor on every contact's internal normal force f_int,z,i (N), >= 0. Default 0:
    /// the constraint f_z >= 0 of docs/model.md section 5 alone. Ignored with a fixed force.
    pub min_push: f64,
    /// Ceiling on every contact's internal normal force f_int,z,i (N), >= `min_push`.
    /// Ignored with a fixed force.
    pub max_push: Option<f64>,
}

/// A task direction named in a report: its index in the list given and its name.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct DirectionRef {
    /// Index in the list of directions given.
    pub index: usize,
    /// The direction's name.
    pub name: String,
}

/// Why the programme has no squeeze with a positive margin.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Infeasibility {
    /// No internal force satisfies the constraints at alpha = 0 (the floor `min_push`,
    /// the ceiling, the friction cones, the energy, effort or stress limits); `reason` says
    /// which limits conflict.
    NoSqueeze {
        /// Which limits conflict.
        reason: String,
    },
    /// The optimal margin is zero: no internal force resists these directions, each
    /// even alone; or, with `jointly`, each alone has a positive margin but no single
    /// internal force gives all of them one (then every direction is listed).
    NoMargin {
        /// The directions without a margin.
        directions: Vec<DirectionRef>,
        /// Whether each alone has a margin and only the set has none.
        jointly: bool,
    },
    /// These directions have a component outside range(G) (docs/model.md section 5,
    /// item 4): no contact force resists it, alpha_max = 0.
    Uncontrollable {
        /// The uncontrollable directions.
        directions: Vec<DirectionRef>,
    },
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
    /// "not reached", as [`crate::analysis::ConstraintKind::Cap`] for alpha_max. The result is the least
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

/// The optimal squeeze of docs/model.md section 6. When `status.has_solution()` is false,
/// `margin`, `lambda` and `energy` are 0, the vectors are zero (of their usual
/// lengths) and `binding` is empty.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OptimalSqueeze {
    /// How the solve ended.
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
    /// The internal force f_int = N y (the layout's components, `pre.layout`: 3 per
    /// point contact, 4 per soft one; contact i in C_i at `pre`, N and N m).
    pub f_int: Vec<f64>,
    /// Its null-space coordinates y (N), N the orthonormal basis of null(G) at `pre`
    /// (with a fixed internal force: N^T f_int).
    pub y: Vec<f64>,
    /// Intensity lambda: the largest normal component of f_int (N), docs/model.md section 4.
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
mod linearised;
mod programme;

pub use linearised::linear_margin;
use linearised::{bad, fixed_force, linearise};
use programme::{Config, Goal, Problem, Solved, infeasible, solved};

/// The optimal squeeze for `grasp` preloaded as `pre` against `directions` (docs/model.md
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
    let m3 = lin.layout.dim();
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
        stress: true,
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
        .map(|i| f_int[lin.layout.offset(i) + 2])
        .fold(f64::NEG_INFINITY, f64::max);
    Ok(OptimalSqueeze {
        status,
        margin: t,
        alpha: (0..nd).map(|j| x[ny + j].max(0.0)).collect(),
        alpha_linear: closed.alpha,
        binding: closed.binding,
        energy: match &grasp.object.c_obj {
            Some(c) => {
                let c = linearised::embed_object_compliance(&lin.layout, c);
                0.5 * f_int.dot(&(&c * &f_int))
            }
            None => 0.0,
        },
        f_int: f_int.iter().copied().collect(),
        y: y.iter().copied().collect(),
        lambda,
        solver: report,
    })
}

/// Why no internal force satisfies the constraints at alpha = 0: re-solve the
/// alpha = 0 constraints with the energy, effort and stress limits dropped in turn
/// (each alone), then all together.
fn diagnose(
    prob: &Problem,
    report: &mut SolverReport,
    extra: &mut dyn FnMut(&Solved, &mut SolverReport),
) -> Result<String> {
    let mut feasible = |keep: [bool; 3]| -> Result<bool> {
        let s = prob.solve(Config {
            goal: Goal::Squeeze,
            energy: keep[0],
            effort: keep[1],
            stress: keep[2],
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
    let lin = prob.lin;
    let names = [
        format!("the energy limit E_max = {:.6e} J", lin.e_max),
        "the joint effort limits".to_string(),
        match &lin.stress {
            Some(st) => format!(
                "the FE rod's allowable stress {:.6e} Pa",
                st.fe.rod.allowable_stress()
            ),
            None => String::new(),
        },
    ];
    let present = [
        lin.energy.is_some(),
        !lin.efforts.is_empty(),
        lin.stress.is_some(),
    ];
    // Which limits, dropped alone, leave a feasible squeeze.
    let mut alone = Vec::new();
    for k in 0..3 {
        if present[k] {
            let mut keep = [true; 3];
            keep[k] = false;
            if feasible(keep)? {
                alone.push(k);
            }
        }
    }
    let list = |ks: &[usize], word: &str| {
        let parts: Vec<&str> = ks.iter().map(|&k| names[k].as_str()).collect();
        match parts.len() {
            1 => parts[0].to_string(),
            2 => format!("{} {word} {}", parts[0], parts[1]),
            _ => format!(
                "{}, {word} {}",
                parts[..parts.len() - 1].join(", "),
                parts[parts.len() - 1]
            ),
        }
    };
    let limit = if alone.len() == 1 {
        names[alone[0]].clone()
    } else if alone.len() > 1 {
        format!("{} (any one alone)", list(&alone, "or"))
    } else {
        let all: Vec<usize> = (0..3).filter(|&k| present[k]).collect();
        if !all.is_empty() && feasible([false; 3])? {
            if all.len() == 1 {
                names[all[0]].clone()
            } else {
                format!("{} together", list(&all, "and"))
            }
        } else {
            "the friction cones".to_string()
        }
    };
    Ok(match &prob.fixed {
        Some(_) => format!("{what} {limit} at alpha = 0"),
        None => format!("{what} within {limit}"),
    })
}
