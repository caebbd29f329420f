//! Placement and preload (docs/model.md section 4, the paper's Algorithm 1).

use nalgebra::{DMatrix, DVector, Isometry3, Point3, Vector3};

use super::evaluate::State;
use super::{Grasp, Settings};
use crate::error::{Error, Result};
use crate::grasp::{grasp_matrix, null_space, pad_contact_point, place_fingers};
use crate::hand::{
    HandData, IkTarget, forward_kinematics, inverse_kinematics_points, point_jacobian,
};

/// The squeeze: intensity and pattern.
#[derive(Debug, Clone, PartialEq)]
pub struct Squeeze {
    /// lambda (N): the normal push of the finger that pushes hardest.
    pub lambda: f64,
    /// An explicit pattern f_hat (3n, contact frames); `None` for the default (the
    /// inward normals projected onto null(G)).
    pub pattern: Option<Vec<f64>>,
}

/// A preloaded grasp: the starting state of every disturbance path.
#[derive(Debug, Clone)]
pub struct Preloaded {
    /// The state at alpha = 0 (object at X_WO, preloaded forces, joint values).
    pub state: State,
    /// The pad material point touching each contact, in its tip link (m).
    pub p_tc: Vec<Vector3<f64>>,
    /// Joint values at placement, before the squeeze (rad or m).
    pub q_placed: Vec<f64>,
    /// Servo set-point held during the disturbance ramp: q_ref = q + C_q J^T f.
    pub q_ref: Vec<f64>,
    /// The unit squeeze pattern f_hat at the undeformed geometry (3n, largest normal
    /// component 1).
    pub f_hat: Vec<f64>,
    /// Contact forces at the end of the preload, in contact frames (3n, N).
    pub f_c: Vec<f64>,
    /// Contact frames at the end of the preload, in O.
    pub frames: Vec<Isometry3<f64>>,
    /// Rank of G (6, or 5 for two point contacts).
    pub g_rank: usize,
    /// Largest |G f| of the preload forces (N; N m): internal forces carry no net wrench.
    pub net_wrench: f64,
}

/// Relative size below which a singular value counts as zero.
const RANK_TOL: f64 = 1e-9;

/// Place the fingers on the undeformed contacts (inverse kinematics from `q_start`),
/// then raise the squeeze from 0 to `squeeze.lambda` in `settings.preload_steps`
/// increments: at each, the contact frames follow the object's deformation, the pads
/// follow them (compressed by C_tip f), G is recomputed and the initial pattern is
/// re-projected onto the new null(G).
///
/// Errors: bad input (see [`super::validate`]), unreachable contacts, a singular
/// finger configuration, a pattern with no push or outside a friction cone, a squeeze
/// that deforms the object beyond finite numbers, an object that deforms so much that
/// its contact frames do not settle.
pub fn preload(
    grasp: &Grasp,
    squeeze: &Squeeze,
    q_start: &[f64],
    settings: &Settings,
) -> Result<Preloaded> {
    let hand = grasp.hand;
    let n = grasp.n_contacts();
    super::validate::check_grasp(grasp)?;
    super::validate::check_settings(settings)?;
    super::validate::check_squeeze(squeeze, n)?;
    crate::hand::check_configuration(hand, q_start, false, crate::error::Source::Api, "q_start")?;
    let mut data = HandData::new(hand);
    let mut q = q_start.to_vec();
    let x0 = &grasp.object.x0_oc;
    place_fingers(
        hand,
        &mut data,
        &grasp.x_wo,
        &grasp.fingers,
        x0,
        &mut q,
        &settings.ik,
    )?;
    forward_kinematics(hand, &mut data, &q);
    check_singular(grasp, &data)?;
    let p_tc: Vec<Vector3<f64>> = (0..n)
        .map(|i| {
            let z_wc = (grasp.x_wo * x0[i]).rotation * Vector3::z();
            pad_contact_point(hand, &data, grasp.fingers[i], &z_wc)
        })
        .collect();
    let q_placed = q.clone();

    // The pattern at the undeformed geometry.
    let mut g = DMatrix::zeros(6, 3 * n);
    grasp_matrix(x0, &mut g);
    let (null0, g_rank) = null_space(&g, RANK_TOL)?;
    let f_hat = match &squeeze.pattern {
        None => {
            let mut e = DVector::zeros(3 * n);
            for i in 0..n {
                e[3 * i + 2] = 1.0;
            }
            normalise(&(&null0 * (null0.transpose() * e)))?
        }
        Some(p) => {
            let v = DVector::from_column_slice(p);
            let proj = &null0 * (null0.transpose() * &v);
            let rel = (&proj - &v).norm() / v.norm().max(f64::MIN_POSITIVE);
            if rel > 1e-6 {
                return Err(Error::PatternNotInternal { outside: rel });
            }
            normalise(&proj)?
        }
    };
    for i in 0..n {
        let (fx, fy, fz) = (f_hat[3 * i], f_hat[3 * i + 1], f_hat[3 * i + 2]);
        if fz <= 1e-9 {
            return Err(Error::PatternPulls {
                contact: i,
                finger: hand.fingers[grasp.fingers[i]].name.clone(),
                normal: fz,
            });
        }
        if fx.hypot(fy) > grasp.mu[i] * fz {
            return Err(Error::PatternOutsideCone {
                contact: i,
                finger: hand.fingers[grasp.fingers[i]].name.clone(),
                tangential: fx.hypot(fy),
                normal: fz,
                mu: grasp.mu[i],
            });
        }
    }

    // Stepped preload.
    let steps = settings.preload_steps.max(1);
    let mut frames = x0.clone();
    let mut f_o = vec![Vector3::zeros(); n];
    let mut f_c = DVector::zeros(3 * n);
    let f_hat_v = DVector::from_column_slice(&f_hat);
    let zero = Vector3::zeros();
    let mut targets: Vec<IkTarget> = Vec::with_capacity(n);
    let mut frames_prev = x0.clone();
    // Size of the contact layout (m), for the frames' change in position.
    let length = x0
        .iter()
        .map(|x| x.translation.vector.norm())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    for k in 1..=steps {
        let lambda = squeeze.lambda * k as f64 / steps as f64;
        // Frames depend on the forces they carry: iterate the fixed point until the
        // frames no longer change, so that the pattern is internal (G f = 0) for the
        // frames that carry it. A fixed number of passes left a net wrench of order
        // (C_obj f / lever arm)^passes, which grows without bound as the object softens.
        let mut settled = grasp.object.is_rigid();
        for _ in 0..if settled { 1 } else { MAX_FRAME_PASSES } {
            grasp_matrix(&frames, &mut g);
            // The pattern was checked on the undeformed contacts above: if it fails
            // here, the squeeze has bent the object so far (or past the range of f64)
            // that its deformed contacts admit none.
            let pattern = normalise(&project_onto_null(&g, g_rank, &f_hat_v)).map_err(|_| {
                Error::SqueezeUnbounded {
                    lambda,
                    increment: k,
                    steps,
                    frames_finite: true,
                }
            })?;
            f_c = DVector::from_vec(pattern) * lambda;
            for i in 0..n {
                f_o[i] = frames[i].rotation * f_c.fixed_rows::<3>(3 * i);
            }
            frames_prev.copy_from_slice(&frames);
            grasp.object.contact_frames(&f_o, &zero, &mut frames);
            // A squeeze far beyond what the object bears bends it past the range of
            // f64 (the beam's deflection grows with lambda): say so, rather than fail
            // on the next pass's NaN frames with a message about the pattern.
            if frames.iter().any(|x| {
                x.translation.vector.iter().any(|v| !v.is_finite())
                    || x.rotation.coords.iter().any(|v| !v.is_finite())
            }) {
                return Err(Error::SqueezeUnbounded {
                    lambda,
                    increment: k,
                    steps,
                    frames_finite: false,
                });
            }
            if frames_change(&frames_prev, &frames, length) <= FRAME_SETTLED {
                settled = true;
                break;
            }
        }
        if !settled {
            return Err(Error::FramesUnsettled { lambda });
        }
        // The pads follow: material point P_i = C_i + R_WC C_tip f_i (pad compressed).
        targets.clear();
        for i in 0..n {
            let pad = &hand.fingers[grasp.fingers[i]].pad;
            let x_wc = grasp.x_wo * frames[i];
            let fi = f_c.fixed_rows::<3>(3 * i);
            let comp = Vector3::new(
                pad.c_tangential * fi[0],
                pad.c_tangential * fi[1],
                pad.c_normal * fi[2],
            );
            targets.push(IkTarget {
                finger: grasp.fingers[i],
                p_w: Point3::from(x_wc.translation.vector + x_wc.rotation * comp),
            });
        }
        inverse_kinematics_points(hand, &mut data, &targets, &p_tc, &mut q, &settings.ik).map_err(
            |e| match e {
                Error::Unreachable { .. } => Error::CannotFollow {
                    lambda,
                    misses: crate::grasp::misses(
                        hand,
                        &data,
                        &targets,
                        &p_tc,
                        settings.ik.tolerance,
                    ),
                },
                other => other,
            },
        )?;
    }
    grasp_matrix(&frames, &mut g);
    let net = &g * &f_c;
    // Servo set-point q_ref = q + C_q J^T f, J of the material points in contact frames.
    forward_kinematics(hand, &mut data, &q);
    let mut q_ref = q.clone();
    let mut jac = nalgebra::Matrix3xX::zeros(hand.nq());
    for i in 0..n {
        point_jacobian(hand, &data, grasp.fingers[i], &p_tc[i], &mut jac);
        let f_w = (grasp.x_wo.rotation * frames[i].rotation) * f_c.fixed_rows::<3>(3 * i);
        for j in 0..hand.nq() {
            q_ref[j] += jac.column(j).dot(&f_w) / grasp.kp[j];
        }
    }
    Ok(Preloaded {
        state: State {
            alpha: 0.0,
            x_wo: grasp.x_wo,
            q,
            f_o,
        },
        p_tc,
        q_placed,
        q_ref,
        f_hat,
        f_c: f_c.iter().copied().collect(),
        frames,
        g_rank,
        net_wrench: net.norm(),
    })
}

/// Fixed-point passes allowed for the preload's deformed frames; the iteration contracts
/// by about the object's deformation over the lever arms per pass, so a grasp that needs
/// more is one whose deformation is of the order of its own geometry.
const MAX_FRAME_PASSES: usize = 100;

/// Change between two sets of frames below which the fixed point has settled: round-off
/// of positions and rotation entries (relative).
const FRAME_SETTLED: f64 = 1e-14;

/// Largest change between frames `a` and `b`: position over `length` (m), or any
/// rotation-matrix entry (matrix entries, not an angle, which acos would give only to
/// 1e-8 near zero). NaN if either is not finite, so that it never counts as settled.
fn frames_change(a: &[Isometry3<f64>], b: &[Isometry3<f64>], length: f64) -> f64 {
    let mut m: f64 = 0.0;
    for (x, y) in a.iter().zip(b) {
        let dp = (x.translation.vector - y.translation.vector).norm() / length;
        let dr = (x.rotation.to_rotation_matrix().into_inner()
            - y.rotation.to_rotation_matrix().into_inner())
        .abs()
        .max();
        if !(dp.is_finite() && dr.is_finite()) {
            return f64::NAN;
        }
        m = m.max(dp).max(dr);
    }
    m
}

/// Orthogonal projection of `v` onto null(G): v - G^T (G G^T)^+ G v, the pseudo-inverse
/// taken on the `rank` largest eigenvalues of G G^T (6 x 6, so no SVD of G is needed).
fn project_onto_null(g: &DMatrix<f64>, rank: usize, v: &DVector<f64>) -> DVector<f64> {
    let gv = g * v;
    let ggt = g * g.transpose();
    let ggt6 = nalgebra::Matrix6::from_fn(|r, c| ggt[(r, c)]);
    let eig = nalgebra::SymmetricEigen::new(ggt6);
    let mut idx = [0usize, 1, 2, 3, 4, 5];
    idx.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let mut y = DVector::zeros(6);
    for &k in &idx[..rank] {
        let u = eig.eigenvectors.column(k);
        let c = (0..6).map(|r| u[r] * gv[r]).sum::<f64>() / eig.eigenvalues[k];
        for r in 0..6 {
            y[r] += c * u[r];
        }
    }
    v - g.transpose() * y
}

/// Scale a pattern so that its largest normal component is 1.
fn normalise(v: &DVector<f64>) -> Result<Vec<f64>> {
    let n = v.len() / 3;
    let max_z = (0..n)
        .map(|i| v[3 * i + 2])
        .fold(f64::NEG_INFINITY, f64::max);
    // NaN-safe: a NaN pattern has no push either.
    if max_z.is_nan() || max_z <= 1e-12 * v.norm().max(f64::MIN_POSITIVE) {
        return Err(Error::NoPush);
    }
    Ok(v.iter().map(|x| x / max_z).collect())
}

/// A finger whose pad Jacobian has lost rank (relative to what its joints can give)
/// cannot hold a contact stiffly in every direction its joints should cover.
fn check_singular(grasp: &Grasp, data: &HandData) -> Result<()> {
    let hand = grasp.hand;
    let mut jac = nalgebra::Matrix3xX::zeros(hand.nq());
    for (i, &k) in grasp.fingers.iter().enumerate() {
        let f = &hand.fingers[k];
        let p = Vector3::from(f.pad.p_tpad);
        point_jacobian(hand, data, k, &p, &mut jac);
        let mut cols: Vec<usize> = f.joints.iter().map(|j| j.var).collect();
        cols.sort_unstable();
        cols.dedup();
        let expected = cols.len().min(3);
        if expected == 0 {
            continue;
        }
        let sub = DMatrix::from_fn(3, cols.len(), |r, c| jac[(r, cols[c])]);
        let sv = sub.singular_values();
        let smax = sv.max();
        let mut sorted: Vec<f64> = sv.iter().copied().collect();
        sorted.sort_by(|a, b| b.total_cmp(a));
        if smax <= 0.0 || sorted[expected - 1] < 1e-6 * smax {
            return Err(Error::SingularFinger {
                contact: i,
                finger: f.name.clone(),
                expected_rank: expected,
                sigma_min: sorted[expected - 1],
            });
        }
    }
    Ok(())
}
