//! The legend under the three views: the scene's title, the hand, variant, squeeze
//! (N) and mode, the direction and its alpha_max (N) with the binding constraint, the
//! colour key of forces (with the arrows' scale, mm per N), cones and the deflected
//! axis (mm), the scene's notes and the units (m, N; all in W).

use super::{BINDING, DEFORMED, DIRECTION, LIMIT, PRELOAD};
use crate::view::Scene;
use crate::view::html::sig;

/// Short engineering text of a number with its unit.
fn qty(v: f64, unit: &str) -> String {
    format!("{} {unit}", sig(v, 4))
}

/// The legend's lines: a colour key (if any) and a text.
pub(super) fn legend(scene: &Scene) -> Vec<(Option<&'static str>, String)> {
    let mut lines: Vec<(Option<&'static str>, String)> = Vec::new();
    lines.push((None, scene.title.clone()));
    lines.push((
        None,
        format!(
            "hand {}, {}, squeeze lambda = {}, {} mode",
            scene.hand,
            scene.variant,
            qty(scene.lambda, "N"),
            scene.mode
        ),
    ));
    match &scene.direction {
        Some(d) => lines.push((
            Some(DIRECTION),
            format!(
                "disturbance d = {} (direction {} of {}), at O's origin: alpha_max = {}, limited by {}",
                d.name,
                d.index,
                scene.directions.len(),
                qty(d.alpha_max, "N"),
                d.binding.label
            ),
        )),
        None => lines.push((None, "no disturbance direction: preload only".into())),
    }
    lines.push((
        Some(PRELOAD),
        format!(
            "contact forces at the preload (finger on object), arrows 1 N = {} mm",
            sig(scene.scales.force * 1e3, 3)
        ),
    ));
    if scene.direction.is_some() {
        lines.push((
            Some(LIMIT),
            "contact forces at the limit state (alpha = alpha_max)".into(),
        ));
    }
    lines.push((
        Some(BINDING),
        "binding contact (its cone and point); cones: friction cones, half-angle atan(mu), apex at the contact".into(),
    ));
    if scene.object.deformed_axis.len() > 1 {
        lines.push((
            Some(DEFORMED),
            format!(
                "beam axis deflected at the limit, exaggerated x{} (largest true deflection {})",
                sig(scene.object.exaggeration, 3),
                qty(scene.object.max_deflection * 1e3, "mm")
            ),
        ));
    }
    lines.push((None, format!("object: {}", scene.object.note)));
    for n in &scene.notes {
        if *n != scene.object.note {
            lines.push((None, n.clone()));
        }
    }
    lines.push((None, "units: m, N; all in W (the palm frame)".into()));
    lines
}
