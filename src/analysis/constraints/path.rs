//! The one closed form (docs/model.md section 2.8): the first crossing of every
//! constraint of docs/model.md section 5 on a linear path f(alpha) = f0 + alpha df,
//! q(alpha) = q0 + alpha dq, the geometry frozen. Linear mode
//! ([`crate::analysis::alpha_max_linear`]) and the cone programme's closed-form check
//! ([`crate::analysis::linear_margin`]) both describe their path as a [`LinearPath`] and
//! take its [`LinearPath::crossings`] and [`first`]; each family's crossing is in its
//! own file. Stability is not here: it cannot change with the geometry frozen, and
//! linear mode checks it at alpha = 0.

use nalgebra::{DMatrix, DVector};

use super::roots::AtStart;
use super::{Binding, ConstraintKind, contact, energy, friction, joint, stress};
use crate::contact::ContactLayout;

/// How a constraint's excess at alpha = 0 is read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum StartRule {
    /// The caller has checked every margin at alpha = 0 (linear mode): an excess there
    /// is round-off, and the constraint counts as on its bound.
    Checked,
    /// The start comes from a solver (the cone programme's optimum, on its bounds to
    /// within the solver's tolerance): an excess up to this fraction of the
    /// constraint's own scale counts as on the bound, beyond it the constraint is
    /// violated at alpha = 0 (crossing 0). The scales: f_scale = max(|f0|, 1e-9 N) for
    /// the contact and the friction cone's normal force (N), f_scale^2 for the cone's
    /// quadratic (N^2), E_max (J), 1 for the stress ratio, the effort (N m or N); joint
    /// values start where the preload left them, not at a solver's output, so a joint
    /// limit has no tolerance.
    Relative(f64),
}

/// The object energy along the path, E(alpha) = e0 + alpha e01 + alpha^2 e11 / 2 (J,
/// J per unit alpha, J per unit alpha^2), and its limit E_max (J).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EnergyPath {
    /// 1/2 f0^T C_obj f0 (J).
    pub e0: f64,
    /// f0^T C_obj df.
    pub e01: f64,
    /// df^T C_obj df.
    pub e11: f64,
    /// E_max (J).
    pub e_max: f64,
}

/// A linear path of the grasp's state, as plain data: what the constraints need to
/// find their first crossings. Each caller computes the quantities its own way (they
/// are its numbers); [`LinearPath::crossings`] only finds the roots.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LinearPath<'a> {
    /// Where each contact's components sit, and its contact model.
    pub layout: &'a ContactLayout,
    /// Friction coefficient per contact.
    pub mu: &'a [f64],
    /// f0: contact forces at alpha = 0 (the layout's m components, contact frames, N
    /// and N m).
    pub f0: &'a DVector<f64>,
    /// df: their rate (N per unit alpha).
    pub df: &'a DVector<f64>,
    /// Joint values at alpha = 0 (rad or m), all n_q.
    pub q0: &'a [f64],
    /// Their rate dq (rad or m per unit alpha), all n_q.
    pub dq: &'a [f64],
    /// J (m x n_q, contact frames): the torques are tau = J^T f.
    pub j: &'a DMatrix<f64>,
    /// The joint limits that apply: (k, lower, upper) (rad or m), in order.
    pub limits: &'a [(usize, f64, f64)],
    /// The efforts that apply: (k, effort) (N m or N), in order.
    pub efforts: &'a [(usize, f64)],
    /// The object energy, when its limit applies (E_max finite, C_obj not zero).
    pub energy: Option<EnergyPath>,
    /// The FE rod's stress sections, when it has an allowable stress.
    pub stress: Option<stress::Sections<'a>>,
    /// Upper end of the stress bisection (units of alpha).
    pub cap: f64,
    /// How an excess at alpha = 0 is read.
    pub start: StartRule,
}

impl LinearPath<'_> {
    /// The first crossing (units of alpha; infinite if none, 0 if violated at the
    /// start) of every constraint, appended to `out` with what it is, in the order of
    /// the continuation's constraints (per contact its contact and friction, the
    /// energy, the stress sections, the joint limits, the efforts).
    pub(crate) fn crossings(&self, out: &mut Vec<(f64, Binding)>) {
        let (f0, f1) = (self.f0, self.df);
        let (s_f, s_q, s_e, s_r, s_joint, s_effort) = match self.start {
            StartRule::Checked => (
                AtStart::Checked,
                AtStart::Checked,
                AtStart::Checked,
                AtStart::Checked,
                AtStart::Checked,
                None,
            ),
            StartRule::Relative(rel) => {
                let f_scale = f0.norm().max(1e-9);
                let tol_f = rel * f_scale;
                (
                    AtStart::Within(tol_f),
                    AtStart::Within(tol_f * f_scale),
                    AtStart::Within(self.energy.map_or(0.0, |e| rel * e.e_max)),
                    AtStart::Within(rel),
                    AtStart::Within(0.0),
                    Some(rel),
                )
            }
        };
        let at = |kind, contact, joint| Binding {
            kind,
            contact,
            joint,
        };
        for c in 0..self.layout.n() {
            let (r, model) = (self.layout.range(c), self.layout.model(c));
            let (c0, c1) = (&f0.as_slice()[r.clone()], &f1.as_slice()[r]);
            out.push((
                contact::crossing(c0, c1, s_f),
                at(ConstraintKind::Contact, Some(c), None),
            ));
            // The cone of the contact's model (docs/model.md sections 2.8, 11.3).
            out.push((
                friction::crossing(model, self.mu[c], c0, c1, s_q, s_f),
                at(ConstraintKind::Friction, Some(c), None),
            ));
        }
        if let Some(e) = self.energy {
            out.push((
                energy::crossing(e.e0, e.e01, e.e11, e.e_max, s_e),
                Binding::of(ConstraintKind::Energy),
            ));
        }
        if let Some(sections) = &self.stress {
            for k in 0..sections.count() {
                out.push((
                    stress::crossing(sections, k, f0, f1, self.cap, s_r),
                    at(ConstraintKind::Stress, sections.contact(k), None),
                ));
            }
        }
        for &(k, lo, hi) in self.limits {
            out.push((
                joint::limit_crossing(self.q0[k], self.dq[k], lo, hi, s_joint),
                at(ConstraintKind::JointLimit, None, Some(k)),
            ));
        }
        for &(k, e) in self.efforts {
            let col = self.j.column(k);
            let start = s_effort.map_or(AtStart::Checked, |rel| AtStart::Within(rel * e));
            out.push((
                joint::effort_crossing(col.dot(f0), col.dot(f1), e, start),
                at(ConstraintKind::Effort, None, Some(k)),
            ));
        }
    }
}

/// The first of the crossings `found` (units of alpha), capped at `cap`, and the
/// constraint that binds there: [`ConstraintKind::Cap`] beyond the cap, else among
/// the crossings within `tie` (relative) of the first, the first listed of the lowest
/// kind (the kinds' order breaks ties).
pub(crate) fn first(found: &[(f64, Binding)], cap: f64, tie: f64) -> (f64, Binding) {
    let alpha = found.iter().map(|f| f.0).fold(f64::INFINITY, f64::min);
    if alpha > cap {
        return (cap, Binding::of(ConstraintKind::Cap));
    }
    let binding = active(found, alpha, tie)
        .first()
        .copied()
        .unwrap_or(Binding::of(ConstraintKind::Cap));
    (alpha, binding)
}

/// The constraints of `found` whose crossing is within `tie` (relative) of `alpha`,
/// sorted by kind (stable: in their listed order within a kind).
pub(crate) fn active(found: &[(f64, Binding)], alpha: f64, tie: f64) -> Vec<Binding> {
    let tie = tie * alpha.max(f64::MIN_POSITIVE);
    let mut active: Vec<Binding> = found
        .iter()
        .filter(|f| f.0 <= alpha + tie)
        .map(|f| f.1)
        .collect();
    active.sort_by_key(|b| b.kind);
    active
}

#[cfg(test)]
mod tests {
    //! The one closed form against a dense scan of the families' own margins (the
    //! functions the continuation evaluates, or the constraint's definition written
    //! out here) along random linear paths, each first sign change located by
    //! bisection: every family's crossing, whichever binds.

    use super::*;
    use crate::contact::ContactModel;
    use crate::grasp::contact_frame;
    use crate::object::FeContacts;
    use crate::object::fe_rod::{FeRod, RodMaterial, SectionShape};
    use nalgebra::{Isometry3, Point3, Vector3};

    /// SplitMix64: a seeded, platform-independent stream in [0, 1).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.next()
        }
    }

    /// Upper end of the scans and of the stress bisection (units of alpha).
    const TOP: f64 = 1e3;

    /// The first alpha in (0, `top`] at which `margin` is negative: a scan of `n`
    /// steps, then bisection to the last bit; infinite if none.
    fn scan_root(margin: &mut dyn FnMut(f64) -> f64, top: f64, n: usize) -> f64 {
        let mut prev = 0.0;
        for k in 1..=n {
            let a = top * k as f64 / n as f64;
            if margin(a) < 0.0 {
                let (mut lo, mut hi) = (prev, a);
                loop {
                    let mid = 0.5 * (lo + hi);
                    if mid <= lo || mid >= hi {
                        return hi;
                    }
                    if margin(mid) < 0.0 {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
            }
            prev = a;
        }
        f64::INFINITY
    }

    fn at(f0: &DVector<f64>, df: &DVector<f64>, a: f64) -> DVector<f64> {
        f0 + df * a
    }

    /// Check every crossing of `found` against the scan of its margin; returns the
    /// number of finite crossings per kind.
    fn check(
        found: &[(f64, Binding)],
        margin: &mut dyn FnMut(&Binding, f64) -> f64,
        counts: &mut std::collections::BTreeMap<ConstraintKind, usize>,
    ) {
        for (c, b) in found {
            let top = if c.is_finite() { 2.0 * c } else { TOP };
            let root = scan_root(&mut |a| margin(b, a), top, 20_000);
            if c.is_finite() {
                assert!(
                    (root - c).abs() <= 1e-9 * c,
                    "{b:?}: closed form {c}, scan {root}"
                );
                *counts.entry(b.kind).or_default() += 1;
            } else {
                assert!(root.is_infinite(), "{b:?}: closed form never, scan {root}");
            }
        }
    }

    #[test]
    fn every_family_crosses_where_its_margin_does() {
        let mut rng = Rng(0x5eed_c105_ed00_0001);
        let mut counts = std::collections::BTreeMap::new();
        let soft = ContactModel::Soft {
            torsional_compliance: 0.5,
            friction_length: 0.004,
        };
        let layout = ContactLayout::new(vec![ContactModel::Point, soft, ContactModel::Point]);
        let (m, nq) = (layout.dim(), 4);
        for _trial in 0..40 {
            let mu: Vec<f64> = (0..3).map(|_| rng.range(0.3, 1.0)).collect();
            // A start inside every cone: tangential and torsional parts at most 60 %
            // of the cone's reach.
            let mut f0 = DVector::zeros(m);
            for c in 0..3 {
                let o = layout.offset(c);
                let fz = rng.range(5.0, 15.0);
                let reach = 0.6 * mu[c] * fz;
                let (u, v) = (rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
                let s = reach * rng.next() / (u * u + v * v).sqrt().max(1e-3);
                f0[o] = s * u;
                f0[o + 1] = s * v;
                f0[o + 2] = fz;
                if layout.model(c).is_soft() {
                    // |t| <= 0.6 reach + 0.3 reach.
                    f0[o + 3] = 0.004 * 0.3 * reach * rng.range(-1.0, 1.0);
                }
            }
            let df = DVector::from_fn(m, |k, _| {
                let scale = if layout.locate(k).1 == 3 { 0.004 } else { 1.0 };
                scale * rng.range(-1.0, 1.0)
            });
            let j = DMatrix::from_fn(m, nq, |_, _| rng.range(-0.05, 0.05));
            let q0: Vec<f64> = (0..nq).map(|_| rng.range(-0.5, 0.5)).collect();
            let dq: Vec<f64> = (0..nq).map(|_| rng.range(-0.02, 0.02)).collect();
            // Two-sided, one-sided and (the last) none.
            let limits = [
                (0, q0[0] - rng.range(0.1, 1.0), q0[0] + rng.range(0.1, 1.0)),
                (1, f64::NEG_INFINITY, q0[1] + rng.range(0.1, 1.0)),
                (2, q0[2] - rng.range(0.1, 1.0), f64::INFINITY),
            ];
            let tau = |f: &DVector<f64>, k: usize| (0..m).map(|r| j[(r, k)] * f[r]).sum::<f64>();
            let efforts: Vec<(usize, f64)> = (0..nq)
                .map(|k| (k, tau(&f0, k).abs() * rng.range(1.2, 3.0) + 0.05))
                .collect();
            let b = DMatrix::from_fn(m, m, |_, _| rng.range(-1.0, 1.0) * 1e-4);
            let c_obj = b.transpose() * &b;
            let energy_of = |f: &DVector<f64>| 0.5 * f.dot(&(&c_obj * f));
            let cdf = &c_obj * &df;
            let e0 = energy_of(&f0);
            let energy = EnergyPath {
                e0,
                e01: f0.dot(&cdf),
                e11: df.dot(&cdf),
                e_max: e0 * rng.range(1.5, 4.0),
            };
            let mut margin = |b: &Binding, a: f64| -> f64 {
                let f = at(&f0, &df, a);
                match b.kind {
                    ConstraintKind::Contact => {
                        contact::margin(&f.as_slice()[layout.range(b.contact.unwrap())], 1.0)
                    }
                    ConstraintKind::Friction => {
                        let c = b.contact.unwrap();
                        let fc = &f.as_slice()[layout.range(c)];
                        friction::margin(layout.model(c), mu[c], fc, 1.0)
                    }
                    ConstraintKind::Energy => energy::margin(energy_of(&f), energy.e_max),
                    ConstraintKind::JointLimit => {
                        let k = b.joint.unwrap();
                        let (_, lo, hi) = limits.iter().find(|l| l.0 == k).copied().unwrap();
                        let q = q0[k] + a * dq[k];
                        (q - lo).min(hi - q)
                    }
                    ConstraintKind::Effort => {
                        let k = b.joint.unwrap();
                        efforts[k].1 - tau(&f, k).abs()
                    }
                    kind => panic!("{kind:?} is not on this path"),
                }
            };
            for start in [StartRule::Checked, StartRule::Relative(1e-7)] {
                let path = LinearPath {
                    layout: &layout,
                    mu: &mu,
                    f0: &f0,
                    df: &df,
                    q0: &q0,
                    dq: &dq,
                    j: &j,
                    limits: &limits,
                    efforts: &efforts,
                    energy: Some(energy),
                    stress: None,
                    cap: TOP,
                    start,
                };
                let mut found = Vec::new();
                path.crossings(&mut found);
                // Per contact two, the energy, three limits, four efforts.
                assert_eq!(found.len(), 6 + 1 + 3 + 4);
                check(&found, &mut margin, &mut counts);
                // The first crossing is the least, and binds.
                let (alpha, binding) = first(&found, TOP, 1e-9);
                let least = found.iter().map(|f| f.0).fold(f64::INFINITY, f64::min);
                assert_eq!(alpha, least.min(TOP));
                if least <= TOP {
                    let own = found.iter().filter(|f| f.1 == binding).map(|f| f.0);
                    assert!(own.fold(f64::INFINITY, f64::min) <= least * (1.0 + 1e-9));
                }
            }
        }
        // Every family crossed somewhere (both start rules count).
        for kind in [
            ConstraintKind::Contact,
            ConstraintKind::Friction,
            ConstraintKind::Energy,
            ConstraintKind::JointLimit,
            ConstraintKind::Effort,
        ] {
            let k = counts.get(&kind).copied().unwrap_or(0);
            assert!(k >= 10, "{kind:?} crossed only {k} times");
        }
    }

    /// A contact on the surface of a round rod of diameter `d` at axial position `x`,
    /// at angle `phi` about the axis, pushing inward.
    fn round_contact(x: f64, phi: f64, d: f64) -> Isometry3<f64> {
        let out = Vector3::new(0.0, phi.cos(), phi.sin());
        contact_frame(
            Point3::from(Vector3::new(x, 0.0, 0.0) + out * (0.5 * d)),
            &-out,
            &Vector3::x(),
        )
    }

    #[test]
    fn stress_crosses_where_the_rods_own_measure_reaches_the_allowable_stress() {
        let mut rng = Rng(0x5eed_c105_ed00_0002);
        let mut counts = std::collections::BTreeMap::new();
        let d = 0.02;
        let pi = std::f64::consts::PI;
        // Two supports and a push at O's side, at angles about the axis (on the faces
        // for the rectangle), so that the sections bend in both planes and stretch.
        for (shape, phi) in [
            (SectionShape::Circle { d }, [0.3, 0.3 + pi, 0.5]),
            (
                SectionShape::Rectangle {
                    width: d,
                    height: d,
                },
                [0.0, pi, 0.5 * pi],
            ),
        ] {
            let mat = RodMaterial::from_poisson(1.5e10, 0.3).unwrap();
            let rod = FeRod::new(0.4, shape, mat, 20).unwrap();
            let x0 = vec![
                round_contact(-0.12, phi[0], d),
                round_contact(0.02, phi[1], d),
                round_contact(0.15, phi[2], d),
            ];
            let layout = ContactLayout::points(3);
            let fe0 = FeContacts::new(rod.clone(), &x0).unwrap();
            for _trial in 0..20 {
                let f0 = DVector::from_fn(9, |k, _| {
                    if k % 3 == 2 {
                        rng.range(2.0, 6.0)
                    } else {
                        rng.range(-1.0, 1.0)
                    }
                });
                let df = DVector::from_fn(9, |_, _| rng.range(-1.0, 1.0));
                // An allowable stress 1.5 to 4 times the start's largest.
                let s0 = fe0.max_stress(&x0, &x0, f0.as_slice()).stress;
                let allow = s0 * rng.range(1.5, 4.0);
                let fe = FeContacts::new(rod.clone().with_allowable_stress(allow).unwrap(), &x0)
                    .unwrap();
                let maps = stress::SectionMaps::new(&fe, &x0, &layout, &x0);
                let margin_at = |k: usize, a: f64| {
                    1.0 - fe.stress_at(k, &x0, &x0, at(&f0, &df, a).as_slice()).0 / allow
                };
                let j = DMatrix::zeros(9, 0);
                for (sections, start) in [
                    (
                        stress::Sections::AtFrames {
                            fe: &fe,
                            x0_oc: &x0,
                            frames: &x0,
                        },
                        StartRule::Checked,
                    ),
                    (stress::Sections::Maps(&maps), StartRule::Relative(1e-7)),
                ] {
                    let path = LinearPath {
                        layout: &layout,
                        mu: &[1.0; 3],
                        f0: &f0,
                        df: &df,
                        q0: &[],
                        dq: &[],
                        j: &j,
                        limits: &[],
                        efforts: &[],
                        energy: None,
                        stress: Some(sections),
                        cap: TOP,
                        start,
                    };
                    let mut found = Vec::new();
                    path.crossings(&mut found);
                    let stress: Vec<(f64, Binding)> = found
                        .into_iter()
                        .filter(|f| f.1.kind == ConstraintKind::Stress)
                        .collect();
                    // Sections are the contacts' and O's from either side; the maps
                    // leave out a contact at O (none here).
                    assert_eq!(stress.len(), FeContacts::sections(3));
                    for (k, s) in stress.iter().enumerate() {
                        assert_eq!(s.1.contact, if k < 3 { Some(k) } else { None });
                        let mut by_index = |_: &Binding, a: f64| margin_at(k, a);
                        check(&[*s], &mut by_index, &mut counts);
                    }
                }
            }
        }
        let k = counts.get(&ConstraintKind::Stress).copied().unwrap_or(0);
        assert!(k >= 40, "stress crossed only {k} times");
    }
}
