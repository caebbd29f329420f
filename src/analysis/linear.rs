//! Linear mode in closed form (docs/model.md section 2): G, J, K frozen at the preloaded
//! state, f(alpha) = f_0 + alpha df_1 with df_1 = -K G^T K_O^-1 d_O, and every
//! constraint a linear or quadratic inequality in alpha (the stress a convex one). The
//! roots come from the one closed form, [`super::constraints::path::LinearPath`], which
//! the cone programme's closed-form check shares.

use super::constraints::path::{EnergyPath, LinearPath, StartRule, active, first};
use super::constraints::stress::Sections;
use super::constraints::{Binding, Constraints, joint, stress_limited};
use super::continuation::{AlphaMax, LimitState, forces_of, torsions_of, uncontrollable};
use super::evaluate::{
    Increment, State, Workspace, evaluate, object_bilinear, object_energy, residual, respond,
};
use super::{Direction, Grasp, Preloaded, Settings};
use crate::error::Result;

/// alpha_max in linear mode, in closed form, along `dir` from the preloaded state.
///
/// Uses the same constraints as the continuation except stability, which cannot
/// change with the geometry frozen (it is checked at alpha = 0).
pub fn alpha_max_linear(
    grasp: &Grasp,
    pre: &Preloaded,
    dir: &Direction,
    settings: &Settings,
    ws: &mut Workspace,
) -> Result<AlphaMax> {
    let ws = &mut ws.eval;
    let f_scale = super::continuation::open_path(grasp, pre, dir, settings, true, ws)?;
    let mut cons = Constraints::new(grasp);
    if let Some(r) = uncontrollable(grasp, pre, ws, &mut cons, f_scale) {
        return Ok(r);
    }
    let n = grasp.n_contacts();
    let nq = grasp.hand.nq();
    let lay = ws.grasp.layout.clone();
    let mut d1 = Increment::new(&lay, nq);
    let a = ws.project(&ws.a_o);
    respond(grasp, ws, &a, &mut d1)?;
    let f0 = ws.f_c.clone();
    let q0 = pre.state.q.clone();

    let min0 = cons.evaluate(grasp, ws, &q0, f_scale);
    let found: Vec<(f64, Binding)> = if min0 < 0.0 {
        // Violated at alpha = 0: alpha_max = 0, bound by what is violated.
        cons.ids
            .iter()
            .zip(&cons.margin)
            .map(|(b, m)| (if *m < 0.0 { 0.0 } else { f64::INFINITY }, *b))
            .collect()
    } else {
        // Every margin holds at alpha = 0 (checked above): an excess there is
        // round-off. The one closed form, on this path (docs/model.md section 2.8).
        let (limits, efforts) = joint::constrained(grasp);
        // A rigid object stores no energy: an E_max on it never binds.
        let energy = match grasp.object.c_obj.as_ref() {
            Some(_) if grasp.object.e_max.is_finite() => Some(EnergyPath {
                e0: object_energy(grasp, ws),
                e01: object_bilinear(grasp, &lay, &f0, &d1.df_c),
                e11: object_bilinear(grasp, &lay, &d1.df_c, &d1.df_c),
                e_max: grasp.object.e_max,
            }),
            _ => None,
        };
        let path = LinearPath {
            layout: &lay,
            mu: &grasp.mu,
            f0: &f0,
            df: &d1.df_c,
            q0: &q0,
            dq: &d1.dq,
            j: &ws.grasp.j,
            limits: &limits,
            efforts: &efforts,
            energy,
            stress: stress_limited(grasp).map(|fe| Sections::AtFrames {
                fe,
                x0_oc: &grasp.object.x0_oc,
                frames: &ws.frames,
            }),
            cap: settings.alpha_cap,
            start: StartRule::Checked,
        };
        let mut found = Vec::with_capacity(cons.ids.len());
        path.crossings(&mut found);
        found
    };
    let (alpha, binding) = first(&found, settings.alpha_cap, settings.alpha_tolerance);
    let active = active(&found, alpha, settings.alpha_tolerance);

    // State at the limit, on the linear path.
    let mut st: State = pre.state.clone();
    st.alpha = alpha;
    for i in 0..n {
        st.f_o[i] += d1.df_o[i] * alpha;
        st.m_n[i] += d1.dm_n[i] * alpha;
    }
    for k in 0..nq {
        st.q[k] += d1.dq[k] * alpha;
    }
    evaluate(grasp, &pre.p_tc, pre.g_rank, &st, ws)?;
    let r = residual(ws, &st);
    let load = (ws.a_o * alpha).norm();
    let dx = d1.dx * alpha;
    cons.evaluate(grasp, ws, &st.q, f_scale);
    Ok(AlphaMax {
        alpha_max: alpha,
        binding,
        active,
        limit: LimitState {
            f_c: forces_of(ws, n),
            m_n: torsions_of(ws, n),
            displacement: [dx[0], dx[1], dx[2]],
            rotation: [dx[3], dx[4], dx[5]],
            q: st.q.clone(),
            torques: cons.torques().to_vec(),
            energy: object_energy(grasp, ws),
            work: 0.5 * alpha * alpha * ws.a_o.dot(&d1.dx),
            max_residual: r.norm(),
            max_residual_rel: if load > 0.0 { r.norm() / load } else { 0.0 },
        },
        steps: 0,
        evaluations: 2,
        unresisted: None,
    })
}
