//! The FE rod's stress limit (docs/model.md section 11.2): at each section where the
//! stress can peak (a contact's, O's from either side), the largest bending plus axial
//! stress stays below the rod's allowable stress. Its margin, its first crossing on a
//! linear path, the section maps of the linearised grasp, and the programme's rows.

use super::super::Grasp;
use super::super::evaluate::Evaluation;
use super::roots::{AtStart, convex_root};
use super::rows::{Cone, Family, Form, Row};
use crate::contact::ContactLayout;
use crate::object::FeContacts;
use nalgebra::{DMatrix, DVector, Isometry3};

/// What the constraint is called in reports.
pub(crate) const LABEL: &str = "object stress";

/// The FE rod of a grasp whose object has a stress limit.
pub(crate) fn stress_limited<'g>(grasp: &'g Grasp) -> Option<&'g crate::object::FeContacts> {
    match &grasp.object.kind {
        crate::object::ObjectKind::Fe(fe) if fe.rod.allowable_stress().is_finite() => Some(fe),
        _ => None,
    }
}

/// Margin 1 - sigma / sigma_allow of stress section `k` at the evaluated state.
pub(crate) fn margin(grasp: &Grasp, k: usize, ws: &Evaluation) -> f64 {
    match stress_limited(grasp) {
        Some(fe) => {
            let (s, _, _) = fe.stress_at(k, &grasp.object.x0_oc, &ws.frames, ws.f_c.as_slice());
            1.0 - s / fe.rod.allowable_stress()
        }
        None => f64::INFINITY,
    }
}

/// The FE rod's stress limit (F6, docs/model.md section 11.2) on the linearised grasp
/// (the cone programme, docs/model.md section 6): per checked section, its section
/// forces (N, M_y, M_z) as a linear map of the contact forces at the frames of the
/// preloaded state (the frames linear mode freezes), so the stress is a norm of affine
/// expressions of the forces.
#[derive(Debug, Clone)]
pub(crate) struct SectionMaps {
    /// The rod (for its (F6) measure, [`FeContacts::section_stress`]).
    pub fe: FeContacts,
    /// Per section with a map: (its contact, `None` for O's; the 3 x m map, rows N
    /// (N), M_y, M_z (N m), columns the layout's components, contact frames
    /// `frames`). A contact at O has no section of its own and no map.
    pub sections: Vec<(Option<usize>, DMatrix<f64>)>,
}

impl SectionMaps {
    /// The maps of the rod `fe` on contacts `x0_oc` (undeformed frames in O) at contact
    /// frames `frames` (in O), columns moved to the layout's offsets (an FE rod takes
    /// point contacts only, so they coincide; the move keeps it right).
    pub(crate) fn new(
        fe: &FeContacts,
        x0_oc: &[Isometry3<f64>],
        layout: &ContactLayout,
        frames: &[Isometry3<f64>],
    ) -> Self {
        let (n, x0) = (x0_oc.len(), x0_oc);
        let sections = (0..FeContacts::sections(n))
            .filter_map(|k| {
                let map = fe.section_map(k, x0, frames)?;
                let (_, _, contact) = fe.stress_at(k, x0, x0, &vec![0.0; 3 * n]);
                let mut m = DMatrix::zeros(3, layout.dim());
                for i in 0..n {
                    m.fixed_view_mut::<3, 3>(0, layout.offset(i))
                        .copy_from(&map.fixed_view::<3, 3>(0, 3 * i));
                }
                Some((contact, m))
            })
            .collect();
        SectionMaps {
            fe: fe.clone(),
            sections,
        }
    }

    /// sigma / sigma_allow of section `k` under contact forces `f` (the layout's m).
    pub(crate) fn ratio(&self, k: usize, f: &DVector<f64>) -> f64 {
        let l = &self.sections[k].1 * f;
        self.fe.section_stress(l[0], l[1], l[2]) / self.fe.rod.allowable_stress()
    }

    /// The programme's stress rows (F6), divided through by sigma_allow so that they
    /// are dimensionless: with n = N / (A sigma_allow), b_y = M_y c_z / (I_y
    /// sigma_allow), b_z = M_z c_y / (I_z sigma_allow) (each linear in f through the
    /// section's map), a round section (I_y = I_z) has |n| + ||(b_y, b_z)|| <= 1, i.e.
    /// the two second-order cones (1 - n, b_y, b_z) and (1 + n, b_y, b_z); any other
    /// section the corner's |n| + |b_y| + |b_z| <= 1, eight linear rows 1 -/+ n -/+ b_y
    /// -/+ b_z >= 0 (all sections' in one nonnegative cone, after the last section).
    /// Both are exactly (F6).
    pub(crate) fn rows(&self) -> Family {
        let allow = self.fe.rod.allowable_stress();
        let (inv_a, k_y, k_z) = self.fe.stress_coefficients();
        let round = self.fe.round_section();
        // A round section's bending is ||M|| c_y / I_z (section_stress), I_y = I_z.
        let scale = [
            inv_a / allow,
            if round { k_z } else { k_y } / allow,
            k_z / allow,
        ];
        let mut forms = Vec::with_capacity(3 * self.sections.len());
        let mut groups = Vec::new();
        let mut corner = Vec::new();
        for (_, map) in &self.sections {
            let t = forms.len();
            for (r, sr) in scale.iter().enumerate() {
                forms.push(Form::Sum(
                    (0..map.ncols())
                        .filter(|&col| map[(r, col)] != 0.0)
                        .map(|col| (col, sr * map[(r, col)]))
                        .collect(),
                ));
            }
            if round {
                for sign in [-1.0, 1.0] {
                    groups.push((
                        Cone::SecondOrder,
                        vec![
                            Row::affine(1.0, vec![(t, sign)]),
                            Row::form(t + 1),
                            Row::form(t + 2),
                        ],
                    ));
                }
            } else {
                for k in 0..8 {
                    let sign = |r: usize| if (k >> r) & 1 == 0 { -1.0 } else { 1.0 };
                    corner.push(Row::affine(1.0, (0..3).map(|r| (t + r, sign(r))).collect()));
                }
            }
        }
        groups.push((Cone::Nonnegative, corner));
        Family { forms, groups }
    }
}

/// How a linear path evaluates the stress of the rod's sections.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Sections<'a> {
    /// By the rod's own measure [`FeContacts::stress_at`] at the frozen contact frames
    /// `frames` (in O; `x0_oc` the undeformed ones), at every section of
    /// [`FeContacts::sections`] (linear mode, which the continuation's margins match).
    AtFrames {
        /// The rod.
        fe: &'a FeContacts,
        /// Undeformed contact frames in O.
        x0_oc: &'a [Isometry3<f64>],
        /// The frozen contact frames in O.
        frames: &'a [Isometry3<f64>],
    },
    /// By the linearised grasp's section maps (the cone programme's closed form).
    Maps(&'a SectionMaps),
}

impl Sections<'_> {
    /// Number of sections.
    pub(crate) fn count(&self) -> usize {
        match self {
            Sections::AtFrames { x0_oc, .. } => FeContacts::sections(x0_oc.len()),
            Sections::Maps(m) => m.sections.len(),
        }
    }

    /// The contact of section `k` (`None` for O's).
    pub(crate) fn contact(&self, k: usize) -> Option<usize> {
        match self {
            Sections::AtFrames { fe, x0_oc, .. } => {
                fe.stress_at(k, x0_oc, x0_oc, &vec![0.0; 3 * x0_oc.len()]).2
            }
            Sections::Maps(m) => m.sections[k].0,
        }
    }

    /// sigma / sigma_allow of section `k` under contact forces `f` (dimensionless).
    pub(crate) fn ratio(&self, k: usize, f: &DVector<f64>) -> f64 {
        match self {
            Sections::AtFrames { fe, x0_oc, frames } => {
                fe.stress_at(k, x0_oc, frames, f.as_slice()).0 / fe.rod.allowable_stress()
            }
            Sections::Maps(m) => m.ratio(k, f),
        }
    }
}

/// The first alpha in (0, `cap`] at which section `k`'s stress under f0 + alpha f1 (N,
/// the layout's components) reaches the allowable stress (infinite if not by `cap`).
/// The stress is convex in alpha along the straight path (a norm of affine section
/// forces): one crossing, found by bisection on sigma / sigma_allow. `start`: with
/// `Within(tol)`, a ratio above 1 + tol at alpha = 0 is violated there (0); a ratio
/// above 1 by less (or any, with `Checked`) counts as on the bound, the bisection then
/// seeking where the ratio grows past its start.
pub(crate) fn crossing(
    sections: &Sections,
    k: usize,
    f0: &DVector<f64>,
    f1: &DVector<f64>,
    cap: f64,
    start: AtStart,
) -> f64 {
    let r0 = sections.ratio(k, f0);
    if let AtStart::Within(tol) = start
        && r0 > 1.0 + tol
    {
        return 0.0;
    }
    let bound = r0.max(1.0);
    let mut fa = f0.clone();
    let mut excess = |alpha: f64| {
        fa.copy_from(f0);
        fa.axpy(alpha, f1, 1.0);
        sections.ratio(k, &fa) - bound
    };
    convex_root(&mut excess, cap)
}
