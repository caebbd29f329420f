//! Joint limits and efforts (docs/model.md section 5.1 item 5): each joint variable of
//! the fingers in contact stays within its URDF limits, and its torque tau = J^T f
//! within its URDF effort. Their margins, first crossings on a linear path, and the
//! programme's effort rows.

use nalgebra::{DMatrix, DVector};

use super::super::Grasp;
use super::roots::{AtStart, interval_crossing};
use super::rows::{Cone, Family, Form, Row};
use crate::hand::JointVar as Joint;

/// What the joint-limit constraint is called in reports.
pub(crate) const LIMIT_LABEL: &str = "joint limit";
/// What the effort constraint is called in reports.
pub(crate) const EFFORT_LABEL: &str = "joint effort";

/// Margin min(q - lower, upper - q) over the range (1 rad or m for a one-sided limit):
/// dimensionless.
#[inline]
pub(crate) fn limit_margin(jv: &Joint, q: f64) -> f64 {
    let span = if jv.lower.is_finite() && jv.upper.is_finite() {
        (jv.upper - jv.lower).max(1e-9)
    } else {
        1.0
    };
    ((q - jv.lower).min(jv.upper - q)) / span
}

/// The first alpha at which q0 + alpha dq reaches `lower` or `upper` (rad or m).
#[inline]
pub(crate) fn limit_crossing(q0: f64, dq: f64, lower: f64, upper: f64, start: AtStart) -> f64 {
    interval_crossing(q0, dq, lower, upper, start)
}

/// Margin 1 - |tau| / effort (dimensionless).
#[inline]
pub(crate) fn effort_margin(tau: f64, effort: f64) -> f64 {
    1.0 - tau.abs() / effort
}

/// The first alpha at which |tau0 + alpha tau1| reaches `effort` (N m or N).
#[inline]
pub(crate) fn effort_crossing(tau0: f64, tau1: f64, effort: f64, start: AtStart) -> f64 {
    interval_crossing(tau0, tau1, -effort, effort, start)
}

/// A joint limit that applies: (joint variable k, lower, upper) (rad or m; one side
/// may be infinite).
pub(crate) type Limit = (usize, f64, f64);
/// An effort that applies: (joint variable k, effort) (N m or N).
pub(crate) type Effort = (usize, f64);

/// The joint variables the constraints of a grasp cover, those of the fingers in
/// contact, in increasing order: (k, lower, upper) for those with a finite limit (rad
/// or m), and (k, effort) for those with a finite effort (N m or N).
pub(crate) fn constrained(grasp: &Grasp) -> (Vec<Limit>, Vec<Effort>) {
    let joints = &grasp.hand.joints;
    let mut used = vec![false; joints.len()];
    for &k in &grasp.fingers {
        for jt in &grasp.hand.fingers[k].joints {
            used[jt.var] = true;
        }
    }
    let limits = (0..joints.len())
        .filter(|&k| used[k] && (joints[k].lower.is_finite() || joints[k].upper.is_finite()))
        .map(|k| (k, joints[k].lower, joints[k].upper))
        .collect();
    let efforts = (0..joints.len())
        .filter(|&k| used[k] && joints[k].effort.is_finite())
        .map(|k| (k, joints[k].effort))
        .collect();
    (limits, efforts)
}

/// Joint `k`'s deflection rate dq_k (rad or m per unit alpha) under contact-force
/// rate `df` (the layout's components, N per unit alpha), read as zero when the joint
/// does not carry the load: |J_k . df| <= 1e-12 |J_k| |df| (round-off), J_k column k of
/// J (m x n_q, contact frames). So a joint on the bound with a deflection at round-off
/// level bounds neither alpha nor the programme's recession cone.
pub(crate) fn carried_rate(j: &DMatrix<f64>, k: usize, df: &DVector<f64>, dq_k: f64) -> f64 {
    let col = j.column(k);
    if col.dot(df).abs() <= 1e-12 * col.norm() * df.norm() {
        0.0
    } else {
        dq_k
    }
}

/// The programme's effort rows (docs/model.md section 6): effort_k - (J^T f)_k >= 0 and
/// effort_k + (J^T f)_k >= 0 (N m or N) for each (k, effort_k) of `efforts`, J the
/// m x n_q Jacobian (contact frames), in one nonnegative cone.
pub(crate) fn effort_rows(j: &DMatrix<f64>, efforts: &[(usize, f64)]) -> Family {
    let forms = efforts
        .iter()
        .map(|&(k, _)| {
            Form::Sum(
                (0..j.nrows())
                    .filter(|&r| j[(r, k)] != 0.0)
                    .map(|r| (r, j[(r, k)]))
                    .collect(),
            )
        })
        .collect();
    let rows = efforts
        .iter()
        .enumerate()
        .flat_map(|(t, &(_, e))| {
            [
                Row::affine(e, vec![(t, -1.0)]),
                Row::affine(e, vec![(t, 1.0)]),
            ]
        })
        .collect();
    Family {
        forms,
        groups: vec![(Cone::Nonnegative, rows)],
    }
}
