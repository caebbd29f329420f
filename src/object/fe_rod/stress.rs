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
        let n = x0_oc.len();
        let (s, side, contact) = match k {
            k if k < n => {
                let x = x0_oc[k].translation.vector.x;
                (x, x.signum(), Some(k))
            }
            k if k == n => (0.0, 1.0, None),
            _ => (0.0, -1.0, None),
        };
        if contact.is_some() && s == 0.0 {
            return (0.0, s, contact);
        }
        let (mut nf, mut m) = (Vector3::zeros(), Vector3::zeros());
        for j in 0..n {
            let p = x0_oc[j].translation.vector;
            if p.x * side > 0.0 && p.x * side >= s * side {
                let f =
                    frames[j].rotation * Vector3::new(f_c[3 * j], f_c[3 * j + 1], f_c[3 * j + 2]);
                nf += f;
                m += (p - Vector3::new(s, 0.0, 0.0)).cross(&f);
            }
        }
        (self.section_stress(nf.x, m.y, m.z), s, contact)
    }

    /// |N| / A plus the bending stress of moments `m_y`, `m_z` (N m) (Pa).
    pub fn section_stress(&self, n: f64, m_y: f64, m_z: f64) -> f64 {
        let s = &self.rod.section;
        let round = matches!(
            self.rod.shape,
            SectionShape::Circle { .. } | SectionShape::Tube { .. }
        );
        let bending = if round {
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
