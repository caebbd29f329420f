//! Contact (docs/model.md section 5.1 item 2): each contact keeps pushing, f_z,i >= 0
//! (the finger does not let go). Its margin, its first crossing on a linear path, and
//! the programme's rows.

use super::roots::{AtStart, first_crossing};
use super::rows::{Cone, Family, Form, Row};
use crate::contact::ContactLayout;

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

/// The programme's contact rows (docs/model.md section 6): f_z,i - floor >= 0 (N) for
/// each contact i of `layout`, in one nonnegative cone. With mu_i > 0 and no floor the
/// friction cone implies the row (mu_i f_z,i >= |t_i| >= 0), so it is left out.
/// `floor` (N, >= 0) is the programme's `min_push` on the internal force, 0 along a
/// direction.
pub(crate) fn rows(layout: &ContactLayout, mu: &[f64], floor: f64) -> Family {
    let kept: Vec<usize> = (0..layout.n())
        .filter(|&i| floor > 0.0 || mu[i] <= 0.0)
        .collect();
    Family {
        forms: kept
            .iter()
            .map(|&i| Form::Component(layout.offset(i) + 2, 1.0))
            .collect(),
        groups: vec![(
            Cone::Nonnegative,
            (0..kept.len())
                .map(|k| Row::affine(-floor, vec![(k, 1.0)]))
                .collect(),
        )],
    }
}

/// The programme's ceiling on the internal normal forces (its `max_push` option, not a
/// constraint of docs/model.md section 5): cap - f_z,i >= 0 (N) for every contact, in
/// one nonnegative cone.
pub(crate) fn ceiling_rows(layout: &ContactLayout, cap: f64) -> Family {
    Family {
        forms: (0..layout.n())
            .map(|i| Form::Component(layout.offset(i) + 2, -1.0))
            .collect(),
        groups: vec![(
            Cone::Nonnegative,
            (0..layout.n())
                .map(|k| Row::affine(cap, vec![(k, 1.0)]))
                .collect(),
        )],
    }
}
