//! Stress in the rod (F6, docs/model.md section 11.2, "Stress").

use nalgebra::{Isometry3, SMatrix, Vector3, Vector6};

use super::{FeContacts, SectionShape};

/// Named materials' allowable stresses (Pa): a documented strength over a safety
/// factor of 1.5 (docs/model.md section 11.2, "Stress"):
///
/// - wood: modulus of rupture 100 MPa, clear hardwood at 12 % moisture (US Forest
///   Products Laboratory, Wood Handbook FPL-GTR-190, 2010, table 5-3a: e.g. sugar maple
///   109 MPa, white oak 105 MPa, northern red oak 99 MPa);
/// - aluminium: 0.2 % yield strength 276 MPa of 6061-T6 (ASM Handbook vol. 2; Aluminum
///   Association, Aluminum Standards and Data);
/// - steel: yield strength 235 MPa of structural steel S235 (EN 10025-2).
pub const MATERIAL_ALLOWABLE_STRESS: [(&str, f64); 3] = [
    ("wood", 100.0e6 / 1.5),
    ("aluminium", 276.0e6 / 1.5),
    ("steel", 235.0e6 / 1.5),
];

/// The safety factor behind [`MATERIAL_ALLOWABLE_STRESS`].
pub const SAFETY_FACTOR: f64 = 1.5;

/// Allowable stress of a named material (Pa); `aluminum` is accepted for `aluminium`.
pub fn material_allowable_stress(name: &str) -> Option<f64> {
    let key = if name == "aluminum" {
        "aluminium"
    } else {
        name
    };
    MATERIAL_ALLOWABLE_STRESS
        .iter()
        .find(|(n, _)| *n == key)
        .map(|(_, s)| *s)
}

/// Where the largest stress acts: the section of a contact, or the section at O.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StressSite {
    /// The largest bending plus axial stress (Pa).
    pub stress: f64,
    /// Axial position of the section (m, in O).
    pub x: f64,
    /// The contact whose section it is, `None` for the section at O.
    pub contact: Option<usize>,
}

impl FeContacts {
    /// Largest normal stress |N| / A + bending stress in the rod (Pa) and its section,
    /// for contact forces `f_c` (N, 3n, components in the frames `frames`, in O) applied
    /// at the undeformed contact points (small strains). No allocation.
    ///
    /// The hold at O is statically determinate, so the internal forces at a section x
    /// (on one side of O) are the resultant of the contact loads beyond it, as in the FE
    /// solution (tests/fe_rod.rs compares them with the element end forces K_e u_e).
    /// Between loads N is constant and the moments are linear in x, so the stress,
    /// convex along an element, is largest at a loaded section: a contact's or O's.
    /// Bending stress: |M| c / I for a round section (I_y = I_z), |M_y| c_z / I_y +
    /// |M_z| c_y / I_z otherwise (the corner of a rectangle; an upper bound for a
    /// general section).
    pub fn max_stress(
        &self,
        x0_oc: &[Isometry3<f64>],
        frames: &[Isometry3<f64>],
        f_c: &[f64],
    ) -> StressSite {
        let mut best = StressSite {
            stress: 0.0,
            x: 0.0,
            contact: None,
        };
        for k in 0..Self::sections(x0_oc.len()) {
            let (stress, x, contact) = self.stress_at(k, x0_oc, frames, f_c);
            if stress > best.stress {
                best = StressSite { stress, x, contact };
            }
        }
        best
    }

    /// Number of sections whose stress [`FeContacts::stress_at`] evaluates for `n`
    /// contacts: each contact's, and O's from either side.
    pub fn sections(n: usize) -> usize {
        n + 2
    }

    /// Stress (Pa) at section `k` (< [`FeContacts::sections`]), its axial position (m)
    /// and contact (`None` for O's): the internal forces at the section on its O side,
    /// from the contact loads at it and beyond (see [`FeContacts::max_stress`]). A
    /// contact at O has no section of its own (its load goes into the hold): 0. No
    /// allocation.
    pub fn stress_at(
        &self,
        k: usize,
        x0_oc: &[Isometry3<f64>],
        frames: &[Isometry3<f64>],
        f_c: &[f64],
    ) -> (f64, f64, Option<usize>) {
        let (s, side, contact) = Self::section_site(k, x0_oc);
        if contact.is_some() && s == 0.0 {
            return (0.0, s, contact);
        }
        let (mut nf, mut m) = (Vector3::zeros(), Vector3::zeros());
        for (j, x0) in x0_oc.iter().enumerate() {
            let p = x0.translation.vector;
            if Self::beyond(p.x, s, side) {
                let f =
                    frames[j].rotation * Vector3::new(f_c[3 * j], f_c[3 * j + 1], f_c[3 * j + 2]);
                nf += f;
                m += (p - Vector3::new(s, 0.0, 0.0)).cross(&f);
            }
        }
        (self.section_stress(nf.x, m.y, m.z), s, contact)
    }

    /// Axial position (m), side of O (+1 or -1) and contact of stress section `k`.
    fn section_site(k: usize, x0_oc: &[Isometry3<f64>]) -> (f64, f64, Option<usize>) {
        let n = x0_oc.len();
        match k {
            k if k < n => {
                let x = x0_oc[k].translation.vector.x;
                (x, x.signum(), Some(k))
            }
            k if k == n => (0.0, 1.0, None),
            _ => (0.0, -1.0, None),
        }
    }

    /// Whether a load at axial position `x` acts on section `s` (side `side` of O):
    /// it is on that side and at the section or beyond it.
    fn beyond(x: f64, s: f64, side: f64) -> bool {
        x * side > 0.0 && x * side >= s * side
    }

    /// The section forces (N, M_y, M_z) of stress section `k` (N, N m, O components, as
    /// in [`FeContacts::stress_at`]) as a linear map of the contact forces: a 3 x 3n
    /// matrix whose columns 3 j .. 3 j + 3 take contact j's components in its frame
    /// `frames[j]` (N). Row 0 is e_x^T R_OCj, rows 1 and 2 the y and z rows of
    /// [p_j - s e_x]_x R_OCj for the contacts at the section and beyond it, zero for
    /// the others. `None` for a contact at O (no section of its own, stress 0).
    /// The cone programme (docs/model.md section 6) builds its stress rows from it.
    pub fn section_map(
        &self,
        k: usize,
        x0_oc: &[Isometry3<f64>],
        frames: &[Isometry3<f64>],
    ) -> Option<nalgebra::DMatrix<f64>> {
        let (s, side, contact) = Self::section_site(k, x0_oc);
        if contact.is_some() && s == 0.0 {
            return None;
        }
        let n = x0_oc.len();
        let mut map = nalgebra::DMatrix::zeros(3, 3 * n);
        for (j, x0) in x0_oc.iter().enumerate() {
            let p = x0.translation.vector;
            if Self::beyond(p.x, s, side) {
                let r = frames[j].rotation.to_rotation_matrix();
                let arm = (p - Vector3::new(s, 0.0, 0.0)).cross_matrix() * r.matrix();
                for c in 0..3 {
                    map[(0, 3 * j + c)] = r[(0, c)];
                    map[(1, 3 * j + c)] = arm[(1, c)];
                    map[(2, 3 * j + c)] = arm[(2, c)];
                }
            }
        }
        Some(map)
    }

    /// Whether the bending stress is the round sections' |M| c / I (circle, tube) rather
    /// than the corner's |M_y| c_z / I_y + |M_z| c_y / I_z.
    pub fn round_section(&self) -> bool {
        matches!(
            self.rod.shape,
            SectionShape::Circle { .. } | SectionShape::Tube { .. }
        )
    }

    /// The coefficients of (F6) (docs/model.md section 11.2): (1 / A (1/m^2),
    /// c_z / I_y, c_y / I_z (1/m^3)), so that sigma = |N| / A + |M_y| c_z / I_y +
    /// |M_z| c_y / I_z, or |N| / A + ||(M_y, M_z)|| c_y / I_z for a round section
    /// ([`FeContacts::round_section`], I_y = I_z, c_y = c_z).
    pub fn stress_coefficients(&self) -> (f64, f64, f64) {
        let s = &self.rod.section;
        (1.0 / s.area, s.c_z / s.i_y, s.c_y / s.i_z)
    }

    /// |N| / A plus the bending stress of moments `m_y`, `m_z` (N m) (Pa).
    pub fn section_stress(&self, n: f64, m_y: f64, m_z: f64) -> f64 {
        let s = &self.rod.section;
        let bending = if self.round_section() {
            m_y.hypot(m_z) * s.c_y / s.i_z
        } else {
            m_y.abs() * s.c_z / s.i_y + m_z.abs() * s.c_y / s.i_z
        };
        n.abs() / s.area + bending
    }

    /// The resultant (force; moment about the axis point of node `node`, N and N m, in
    /// O) of the loads at node `node` and beyond it (away from O), from the FE solution
    /// `u`: the end forces K_e u_e of the element on the node's O side, at its outer end
    /// (a cross-check of the statics of [`FeContacts::max_stress`]). `node` must not be
    /// the hold.
    pub fn element_end_forces(&self, u: &[Vector6<f64>], node: usize) -> Vector6<f64> {
        let rod = &self.rod;
        let right = node > rod.hold;
        let e = if right { node - 1 } else { node };
        let mut ue = SMatrix::<f64, 12, 1>::zeros();
        ue.fixed_view_mut::<6, 1>(0, 0).copy_from(&u[e]);
        ue.fixed_view_mut::<6, 1>(6, 0).copy_from(&u[e + 1]);
        let f = rod.k_el[e] * ue;
        f.fixed_rows::<6>(if right { 6 } else { 0 }).into_owned()
    }
}
