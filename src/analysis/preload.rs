//! Placement and preload (docs/model.md section 4, the paper's Algorithm 1).

use nalgebra::{DMatrix, DVector, Isometry3, Matrix6, Point3, Vector3, Vector6};

use super::evaluate::State;
use super::{Grasp, Settings};
use crate::contact::ContactLayout;
use crate::error::{Error, Result};
use crate::grasp::{null_space, pad_contact_point, place_fingers};
use crate::hand::{
    HandData, IkTarget, forward_kinematics, inverse_kinematics_points, point_jacobian,
};

/// The squeeze: intensity and pattern.
#[derive(Debug, Clone, PartialEq)]
pub struct Squeeze {
    /// lambda (N): the normal push of the finger that pushes hardest.
    pub lambda: f64,
    /// An explicit pattern f_hat (contact frames, the grasp's layout: 3 values per
    /// point contact, 4 per soft one with m_n last); `None` for the default (the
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
    /// Where each contact's components sit in `f_hat` and `f_c` (3 per point contact,
    /// 4 per soft-finger contact: f_x, f_y, f_z, m_n; docs/model.md section 11.3).
    pub layout: ContactLayout,
    /// The unit squeeze pattern f_hat at the undeformed geometry (the layout's
    /// components, largest normal component 1).
    pub f_hat: Vec<f64>,
    /// Contact wrenches at the end of the preload, in contact frames (the layout's
    /// components: N, and N m for m_n).
    pub f_c: Vec<f64>,
    /// Contact frames at the end of the preload, in O.
    pub frames: Vec<Isometry3<f64>>,
    /// Rank of G (6, or 5 for two point contacts).
    pub g_rank: usize,
    /// Largest |G f| of the preload forces (N; N m): internal forces carry no net wrench.
    pub net_wrench: f64,
    /// Per contact, the largest distance (m) over the preload increments between the
    /// pad's material point and its target (the deformed contact moved by the pad's
    /// compression C_tip f): the part of the compression that the finger's joints
    /// could not follow. A finger with fewer than three degrees of freedom follows in
    /// the least-squares sense, and this part is taken up by the pad (its deformation
    /// differs from C_tip f by at most this much). Round-off for other fingers.
    pub untracked: Vec<f64>,
    /// The placement tolerance used (m, [`Settings::ik_tolerance`]).
    pub ik_tolerance: f64,
    /// The tracking tolerance used (m, [`Settings::track_tolerance`]).
    pub track_tolerance: f64,
}

/// Relative size below which a singular value counts as zero.
const RANK_TOL: f64 = 1e-9;

/// Place the fingers on the undeformed contacts (inverse kinematics from `q_start`),
/// then raise the squeeze from 0 to `squeeze.lambda` in `settings.preload_steps`
/// increments: at each, the contact frames follow the object's deformation, the pads
/// follow them (compressed by C_tip f), G is recomputed and the initial pattern is
/// re-projected onto the new null(G).
///
/// Errors: bad input (see [`super::validate`]), unreachable contacts, a finger that can
/// neither move nor comply along some direction at its contact ([`Error::RigidFinger`]), a pattern with no push or outside a friction cone, a squeeze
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
    let layout = ContactLayout::of_fingers(hand, &grasp.fingers);
    super::validate::check_squeeze(squeeze, &layout)?;
    crate::hand::check_configuration(hand, q_start, false, crate::error::Source::Api, "q_start")?;
    let mut data = HandData::new(hand);
    let mut q = q_start.to_vec();
    let x0 = &grasp.object.x0_oc;
    let scale = super::grasp_scale(&grasp.x_wo, x0);
    let place_ik = settings.placement_ik(scale)?;
    // Tracking: the pad deformation at the squeeze sets the scale of what matters.
    let deformation = squeeze.lambda
        * grasp
            .fingers
            .iter()
            .map(|&k| hand.fingers[k].pad.c_normal + hand.fingers[k].structural_compliance)
            .fold(0.0, f64::max);
    let track_tol = match settings.track_tolerance {
        Some(t) => {
            if let Some(m) = super::tolerance_problem(t, scale) {
                return Err(super::validate::api_error("settings.track_tolerance", m));
            }
            t
        }
        None => super::TRACK_TOLERANCE_REL * deformation,
    }
    .max(place_ik.tolerance);
    // Following is continuous: no restarts elsewhere in the joint ranges, which could
    // jump to another branch of the inverse kinematics.
    let follow_ik = crate::hand::IkSettings {
        restarts: 0,
        ..place_ik
    };
    place_fingers(
        hand,
        &mut data,
        &grasp.x_wo,
        &grasp.fingers,
        x0,
        &mut q,
        &place_ik,
    )?;
    forward_kinematics(hand, &mut data, &q);
    let p_tc: Vec<Vector3<f64>> = (0..n)
        .map(|i| {
            let z_wc = (grasp.x_wo * x0[i]).rotation * Vector3::z();
            pad_contact_point(hand, &data, grasp.fingers[i], &z_wc)
        })
        .collect();
    check_compliance(grasp, &data, &p_tc)?;
    let q_placed = q.clone();

    // The pattern at the undeformed geometry.
    let m = layout.dim();
    let mut g = DMatrix::zeros(6, m);
    layout.grasp_matrix(x0, &mut g);
    let (null0, g_rank) = null_space(&g, RANK_TOL)?;
    let f_hat = match &squeeze.pattern {
        None => {
            let e = DVector::from_vec(layout.normal_pushes());
            normalise(&layout, &(&null0 * (null0.transpose() * e)))?
        }
        Some(p) => {
            let v = DVector::from_column_slice(p);
            let proj = &null0 * (null0.transpose() * &v);
            let rel = (&proj - &v).norm() / v.norm().max(f64::MIN_POSITIVE);
            if rel > 1e-6 {
                return Err(Error::PatternNotInternal { outside: rel });
            }
            normalise(&layout, &proj)?
        }
    };
    for i in 0..n {
        let fi = &f_hat[layout.range(i)];
        let fz = fi[2];
        // The cone vector's length: |(f_x, f_y)|, or |(f_x, f_y, m_n / e)| at a soft
        // contact (its elliptic cone, docs/model.md section 11.3).
        let t_len = super::constraints::friction::tangent_norm(layout.model(i), fi);
        if fz <= 1e-9 {
            return Err(Error::PatternPulls {
                contact: i,
                finger: hand.fingers[grasp.fingers[i]].name.clone(),
                normal: fz,
            });
        }
        if t_len > grasp.mu[i] * fz {
            return Err(Error::PatternOutsideCone {
                contact: i,
                finger: hand.fingers[grasp.fingers[i]].name.clone(),
                tangential: t_len,
                normal: fz,
                mu: grasp.mu[i],
            });
        }
    }

    // Stepped preload.
    let steps = settings.preload_steps.max(1);
    let mut frames = x0.clone();
    let mut f_o = vec![Vector3::zeros(); n];
    let mut m_n = vec![0.0; n];
    let mut f_c = DVector::zeros(m);
    let f_hat_v = DVector::from_column_slice(&f_hat);
    let mut projected = DVector::zeros(m);
    let zero = Vector3::zeros();
    let mut targets: Vec<IkTarget> = Vec::with_capacity(n);
    let mut frames_prev = x0.clone();
    let mut untracked = vec![0.0_f64; n];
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
            layout.grasp_matrix(&frames, &mut g);
            // The pattern was checked on the undeformed contacts above: if it fails
            // here, the squeeze has bent the object so far (or past the range of f64)
            // that its deformed contacts admit none.
            project_onto_null(&g, g_rank, &f_hat_v, &mut projected);
            let pattern = normalise(&layout, &projected).map_err(|_| Error::SqueezeUnbounded {
                lambda,
                increment: k,
                steps,
                frames_finite: true,
            })?;
            for (f, p) in f_c.iter_mut().zip(&pattern) {
                *f = p * lambda;
            }
            for i in 0..n {
                f_o[i] = frames[i].rotation * f_c.fixed_rows::<3>(layout.offset(i));
                m_n[i] = layout.torsion(f_c.as_slice(), i);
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
            let finger = &hand.fingers[grasp.fingers[i]];
            let (pad, c_s) = (&finger.pad, finger.structural_compliance);
            let x_wc = grasp.x_wo * frames[i];
            let fi = f_c.fixed_rows::<3>(layout.offset(i));
            let comp = Vector3::new(
                (pad.c_tangential + c_s) * fi[0],
                (pad.c_tangential + c_s) * fi[1],
                (pad.c_normal + c_s) * fi[2],
            );
            targets.push(IkTarget {
                finger: grasp.fingers[i],
                p_w: Point3::from(x_wc.translation.vector + x_wc.rotation * comp),
            });
        }
        match inverse_kinematics_points(hand, &mut data, &targets, &p_tc, &mut q, &follow_ik) {
            Ok(_) | Err(Error::Unreachable { .. }) => {}
            Err(other) => return Err(other),
        }
        // Least squares: the best configuration found is kept (inverse kinematics
        // leaves it in `q` and `data`); what remains must be within the tracking
        // tolerance, and is reported.
        let mut worst: f64 = 0.0;
        for (i, (t, p)) in targets.iter().zip(&p_tc).enumerate() {
            let r = (data.x_wt[t.finger] * Point3::from(*p) - t.p_w).norm();
            // NaN-safe: a residual that is not a number fails.
            worst = if r.is_nan() || worst.is_nan() {
                f64::NAN
            } else {
                worst.max(r)
            };
            untracked[i] = untracked[i].max(r);
        }
        if worst.is_nan() || worst > track_tol {
            return Err(Error::CannotFollow {
                lambda,
                misses: crate::grasp::misses(hand, &data, &targets, &p_tc, track_tol),
            });
        }
    }
    layout.grasp_matrix(&frames, &mut g);
    let net = &g * &f_c;
    // Servo set-point q_ref = q + C_q J^T f, J of the material points in contact frames.
    forward_kinematics(hand, &mut data, &q);
    let mut q_ref = q.clone();
    let mut jac = nalgebra::Matrix3xX::zeros(hand.nq());
    for i in 0..n {
        point_jacobian(hand, &data, grasp.fingers[i], &p_tc[i], &mut jac);
        let r_wc = grasp.x_wo.rotation * frames[i].rotation;
        let f_w = r_wc * f_c.fixed_rows::<3>(layout.offset(i));
        for j in 0..hand.nq() {
            q_ref[j] += jac.column(j).dot(&f_w) / grasp.kp[j];
        }
        // A soft contact's moment about the normal loads the revolute joints too.
        let m_w = r_wc * Vector3::z() * layout.torsion(f_c.as_slice(), i);
        crate::hand::for_each_angular_jacobian_column(hand, &data, grasp.fingers[i], |v, w| {
            q_ref[v] += w.dot(&m_w) / grasp.kp[v];
        });
    }
    Ok(Preloaded {
        state: State {
            alpha: 0.0,
            x_wo: grasp.x_wo,
            q,
            f_o,
            m_n,
        },
        p_tc,
        q_placed,
        q_ref,
        layout,
        f_hat,
        f_c: f_c.iter().copied().collect(),
        frames,
        g_rank,
        net_wrench: net.norm(),
        untracked,
        ik_tolerance: place_ik.tolerance,
        track_tolerance: track_tol,
    })
}

impl Preloaded {
    /// The preload's contact forces alone, (f_x, f_y, f_z) per contact stacked (3n,
    /// N, contact frames): `f_c` without the soft contacts' moments, for what takes
    /// forces only (the object's energy, reports of forces).
    pub fn forces(&self) -> Vec<f64> {
        (0..self.layout.n())
            .flat_map(|i| {
                let f = self.layout.force(&self.f_c, i);
                [f.x, f.y, f.z]
            })
            .collect()
    }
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

/// Orthogonal projection of `v` onto null(G), into `out` (the length of `v`):
/// v - G^T (G G^T)^+ G v, the pseudo-inverse taken on the `rank` largest eigenvalues of
/// G G^T (6 x 6, so no SVD of G is needed), or at full rank the inverse, by Cholesky.
/// On fixed-size products without allocation: this runs at every frame pass of every
/// preload increment of every planner candidate.
fn project_onto_null(g: &DMatrix<f64>, rank: usize, v: &DVector<f64>, out: &mut DVector<f64>) {
    let col = |k: usize| -> Vector6<f64> { g.fixed_view::<6, 1>(0, k).into() };
    let mut gv = Vector6::zeros();
    let mut ggt = Matrix6::zeros();
    for k in 0..g.ncols() {
        let gk = col(k);
        gv += gk * v[k];
        ggt += gk * gk.transpose();
    }
    // Full rank (every grasp that immobilises its object): the pseudo-inverse is the
    // inverse, and a Cholesky solve costs a fraction of the eigendecomposition.
    let full = (rank == 6)
        .then(|| nalgebra::Cholesky::new(ggt))
        .flatten()
        .map(|ch| ch.solve(&gv));
    let y = full.unwrap_or_else(|| {
        let eig = nalgebra::SymmetricEigen::new(ggt);
        let mut idx = [0usize, 1, 2, 3, 4, 5];
        idx.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
        let mut y = Vector6::zeros();
        for &k in &idx[..rank] {
            let u = eig.eigenvectors.column(k);
            y += u * (u.dot(&gv) / eig.eigenvalues[k]);
        }
        y
    });
    for (k, o) in out.iter_mut().enumerate() {
        *o = v[k] - col(k).dot(&y);
    }
}

/// Scale a pattern (components of `layout`) so that its largest normal component is 1.
fn normalise(layout: &ContactLayout, v: &DVector<f64>) -> Result<Vec<f64>> {
    let max_z = (0..layout.n())
        .map(|i| v[layout.offset(i) + 2])
        .fold(f64::NEG_INFINITY, f64::max);
    // NaN-safe: a NaN pattern has no push either.
    if max_z.is_nan() || max_z <= 1e-12 * v.norm().max(f64::MIN_POSITIVE) {
        return Err(Error::NoPush);
    }
    Ok(v.iter().map(|x| x / max_z).collect())
}

/// Relative size of a contact's smallest compliance, against its largest, below which
/// the contact counts as rigid along that direction: round-off of J C_q J^T (1e-16
/// relative) is far below it, and a real pad or structure (1e-7 m/N and up, against
/// servo compliances of at most 1 m/N) far above.
const RIGID_REL: f64 = 1e-12;

/// Every contact's 3 x 3 block of the series compliance C (docs/model.md section 1),
/// C_ii = C_tip,i + J_i C_q J_i^T (the object's compliance only adds to it), must be
/// positive definite: a finger with a pad Jacobian of rank 1 or 2 (a planar or
/// two-joint finger, or a singular posture) is fine as long as its pad or structure
/// complies along what its joints cannot move. Refuses, naming the finger and the
/// direction, where it does not. `data` holds the placement configuration.
fn check_compliance(grasp: &Grasp, data: &HandData, p_tc: &[Vector3<f64>]) -> Result<()> {
    let hand = grasp.hand;
    let mut jac = nalgebra::Matrix3xX::zeros(hand.nq());
    for (i, &k) in grasp.fingers.iter().enumerate() {
        let f = &hand.fingers[k];
        point_jacobian(hand, data, k, &p_tc[i], &mut jac);
        let r_wc = (grasp.x_wo * grasp.object.x0_oc[i])
            .rotation
            .to_rotation_matrix()
            .into_inner();
        // Servo part in W, then into C_i.
        let mut c_w = nalgebra::Matrix3::zeros();
        for v in 0..hand.nq() {
            let col = jac.column(v);
            if col.iter().all(|x| *x == 0.0) {
                continue;
            }
            c_w += col * col.transpose() / grasp.kp[v];
        }
        let c_s = f.structural_compliance;
        let mut c = r_wc.transpose() * c_w * r_wc;
        c[(0, 0)] += f.pad.c_tangential + c_s;
        c[(1, 1)] += f.pad.c_tangential + c_s;
        c[(2, 2)] += f.pad.c_normal + c_s;
        let eig = nalgebra::SymmetricEigen::new(c);
        let (mut lo, mut hi) = (0, 0);
        for a in 1..3 {
            if eig.eigenvalues[a] < eig.eigenvalues[lo] {
                lo = a;
            }
            if eig.eigenvalues[a] > eig.eigenvalues[hi] {
                hi = a;
            }
        }
        let (l_min, l_max) = (eig.eigenvalues[lo], eig.eigenvalues[hi]);
        // NaN-safe: a block that is not a number is refused too.
        if !(l_max > 0.0 && l_min > RIGID_REL * l_max) {
            // All rigid (no compliance at all): the normal is the direction to name.
            let mut d_c: Vector3<f64> = if l_max > 0.0 {
                eig.eigenvectors.column(lo).into_owned()
            } else {
                Vector3::z()
            };
            // A sign convention, so that the message does not depend on the solver's.
            let big = (0..3)
                .max_by(|&a, &b| d_c[a].abs().total_cmp(&d_c[b].abs()))
                .unwrap_or(2);
            if d_c[big] < 0.0 {
                d_c = -d_c;
            }
            let d_w = r_wc * d_c;
            return Err(Error::RigidFinger {
                contact: i,
                finger: f.name.clone(),
                direction_w: [d_w.x, d_w.y, d_w.z],
                direction_c: [d_c.x, d_c.y, d_c.z],
                compliance: l_min.max(0.0),
                largest: l_max.max(0.0),
            });
        }
    }
    Ok(())
}
