//! Object energy (docs/model.md section 5.1 item 3, eq. 15): E_obj = 1/2 f^T C_obj f <=
//! E_max. Its margin, its first crossing on a linear path (a quadratic in alpha), and
//! the programme's cone.

use super::roots::{AtStart, first_crossing};

/// What the constraint is called in reports.
pub(crate) const LABEL: &str = "object energy";

/// Margin 1 - E_obj / E_max (dimensionless), energies in J.
#[inline]
pub(crate) fn margin(energy: f64, e_max: f64) -> f64 {
    1.0 - energy / e_max
}

/// The first alpha at which E(alpha) = e0 + alpha e01 + alpha^2 e11 / 2 reaches
/// `e_max` (J), with e0 = 1/2 f0^T C f0, e01 = f0^T C f1, e11 = f1^T C f1.
pub(crate) fn crossing(e0: f64, e01: f64, e11: f64, e_max: f64, start: AtStart) -> f64 {
    first_crossing(0.5 * e11, e01, e0 - e_max, start)
}

/// The programme's cone: (sqrt(2 E_max), F f) in the second-order cone, with
/// C_obj = F^T F, is E_obj <= E_max; this is its first entry (sqrt(J)).
#[inline]
pub(crate) fn cone_head(e_max: f64) -> f64 {
    (2.0 * e_max).sqrt()
}
