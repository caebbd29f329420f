//! Linear mode in closed form (docs/model.md section 2): G, J, K frozen at the preloaded
//! state, f(alpha) = f_0 + alpha df_1 with df_1 = -K G^T K_O^-1 d_O, and every
//! constraint a linear or quadratic inequality in alpha.

use super::constraints::{Binding, ConstraintKind, Constraints};
use super::continuation::{AlphaMax, LimitState, forces_of, torsions_of, uncontrollable};
use super::evaluate::{
    Increment, State, Workspace, evaluate, object_bilinear, object_energy, residual, respond,
};
use super::{Direction, Grasp, Preloaded, Settings};
use crate::error::Result;

/// Smallest alpha > 0 at which a*alpha^2 + b*alpha + c, negative at 0, reaches 0
/// (infinite if never).
fn first_root(a: f64, b: f64, c: f64) -> f64 {
    let scale = a.abs().max(b.abs()).max(c.abs());
    if scale == 0.0 {
        return f64::INFINITY;
    }
    let (a, b, c) = (a / scale, b / scale, c / scale);
    if a.abs() < 1e-14 {
        return if b > 0.0 { -c / b } else { f64::INFINITY };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return f64::INFINITY;
    }
    // Numerically stable pair of roots.
    let qq = -0.5 * (b + b.signum() * disc.sqrt());
    let (r1, r2) = (qq / a, if qq != 0.0 { c / qq } else { f64::INFINITY });
    [r1, r2]
        .into_iter()
        .filter(|r| *r > 0.0)
        .fold(f64::INFINITY, f64::min)
}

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
        for (k, id) in cons.ids.iter().enumerate() {
            roots[k] = match id.kind {
                ConstraintKind::Contact => {
                    let o = lay.offset(id.contact.unwrap_or(0));
                    first_root(0.0, -d1.df_c[o + 2], -f0[o + 2])
                }
                // |t(alpha)|^2 = mu^2 f_z(alpha)^2 with t the cone vector of the
                // contact's model, linear in f: (f_x, f_y), or (f_x, f_y, m_n / e) for a
                // soft contact (docs/model.md sections 2.8, 11.3).
                ConstraintKind::Friction => {
                    let c = id.contact.unwrap_or(0);
                    let mu2 = grasp.mu[c] * grasp.mu[c];
                    let (r, model) = (lay.range(c), lay.model(c));
                    let (t0, _) = model.cone_tangent(&f0.as_slice()[r.clone()]);
                    let (t1, _) = model.cone_tangent(&d1.df_c.as_slice()[r.clone()]);
                    let (z0, z1) = (f0[r.start + 2], d1.df_c[r.start + 2]);
                    let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
                    let qa = dot(&t1, &t1) - mu2 * z1 * z1;
                    let qb = 2.0 * (dot(&t0, &t1) - mu2 * z0 * z1);
                    let qc = dot(&t0, &t0) - mu2 * z0 * z0;
                    // The cone is also left where the normal force changes sign.
                    let cone = first_root(qa, qb, qc.min(-0.0));
                    let zero = if grasp.mu[c] > 0.0 {
                        first_root(0.0, -z1, -z0)
                    } else {
                        f64::INFINITY
                    };
                    cone.min(zero)
                }
                // A rigid object stores no energy: an E_max on it never binds.
                ConstraintKind::Energy => match grasp.object.c_obj.as_ref() {
                    None => f64::INFINITY,
                    Some(_) => {
                        let qa = 0.5 * object_bilinear(grasp, &lay, &d1.df_c, &d1.df_c);
                        let qb = object_bilinear(grasp, &lay, &f0, &d1.df_c);
                        let qc = object_energy(grasp, ws) - grasp.object.e_max;
                        first_root(qa, qb, qc)
                    }
                },
                // The stress of a section is convex in alpha along the straight path
                // (a norm of affine section forces): one crossing, found by bisection.
                ConstraintKind::Stress => match super::constraints::stress_limited(grasp) {
                    None => f64::INFINITY,
                    Some(fe) => {
                        let sec = k - cons
                            .ids
                            .iter()
                            .position(|b| b.kind == ConstraintKind::Stress)
                            .unwrap_or(k);
                        let allow = fe.rod.allowable_stress();
                        let mut fa = f0.clone();
                        let mut excess = |alpha: f64| {
                            fa.copy_from(&f0);
                            fa.axpy(alpha, &d1.df_c, 1.0);
                            let x0 = &grasp.object.x0_oc;
                            fe.stress_at(sec, x0, &ws.frames, fa.as_slice()).0 - allow
                        };
                        convex_root(&mut excess, settings.alpha_cap)
                    }
                },
                ConstraintKind::Stability => f64::INFINITY,
                ConstraintKind::JointLimit => {
                    let jv = &grasp.hand.joints[id.joint.unwrap_or(0)];
                    let (qj, dqj) = (q0[id.joint.unwrap_or(0)], d1.dq[id.joint.unwrap_or(0)]);
                    first_root(0.0, dqj, qj - jv.upper).min(first_root(0.0, -dqj, jv.lower - qj))
                }
                ConstraintKind::Effort => {
                    let jj = id.joint.unwrap_or(0);
                    let e = grasp.hand.joints[jj].effort;
                    first_root(0.0, tau1[jj], tau0[jj] - e).min(first_root(
                        0.0,
                        -tau1[jj],
                        -tau0[jj] - e,
                    ))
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

/// The root in (0, cap] of a convex `g` with g(0) < 0 (infinite if g(cap) <= 0), by
/// bisection to the last bit.
fn convex_root(g: &mut dyn FnMut(f64) -> f64, cap: f64) -> f64 {
    if g(cap) <= 0.0 {
        return f64::INFINITY;
    }
    let (mut lo, mut hi) = (0.0, cap);
    for _ in 0..2000 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if g(mid) <= 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::first_root;

    #[test]
    fn roots_of_simple_quadratics() {
        // (x - 2)(x + 1) = x^2 - x - 2: negative at 0, first positive root 2.
        assert!((first_root(1.0, -1.0, -2.0) - 2.0).abs() < 1e-15);
        // -(x - 1)(x - 3) = -x^2 + 4x - 3: first root 1.
        assert!((first_root(-1.0, 4.0, -3.0) - 1.0).abs() < 1e-15);
        // Linear 2x - 4.
        assert!((first_root(0.0, 2.0, -4.0) - 2.0).abs() < 1e-15);
        // Never reaches zero.
        assert!(first_root(-1.0, 0.0, -1.0).is_infinite());
    }
}
