//! The FE rod's stress limit (docs/model.md section 11.2): at each section where the
//! stress can peak (a contact's, O's from either side), the largest bending plus axial
//! stress stays below the rod's allowable stress. Its margin and its first crossing on
//! a linear path.

use super::super::Grasp;
use super::super::evaluate::Evaluation;
use super::roots::convex_root;
use nalgebra::{DVector, Isometry3};

/// What the constraint is called in reports.
pub(crate) const LABEL: &str = "object stress";

/// The FE rod of a grasp whose object has a stress limit.
pub(crate) fn stress_limited<'g>(grasp: &'g Grasp) -> Option<&'g crate::object::FeContacts> {
    match &grasp.object.kind {
        crate::object::ObjectKind::Fe(fe) if fe.rod.allowable_stress().is_finite() => Some(fe),
        _ => None,
    }
}

/// Margin 1 - sigma / sigma_allow of stress section `k` at the evaluated state.
pub(crate) fn margin(grasp: &Grasp, k: usize, ws: &Evaluation) -> f64 {
    match stress_limited(grasp) {
        Some(fe) => {
            let (s, _, _) = fe.stress_at(k, &grasp.object.x0_oc, &ws.frames, ws.f_c.as_slice());
            1.0 - s / fe.rod.allowable_stress()
        }
        None => f64::INFINITY,
    }
}

/// The first alpha in (0, `cap`] at which section `k`'s stress under f0 + alpha f1
/// (contact frames `frames`, frozen) reaches the allowable stress. The stress is convex
/// in alpha along the straight path (a norm of affine section forces): one crossing,
/// found by bisection.
pub(crate) fn crossing(
    grasp: &Grasp,
    k: usize,
    frames: &[Isometry3<f64>],
    f0: &DVector<f64>,
    f1: &DVector<f64>,
    cap: f64,
) -> f64 {
    let Some(fe) = stress_limited(grasp) else {
        return f64::INFINITY;
    };
    let allow = fe.rod.allowable_stress();
    let mut fa = f0.clone();
    let mut excess = |alpha: f64| {
        fa.copy_from(f0);
        fa.axpy(alpha, f1, 1.0);
        fe.stress_at(k, &grasp.object.x0_oc, frames, fa.as_slice())
            .0
            - allow
    };
    convex_root(&mut excess, cap)
}
