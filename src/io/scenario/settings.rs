//! The `[squeeze]`, `[analysis]` and `[[direction]]` tables: what the analysis is
//! asked to do (N, rad, m), checked by the same rules as the library's settings.

use super::*;
use crate::hand::HandModel;

/// The `[squeeze]` table: lambda (N), the pattern over the contacts' force components
/// (the same rule as the library's check of a squeeze) and the preload steps, which
/// it sets in `settings`.
pub(super) fn check_squeeze(
    s: &SqueezeEntry,
    model: &HandModel,
    fingers: &[usize],
    settings: &mut Settings,
    bad: &Bad,
) -> Result<()> {
    if !(s.lambda.is_finite() && s.lambda > 0.0) {
        return Err(bad(
            "squeeze.lambda",
            format!("{} N must be finite and > 0", s.lambda),
        ));
    }
    // The same rule as the library's check of a squeeze.
    if let Some(p) = &s.pattern
        && let Some(m) = pattern_problem(
            p,
            &crate::contact::ContactLayout::of_fingers(model, fingers),
        )
    {
        return Err(bad("squeeze.pattern", m));
    }
    if let Some(n) = s.steps {
        if !(1..=PRELOAD_STEPS_MAX).contains(&n) {
            return Err(bad(
                "squeeze.steps",
                format!("{n} must lie in [1, {PRELOAD_STEPS_MAX}] (preload increments)"),
            ));
        }
        settings.preload_steps = n;
    }
    Ok(())
}

/// `analysis.rolling` (default off): rolling needs the surface's curvature at each
/// contact, and is not the paper's model (docs/model.md 11.4).
pub(super) fn analysis_rolling(
    a: &AnalysisEntry,
    has_shape: bool,
    object: &ObjectSpec,
    bad: &Bad,
) -> Result<bool> {
    let rolling = a.rolling.unwrap_or(false);
    if rolling {
        if !has_shape {
            return Err(bad(
                "analysis.rolling",
                "rolling at the contacts needs the object's surface: give the object a shape (object.shape), or a beam".into(),
            ));
        }
        if matches!(object, ObjectSpec::Beam { fe: None, .. }) {
            return Err(bad(
                "analysis.rolling",
                "the paper's beam model (object.model = \"paper\") keeps each contact at one material point, as the paper does: rolling applies to the FE rod (object.model = \"fe\") and to objects with a shape".into(),
            ));
        }
    }
    Ok(rolling)
}

/// `analysis.mode`: whether alpha_max is the linear estimate rather than the
/// continuation (the default).
pub(super) fn analysis_mode(a: &AnalysisEntry, bad: &Bad) -> Result<bool> {
    match a.mode.as_deref() {
        None | Some("continuation") => Ok(false),
        Some("linear") => Ok(true),
        Some(m) => Err(bad(
            "analysis.mode",
            format!("'{m}' is not \"continuation\" or \"linear\""),
        )),
    }
}

/// The solver's tolerances and cap in `[analysis]`, set in `settings`: the
/// dimensionless ones by fixed ranges, the physical ones (m) by this grasp's scale.
pub(super) fn analysis_tolerances(
    a: &AnalysisEntry,
    x_wo: &Isometry3<f64>,
    x0_oc: &[Isometry3<f64>],
    settings: &mut Settings,
    bad: &Bad,
) -> Result<()> {
    // Ranges: crate::analysis::validate says why (a tolerance below round-off makes
    // the path endless, one near 1 is no control).
    for (name, v, slot, lo, hi) in [
        (
            "analysis.alpha_cap",
            a.alpha_cap,
            &mut settings.alpha_cap,
            f64::MIN_POSITIVE,
            f64::MAX,
        ),
        (
            "analysis.alpha_tolerance",
            a.alpha_tolerance,
            &mut settings.alpha_tolerance,
            f64::MIN_POSITIVE,
            ALPHA_TOLERANCE_MAX,
        ),
        (
            "analysis.step_tolerance",
            a.step_tolerance,
            &mut settings.step_tolerance,
            STEP_TOLERANCE_MIN,
            STEP_TOLERANCE_MAX,
        ),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(name, format!("{v} must be finite and > 0")));
            }
            if !(lo..=hi).contains(&v) {
                return Err(bad(name, format!("{v} must lie in [{lo:e}, {hi:e}]")));
            }
            *slot = v;
        }
    }
    // Physical tolerances (m): the floor is the round-off at this grasp's scale.
    let scale = crate::analysis::grasp_scale(x_wo, x0_oc);
    for (name, v, slot) in [
        (
            "analysis.ik_tolerance",
            a.ik_tolerance,
            &mut settings.ik_tolerance,
        ),
        (
            "analysis.track_tolerance",
            a.track_tolerance,
            &mut settings.track_tolerance,
        ),
    ] {
        if let Some(v) = v {
            if let Some(m) = crate::analysis::tolerance_problem(v, scale) {
                return Err(bad(name, m));
            }
            *slot = Some(v);
        }
    }
    Ok(())
}

/// `analysis.q_start`, the posture the preload starts from (rad or m, checked against
/// the hand's joints and limits); the middle of the limits when not given.
pub(super) fn start_configuration(
    a: &AnalysisEntry,
    model: &HandModel,
    src: &Source,
) -> Result<Vec<f64>> {
    Ok(match &a.q_start {
        None => model.mid_configuration(),
        Some(q) => {
            crate::hand::check_configuration(model, q, true, src.clone(), "analysis.q_start")?;
            q.clone()
        }
    })
}

/// The `[[direction]]` entries: each a force (N) or a wrench (N, N m) per unit alpha in
/// W, checked against the cap on alpha, named by its `name` or by its components.
pub(super) fn directions(
    entries: &[DirectionEntry],
    alpha_cap: f64,
    bad: &Bad,
) -> Result<Vec<NamedDirection>> {
    let mut directions = Vec::new();
    for (i, d) in entries.iter().enumerate() {
        let field = format!("direction[{i}]");
        let direction = match (d.force, d.wrench) {
            (Some(f), None) => Direction::force(f),
            (None, Some(w)) => Direction::wrench(w),
            _ => {
                return Err(bad(
                    &field,
                    "give exactly one of force (3 values, N) or wrench (6 values, N and N m)"
                        .into(),
                ));
            }
        };
        let w = direction.wrench_w;
        if let Some(m) = direction_problem(&direction, alpha_cap) {
            return Err(bad(&field, m));
        }
        let name = d.name.clone().unwrap_or_else(|| {
            let v: Vec<String> = w
                .iter()
                .take(if d.force.is_some() { 3 } else { 6 })
                .map(|x| format!("{x:.3}"))
                .collect();
            format!("({})", v.join(", "))
        });
        directions.push(NamedDirection { name, direction });
    }
    Ok(directions)
}
