//! Joint limits and efforts (docs/model.md section 5.1 item 5): each joint variable of
//! the fingers in contact stays within its URDF limits, and its torque tau = J^T f
//! within its URDF effort. Their margins and first crossings on a linear path.

use super::roots::{AtStart, interval_crossing};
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
