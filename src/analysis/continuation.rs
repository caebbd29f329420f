//! alpha_max by continuation (docs/model.md sections 2 and 5, the paper's Algorithm 2):
//! the quasi-static path from the preloaded state under a growing world-fixed load,
//! integrated by the Dormand-Prince 5(4) pair (the object's turn on the rotation
//! group) under step control, with the equilibrium residual fed back at every step, the
//! steps capped where the margins predict a crossing, and the first crossing located
//! by safeguarded regula falsi on the step's continuous extension.

use super::constraints::{Binding, ConstraintKind, Constraints};
use super::crossing::{
    CAP_FLOOR, DENSE_BUDGET, DENSE_TRUSTED, FIRST_REACH, Illinois, OVERSHOOT, POLISH, TRUST_END,
    bracket_floor, cheap_bracket, crossing_cap, dense_error, follows_state, probe_cap,
};
use super::dopri::{EVALS_PER_STEP, EVALS_PER_TRIAL, StepOutcome, dense_trial, dp5_step};
use super::evaluate::{
    Evaluation, Increment, PathBuffers, State, Workspace, build_geometric, evaluate, object_energy,
    rate, residual, residual_at, respond_geometric,
};
use super::{Direction, Grasp, Preloaded, Settings};
use crate::error::{Error, Result};
use nalgebra::Vector3;

/// The state at the limit, for reports.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LimitState {
    /// Contact forces in contact frames (N), per contact (f_x, f_y, f_z).
    pub f_c: Vec<[f64; 3]>,
    /// Moment of each contact about its normal (N m): a soft-finger contact's m_n
    /// (docs/model.md section 11.3), 0 at a point contact. With `f_c`, contact i's
    /// wrench in C_i is (`f_c[i]`, `m_n[i]`).
    pub m_n: Vec<f64>,
    /// Object displacement from the preloaded pose: translation of O's origin, in the
    /// initial O frame (m)...
    pub displacement: [f64; 3],
    /// ... and rotation vector of R_O0O (rad).
    pub rotation: [f64; 3],
    /// Joint values (rad or m).
    pub q: Vec<f64>,
    /// Joint torques J^T f (N m or N).
    pub torques: Vec<f64>,
    /// Elastic energy stored in the object (J).
    pub energy: f64,
    /// Work done by the disturbance along the path (J).
    pub work: f64,
    /// Largest equilibrium residual |G f + w_ext,O| along the path (N and N m together).
    pub max_residual: f64,
    /// The same relative to the load |w_ext| at that point.
    pub max_residual_rel: f64,
}

/// The result of one alpha_max evaluation.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AlphaMax {
    /// The largest alpha with every constraint holding along the path (units of the
    /// direction times alpha: N for a unit force).
    pub alpha_max: f64,
    /// The constraint that binds (ties broken in the order contact, friction, energy,
    /// stability, joint limit, effort); `Cap` if alpha_cap was reached.
    pub binding: Binding,
    /// Every constraint at (or within tolerance of) its bound at the limit.
    pub active: Vec<Binding>,
    /// The deformed state at alpha_max.
    pub limit: LimitState,
    /// Accepted steps.
    pub steps: usize,
    /// State evaluations in all (accepted and rejected steps, crossing search).
    pub evaluations: usize,
    /// For an uncontrollable direction (binding `Uncontrollable`), the unit wrench in
    /// W (force; moment about O's origin) that no contact force can resist: the
    /// direction's component outside range(G), normalised. With two point contacts it
    /// is the moment about the line through them. `None` otherwise.
    pub unresisted: Option<[f64; 6]>,
}

/// How the path is stepped by [`integrate_to`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stepping {
    /// Step control with `Settings::step_tolerance`.
    Adaptive,
    /// This many equal steps, no error control (for convergence studies).
    Fixed(usize),
}

/// Force scale (N) that normalises margins and step errors along a path: the largest
/// preload force.
pub(crate) fn force_scale(pre: &Preloaded) -> f64 {
    pre.state
        .f_o
        .iter()
        .map(|f| f.norm())
        .fold(0.0, f64::max)
        .max(1e-9)
}

/// alpha_max = 0 results for a direction G cannot resist or a state already violating
/// a constraint at alpha = 0. Prerequisite: `ws` evaluated at the preloaded state.
/// Open a path along `dir` from the preloaded state (alpha_max, its linear mode and
/// integrate_to): check the inputs, start `eval` on the path (`frozen`: geometry fixed
/// at the first evaluation) and evaluate the preloaded state. Returns the force scale
/// of step control and margins ([`force_scale`]).
pub(crate) fn open_path(
    grasp: &Grasp,
    pre: &Preloaded,
    dir: &Direction,
    settings: &Settings,
    frozen: bool,
    eval: &mut Evaluation,
) -> Result<f64> {
    super::validate::check_path(grasp, dir, settings)?;
    eval.start_path(*dir, frozen);
    evaluate(grasp, &pre.p_tc, pre.g_rank, &pre.state, eval)?;
    Ok(force_scale(pre))
}

pub(crate) fn uncontrollable(
    grasp: &Grasp,
    pre: &Preloaded,
    ws: &Evaluation,
    cons: &mut Constraints,
    f_scale: f64,
) -> Option<AlphaMax> {
    let outside = (ws.a_o - ws.project(&ws.a_o)).norm();
    let min0 = cons.evaluate(grasp, ws, &pre.state.q, f_scale);
    let unresisted = (outside > 1e-9 * ws.a_o.norm()).then(|| {
        let u = (ws.a_o - ws.project(&ws.a_o)) / outside;
        let r_wo = pre.state.x_wo.rotation;
        let f = r_wo * Vector3::new(u[0], u[1], u[2]);
        let m = r_wo * Vector3::new(u[3], u[4], u[5]);
        [f.x, f.y, f.z, m.x, m.y, m.z]
    });
    let binding = if unresisted.is_some() {
        Binding::of(ConstraintKind::Uncontrollable)
    } else if min0 < 0.0 {
        cons.binding().expect("a violated constraint")
    } else {
        return None;
    };
    let n = grasp.n_contacts();
    let r = residual(ws, &pre.state);
    Some(AlphaMax {
        alpha_max: 0.0,
        binding,
        active: vec![binding],
        limit: LimitState {
            f_c: forces_of(ws, n),
            m_n: torsions_of(ws, n),
            displacement: [0.0; 3],
            rotation: [0.0; 3],
            q: pre.state.q.clone(),
            torques: cons.torques().to_vec(),
            energy: object_energy(grasp, ws),
            work: 0.0,
            max_residual: r.norm(),
            max_residual_rel: 0.0,
        },
        steps: 0,
        evaluations: 1,
        unresisted,
    })
}

/// Steps ([`dp5_step`]) from `p.y_n` of at most `h_cap`, shrinking `h` until the error estimate
/// is within `tol` (no control when `None`, or once `h` reaches `h_floor`); a step
/// within round-off of `h_cap` is taken as `h_cap`. With `first_turn`, the first try is
/// abandoned at its second stage if its tangent has turned by more than that fraction
/// ([`FIRST_TURN`]), and retried where the turn would be that fraction.
/// Returns the step taken and its error estimate; `p.y_next` holds its end, evaluated.
#[allow(clippy::too_many_arguments)]
fn controlled_step(
    grasp: &Grasp,
    pre: &Preloaded,
    eval: &mut Evaluation,
    p: &mut PathBuffers,
    h: &mut f64,
    h_cap: f64,
    tol: Option<f64>,
    h_floor: f64,
    f_scale: f64,
    frozen: bool,
    evaluations: &mut usize,
    mut first_turn: Option<f64>,
) -> Result<(f64, f64)> {
    loop {
        let h_eff = if *h >= h_cap * (1.0 - 1e-12) {
            h_cap
        } else {
            *h
        };
        let limit = first_turn.take();
        let err = match dp5_step(grasp, pre, eval, p, h_eff, f_scale, frozen, limit)? {
            StepOutcome::Taken(err) => err,
            StepOutcome::Turning(turn) => {
                *evaluations += 1;
                *h = h_eff * (limit.unwrap_or(0.0) / turn).max(0.1);
                continue;
            }
        };
        *evaluations += EVALS_PER_STEP;
        match tol {
            Some(tol) if err > tol && h_eff > h_floor => *h = h_eff * step_factor(err, tol),
            _ => return Ok((h_eff, err)),
        }
    }
}

/// Accept `y_next` (evaluated in `eval`, already corrected by [`dp5_step`]) as the new
/// `y_n`: the tangent there into `v1`, and into `corr` the response to what residual
/// remains, for the next step. Returns that residual's norm.
fn settle(
    grasp: &Grasp,
    eval: &mut Evaluation,
    y_next: &State,
    y_n: &mut State,
    v1: &mut Increment,
    corr: &mut Increment,
) -> Result<f64> {
    rate(grasp, y_next, eval, v1)?;
    settle_with(grasp, eval, y_next, y_n, corr)
}

/// [`settle`] with the tangent at `y_next` already in `v1` (a step's `v_end`, swapped
/// in by the caller).
fn settle_with(
    grasp: &Grasp,
    eval: &mut Evaluation,
    y_next: &State,
    y_n: &mut State,
    corr: &mut Increment,
) -> Result<f64> {
    let r = residual_at(grasp, eval, y_next);
    respond_geometric(grasp, eval, &r, corr)?;
    y_n.copy_from(y_next);
    Ok(r.norm())
}

/// The constraints' margins at `y` (evaluated in `eval`), with M built there first, so
/// that the stability margin sees the tangent stiffness under the load (det M) and
/// not only K_O; the rate at an accepted `y` then reuses this M. Returns the smallest.
fn margins(
    grasp: &Grasp,
    eval: &mut Evaluation,
    cons: &mut Constraints,
    y: &State,
    f_scale: f64,
) -> Result<f64> {
    if eval.stability > 0.0 {
        build_geometric(grasp, y, eval)?;
    }
    Ok(cons.evaluate(grasp, eval, &y.q, f_scale))
}

/// Smallest step allowed before step control gives up, relative to alpha_cap.
const H_MIN_REL: f64 = 1e-14;

/// Steps in a row at the smallest step, and steps in all, after which a path is
/// abandoned: step control that cannot meet its tolerance (a grasp without squeeze or
/// stiffness, forces past the range of f64) would otherwise creep on at 1e-14 alpha_cap
/// a step for ever. A healthy path takes tens to a few thousand steps: the paper's
/// Table 1 at the tightest step_tolerance allowed (1e-10) takes at most 7,388.
const MAX_STEPS_AT_FLOOR: usize = 1000;
const MAX_STEPS: usize = 100_000;

/// Count a step of size `h` against the limits above; an error once they are passed.
fn stall_guard(at_floor: &mut usize, h: f64, floor: f64, steps: usize, alpha: f64) -> Result<()> {
    *at_floor = if h <= floor || !h.is_finite() {
        *at_floor + 1
    } else {
        0
    };
    if *at_floor > MAX_STEPS_AT_FLOOR || steps >= MAX_STEPS {
        return Err(Error::Stalled { alpha, steps });
    }
    Ok(())
}

/// First step: a tenth of the alpha over which the contact forces change by the
/// preload's size at the initial rate, at the default step tolerance; a tighter
/// tolerance `tol` shrinks it like every controlled step (h ~ tol^(1/3), the estimate
/// being O(h^3)), so that it also refines a path that is nearly straight. A looser one
/// does not enlarge it: the first step is tried before any error estimate exists.
fn first_step(
    v1: &Increment,
    layout: &crate::contact::ContactLayout,
    f_scale: f64,
    tol: f64,
    cap: f64,
) -> f64 {
    let rate = v1.largest_change(layout);
    if rate > 0.0 {
        (FIRST_STEP * f_scale / rate * (tol / DEFAULT_STEP_TOLERANCE).powf(0.2).min(1.0)).min(cap)
    } else {
        cap
    }
}

/// The first step, as a fraction of the alpha over which the contact forces change by
/// the preload's size at the initial rate.
const FIRST_STEP: f64 = 0.1;

/// `Settings::default().step_tolerance`, the tolerance the first step is sized for.
const DEFAULT_STEP_TOLERANCE: f64 = 1e-7;

/// Step-size factor from an error estimate (the embedded fourth-order solution's error
/// is O(h^5), and reliably so on these smooth paths: a rejected step may shrink tenfold
/// at once rather than being retried at a half several times).
fn step_factor(err: f64, tol: f64) -> f64 {
    if err <= 0.0 {
        5.0
    } else {
        (0.9 * (tol / err).powf(0.2)).clamp(0.1, 5.0)
    }
}

/// The first step of alpha_max is abandoned after its second stage (the Euler point at
/// a fifth of the step) when the tangent there differs from the first by more than this
/// fraction of its size (largest contact force rate, as in (M8)), and tried again at
/// the size that makes that difference this fraction (the difference grows in
/// proportion to the step), at least a tenth of the first (as [`step_factor`]). The
/// first step has no error estimate to go by, and the reach of [`FIRST_REACH`] first
/// steps that a nearly straight path (the paper hand's) needs to cross in one step is
/// three times too long on a path that curves (the Allegro sphere's: every first step
/// rejected, at err/tol 1.6 to 2800). As Hairer's initial step (`hinit` of DOPRI5)
/// sizes it from the second derivative seen on an Euler step, but on the step's own
/// second stage: a first step that passes costs nothing more, one that fails costs one
/// evaluation instead of six. Over the benchmark sets (README "Steps on real hands"),
/// thresholds from 0.03 to 0.06 change the mean evaluations by at most 3 %.
const FIRST_TURN: f64 = 0.03;

/// Step control after an accepted step: the standard step ([`step_factor`]), or the
/// smaller one that Gustafsson's predictive controller gives (Gustafsson 1994, as in
/// Hairer and Wanner's RADAU5), which also extrapolates the trend of the error's
/// constant over the last two accepted steps: h_{n+1} = h_n factor(e_n) (h_n /
/// h_{n-1}) (e_{n-1} / e_n)^(1/5). On the real hands' paths that constant grows two to
/// three times per step as the load turns the object (the path's curvature grows), so
/// the standard step, sized on the last error alone, was rejected about once per
/// Allegro sphere path. Only where both estimates are above 1 % of the
/// tolerance (below that they carry too little of the path to extrapolate).
#[derive(Debug, Default)]
struct StepControl {
    /// The last accepted step and its error estimate.
    last: Option<(f64, f64)>,
}

impl StepControl {
    /// The step after the accepted step `h` with error estimate `err` (tolerance `tol`).
    fn next(&mut self, h: f64, err: f64, tol: f64) -> f64 {
        let standard = h * step_factor(err, tol);
        let mut next = standard;
        if let Some((h_prev, err_prev)) = self.last
            && err >= 1e-2 * tol
            && err_prev >= 1e-2 * tol
        {
            let predicted = standard * (h / h_prev) * (err_prev / err).powf(0.2);
            next = next.min(predicted.max(0.1 * h));
        }
        self.last = Some((h, err));
        next
    }
}

/// alpha_max along `dir` from the preloaded state (docs/model.md section 5).
///
/// Integrates the quasi-static path with geometry updates (unless
/// `settings.update_geometry` is false) by the Dormand-Prince 5(4) pair, step size
/// controlled to `settings.step_tolerance` and capped where the margins predict a
/// crossing; when a step crosses a constraint, the crossing is located on the step's
/// continuous extension to `settings.alpha_tolerance` (relative).
/// The result names the binding constraint and carries the state at the limit.
pub fn alpha_max(
    grasp: &Grasp,
    pre: &Preloaded,
    dir: &Direction,
    settings: &Settings,
    ws: &mut Workspace,
) -> Result<AlphaMax> {
    let Workspace { eval, path } = ws;
    let f_scale = open_path(grasp, pre, dir, settings, !settings.update_geometry, eval)?;
    let mut cons = Constraints::new(grasp);
    if let Some(r) = uncontrollable(grasp, pre, eval, &mut cons, f_scale) {
        return Ok(r);
    }
    settle(
        grasp,
        eval,
        &pre.state,
        &mut path.y_n,
        &mut path.v1,
        &mut path.corr,
    )?;
    let cap = settings.alpha_cap;
    let tol = settings.step_tolerance;
    let (mut steps, mut evaluations) = (0usize, 1usize);
    let mut tally = Tally::default();
    let mut h = f64::NAN;
    // Margins at path.y_n (feasible) and at a bracket's ends, for regula falsi.
    cons.evaluate(grasp, eval, &path.y_n.q, f_scale);
    // margin_lo and margin_hi; the margins one accepted step back, for the step cap
    // (`crossing_cap`); the cheap bracket's scratch. The workspace's buffers, handed
    // back on return (lost only on an error, and then allocated again).
    let [
        mut margin_lo,
        mut margin_hi,
        mut margin_prev,
        mut cheap_lo,
        mut cheap_hi_m,
    ] = std::mem::take(&mut path.margins);
    for m in [
        &mut margin_lo,
        &mut margin_hi,
        &mut margin_prev,
        &mut cheap_lo,
        &mut cheap_hi_m,
    ] {
        m.clear();
        m.extend_from_slice(&cons.margin);
    }
    let mut alpha_prev = path.y_n.alpha;
    let mut w_n = eval.w_o;
    let mut at_floor = 0usize;
    let mut control = StepControl::default();
    let mut first_turn = Some(FIRST_TURN);
    let argmin = |m: &[f64]| {
        (0..m.len())
            .min_by(|&a, &b| m[a].total_cmp(&m[b]))
            .unwrap_or(0)
    };
    loop {
        if h.is_nan() {
            let h0 = first_step(&path.v1, &eval.grasp.layout, f_scale, tol, cap);
            h = (FIRST_REACH * h0).min(cap);
            if let Some(c) = probe_cap(
                grasp,
                eval,
                path,
                &mut cons,
                h0,
                f_scale,
                !settings.update_geometry,
                &margin_lo,
                &mut cheap_lo,
            ) {
                h = h.min(c.max(h0));
            }
        }
        {
            let h_cap = cap - path.y_n.alpha;
            let floor = H_MIN_REL * cap;
            let (h_eff, err) = controlled_step(
                grasp,
                pre,
                eval,
                path,
                &mut h,
                h_cap,
                Some(tol),
                floor,
                f_scale,
                !settings.update_geometry,
                &mut evaluations,
                first_turn.take(),
            )?;
            stall_guard(&mut at_floor, h_eff, floor, steps, path.y_n.alpha)?;
            // An uncontrolled step (at or below the floor, its error above the
            // tolerance) while the stability margin is the smallest at y_n: the path's
            // rates grow as 1 / det M towards the stability limit, step control can no
            // longer follow it, and such a step can land on another branch of the load
            // path, where det M is positive again and the path goes on past the limit.
            // The limit is y_n, within about a floor step of where det M reaches its
            // bound (docs/model.md 5.1, item 4).
            if err > tol && cons.ids[argmin(&margin_lo)].kind == ConstraintKind::Stability {
                evaluate(grasp, &pre.p_tc, pre.g_rank, &path.y_n, eval)?;
                let rn = residual(eval, &path.y_n).norm();
                tally.residual(rn, eval);
                let limit = limit_state(grasp, pre, eval, &mut cons, &path.y_n, f_scale, &tally);
                let binding = cons.ids[argmin(&margin_lo)];
                let near = 1e3 * settings.alpha_tolerance;
                let mut active = active_set(&cons.ids, &margin_lo, &margin_lo, near);
                if !active.contains(&binding) {
                    active.push(binding);
                    active.sort_by_key(|b| b.kind);
                }
                path.margins = [margin_lo, margin_hi, margin_prev, cheap_lo, cheap_hi_m];
                return Ok(AlphaMax {
                    alpha_max: path.y_n.alpha,
                    binding,
                    active,
                    limit,
                    steps,
                    evaluations,
                    unresisted: None,
                });
            }
            let min = margins(grasp, eval, &mut cons, &path.y_next, f_scale)?;
            if min >= 0.0 {
                tally.work += 0.5 * (w_n + eval.w_o).dot(&path.step_dx);
                w_n = eval.w_o;
                std::mem::swap(&mut path.v1, &mut path.v_end);
                let rn = settle_with(grasp, eval, &path.y_next, &mut path.y_n, &mut path.corr)?;
                tally.residual(rn, eval);
                std::mem::swap(&mut margin_prev, &mut margin_lo);
                margin_lo.copy_from_slice(&cons.margin);
                steps += 1;
                if path.y_n.alpha >= cap {
                    path.margins = [margin_lo, margin_hi, margin_prev, cheap_lo, cheap_hi_m];
                    let binding = Binding::of(ConstraintKind::Cap);
                    let limit =
                        limit_state(grasp, pre, eval, &mut cons, &path.y_n, f_scale, &tally);
                    return Ok(AlphaMax {
                        alpha_max: cap,
                        binding,
                        active: vec![binding],
                        limit,
                        steps,
                        evaluations,
                        unresisted: None,
                    });
                }
                h = control.next(h_eff, err, tol);
                let a_n = path.y_n.alpha;
                if let Some(c) = crossing_cap(&margin_prev, &margin_lo, a_n - alpha_prev) {
                    h = h.min(c.max(CAP_FLOOR * h));
                }
                alpha_prev = a_n;
                continue;
            }
            // A constraint was crossed within this step: locate the crossing on the
            // partial path.step by Illinois regula falsi on the margin of the constraint
            // violated at the bracket's infeasible end.
            margin_hi.copy_from_slice(&cons.margin);
            let mut bin = cons
                .binding()
                .unwrap_or(Binding::of(ConstraintKind::Stability));
            let kb = argmin(&margin_hi);
            // A step far past the crossing: its dense output is not trusted there (its
            // error, O(h^5) like the step's but with a larger constant, is not
            // controlled), so the step is taken again, to just past the crossing that
            // the secant of the followed margin predicts; its end is then the
            // crossing's bracket, or an ordinary step if the crossing lies beyond it.
            let s_sec = h_eff * margin_lo[kb] / (margin_lo[kb] - margin_hi[kb]);
            let h_err = if err > 0.0 {
                h_eff * (tol / err).powf(0.2)
            } else {
                f64::INFINITY
            };
            let retry = s_sec * (1.0 + OVERSHOOT);
            // Or one whose crossing falls where the dense output's error, estimated
            // from the step's (`dense_error`), is more than DENSE_BUDGET of the
            // tolerance: a step at its full error budget crossing at 0.88 of its length
            // left alpha_max 8e-7 off.
            let long = h_eff > DENSE_TRUSTED * h_err && retry < TRUST_END * h_eff;
            let uncertain = dense_error(s_sec / h_eff, err) > DENSE_BUDGET * tol;
            if s_sec.is_finite() && retry < h_eff && (long || uncertain) {
                h = retry;
                continue;
            }
            // The crossed step's end (its tangent is in `v_end`), for the dense output.
            path.y_end.copy_from(&path.y_next);
            let mut il = Illinois::new(h_eff, kb, &margin_lo, &margin_hi);
            path.y_lo.copy_from(&path.y_n);
            let mut dx_lo = nalgebra::Vector6::zeros();
            let mut w_lo = w_n;
            let mut polished = false;
            // Whether `eval` holds the evaluation of `path.y_lo` (the last trial was
            // feasible): the limit state is then read off it as it is.
            let mut eval_at_lo = false;
            // First on cheap trials, to within POLISH of the bracket's width: then one
            // exact trial just below the feasible end usually closes the bracket,
            // polished.
            let mut seed = None;
            // The bracket's target width with its feasible end at `lo` (into the step):
            // alpha_tolerance relative to the crossing's alpha, at least
            // [`bracket_floor`] of the step's end (y_n stays put during the search).
            let (alpha_n, alpha_tol) = (path.y_n.alpha, settings.alpha_tolerance);
            let width_at =
                move |lo: f64| (alpha_tol * (alpha_n + lo)).max(bracket_floor(alpha_n + h_eff));
            let mut cheap_hi = false;
            // (Not on a rolling object: a cheap trial's frames would carry the rolling
            // of the last evaluation, up to a step away.)
            if follows_state(cons.ids[kb].kind) && eval.rolling.is_none() {
                cheap_lo.copy_from_slice(&margin_lo);
                cheap_hi_m.copy_from_slice(&margin_hi);
                // Relative to the crossing's alpha, which the step's end bounds (not to
                // the step's start: on a first step that is 0).
                let width =
                    (POLISH * alpha_tol * (alpha_n + h_eff)).max(bracket_floor(alpha_n + h_eff));
                if let Some((c_lo, c_hi, c_kb)) = cheap_bracket(
                    grasp,
                    eval,
                    path,
                    &mut cons,
                    kb,
                    h_eff,
                    width,
                    f_scale,
                    !settings.update_geometry,
                    &mut cheap_lo,
                    &mut cheap_hi_m,
                )? {
                    margin_hi.copy_from_slice(&cheap_hi_m);
                    il = Illinois::new(c_hi, c_kb, &margin_lo, &margin_hi);
                    bin = cons.ids[c_kb];
                    // The exact trial goes POLISH of the bracket's width below the
                    // cheap bracket's feasible end: that end may lie within round-off of
                    // the crossing (inverse quadratic interpolation converges fast), and
                    // the exact margin differs from the cheap one at round-off (1e-13 to
                    // 1e-12 on the paper grasp), so a trial there read infeasible on
                    // more than half of the paper grasp's paths, costing another one or
                    // two trials. So offset, the trial is the polish trial itself.
                    let offset = POLISH * width_at(c_lo);
                    // (The polish trial itself only where the cheap bracket is no
                    // wider than that offset: its width is relative to the step's end,
                    // which on a crossing near the step's start is far wider than
                    // alpha_tolerance there, and the polish then has work left.)
                    seed = Some(if c_lo > offset {
                        (c_lo - offset, c_hi - c_lo <= offset)
                    } else {
                        (c_lo, false)
                    });
                    cheap_hi = true;
                }
            }
            for _ in 0..200 {
                let width_tol = width_at(il.lo);
                // Whether this trial is the seed that stands for the polish trial.
                let mut seeded = false;
                let s = if let Some((s, polish)) = seed.take() {
                    seeded = polish;
                    s
                } else if il.hi - il.lo <= width_tol {
                    // Closed: one trial just below the secant's crossing (POLISH).
                    let (ml, mh) = (margin_lo[il.kb], margin_hi[il.kb]);
                    if polished || !(ml > 0.0 && mh < 0.0) {
                        break;
                    }
                    polished = true;
                    let s = il.lo + (il.hi - il.lo) * ml / (ml - mh) - POLISH * width_tol;
                    if !(s > il.lo && s < il.hi) {
                        break;
                    }
                    s
                } else {
                    il.point(width_tol)
                };
                // Judged on its corrected state evaluated exactly (kinematics included,
                // so the joint torques too): the bracket's feasible end is then the
                // limit state reported, margin for margin.
                dense_trial(grasp, pre, eval, path, s, h_eff)?;
                evaluations += EVALS_PER_TRIAL;
                let m = margins(grasp, eval, &mut cons, &path.y_next, f_scale)?;
                if m >= 0.0 {
                    // A feasible seed is the polish trial (it is POLISH below the cheap
                    // bracket's crossing).
                    polished |= seeded;
                    margin_lo.copy_from_slice(&cons.margin);
                    il.feasible(s, &margin_lo);
                    path.y_lo.copy_from(&path.y_next);
                    dx_lo = path.step_dx;
                    w_lo = eval.w_o;
                    eval_at_lo = true;
                } else {
                    eval_at_lo = false;
                    cheap_hi = false;
                    margin_hi.copy_from_slice(&cons.margin);
                    bin = cons.binding().unwrap_or(bin);
                    il.infeasible(s, &margin_hi, &margin_lo, argmin(&margin_hi));
                }
            }
            if cheap_hi {
                // The infeasible end came from a cheap trial, POLISH of the width above
                // the exact feasible end: the margins it cannot give exactly are taken
                // from that end for the active set.
                for (k, id) in cons.ids.iter().enumerate() {
                    if !follows_state(id.kind) {
                        margin_hi[k] = margin_lo[k];
                    }
                }
            }
            if il.lo > 0.0 {
                tally.work += 0.5 * (w_n + w_lo).dot(&dx_lo);
            }
            // The limit was corrected onto the equilibrium manifold by its trial.
            if !eval_at_lo {
                evaluate(grasp, &pre.p_tc, pre.g_rank, &path.y_lo, eval)?;
            }
            let rn = residual(eval, &path.y_lo).norm();
            tally.residual(rn, eval);
            let limit = limit_state(grasp, pre, eval, &mut cons, &path.y_lo, f_scale, &tally);
            let active = active_set(
                &cons.ids,
                &margin_lo,
                &margin_hi,
                1e3 * settings.alpha_tolerance,
            );
            path.margins = [margin_lo, margin_hi, margin_prev, cheap_lo, cheap_hi_m];
            return Ok(AlphaMax {
                alpha_max: path.y_lo.alpha,
                binding: bin,
                active,
                limit,
                steps,
                evaluations,
                unresisted: None,
            });
        }
    }
}

/// The constraints active at a limit: violated at the bracket's infeasible end
/// (margins `hi`) or within `near` of their bound at its feasible end (`lo`), in kind
/// order. One allocation whatever the count, and sort_by_key is stable: the
/// constraints' own order breaks ties within a kind.
fn active_set(ids: &[Binding], lo: &[f64], hi: &[f64], near: f64) -> Vec<Binding> {
    let mut active: Vec<Binding> = Vec::with_capacity(ids.len());
    for (b, (m_l, m_h)) in ids.iter().zip(lo.iter().zip(hi)) {
        if *m_h < 0.0 || *m_l <= near {
            active.push(*b);
        }
    }
    active.sort_by_key(|b| b.kind);
    active
}

/// What a path accumulates for its limit's report: the work done by the load (J,
/// trapezoidal per accepted step) and the largest equilibrium residual at the states
/// it settled on, absolute (N, N m) and relative to the load.
#[derive(Default)]
struct Tally {
    work: f64,
    max_residual: f64,
    max_residual_rel: f64,
}

impl Tally {
    /// Count the residual norm `rn` of the state evaluated in `eval`.
    fn residual(&mut self, rn: f64, eval: &Evaluation) {
        self.max_residual = self.max_residual.max(rn);
        self.max_residual_rel = self
            .max_residual_rel
            .max(rn / eval.w_o.norm().max(f64::MIN_POSITIVE));
    }
}

/// The report of the state `s` (evaluated in `eval`).
#[allow(clippy::too_many_arguments)]
fn limit_state(
    grasp: &Grasp,
    pre: &Preloaded,
    eval: &Evaluation,
    cons: &mut Constraints,
    s: &State,
    f_scale: f64,
    tally: &Tally,
) -> LimitState {
    cons.evaluate(grasp, eval, &s.q, f_scale);
    let n = grasp.n_contacts();
    let rel = pre.state.x_wo.inverse() * s.x_wo;
    let rv = rel.rotation.scaled_axis();
    LimitState {
        f_c: forces_of(eval, n),
        m_n: torsions_of(eval, n),
        displacement: [
            rel.translation.vector.x,
            rel.translation.vector.y,
            rel.translation.vector.z,
        ],
        rotation: [rv.x, rv.y, rv.z],
        q: s.q.clone(),
        torques: cons.torques().to_vec(),
        energy: object_energy(grasp, eval),
        work: tally.work,
        max_residual: tally.max_residual,
        max_residual_rel: tally.max_residual_rel,
    }
}

/// The force part (f_x, f_y, f_z) of each contact at the evaluated state (N).
pub(crate) fn forces_of(eval: &Evaluation, n: usize) -> Vec<[f64; 3]> {
    let lay = &eval.grasp.layout;
    (0..n)
        .map(|i| {
            let o = lay.offset(i);
            [eval.f_c[o], eval.f_c[o + 1], eval.f_c[o + 2]]
        })
        .collect()
}

/// Each contact's moment about its normal at the evaluated state (N m, 0 at a point
/// contact).
pub(crate) fn torsions_of(eval: &Evaluation, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| eval.grasp.layout.torsion(eval.f_c.as_slice(), i))
        .collect()
}

/// Integrate the path along `dir` from the preloaded state to `alpha_target`, ignoring
/// the constraints (for convergence and equilibrium studies). Returns the final state
/// and the largest relative equilibrium residual |G f + w_ext,O| / |w_ext| at the
/// accepted steps.
pub fn integrate_to(
    grasp: &Grasp,
    pre: &Preloaded,
    dir: &Direction,
    alpha_target: f64,
    settings: &Settings,
    stepping: Stepping,
    ws: &mut Workspace,
) -> Result<(State, f64)> {
    if !(alpha_target.is_finite() && alpha_target >= 0.0) {
        return Err(Error::Internal(format!(
            "integrate_to: alpha_target {alpha_target}"
        )));
    }
    let Workspace { eval, path } = ws;
    let f_scale = open_path(grasp, pre, dir, settings, !settings.update_geometry, eval)?;
    settle(
        grasp,
        eval,
        &pre.state,
        &mut path.y_n,
        &mut path.v1,
        &mut path.corr,
    )?;
    let tol = settings.step_tolerance;
    let mut max_rel: f64 = 0.0;
    let mut h = match stepping {
        Stepping::Fixed(n) => alpha_target / n.max(1) as f64,
        Stepping::Adaptive => f64::NAN,
    };
    let tol = match stepping {
        Stepping::Adaptive => Some(tol),
        Stepping::Fixed(_) => None,
    };
    let (mut at_floor, mut steps) = (0usize, 0usize);
    let mut control = StepControl::default();
    while path.y_n.alpha < alpha_target {
        if h.is_nan() {
            h = first_step(
                &path.v1,
                &eval.grasp.layout,
                f_scale,
                settings.step_tolerance,
                alpha_target,
            );
        }
        let remaining = alpha_target - path.y_n.alpha;
        let floor = H_MIN_REL * alpha_target;
        steps += 1;
        let mut evaluations = 0;
        let (h_eff, err) = controlled_step(
            grasp,
            pre,
            eval,
            path,
            &mut h,
            remaining,
            tol,
            floor,
            f_scale,
            !settings.update_geometry,
            &mut evaluations,
            None,
        )?;
        if tol.is_some() {
            stall_guard(&mut at_floor, h_eff, floor, steps, path.y_n.alpha)?;
        }
        if let Some(tol) = tol {
            h = control.next(h_eff, err, tol);
        }
        std::mem::swap(&mut path.v1, &mut path.v_end);
        let rn = settle_with(grasp, eval, &path.y_next, &mut path.y_n, &mut path.corr)?;
        max_rel = max_rel.max(rn / eval.w_o.norm().max(f64::MIN_POSITIVE));
        if h_eff == remaining {
            path.y_n.alpha = alpha_target;
        }
    }
    Ok((path.y_n.clone(), max_rel))
}

#[cfg(test)]
mod tests {
    use super::{StepControl, step_factor};

    /// Errors e = c h^5 whose constant c grows by `g` per accepted step: the predictive
    /// step is the one at which the next constant (g times the last) gives e = 0.9^5 tol,
    /// where the standard step (sized on the last constant) would give g 0.9^5 tol.
    #[test]
    fn predictive_step_extrapolates_a_growing_error_constant() {
        let tol = 1e-7;
        let c0 = 0.5 * tol; // e = c0 h^5, h in units of the first step
        for g in [1.5, 3.0, 10.0] {
            let mut control = StepControl::default();
            let h1 = 1.0;
            let h2 = control.next(h1, c0 * h1.powi(5), tol);
            // No history yet: the standard step.
            assert_eq!(h2, h1 * step_factor(c0, tol));
            let c2 = g * c0;
            let h3 = control.next(h2, c2 * h2.powi(5), tol);
            let e3 = g * c2 * h3.powi(5);
            let want = 0.9f64.powi(5) * tol;
            assert!(
                (e3 / want - 1.0).abs() < 1e-12,
                "g = {g}: predicted e {e3:e}, want {want:e}"
            );
        }
    }

    /// A falling or tiny error constant leaves the standard step.
    #[test]
    fn predictive_step_never_lengthens_the_standard_one() {
        let tol = 1e-7;
        let mut control = StepControl::default();
        let h2 = control.next(1.0, 0.5 * tol, tol);
        let e2 = 0.1 * tol * h2.powi(5);
        assert_eq!(control.next(h2, e2, tol), h2 * step_factor(e2, tol));
        let mut control = StepControl::default();
        let h2 = control.next(1.0, 1e-3 * tol, tol);
        let e2 = 0.9 * tol;
        assert_eq!(control.next(h2, e2, tol), h2 * step_factor(e2, tol));
    }
}
