//! Grasp quantities of docs/model.md section 1: contact frames, the grasp matrix G and its
//! null space, the hand Jacobian J in contact frames, the contact compliance
//! C = C_obj + C_tip + J C_q J^T, K = C^-1 and the object stiffness K_O = G K G^T.
//!
//! Contact i is touched by finger `fingers[i]`; its frame C_i has its origin on the
//! object's surface and z along the inward normal (the direction the finger pushes).
//! Contact wrenches f (m = sum of the contacts' dimensions, [`ContactLayout`]) are those
//! of the fingers on the object, contact i expressed in C_i: (f_x, f_y, f_z) for a
//! point contact, (f_x, f_y, f_z, m_n) for a soft-finger one (docs/model.md section
//! 11.3). Wrenches are (force; moment) about O's origin, in O.

use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Matrix6, Point3, Rotation3, Unit, Vector3};

use crate::contact::ContactLayout;
use crate::error::{Error, Result};
use crate::hand::{
    HandData, HandModel, IkSettings, IkTarget, for_each_point_jacobian_column, inverse_kinematics,
};

/// Contact frame from a point and an inward normal: z = `z_oc`, x = `x_hint` made
/// orthogonal to z (if `x_hint` is nearly parallel to z, another axis is used), y = z x x.
/// Frames in O (any frame works the same way).
pub fn contact_frame(
    p_oc: Point3<f64>,
    z_oc: &Vector3<f64>,
    x_hint: &Vector3<f64>,
) -> Isometry3<f64> {
    let z = z_oc.normalize();
    let mut x = x_hint - z * z.dot(x_hint);
    if x.norm() < 1e-9 * x_hint.norm().max(1e-300) {
        let alt = if z.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        x = alt - z * z.dot(&alt);
    }
    let x = x.normalize();
    let y = z.cross(&x);
    let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
    Isometry3::from_parts(p_oc.coords.into(), r.into())
}

/// Skew-symmetric matrix `[p]x` with `[p]x v = p x v`.
#[inline]
pub fn skew(p: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -p.z, p.y, p.z, 0.0, -p.x, -p.y, p.x, 0.0)
}

/// Grasp matrix G (6 x 3n) of point contacts with frames `x_oc` in O: block i is
/// `G_i = [R_OCi ; [p_OCi]x R_OCi]` (docs/model.md section 1), so that G f is the wrench of the
/// contact forces on the object about O's origin, in O. Contacts of other models:
/// [`ContactLayout::grasp_matrix`].
pub fn grasp_matrix(x_oc: &[Isometry3<f64>], g: &mut DMatrix<f64>) {
    debug_assert_eq!(g.shape(), (6, 3 * x_oc.len()));
    for (i, x) in x_oc.iter().enumerate() {
        crate::contact::ContactModel::Point.grasp_block(x, g, 3 * i);
    }
}

/// Orthonormal basis of null(G) (3n x (3n - rank G)) and rank of G, by a full SVD
/// (faer). Singular values below `rel_tol` times the largest count as zero. Allocates:
/// call it when the contact layout changes, not per step.
pub fn null_space(g: &DMatrix<f64>, rel_tol: f64) -> Result<(DMatrix<f64>, usize)> {
    let (m, n) = g.shape();
    let gf = faer::Mat::<f64>::from_fn(m, n, |i, j| g[(i, j)]);
    let svd = gf
        .svd()
        .map_err(|e| Error::Internal(format!("SVD of the grasp matrix failed: {e:?}")))?;
    let s = svd.S().column_vector();
    let smax = (0..s.nrows()).map(|i| s[i]).fold(0.0, f64::max);
    let rank = (0..s.nrows()).filter(|&i| s[i] > rel_tol * smax).count();
    let v = svd.V();
    let basis = DMatrix::from_fn(n, n - rank, |i, j| v[(i, rank + j)]);
    Ok((basis, rank))
}

/// The material point of the pad that touches the contact (docs/model.md section 1), in the
/// tip link T: p_TC = tip_offset + rho R_TW z_WC, with z_WC the contact's inward normal
/// in W and the tip pose of the current `data` (the placement configuration).
pub fn pad_contact_point(
    model: &HandModel,
    data: &HandData,
    finger: usize,
    z_wc: &Vector3<f64>,
) -> Vector3<f64> {
    let pad = &model.fingers[finger].pad;
    let r_tw = data.x_wt[finger].rotation.inverse();
    Vector3::from(pad.p_tpad) + (r_tw * z_wc.normalize()) * pad.radius
}

/// Place each finger on its contact: inverse kinematics puts finger `fingers[i]`'s pad
/// centre at p_WCi - rho z_WCi (W), starting from `q`, which receives the solution.
/// Errors: [`Error::ContactsUnreachable`], naming every contact left unreached and
/// its residual.
pub fn place_fingers(
    model: &HandModel,
    data: &mut HandData,
    x_wo: &Isometry3<f64>,
    fingers: &[usize],
    x_oc: &[Isometry3<f64>],
    q: &mut [f64],
    settings: &IkSettings,
) -> Result<f64> {
    let targets: Vec<IkTarget> = fingers
        .iter()
        .zip(x_oc)
        .map(|(&k, x)| {
            let x_wc = x_wo * x;
            let z_wc = x_wc.rotation * Vector3::z();
            IkTarget {
                finger: k,
                p_w: Point3::from(x_wc.translation.vector - z_wc * model.fingers[k].pad.radius),
            }
        })
        .collect();
    inverse_kinematics(model, data, &targets, q, settings).map_err(|e| match e {
        Error::Unreachable { .. } => {
            let points: Vec<Vector3<f64>> = fingers
                .iter()
                .map(|&k| Vector3::from(model.fingers[k].pad.p_tpad))
                .collect();
            Error::ContactsUnreachable {
                misses: misses(model, data, &targets, &points, settings.tolerance),
            }
        }
        other => other,
    })
}

/// Every target that inverse kinematics left unmet (residual above `tolerance`, m) at
/// the configuration of `data` (the best found, as inverse kinematics leaves it),
/// contact by contact: the IK error names only the worst finger, and a user moving
/// contacts needs all of them. Target `i` is contact `i`; `points_t[i]` is the point of
/// its tip link that had to reach it.
pub fn misses(
    model: &HandModel,
    data: &HandData,
    targets: &[IkTarget],
    points_t: &[Vector3<f64>],
    tolerance: f64,
) -> Vec<crate::error::Miss> {
    let mut out: Vec<crate::error::Miss> = targets
        .iter()
        .zip(points_t)
        .enumerate()
        .filter_map(|(i, (t, p))| {
            let residual = (data.x_wt[t.finger] * Point3::from(*p) - t.p_w).norm();
            // NaN-safe: a residual that is not a number is a miss too.
            (residual.is_nan() || residual > tolerance).then(|| crate::error::Miss {
                contact: i,
                finger: model.fingers[t.finger].name.clone(),
                target: [t.p_w.x, t.p_w.y, t.p_w.z],
                residual,
            })
        })
        .collect();
    // Inverse kinematics said it failed: never return an empty list (its tolerance
    // test and this one could differ by round-off), name the worst then.
    if out.is_empty()
        && let Some((i, (t, p))) = targets.iter().zip(points_t).enumerate().max_by(|a, b| {
            let r = |(t, p): (&IkTarget, &Vector3<f64>)| {
                (data.x_wt[t.finger] * Point3::from(*p) - t.p_w).norm()
            };
            r(a.1).total_cmp(&r(b.1))
        })
    {
        out.push(crate::error::Miss {
            contact: i,
            finger: model.fingers[t.finger].name.clone(),
            target: [t.p_w.x, t.p_w.y, t.p_w.z],
            residual: (data.x_wt[t.finger] * Point3::from(*p) - t.p_w).norm(),
        });
    }
    out
}

/// Workspace of the grasp quantities for one hand and a fixed contact layout (m
/// components in all, 3n for n point contacts).
#[derive(Debug, Clone)]
pub struct GraspData {
    /// Where each contact's components sit in f, the rows of J and C, the columns of G.
    pub layout: ContactLayout,
    /// G, 6 x m.
    pub g: DMatrix<f64>,
    /// J, m x n_q: contact i's rows give the velocity of its pad material point in C_i,
    /// and for a soft contact the pad's angular velocity about the normal.
    pub j: DMatrix<f64>,
    /// C = C_obj + C_tip + J C_q J^T, m x m (m/N; rad/(N m) on a torsional diagonal).
    pub c: DMatrix<f64>,
    /// K = C^-1, m x m (N/m).
    pub k: DMatrix<f64>,
    /// K_O = G K G^T, 6 x 6.
    pub k_o: Matrix6<f64>,
    /// Whether [`stiffness`] forms K explicitly. The analysis only needs K_O and solves
    /// with C's factor ([`solve_compliance`]), so it switches this off.
    pub want_k: bool,
    /// K G^T = C^-1 G^T (m x 6): the contact force change per unit object twist is
    /// df = -K G^T dX.
    pub kgt: DMatrix<f64>,
    /// Y^T = (L^-1 G^T)^T (6 x m), with C = L L^T: row-wise, so that the triangular
    /// solves update all six columns of G^T at once, on contiguous memory.
    y_t: DMatrix<f64>,
    /// (K G^T)^T (6 x m), the back substitution's output before it is transposed into
    /// `kgt`.
    kgt_t: DMatrix<f64>,
    chol: DMatrix<f64>,
    /// The diagonal blocks of C found by the last [`stiffness`] (start, length):
    /// contiguous runs of components that no entry of C couples to another run. A rigid
    /// object's C is block-diagonal by finger (J is, and C_tip is per contact), and its
    /// Cholesky factor is then the blocks' factors: the factorisation and the
    /// triangular solves skip the zero blocks (capacity m, never reallocated).
    blocks: Vec<(usize, usize)>,
    /// The pairs of contacts (i <= j) and joint variables through which J C_q J^T
    /// couples them, in the order [`contact_compliance`] visits them, for the fingers
    /// and hand of `couplings_of` (rebuilt only when those change).
    couplings: Vec<Coupling>,
    couplings_of: (usize, Vec<usize>),
}

/// One term of J C_q J^T: contacts `i <= j` share the joint variable `v`.
#[derive(Debug, Clone, Copy)]
struct Coupling {
    i: usize,
    j: usize,
    v: usize,
}

impl GraspData {
    /// Buffers for `n_contacts` point contacts on `model`.
    pub fn new(model: &HandModel, n_contacts: usize) -> Self {
        Self::with_layout(model, ContactLayout::points(n_contacts))
    }

    /// Buffers for contacts of any model on `model`, laid out by `layout`.
    pub fn with_layout(model: &HandModel, layout: ContactLayout) -> Self {
        let m = layout.dim();
        GraspData {
            layout,
            g: DMatrix::zeros(6, m),
            j: DMatrix::zeros(m, model.nq()),
            c: DMatrix::zeros(m, m),
            k: DMatrix::zeros(m, m),
            k_o: Matrix6::zeros(),
            want_k: true,
            y_t: DMatrix::zeros(6, m),
            kgt: DMatrix::zeros(m, 6),
            kgt_t: DMatrix::zeros(6, m),
            chol: DMatrix::zeros(m, m),
            blocks: Vec::with_capacity(m.max(1)),
            couplings: Vec::new(),
            couplings_of: (0, Vec::new()),
        }
    }
}

/// Hand Jacobian in contact frames (m x n_q): the first three rows of contact i are
/// R_CiW times the positional Jacobian in W of the material point `p_tc[i]` of finger
/// `fingers[i]`'s tip link, with R_WCi = R_WO R_OCi from the object pose `x_wo` and
/// contact frames `x_oc`; a soft contact's fourth row is z_WCi^T times the tip link's
/// angular Jacobian in W (its spin about the normal, docs/model.md section 11.3).
///
/// Prerequisite: [`crate::hand::forward_kinematics`] at the current q.
pub fn hand_jacobian(
    model: &HandModel,
    data: &HandData,
    x_wo: &Isometry3<f64>,
    fingers: &[usize],
    x_oc: &[Isometry3<f64>],
    p_tc: &[Vector3<f64>],
    gd: &mut GraspData,
) {
    // Contact i's rows are nonzero only in its finger's chain: zero J once (contiguous)
    // and rotate those columns alone (this runs at every state of a path).
    gd.j.as_mut_slice().fill(0.0);
    for (i, &k) in fingers.iter().enumerate() {
        let r_cw = (x_wo.rotation * x_oc[i].rotation)
            .inverse()
            .to_rotation_matrix();
        let o = gd.layout.offset(i);
        let j = &mut gd.j;
        for_each_point_jacobian_column(model, data, k, &p_tc[i], |var, col_w| {
            let mut c = j.fixed_view_mut::<3, 1>(o, var);
            c += r_cw * col_w;
        });
        if gd.layout.model(i).is_soft() {
            // Spin about the normal: z_WC . omega per joint (revolute joints only).
            let z_wc = r_cw.transpose() * Vector3::z();
            crate::hand::for_each_angular_jacobian_column(model, data, k, |var, w| {
                j[(o + 3, var)] += z_wc.dot(&w);
            });
        }
    }
}

/// Contact compliance C = C_obj + C_tip + J C_q J^T (docs/model.md section 1) into `gd.c`.
///
/// `kp` holds the servo gain of every joint variable (C_q = diag(1/kp)); C_tip is
/// diag(c_t, c_t, c_n) + c_s I per contact from each finger's pad and structural
/// compliance c_s, and a soft contact adds its pad's torsional compliance c_r on its
/// fourth diagonal entry; `c_obj` (3n x 3n, m/N, force components only: the object
/// is rigid in torsion at a contact) is the object's local compliance, `None` for a
/// rigid object.
/// Prerequisite: [`hand_jacobian`] filled `gd.j`.
pub fn contact_compliance(
    model: &HandModel,
    fingers: &[usize],
    kp: &[f64],
    c_obj: Option<&DMatrix<f64>>,
    gd: &mut GraspData,
) {
    let lay = &gd.layout;
    match c_obj {
        Some(co) if lay.dim() == co.nrows() => gd.c.as_mut_slice().copy_from_slice(co.as_slice()),
        Some(co) => {
            // Object blocks are 3 x 3 per pair of contacts; a soft contact's moment
            // row and column get none.
            gd.c.fill(0.0);
            let n = lay.n();
            for i in 0..n {
                for j in 0..n {
                    gd.c.fixed_view_mut::<3, 3>(lay.offset(i), lay.offset(j))
                        .copy_from(&co.fixed_view::<3, 3>(3 * i, 3 * j));
                }
            }
        }
        None => gd.c.fill(0.0),
    }
    for (i, &k) in fingers.iter().enumerate() {
        let pad = &model.fingers[k].pad;
        let c_s = model.fingers[k].structural_compliance;
        let o = lay.offset(i);
        gd.c[(o, o)] += pad.c_tangential + c_s;
        gd.c[(o + 1, o + 1)] += pad.c_tangential + c_s;
        gd.c[(o + 2, o + 2)] += pad.c_normal + c_s;
        if lay.model(i).is_soft() {
            gd.c[(o + 3, o + 3)] += lay.model(i).torsional_compliance();
        }
    }
    // J is block-sparse: contact i's rows are nonzero only in the variables of finger
    // i's chain, so only pairs of contacts that share a variable couple. Which pairs do
    // depends on the fingers alone: found once, not at every state of a path.
    let key = (model as *const HandModel as usize, fingers);
    if gd.couplings_of.0 != key.0 || gd.couplings_of.1 != key.1 {
        gd.couplings = couplings(model, fingers);
        gd.couplings_of = (key.0, fingers.to_vec());
    }
    // On the column-major slices (C is m x m, J m x n_q): the same sums in the same
    // order as with the matrices' (row, column) indexing, without its two bounds checks
    // per entry; this runs at every state evaluation.
    let m = gd.c.nrows();
    let c = gd.c.as_mut_slice();
    for &Coupling { i, j, v } in &gd.couplings {
        let inv_kp = 1.0 / kp[v];
        let (oi, oj) = (gd.layout.offset(i), gd.layout.offset(j));
        let (di, dj) = (gd.layout.model(i).dim(), gd.layout.model(j).dim());
        let jv = &gd.j.as_slice()[v * m..(v + 1) * m];
        // Two point contacts, or two soft ones: fixed-size loops, which unroll.
        if di == 3 && dj == 3 {
            add_coupling::<3, 3>(c, m, jv, oi, oj, inv_kp, i != j);
        } else if di == 4 && dj == 4 {
            add_coupling::<4, 4>(c, m, jv, oi, oj, inv_kp, i != j);
        } else {
            for a in 0..di {
                let ja = jv[oi + a] * inv_kp;
                for b in 0..dj {
                    let jb = jv[oj + b];
                    c[(oj + b) * m + oi + a] += ja * jb;
                    if i != j {
                        c[(oi + a) * m + oj + b] += ja * jb;
                    }
                }
            }
        }
    }
}

/// One coupling's term of J C_q J^T, (J_iv / k_p) J_jv^T, added to block (i, j) of the
/// column-major m x m `c` and, off the diagonal (`mirror`), to block (j, i): the sums
/// of [`contact_compliance`]'s general loop, entry by entry in the same order.
#[inline(always)]
fn add_coupling<const DI: usize, const DJ: usize>(
    c: &mut [f64],
    m: usize,
    jv: &[f64],
    oi: usize,
    oj: usize,
    inv_kp: f64,
    mirror: bool,
) {
    let mut ja = [0.0; DI];
    for (a, x) in ja.iter_mut().enumerate() {
        *x = jv[oi + a] * inv_kp;
    }
    let jb: [f64; DJ] = jv[oj..oj + DJ].try_into().unwrap();
    for (b, &y) in jb.iter().enumerate() {
        let col = &mut c[(oj + b) * m + oi..][..DI];
        for (e, &x) in col.iter_mut().zip(&ja) {
            *e += x * y;
        }
    }
    if mirror {
        for (a, &x) in ja.iter().enumerate() {
            let col = &mut c[(oi + a) * m + oj..][..DJ];
            for (e, &y) in col.iter_mut().zip(&jb) {
                *e += x * y;
            }
        }
    }
}

/// The terms of J C_q J^T (docs/model.md section 1) of contacts on `fingers`: every
/// pair i <= j and every variable of finger i's chain (once, in chain order; a mimic
/// may repeat it) that finger j's chain has too.
fn couplings(model: &HandModel, fingers: &[usize]) -> Vec<Coupling> {
    let n = fingers.len();
    let mut out = Vec::new();
    for i in 0..n {
        let chain_i = &model.fingers[fingers[i]].joints;
        for j in i..n {
            let chain_j = &model.fingers[fingers[j]].joints;
            for (ci, cj) in chain_i.iter().enumerate() {
                let v = cj.var;
                if chain_i[..ci].iter().any(|c| c.var == v) || !chain_j.iter().any(|c| c.var == v) {
                    continue;
                }
                out.push(Coupling { i, j, v });
            }
        }
    }
    out
}

/// K_O = G K G^T into `gd.k_o` (and K = C^-1 into `gd.k` if `gd.want_k`).
///
/// Errors when C is not symmetric positive definite (the grasp then has no finite
/// stiffness: a zero compliance everywhere along some contact direction, or a negative
/// one). Prerequisites: [`grasp_matrix`] into `gd.g`, [`contact_compliance`].
pub fn stiffness(gd: &mut GraspData) -> Result<()> {
    let m = gd.c.nrows();
    let GraspData {
        layout,
        c,
        g,
        chol,
        y_t,
        kgt,
        kgt_t,
        k_o,
        blocks,
        ..
    } = gd;
    diagonal_blocks(m, c.as_slice(), blocks);
    let (c, g) = (c.as_slice(), g.as_slice());
    let (l, y, kgt) = (chol.as_mut_slice(), y_t.as_mut_slice(), kgt.as_mut_slice());
    let kgt_t = kgt_t.as_mut_slice();
    // The usual contact counts get a copy of the kernel with m a constant: its loops
    // unroll, which on these tiny matrices matters more than the arithmetic (8: two
    // soft contacts, the parallel gripper's).
    let b = &blocks[..];
    let ok = match m {
        6 => stiffness_kernel(6, b, c, g, l, y, kgt, kgt_t, k_o),
        8 => stiffness_kernel(8, b, c, g, l, y, kgt, kgt_t, k_o),
        9 => stiffness_kernel(9, b, c, g, l, y, kgt, kgt_t, k_o),
        12 => stiffness_kernel(12, b, c, g, l, y, kgt, kgt_t, k_o),
        15 => stiffness_kernel(15, b, c, g, l, y, kgt, kgt_t, k_o),
        16 => stiffness_kernel(16, b, c, g, l, y, kgt, kgt_t, k_o),
        _ => stiffness_kernel(m, b, c, g, l, y, kgt, kgt_t, k_o),
    };
    if let Err(pivot) = ok {
        let (contact, axis) = layout.locate(pivot);
        return Err(Error::ComplianceNotPositiveDefinite { contact, axis });
    }
    if gd.want_k {
        compliance_inverse(gd);
    }
    Ok(())
}

/// The diagonal blocks of the m x m column-major `c` (its lower triangle, which is
/// what the factorisation reads) into `blocks`: a cut at p where no entry below the
/// diagonal joins a component before p to one at or after it. Without allocation
/// (`blocks` has capacity m).
fn diagonal_blocks(m: usize, c: &[f64], blocks: &mut Vec<(usize, usize)>) {
    blocks.clear();
    let mut start = 0;
    let mut reach = 0;
    for col in 0..m {
        // The last row of this column's nonzero entries below the diagonal.
        for r in (col + 1..m).rev() {
            if c[col * m + r] != 0.0 {
                reach = reach.max(r);
                break;
            }
        }
        if reach <= col {
            blocks.push((start, col + 1 - start));
            start = col + 1;
            reach = col + 1;
        }
    }
}

/// The work of [`stiffness`] on column-major slices, m contact wrench components:
/// the Cholesky factor L of C into `l` (lower triangle; the strict upper triangle keeps
/// C's entries), Y^T = (L^-1 G^T)^T into `y_t` (6 x m), K_O = Y^T Y and K G^T = L^-T Y
/// into `kgt` (m x 6, by way of its transpose in `kgt_t`); triangular solves, no
/// inverse. The solves run on Y's and K G^T's rows (six entries, one per column of
/// G^T, contiguous) so that each step updates all six columns at once, in the same
/// order of operations per column as column by column. C is block-diagonal with the
/// `blocks` of [`diagonal_blocks`], and so is L: every inner product runs over its
/// block only, which drops terms that are exact zeros (the result is that of the
/// dense factorisation, to the sign of a zero). Returns the index of the failing
/// pivot if C is not numerically positive definite (a pivot <= 1e-13 times its largest
/// diagonal entry, or NaN; a non-finite or all-zero diagonal fails at its first bad
/// entry).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn stiffness_kernel(
    m: usize,
    blocks: &[(usize, usize)],
    c: &[f64],
    g: &[f64],
    l: &mut [f64],
    y_t: &mut [f64],
    kgt: &mut [f64],
    kgt_t: &mut [f64],
    k_o: &mut Matrix6<f64>,
) -> std::result::Result<(), usize> {
    let (c, g) = (&c[..m * m], &g[..6 * m]);
    let (l, y_t) = (&mut l[..m * m], &mut y_t[..6 * m]);
    let (kgt, kgt_t) = (&mut kgt[..6 * m], &mut kgt_t[..6 * m]);
    l.copy_from_slice(c);
    let scale = (0..m).map(|i| l[i * m + i].abs()).fold(0.0, f64::max);
    if !(scale.is_finite() && scale > 0.0) {
        return Err((0..m).find(|&i| !l[i * m + i].is_finite()).unwrap_or(0));
    }
    let tol = 1e-13 * scale;
    // Row r of Y (or of K G^T) as six contiguous entries.
    let row = |r: usize| 6 * r..6 * r + 6;
    for &(a, len) in blocks {
        let e = a + len;
        // L(i, j) is l[j * m + i].
        for j in a..e {
            let mut d = l[j * m + j];
            for k in a..j {
                d -= l[k * m + j] * l[k * m + j];
            }
            if d.partial_cmp(&tol) != Some(std::cmp::Ordering::Greater) {
                return Err(j);
            }
            let d = d.sqrt();
            l[j * m + j] = d;
            for i in j + 1..e {
                let mut s = l[j * m + i];
                for k in a..j {
                    s -= l[k * m + i] * l[k * m + j];
                }
                l[j * m + i] = s / d;
            }
        }
        // Y = L^-1 G^T, row r of Y from column r of G (G is 6 x m).
        for r in a..e {
            let mut v = [0.0; 6];
            v.copy_from_slice(&g[row(r)]);
            for k in a..r {
                let lrk = l[k * m + r];
                for (vc, yc) in v.iter_mut().zip(&y_t[row(k)]) {
                    *vc -= lrk * yc;
                }
            }
            let d = l[r * m + r];
            for (yc, vc) in y_t[row(r)].iter_mut().zip(&v) {
                *yc = vc / d;
            }
        }
        // K G^T = L^-T Y: back substitution, L^T's row r is L's column r.
        for r in (a..e).rev() {
            let mut v = [0.0; 6];
            v.copy_from_slice(&y_t[row(r)]);
            for k in r + 1..e {
                let lkr = l[r * m + k];
                for (vc, xc) in v.iter_mut().zip(&kgt_t[row(k)]) {
                    *vc -= lkr * xc;
                }
            }
            let d = l[r * m + r];
            for (xc, vc) in kgt_t[row(r)].iter_mut().zip(&v) {
                *xc = vc / d;
            }
        }
    }
    for r in 0..m {
        for col in 0..6 {
            kgt[col * m + r] = kgt_t[6 * r + col];
        }
    }
    // K_O = Y^T Y, summed over Y's rows in order.
    let mut ko = [[0.0; 6]; 6];
    for k in 0..m {
        let yk = &y_t[row(k)];
        for (r, ko_r) in ko.iter_mut().enumerate() {
            for (col, v) in ko_r.iter_mut().enumerate().skip(r) {
                *v += yk[r] * yk[col];
            }
        }
    }
    for r in 0..6 {
        for col in r..6 {
            k_o[(r, col)] = ko[r][col];
            k_o[(col, r)] = ko[r][col];
        }
    }
    Ok(())
}

/// K = C^-1 into `gd.k` from the factor in `gd.chol`.
fn compliance_inverse(gd: &mut GraspData) {
    let m = gd.c.nrows();
    {
        gd.k.fill(0.0);
        for c in 0..m {
            gd.k[(c, c)] = 1.0;
            let mut col = gd.k.column_mut(c);
            crate::linalg::cholesky_solve_in_place(&gd.chol, &mut col);
        }
        // Symmetrise away round-off.
        for r in 0..m {
            for c in r + 1..m {
                let v = 0.5 * (gd.k[(r, c)] + gd.k[(c, r)]);
                gd.k[(r, c)] = v;
                gd.k[(c, r)] = v;
            }
        }
    }
}

/// Solve C x = b in place with the factor of the last [`stiffness`] (b receives x):
/// x = K b without forming K.
pub fn solve_compliance(gd: &GraspData, b: &mut DVector<f64>) {
    crate::linalg::cholesky_solve_in_place(&gd.chol, b);
}

/// Every grasp quantity at once for contacts `x_oc` (frames in O) touched by `fingers`,
/// with the object at `x_wo`, the hand at the configuration of `data` and material
/// points `p_tc`: G, J, C, K and K_O into `gd`.
#[allow(clippy::too_many_arguments)]
pub fn compute_grasp(
    model: &HandModel,
    data: &HandData,
    x_wo: &Isometry3<f64>,
    fingers: &[usize],
    x_oc: &[Isometry3<f64>],
    p_tc: &[Vector3<f64>],
    kp: &[f64],
    c_obj: Option<&DMatrix<f64>>,
    gd: &mut GraspData,
) -> Result<()> {
    gd.layout.grasp_matrix(x_oc, &mut gd.g);
    hand_jacobian(model, data, x_wo, fingers, x_oc, p_tc, gd);
    contact_compliance(model, fingers, kp, c_obj, gd);
    stiffness(gd)
}

/// Unit inward normal of a contact frame (its z axis) in the frame it is given in.
pub fn normal(x: &Isometry3<f64>) -> Unit<Vector3<f64>> {
    Unit::new_unchecked(x.rotation * Vector3::z())
}
