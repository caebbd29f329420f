//! alpha_max by continuation (docs/model.md sections 2 and 5, the paper's Algorithm 2):
//! the quasi-static path from the preloaded state under a growing world-fixed load,
//! integrated by the Dormand-Prince 5(4) pair (the object's turn on the rotation
//! group) under step control, with the equilibrium residual fed back at every step, the
//! steps capped where the margins predict a crossing, and the first crossing located
//! by safeguarded regula falsi on the step's continuous extension.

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

/// The Dormand-Prince 5(4) pair (Dormand and Prince 1980; Hairer, Norsett and Wanner,
/// Solving ODEs I, section II.5): nodes, stage coefficients (row i: a_i,j, j < i), the
/// fifth-order weights (the seventh stage, at the step's end, is the next step's first:
/// FSAL), the weights' difference to the embedded fourth-order solution, and the
/// coefficients of the fourth-order continuous extension (Hairer's DOPRI5 `contd5`).
mod dp5 {
    pub const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
    pub const A: [[f64; 6]; 7] = [
        [0.0; 6],
        [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
        [
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
            0.0,
            0.0,
        ],
        [
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
            0.0,
        ],
        [
            35.0 / 384.0,
            0.0,
            500.0 / 1113.0,
            125.0 / 192.0,
            -2187.0 / 6784.0,
            11.0 / 84.0,
        ],
    ];
    /// b - b* (the seventh entry multiplies the end's tangent).
    pub const E: [f64; 7] = [
        71.0 / 57600.0,
        0.0,
        -71.0 / 16695.0,
        71.0 / 1920.0,
        -17253.0 / 339200.0,
        22.0 / 525.0,
        -1.0 / 40.0,
    ];
    pub const D: [f64; 7] = [
        -12715105075.0 / 11282082432.0,
        0.0,
        87487479700.0 / 32700410799.0,
        -10690763975.0 / 1880347072.0,
        701980252875.0 / 199316789632.0,
        -1453857185.0 / 822651844.0,
        69997945.0 / 29380423.0,
    ];
}

/// J_r^-1(xi) w: the rate of the rotation vector xi of R = R_0 exp(xi) whose body-frame
/// angular rate is w (the inverse of SO(3)'s right Jacobian; w + 1/2 xi x w to first
/// order). Exact, so the pull-back of the stages' turn rates keeps the method's order
/// however far the object turns within a step (Munthe-Kaas' RK on Lie groups).
fn dexp_inv(xi: &Vector3<f64>, w: &Vector3<f64>) -> Vector3<f64> {
    let t2 = xi.norm_squared();
    let c = if t2 < 1e-2 {
        1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
    } else {
        let t = t2.sqrt();
        1.0 / t2 - (1.0 + t.cos()) / (2.0 * t * t.sin())
    };
    let xw = xi.cross(w);
    w + xw * 0.5 + xi.cross(&xw) * c
}

/// The stage tangents of a step: k_1 = `v1`, k_2..k_6 = `stages`, k_7 = `v_end`.
fn tangents<'a>(
    v1: &'a Increment,
    stages: &'a [Increment],
    v_end: &'a Increment,
) -> [&'a Increment; 7] {
    [
        v1, &stages[0], &stages[1], &stages[2], &stages[3], &stages[4], v_end,
    ]
}

/// The stage data of a step, borrowed from [`PathBuffers`]: its start `y_n` with the
/// correction `corr`, the stage tangents, and each stage's turn rate pulled back to
/// y_n's frame (`pull`, rad) and velocity in W (`vel`, m), per unit alpha.
struct Stages<'a> {
    y_n: &'a State,
    corr: &'a Increment,
    k: [&'a Increment; 7],
    pull: &'a [Vector3<f64>; 7],
    vel: &'a [Vector3<f64>; 7],
}

impl Stages<'_> {
    /// The state y_n (+) (corr + h sum_j w_j k_j) into `out` at load `alpha`: q, the
    /// forces and m_n as vectors; the turn as the rotation vector from y_n's frame, from
    /// the stages' pulled-back rates; the position in W, from the stages' velocities.
    /// With `chord` = (a, y_1), a (y_1 - y_0) is added too, y_0 = y_n (+) corr (the
    /// dense output's chord term).
    fn state(
        &self,
        w: &[f64; 7],
        h: f64,
        alpha: f64,
        chord: Option<(f64, &State)>,
        out: &mut State,
    ) {
        let (y_n, corr) = (self.y_n, self.corr);
        let r_n = y_n.x_wo.rotation;
        let mut xi = Vector3::new(corr.dx[3], corr.dx[4], corr.dx[5]);
        let mut pos =
            y_n.x_wo.translation.vector + r_n * Vector3::new(corr.dx[0], corr.dx[1], corr.dx[2]);
        for j in 0..y_n.q.len() {
            out.q[j] = y_n.q[j] + corr.dq[j];
        }
        for i in 0..y_n.f_o.len() {
            out.f_o[i] = y_n.f_o[i] + corr.df_o[i];
            out.m_n[i] = y_n.m_n[i] + corr.dm_n[i];
        }
        if let Some((a, y1)) = chord {
            for j in 0..y_n.q.len() {
                out.q[j] += a * (y1.q[j] - out.q[j]);
            }
            for i in 0..y_n.f_o.len() {
                let d = (y1.f_o[i] - out.f_o[i]) * a;
                out.f_o[i] += d;
                out.m_n[i] += a * (y1.m_n[i] - out.m_n[i]);
            }
            let xi1 = (r_n.inverse() * y1.x_wo.rotation).scaled_axis();
            xi += (xi1 - xi) * a;
            pos += (y1.x_wo.translation.vector - pos) * a;
        }
        for (j, &wj) in w.iter().enumerate() {
            if wj == 0.0 {
                continue;
            }
            let c = h * wj;
            let k = self.k[j];
            for (q, dq) in out.q.iter_mut().zip(&k.dq) {
                *q += c * dq;
            }
            for i in 0..out.f_o.len() {
                out.f_o[i] += k.df_o[i] * c;
                out.m_n[i] += k.dm_n[i] * c;
            }
            xi += self.pull[j] * c;
            pos += self.vel[j] * c;
        }
        out.x_wo = nalgebra::Isometry3::from_parts(
            pos.into(),
            r_n * nalgebra::UnitQuaternion::from_scaled_axis(xi),
        );
        out.alpha = alpha;
    }
}

/// A stage's turn rate pulled back to the frame `r_n` of y_n, and its velocity in W,
/// from its tangent `k` (body frame of the stage) and the stage's pose `x_wo`.
fn pull_back(
    r_n: &nalgebra::UnitQuaternion<f64>,
    k: &Increment,
    x_wo: &nalgebra::Isometry3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let w = Vector3::new(k.dx[3], k.dx[4], k.dx[5]);
    let v = Vector3::new(k.dx[0], k.dx[1], k.dx[2]);
    let xi = (r_n.inverse() * x_wo.rotation).scaled_axis();
    (dexp_inv(&xi, &w), x_wo.rotation * v)
}

/// One Dormand-Prince 5(4) step of size `h` from `y_n` into `y_next` (docs/model.md
/// section 2.6), left evaluated in `eval` and corrected onto the equilibrium manifold,
/// with its tangent in `v_end`. `v1` is the tangent at `y_n` and `corr` the response to
/// its equilibrium residual (cached by the caller: retries of the step share them);
/// every stage point carries `corr`. The object's turn is integrated as a rotation
/// vector from y_n's frame with each stage's body rate pulled back by the exact
/// dexp^-1 ([`dexp_inv`]), its position in W with each stage's velocity R_WO v_O: summed
/// as body-frame vectors, the rates would lose their commutators and the method would
/// be second order in the turn. The path advances with the fifth-order result; the
/// error estimate is its difference to the embedded fourth-order one on the contact
/// forces, h |sum_j e_j k_j| (and |.| / e on a soft contact's moment), O(h^5), relative
/// to `f_scale`, which is returned. `step.dx` receives the step's twist from y_n (body
/// frame of y_n).
fn dp5_step(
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
        step,
        corr,
        c2,
        v_end,
        stages,
        stage_pull,
        stage_vel,
        ..
    } = p;
    let alpha0 = y_n.alpha;
    let r_n = y_n.x_wo.rotation;
    (stage_pull[0], stage_vel[0]) = pull_back(&r_n, v1, &y_n.x_wo);
    for i in 1..7 {
        let mut w = [0.0; 7];
        w[..6].copy_from_slice(&dp5::A[i]);
        let out = if i < 6 { &mut *y_star } else { &mut *y_next };
        Stages {
            y_n,
            corr,
            k: tangents(v1, stages, v_end),
            pull: stage_pull,
            vel: stage_vel,
        }
        .state(&w, h, alpha0 + dp5::C[i] * h, None, out);
        if i == 6 {
            break;
        }
        evaluate(grasp, &pre.p_tc, pre.g_rank, y_star, eval)?;
        rate(grasp, y_star, eval, &mut stages[i - 1])?;
        (stage_pull[i], stage_vel[i]) = pull_back(&r_n, &stages[i - 1], &y_star.x_wo);
    }
    evaluate(grasp, &pre.p_tc, pre.g_rank, y_next, eval)?;
    // Put y_next back on the equilibrium manifold (the response with the last stage's
    // M and y_next's stiffness) and carry the force change into the evaluation, so that
    // the margins are those of the corrected state.
    let r = residual(eval, y_next);
    respond_geometric(grasp, eval, &r, c2)?;
    apply(y_next, c2, 1.0, alpha0 + h, y_star);
    std::mem::swap(y_star, y_next);
    sync_contacts(grasp, eval, y_next, frozen);
    rate(grasp, y_next, eval, v_end)?;
    (stage_pull[6], stage_vel[6]) = pull_back(&r_n, v_end, &y_next.x_wo);
    let rel = y_n.x_wo.inverse() * y_next.x_wo;
    let (tr, rv) = (rel.translation.vector, rel.rotation.scaled_axis());
    step.dx = nalgebra::Vector6::new(tr.x, tr.y, tr.z, rv.x, rv.y, rv.z);
    let k = tangents(v1, stages, v_end);
    let lay = &eval.grasp.layout;
    let mut err: f64 = 0.0;
    for i in 0..y_n.f_o.len() {
        let (mut df, mut dm) = (Vector3::zeros(), 0.0);
        for (kj, &e) in k.iter().zip(&dp5::E) {
            df += kj.df_o[i] * e;
            dm += kj.dm_n[i] * e;
        }
        err = err.max(df.norm());
        let fl = lay.model(i).friction_length();
        if fl > 0.0 {
            err = err.max(dm.abs() / fl);
        }
    }
    Ok(err * h / f_scale)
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

/// The continuous extension (M8a) of the step of size `h` from `p.y_n` to `p.y_end` at
/// `s` (0 < s < h) into `p.y_star`, uncorrected; returns its alpha.
fn dense_state(p: &mut PathBuffers, s: f64, h: f64) -> f64 {
    let PathBuffers {
        y_n,
        y_star,
        y_end,
        v1,
        v_end,
        stages,
        stage_pull,
        stage_vel,
        corr,
        ..
    } = p;
    let th = s / h;
    let u = th * (1.0 - th);
    let mut w = dp5::D.map(|d| u * u * d);
    w[0] += u * (1.0 - th);
    w[6] -= th * u;
    let alpha = y_n.alpha + s;
    Stages {
        y_n,
        corr,
        k: tangents(v1, stages, v_end),
        pull: stage_pull,
        vel: stage_vel,
    }
    .state(&w, h, alpha, Some((th - u + 2.0 * th * u, y_end)), y_star);
    alpha
}

/// The constraints' margins (into `cons.margin`) at the state `s` into the crossed step,
/// from the continuous extension corrected onto (M5) with the last evaluation's
/// stiffness and M, with the contact frames and components of the corrected state
/// computed exactly but no new evaluation: exact (to the correction's second order)
/// for the margins that read only the forces, the frames and q ([`follows_state`]),
/// stale for the others (the effort's J, the stability's K_O and M). `p.y_next`
/// receives the corrected state.
#[allow(clippy::too_many_arguments)]
fn cheap_trial(
    grasp: &Grasp,
    eval: &mut Evaluation,
    p: &mut PathBuffers,
    cons: &mut Constraints,
    s: f64,
    h: f64,
    f_scale: f64,
    frozen: bool,
) -> Result<()> {
    let alpha = dense_state(p, s, h);
    let r = residual_at(grasp, eval, &p.y_star);
    respond_geometric(grasp, eval, &r, &mut p.c2)?;
    apply(&p.y_star, &p.c2, 1.0, alpha, &mut p.y_next);
    sync_contacts(grasp, eval, &p.y_next, frozen);
    cons.evaluate(grasp, eval, &p.y_next.q, f_scale);
    Ok(())
}

/// Whether a constraint's margin reads only the contact forces, their frames and q (so
/// that [`cheap_trial`] gives it exactly).
fn follows_state(kind: ConstraintKind) -> bool {
    matches!(
        kind,
        ConstraintKind::Contact
            | ConstraintKind::Friction
            | ConstraintKind::Energy
            | ConstraintKind::Stress
            | ConstraintKind::JointLimit
    )
}

/// Illinois regula falsi on the bracket [lo, hi] of a crossing (alpha's units, from the
/// crossed step's start), following the margin `kb`, whose values at the ends are
/// `g_lo` > 0 > `g_hi` (halved at an end kept twice in a row, so that the bracket
/// shrinks from both sides).
struct Illinois {
    lo: f64,
    hi: f64,
    g_lo: f64,
    g_hi: f64,
    side: i8,
    kb: usize,
}

impl Illinois {
    fn new(hi: f64, kb: usize, m_lo: &[f64], m_hi: &[f64]) -> Self {
        Illinois {
            lo: 0.0,
            hi,
            g_lo: m_lo[kb],
            g_hi: m_hi[kb],
            side: 0,
            kb,
        }
    }

    /// The regula falsi point on the followed margin, or the midpoint if that falls
    /// outside (lo, hi).
    fn point(&self) -> f64 {
        let s = self.lo + (self.hi - self.lo) * self.g_lo / (self.g_lo - self.g_hi);
        if s > self.lo && s < self.hi {
            s
        } else {
            0.5 * (self.lo + self.hi)
        }
    }

    /// A feasible trial at `s` with the margins `m`: the new feasible end.
    fn feasible(&mut self, s: f64, m: &[f64]) {
        self.lo = s;
        self.g_lo = m[self.kb];
        if self.side == 1 {
            self.g_hi *= 0.5;
        }
        self.side = 1;
    }

    /// An infeasible trial at `s` with the margins `m`, those of the feasible end being
    /// `m_lo`. If the followed margin holds at `s`, another constraint crossed first:
    /// the search follows `first` (its index) from then on.
    fn infeasible(&mut self, s: f64, m: &[f64], m_lo: &[f64], first: usize) {
        self.hi = s;
        if m[self.kb] >= 0.0 {
            self.kb = first;
            self.g_lo = m_lo[self.kb];
            self.side = 0;
        } else if self.side == -1 {
            self.g_lo *= 0.5;
        } else {
            self.side = -1;
        }
        self.g_hi = m[self.kb];
    }
}

/// Trials of [`cheap_bracket`] before it gives up (the exact search then starts from
/// the whole step).
const CHEAP_TRIALS: usize = 60;

/// The crossing of the crossed step of size `h` bracketed on [`cheap_trial`]s to `width`
/// (alpha's units) by Illinois regula falsi, following the margin `kb` (of a kind that
/// [`follows_state`]) from its values `m_lo` at the step's start and `m_hi` at its end,
/// switching to another such margin that turns out to cross first. Only the margins
/// that follow the state judge a trial. Returns the bracket's ends (its feasible end
/// inside the step) and the margin followed, with the margins at the infeasible end in
/// `hi_margins` (and at the feasible one in `lo_margins`); `None` when the bracket does
/// not close (it then leaves no trace but the scratch buffers).
#[allow(clippy::too_many_arguments)]
fn cheap_bracket(
    grasp: &Grasp,
    eval: &mut Evaluation,
    p: &mut PathBuffers,
    cons: &mut Constraints,
    kb: usize,
    h: f64,
    width: f64,
    f_scale: f64,
    frozen: bool,
    lo_margins: &mut [f64],
    hi_margins: &mut [f64],
) -> Result<Option<(f64, f64, usize)>> {
    let mut il = Illinois::new(h, kb, lo_margins, hi_margins);
    for _ in 0..CHEAP_TRIALS {
        if il.hi - il.lo <= width {
            return Ok((il.lo > 0.0).then_some((il.lo, il.hi, il.kb)));
        }
        let s = il.point();
        cheap_trial(grasp, eval, p, cons, s, h, f_scale, frozen)?;
        let mut worst: Option<(usize, f64)> = None;
        for (k, (id, &m)) in cons.ids.iter().zip(&cons.margin).enumerate() {
            if follows_state(id.kind) && worst.is_none_or(|w| m < w.1) {
                worst = Some((k, m));
            }
        }
        let Some((kw, mw)) = worst else {
            return Ok(None);
        };
        if mw >= 0.0 {
            lo_margins.copy_from_slice(&cons.margin);
            il.feasible(s, lo_margins);
        } else {
            hi_margins.copy_from_slice(&cons.margin);
            il.infeasible(s, hi_margins, lo_margins, kw);
        }
    }
    Ok(None)
}

/// The state at `s` (0 < s < h) into the step of size h from `p.y_n` to `p.y_end`,
/// left evaluated in `eval` and corrected onto the equilibrium manifold, by the step's
/// fourth-order continuous extension (docs/model.md section 2.6; Hairer's DOPRI5
/// `contd5`, (M8a)): with theta = s / h and u = theta (1 - theta),
///
/// y(theta) = y_0 + (theta - u + 2 theta u)(y_1 - y_0)
///            + h (u (1 - theta) k_1 - theta u k_7 + u^2 sum_j d_j k_j),
///
/// on the same coordinates as the stages (turn as rotation vector from y_n's frame,
/// position in W). The trial costs two evaluations
/// (the interpolated state; its correction, evaluated exactly) where a partial step
/// would cost seven. `p.y_next` receives the corrected state and `p.step.dx` its twist
/// from y_n (body frame of y_n, for the work).
fn dense_trial(
    grasp: &Grasp,
    pre: &Preloaded,
    eval: &mut Evaluation,
    p: &mut PathBuffers,
    s: f64,
    h: f64,
) -> Result<()> {
    let alpha = dense_state(p, s, h);
    let PathBuffers {
        y_n,
        y_star,
        y_next,
        step,
        c2,
        ..
    } = p;
    evaluate(grasp, &pre.p_tc, pre.g_rank, y_star, eval)?;
    // The correction with the last M built (as in `dp5_step`) and this state's stiffness.
    let r = residual(eval, y_star);
    respond_geometric(grasp, eval, &r, c2)?;
    apply(y_star, c2, 1.0, alpha, y_next);
    evaluate(grasp, &pre.p_tc, pre.g_rank, y_next, eval)?;
    let rel = y_n.x_wo.inverse() * y_next.x_wo;
    let (tr, rv) = (rel.translation.vector, rel.rotation.scaled_axis());
    step.dx = nalgebra::Vector6::new(tr.x, tr.y, tr.z, rv.x, rv.y, rv.z);
    Ok(())
}

/// State evaluations of a [`dense_trial`].
const EVALS_PER_TRIAL: usize = 2;

/// State evaluations per step of [`dp5_step`]: five inner stages and the end.
const EVALS_PER_STEP: usize = 6;

/// Steps ([`dp5_step`]) from `p.y_n` of at most `h_cap`, shrinking `h` until the error estimate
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
        let err = dp5_step(grasp, pre, eval, p, h_eff, f_scale, frozen)?;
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

/// Once the crossing's bracket is closed (width <= `alpha_tolerance`), one more trial at
/// this fraction of the width below the crossing estimated by the secant of the followed
/// margin. The feasible end may otherwise lie anywhere in the bracket, depending on the
/// side the trials happened to fall: alpha_max would jump by up to the width for a tiny
/// change of the grasp, and at the default 1e-6 the width alone would exceed the 5e-7
/// accuracy kept on alpha_max (tests/accuracy_tight.rs). On a bracket this narrow the
/// secant's error is far below the offset, so the trial is feasible and alpha_max lies
/// within about 1e-3 alpha_tolerance of the crossing.
const POLISH: f64 = 1e-3;

/// How far past a predicted crossing a step is allowed to reach, relative to the
/// distance to it: the crossing then lies in the last tenth of the step, where its
/// dense output is nearly as accurate as its end.
const OVERSHOOT: f64 = 0.1;

/// A crossing step no longer than this fraction of the step that its error estimate
/// allows has a dense output well within the step tolerance (the error scales as h^5:
/// 0.5^5 of the step's, whose estimate is below the tolerance).
const DENSE_TRUSTED: f64 = 0.5;

/// A crossing at or past this fraction of its step is located on the step's dense
/// output whatever the step's size (the output's error vanishes at the step's end,
/// where it meets the end's exact value and tangent).
const TRUST_END: f64 = 0.9;

/// The step cap never falls below this fraction of the step that error control
/// allows (a margin just above zero would otherwise make the steps vanish).
const CAP_FLOOR: f64 = 1e-3;

/// The step from the last accepted state to just past ([`OVERSHOOT`]) the first
/// crossing that the secant of each decreasing margin predicts, from the margins one
/// step back (`prev`) and now (`cur`), `dalpha` apart; `None` when no margin falls.
/// Capping steps so keeps the step that crosses a constraint short, its crossing near
/// its end.
fn crossing_cap(prev: &[f64], cur: &[f64], dalpha: f64) -> Option<f64> {
    if dalpha.is_nan() || dalpha <= 0.0 {
        return None;
    }
    let mut d = f64::INFINITY;
    for (p, c) in prev.iter().zip(cur) {
        if c < p && *c >= 0.0 {
            d = d.min(c * dalpha / (p - c));
        }
    }
    d.is_finite().then_some(d * (1.0 + OVERSHOOT))
}

/// The first step of alpha_max, in first steps of [`first_step`] (which sizes the
/// first step of a path without constraints, `integrate_to`'s): a path whose
/// constraints the probe of [`probe_cap`] puts within reach is capped there instead.
const FIRST_REACH: f64 = 5.0;

/// The step cap of [`crossing_cap`] before the first step, from a cheap trial at `s`
/// along the initial tangent (y_n (+) (corr + s v1), its contact frames and components
/// computed exactly, no evaluation) against the margins `m0` at y_n: the secant of each
/// margin predicts its crossing to first order, as the margins of the last accepted
/// step do later.
#[allow(clippy::too_many_arguments)]
fn probe_cap(
    grasp: &Grasp,
    eval: &mut Evaluation,
    p: &mut PathBuffers,
    cons: &mut Constraints,
    s: f64,
    f_scale: f64,
    frozen: bool,
    m0: &[f64],
) -> Option<f64> {
    let r_n = p.y_n.x_wo.rotation;
    (p.stage_pull[0], p.stage_vel[0]) = pull_back(&r_n, &p.v1, &p.y_n.x_wo);
    let mut w = [0.0; 7];
    w[0] = 1.0;
    Stages {
        y_n: &p.y_n,
        corr: &p.corr,
        k: tangents(&p.v1, &p.stages, &p.v_end),
        pull: &p.stage_pull,
        vel: &p.stage_vel,
    }
    .state(&w, s, p.y_n.alpha + s, None, &mut p.y_star);
    sync_contacts(grasp, eval, &p.y_star, frozen);
    cons.evaluate(grasp, eval, &p.y_star.q, f_scale);
    crossing_cap(m0, &cons.margin, s)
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
    let rate = v1.largest_change(layout, None);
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
    let (mut work, mut max_res, mut max_res_rel) = (0.0, 0.0f64, 0.0f64);
    let mut h = f64::NAN;
    // Margins at path.y_n (feasible) and at a bracket's ends, for regula falsi.
    cons.evaluate(grasp, eval, &path.y_n.q, f_scale);
    let mut margin_lo = cons.margin.clone();
    let mut margin_hi = cons.margin.clone();
    // The margins and alpha one accepted step back, for the step cap (`crossing_cap`).
    let mut margin_prev = cons.margin.clone();
    // Scratch margins of the cheap bracket.
    let (mut cheap_lo, mut cheap_hi_m) = (cons.margin.clone(), cons.margin.clone());
    let mut alpha_prev = path.y_n.alpha;
    let mut w_n = eval.w_o;
    let mut at_floor = 0usize;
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
            )?;
            stall_guard(&mut at_floor, h_eff, floor, steps, path.y_n.alpha)?;
            let min = margins(grasp, eval, &mut cons, &path.y_next, f_scale)?;
            if min >= 0.0 {
                work += 0.5 * (w_n + eval.w_o).dot(&path.step.dx);
                w_n = eval.w_o;
                std::mem::swap(&mut path.v1, &mut path.v_end);
                let rn = settle_with(grasp, eval, &path.y_next, &mut path.y_n, &mut path.corr)?;
                max_res = max_res.max(rn);
                max_res_rel = max_res_rel.max(rn / eval.w_o.norm().max(f64::MIN_POSITIVE));
                std::mem::swap(&mut margin_prev, &mut margin_lo);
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
            let argmin = |m: &[f64]| {
                (0..m.len())
                    .min_by(|&a, &b| m[a].total_cmp(&m[b]))
                    .unwrap_or(0)
            };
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
            if h_eff > DENSE_TRUSTED * h_err && s_sec.is_finite() && retry < TRUST_END * h_eff {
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
            // First on cheap trials, to within POLISH of the bracket's width: then one
            // exact trial at the feasible end usually closes the bracket, polished.
            let mut seed = None;
            let mut cheap_hi = false;
            // (Not on a rolling object: a cheap trial's frames would carry the rolling
            // of the last evaluation, up to a step away.)
            if follows_state(cons.ids[kb].kind) && eval.rolling.is_none() {
                cheap_lo.copy_from_slice(&margin_lo);
                cheap_hi_m.copy_from_slice(&margin_hi);
                let width =
                    POLISH * settings.alpha_tolerance * path.y_n.alpha.max(f64::MIN_POSITIVE);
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
                    seed = Some(c_lo);
                    cheap_hi = true;
                }
            }
            for _ in 0..200 {
                let width_tol =
                    settings.alpha_tolerance * (path.y_n.alpha + il.lo).max(f64::MIN_POSITIVE);
                let s = if let Some(s) = seed.take() {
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
                    il.point()
                };
                // Judged on its corrected state evaluated exactly (kinematics included,
                // so the joint torques too): the bracket's feasible end is then the
                // limit state reported, margin for margin.
                dense_trial(grasp, pre, eval, path, s, h_eff)?;
                evaluations += EVALS_PER_TRIAL;
                let m = margins(grasp, eval, &mut cons, &path.y_next, f_scale)?;
                if m >= 0.0 {
                    margin_lo.copy_from_slice(&cons.margin);
                    il.feasible(s, &margin_lo);
                    path.y_lo.copy_from(&path.y_next);
                    dx_lo = path.step.dx;
                    w_lo = eval.w_o;
                } else {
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
                work += 0.5 * (w_n + w_lo).dot(&dx_lo);
            }
            // The limit was corrected onto the equilibrium manifold by its trial.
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
        std::mem::swap(&mut path.v1, &mut path.v_end);
        let rn = settle_with(grasp, eval, &path.y_next, &mut path.y_n, &mut path.corr)?;
        max_rel = max_rel.max(rn / eval.w_o.norm().max(f64::MIN_POSITIVE));
        if h_eff == remaining {
            path.y_n.alpha = alpha_target;
        }
    }
    Ok((path.y_n.clone(), max_rel))
}
