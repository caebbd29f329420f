//! Contact models (docs/model.md sections 1.3-1.5, 5.1 and 11.3): what a contact
//! transmits, and the per-model blocks of the grasp quantities.
//!
//! A point contact with friction transmits a force f_i = (f_x, f_y, f_z) in its frame
//! C_i (3 components). A soft-finger contact (a pad patch) also transmits a moment m_n
//! about its normal (4 components, f_i = (f_x, f_y, f_z, m_n)). Everything that slices
//! the stacked contact vector f (the grasp matrix's columns, the Jacobian's rows, the
//! compliance's blocks, the margins, the cone programme's cones) goes through a
//! [`ContactLayout`], built once per grasp, so that no code assumes 3 components per
//! contact.

use nalgebra::{DMatrix, Isometry3, Vector3, Vector6};

use crate::grasp::skew;

/// What a contact transmits (docs/model.md section 11.3).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum ContactModel {
    /// Point contact with Coulomb friction: a force in the friction cone
    /// |f_t| <= mu f_z.
    #[default]
    Point,
    /// Soft-finger contact: a force and a moment m_n (N m) about the inward normal,
    /// limited by the elliptic soft-finger cone sqrt(f_x^2 + f_y^2 + (m_n / e)^2) <=
    /// mu f_z.
    Soft {
        /// Torsional compliance c_r of the pad about the normal (rad/(N m)), in series
        /// with the finger's joints like the pad's translational compliance.
        torsional_compliance: f64,
        /// Torsional friction length e (m): the pad's largest torsional friction moment
        /// is mu f_z e (about 2/3 of the patch radius for a uniform pressure on a disc,
        /// 3 pi / 16 of it for a Hertzian one; docs/model.md section 11.3).
        friction_length: f64,
    },
}

impl ContactModel {
    /// Number of wrench components the contact transmits: 3 (point) or 4 (soft).
    #[inline]
    pub fn dim(&self) -> usize {
        match self {
            ContactModel::Point => 3,
            ContactModel::Soft { .. } => 4,
        }
    }

    /// Whether the contact transmits a moment about its normal.
    #[inline]
    pub fn is_soft(&self) -> bool {
        matches!(self, ContactModel::Soft { .. })
    }

    /// The name used in files and reports: `point` or `soft`.
    pub fn name(&self) -> &'static str {
        match self {
            ContactModel::Point => "point",
            ContactModel::Soft { .. } => "soft",
        }
    }

    /// Torsional friction length e (m); 0 for a point contact.
    #[inline]
    pub fn friction_length(&self) -> f64 {
        match self {
            ContactModel::Point => 0.0,
            ContactModel::Soft {
                friction_length, ..
            } => *friction_length,
        }
    }

    /// Torsional compliance c_r (rad/(N m)); 0 for a point contact.
    #[inline]
    pub fn torsional_compliance(&self) -> f64 {
        match self {
            ContactModel::Point => 0.0,
            ContactModel::Soft {
                torsional_compliance,
                ..
            } => *torsional_compliance,
        }
    }

    /// The friction cone's "tangential" vector t_i, whose norm the cone bounds by
    /// mu f_z: (f_x, f_y) for a point contact, (f_x, f_y, m_n / e) for a soft one
    /// (docs/model.md section 11.3). `f` is the contact's components (its dimension).
    /// Returns the vector in the first 3 entries and its length (2 or 3).
    #[inline]
    pub fn cone_tangent(&self, f: &[f64]) -> ([f64; 3], usize) {
        match self {
            ContactModel::Point => ([f[0], f[1], 0.0], 2),
            ContactModel::Soft {
                friction_length, ..
            } => ([f[0], f[1], f[3] / friction_length], 3),
        }
    }

    /// The friction margin mu f_z - |t_i| (N) of the contact components `f` (the
    /// contact's dimension, contact frame): >= 0 inside the cone.
    #[inline]
    pub fn friction_margin(&self, mu: f64, f: &[f64]) -> f64 {
        let (t, _) = self.cone_tangent(f);
        mu * f[2] - (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt()
    }

    /// Write the grasp matrix block G_i (6 x dim) of a contact with frame `x_oc` (in
    /// O) into columns `off..off + dim` of `g` (docs/model.md (M1) and section 11.3):
    /// `[R_OC; [p_OC]x R_OC]` for the force, and (0; z_OC) for a soft contact's moment
    /// about its normal.
    pub fn grasp_block(&self, x_oc: &Isometry3<f64>, g: &mut DMatrix<f64>, off: usize) {
        let r = x_oc.rotation.to_rotation_matrix().into_inner();
        let p = x_oc.translation.vector;
        g.fixed_view_mut::<3, 3>(0, off).copy_from(&r);
        g.fixed_view_mut::<3, 3>(3, off).copy_from(&(skew(&p) * r));
        if self.is_soft() {
            let n = r.column(2);
            for a in 0..3 {
                g[(a, off + 3)] = 0.0;
                g[(3 + a, off + 3)] = n[a];
            }
        }
    }

    /// The wrench G_i f_i (force; moment about O's origin, in O) of the contact's
    /// components `f` (contact frame) at frame `x_oc`: the same block as
    /// [`ContactModel::grasp_block`], applied without forming it.
    #[inline]
    pub fn wrench(&self, x_oc: &Isometry3<f64>, f: &[f64]) -> Vector6<f64> {
        let f_o = x_oc.rotation * Vector3::new(f[0], f[1], f[2]);
        let mut m = x_oc.translation.vector.cross(&f_o);
        if self.is_soft() {
            m += (x_oc.rotation * Vector3::z()) * f[3];
        }
        Vector6::new(f_o.x, f_o.y, f_o.z, m.x, m.y, m.z)
    }
}

/// Where each contact's components sit in the stacked contact vector f (and in the
/// rows of J, the rows and columns of C, the columns of G): contact i occupies
/// `offset(i)..offset(i) + dim(i)`, force components first, then a soft contact's
/// m_n. Built once per grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactLayout {
    models: Vec<ContactModel>,
    offsets: Vec<usize>,
    dim: usize,
}

impl ContactLayout {
    /// The layout of contacts with these models, in order.
    pub fn new(models: Vec<ContactModel>) -> Self {
        let mut offsets = Vec::with_capacity(models.len());
        let mut dim = 0;
        for m in &models {
            offsets.push(dim);
            dim += m.dim();
        }
        ContactLayout {
            models,
            offsets,
            dim,
        }
    }

    /// `n` point contacts (3n components).
    pub fn points(n: usize) -> Self {
        Self::new(vec![ContactModel::Point; n])
    }

    /// The layout of a grasp of `hand` whose contact i is touched by finger
    /// `fingers[i]`: each contact takes its finger's [`crate::hand::Finger::contact`].
    pub fn of_fingers(hand: &crate::hand::HandModel, fingers: &[usize]) -> Self {
        Self::new(fingers.iter().map(|&k| hand.fingers[k].contact).collect())
    }

    /// Number of contacts n.
    #[inline]
    pub fn n(&self) -> usize {
        self.models.len()
    }

    /// Total number of components m = sum_i dim_i (3n for point contacts).
    #[inline]
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Offset of contact `i`'s first component.
    #[inline]
    pub fn offset(&self, i: usize) -> usize {
        self.offsets[i]
    }

    /// The components of contact `i`.
    #[inline]
    pub fn range(&self, i: usize) -> std::ops::Range<usize> {
        self.offsets[i]..self.offsets[i] + self.models[i].dim()
    }

    /// Contact `i`'s model.
    #[inline]
    pub fn model(&self, i: usize) -> &ContactModel {
        &self.models[i]
    }

    /// Every contact's model, in order.
    pub fn models(&self) -> &[ContactModel] {
        &self.models
    }

    /// Whether any contact is soft.
    pub fn any_soft(&self) -> bool {
        self.models.iter().any(|m| m.is_soft())
    }

    /// The contact and the component (0, 1 tangents, 2 normal, 3 the moment about the
    /// normal) of stacked index `k`.
    pub fn locate(&self, k: usize) -> (usize, usize) {
        let i = match self.offsets.binary_search(&k) {
            Ok(i) => i,
            Err(i) => i.saturating_sub(1),
        };
        (i, k - self.offsets.get(i).copied().unwrap_or(0))
    }

    /// The force of contact `i` (N, contact frame) from the stacked vector `f`.
    #[inline]
    pub fn force(&self, f: &[f64], i: usize) -> Vector3<f64> {
        let o = self.offsets[i];
        Vector3::new(f[o], f[o + 1], f[o + 2])
    }

    /// The moment m_n about contact `i`'s normal (N m) from the stacked vector `f`; 0
    /// for a point contact.
    #[inline]
    pub fn torsion(&self, f: &[f64], i: usize) -> f64 {
        if self.models[i].is_soft() {
            f[self.offsets[i] + 3]
        } else {
            0.0
        }
    }

    /// G f (force; moment about O's origin, in O) for contact frames `x_oc` (in O) and
    /// the stacked contact vector `f`: the sum of every contact's block
    /// ([`ContactModel::wrench`]), the one definition of the net contact wrench
    /// (equilibrium residual, preload check).
    pub fn net_wrench(&self, x_oc: &[Isometry3<f64>], f: &[f64]) -> Vector6<f64> {
        let mut w = Vector6::zeros();
        for (i, x) in x_oc.iter().enumerate() {
            w += self.models[i].wrench(x, &f[self.range(i)]);
        }
        w
    }

    /// The grasp matrix G (6 x m) of contacts with frames `x_oc` in O into `g`
    /// (docs/model.md (M1), section 11.3).
    pub fn grasp_matrix(&self, x_oc: &[Isometry3<f64>], g: &mut DMatrix<f64>) {
        debug_assert_eq!(g.shape(), (6, self.dim));
        for (i, x) in x_oc.iter().enumerate() {
            self.models[i].grasp_block(x, g, self.offsets[i]);
        }
    }

    /// The unit "push" vector: 1 at every contact's normal component, 0 elsewhere
    /// (the default squeeze before projection, docs/model.md section 4.1).
    pub fn normal_pushes(&self) -> Vec<f64> {
        let mut e = vec![0.0; self.dim];
        for &o in &self.offsets {
            e[o + 2] = 1.0;
        }
        e
    }

    /// The stacked vector `f` per contact, each as a vector of its dimension (for
    /// reports: (f_x, f_y, f_z) or (f_x, f_y, f_z, m_n)).
    pub fn split(&self, f: &[f64]) -> Vec<Vec<f64>> {
        (0..self.n()).map(|i| f[self.range(i)].to_vec()).collect()
    }
}
