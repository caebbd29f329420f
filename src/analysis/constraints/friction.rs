//! Friction (docs/model.md section 5.1 item 1, section 11.3): each contact's force stays
//! in its cone, |t_i| <= mu_i f_z,i, with t_i the cone vector of the contact's model:
//! (f_x, f_y) for a point contact (Coulomb's cone), (f_x, f_y, m_n / e) for a soft one
//! (the elliptic soft-finger cone). Its margin, its first crossing on a linear path,
//! its second-order cone for the programme, and the squeeze pattern's check.

use super::roots::{AtStart, first_crossing};
use super::rows::{Cone, Family, Form, Row};
use crate::contact::ContactModel;

/// What the constraint is called in reports.
pub(crate) const LABEL: &str = "friction";

/// Length |t_i| of the cone vector of components `f` (N; the contact's dimension,
/// contact frame).
#[inline]
pub(crate) fn tangent_norm(model: &ContactModel, f: &[f64]) -> f64 {
    let (t, _) = model.cone_tangent(f);
    (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt()
}

/// Margin (mu f_z - |t|) / f_scale: >= 0 inside the cone (dimensionless).
#[inline]
pub(crate) fn margin(model: &ContactModel, mu: f64, f: &[f64], f_scale: f64) -> f64 {
    model.friction_margin(mu, f) / f_scale
}

/// The first alpha at which f0 + alpha f1 (the contact's components) leaves the cone:
/// |t(alpha)|^2 = mu^2 f_z(alpha)^2 (quadratic, t linear in f), or the normal force
/// changes sign (the cone's quadratic also holds on the opposite nappe). `start_q` and
/// `start_z` say how an excess at alpha = 0 is read for the quadratic (N^2) and for the
/// normal force (N).
pub(crate) fn crossing(
    model: &ContactModel,
    mu: f64,
    f0: &[f64],
    f1: &[f64],
    start_q: AtStart,
    start_z: AtStart,
) -> f64 {
    let (t0, _) = model.cone_tangent(f0);
    let (t1, _) = model.cone_tangent(f1);
    let (z0, z1) = (f0[2], f1[2]);
    let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let mu2 = mu * mu;
    let cone = first_crossing(
        dot(&t1, &t1) - mu2 * z1 * z1,
        2.0 * (dot(&t0, &t1) - mu2 * z0 * z1),
        dot(&t0, &t0) - mu2 * z0 * z0,
        start_q,
    );
    let zero = if mu > 0.0 {
        first_crossing(0.0, -z1, -z0, start_z)
    } else {
        f64::INFINITY
    };
    cone.min(zero)
}

/// The programme's second-order cone of a contact (docs/model.md section 6): the
/// components (index within the contact, factor) whose scaled values form
/// (mu f_z, f_x, f_y[, m_n / e]) in the cone; `count` of them are used (3 or 4).
pub(crate) fn cone_rows(model: &ContactModel, mu: f64) -> ([(usize, f64); 4], usize) {
    match model {
        ContactModel::Point => ([(2, mu), (0, 1.0), (1, 1.0), (0, 0.0)], 3),
        ContactModel::Soft {
            friction_length, ..
        } => ([(2, mu), (0, 1.0), (1, 1.0), (3, 1.0 / friction_length)], 4),
    }
}

/// The programme's friction cone of the contact at `offset` (docs/model.md sections 6
/// and 11.3): (mu f_z, f_x, f_y) in the second-order cone (N) for a point contact,
/// (mu f_z, f_x, f_y, m_n / e) for a soft one (the elliptic soft-finger cone, exact),
/// from [`cone_rows`].
pub(crate) fn rows(model: &ContactModel, mu: f64, offset: usize) -> Family {
    let (parts, count) = cone_rows(model, mu);
    Family {
        forms: parts[..count]
            .iter()
            .map(|&(k, s)| Form::Component(offset + k, s))
            .collect(),
        groups: vec![(Cone::SecondOrder, (0..count).map(Row::form).collect())],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SOFT: ContactModel = ContactModel::Soft {
        torsional_compliance: 0.5,
        friction_length: 0.004,
    };

    #[test]
    fn a_tangential_ramp_leaves_the_cone_where_coulomb_says() {
        // f_z = 10 N, mu = 0.5, f_x = alpha: |f_x| = 5 N at alpha = 5.
        let a = crossing(
            &ContactModel::Point,
            0.5,
            &[0.0, 0.0, 10.0],
            &[1.0, 0.0, 0.0],
            AtStart::Checked,
            AtStart::Checked,
        );
        assert!((a - 5.0).abs() < 1e-14, "{a}");
        // A soft contact under a moment ramp: m_n / e = mu f_z at m_n = 0.02 N m.
        let a = crossing(
            &SOFT,
            0.5,
            &[0.0, 0.0, 10.0, 0.0],
            &[0.0, 0.0, 0.0, 1.0],
            AtStart::Checked,
            AtStart::Checked,
        );
        assert!((a - 0.02).abs() < 1e-16, "{a}");
        // The margin is zero there, by the contact model's own formula.
        let m = margin(&SOFT, 0.5, &[0.0, 0.0, 10.0, 0.02], 1.0);
        assert!(m.abs() < 1e-14, "{m}");
    }

    #[test]
    fn cone_rows_scale_the_moment_by_the_friction_length() {
        let (rows, k) = cone_rows(&SOFT, 0.5);
        assert_eq!(k, 4);
        let f = [3.0, 4.0, 10.0, 0.02];
        let v: Vec<f64> = rows[..k].iter().map(|&(c, s)| s * f[c]).collect();
        // (mu f_z, f_x, f_y, m_n / e) = (5, 3, 4, 5): |(3, 4, 5)| > 5, outside, as the
        // margin says.
        for (got, want) in v.iter().zip([5.0, 3.0, 4.0, 5.0]) {
            assert!((got - want).abs() < 1e-12, "{v:?}");
        }
        assert!(margin(&SOFT, 0.5, &f, 1.0) < 0.0);
        assert_eq!(cone_rows(&ContactModel::Point, 0.5).1, 3);
    }
}
