//! Linear mode in closed form (docs/model.md section 2): G, J, K frozen at the preloaded
//! state, f(alpha) = f_0 + alpha df_1 with df_1 = -K G^T K_O^-1 d_O, and every
//! constraint a linear or quadratic inequality in alpha.

use super::constraints::roots::AtStart;
use super::constraints::{
    Binding, ConstraintKind, Constraints, contact, energy, friction, joint, stress,
};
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
    let a = ws.p_range * ws.a_o;
    respond(grasp, ws, &a, &mut d1)?;
    let f0 = ws.f_c.clone();
    let q0 = pre.state.q.clone();
    let j = ws.grasp.j.clone();
    let tau0: Vec<f64> = (0..nq).map(|k| j.column(k).dot(&f0)).collect();
    let tau1: Vec<f64> = (0..nq).map(|k| j.column(k).dot(&d1.df_c)).collect();

    let min0 = cons.evaluate(grasp, ws, &q0, f_scale);
    let mut roots = vec![f64::INFINITY; cons.ids.len()];
    if min0 < 0.0 {
        for (k, m) in cons.margin.iter().enumerate() {
            if *m < 0.0 {
                roots[k] = 0.0;
            }
        }
    } else {
        // Every margin holds at alpha = 0 (checked above): an excess there is round-off.
        let at0 = AtStart::Checked;
        for (k, id) in cons.ids.iter().enumerate() {
            let c = id.contact.unwrap_or(0);
            let jj = id.joint.unwrap_or(0);
            roots[k] = match id.kind {
                ConstraintKind::Contact => {
                    let r = lay.range(c);
                    contact::crossing(&f0.as_slice()[r.clone()], &d1.df_c.as_slice()[r], at0)
                }
                // The contact model's cone (docs/model.md sections 2.8, 11.3).
                ConstraintKind::Friction => {
                    let r = lay.range(c);
                    friction::crossing(
                        lay.model(c),
                        grasp.mu[c],
                        &f0.as_slice()[r.clone()],
                        &d1.df_c.as_slice()[r],
                        at0,
                        at0,
                    )
                }
                // A rigid object stores no energy: an E_max on it never binds.
                ConstraintKind::Energy => match grasp.object.c_obj.as_ref() {
                    None => f64::INFINITY,
                    Some(_) => energy::crossing(
                        object_energy(grasp, ws),
                        object_bilinear(grasp, &lay, &f0, &d1.df_c),
                        object_bilinear(grasp, &lay, &d1.df_c, &d1.df_c),
                        grasp.object.e_max,
                        at0,
                    ),
                },
                ConstraintKind::Stress => stress::crossing(
                    grasp,
                    k - cons.first_stress,
                    &ws.frames,
                    &f0,
                    &d1.df_c,
                    settings.alpha_cap,
                ),
                ConstraintKind::Stability => f64::INFINITY,
                ConstraintKind::JointLimit => {
                    let jv = &grasp.hand.joints[jj];
                    joint::limit_crossing(q0[jj], d1.dq[jj], jv.lower, jv.upper, at0)
                }
                ConstraintKind::Effort => {
                    let e = grasp.hand.joints[jj].effort;
                    joint::effort_crossing(tau0[jj], tau1[jj], e, at0)
                }
                ConstraintKind::Uncontrollable | ConstraintKind::Cap => f64::INFINITY,
            };
        }
    }
    let alpha_min = roots.iter().copied().fold(f64::INFINITY, f64::min);
    let alpha = alpha_min.min(settings.alpha_cap);
    let tie = settings.alpha_tolerance * alpha.max(f64::MIN_POSITIVE);
    let mut active: Vec<Binding> = cons
        .ids
        .iter()
        .zip(&roots)
        .filter(|(_, r)| **r <= alpha + tie)
        .map(|(b, _)| *b)
        .collect();
    active.sort_by_key(|b| b.kind);
    let binding = if alpha_min > settings.alpha_cap {
        Binding::of(ConstraintKind::Cap)
    } else {
        active[0]
    };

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
