//! Contact (docs/model.md section 5.1 item 2): each contact keeps pushing, f_z,i >= 0
//! (the finger does not let go). Its margin and its first crossing on a linear path.

use super::roots::{AtStart, first_crossing};

/// What the constraint is called in reports.
pub(crate) const LABEL: &str = "contact lost";

/// Margin f_z / f_scale (dimensionless) of the contact's components `f`.
#[inline]
pub(crate) fn margin(f: &[f64], f_scale: f64) -> f64 {
    f[2] / f_scale
}

/// The first alpha at which f0 + alpha f1 (the contact's components) stops pushing.
pub(crate) fn crossing(f0: &[f64], f1: &[f64], start: AtStart) -> f64 {
    first_crossing(0.0, -f1[2], -f0[2], start)
}
