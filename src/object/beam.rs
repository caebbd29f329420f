//! The Euler-Bernoulli beam of the paper (docs/model.md section 3): local compliances of
//! eq. 22 and frame rotations from the slope of the deflection line.
//!
//! The beam's axis is O's x. Three contacts: two supports on one side (C_2 at x_2 <
//! x_3, C_3) and the load C_1 on the opposite side at x_2 < x_1 < x_3. The deflection
//! axis e_d is the supports' inward normal (perpendicular to the axis); the load
//! pushes along -e_d. Deflections are measured from the chord through C_2 and C_3.
//!
//! The printed eq. 19 of the paper has sign errors; this module integrates the
//! simply supported beam directly (Macaulay brackets), which agrees with eq. 22 and
//! with the textbook deflection F a^2 b^2 / (3 E J_z L) under a single load.

use nalgebra::{Isometry3, Quaternion, Unit, UnitQuaternion, Vector3};

use crate::error::{LayoutError, ObjectError};

/// Second moment of area of a solid circular section of diameter `d` (m): pi d^4 / 64 (m^4).
pub fn circle_second_moment(d: f64) -> f64 {
    std::f64::consts::PI * d.powi(4) / 64.0
}

/// Deflection line of a free beam in equilibrium under point forces, relative to the
/// chord through two support points.
///
/// `loads` are (position along the axis (m), force along e_d (N)); together with the
/// two support reactions, which are found from statics, they must be the only
/// transverse forces. Returns the deflection v(x) (m, along e_d) and slope v'(x) at `x`,
/// with v(x_2) = v(x_3) = 0 (E J_z v'' = M, M from Macaulay brackets).
pub fn deflection(e_jz: f64, x2: f64, x3: f64, loads: &[(f64, f64)], x: f64) -> (f64, f64) {
    let l = x3 - x2;
    // Reactions from force and moment balance about x_2.
    let (mut sum_f, mut sum_m) = (0.0, 0.0);
    for &(s, p) in loads {
        sum_f += p;
        sum_m += p * (s - x2);
    }
    let r3 = -sum_m / l;
    let r2 = -sum_f - r3;
    // E J v''(u) = sum over the forces left of u of F (u - s), every F signed along
    // e_d (a load along +e_d between the supports, whose reactions act along -e_d, bends
    // the beam towards +e_d). Twice integrated: E J v = sum F <u-s>^3/6 + A u + B.
    let bracket3 = |u: f64, s: f64| if u > s { (u - s).powi(3) / 6.0 } else { 0.0 };
    let bracket2 = |u: f64, s: f64| if u > s { (u - s).powi(2) / 2.0 } else { 0.0 };
    let forces = loads.iter().copied().chain([(x2, r2), (x3, r3)]);
    let m3 = |u: f64| forces.clone().map(|(s, p)| p * bracket3(u, s)).sum::<f64>();
    // A and B from v(x_2) = v(x_3) = 0. Forces left of x_2 (overhangs) are covered: the
    // brackets start at each force, and the reactions close the balance.
    let (v2, v3) = (m3(x2), m3(x3));
    let a = -(v3 - v2) / l;
    let b = -v2 - a * x2;
    let v = (m3(x) + a * x + b) / e_jz;
    let dv = (forces.clone().map(|(s, p)| p * bracket2(x, s)).sum::<f64>() + a) / e_jz;
    (v, dv)
}

/// Which contact plays which role in the beam layout.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamLayout {
    /// Index of the load contact C_1 (opposite side, between the supports).
    pub load: usize,
    /// Indices of the supports C_2 (smaller x) and C_3.
    pub supports: [usize; 2],
    /// Axial positions x_1, x_2, x_3 (m, in O).
    pub x: [f64; 3],
    /// Deflection axis e_d in O: the supports' inward normal.
    pub e_d: Unit<Vector3<f64>>,
}

/// A beam object: stiffness data and its three-contact layout.
#[derive(Debug, Clone)]
pub struct Beam {
    /// Young modulus E (Pa).
    pub young_modulus: f64,
    /// Second moment of area J_z (m^4).
    pub j_z: f64,
    /// The two-against-one layout of its contacts.
    pub layout: BeamLayout,
    /// Local compliance along each contact's normal, k_i^-1 of eq. 22, indexed by
    /// contact (m/N).
    pub k_inv: [f64; 3],
    /// Slope v'(x_i) per newton of load push f_1z (indexed by contact, 1/N): the beam is
    /// linear, so slopes superpose.
    pub slope_per_push: [f64; 3],
    /// Slope v'(x_i) per newton of external force along e_d at O's origin (1/N).
    pub slope_per_external: [f64; 3],
    /// e_a = e_x x e_d, the axis the contact frames turn about.
    pub e_a: Unit<Vector3<f64>>,
}

/// Why a contact layout is not one the beam model covers.
pub fn classify_layout(x0_oc: &[Isometry3<f64>]) -> Result<BeamLayout, LayoutError> {
    if x0_oc.len() != 3 {
        return Err(LayoutError::ContactCount { got: x0_oc.len() });
    }
    let n: Vec<Vector3<f64>> = x0_oc.iter().map(|x| x.rotation * Vector3::z()).collect();
    for (i, ni) in n.iter().enumerate() {
        if ni.x.abs() > 1e-9 {
            return Err(LayoutError::NormalAlongAxis { contact: i });
        }
    }
    // The load is the contact whose normal opposes the other two.
    let load = (0..3)
        .find(|&i| {
            let (a, b) = ((i + 1) % 3, (i + 2) % 3);
            n[a].dot(&n[b]) > 1.0 - 1e-9 && n[i].dot(&n[a]) < -1.0 + 1e-9
        })
        .ok_or(LayoutError::NotTwoAgainstOne)?;
    let (mut s2, mut s3) = ((load + 1) % 3, (load + 2) % 3);
    let xs = |i: usize| x0_oc[i].translation.vector.x;
    if xs(s2) > xs(s3) {
        std::mem::swap(&mut s2, &mut s3);
    }
    let (x1, x2, x3) = (xs(load), xs(s2), xs(s3));
    if !(x2 < x1 && x1 < x3) {
        return Err(LayoutError::LoadNotBetween {
            x_load: x1,
            x_supports: [x2, x3],
        });
    }
    Ok(BeamLayout {
        load,
        supports: [s2, s3],
        x: [x1, x2, x3],
        e_d: Unit::new_normalize(n[s2]),
    })
}

impl Beam {
    /// A beam of Young modulus `young_modulus` (Pa) and second moment of area `j_z`
    /// (m^4) on the contacts `x0_oc` (undeformed frames in O).
    /// Errors: a layout the model does not cover, or compliances that are not finite
    /// (E J_z too small; [`ObjectError::BendingStiffness`]).
    pub fn new(
        young_modulus: f64,
        j_z: f64,
        x0_oc: &[Isometry3<f64>],
    ) -> Result<Self, ObjectError> {
        let layout = classify_layout(x0_oc)?;
        let [x1, x2, x3] = layout.x;
        let (a, l) = (x1 - x2, x3 - x2);
        let ej = young_modulus * j_z;
        let mut k_inv = [0.0; 3];
        // eq. 22 with b + c = L - a.
        k_inv[layout.load] = a * a * (l - a) * (l - a) / (6.0 * l * ej);
        k_inv[layout.supports[0]] = a * a * (l - a) / (6.0 * ej);
        k_inv[layout.supports[1]] = a * (l - a) * (l - a) / (6.0 * ej);
        let mut slope_per_push = [0.0; 3];
        let mut slope_per_external = [0.0; 3];
        for (c, x) in [
            (layout.load, x1),
            (layout.supports[0], x2),
            (layout.supports[1], x3),
        ] {
            // The push acts against e_d at x_1; the external force along e_d at O's origin.
            slope_per_push[c] = deflection(ej, x2, x3, &[(x1, -1.0)], x).1;
            slope_per_external[c] = deflection(ej, x2, x3, &[(0.0, 1.0)], x).1;
        }
        // A product E J_z that underflows (or is subnormal) makes the compliances
        // infinite: refuse it here rather than let a non-finite C_obj through.
        if k_inv
            .iter()
            .chain(&slope_per_push)
            .chain(&slope_per_external)
            .any(|v| !v.is_finite())
        {
            return Err(ObjectError::BendingStiffness { young_modulus, j_z });
        }
        let e_a = Unit::new_normalize(Vector3::x().cross(&layout.e_d));
        Ok(Beam {
            young_modulus,
            j_z,
            layout,
            k_inv,
            slope_per_push,
            slope_per_external,
            e_a,
        })
    }

    /// Slope angle atan v'(x_i) at each contact (indexed by contact), for a load push
    /// `f1z` (N, along the load contact's inward normal, i.e. -e_d) and an external force
    /// component `w_d` (N, along e_d) at O's origin.
    pub fn slope_angles(&self, f1z: f64, w_d: f64) -> [f64; 3] {
        let mut out = [0.0; 3];
        for (c, o) in out.iter_mut().enumerate() {
            *o = self.slope(c, f1z, w_d).atan();
        }
        out
    }

    /// Slope v'(x_c) at contact `c` (see [`Beam::slope_angles`]).
    #[inline]
    fn slope(&self, c: usize, f1z: f64, w_d: f64) -> f64 {
        self.slope_per_push[c] * f1z + self.slope_per_external[c] * w_d
    }

    /// Deformed contact frames from the current contact forces as vectors in O
    /// (`f_o`, N) and the external force in O (`w_f_o`, N): each frame's origin moves
    /// along its undeformed inward normal by k_i^-1 f_iz and the frame rotates about
    /// e_x x e_d by atan v'(x_i). The normal components f_iz depend on the frames they
    /// define; all of them follow from the load's push f_1z, which is the root of the
    /// scalar equation z_1(theta_1(f_1z)) . F_1 = f_1z, solved by Newton's method
    /// (the plain fixed point contracts slowly on soft beams, and this runs at every
    /// state of a path).
    ///
    /// The rotations need no trigonometry: with theta = atan v, cos theta =
    /// 1 / sqrt(1 + v^2), sin theta = v cos theta, and the half-angle quaternion is
    /// (cos theta/2, e_a sin theta / (2 cos theta/2)), exact for |theta| < pi/2.
    pub fn deformed_frames(
        &self,
        x0_oc: &[Isometry3<f64>],
        f_o: &[Vector3<f64>],
        w_f_o: &Vector3<f64>,
        out: &mut [Isometry3<f64>],
    ) {
        let e_a = self.e_a.into_inner();
        let ld = self.layout.load;
        let w_d = w_f_o.dot(&self.layout.e_d);
        let f1 = f_o[ld];
        // z_1(theta) = cos(theta) z0 + sin(theta) (e_a x z0) + (1 - cos(theta)) (e_a . z0) e_a
        // (Rodrigues), dotted with F_1: three fixed projections.
        let z0 = x0_oc[ld].rotation * Vector3::z();
        let (pz, px, pa) = (
            z0.dot(&f1),
            e_a.cross(&z0).dot(&f1),
            e_a.dot(&z0) * e_a.dot(&f1),
        );
        let (sp, se) = (self.slope_per_push[ld], self.slope_per_external[ld]);
        // Start from the undeformed frame's push, as the beam is first loaded.
        let mut f1z = pz;
        for _ in 0..50 {
            let v = sp * f1z + se * w_d;
            let c = 1.0 / (1.0 + v * v).sqrt();
            let s = v * c;
            let r = c * pz + s * px + (1.0 - c) * pa - f1z;
            // d r / d f1z = (dz_1/dtheta . F_1) dtheta/df1z - 1, dtheta/df1z = sp c^2.
            let dr = (-s * pz + c * px + s * pa) * sp * c * c - 1.0;
            let step = r / dr;
            if !step.is_finite() {
                break;
            }
            f1z -= step;
            if step.abs() <= 1e-15 * f1z.abs() {
                break;
            }
        }
        for i in 0..3 {
            let v = self.slope(i, f1z, w_d);
            let c = 1.0 / (1.0 + v * v).sqrt();
            let ch = (0.5 * (1.0 + c)).sqrt();
            let sh = v * c / (2.0 * ch);
            let turn = UnitQuaternion::new_unchecked(Quaternion::new(
                ch,
                e_a.x * sh,
                e_a.y * sh,
                e_a.z * sh,
            ));
            let r = turn * x0_oc[i].rotation;
            let fz = (r * Vector3::z()).dot(&f_o[i]);
            let z0 = x0_oc[i].rotation * Vector3::z();
            let p = x0_oc[i].translation.vector + z0 * (self.k_inv[i] * fz);
            out[i] = Isometry3::from_parts(p.into(), r);
        }
    }
}

impl Beam {
    /// Directional derivative of the contact points of [`Beam::deformed_frames`] (the
    /// change of p_OCi, m, in O, for changes of the contact forces and the external
    /// force), its part that depends on the state alone: forces `f_o`, `w_f_o` whose
    /// deformed frames are `frames`. Computed once for the several directions the
    /// tangent applies it to (six per state) by [`Beam::apply_points_jvp`].
    ///
    /// p_i = p0_i + z0_i k_i^-1 f_iz with f_iz = z_i . F_i; z_i turns by
    /// theta_i = atan(v'_i), v'_i linear in the load push f_1z and the external force, and
    /// f_1z depends on its own frame (the fixed point, linearised).
    pub fn points_jvp_at(
        &self,
        x0_oc: &[Isometry3<f64>],
        frames: &[Isometry3<f64>],
        f_o: &[Vector3<f64>],
        w_f_o: &Vector3<f64>,
    ) -> BeamJvp {
        let ld = self.layout.load;
        let e_d = self.layout.e_d.into_inner();
        let w_d = w_f_o.dot(&e_d);
        let z: [Vector3<f64>; 3] = std::array::from_fn(|i| frames[i].rotation * Vector3::z());
        let f1z = z[ld].dot(&f_o[ld]);
        let slope_den = std::array::from_fn(|i| {
            let v = self.slope(i, f1z, w_d);
            1.0 + v * v
        });
        let turn_force: [f64; 3] = std::array::from_fn(|i| self.e_a.cross(&z[i]).dot(&f_o[i]));
        let t1 = turn_force[ld];
        let v1 = self.slope(ld, f1z, w_d);
        let g = 1.0 / (1.0 + v1 * v1);
        BeamJvp {
            z,
            z0: std::array::from_fn(|i| x0_oc[i].rotation * Vector3::z()),
            turn_force,
            slope_den,
            e_d,
            t1_ext: t1 * self.slope_per_external[ld],
            g,
            den: 1.0 - t1 * self.slope_per_push[ld] * g,
        }
    }

    /// The contact points' derivative (m, in O) along `df_o` (N, vectors in O) and
    /// `dw_f` (N, in O) from its state's part `jvp` ([`Beam::points_jvp_at`]).
    pub fn apply_points_jvp(
        &self,
        jvp: &BeamJvp,
        df_o: &[Vector3<f64>],
        dw_f: &Vector3<f64>,
        out: &mut [Vector3<f64>],
    ) {
        let ld = self.layout.load;
        let dw_d = dw_f.dot(&jvp.e_d);
        // d f1z = z_1 . dF_1 + (e_a x z_1) . F_1 d theta_1, solved for d f1z.
        let df1z = (jvp.z[ld].dot(&df_o[ld]) + jvp.t1_ext * dw_d * jvp.g) / jvp.den;
        for i in 0..3 {
            // d theta_i = (s_push,i d f1z + s_ext,i d w_d) / (1 + v'_i^2).
            let dtheta = (self.slope_per_push[i] * df1z + self.slope_per_external[i] * dw_d)
                / jvp.slope_den[i];
            let dfz = jvp.z[i].dot(&df_o[i]) + jvp.turn_force[i] * dtheta;
            out[i] = jvp.z0[i] * (self.k_inv[i] * dfz);
        }
    }
}

/// The state's part of the beam's contact-point derivative ([`Beam::points_jvp_at`]).
#[derive(Debug, Clone, Copy)]
pub struct BeamJvp {
    /// Deformed inward normals z_i (in O).
    z: [Vector3<f64>; 3],
    /// Undeformed inward normals z0_i (in O), along which the points move.
    z0: [Vector3<f64>; 3],
    /// (e_a x z_i) . F_i (N): the normal force's change per radian of turn.
    turn_force: [f64; 3],
    /// 1 + v'_i^2 at the state.
    slope_den: [f64; 3],
    /// e_d, the external force's direction that bends the beam.
    e_d: Vector3<f64>,
    /// (e_a x z_1) . F_1 s_ext,1 (N per N).
    t1_ext: f64,
    /// 1 / (1 + v'_1^2).
    g: f64,
    /// 1 - (e_a x z_1) . F_1 s_push,1 / (1 + v'_1^2): the linearised fixed point's
    /// divisor.
    den: f64,
}
