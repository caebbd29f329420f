//! Forward kinematics, point Jacobians and inverse kinematics of a [`HandModel`].
//!
//! Pinocchio-style: the model is constant, a [`HandData`] workspace preallocated once
//! by [`HandData::new`] is filled in place by free functions, and none of them
//! allocates after that.

use nalgebra::{DMatrix, DVector, Isometry3, Matrix3xX, Point3, UnitQuaternion, Vector3};

use super::model::{HandModel, JointKind, MAX_JOINT_VALUE};
use crate::error::{Error, Result};

/// Per-configuration workspace of a hand. Sizes are fixed by the model.
#[derive(Debug, Clone)]
pub struct HandData {
    /// X_WT: pose of each finger's tip link in W (filled by [`forward_kinematics`]).
    pub x_wt: Vec<Isometry3<f64>>,
    /// p_W,pad: position of each finger's pad centre in W (m).
    pub p_wpad: Vec<Point3<f64>>,
    /// World axis of each movable chain joint, per finger in chain order.
    axis_w: Vec<Vec<Vector3<f64>>>,
    /// World position of each movable chain joint's frame origin, per finger.
    origin_w: Vec<Vec<Point3<f64>>>,
    ik: IkWorkspace,
}

#[derive(Debug, Clone, Default)]
struct IkWorkspace {
    /// Stacked Jacobian, transposed: n_q x 3 m for m targets.
    jac_t: DMatrix<f64>,
    jjt: DMatrix<f64>,
    err: DVector<f64>,
    err_prev: DVector<f64>,
    y: DVector<f64>,
    dq: DVector<f64>,
    q_try: Vec<f64>,
    q_prev: Vec<f64>,
    q_best: Vec<f64>,
}

impl HandData {
    /// A workspace for `model`, every buffer allocated here once.
    pub fn new(model: &HandModel) -> Self {
        let nf = model.fingers.len();
        let nq = model.nq();
        HandData {
            x_wt: vec![Isometry3::identity(); nf],
            p_wpad: vec![Point3::origin(); nf],
            axis_w: model
                .fingers
                .iter()
                .map(|f| vec![Vector3::zeros(); f.joints.len()])
                .collect(),
            origin_w: model
                .fingers
                .iter()
                .map(|f| vec![Point3::origin(); f.joints.len()])
                .collect(),
            ik: IkWorkspace {
                jac_t: DMatrix::zeros(nq, 3 * nf),
                jjt: DMatrix::zeros(3 * nf, 3 * nf),
                err: DVector::zeros(3 * nf),
                err_prev: DVector::zeros(3 * nf),
                y: DVector::zeros(3 * nf),
                dq: DVector::zeros(nq),
                q_try: vec![0.0; nq],
                q_prev: vec![0.0; nq],
                q_best: vec![0.0; nq],
            },
        }
    }
}

/// Joint value of a chain joint: multiplier * q[var] + offset (rad or m).
#[inline]
fn joint_value(j: &super::model::ChainJoint, q: &[f64]) -> f64 {
    j.multiplier * q[j.var] + j.offset
}

/// Forward kinematics of every finger at `q` (length n_q, in the model's joint order).
///
/// Fills `data.x_wt` (X_WT per finger), `data.p_wpad` (pad centres in W) and the joint
/// axes and origins that [`point_jacobian`] needs.
///
/// # Panics
/// If `q.len() != model.nq()`: callers validate user input first (see
/// [`check_configuration`]).
pub fn forward_kinematics(model: &HandModel, data: &mut HandData, q: &[f64]) {
    assert_eq!(q.len(), model.nq(), "q has the wrong length");
    for (k, finger) in model.fingers.iter().enumerate() {
        let mut x = Isometry3::identity();
        let (axes, origins) = (&mut data.axis_w[k], &mut data.origin_w[k]);
        for ((j, axis_w), origin_w) in finger.joints.iter().zip(axes).zip(origins) {
            x *= j.x_prev_j;
            *axis_w = x.rotation * j.axis_j.into_inner();
            *origin_w = Point3::from(x.translation.vector);
            let v = joint_value(j, q);
            // The joint's motion composed on its own part of x (a pure turn leaves the
            // translation, a pure slide the rotation): the same values as composing
            // the whole isometry, without the products by zero and one.
            match j.kind {
                JointKind::Revolute => x.rotation *= UnitQuaternion::from_axis_angle(&j.axis_j, v),
                JointKind::Prismatic => {
                    x.translation.vector += x.rotation * (j.axis_j.into_inner() * v)
                }
            }
        }
        x *= finger.x_last_t;
        data.x_wt[k] = x;
        data.p_wpad[k] = x * Point3::from(finger.pad.p_tpad);
    }
}

/// Positional Jacobian, in W, of a point fixed in finger `finger`'s tip link.
///
/// `p_tp` is the point in the tip-link frame T (m). Output `jac` (3 x n_q): column j is
/// d p_WP / d q_j (m/rad, or dimensionless for a prismatic joint); columns of joints not
/// on the finger's chain are zero. A mimic joint contributes multiplier times its
/// column to its source's variable.
///
/// Prerequisite: [`forward_kinematics`] at the current q.
pub fn point_jacobian(
    model: &HandModel,
    data: &HandData,
    finger: usize,
    p_tp: &Vector3<f64>,
    jac: &mut Matrix3xX<f64>,
) {
    debug_assert_eq!(jac.ncols(), model.nq());
    jac.fill(0.0);
    for_each_point_jacobian_column(model, data, finger, p_tp, |var, col| {
        let mut c = jac.column_mut(var);
        c += col;
    });
}

/// The nonzero columns of [`point_jacobian`], one call per joint of the finger's chain
/// with the joint variable's index and the joint's contribution (in W; a mimic joint's
/// already times its multiplier). A variable that appears twice in the chain (mimic)
/// is visited twice: callers add. For callers that only need the chain's columns.
///
/// Prerequisite: [`forward_kinematics`] at the current q.
pub fn for_each_point_jacobian_column(
    model: &HandModel,
    data: &HandData,
    finger: usize,
    p_tp: &Vector3<f64>,
    mut visit: impl FnMut(usize, Vector3<f64>),
) {
    let p_wp = data.x_wt[finger] * Point3::from(*p_tp);
    for (i, j) in model.fingers[finger].joints.iter().enumerate() {
        let a = data.axis_w[finger][i];
        let col = match j.kind {
            JointKind::Revolute => a.cross(&(p_wp - data.origin_w[finger][i])),
            JointKind::Prismatic => a,
        };
        visit(j.var, col * j.multiplier);
    }
}

/// The angular velocity columns, in W, of finger `finger`'s tip link, one per revolute
/// joint of its chain (`visit(var, column)`, a mimic's times its multiplier; prismatic
/// joints contribute none), without a buffer: [`angular_jacobian`] for the inner loop.
///
/// Prerequisite: [`forward_kinematics`] at the current q.
pub fn for_each_angular_jacobian_column(
    model: &HandModel,
    data: &HandData,
    finger: usize,
    mut visit: impl FnMut(usize, Vector3<f64>),
) {
    for (i, j) in model.fingers[finger].joints.iter().enumerate() {
        if j.kind == JointKind::Revolute {
            visit(j.var, data.axis_w[finger][i] * j.multiplier);
        }
    }
}

/// Rotational Jacobian, in W, of finger `finger`'s tip link: column j is the angular
/// velocity of T per unit rate of q_j (rad/s per rad/s; zero for prismatic joints).
///
/// Prerequisite: [`forward_kinematics`] at the current q.
pub fn angular_jacobian(
    model: &HandModel,
    data: &HandData,
    finger: usize,
    jac: &mut Matrix3xX<f64>,
) {
    jac.fill(0.0);
    for (i, j) in model.fingers[finger].joints.iter().enumerate() {
        if j.kind == JointKind::Revolute {
            let mut c = jac.column_mut(j.var);
            c += data.axis_w[finger][i] * j.multiplier;
        }
    }
}

/// Check a user-supplied configuration: its length, finite values within
/// [`MAX_JOINT_VALUE`] (rad or m; beyond it the forward kinematics of a prismatic joint
/// overflow), and (if `check_limits`) the joint limits. `field` names the input in
/// errors.
pub fn check_configuration(
    model: &HandModel,
    q: &[f64],
    check_limits: bool,
    source: crate::error::Source,
    field: &str,
) -> Result<()> {
    if q.len() != model.nq() {
        return Err(Error::input(
            source,
            field,
            format!(
                "expected {} joint values (one per joint, in the printed order), got {}",
                model.nq(),
                q.len()
            ),
        ));
    }
    for (i, (v, j)) in q.iter().zip(&model.joints).enumerate() {
        if !v.is_finite() {
            return Err(Error::input(
                source,
                format!("{field}[{i}]"),
                format!("joint '{}' value {v} is not finite", j.name),
            ));
        }
        if v.abs() > MAX_JOINT_VALUE {
            return Err(Error::input(
                source,
                format!("{field}[{i}]"),
                format!(
                    "joint '{}' value {v:e} is beyond {MAX_JOINT_VALUE:e} {} in magnitude",
                    j.name,
                    match j.kind {
                        JointKind::Revolute => "rad",
                        JointKind::Prismatic => "m",
                    }
                ),
            ));
        }
        if check_limits && !j.within_limits(*v, 1e-12) {
            return Err(Error::input(
                source,
                format!("{field}[{i}]"),
                format!(
                    "joint '{}' value {v} is outside its limits [{}, {}]",
                    j.name, j.lower, j.upper
                ),
            ));
        }
    }
    Ok(())
}

/// Settings of [`inverse_kinematics`].
#[derive(Debug, Clone, Copy)]
pub struct IkSettings {
    /// Converged when every pad centre is within this distance of its target (m).
    pub tolerance: f64,
    /// Iterations per start.
    pub max_iterations: usize,
    /// Extra starts tried (deterministically spread over the joint ranges) when the
    /// first start does not converge.
    pub restarts: usize,
}

impl Default for IkSettings {
    fn default() -> Self {
        IkSettings {
            tolerance: 1e-12,
            max_iterations: 200,
            restarts: 16,
        }
    }
}

/// One target of [`inverse_kinematics`]: put the pad centre of `finger` at `p_w` (m, W).
#[derive(Debug, Clone, Copy)]
pub struct IkTarget {
    /// Finger index in the hand.
    pub finger: usize,
    /// Target of the pad centre in W (m).
    pub p_w: Point3<f64>,
}

/// Inverse kinematics: joint values that put each target finger's pad centre on its
/// target point, within the joint limits.
///
/// Levenberg-Marquardt damped least squares on the stacked pad-centre residual, over
/// the variables the target fingers depend on; other entries of `q` are left as they
/// are. Joint limits are kept by projection, with a variable at a limit frozen while
/// the descent direction pushes it outward. When the start in `q` does not converge,
/// up to `settings.restarts` further starts are tried for the fingers not yet placed
/// (the others keep their best solution), spread over the joint ranges by a Halton
/// sequence (deterministic). On success `q` holds the solution and the
/// returned value is the largest pad-centre residual (m); on failure `q` holds the best
/// configuration found and the error names the worst finger and its residual.
///
/// Prerequisite: `q.len() == model.nq()`, q within the limits.
pub fn inverse_kinematics(
    model: &HandModel,
    data: &mut HandData,
    targets: &[IkTarget],
    q: &mut [f64],
    settings: &IkSettings,
) -> Result<f64> {
    let pads: Vec<Vector3<f64>> = targets
        .iter()
        .map(|t| Vector3::from(model.fingers[t.finger].pad.p_tpad))
        .collect();
    inverse_kinematics_points(model, data, targets, &pads, q, settings)
}

/// [`inverse_kinematics`] for arbitrary points fixed in the tip links: target `r` puts
/// the point `points_t[r]` (in finger `targets[r].finger`'s tip-link frame, m) at
/// `targets[r].p_w`. Used to keep a pad's material contact point on the object.
pub fn inverse_kinematics_points(
    model: &HandModel,
    data: &mut HandData,
    targets: &[IkTarget],
    points_t: &[Vector3<f64>],
    q: &mut [f64],
    settings: &IkSettings,
) -> Result<f64> {
    assert_eq!(points_t.len(), targets.len(), "one point per target");
    let nq = model.nq();
    debug_assert_eq!(q.len(), nq);
    let mut best_res = f64::INFINITY;
    let mut ws = std::mem::take(&mut data.ik);
    ws.q_best.copy_from_slice(q);
    for attempt in 0..=settings.restarts {
        ws.q_try.copy_from_slice(q);
        if attempt > 0 {
            // Keep the fingers that the best attempt so far placed, and restart only the
            // others, from a Halton start over their variables. (Fingers that share no
            // variable are independent problems; restarting all of them at once would
            // need one attempt in which every finger converges.)
            ws.q_try.copy_from_slice(&ws.q_best);
            forward_kinematics(model, data, &ws.q_best);
            for (r, (t, p)) in targets.iter().zip(points_t).enumerate() {
                if (data.x_wt[t.finger] * Point3::from(*p) - t.p_w).norm() <= settings.tolerance {
                    continue;
                }
                for (i, j) in model.fingers[t.finger].joints.iter().enumerate() {
                    let jv = &model.joints[j.var];
                    let (lo, hi) = finite_range(jv.lower, jv.upper);
                    // Bases by position in the chain (2, 3, 5, ...): by variable index the
                    // later fingers of a hand got bases like 41..53, whose first points
                    // i/p all lie near the diagonal of the joint box. Each finger's points
                    // are shifted by a different amount (mod 1), so that fingers of the
                    // same build do not all start alike.
                    let u = (halton(attempt as u64, PRIMES[i % PRIMES.len()])
                        + 0.618_033_988_749_895 * r as f64)
                        .fract();
                    ws.q_try[j.var] = lo + (0.05 + 0.9 * u) * (hi - lo);
                }
            }
        }
        let res = lm_solve(model, data, &mut ws, targets, points_t, settings);
        if res < best_res {
            best_res = res;
            ws.q_best.copy_from_slice(&ws.q_try);
        }
        if best_res <= settings.tolerance {
            break;
        }
    }
    q.copy_from_slice(&ws.q_best);
    data.ik = ws;
    forward_kinematics(model, data, q);
    if best_res <= settings.tolerance {
        return Ok(best_res);
    }
    // Name the finger that misses most.
    let (mut worst, mut worst_res) = (targets[0], 0.0);
    for (t, p) in targets.iter().zip(points_t) {
        let r = (data.x_wt[t.finger] * Point3::from(*p) - t.p_w).norm();
        if r >= worst_res {
            worst_res = r;
            worst = *t;
        }
    }
    Err(Error::Unreachable {
        finger: model.fingers[worst.finger].name.clone(),
        target: [worst.p_w.x, worst.p_w.y, worst.p_w.z],
        residual: worst_res,
    })
}

const PRIMES: [u64; 16] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53];

fn halton(mut i: u64, base: u64) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while i > 0 {
        f /= base as f64;
        r += f * (i % base) as f64;
        i /= base;
    }
    r
}

/// A finite range to sample starts from: the limits, or [-pi, pi] (rad) / [-0.1, 0.1]
/// where a side is unbounded.
fn finite_range(lo: f64, hi: f64) -> (f64, f64) {
    let lo2 = if lo.is_finite() {
        lo
    } else {
        hi.min(std::f64::consts::PI) - 2.0 * std::f64::consts::PI
    };
    let hi2 = if hi.is_finite() {
        hi
    } else {
        lo2 + 2.0 * std::f64::consts::PI
    };
    (lo2, hi2)
}

/// Fraction of the tolerance to which [`lm_solve`] iterates once it has met it.
const POLISH: f64 = 1e-3;

/// Forward kinematics at `ws.q_try` and the stacked pad-centre residuals in `ws.err`;
/// returns the largest of them (m).
fn residual(
    model: &HandModel,
    data: &mut HandData,
    ws: &mut IkWorkspace,
    targets: &[IkTarget],
    points_t: &[Vector3<f64>],
) -> f64 {
    forward_kinematics(model, data, &ws.q_try);
    let mut worst: f64 = 0.0;
    for (r, t) in targets.iter().enumerate() {
        let e = t.p_w - data.x_wt[t.finger] * Point3::from(points_t[r]);
        worst = worst.max(e.norm());
        ws.err.fixed_rows_mut::<3>(3 * r).copy_from(&e);
    }
    worst
}

/// The stacked transposed point Jacobians in `ws.jac_t`, at the configuration of
/// `data`'s last [`forward_kinematics`] (so a residual's kinematics are not recomputed
/// for its Jacobian).
fn stack_jacobian(
    model: &HandModel,
    data: &HandData,
    ws: &mut IkWorkspace,
    targets: &[IkTarget],
    points_t: &[Vector3<f64>],
) {
    for (r, t) in targets.iter().enumerate() {
        // The finger's chain columns straight into J^T (the others are zero): the
        // same sums as `point_jacobian` and a transposed copy, without either.
        ws.jac_t.columns_mut(3 * r, 3).fill(0.0);
        let jac_t = &mut ws.jac_t;
        for_each_point_jacobian_column(model, data, t.finger, &points_t[r], |v, col| {
            for c in 0..3 {
                jac_t[(v, 3 * r + c)] += col[c];
            }
        });
    }
}

/// Levenberg-Marquardt from `ws.q_try`; leaves the best point there and returns its
/// largest pad residual (m).
fn lm_solve(
    model: &HandModel,
    data: &mut HandData,
    ws: &mut IkWorkspace,
    targets: &[IkTarget],
    points_t: &[Vector3<f64>],
    s: &IkSettings,
) -> f64 {
    let m = 3 * targets.len();
    let nq = model.nq();
    let mut res = residual(model, data, ws, targets, points_t);
    let mut cost = ws.err.rows(0, m).norm_squared();
    let mut lambda = -1.0;
    for _ in 0..s.max_iterations {
        // Polish below the tolerance (quadratic convergence: an iteration or two), so
        // that a result does not depend on where within the tolerance the iteration
        // happened to stop (a physical tolerance of 1e-10 m would otherwise move
        // alpha_max by 1e-9 relative between two equivalent scenes). Where round-off
        // allows no further descent, the loop ends below.
        if res <= POLISH * s.tolerance {
            break;
        }
        // `data` holds the kinematics at q_try: the start's, or the accepted trial's.
        stack_jacobian(model, data, ws, targets, points_t);
        // Freeze variables at a limit that the descent direction J^T e pushes outward.
        for v in 0..nq {
            // Row v of J^T times e, without the owned transpose a view's dot with a
            // row would allocate (nine times per iteration).
            let mut g = 0.0;
            for i in 0..m {
                g += ws.jac_t[(v, i)] * ws.err[i];
            }
            let jv = &model.joints[v];
            if (ws.q_try[v] <= jv.lower && g < 0.0) || (ws.q_try[v] >= jv.upper && g > 0.0) {
                ws.jac_t.view_mut((v, 0), (1, m)).fill(0.0);
            }
        }
        if lambda < 0.0 {
            let tr = ws.jac_t.columns(0, m).norm_squared() / m as f64;
            lambda = 1e-3 * tr.max(1e-24);
        }
        ws.q_prev.copy_from_slice(&ws.q_try);
        ws.err_prev.copy_from(&ws.err);
        let mut accepted = false;
        for _ in 0..40 {
            let mut a = ws.jjt.view_mut((0, 0), (m, m));
            // J J^T is symmetric: each entry on and below the diagonal once, as the
            // same dot product of J^T's columns that gemm_tr takes (its operands
            // commute exactly, so the entry above is the same number).
            for c in 0..m {
                for r in c..m {
                    let d = ws.jac_t.column(r).dot(&ws.jac_t.column(c));
                    a[(r, c)] = d;
                    a[(c, r)] = d;
                }
            }
            for i in 0..m {
                a[(i, i)] += lambda;
            }
            let mut y = ws.y.rows_mut(0, m);
            y.copy_from(&ws.err_prev.rows(0, m));
            if !crate::linalg::spd_solve_view(&mut a, &mut y, 0.0) {
                lambda *= 10.0;
                continue;
            }
            ws.dq
                .gemv(1.0, &ws.jac_t.columns(0, m), &ws.y.rows(0, m), 0.0);
            for v in 0..nq {
                let jv = &model.joints[v];
                ws.q_try[v] = (ws.q_prev[v] + ws.dq[v]).clamp(jv.lower, jv.upper);
            }
            let r_new = residual(model, data, ws, targets, points_t);
            let c_new = ws.err.rows(0, m).norm_squared();
            if c_new < cost {
                cost = c_new;
                res = r_new;
                lambda = (lambda * 0.1).max(1e-30);
                accepted = true;
                break;
            }
            ws.q_try.copy_from_slice(&ws.q_prev);
            lambda *= 10.0;
        }
        if !accepted {
            // No descent left: a local minimum (or converged to round-off).
            ws.err.copy_from(&ws.err_prev);
            break;
        }
    }
    res
}
