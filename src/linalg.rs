//! Small dense kernels that work in place on preallocated storage.
//!
//! The matrices of a grasp are tiny (3n x 3n with n a handful of contacts, and 6 x 6);
//! these routines factor and solve them without allocating, which nalgebra's owning
//! decompositions and faer's general solvers cannot promise for views.

use nalgebra::{DMatrixViewMut, DVectorViewMut, Dim, Matrix, RawStorageMut};

/// Cholesky factorisation A = L L^T in place (the lower triangle receives L; the strict
/// upper triangle is left untouched). Returns false if A is not numerically symmetric
/// positive definite (a pivot <= `rel_tol` times the largest diagonal entry).
pub fn cholesky_in_place<R: Dim, C: Dim, S: RawStorageMut<f64, R, C>>(
    a: &mut Matrix<f64, R, C, S>,
    rel_tol: f64,
) -> bool {
    let n = a.nrows();
    let scale = (0..n).map(|i| a[(i, i)].abs()).fold(0.0, f64::max);
    if !(scale.is_finite() && scale > 0.0) {
        return false;
    }
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= a[(j, k)] * a[(j, k)];
        }
        // A NaN pivot counts as not positive definite.
        if d.partial_cmp(&(rel_tol * scale)) != Some(std::cmp::Ordering::Greater) {
            return false;
        }
        let d = d.sqrt();
        a[(j, j)] = d;
        for i in j + 1..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s / d;
        }
    }
    true
}

/// Solve L L^T x = b in place (b receives x), L from [`cholesky_in_place`].
pub fn cholesky_solve_in_place<
    R: Dim,
    C: Dim,
    S: RawStorageMut<f64, R, C>,
    R2: Dim,
    S2: RawStorageMut<f64, R2>,
>(
    l: &Matrix<f64, R, C, S>,
    b: &mut Matrix<f64, R2, nalgebra::U1, S2>,
) {
    let n = l.nrows();
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[(k, i)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}

/// Factor and solve in one call on views; false if A is not positive definite.
pub fn spd_solve_view(
    a: &mut DMatrixViewMut<f64>,
    b: &mut DVectorViewMut<f64>,
    rel_tol: f64,
) -> bool {
    if !cholesky_in_place(a, rel_tol) {
        return false;
    }
    cholesky_solve_in_place(a, b);
    true
}
