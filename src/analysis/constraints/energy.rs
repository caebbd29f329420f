//! Object energy (docs/model.md section 5.1 item 3, eq. 15): E_obj = 1/2 f^T C_obj f <=
//! E_max. Its margin, its first crossing on a linear path (a quadratic in alpha), and
//! the programme's cone.

use nalgebra::DMatrix;

use super::roots::{AtStart, first_crossing};
use super::rows::{Cone, Family, Form, Row};

/// Eigenvalues of C_obj below this fraction of the largest are dropped from its factor.
const FACTOR_TOL: f64 = 1e-12;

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

/// The factor F (r x m, sqrt(m/N)) of a positive semi-definite compliance `c` (m x m,
/// m/N, the layout's components) with C = F^T F, from its eigen-decomposition, the
/// eigenvalues below [`FACTOR_TOL`] of the largest dropped; `None` when none is left
/// (C is zero: the object stores no energy).
pub(crate) fn factor(c: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let eig = c.clone().symmetric_eigen();
    let top = eig.eigenvalues.iter().copied().fold(0.0, f64::max);
    let keep: Vec<usize> = (0..c.nrows())
        .filter(|&k| top > 0.0 && eig.eigenvalues[k] > FACTOR_TOL * top)
        .collect();
    if keep.is_empty() {
        None
    } else {
        Some(DMatrix::from_fn(keep.len(), c.ncols(), |r, col| {
            eig.eigenvalues[keep[r]].sqrt() * eig.eigenvectors[(col, keep[r])]
        }))
    }
}

/// The programme's energy cone (docs/model.md section 6): (sqrt(2 E_max), F f) in the
/// second-order cone (sqrt(J)), `fac` the factor F of C_obj ([`factor`]), `e_max` in J.
pub(crate) fn rows(fac: &DMatrix<f64>, e_max: f64) -> Family {
    let forms: Vec<Form> = (0..fac.nrows())
        .map(|r| {
            Form::Sum(
                (0..fac.ncols())
                    .filter(|&k| fac[(r, k)] != 0.0)
                    .map(|k| (k, fac[(r, k)]))
                    .collect(),
            )
        })
        .collect();
    let mut cone = vec![Row::affine(cone_head(e_max), Vec::new())];
    cone.extend((0..forms.len()).map(Row::form));
    Family {
        forms,
        groups: vec![(Cone::SecondOrder, cone)],
    }
}
