//! The rod as a scenario describes it (docs/model.md section 11.2).

use nalgebra::Isometry3;

use crate::error::FeRodError;

use super::{FeRod, RodMaterial, SectionShape};

/// Poisson's ratio used when a scenario gives none (isotropic metals are 0.27 to 0.34;
/// it sets G = E / (2 (1 + nu)), which only the torsion stiffness uses).
pub const POISSON_DEFAULT: f64 = 0.3;

/// An FE rod as a scenario describes it, before its Young modulus (one per table
/// column) is chosen.
#[derive(Debug, Clone, PartialEq)]
pub struct RodSpec {
    /// Length (m).
    pub length: f64,
    /// Section.
    pub shape: SectionShape,
    /// Poisson's ratio (G = E / (2 (1 + nu))).
    pub poisson_ratio: f64,
    /// Element count.
    pub elements: usize,
    /// Allowable stress (Pa) for every Young modulus; `None`: see `material_stress`.
    pub allowable_stress: Option<f64>,
    /// (Young modulus, allowable stress) of named materials (Pa, Pa), used when
    /// `allowable_stress` is `None`; a modulus not listed has no stress limit.
    pub material_stress: Vec<(f64, f64)>,
    /// Timoshenko elements (shear deformation) instead of Euler-Bernoulli ones.
    pub shear: bool,
}

impl RodSpec {
    /// The rod of Young modulus `young_modulus` (Pa).
    pub fn rod(&self, young_modulus: f64) -> Result<FeRod, FeRodError> {
        let mat = RodMaterial::from_poisson(young_modulus, self.poisson_ratio)?;
        let rod = FeRod::new(self.length, self.shape, mat, self.elements)?;
        let rod = if self.shear { rod.with_shear()? } else { rod };
        let named = self
            .material_stress
            .iter()
            .find(|(e, _)| *e == young_modulus)
            .map(|(_, s)| *s);
        match self.allowable_stress.or(named) {
            Some(s) => rod.with_allowable_stress(s),
            None => Ok(rod),
        }
    }

    /// The object model of the rod of Young modulus `young_modulus` (Pa) on `x0_oc`.
    pub fn object(
        &self,
        x0_oc: Vec<Isometry3<f64>>,
        young_modulus: f64,
    ) -> Result<crate::object::ObjectModel, crate::error::ObjectError> {
        crate::object::ObjectModel::fe(x0_oc, self.rod(young_modulus)?)
    }
}

/// Smallest target accuracy `accuracy` a scenario may ask for (relative): the
/// compliances' round-off grows as elements^3 and reaches about 1e-7 relative at 512
/// elements (tests/fe_scenario.rs), so a smaller target could not be checked against a
/// finer mesh.
pub const ACCURACY_MIN: f64 = 1e-6;

/// Relative change between two compliances of the same layout: the largest entry of
/// |a - b| over the largest entry of |b| (dimensionless; 0 for two zero matrices).
pub fn relative_change(a: &nalgebra::DMatrix<f64>, b: &nalgebra::DMatrix<f64>) -> f64 {
    let scale = b.abs().max();
    if scale == 0.0 {
        return 0.0;
    }
    (a - b).abs().max() / scale
}

impl RodSpec {
    /// The element count that meets the target `accuracy` (relative) on the contacts
    /// `x0_oc` for Young modulus `young_modulus` (Pa) (docs/model.md section 11.2,
    /// "Mesh"): starting from [`super::ELEMENTS_MIN`] the count doubles until the
    /// layout's compliances (C_O, the points' displacements, and T, the sections'
    /// rotations, per unit contact force) change by at most `accuracy` relative
    /// ([`relative_change`]) from n to 2n elements; n is returned. Both are linear in
    /// 1/E, so the count does not depend on `young_modulus`. Error
    /// [`FeRodError::AccuracyNotReached`] when no count up to [`super::ELEMENTS_MAX`]
    /// meets it, and the rod's own errors.
    pub fn elements_for_accuracy(
        &self,
        young_modulus: f64,
        x0_oc: &[Isometry3<f64>],
        accuracy: f64,
    ) -> Result<usize, FeRodError> {
        let layout = |n: usize| -> Result<super::FeContacts, FeRodError> {
            let mut s = self.clone();
            s.elements = n;
            super::FeContacts::new(s.rod(young_modulus)?, x0_oc)
        };
        let mut n = super::ELEMENTS_MIN;
        let mut coarse = layout(n)?;
        let mut change = f64::INFINITY;
        while 2 * n <= super::ELEMENTS_MAX {
            let fine = layout(2 * n)?;
            change = relative_change(&coarse.c_o, &fine.c_o)
                .max(relative_change(&coarse.t_o, &fine.t_o));
            if change <= accuracy {
                return Ok(n);
            }
            n *= 2;
            coarse = fine;
        }
        Err(FeRodError::AccuracyNotReached {
            accuracy,
            reached: change,
            elements: n,
        })
    }
}
