//! The Dormand-Prince 5(4) step of the continuation and its continuous extension
//! (docs/model.md section 2.6): the stages on the state's own coordinates (the object's
//! turn as a rotation vector from the step's start, its position in W), the step with
//! its equilibrium correction and error estimate, and the corrected, exactly evaluated
//! trial states of a crossing search (section 5.2).

use super::evaluate::{
    Evaluation, Increment, PathBuffers, State, apply, contact_components, corrected_frames,
    evaluate, rate, residual, respond_geometric,
};
use super::{Grasp, Preloaded};
use crate::error::Result;
use nalgebra::Vector3;
/// The Dormand-Prince 5(4) pair (Dormand and Prince 1980; Hairer, Norsett and Wanner,
/// Solving ODEs I, section II.5): nodes, stage coefficients (row i: a_i,j, j < i), the
/// fifth-order weights (the seventh stage, at the step's end, is the next step's first:
/// FSAL), the weights' difference to the embedded fourth-order solution, and the
/// coefficients of the fourth-order continuous extension (Hairer's DOPRI5 `contd5`).
pub(super) mod dp5 {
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
pub(super) fn dexp_inv(xi: &Vector3<f64>, w: &Vector3<f64>) -> Vector3<f64> {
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

/// The stage data of a step, borrowed from [`PathBuffers`]: its start `y_n` with the
/// correction `corr`, the stage tangents, and each stage's turn rate pulled back to
/// y_n's frame (`pull`, rad) and velocity in W (`vel`, m), per unit alpha.
pub(super) struct Stages<'a> {
    pub(super) y_n: &'a State,
    pub(super) corr: &'a Increment,
    pub(super) k: [&'a Increment; 7],
    pub(super) pull: &'a [Vector3<f64>; 7],
    pub(super) vel: &'a [Vector3<f64>; 7],
}

impl<'a> Stages<'a> {
    /// The stage data of a step from [`PathBuffers`]' fields, borrowed one by one (a
    /// stage's state is written into another of them): k_1 = `v1`, k_2..k_6 = `stages`,
    /// k_7 = `v_end`.
    pub(super) fn of(
        y_n: &'a State,
        corr: &'a Increment,
        v1: &'a Increment,
        stages: &'a [Increment],
        v_end: &'a Increment,
        pull: &'a [Vector3<f64>; 7],
        vel: &'a [Vector3<f64>; 7],
    ) -> Self {
        Stages {
            y_n,
            corr,
            k: [
                v1, &stages[0], &stages[1], &stages[2], &stages[3], &stages[4], v_end,
            ],
            pull,
            vel,
        }
    }

    /// The state y_n (+) (corr + h sum_j w_j k_j) into `out` at load `alpha`: q, the
    /// forces and m_n as vectors; the turn as the rotation vector from y_n's frame, from
    /// the stages' pulled-back rates; the position in W, from the stages' velocities.
    /// With `chord` = (a, y_1), a (y_1 - y_0) is added too, y_0 = y_n (+) corr (the
    /// dense output's chord term).
    pub(super) fn state(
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
pub(super) fn pull_back(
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
/// forces, h |sum_j e_j k_j| (and |.| / e on a soft contact's moment) relative to
/// `f_scale`, and on the object's turn, h |sum_j e_j xi'_j| in rad, the larger of the
/// two, O(h^5), which is returned ([`StepOutcome::Taken`]; docs/model.md (M8)). `step.dx` receives the
/// step's twist from y_n (body frame of y_n). With `max_turn`, the step is abandoned
/// after its second stage if the tangent there differs from `v1` by more than that
/// fraction of `v1`'s largest contact force rate ([`StepOutcome::Turning`]; the caller
/// retries it shorter).
#[allow(clippy::too_many_arguments)]
pub(super) fn dp5_step(
    grasp: &Grasp,
    pre: &Preloaded,
    eval: &mut Evaluation,
    p: &mut PathBuffers,
    h: f64,
    f_scale: f64,
    frozen: bool,
    max_turn: Option<f64>,
) -> Result<StepOutcome> {
    let PathBuffers {
        y_n,
        y_star,
        y_next,
        v1,
        step_dx,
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
        Stages::of(y_n, corr, v1, stages, v_end, stage_pull, stage_vel).state(
            &w,
            h,
            alpha0 + dp5::C[i] * h,
            None,
            out,
        );
        if i == 6 {
            break;
        }
        evaluate(grasp, &pre.p_tc, pre.g_rank, y_star, eval)?;
        rate(grasp, y_star, eval, &mut stages[i - 1])?;
        (stage_pull[i], stage_vel[i]) = pull_back(&r_n, &stages[i - 1], &y_star.x_wo);
        if let (1, Some(limit)) = (i, max_turn) {
            let layout = &eval.grasp.layout;
            let k1 = v1.largest_change(layout);
            if k1 > 0.0 {
                let turn =
                    Increment::largest_combination(layout, &[&stages[0], &*v1], &[1.0, -1.0]) / k1;
                if turn > limit {
                    return Ok(StepOutcome::Turning(turn));
                }
            }
        }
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
    *step_dx = twist(y_n, y_next);
    let k = Stages::of(y_n, corr, v1, stages, v_end, stage_pull, stage_vel).k;
    let err = Increment::largest_combination(&eval.grasp.layout, &k, &dp5::E);
    // The turn's own estimate, in rad: a turn off by delta turns the world-fixed load in
    // O by delta, a relative load error of delta, so it is held to the same tolerance
    // as the relative force error. Towards a stability limit the turn is what moves
    // fastest, and the forces alone let its error through (tests/curved_path.rs).
    let mut turn = Vector3::zeros();
    for (pj, &ej) in stage_pull.iter().zip(&dp5::E) {
        turn += pj * ej;
    }
    Ok(StepOutcome::Taken(h * (err / f_scale).max(turn.norm())))
}

/// What [`dp5_step`] did.
pub(super) enum StepOutcome {
    /// The step was taken; its error estimate (M8).
    Taken(f64),
    /// Abandoned after its second stage: the tangent there differs from the step's first
    /// by this fraction of its size, more than `max_turn`.
    Turning(f64),
}

/// The twist of `y`'s object pose from `y_n`'s, (dp; rotation vector) in y_n's body
/// frame (m; rad): a step's increment of X_WO, for the work of the load.
fn twist(y_n: &State, y: &State) -> nalgebra::Vector6<f64> {
    let rel = y_n.x_wo.inverse() * y.x_wo;
    let (tr, rv) = (rel.translation.vector, rel.rotation.scaled_axis());
    nalgebra::Vector6::new(tr.x, tr.y, tr.z, rv.x, rv.y, rv.z)
}

/// The contact frames and stacked contact components of the corrected state `s` into
/// `eval` (the kinematics and stiffness stay those of the uncorrected end), exactly as
/// [`evaluate`] would compute them at `s`: the margins checked on a step's end are then
/// those of the state reported at the limit. A first-order update f_c += df_c would
/// miss the turn of a deformable object's contact frames with the correction's forces,
/// which with the bracket closed to 1e-7 leaves a limit state 1e-9 N outside its cone.
pub(super) fn sync_contacts(grasp: &Grasp, eval: &mut Evaluation, s: &State, frozen: bool) {
    if !frozen {
        let d = &eval.dir.wrench_w;
        let w_f = s.x_wo.rotation.inverse() * Vector3::new(d[0], d[1], d[2]) * s.alpha;
        corrected_frames(grasp, eval.rolling.as_ref(), s, &w_f, &mut eval.frames);
    }
    contact_components(&eval.grasp.layout, &eval.frames, s, &mut eval.f_c);
}

/// The continuous extension (M8a) of the step of size `h` from `p.y_n` to `p.y_end` at
/// `s` (0 < s < h) into `p.y_star`, uncorrected; returns its alpha.
pub(super) fn dense_state(p: &mut PathBuffers, s: f64, h: f64) -> f64 {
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
    Stages::of(y_n, corr, v1, stages, v_end, stage_pull, stage_vel).state(
        &w,
        h,
        alpha,
        Some((th - u + 2.0 * th * u, y_end)),
        y_star,
    );
    alpha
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
pub(super) fn dense_trial(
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
        step_dx,
        c2,
        ..
    } = p;
    evaluate(grasp, &pre.p_tc, pre.g_rank, y_star, eval)?;
    // The correction with the last M built (as in `dp5_step`) and this state's stiffness.
    let r = residual(eval, y_star);
    respond_geometric(grasp, eval, &r, c2)?;
    apply(y_star, c2, 1.0, alpha, y_next);
    evaluate(grasp, &pre.p_tc, pre.g_rank, y_next, eval)?;
    *step_dx = twist(y_n, y_next);
    Ok(())
}

/// State evaluations of a [`dense_trial`].
pub(super) const EVALS_PER_TRIAL: usize = 2;

/// State evaluations per step of [`dp5_step`]: five inner stages and the end.
pub(super) const EVALS_PER_STEP: usize = 6;
