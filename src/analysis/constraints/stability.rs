//! Stability (docs/model.md section 5.1 item 4): the object's stiffness K_O (6 x 6, on
//! range(G)) stays positive definite. Its margin, made dimensionless and independent of
//! units: K_O's rows and columns mix N/m (translations) with N m/rad (rotations), so a
//! pivot compared with K_O's largest diagonal entry measured the ratio of a torsional to
//! a translational stiffness (1e-5 on a soft-pad gripper, "active" against any threshold
//! of the path) rather than closeness to singularity. The margin is taken on the
//! symmetrically normalised matrix D^-1/2 K_O D^-1/2, D = diag(K_O), whose diagonal is 1
//! whatever the units.

/// What the constraint is called in reports.
pub(crate) const LABEL: &str = "unstable";

/// Stability measure below which K_O counts as singular.
pub(crate) const FLOOR: f64 = 1e-10;
/// det M (= det K_T / det K_O, 1 at zero load) below which the tangent stiffness under
/// the load counts as singular. det M falls to zero linearly or faster there, so
/// alpha_max is within about 1e-8 (relative, times the path's slope) of that point,
/// well inside alpha_tolerance.
pub(crate) const PATH_DET_FLOOR: f64 = 1e-8;

/// Margin of the evaluated state: sigma - [`FLOOR`] (K_O positive definite on range(G))
/// and, once M is built at this state (`path_det` not NaN; the continuation builds it
/// before the margins), det M - [`PATH_DET_FLOOR`]: the tangent stiffness under the
/// dead load has not turned singular (docs/model.md section 5.1 item 4). Without the
/// second, a path runs on towards that point at ever smaller steps, or past it onto
/// the unstable branch, until the step limit.
#[inline]
pub(crate) fn margin(sigma: f64, path_det: f64) -> f64 {
    let k = sigma - FLOOR;
    if path_det.is_nan() {
        k
    } else {
        k.min(path_det - PATH_DET_FLOOR)
    }
}

/// The stability measure sigma of a positive definite K (6 x 6) from its Cholesky
/// factor `l` (lower triangle read, K = L L^T): the smallest squared pivot of the
/// normalised matrix D^-1/2 K D^-1/2, min_i L_ii^2 / K_ii, since the Cholesky factor of
/// D^-1/2 K D^-1/2 is D^-1/2 L. Dimensionless, in (0, 1], unchanged by a change of
/// units (or any positive scaling) of K's coordinates, at least the smallest eigenvalue
/// of the normalised matrix (each squared pivot is the leading entry's Schur
/// complement, which is no smaller than that eigenvalue), and 0 only when K is
/// singular. No allocation.
#[inline]
pub(crate) fn measure(k: &nalgebra::Matrix6<f64>, l: &nalgebra::Matrix6<f64>) -> f64 {
    (0..6)
        .map(|i| l[(i, i)] * l[(i, i)] / k[(i, i)])
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Cholesky, Matrix6, SymmetricEigen, Vector6};

    fn sigma(k: &Matrix6<f64>) -> f64 {
        let ch = Cholesky::new(*k).expect("positive definite");
        measure(k, &ch.l())
    }

    /// A stiffness with translational entries of 1e5 N/m and rotational ones of 4 N
    /// m/rad, coupled: well conditioned once normalised, although its entries span five
    /// decades.
    fn gripper() -> Matrix6<f64> {
        let d = Vector6::<f64>::new(1e5, 2e5, 1.5e5, 4.0, 6.0, 5.0);
        let mut k = Matrix6::from_diagonal(&d);
        // A coupling of 30 % of the geometric mean between x and the rotation about y.
        let c = 0.3 * (d[0] * d[4]).sqrt();
        k[(0, 4)] = c;
        k[(4, 0)] = c;
        k
    }

    #[test]
    fn a_well_conditioned_stiffness_is_far_from_the_floor_whatever_its_units() {
        let k = gripper();
        let s = sigma(&k);
        // Independent: the smallest eigenvalue of the normalised matrix is 1 - 0.3.
        let dn = Matrix6::from_diagonal(&k.diagonal().map(|v| 1.0 / v.sqrt()));
        let eig = SymmetricEigen::new(dn * k * dn);
        let lmin = eig.eigenvalues.min();
        assert!((lmin - 0.7).abs() < 1e-12, "{lmin}");
        assert!(s >= lmin - 1e-12 && s <= 1.0, "{s} against {lmin}");
        assert!(s > 0.5, "{s}");
        // Rotations in mrad instead of rad (rows and columns scaled by 1e-3): the
        // measure does not move.
        let u = Matrix6::from_diagonal(&Vector6::new(1.0, 1.0, 1.0, 1e-3, 1e-3, 1e-3));
        let s_mrad = sigma(&(u * k * u));
        assert!((s_mrad - s).abs() < 1e-12 * s, "{s_mrad} vs {s}");
        // The old measure (pivot over the largest diagonal entry) read this matrix as
        // nearly singular: 4e-5 of the normalised one.
        let ch = Cholesky::new(k).unwrap();
        let l = ch.l();
        let old = (0..6)
            .map(|i| l[(i, i)] * l[(i, i)])
            .fold(f64::INFINITY, f64::min)
            / k.diagonal().max();
        assert!(old < 1e-4, "{old}");
    }

    #[test]
    fn a_stiffness_that_loses_a_direction_crosses_the_floor() {
        // Two rotational directions that become parallel: x and y rotations coupled by
        // (1 - eps), the normalised matrix has eigenvalue eps along their difference.
        for (eps, binds) in [(1e-3, false), (1e-12, true)] {
            let mut k = Matrix6::from_diagonal(&Vector6::new(1e5, 1e5, 1e5, 4.0, 4.0, 4.0));
            k[(3, 4)] = 4.0 * (1.0 - eps);
            k[(4, 3)] = k[(3, 4)];
            let s = sigma(&k);
            // The measure is the Schur complement 1 - (1 - eps)^2 = eps (2 - eps).
            let want = eps * (2.0 - eps);
            assert!((s - want).abs() < 1e-3 * want, "{s} vs {want}");
            assert_eq!(margin(s, f64::NAN) < 0.0, binds, "eps {eps}: sigma {s}");
        }
    }
}
