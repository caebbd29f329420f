//! The 3-D beam element: stiffness (F1), interpolation (F2) and the contact arm (F3) of docs/model.md section 11.2.

use nalgebra::{Matrix3, SMatrix, Vector3};

use super::{RodMaterial, SectionProperties};

/// The 12 x 12 stiffness of one Euler-Bernoulli element of length `l` (m) along x,
/// degrees of freedom (u_x, u_y, u_z, theta_x, theta_y, theta_z) at each end
/// (docs/model.md section 11.2, (F1)).
pub fn element_stiffness(
    sec: &SectionProperties,
    mat: &RodMaterial,
    l: f64,
) -> SMatrix<f64, 12, 12> {
    element_stiffness_shear(sec, mat, l, 0.0, 0.0)
}

/// The shear parameters (phi_y, phi_z) of a Timoshenko element of length `l` (m):
/// phi = 12 E I / (k G A l^2) for bending in the x-z plane (I_y) and in the x-y plane
/// (I_z), with the shear coefficient `k` (docs/model.md section 11.2, "Shear").
pub fn shear_parameters(sec: &SectionProperties, mat: &RodMaterial, l: f64, k: f64) -> (f64, f64) {
    let kga = k * mat.shear_modulus * sec.area * l * l;
    (
        12.0 * mat.young_modulus * sec.i_y / kga,
        12.0 * mat.young_modulus * sec.i_z / kga,
    )
}

/// The 12 x 12 stiffness of one Timoshenko element of length `l` (m) with shear
/// parameters `phi_y` (x-z plane) and `phi_z` (x-y plane) from [`shear_parameters`]
/// (docs/model.md section 11.2, (F1s)); `phi = 0` is the Euler-Bernoulli element of
/// [`element_stiffness`]. The element is exact for end loads (constant shear, linear
/// moment), so point loads at nodes are still solved exactly.
pub fn element_stiffness_shear(
    sec: &SectionProperties,
    mat: &RodMaterial,
    l: f64,
    phi_y: f64,
    phi_z: f64,
) -> SMatrix<f64, 12, 12> {
    let mut k = SMatrix::<f64, 12, 12>::zeros();
    let ea = mat.young_modulus * sec.area / l;
    let gj = mat.shear_modulus * sec.j / l;
    let mut put = |a: usize, b: usize, v: f64| {
        k[(a, b)] += v;
        if a != b {
            k[(b, a)] += v;
        }
    };
    // Axial and torsion: two-node bars.
    for (d, s) in [(0, ea), (3, gj)] {
        put(d, d, s);
        put(d + 6, d + 6, s);
        put(d, d + 6, -s);
    }
    // Bending: (v, theta_z) with E I_z, theta_z = v' (without shear); (w, theta_y) with
    // E I_y, theta_y = -w' (the sign flips the coupling terms).
    for (t, r, ei, sgn, phi) in [
        (1, 5, mat.young_modulus * sec.i_z, 1.0, phi_z),
        (2, 4, mat.young_modulus * sec.i_y, -1.0, phi_y),
    ] {
        let c = ei / ((1.0 + phi) * l * l * l);
        let (t1, r1, t2, r2) = (t, r, t + 6, r + 6);
        put(t1, t1, 12.0 * c);
        put(t2, t2, 12.0 * c);
        put(t1, t2, -12.0 * c);
        put(r1, r1, (4.0 + phi) * l * l * c);
        put(r2, r2, (4.0 + phi) * l * l * c);
        put(r1, r2, (2.0 - phi) * l * l * c);
        put(t1, r1, sgn * 6.0 * l * c);
        put(t1, r2, sgn * 6.0 * l * c);
        put(t2, r1, -sgn * 6.0 * l * c);
        put(t2, r2, -sgn * 6.0 * l * c);
    }
    k
}

/// Interpolation at fraction `xi` in [0, 1] of an element of length `l`: the 6 x 12
/// matrix mapping the element's nodal degrees of freedom to (u, theta) at that axis
/// point (linear for u_x and theta_x, cubic Hermite for the deflections, their
/// derivatives for the bending rotations).
pub fn element_interpolation(xi: f64, l: f64) -> SMatrix<f64, 6, 12> {
    let mut n = SMatrix::<f64, 6, 12>::zeros();
    let (x2, x3) = (xi * xi, xi * xi * xi);
    let h = [
        1.0 - 3.0 * x2 + 2.0 * x3,
        l * (xi - 2.0 * x2 + x3),
        3.0 * x2 - 2.0 * x3,
        l * (x3 - x2),
    ];
    let dh = [
        (6.0 * x2 - 6.0 * xi) / l,
        1.0 - 4.0 * xi + 3.0 * x2,
        (6.0 * xi - 6.0 * x2) / l,
        3.0 * x2 - 2.0 * xi,
    ];
    for d in [0, 3] {
        n[(d, d)] = 1.0 - xi;
        n[(d, d + 6)] = xi;
    }
    // v = h0 v1 + h1 tz1 + h2 v2 + h3 tz2, theta_z = v'.
    for (row, f) in [(1, &h), (5, &dh)] {
        n[(row, 1)] = f[0];
        n[(row, 5)] = f[1];
        n[(row, 7)] = f[2];
        n[(row, 11)] = f[3];
    }
    // w = h0 w1 - h1 ty1 + h2 w2 - h3 ty2, theta_y = -w'.
    for (row, f, s) in [(2, &h, 1.0), (4, &dh, -1.0)] {
        n[(row, 2)] = s * f[0];
        n[(row, 4)] = -s * f[1];
        n[(row, 8)] = s * f[2];
        n[(row, 10)] = -s * f[3];
    }
    n
}

/// The rigid arm of a surface point: A = [I, -[r]x] (3 x 6), so that the point moves by
/// A (u; theta) = u + theta x r and a force F there loads the axis point with
/// A^T F = (F; r x F).
pub(super) fn arm(r: &Vector3<f64>) -> SMatrix<f64, 3, 6> {
    let mut a = SMatrix::<f64, 3, 6>::zeros();
    a.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&Matrix3::identity());
    a.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&(-r.cross_matrix()));
    a
}
