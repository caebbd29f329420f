//! Checks of what a library user hands the analysis directly (a [`Grasp`] built in
//! code, [`Settings`], a [`Squeeze`], a [`Direction`]), so that the API, like the file
//! loaders, answers bad input with a typed [`Error::Input`] naming the argument and
//! field, instead of a panic, a hang or a NaN. The files are checked by their loaders
//! with the same bounds (the constants below), and name their own fields.
//!
//! The checks allocate nothing unless they fail: they run at the start of every
//! alpha_max evaluation (tests/no_alloc.rs counts allocations of the path).

use super::{Direction, Grasp, Settings, Squeeze};
use crate::error::{Error, Result, Source};

/// Smallest allowed `step_tolerance`: the continuation's error estimate (a difference
/// of two force increments relative to the preload) has a round-off floor near 1e-13;
/// below about 1e-10 step control cannot meet the tolerance and the path takes
/// millions of steps at the smallest step.
pub const STEP_TOLERANCE_MIN: f64 = 1e-10;
/// Largest allowed `step_tolerance`: a local error of 10 % of the preload per step is
/// no control at all.
pub const STEP_TOLERANCE_MAX: f64 = 0.1;
/// Largest allowed `alpha_tolerance` (relative width of the final bracket).
pub const ALPHA_TOLERANCE_MAX: f64 = 0.1;
/// Largest number of preload increments: each one is an inverse-kinematics solve, and
/// 10 (the default) already follows the paper's deformations to round-off.
pub const PRELOAD_STEPS_MAX: usize = 10_000;
/// Largest norm of a disturbance direction, relative to the search ceiling: the
/// product |d| alpha_cap bounds the load (N, N m) the continuation may apply, and
/// beyond 1e12 N it leaves the range where f64 forces, deflections and their squares
/// (energies) stay finite.
pub const LOAD_MAX: f64 = 1e12;

/// The Euclidean norm of `v` without overflow or underflow of the squares (a vector
/// of components 1e200 has norm 1.7e200, not infinity; one of 1e-200 is not zero).
pub fn scaled_norm(v: &[f64]) -> f64 {
    let m = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if m == 0.0 || !m.is_finite() {
        return m;
    }
    m * v.iter().map(|x| (x / m) * (x / m)).sum::<f64>().sqrt()
}

/// What is wrong with a value that must be a finite, normal number > 0 (a servo gain,
/// a Young modulus, a second moment of area), if anything. A subnormal value (below
/// 2.2e-308) passes "finite and > 0", but its reciprocal, the compliance it stands for,
/// overflows to infinity; the failure would then surface far from the field that
/// caused it.
pub fn normal_positive_problem(v: f64) -> Option<&'static str> {
    if !(v.is_finite() && v > 0.0) {
        Some("must be finite and > 0")
    } else if v < f64::MIN_POSITIVE {
        Some(
            "is subnormal (below 2.2250738585072014e-308): its reciprocal, a compliance, is not finite",
        )
    } else {
        None
    }
}

/// What is wrong with a servo gain k_p (N m/rad or N/m), if anything: the rule of
/// [`normal_positive_problem`] (its compliance 1/k_p must be finite). The hand file,
/// the scenario's `contact[i].kp` and [`check_grasp`] all apply it.
pub fn gain_problem(k: f64) -> Option<&'static str> {
    normal_positive_problem(k)
}

/// A number for an error message: as Rust prints it in the usual range, in exponent
/// form when it is tiny or huge (a subnormal gain would otherwise print as 324 digits).
pub fn show(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && a.is_finite() && !(1e-4..1e16).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Smallest and largest magnitude allowed for the largest component of an explicit
/// squeeze pattern. The pattern is a direction only (it is normalised so that the
/// hardest push is 1), but its projection onto null(G) sums squares of its entries
/// first: from 1e-100 to 1e100 they stay finite and normal with a margin of 1e100
/// either way.
pub const PATTERN_RANGE: (f64, f64) = (1e-100, 1e100);

/// What is wrong with an explicit squeeze pattern for contacts laid out by `layout`,
/// if anything: one finite value per component (3 per point contact, 4 per soft one,
/// the moment about the normal last), a largest magnitude within [`PATTERN_RANGE`],
/// and at least one contact that pushes (a positive normal component). The scenario
/// loader and [`check_squeeze`] both apply it.
pub fn pattern_problem(p: &[f64], layout: &crate::contact::ContactLayout) -> Option<String> {
    if p.len() != layout.dim() {
        return Some(if layout.any_soft() {
            format!(
                "expected {} values (3 per point contact, 4 per soft contact: f_x, f_y, f_z, m_n), got {}",
                layout.dim(),
                p.len()
            )
        } else {
            format!(
                "expected {} values (3 per contact), got {}",
                layout.dim(),
                p.len()
            )
        });
    }
    if p.iter().any(|v| !v.is_finite()) {
        return Some("must be finite".into());
    }
    let (lo, hi) = PATTERN_RANGE;
    let size = p.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if !(lo..=hi).contains(&size) {
        return Some(format!(
            "its largest magnitude {size:e} lies outside [{lo:e}, {hi:e}]: the pattern is a direction only (normalised so that the hardest push is 1), scale it towards 1"
        ));
    }
    if (0..layout.n()).all(|i| p[layout.offset(i) + 2] <= 0.0) {
        return Some("no contact pushes (every normal component is <= 0)".into());
    }
    None
}

fn bad(field: &str, message: String) -> Error {
    Error::input(Source::Api, field, message)
}

/// An input error of a value handed to the library in code (field as named there).
pub(crate) fn api_error(field: &str, message: String) -> Error {
    bad(field, message)
}

fn positive(field: &str, v: f64, unit: &str) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(bad(field, format!("{v}{unit} must be finite and > 0")))
    }
}

fn non_negative(field: &str, v: f64, unit: &str) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(bad(field, format!("{v}{unit} must be finite and >= 0")))
    }
}

/// Check analysis settings: a finite positive ceiling, tolerances within the ranges
/// above, at least one and at most [`PRELOAD_STEPS_MAX`] preload increments.
pub fn check_settings(s: &Settings) -> Result<()> {
    positive("settings.alpha_cap", s.alpha_cap, "")?;
    if !(s.alpha_tolerance > 0.0 && s.alpha_tolerance <= ALPHA_TOLERANCE_MAX) {
        return Err(bad(
            "settings.alpha_tolerance",
            format!(
                "{} must lie in (0, {ALPHA_TOLERANCE_MAX}] (relative width of the bracket on alpha_max)",
                s.alpha_tolerance
            ),
        ));
    }
    if !(STEP_TOLERANCE_MIN..=STEP_TOLERANCE_MAX).contains(&s.step_tolerance) {
        return Err(bad(
            "settings.step_tolerance",
            format!(
                "{} must lie in [{STEP_TOLERANCE_MIN:e}, {STEP_TOLERANCE_MAX}] (local error per step relative to the preload)",
                s.step_tolerance
            ),
        ));
    }
    if !(1..=PRELOAD_STEPS_MAX).contains(&s.preload_steps) {
        return Err(bad(
            "settings.preload_steps",
            format!("{} must lie in [1, {PRELOAD_STEPS_MAX}]", s.preload_steps),
        ));
    }
    Ok(())
}

/// Check a grasp built in code: one gain per joint variable (finite, > 0), one
/// friction coefficient per contact (finite, >= 0), distinct fingers of the hand, pads
/// with finite non-negative radius and compliances, a finite object pose and contact
/// frames, a finite compliance C_obj and an energy limit E_max > 0 (may be infinite).
pub fn check_grasp(g: &Grasp) -> Result<()> {
    let hand = g.hand;
    let n = g.fingers.len();
    if n == 0 {
        return Err(bad("grasp.fingers", "the grasp has no contact".into()));
    }
    if g.object.x0_oc.len() != n || g.mu.len() != n {
        return Err(bad(
            "grasp",
            format!(
                "{n} contacts (fingers), but {} contact frames and {} friction coefficients",
                g.object.x0_oc.len(),
                g.mu.len()
            ),
        ));
    }
    if g.kp.len() != hand.nq() {
        return Err(bad(
            "grasp.kp",
            format!(
                "expected {} gains (one per joint variable), got {}",
                hand.nq(),
                g.kp.len()
            ),
        ));
    }
    for (i, &k) in g.fingers.iter().enumerate() {
        if k >= hand.fingers.len() || g.fingers[..i].contains(&k) {
            return Err(bad(
                "grasp.fingers",
                format!(
                    "contact {i}: finger index {k} is not a finger of the hand, or is used twice"
                ),
            ));
        }
        let pad = &hand.fingers[k].pad;
        non_negative("hand.pad.radius", pad.radius, " m")?;
        non_negative("hand.pad.c_normal", pad.c_normal, " m/N")?;
        non_negative("hand.pad.c_tangential", pad.c_tangential, " m/N")?;
        non_negative(
            "hand.finger.structural_compliance",
            hand.fingers[k].structural_compliance,
            " m/N",
        )?;
        if pad.p_tpad.iter().any(|v| !v.is_finite()) {
            return Err(bad("hand.pad.p_tpad", "must be finite (m)".into()));
        }
        non_negative("grasp.mu", g.mu[i], "")?;
        if let Some(m) = soft_contact_problem(g, k) {
            return Err(bad("hand.finger.contact", m));
        }
        let x = &g.object.x0_oc[i];
        if x.translation.vector.iter().any(|v| !v.is_finite())
            || x.rotation.coords.iter().any(|v| !v.is_finite())
        {
            return Err(bad(
                "grasp.object.x0_oc",
                format!("contact frame {i} is not finite"),
            ));
        }
    }
    for (j, &k) in g.kp.iter().enumerate() {
        if let Some(m) = gain_problem(k) {
            return Err(bad(
                &format!("grasp.kp[{j}]"),
                format!("{} N m/rad {m}", show(k)),
            ));
        }
    }
    if g.x_wo.translation.vector.iter().any(|v| !v.is_finite())
        || g.x_wo.rotation.coords.iter().any(|v| !v.is_finite())
    {
        return Err(bad("grasp.x_wo", "the object pose is not finite".into()));
    }
    // The object's kind decides which data it reads: a deformable one without its
    // compliance (fields set by hand) would fail deep in the path.
    let deformable = !g.object.is_rigid();
    match &g.object.c_obj {
        Some(c) if c.shape() != (3 * n, 3 * n) => {
            return Err(bad(
                "grasp.object.c_obj",
                format!(
                    "must be {0} x {0} (3 per contact), got {1} x {2}",
                    3 * n,
                    c.nrows(),
                    c.ncols()
                ),
            ));
        }
        None if deformable => {
            return Err(bad(
                "grasp.object.c_obj",
                "missing: a deformable object needs its compliance".into(),
            ));
        }
        _ => {}
    }
    if let crate::object::ObjectKind::Beam(_) = g.object.kind
        && n != 3
    {
        return Err(bad(
            "grasp.object",
            format!("a beam object has three contacts, the grasp has {n}"),
        ));
    }
    if let Some(c) = &g.object.c_obj
        && c.iter().any(|v| !v.is_finite())
    {
        return Err(bad(
            "grasp.object.c_obj",
            "has a non-finite entry (m/N)".into(),
        ));
    }
    if g.object.e_max.is_nan() || g.object.e_max <= 0.0 {
        return Err(bad(
            "grasp.object.e_max",
            format!("{} J must be > 0 (infinite for no limit)", g.object.e_max),
        ));
    }
    Ok(())
}

/// Check a squeeze: lambda finite and > 0, a pattern (if any) that passes
/// [`pattern_problem`].
pub fn check_squeeze(s: &Squeeze, layout: &crate::contact::ContactLayout) -> Result<()> {
    positive("squeeze.lambda", s.lambda, " N")?;
    if let Some(p) = &s.pattern
        && let Some(m) = pattern_problem(p, layout)
    {
        return Err(bad("squeeze.pattern", m));
    }
    Ok(())
}

/// Check the inputs of one disturbance path (alpha_max, its linear mode, or
/// integrate_to): the grasp, the settings and the direction.
pub fn check_path(grasp: &Grasp, dir: &Direction, settings: &Settings) -> Result<()> {
    check_grasp(grasp)?;
    check_settings(settings)?;
    check_direction(dir, settings)
}

/// Check a disturbance direction against the settings it is evaluated with: finite,
/// nonzero, and with |d| alpha_cap <= [`LOAD_MAX`].
pub fn check_direction(d: &Direction, settings: &Settings) -> Result<()> {
    match direction_problem(d, settings.alpha_cap) {
        None => Ok(()),
        Some(m) => Err(bad("direction", m)),
    }
}

/// What is wrong with direction `d` under the ceiling `alpha_cap`, if anything (for
/// loaders that name their own field).
pub fn direction_problem(d: &Direction, alpha_cap: f64) -> Option<String> {
    let w = &d.wrench_w;
    if w.iter().any(|v| !v.is_finite()) {
        return Some("has a non-finite component".into());
    }
    let norm = scaled_norm(w.as_slice());
    if norm == 0.0 {
        return Some("is the zero vector: a direction needs a nonzero component".into());
    }
    // A NaN product (a NaN ceiling) fails too.
    let load = norm * alpha_cap;
    if load.is_nan() || load > LOAD_MAX {
        return Some(format!(
            "|d| alpha_cap = {norm:e} x {alpha_cap:e} exceeds {LOAD_MAX:e} (N, N m): scale the direction or lower alpha_cap"
        ));
    }
    None
}

/// What is wrong with finger `k`'s contact model on grasp `g`'s object, if anything:
/// soft-finger contacts (docs/model.md section 11.3) need an object whose contact
/// frames do not turn with the forces (rigid or compliance matrix); on the paper's
/// beam and the FE rod the torsional moment would load the object in a way their
/// models do not carry (the beam's frames turn with its slope, the rod's sections
/// twist), so they are refused rather than silently wrong. A soft contact's data must
/// also be finite: c_r >= 0 and e > 0.
pub fn soft_contact_problem(g: &Grasp, k: usize) -> Option<String> {
    let f = &g.hand.fingers[k];
    let crate::contact::ContactModel::Soft {
        torsional_compliance: c_r,
        friction_length: e,
    } = f.contact
    else {
        return None;
    };
    if !(c_r.is_finite() && c_r >= 0.0) {
        return Some(format!(
            "finger '{}': torsional_compliance {c_r} must be finite and >= 0 rad/(N m)",
            f.name
        ));
    }
    if !(e.is_finite() && e > 0.0) {
        return Some(format!(
            "finger '{}': friction_length {e} must be a finite length > 0 (m)",
            f.name
        ));
    }
    match g.object.kind {
        crate::object::ObjectKind::Rigid | crate::object::ObjectKind::Matrix => None,
        crate::object::ObjectKind::Beam(_) => Some(format!(
            "finger '{}' has a soft-finger contact, which the paper's beam model does not support (its contact frames turn with the beam's slope and it carries no torsion): use contact = \"point\" for this finger, or a rigid or compliance-matrix object",
            f.name
        )),
        crate::object::ObjectKind::Fe(_) => Some(format!(
            "finger '{}' has a soft-finger contact, which the FE rod model does not support yet (its sections would twist under the moment about the normal): use contact = \"point\" for this finger, or a rigid or compliance-matrix object",
            f.name
        )),
    }
}
