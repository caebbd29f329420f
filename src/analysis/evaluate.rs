//! The state along the disturbance path and everything derived from it (docs/model.md
//! section 2), on a preallocated [`Workspace`]: contact frames, G, J, C, K, K_O and
//! the tangent of the quasi-static path.

use nalgebra::{Cholesky, DVector, Isometry3, Matrix6, SymmetricEigen, U6, Vector3, Vector6};

use super::{Direction, Grasp};
use crate::contact::ContactLayout;
use crate::error::{Error, Result};
use crate::grasp::{GraspData, compute_grasp, skew};
use crate::hand::{HandData, forward_kinematics};

/// The state of the grasp at one point of the path.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Load magnitude alpha.
    pub alpha: f64,
    /// X_WO, the object's pose in W.
    pub x_wo: Isometry3<f64>,
    /// Joint values q (rad or m).
    pub q: Vec<f64>,
    /// Contact forces of the fingers on the object, as vectors in O (N). Tracked as
    /// vectors because the contact frames themselves depend on them (docs/model.md section 3).
    pub f_o: Vec<Vector3<f64>>,
    /// Moment of each contact about its inward normal (N m): a soft-finger contact's
    /// m_n (docs/model.md section 11.3), 0 at a point contact. A scalar, since the
    /// normal's frame is known from the contact frame.
    pub m_n: Vec<f64>,
}

impl State {
    /// Copy `other` into `self` without allocating (same sizes).
    pub fn copy_from(&mut self, other: &State) {
        self.alpha = other.alpha;
        self.x_wo = other.x_wo;
        self.q.copy_from_slice(&other.q);
        self.f_o.copy_from_slice(&other.f_o);
        self.m_n.copy_from_slice(&other.m_n);
    }
}

/// An increment of the state: object twist (dp; dtheta) in O (m; rad), contact force
/// increments as vectors in O (N), torsional moment increments (N m, 0 at point
/// contacts), the stacked contact wrench increment in contact frames (the layout's m
/// components), and joint increments.
#[derive(Debug, Clone)]
pub(crate) struct Increment {
    pub dx: Vector6<f64>,
    pub df_o: Vec<Vector3<f64>>,
    pub dm_n: Vec<f64>,
    pub df_c: DVector<f64>,
    pub dq: Vec<f64>,
}

impl Increment {
    pub fn new(layout: &ContactLayout, nq: usize) -> Self {
        Increment {
            dx: Vector6::zeros(),
            df_o: vec![Vector3::zeros(); layout.n()],
            dm_n: vec![0.0; layout.n()],
            df_c: DVector::zeros(layout.dim()),
            dq: vec![0.0; nq],
        }
    }

    /// Largest change of a contact's cone vector (N): |dF_i|, and |dm_n,i| / e_i at a
    /// soft contact (the moment measured as the force it costs in the cone).
    pub fn largest_change(&self, layout: &ContactLayout) -> f64 {
        Self::largest_combination(layout, &[self], &[1.0])
    }

    /// [`Increment::largest_change`] of the combination sum_j w_j k_j of increments
    /// `k`, without forming it (a step's error estimate, docs/model.md (M8)).
    pub fn largest_combination(layout: &ContactLayout, k: &[&Increment], w: &[f64]) -> f64 {
        let mut m: f64 = 0.0;
        for i in 0..layout.n() {
            let (mut df, mut dm) = (Vector3::zeros(), 0.0);
            for (kj, &wj) in k.iter().zip(w) {
                df += kj.df_o[i] * wj;
                dm += kj.dm_n[i] * wj;
            }
            m = m.max(df.norm());
            let e = layout.model(i).friction_length();
            if e > 0.0 {
                m = m.max(dm.abs() / e);
            }
        }
        m
    }
}

/// Apply `scale * inc` to `s` (into `out`): X_WO <- X_WO (dp, exp(dtheta)) (body-frame
/// increment), q <- q + dq, F <- F + dF, alpha <- `alpha`.
pub(crate) fn apply(s: &State, inc: &Increment, scale: f64, alpha: f64, out: &mut State) {
    let dp = inc.dx.fixed_rows::<3>(0) * scale;
    let dth = inc.dx.fixed_rows::<3>(3) * scale;
    let r = s.x_wo.rotation;
    out.x_wo = Isometry3::from_parts(
        (s.x_wo.translation.vector + r * dp).into(),
        r * nalgebra::UnitQuaternion::from_scaled_axis(dth),
    );
    for j in 0..s.q.len() {
        out.q[j] = s.q[j] + scale * inc.dq[j];
    }
    for i in 0..s.f_o.len() {
        out.f_o[i] = s.f_o[i] + inc.df_o[i] * scale;
        out.m_n[i] = s.m_n[i] + inc.dm_n[i] * scale;
    }
    out.alpha = alpha;
}

/// Preallocated workspace of the analysis of one grasp. Reused across directions and
/// steps; nothing in the per-step path allocates.
#[derive(Debug, Clone)]
pub struct Workspace {
    /// Quantities derived from the last evaluated state.
    pub eval: Evaluation,
    /// States and increments of the integrator.
    pub(crate) path: PathBuffers,
}

/// Buffers of the integrator, allocated once: the state at the step's start `y_n`,
/// the predictor `y_star`, the step's end `y_next`, the feasible end of a crossing's
/// bracket `y_lo`, the end of the last step `y_end`; the tangents at the step's start
/// `v1`, at its inner stages `stages` (five, Dormand-Prince) and at its end `v_end`,
/// each stage's turn rate pulled back to `y_n`'s frame `stage_pull` (rad) and its
/// velocity in W `stage_vel` (m), both per unit alpha; the last step's (or trial's)
/// twist from `y_n` `step_dx`, and the equilibrium corrections at the start (`corr`)
/// and the end (`c2`) of a step.
#[derive(Debug, Clone)]
pub(crate) struct PathBuffers {
    pub y_n: State,
    pub y_star: State,
    pub y_next: State,
    pub y_lo: State,
    pub y_end: State,
    pub v1: Increment,
    pub step_dx: Vector6<f64>,
    pub corr: Increment,
    pub c2: Increment,
    pub v_end: Increment,
    pub stages: Vec<Increment>,
    pub stage_pull: [Vector3<f64>; 7],
    pub stage_vel: [Vector3<f64>; 7],
    /// Scratch margins of `continuation::alpha_max` (one per constraint each), kept
    /// here so that a path allocates none.
    pub margins: [Vec<f64>; 5],
}

/// Everything derived from one state (see [`evaluate`]).
#[derive(Debug, Clone)]
pub struct Evaluation {
    pub hand: HandData,
    pub grasp: GraspData,
    /// Current contact frames X_OC (deformed), in O.
    pub frames: Vec<Isometry3<f64>>,
    /// Contact wrenches in contact frames, stacked by the grasp's layout
    /// (`grasp.layout`: (f_x, f_y, f_z) per point contact, N, and m_n, N m, after them
    /// at a soft contact).
    pub f_c: DVector<f64>,
    /// Current external wrench in O, w_ext,O (N; N m).
    pub w_o: Vector6<f64>,
    /// d w_ext,O / d alpha at the current pose: the direction in O.
    pub a_o: Vector6<f64>,
    /// The stability measure (docs/model.md section 5.1 item 4,
    /// `constraints::stability::measure`): the smallest squared Cholesky pivot of K_O
    /// (on range(G)) symmetrically normalised by its diagonal, dimensionless in (0, 1];
    /// 0 when the factorisation fails.
    pub stability: f64,
    /// Projector on range(G); `None` when G has full rank and it is the identity (its
    /// products would only add exact zeros: [`Evaluation::project`] skips them).
    p_range: Option<Matrix6<f64>>,
    ko_chol: Option<Cholesky<f64, U6>>,
    /// K_O^-1 P on range(G) (6 x 6): the object twist per unit load, dX = kinv_p u.
    kinv_p: Matrix6<f64>,
    /// LU of M = I - P Gamma T from the last [`build_geometric`] (None if singular).
    m_lu: Option<nalgebra::LU<f64, U6, U6>>,
    /// det M = det K_T / det K_O at the evaluated state (docs/model.md section 5.1):
    /// 1 at zero load, and 0 where the tangent stiffness K_T under the dead load turns
    /// singular (the load path's limit point, where the grasp loses stability). NaN
    /// until [`build_geometric`] has run at the evaluated state.
    pub(crate) path_det: f64,
    /// Whether [`build_geometric`] has run since the last [`evaluate`], so that M is
    /// built once per evaluated state whoever asks first (the margins or the rate).
    geometric_built: bool,
    pub(crate) dir: Direction,
    frozen: bool,
    evaluated_once: bool,
    // Scratch.
    frames_tmp: Vec<Isometry3<f64>>,
    dp_tmp: Vec<Vector3<f64>>,
    basis_inc: Increment,
    /// Rolling at the contacts (docs/model.md 11.4), `None` when the object does not
    /// roll.
    pub(crate) rolling: Option<super::rolling::RollingContacts>,
}

impl Workspace {
    /// A workspace for `grasp`.
    pub fn new(grasp: &Grasp) -> Self {
        let n = grasp.n_contacts();
        let nq = grasp.hand.nq();
        let layout = ContactLayout::of_fingers(grasp.hand, &grasp.fingers);
        let st = State {
            alpha: 0.0,
            x_wo: grasp.x_wo,
            q: vec![0.0; nq],
            f_o: vec![Vector3::zeros(); n],
            m_n: vec![0.0; n],
        };
        let mut gd = GraspData::with_layout(grasp.hand, layout.clone());
        gd.want_k = false;
        let lay = &layout;
        let eval = Evaluation {
            hand: HandData::new(grasp.hand),
            grasp: gd,
            frames: grasp.object.x0_oc.clone(),
            f_c: DVector::zeros(lay.dim()),
            w_o: Vector6::zeros(),
            a_o: Vector6::zeros(),
            stability: 0.0,
            p_range: None,
            ko_chol: None,
            kinv_p: Matrix6::zeros(),
            m_lu: None,
            path_det: f64::NAN,
            geometric_built: false,
            dir: Direction::force([0.0; 3]),
            frozen: false,
            evaluated_once: false,
            frames_tmp: grasp.object.x0_oc.clone(),
            dp_tmp: vec![Vector3::zeros(); n],
            basis_inc: Increment::new(lay, nq),
            rolling: super::rolling::RollingContacts::new(grasp),
        };
        Workspace {
            eval,
            path: PathBuffers {
                y_n: st.clone(),
                y_star: st.clone(),
                y_next: st.clone(),
                y_lo: st.clone(),
                y_end: st,
                v1: Increment::new(lay, nq),
                step_dx: Vector6::zeros(),
                corr: Increment::new(lay, nq),
                c2: Increment::new(lay, nq),
                v_end: Increment::new(lay, nq),
                stages: vec![Increment::new(lay, nq); 5],
                stage_pull: [Vector3::zeros(); 7],
                stage_vel: [Vector3::zeros(); 7],
                margins: Default::default(),
            },
        }
    }
}

impl Evaluation {
    /// P v: `v` (in O) projected on range(G) at the evaluated state; `v` itself at full
    /// rank, where P is the identity.
    pub(crate) fn project(&self, v: &Vector6<f64>) -> Vector6<f64> {
        match &self.p_range {
            Some(p) => p * v,
            None => *v,
        }
    }

    /// Prepare for a path along `dir`; `frozen` freezes the geometry at the first
    /// evaluation (linear mode).
    pub(crate) fn start_path(&mut self, dir: Direction, frozen: bool) {
        self.dir = dir;
        self.frozen = frozen;
        self.evaluated_once = false;
    }
}

/// Evaluate everything derived from the state `s` into `ws`: the load in O, the
/// contact frames and force components, forward kinematics, G, J, C, K, K_O and its
/// factorisation on range(G). With a frozen workspace only the force components and
/// the load magnitude are updated after the first call.
///
/// Errors when C is not positive definite (the grasp has no stiffness).
pub(crate) fn evaluate(
    grasp: &Grasp,
    p_tc: &[Vector3<f64>],
    g_rank: usize,
    s: &State,
    ws: &mut Evaluation,
) -> Result<()> {
    let n = grasp.n_contacts();
    ws.geometric_built = false;
    ws.path_det = f64::NAN;
    if ws.frozen && ws.evaluated_once {
        ws.w_o = ws.a_o * s.alpha;
        contact_components(&ws.grasp.layout, &ws.frames, s, &mut ws.f_c);
        return Ok(());
    }
    let r_ow = s.x_wo.rotation.inverse();
    let d = &ws.dir.wrench_w;
    let af = r_ow * Vector3::new(d[0], d[1], d[2]);
    let am = r_ow * Vector3::new(d[3], d[4], d[5]);
    ws.a_o = Vector6::new(af.x, af.y, af.z, am.x, am.y, am.z);
    ws.w_o = ws.a_o * s.alpha;
    let w_f = Vector3::new(ws.w_o[0], ws.w_o[1], ws.w_o[2]);
    grasp.object.contact_frames(&s.f_o, &w_f, &mut ws.frames);
    let _ = n;
    forward_kinematics(grasp.hand, &mut ws.hand, &s.q);
    // --- rolling (docs/model.md 11.4, src/analysis/rolling.rs): begin ---
    let p_tc = match ws.rolling.as_mut() {
        Some(r) => {
            r.roll(
                grasp,
                &ws.hand,
                &s.x_wo,
                !ws.evaluated_once,
                p_tc,
                &mut ws.frames,
            );
            &r.p_tc[..]
        }
        None => p_tc,
    };
    // --- rolling: end ---
    contact_components(&ws.grasp.layout, &ws.frames, s, &mut ws.f_c);
    compute_grasp(
        grasp.hand,
        &ws.hand,
        &s.x_wo,
        &grasp.fingers,
        &ws.frames,
        p_tc,
        &grasp.kp,
        grasp.object.c_obj.as_ref(),
        &mut ws.grasp,
    )?;
    let k_o = ws.grasp.k_o;
    let scale = (0..6).map(|i| k_o[(i, i)]).fold(0.0, f64::max);
    let k_mod = if g_rank >= 6 {
        ws.p_range = None;
        k_o
    } else {
        // Work on range(G): add the projector on null(G^T), scaled like K_O, so the
        // factorisation exists and acts as K_O's inverse on the range.
        let g = &ws.grasp.g;
        let mut ggt = Matrix6::zeros();
        for r in 0..6 {
            for c in 0..6 {
                ggt[(r, c)] = (0..g.ncols()).map(|k| g[(r, k)] * g[(c, k)]).sum();
            }
        }
        let eig: SymmetricEigen<f64, U6> = SymmetricEigen::new(ggt);
        let mut idx = [0usize, 1, 2, 3, 4, 5];
        idx.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
        let mut p_null = Matrix6::zeros();
        for &k in &idx[g_rank..] {
            let v = eig.eigenvectors.column(k);
            p_null += v * v.transpose();
        }
        ws.p_range = Some(Matrix6::identity() - p_null);
        k_o + p_null * scale
    };
    match Cholesky::new(k_mod) {
        Some(ch) => {
            // Dimensionless and unit-free (docs/model.md section 5.1 item 4): on
            // range(G) when G has rank r < 6, the projector's block scaled like K_O
            // keeping the null directions' pivots of order 1.
            ws.stability = super::constraints::stability::measure(&k_mod, ch.l_dirty());
            ws.kinv_p = cholesky_inverse(ch.l_dirty());
            if let Some(p) = &ws.p_range {
                ws.kinv_p *= p;
            }
            ws.ko_chol = Some(ch);
        }
        None => {
            ws.ko_chol = None;
            ws.stability = 0.0;
        }
    }
    ws.evaluated_once = true;
    Ok(())
}

/// One state evaluation (docs/model.md section 2: the load in O, contact frames, forward
/// kinematics, G, J, C, K_O and its factorisation) at the preloaded state of `pre` with
/// the load magnitude `alpha` (N or N m) along `dir`, geometry updated; returns the
/// stability margin (dimensionless). A hook for benches/real_hands.rs, which times the
/// evaluation alone: the analysis calls the evaluation itself.
#[doc(hidden)]
pub fn evaluate_preloaded(
    grasp: &Grasp,
    pre: &super::Preloaded,
    dir: &Direction,
    alpha: f64,
    ws: &mut Workspace,
) -> Result<f64> {
    ws.eval.start_path(*dir, false);
    let s = &mut ws.path.y_n;
    s.copy_from(&pre.state);
    s.alpha = alpha;
    evaluate(grasp, &pre.p_tc, pre.g_rank, s, &mut ws.eval)?;
    Ok(ws.eval.stability)
}

/// The inverse of L L^T from the Cholesky factor `l` (its lower triangle), with the
/// operations of nalgebra's `Cholesky::inverse` in the same order (a forward
/// substitution by columns, then a back substitution by inner products from +0), so the
/// result is the same to the bit, on fixed-size loops instead of its generic views.
fn cholesky_inverse(l: &Matrix6<f64>) -> Matrix6<f64> {
    let mut x: Matrix6<f64> = Matrix6::identity();
    for c in 0..6 {
        for i in 0..6 {
            let coeff = x[(i, c)] / l[(i, i)];
            x[(i, c)] = coeff;
            for k in i + 1..6 {
                // nalgebra: y = a x + y, the same sum (addition commutes exactly).
                x[(k, c)] += -coeff * l[(k, i)];
            }
        }
        for i in (0..6).rev() {
            let mut dot: f64 = 0.0;
            for k in i + 1..6 {
                dot += l[(k, i)] * x[(k, c)];
            }
            x[(i, c)] = (x[(i, c)] - dot) / l[(i, i)];
        }
    }
    x
}

/// The stacked contact components of state `s` in the contact frames `frames` (the
/// layout's order): f_i = R_OCi^T F_i, then m_n at a soft contact.
pub(crate) fn contact_components(
    layout: &ContactLayout,
    frames: &[Isometry3<f64>],
    s: &State,
    f_c: &mut DVector<f64>,
) {
    for (i, x) in frames.iter().enumerate() {
        let f = x.rotation.inverse() * s.f_o[i];
        let o = layout.offset(i);
        f_c.fixed_rows_mut::<3>(o).copy_from(&f);
        if layout.model(i).is_soft() {
            f_c[o + 3] = s.m_n[i];
        }
    }
}

/// G f of state `s` at contact frames `frames`: every contact's G_i block applied to
/// its components ([`crate::contact::ContactModel::wrench`]), so that a soft contact's
/// moment is in the sum (docs/model.md (M5), section 11.3).
fn contact_wrench(layout: &ContactLayout, frames: &[Isometry3<f64>], s: &State) -> Vector6<f64> {
    let mut w = Vector6::zeros();
    for (i, x) in frames.iter().enumerate() {
        let f = x.rotation.inverse() * s.f_o[i];
        let c = [f.x, f.y, f.z, s.m_n[i]];
        let model = layout.model(i);
        w += model.wrench(x, &c[..model.dim()]);
    }
    w
}

/// Equilibrium residual r = G f + w_ext,O (N; N m) at the state last passed to
/// [`evaluate`], G f from the contacts' own blocks.
pub(crate) fn residual(ws: &Evaluation, s: &State) -> Vector6<f64> {
    ws.w_o + contact_wrench(&ws.grasp.layout, &ws.frames, s)
}

/// Equilibrium residual at a state `s` that differs from the evaluated one only by a
/// small correction: recomputes the load in O and the contact points (not the
/// kinematics or the stiffness). Uses scratch frames, so `eval` stays as it was.
/// The contact frames X_OC of a state `s` that differs from the evaluated one by an
/// equilibrium correction, into `out`: the object's frames at `s`'s forces and the load
/// `w_f` (N, in O), then a rolling pad's offsets of the last evaluation (docs/model.md
/// 11.4; the correction changes the rolling at second order only).
pub(crate) fn corrected_frames(
    grasp: &Grasp,
    rolling: Option<&super::rolling::RollingContacts>,
    s: &State,
    w_f: &Vector3<f64>,
    out: &mut [Isometry3<f64>],
) {
    grasp.object.contact_frames(&s.f_o, w_f, out);
    if let Some(r) = rolling {
        r.reapply(out);
    }
}

pub(crate) fn residual_at(grasp: &Grasp, ws: &mut Evaluation, s: &State) -> Vector6<f64> {
    let r_ow = s.x_wo.rotation.inverse();
    let d = &ws.dir.wrench_w;
    let (af, am) = if ws.frozen {
        (
            Vector3::new(ws.a_o[0], ws.a_o[1], ws.a_o[2]),
            Vector3::new(ws.a_o[3], ws.a_o[4], ws.a_o[5]),
        )
    } else {
        (
            r_ow * Vector3::new(d[0], d[1], d[2]),
            r_ow * Vector3::new(d[3], d[4], d[5]),
        )
    };
    let w_f = af * s.alpha;
    let w_m = am * s.alpha;
    if ws.frozen {
        ws.frames_tmp.copy_from_slice(&ws.frames);
    } else {
        corrected_frames(grasp, ws.rolling.as_ref(), s, &w_f, &mut ws.frames_tmp);
    }
    Vector6::new(w_f.x, w_f.y, w_f.z, w_m.x, w_m.y, w_m.z)
        + contact_wrench(&ws.grasp.layout, &ws.frames_tmp, s)
}

/// The response to a load increment `u` (in O) at the evaluated state (docs/model.md
/// section 2): dX_O = K_O^-1 u on range(G), df = -K G^T dX_O, dq = -C_q J^T df.
/// Errors if K_O could not be factored (unstable grasp).
pub(crate) fn respond(
    grasp: &Grasp,
    ws: &mut Evaluation,
    u: &Vector6<f64>,
    out: &mut Increment,
) -> Result<()> {
    if ws.ko_chol.is_none() {
        return Err(Error::GraspStiffnessNotPositiveDefinite);
    }
    out.dx = ws.kinv_p * u;
    let gd = &ws.grasp;
    out.df_c.gemv(-1.0, &gd.kgt, &out.dx, 0.0);
    for (i, x) in ws.frames.iter().enumerate() {
        out.df_o[i] = x.rotation * out.df_c.fixed_rows::<3>(gd.layout.offset(i));
        out.dm_n[i] = gd.layout.torsion(out.df_c.as_slice(), i);
    }
    // dq = -C_q J^T df.
    for (j, dq) in out.dq.iter_mut().enumerate() {
        let jt_df = gd.j.column(j).dot(&out.df_c);
        *dq = -jt_df / grasp.kp[j];
    }
    Ok(())
}

/// Tangent of the path per unit alpha at the evaluated state, including the change of
/// the load's frame as the object turns and the motion of the contact points as the
/// object deforms: the load increment u that the grasp must take up solves
/// u = a_O + Gamma(T u), with Gamma(dX, dF) = (0; sum_i dp_OCi x F_i) +
/// ([w_f]x dtheta; [w_m]x dtheta). Without geometry updates Gamma = 0.
pub(crate) fn rate(
    grasp: &Grasp,
    s: &State,
    ws: &mut Evaluation,
    out: &mut Increment,
) -> Result<()> {
    build_geometric(grasp, s, ws)?;
    let mut a = ws.a_o;
    if !ws.frozen && grasp.object.points_follow_load() {
        // The contact points move with the load itself on such an object (the paper's
        // beam: its frames turn with the external force), at fixed contact forces:
        // dG f of dw_O = a_O dalpha, the part of (M7)'s right-hand side that the
        // object's turn ([w_f]x dtheta, in Gamma) does not cover. Without it the
        // tangent leaves (M5) at first order in the step and only the feedback holds
        // the path, with a first-order error in the internal forces.
        let a_f = Vector3::new(a[0], a[1], a[2]);
        let w_f = Vector3::new(ws.w_o[0], ws.w_o[1], ws.w_o[2]);
        ws.basis_inc.df_o.fill(Vector3::zeros());
        grasp.object.contact_points_jvp(
            &ws.frames,
            &s.f_o,
            &w_f,
            &ws.basis_inc.df_o,
            &a_f,
            &mut ws.dp_tmp,
        );
        let mut mom = Vector3::zeros();
        for (dp, f) in ws.dp_tmp.iter().zip(&s.f_o) {
            mom += dp.cross(f);
        }
        a[3] += mom.x;
        a[4] += mom.y;
        a[5] += mom.z;
    }
    respond_geometric(grasp, ws, &a, out)
}

/// The response to a load increment `w` (in O) with the geometric terms of [`rate`]
/// included: u = M^-1 P w, then [`respond`] to u. It drives a residual to zero to
/// second order, where [`respond`] alone leaves Gamma(T w) behind. Prerequisite:
/// [`rate`] (or [`build_geometric`]) at the evaluated state.
pub(crate) fn respond_geometric(
    grasp: &Grasp,
    ws: &mut Evaluation,
    w: &Vector6<f64>,
    out: &mut Increment,
) -> Result<()> {
    let pw = ws.project(w);
    let u = if ws.frozen {
        pw
    } else {
        ws.m_lu
            .as_ref()
            .and_then(|lu| lu.solve(&pw))
            .ok_or(Error::GeometricStiffnessCancels)?
    };
    respond(grasp, ws, &u, out)
}

/// Build and factor M = I - P Gamma T at the evaluated state `s` (see [`rate`]), once
/// per [`evaluate`]: a second call at the same evaluated state returns at once. Also
/// fills [`Evaluation::path_det`].
pub(crate) fn build_geometric(grasp: &Grasp, s: &State, ws: &mut Evaluation) -> Result<()> {
    if ws.frozen || ws.geometric_built {
        return Ok(());
    }
    let n = grasp.n_contacts();
    let w_f = Vector3::new(ws.w_o[0], ws.w_o[1], ws.w_o[2]);
    let w_m = Vector3::new(ws.w_o[3], ws.w_o[4], ws.w_o[5]);
    let rigid = grasp.object.is_rigid();
    if ws.ko_chol.is_none() {
        return Err(Error::GraspStiffnessNotPositiveDefinite);
    }
    // The beam's linearised frames depend on the state only: prepared once for the six
    // columns.
    let jvp = (!rigid).then(|| grasp.object.points_jvp_at(&ws.frames, &s.f_o, &w_f));
    let mut m = Matrix6::identity();
    for k in 0..6 {
        let mut e = Vector6::zeros();
        e[k] = 1.0;
        // T e_k: only the object's turn dtheta and (for a deformable object) the force
        // change dF enter Gamma.
        let dx: Vector6<f64> = ws.kinv_p.column(k).into();
        let dth = Vector3::new(dx[3], dx[4], dx[5]);
        let lf = skew(&w_f) * dth;
        let lm = skew(&w_m) * dth;
        let mut gamma = Vector6::new(lf.x, lf.y, lf.z, lm.x, lm.y, lm.z);
        if let Some(jvp) = &jvp {
            let b = &mut ws.basis_inc;
            b.df_c.gemv(-1.0, &ws.grasp.kgt, &dx, 0.0);
            for i in 0..n {
                b.df_o[i] =
                    ws.frames[i].rotation * b.df_c.fixed_rows::<3>(ws.grasp.layout.offset(i));
            }
            grasp
                .object
                .apply_points_jvp(jvp, &b.df_o, &lf, &mut ws.dp_tmp);
            let mut mom = Vector3::zeros();
            for i in 0..n {
                mom += ws.dp_tmp[i].cross(&s.f_o[i]);
            }
            gamma[3] += mom.x;
            gamma[4] += mom.y;
            gamma[5] += mom.z;
        }
        m.set_column(k, &(e - ws.project(&gamma)));
    }
    let lu = m.lu();
    ws.path_det = lu.determinant();
    ws.m_lu = if lu.is_invertible() { Some(lu) } else { None };
    ws.geometric_built = true;
    Ok(())
}

/// Joint torques tau = J^T f (N m or N) at the evaluated state, into `out`.
pub(crate) fn joint_torques(ws: &Evaluation, out: &mut [f64]) {
    for (j, t) in out.iter_mut().enumerate() {
        *t = ws.grasp.j.column(j).dot(&ws.f_c);
    }
}

/// Object energy E_obj = 1/2 f^T C_obj f (J) at the evaluated state (the contacts'
/// forces only: the object is rigid in torsion at a contact).
pub(crate) fn object_energy(grasp: &Grasp, ws: &Evaluation) -> f64 {
    0.5 * object_bilinear(grasp, &ws.grasp.layout, &ws.f_c, &ws.f_c)
}

/// a^T C_obj b (J for forces) of two stacked contact vectors of `layout`, on their
/// force components; 0 for a rigid object.
pub(crate) fn object_bilinear(
    grasp: &Grasp,
    layout: &ContactLayout,
    a: &DVector<f64>,
    b: &DVector<f64>,
) -> f64 {
    let Some(c) = grasp.object.c_obj.as_ref() else {
        return 0.0;
    };
    // No product matrix: this runs at every step.
    let n = layout.n();
    let mut e = 0.0;
    for i in 0..n {
        for j in 0..n {
            let (oi, oj) = (layout.offset(i), layout.offset(j));
            for r in 0..3 {
                for s in 0..3 {
                    e += a[oi + r] * c[(3 * i + r, 3 * j + s)] * b[oj + s];
                }
            }
        }
    }
    e
}
