//! Sections and materials of the FE rod (docs/model.md section 11.2, "Section and material").

use nalgebra::{Isometry3, Vector3};

use crate::error::FeRodError;

use super::SURFACE_TOL;

/// Cross-section of the rod, in the plane of O's y and z axes (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SectionShape {
    /// Solid circle of diameter `d` (m).
    Circle {
        /// Diameter (m).
        d: f64,
    },
    /// Tube of outer and inner diameters (m), inner < outer.
    Tube {
        /// Outer diameter (m).
        outer: f64,
        /// Inner diameter (m).
        inner: f64,
    },
    /// Solid rectangle: `width` along O's y, `height` along O's z (m).
    Rectangle {
        /// Size along y (m).
        width: f64,
        /// Size along z (m).
        height: f64,
    },
    /// A section given by its properties; its surface is not known, so contacts are
    /// not checked to lie on it.
    General {
        /// Area A (m^2).
        area: f64,
        /// Second moment about y, I_y = int z^2 dA (m^4): bending in the x-z plane.
        i_y: f64,
        /// Second moment about z, I_z = int y^2 dA (m^4): bending in the x-y plane.
        i_z: f64,
        /// Torsion constant J (m^4): twist rate = torque / (G J).
        j: f64,
        /// Largest distance of a fibre from the axis along y (m), for stresses.
        c_y: f64,
        /// Largest distance of a fibre from the axis along z (m), for stresses.
        c_z: f64,
    },
}

/// Section properties (SI): area (m^2), second moments and torsion constant (m^4),
/// extreme fibre distances (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionProperties {
    /// Area A (m^2).
    pub area: f64,
    /// I_y = int z^2 dA (m^4).
    pub i_y: f64,
    /// I_z = int y^2 dA (m^4).
    pub i_z: f64,
    /// Torsion constant J (m^4).
    pub j: f64,
    /// Extreme fibre distance along y (m).
    pub c_y: f64,
    /// Extreme fibre distance along z (m).
    pub c_z: f64,
}

pub(super) fn positive(field: &'static str, value: f64) -> Result<(), FeRodError> {
    match crate::analysis::validate::normal_positive_problem(value) {
        None => Ok(()),
        Some(problem) => Err(FeRodError::Size {
            field,
            value,
            problem,
        }),
    }
}

impl SectionShape {
    /// The section's properties, after checking its sizes (finite, > 0, a tube's
    /// inner diameter below its outer).
    ///
    /// Circle and tube: A = pi (D^4 - d^4) / 4 ... exact; J = I_y + I_z (polar moment,
    /// exact for round sections). Rectangle a x b (a >= b): I = a b^3 / 12 about the
    /// long axis; torsion constant J = a b^3 (1/3 - 0.21 (b / a) (1 - b^4 / (12 a^4)))
    /// (Roark's Formulas for Stress and Strain, 7th ed., table 10.7 case 4; within
    /// 0.5 % of the series solution).
    pub fn properties(&self) -> Result<SectionProperties, FeRodError> {
        use std::f64::consts::PI;
        match *self {
            SectionShape::Circle { d } => {
                positive("diameter", d)?;
                let i = PI * d.powi(4) / 64.0;
                Ok(SectionProperties {
                    area: PI * d * d / 4.0,
                    i_y: i,
                    i_z: i,
                    j: 2.0 * i,
                    c_y: 0.5 * d,
                    c_z: 0.5 * d,
                })
            }
            SectionShape::Tube { outer, inner } => {
                positive("diameter", outer)?;
                positive("inner_diameter", inner)?;
                if inner >= outer {
                    return Err(FeRodError::TubeInner { inner, outer });
                }
                let i = PI * (outer.powi(4) - inner.powi(4)) / 64.0;
                Ok(SectionProperties {
                    area: PI * (outer * outer - inner * inner) / 4.0,
                    i_y: i,
                    i_z: i,
                    j: 2.0 * i,
                    c_y: 0.5 * outer,
                    c_z: 0.5 * outer,
                })
            }
            SectionShape::Rectangle { width, height } => {
                positive("width", width)?;
                positive("height", height)?;
                let (a, b) = (width.max(height), width.min(height));
                let r = b / a;
                Ok(SectionProperties {
                    area: width * height,
                    i_y: width * height.powi(3) / 12.0,
                    i_z: height * width.powi(3) / 12.0,
                    j: a * b.powi(3) * (1.0 / 3.0 - 0.21 * r * (1.0 - r.powi(4) / 12.0)),
                    c_y: 0.5 * width,
                    c_z: 0.5 * height,
                })
            }
            SectionShape::General {
                area,
                i_y,
                i_z,
                j,
                c_y,
                c_z,
            } => {
                positive("area", area)?;
                positive("i_y", i_y)?;
                positive("i_z", i_z)?;
                positive("torsion_constant", j)?;
                positive("c_y", c_y)?;
                positive("c_z", c_z)?;
                Ok(SectionProperties {
                    area,
                    i_y,
                    i_z,
                    j,
                    c_y,
                    c_z,
                })
            }
        }
    }

    /// Timoshenko shear coefficient k for Poisson's ratio `nu` (the shear area is k A),
    /// Cowper's values (G. R. Cowper, The shear coefficient in Timoshenko's beam theory,
    /// J. Appl. Mech. 33, 1966, table 1): solid circle 6 (1 + nu) / (7 + 6 nu); tube of
    /// diameter ratio m = inner / outer 6 (1 + nu) (1 + m^2)^2 / ((7 + 6 nu) (1 +
    /// m^2)^2 + (20 + 12 nu) m^2); rectangle 10 (1 + nu) / (12 + 11 nu). A general
    /// section takes 5/6 (the rectangle's at nu = 0), stated, not derived.
    pub fn shear_coefficient(&self, nu: f64) -> f64 {
        match *self {
            SectionShape::Circle { .. } => 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu),
            SectionShape::Tube { outer, inner } => {
                let m2 = (inner / outer).powi(2);
                let q = (1.0 + m2).powi(2);
                6.0 * (1.0 + nu) * q / ((7.0 + 6.0 * nu) * q + (20.0 + 12.0 * nu) * m2)
            }
            SectionShape::Rectangle { .. } => 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu),
            SectionShape::General { .. } => 5.0 / 6.0,
        }
    }

    /// Why the contact frame `x0` (in O, z = inward normal) is not on this section's
    /// surface, `None` if it is (or if the surface is unknown: [`SectionShape::General`]).
    pub(super) fn surface_problem(
        &self,
        contact: usize,
        x0: &Isometry3<f64>,
    ) -> Option<FeRodError> {
        let p = x0.translation.vector;
        let n = x0.rotation * Vector3::z();
        let (ry, rz) = (p.y, p.z);
        let rho = (ry * ry + rz * rz).sqrt();
        let round = |radius: f64| {
            if (rho - radius).abs() > SURFACE_TOL * radius {
                return Some(FeRodError::OffSurface {
                    contact,
                    distance: rho,
                    expected: format!("the circle of radius {radius} m"),
                });
            }
            let inward = Vector3::new(0.0, -ry, -rz) / rho;
            if (n - inward).norm() > SURFACE_TOL {
                return Some(FeRodError::NotInwardNormal { contact });
            }
            None
        };
        match *self {
            SectionShape::Circle { d } => round(0.5 * d),
            SectionShape::Tube { outer, .. } => round(0.5 * outer),
            SectionShape::Rectangle { width, height } => {
                let (hy, hz) = (0.5 * width, 0.5 * height);
                let tol = SURFACE_TOL * hy.max(hz);
                let on_y = (ry.abs() - hy).abs() <= tol && rz.abs() <= hz + tol;
                let on_z = (rz.abs() - hz).abs() <= tol && ry.abs() <= hy + tol;
                if !on_y && !on_z {
                    return Some(FeRodError::OffSurface {
                        contact,
                        distance: rho,
                        expected: format!("the rectangle {width} m x {height} m"),
                    });
                }
                // Inward normal of the face (at an edge either face's is accepted).
                let ok_y = on_y && (n - Vector3::new(0.0, -ry.signum(), 0.0)).norm() <= SURFACE_TOL;
                let ok_z = on_z && (n - Vector3::new(0.0, 0.0, -rz.signum())).norm() <= SURFACE_TOL;
                if !ok_y && !ok_z {
                    return Some(FeRodError::NotInwardNormal { contact });
                }
                None
            }
            SectionShape::General { .. } => None,
        }
    }
}

/// Elastic constants of the rod's material (Pa).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RodMaterial {
    /// Young modulus E (Pa).
    pub young_modulus: f64,
    /// Shear modulus G (Pa).
    pub shear_modulus: f64,
}

impl RodMaterial {
    /// E and G given (Pa).
    pub fn new(young_modulus: f64, shear_modulus: f64) -> Self {
        RodMaterial {
            young_modulus,
            shear_modulus,
        }
    }

    /// E (Pa) and Poisson's ratio nu: G = E / (2 (1 + nu)) (isotropic).
    pub fn from_poisson(young_modulus: f64, poisson_ratio: f64) -> Result<Self, FeRodError> {
        if !(poisson_ratio.is_finite() && poisson_ratio > -1.0 && poisson_ratio < 0.5) {
            return Err(FeRodError::PoissonRatio {
                value: poisson_ratio,
            });
        }
        Ok(RodMaterial {
            young_modulus,
            shear_modulus: young_modulus / (2.0 * (1.0 + poisson_ratio)),
        })
    }

    pub(super) fn check(&self) -> Result<(), FeRodError> {
        for (field, v) in [
            ("young_modulus", self.young_modulus),
            ("shear_modulus", self.shear_modulus),
        ] {
            if let Some(problem) = crate::analysis::validate::normal_positive_problem(v) {
                return Err(FeRodError::Modulus {
                    field,
                    value: v,
                    problem,
                });
            }
        }
        Ok(())
    }
}
