//! alpha_max by continuation (docs/model.md sections 2 and 5, the paper's Algorithm 2):
//! the quasi-static path from the preloaded state under a growing world-fixed load,
//! integrated by Kutta's third-order method (with the Lie-group correction of the
//! object's turn) under step control, with the equilibrium residual fed back at every
//! step and the first constraint crossing located by safeguarded regula falsi on the
//! partial step.

use super::constraints::{Binding, ConstraintKind, Constraints};
use super::evaluate::{
    Evaluation, Increment, PathBuffers, State, Workspace, apply, build_geometric,
    contact_components, corrected_frames, evaluate, object_energy, rate, residual, residual_at,
    respond_geometric,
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
    /// wrench in C_i is (f_c[i], m_n[i]).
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
    let outside = (ws.a_o - ws.p_range * ws.a_o).norm();
    let min0 = cons.evaluate(grasp, ws, &pre.state.q, f_scale);
    let unresisted = (outside > 1e-9 * ws.a_o.norm()).then(|| {
        let u = (ws.a_o - ws.p_range * ws.a_o) / outside;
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

/// One step of Kutta's third-order method, of size `h`, from `y_n` into `y_next`, which
/// is left evaluated in `eval` (docs/model.md section 2.6). `v1` is the tangent at
/// `y_n` and `corr` the response to its equilibrium residual (both cached by the caller,
/// since retries of the step share them); `step` receives the total increment.
///
/// Stages: k1 = v1 at y_n, k2 at y_n + h/2 k1, k3 at y_n - h k1 + 2 h k2 (each stage
/// point also carries `corr`); y_next = y_n + h/6 (k1 + 4 k2 + k3). The error estimate
/// is that of the embedded midpoint rule y_n + h k2 (second order, so the estimate is
/// O(h^3)): |y_next - (y_n + h k2)| = h/6 |k1 - 2 k2 + k3| on the contact forces,
/// relative to `f_scale`; the path advances with the third-order result (local
/// extrapolation). Returns that estimate.
fn kutta3(
    grasp: &Grasp,
    pre: &Preloaded,
    eval: &mut Evaluation,
    p: &mut PathBuffers,
    h: f64,
    f_scale: f64,
    frozen: bool,
) -> Result<f64> {
    let PathBuffers {
        y_n,
        y_star,
        y_next,
        v1,
        v2,
        step,
        corr,
        c2,
        ..
    } = p;
    let alpha = y_n.alpha + h;
    // Stage 2 at the midpoint.
    step.combine(1.0, corr, 0.5 * h, v1);
    apply(y_n, step, 1.0, y_n.alpha + 0.5 * h, y_star);
    evaluate(grasp, &pre.p_tc, pre.g_rank, y_star, eval)?;
    rate(grasp, y_star, eval, v2)?;
    let r2 = y_star.x_wo.rotation;
    // Stage 3 at the end, from the extrapolated rate 2 k2 - k1; its tangent k3 is kept
    // in `c2` until the step is combined.
    step.combine(-h, v1, 2.0 * h, v2);
    step.add_scaled(1.0, corr);
    apply(y_n, step, 1.0, alpha, y_star);
    evaluate(grasp, &pre.p_tc, pre.g_rank, y_star, eval)?;
    rate(grasp, y_star, eval, c2)?;
    let r3 = y_star.x_wo.rotation;
    step.combine(1.0, v1, -2.0, v2);
    step.add_scaled(1.0, c2);
    let err = step.largest_change(&eval.grasp.layout, None) * h / 6.0;
    step.combine(h / 6.0, v1, 4.0 * h / 6.0, v2);
    step.add_scaled(h / 6.0, c2);
    step.add_scaled(1.0, corr);
    // The turn is a body-frame rate on SO(3): summed as vectors, the stages' rates lose
    // their commutators, an O(h^3) local error that would make the rotation (and, on an
    // object that turns as it is loaded, the forces) second order only. Each stage's
    // rate is pulled back to y_n's frame by dexp^-1 to first order, w + 1/2 xi x w, xi
    // the stage point's turn from y_n (Munthe-Kaas' RK on Lie groups).
    let th = |d: &Increment| nalgebra::Vector3::new(d.dx[3], d.dx[4], d.dx[5]);
    let xi2 = th(corr) + th(v1) * (0.5 * h);
    let xi3 = th(corr) + th(v1) * (-h) + th(v2) * (2.0 * h);
    let dth = (xi2.cross(&th(v2)) * 4.0 + xi3.cross(&th(c2))) * (0.5 * h / 6.0);
    for k in 0..3 {
        step.dx[3 + k] += dth[k];
    }
    apply(y_n, step, 1.0, alpha, y_next);
    // dp is a body-frame velocity: each stage's is rotated by that stage's pose
    // (p' = R_WO v_O), or the position would lose the method's order.
    let dp = |d: &Increment| nalgebra::Vector3::new(d.dx[0], d.dx[1], d.dx[2]);
    let p = y_n.x_wo.translation.vector
        + y_n.x_wo.rotation * (dp(corr) + dp(v1) * (h / 6.0))
        + r2 * (dp(v2) * (4.0 * h / 6.0))
        + r3 * (dp(c2) * (h / 6.0));
    y_next.x_wo.translation.vector = p;
    evaluate(grasp, &pre.p_tc, pre.g_rank, y_next, eval)?;
    // Put y_next back on the equilibrium manifold (the response with the last stage's
    // M and y_next's stiffness) and carry the force change into the evaluation, so that
    // the margins are those of the corrected state.
    let r = residual(eval, y_next);
    respond_geometric(grasp, eval, &r, c2)?;
    apply(y_next, c2, 1.0, alpha, y_star);
    std::mem::swap(y_star, y_next);
    sync_contacts(grasp, eval, y_next, frozen);
    step.add_scaled(1.0, c2);
    Ok(err / f_scale)
}

/// The contact frames and stacked contact components of the corrected state `s` into
/// `eval` (the kinematics and stiffness stay those of the uncorrected end), exactly as
/// [`evaluate`] would compute them at `s`: the margins checked on a step's end are then
/// those of the state reported at the limit. A first-order update f_c += df_c would
/// miss the turn of a deformable object's contact frames with the correction's forces,
/// which with the bracket closed to 1e-7 leaves a limit state 1e-9 N outside its cone.
fn sync_contacts(grasp: &Grasp, eval: &mut Evaluation, s: &State, frozen: bool) {
    if !frozen {
        let d = &eval.dir.wrench_w;
        let w_f = s.x_wo.rotation.inverse() * Vector3::new(d[0], d[1], d[2]) * s.alpha;
        corrected_frames(grasp, eval.rolling.as_ref(), s, &w_f, &mut eval.frames);
    }
    contact_components(&eval.grasp.layout, &eval.frames, s, &mut eval.f_c);
}

/// State evaluations per step of [`kutta3`].
const EVALS_PER_STEP: usize = 3;

/// Steps ([`kutta3`], Kutta's third-order method) from `p.y_n` of at most `h_cap`, shrinking `h` until the error estimate
/// is within `tol` (no control when `None`, or once `h` reaches `h_floor`); a step
/// within round-off of `h_cap` is taken as `h_cap`. Returns the step taken and its
/// error estimate; `p.y_next` holds its end, evaluated.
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
) -> Result<(f64, f64)> {
    loop {
        let h_eff = if *h >= h_cap * (1.0 - 1e-12) {
            h_cap
        } else {
            *h
        };
        let err = kutta3(grasp, pre, eval, p, h_eff, f_scale, frozen)?;
        *evaluations += EVALS_PER_STEP;
        match tol {
            Some(tol) if err > tol && h_eff > h_floor => *h = h_eff * step_factor(err, tol),
            _ => return Ok((h_eff, err)),
        }
    }
}

/// Accept `y_next` (evaluated in `eval`, already corrected by [`kutta3`]) as the new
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

/// Once the crossing's bracket is closed (width <= `alpha_tolerance`), one more trial at
/// this fraction of the width below the crossing estimated by the secant of the followed
/// margin. The feasible end may otherwise lie anywhere in the bracket, depending on the
/// side the trials happened to fall: alpha_max would jump by up to the width for a tiny
/// change of the grasp, and at the default 1e-6 the width alone would exceed the 5e-7
/// accuracy kept on alpha_max (tests/accuracy_tight.rs). On a bracket this narrow the
/// secant's error is far below the offset, so the trial is feasible and alpha_max lies
/// within about 1e-3 alpha_tolerance of the crossing.
const POLISH: f64 = 1e-3;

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
    let rate = v1.largest_change(layout, None);
    if rate > 0.0 {
        (0.1 * f_scale / rate * (tol / DEFAULT_STEP_TOLERANCE).cbrt().min(1.0)).min(cap)
    } else {
        cap
    }
}

/// `Settings::default().step_tolerance`, the tolerance the first step is sized for.
const DEFAULT_STEP_TOLERANCE: f64 = 1e-6;

/// Step-size factor from an error estimate (the embedded midpoint rule's error is
/// O(h^3), and reliably so on these smooth paths: a rejected step may shrink twentyfold
/// at once rather than being retried at a fifth several times).
fn step_factor(err: f64, tol: f64) -> f64 {
    if err <= 0.0 {
        4.0
    } else {
        (0.9 * (tol / err).cbrt()).clamp(0.05, 4.0)
    }
}

/// alpha_max along `dir` from the preloaded state (docs/model.md section 5).
///
/// Integrates the quasi-static path with geometry updates (unless
/// `settings.update_geometry` is false) by Kutta's third-order method, step size controlled to
/// `settings.step_tolerance`; when a step crosses a constraint, the crossing is located
/// on the partial step from the step's start to `settings.alpha_tolerance` (relative).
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
    let (mut work, mut max_res, mut max_res_rel) = (0.0, 0.0f64, 0.0f64);
    let mut h = f64::NAN;
    // Margins at path.y_n (feasible) and at a bracket's ends, for regula falsi.
    cons.evaluate(grasp, eval, &path.y_n.q, f_scale);
    let mut margin_lo = cons.margin.clone();
    let mut margin_hi = cons.margin.clone();
    let mut w_n = eval.w_o;
    let mut at_floor = 0usize;
    loop {
        if h.is_nan() {
            h = first_step(&path.v1, &eval.grasp.layout, f_scale, tol, cap);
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
            )?;
            stall_guard(&mut at_floor, h_eff, floor, steps, path.y_n.alpha)?;
            let min = margins(grasp, eval, &mut cons, &path.y_next, f_scale)?;
            if min >= 0.0 {
                work += 0.5 * (w_n + eval.w_o).dot(&path.step.dx);
                w_n = eval.w_o;
                let rn = settle(
                    grasp,
                    eval,
                    &path.y_next,
                    &mut path.y_n,
                    &mut path.v1,
                    &mut path.corr,
                )?;
                max_res = max_res.max(rn);
                max_res_rel = max_res_rel.max(rn / eval.w_o.norm().max(f64::MIN_POSITIVE));
                margin_lo.copy_from_slice(&cons.margin);
                steps += 1;
                if path.y_n.alpha >= cap {
                    let binding = Binding::of(ConstraintKind::Cap);
                    let limit = limit_state(
                        grasp,
                        pre,
                        eval,
                        &mut cons,
                        &path.y_n,
                        f_scale,
                        work,
                        max_res,
                        max_res_rel,
                    );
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
                h = h_eff * step_factor(err, tol);
                continue;
            }
            // A constraint was crossed within this step: locate the crossing on the
            // partial path.step by Illinois regula falsi on the margin of the constraint
            // violated at the bracket's infeasible end.
            let argmin = |m: &[f64]| {
                (0..m.len())
                    .min_by(|&a, &b| m[a].total_cmp(&m[b]))
                    .unwrap_or(0)
            };
            margin_hi.copy_from_slice(&cons.margin);
            let mut bin = cons
                .binding()
                .unwrap_or(Binding::of(ConstraintKind::Stability));
            let mut kb = argmin(&margin_hi);
            let (mut lo, mut hi) = (0.0, h_eff);
            let (mut g_lo, mut g_hi) = (margin_lo[kb], margin_hi[kb]);
            path.y_lo.copy_from(&path.y_n);
            let mut dx_lo = nalgebra::Vector6::zeros();
            let mut w_lo = w_n;
            let mut side = 0i8;
            let mut polished = false;
            for _ in 0..200 {
                let width_tol =
                    settings.alpha_tolerance * (path.y_n.alpha + lo).max(f64::MIN_POSITIVE);
                let s = if hi - lo <= width_tol {
                    // Closed: one trial just below the secant's crossing (POLISH).
                    let (ml, mh) = (margin_lo[kb], margin_hi[kb]);
                    if polished || !(ml > 0.0 && mh < 0.0) {
                        break;
                    }
                    polished = true;
                    let s = lo + (hi - lo) * ml / (ml - mh) - POLISH * width_tol;
                    if !(s > lo && s < hi) {
                        break;
                    }
                    s
                } else {
                    let s = lo + (hi - lo) * g_lo / (g_lo - g_hi);
                    if s > lo && s < hi { s } else { 0.5 * (lo + hi) }
                };
                kutta3(
                    grasp,
                    pre,
                    eval,
                    path,
                    s,
                    f_scale,
                    !settings.update_geometry,
                )?;
                // Judge the trial on its corrected state evaluated exactly (kinematics
                // included, so the joint torques too): the bracket's feasible end is then
                // the limit state reported, margin for margin.
                evaluate(grasp, &pre.p_tc, pre.g_rank, &path.y_next, eval)?;
                evaluations += EVALS_PER_STEP + 1;
                let m = margins(grasp, eval, &mut cons, &path.y_next, f_scale)?;
                if m >= 0.0 {
                    lo = s;
                    margin_lo.copy_from_slice(&cons.margin);
                    g_lo = margin_lo[kb];
                    path.y_lo.copy_from(&path.y_next);
                    dx_lo = path.step.dx;
                    w_lo = eval.w_o;
                    if side == 1 {
                        g_hi *= 0.5; // Illinois: halve the end that was kept
                    }
                    side = 1;
                } else {
                    hi = s;
                    margin_hi.copy_from_slice(&cons.margin);
                    bin = cons.binding().unwrap_or(bin);
                    if margin_hi[kb] >= 0.0 {
                        // Another constraint crosses first: follow that one.
                        kb = argmin(&margin_hi);
                        g_lo = margin_lo[kb];
                        side = 0;
                    } else if side == -1 {
                        g_lo *= 0.5;
                    } else {
                        side = -1;
                    }
                    g_hi = margin_hi[kb];
                }
            }
            if lo > 0.0 {
                work += 0.5 * (w_n + w_lo).dot(&dx_lo);
            }
            // The limit was corrected onto the equilibrium manifold by `kutta3`.
            evaluate(grasp, &pre.p_tc, pre.g_rank, &path.y_lo, eval)?;
            let rn = residual(eval, &path.y_lo).norm();
            max_res = max_res.max(rn);
            max_res_rel = max_res_rel.max(rn / eval.w_o.norm().max(f64::MIN_POSITIVE));
            let limit = limit_state(
                grasp,
                pre,
                eval,
                &mut cons,
                &path.y_lo,
                f_scale,
                work,
                max_res,
                max_res_rel,
            );
            let near = 1e3 * settings.alpha_tolerance;
            // One allocation whatever the count (and sort_by_key is stable: the
            // constraints' own order breaks ties within a kind).
            let mut active: Vec<Binding> = Vec::with_capacity(cons.ids.len());
            for (b, (m_l, m_h)) in cons.ids.iter().zip(margin_lo.iter().zip(&margin_hi)) {
                if *m_h < 0.0 || *m_l <= near {
                    active.push(*b);
                }
            }
            active.sort_by_key(|b| b.kind);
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

/// The report of the state `s` (evaluated in `eval`).
#[allow(clippy::too_many_arguments)]
fn limit_state(
    grasp: &Grasp,
    pre: &Preloaded,
    eval: &Evaluation,
    cons: &mut Constraints,
    s: &State,
    f_scale: f64,
    work: f64,
    max_residual: f64,
    max_residual_rel: f64,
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
        work,
        max_residual,
        max_residual_rel,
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
        )?;
        if tol.is_some() {
            stall_guard(&mut at_floor, h_eff, floor, steps, path.y_n.alpha)?;
        }
        if let Some(tol) = tol {
            h = h_eff * step_factor(err, tol);
        }
        let rn = settle(
            grasp,
            eval,
            &path.y_next,
            &mut path.y_n,
            &mut path.v1,
            &mut path.corr,
        )?;
        max_rel = max_rel.max(rn / eval.w_o.norm().max(f64::MIN_POSITIVE));
        if h_eff == remaining {
            path.y_n.alpha = alpha_target;
        }
    }
    Ok((path.y_n.clone(), max_rel))
}
