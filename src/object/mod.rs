//! Object models (docs/model.md section 3): the local compliance C_obj at the contacts and
//! how the contact frames move as the object deforms.
//!
//! An [`ObjectModel`] is built for one contact layout (its undeformed contact frames
//! X0_OC, in O). Linear elastic models give the surface displacement and frame
//! rotation as functions of the current contact forces, so they are evaluated from
//! the forces directly, never accumulated.

pub mod beam;
pub mod fe_rod;
pub mod rolling;

use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Vector3};

pub use beam::{Beam, BeamLayout, circle_second_moment};
pub use fe_rod::{FeContacts, FeRod, RodMaterial, SectionShape};

use crate::error::ObjectError;

/// Named materials and their Young modulus (Pa).
pub const MATERIALS: [(&str, f64); 3] =
    [("wood", 15.0e9), ("aluminium", 69.0e9), ("steel", 200.0e9)];

/// Young modulus of a named material (Pa); `aluminum` is accepted for `aluminium`.
pub fn material_young_modulus(name: &str) -> Option<f64> {
    let key = if name == "aluminum" {
        "aluminium"
    } else {
        name
    };
    MATERIALS.iter().find(|(n, _)| *n == key).map(|(_, e)| *e)
}

/// How the object deforms.
#[derive(Debug, Clone)]
pub enum ObjectKind {
    /// No deformation: C_obj = 0.
    Rigid,
    /// A constant compliance in contact frames: the contact points move by C_obj f
    /// (components along each undeformed contact frame's axes); frames do not rotate.
    Matrix,
    /// The paper's Euler-Bernoulli beam.
    Beam(Beam),
    /// A finite-element rod held at O (docs/model.md section 11.2): full 3n x 3n
    /// compliance, frames that turn with their sections.
    Fe(Box<FeContacts>),
}

/// An object model on a fixed contact layout.
#[derive(Debug, Clone)]
pub struct ObjectModel {
    /// How it deforms.
    pub kind: ObjectKind,
    /// Undeformed contact frames X0_OC, in O (z = inward normal).
    pub x0_oc: Vec<Isometry3<f64>>,
    /// C_obj, 3n x 3n, contact i's block in C_i (m/N); `None` for a rigid object.
    pub c_obj: Option<DMatrix<f64>>,
    /// Largest elastic energy the object may store, E_max (J); infinite if unlimited.
    pub e_max: f64,
    /// Per contact, the curvature of the surface there (1/m, in the undeformed contact
    /// frame's tangent axes) when the pads roll (docs/model.md 11.4), `None`: each
    /// contact stays at one material point (section 1.4).
    rolling: Option<Vec<rolling::Curvature>>,
}

impl ObjectModel {
    /// A rigid object on contacts `x0_oc`.
    pub fn rigid(x0_oc: Vec<Isometry3<f64>>) -> Self {
        ObjectModel {
            kind: ObjectKind::Rigid,
            x0_oc,
            c_obj: None,
            e_max: f64::INFINITY,
            rolling: None,
        }
    }

    /// An object with a user-given symmetric positive semi-definite compliance
    /// `c_obj` (3n x 3n, contact frames, m/N). Errors say what is wrong.
    pub fn matrix(x0_oc: Vec<Isometry3<f64>>, c_obj: DMatrix<f64>) -> Result<Self, ObjectError> {
        let m = 3 * x0_oc.len();
        if c_obj.shape() != (m, m) {
            return Err(ObjectError::MatrixShape {
                expected: m,
                rows: c_obj.nrows(),
                cols: c_obj.ncols(),
            });
        }
        if c_obj.iter().any(|v| !v.is_finite()) {
            return Err(ObjectError::MatrixNonFinite);
        }
        let scale = c_obj.abs().max().max(f64::MIN_POSITIVE);
        let asymmetry = (&c_obj - c_obj.transpose()).abs().max();
        if asymmetry > 1e-9 * scale {
            return Err(ObjectError::MatrixNotSymmetric { asymmetry });
        }
        let eig = c_obj.clone().symmetric_eigen();
        if eig.eigenvalues.min() < -1e-9 * scale {
            return Err(ObjectError::MatrixNotPositiveSemiDefinite {
                min_eigenvalue: eig.eigenvalues.min(),
            });
        }
        Ok(ObjectModel {
            kind: ObjectKind::Matrix,
            x0_oc,
            c_obj: Some(c_obj),
            e_max: f64::INFINITY,
            rolling: None,
        })
    }

    /// Compliance from a 3 x 3 stiffness per contact (N/m, contact frame): each block
    /// is inverted; an infinite diagonal entry means a rigid direction (zero compliance).
    /// Off-diagonal entries must then be zero in that row and column.
    pub fn from_contact_stiffness(
        x0_oc: Vec<Isometry3<f64>>,
        k: &[Matrix3<f64>],
    ) -> Result<Self, ObjectError> {
        if k.len() != x0_oc.len() {
            return Err(ObjectError::StiffnessCount {
                expected: x0_oc.len(),
                got: k.len(),
            });
        }
        let m = 3 * k.len();
        let mut c = DMatrix::zeros(m, m);
        for (i, ki) in k.iter().enumerate() {
            let finite: Vec<usize> = (0..3).filter(|&d| ki[(d, d)].is_finite()).collect();
            for r in 0..3 {
                for s in 0..3 {
                    let v = ki[(r, s)];
                    if r != s && !(finite.contains(&r) && finite.contains(&s)) && v != 0.0 {
                        return Err(ObjectError::RigidCoupling { contact: i });
                    }
                    if r != s && !v.is_finite() || v.is_nan() {
                        return Err(ObjectError::StiffnessEntry {
                            contact: i,
                            row: r,
                            col: s,
                            value: v,
                        });
                    }
                }
            }
            let nf = finite.len();
            if nf == 0 {
                continue;
            }
            let sub = DMatrix::from_fn(nf, nf, |a, b| ki[(finite[a], finite[b])]);
            let inv = sub
                .cholesky()
                .ok_or(ObjectError::StiffnessNotPositiveDefinite { contact: i })?
                .inverse();
            for a in 0..nf {
                for b in 0..nf {
                    c[(3 * i + finite[a], 3 * i + finite[b])] = inv[(a, b)];
                }
            }
        }
        Self::matrix(x0_oc, c)
    }

    /// The paper's beam of Young modulus `young_modulus` (Pa) and second moment of
    /// area `j_z` (m^4) on `x0_oc`; errors for a layout the beam model does not cover,
    /// and for E or J_z that are not finite normal numbers > 0 or whose product is so
    /// small that the compliances overflow. The scenario loader calls this for every
    /// variant, so a file is checked by these same rules.
    pub fn beam(
        x0_oc: Vec<Isometry3<f64>>,
        young_modulus: f64,
        j_z: f64,
    ) -> Result<Self, ObjectError> {
        if let Some(problem) = crate::analysis::validate::normal_positive_problem(young_modulus) {
            return Err(ObjectError::YoungModulus {
                value: young_modulus,
                problem,
            });
        }
        if let Some(problem) = crate::analysis::validate::normal_positive_problem(j_z) {
            return Err(ObjectError::SecondMoment {
                value: j_z,
                problem,
            });
        }
        let beam = Beam::new(young_modulus, j_z, &x0_oc)?;
        let mut c = DMatrix::zeros(9, 9);
        for i in 0..3 {
            // Only the normal direction is compliant (eq. 24, 25).
            c[(3 * i + 2, 3 * i + 2)] = beam.k_inv[i];
        }
        Ok(ObjectModel {
            kind: ObjectKind::Beam(beam),
            x0_oc,
            c_obj: Some(c),
            e_max: f64::INFINITY,
            rolling: None,
        })
    }

    /// A finite-element rod `rod` on contacts `x0_oc` (docs/model.md section 11.2):
    /// C_obj is the full 3n x 3n compliance of the contact points relative to the
    /// section at O, in the undeformed contact frames. Errors: fewer than two
    /// contacts, contacts off the rod or its surface, normals that are not the
    /// surface's inward normals.
    pub fn fe(x0_oc: Vec<Isometry3<f64>>, rod: FeRod) -> Result<Self, ObjectError> {
        let fe = FeContacts::new(rod, &x0_oc)?;
        let c = fe.c_obj(&x0_oc);
        Ok(ObjectModel {
            kind: ObjectKind::Fe(Box::new(fe)),
            x0_oc,
            c_obj: Some(c),
            e_max: f64::INFINITY,
            rolling: None,
        })
    }

    /// The same object with the pads rolling on its surface (docs/model.md 11.4):
    /// `curvature[i]` is the surface's curvature form at contact i (1/m, in the tangent
    /// axes of its undeformed frame; [`rolling::surface_curvature`]). Errors: the
    /// paper's beam (section 3.3 keeps material points, as the paper does), a count
    /// other than one per contact, a curvature that is not finite, symmetric and
    /// positive semi-definite.
    pub fn with_rolling(mut self, curvature: Vec<rolling::Curvature>) -> Result<Self, ObjectError> {
        if matches!(self.kind, ObjectKind::Beam(_)) {
            return Err(ObjectError::Rolling {
                problem: "the paper's beam model (object.model = \"paper\") keeps each contact at one material point, as the paper does; rolling applies to the FE rod and to objects with a shape".into(),
            });
        }
        if curvature.len() != self.x0_oc.len() {
            return Err(ObjectError::Rolling {
                problem: format!(
                    "{} curvatures for {} contacts",
                    curvature.len(),
                    self.x0_oc.len()
                ),
            });
        }
        for (i, k) in curvature.iter().enumerate() {
            if let Some(p) = rolling::check_curvature(k) {
                return Err(ObjectError::Rolling {
                    problem: format!("the surface curvature at contact {i} {p}"),
                });
            }
        }
        self.rolling = Some(curvature);
        Ok(self)
    }

    /// The surface curvature at each contact when the pads roll (docs/model.md 11.4),
    /// `None` when contacts stay at material points.
    pub fn rolling(&self) -> Option<&[rolling::Curvature]> {
        self.rolling.as_deref()
    }

    /// Number of contacts.
    pub fn n_contacts(&self) -> usize {
        self.x0_oc.len()
    }

    /// Whether the object deforms at all.
    pub fn is_rigid(&self) -> bool {
        matches!(self.kind, ObjectKind::Rigid)
    }

    /// Deformed contact frames X_OC (into `out`, length n) for contact forces `f_o`
    /// (vectors in O, N) and external force `w_f_o` (in O, N; the beam is loaded by its
    /// component along the deflection axis).
    pub fn contact_frames(
        &self,
        f_o: &[Vector3<f64>],
        w_f_o: &Vector3<f64>,
        out: &mut [Isometry3<f64>],
    ) {
        match &self.kind {
            ObjectKind::Rigid => out.copy_from_slice(&self.x0_oc),
            ObjectKind::Beam(b) => b.deformed_frames(&self.x0_oc, f_o, w_f_o, out),
            // Held at O, where the external load acts: it does not deform the rod.
            ObjectKind::Fe(fe) => fe.deformed_frames(&self.x0_oc, f_o, out),
            ObjectKind::Matrix => {
                // Frames do not rotate, so the contact-frame components are fixed.
                for i in 0..self.x0_oc.len() {
                    let x0 = &self.x0_oc[i];
                    let p = x0.translation.vector + self.matrix_displacement(i, f_o);
                    out[i] = Isometry3::from_parts(p.into(), x0.rotation);
                }
            }
        }
    }

    /// Whether the contact points move with the external force itself at fixed contact
    /// forces (the paper's beam, whose frames turn with the load: docs/model.md 2.4).
    pub fn points_follow_load(&self) -> bool {
        matches!(self.kind, ObjectKind::Beam(_))
    }

    /// Directional derivative of the deformed contact points (m, in O) for a change
    /// `df_o` of the contact forces (vectors in O, N) and `dw_f` of the external force
    /// (in O, N), at the forces `f_o`, `w_f_o` whose frames are `frames` (from
    /// [`ObjectModel::contact_frames`]). Exact for these linear models (the beam's frame
    /// fixed point linearised); zero for a rigid object.
    #[allow(clippy::too_many_arguments)]
    pub fn contact_points_jvp(
        &self,
        frames: &[Isometry3<f64>],
        f_o: &[Vector3<f64>],
        w_f_o: &Vector3<f64>,
        df_o: &[Vector3<f64>],
        dw_f: &Vector3<f64>,
        out: &mut [Vector3<f64>],
    ) {
        let jvp = self.points_jvp_at(frames, f_o, w_f_o);
        self.apply_points_jvp(&jvp, df_o, dw_f, out);
    }

    /// The part of [`ObjectModel::contact_points_jvp`] that depends on the state alone,
    /// for applying it along several directions at one state
    /// ([`ObjectModel::apply_points_jvp`]); the same values as calling it for each.
    pub fn points_jvp_at(
        &self,
        frames: &[Isometry3<f64>],
        f_o: &[Vector3<f64>],
        w_f_o: &Vector3<f64>,
    ) -> PointsJvp {
        match &self.kind {
            ObjectKind::Beam(b) => {
                PointsJvp::Beam(b.points_jvp_at(&self.x0_oc, frames, f_o, w_f_o))
            }
            _ => PointsJvp::Linear,
        }
    }

    /// [`ObjectModel::contact_points_jvp`] along `df_o`, `dw_f` from its state's part
    /// `jvp` (from [`ObjectModel::points_jvp_at`] on this object).
    ///
    /// # Panics
    /// If `jvp` came from another kind of object (a beam's from a matrix object's).
    pub fn apply_points_jvp(
        &self,
        jvp: &PointsJvp,
        df_o: &[Vector3<f64>],
        dw_f: &Vector3<f64>,
        out: &mut [Vector3<f64>],
    ) {
        match (&self.kind, jvp) {
            (ObjectKind::Rigid, _) => out.fill(Vector3::zeros()),
            (ObjectKind::Beam(b), PointsJvp::Beam(j)) => b.apply_points_jvp(j, df_o, dw_f, out),
            (ObjectKind::Beam(_), PointsJvp::Linear) => {
                unreachable!("a beam's points_jvp_at is PointsJvp::Beam")
            }
            (ObjectKind::Fe(fe), _) => fe.points_jvp(df_o, out),
            // The displacement is linear in the forces: its derivative is itself.
            (ObjectKind::Matrix, _) => {
                for (i, o) in out.iter_mut().enumerate() {
                    *o = self.matrix_displacement(i, df_o);
                }
            }
        }
    }

    /// Displacement of contact i's point of a matrix object (m, in O) under contact
    /// forces `f_o` (vectors in O, N): R0_OCi sum_j C_ij R0_OCj^T F_j.
    fn matrix_displacement(&self, i: usize, f_o: &[Vector3<f64>]) -> Vector3<f64> {
        let c = self.c_obj.as_ref().expect("matrix object has a compliance");
        let mut d = Vector3::zeros();
        for (j, f) in f_o.iter().enumerate() {
            d += c.fixed_view::<3, 3>(3 * i, 3 * j) * (self.x0_oc[j].rotation.inverse() * f);
        }
        self.x0_oc[i].rotation * d
    }

    /// Elastic energy stored in the object, E_obj = 1/2 f^T C_obj f (J), with f the
    /// contact forces in contact frames (3n). Zero for a rigid object.
    pub fn energy(&self, f_c: &DVector<f64>) -> f64 {
        match &self.c_obj {
            None => 0.0,
            Some(c) => {
                let n = f_c.len();
                let mut e = 0.0;
                for r in 0..n {
                    for s in 0..n {
                        e += f_c[r] * c[(r, s)] * f_c[s];
                    }
                }
                0.5 * e
            }
        }
    }
}

/// The state's part of [`ObjectModel::contact_points_jvp`] ([`ObjectModel::points_jvp_at`]).
// Made once per tangent on the stack: boxing the beam's variant would allocate in
// the inner loop.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy)]
pub enum PointsJvp {
    /// The beam's linearised frame fixed point at the state.
    Beam(beam::BeamJvp),
    /// Nothing: the points are linear in the forces (or fixed).
    Linear,
}
