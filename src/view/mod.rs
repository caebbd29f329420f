//! Seeing a grasp: the data behind `graspwell show`, apart from its drawing.
//!
//! [`build_scene`] turns a scenario (and optionally a plan's chosen grasp, see
//! [`plan_file`]) into a plain, serialisable [`Scene`]: every URDF link with visual
//! geometry at its world pose, the object, the contact frames X_WC with their friction
//! cones, the contact forces at the preload and at the limit state of one disturbance
//! direction, the binding constraint, and the direction. Nothing physical is computed
//! here: the forces, frames and limit state are the library's own ([`preload`],
//! [`alpha_max`] and its [`LimitState`]), only re-expressed in W; so the HTML page
//! ([`html`]) and the static SVG ([`svg`]) draw exactly what `graspwell evaluate`
//! reports. Units SI (m, N, rad), every position and vector in W unless named otherwise.
//!
//! What is drawn, in docs/model.md's terms: the contact frames X_WC and pads (sections
//! 1.1 and 1.4), the forces at the end of the preload (section 4.3) and at the limit
//! state (section 5.3), the friction cones of the friction constraint (section 5.1), the
//! binding constraint (section 5.3) and a beam's deflected axis (section 3.3).
//!
//! [`LimitState`]: crate::analysis::LimitState

pub mod html;
mod links;
mod object;
pub mod plan_file;
mod scene;
pub mod svg;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::analysis::{
    AlphaMax, ConstraintKind, Direction, Grasp, Preloaded, Workspace, alpha_max, alpha_max_linear,
    label, preload,
};
use crate::error::{Error, Result, Source};
use crate::hand::{HandData, forward_kinematics};
use crate::io::Scenario;

use links::link_views;
pub use links::{link_poses, resolve_mesh};
use object::object_view;
pub use scene::{
    BeamShape, BindingView, ContactView, Counts, DirectionSummary, DirectionView, Geometry,
    LinkView, ObjectView, PadView, Pose, Scales, Scene, TriMesh, Visual,
};

/// What to show.
#[derive(Debug, Clone, Default)]
pub struct ShowOptions {
    /// Index of the direction (None: the one with the smallest margin
    /// alpha_max / required).
    pub direction: Option<usize>,
    /// Factor on a flexible object's deflection (None: chosen so the largest
    /// deflection shows as 20 mm, at least 1).
    pub exaggeration: Option<f64>,
}

/// A direction to evaluate: from the scenario, or from the plan's task.
#[derive(Debug, Clone)]
pub struct ShowDirection {
    /// The direction's name.
    pub name: String,
    /// The wrench d (force N, moment N m, per unit alpha, in W).
    pub direction: Direction,
    /// Required magnitude s_j (units of alpha).
    pub required: f64,
}

/// Build the scene of the scenario's grasp, or of `plan`'s chosen grasp, with the
/// limit state of one direction.
///
/// Errors: the scenario's (an unreachable contact, ...), a direction index out of range
/// (naming the range), a plan that does not fit the scenario.
pub fn build_scene(
    sc: &Scenario,
    plan: Option<&plan_file::PlanChoice>,
    opts: &ShowOptions,
) -> Result<Scene> {
    // The grasp and its preload, exactly as `evaluate` (first column) or the planner
    // computes them.
    let (grasp, pre, lambda): (Grasp, Preloaded, f64) = match plan {
        Some(p) => {
            let g = crate::planner::PreparedGrasp::new(sc, &p.design).map_err(|e| {
                Error::input(
                    Source::File(p.path.clone()),
                    "result.best",
                    format!(
                        "the plan's grasp cannot be placed on {}: {e}",
                        sc.path.display()
                    ),
                )
            })?;
            (g.grasp, g.preloaded, p.design.lambda)
        }
        None => {
            let g = sc.grasp(sc.variants[0].young_modulus)?;
            let pre = preload(&g, &sc.squeeze, &sc.q_start, &sc.settings)
                .map_err(|e| sc.locate_error(e))?;
            (g, pre, sc.squeeze.lambda)
        }
    };
    let directions: Vec<ShowDirection> = match plan {
        Some(p) if !p.directions.is_empty() => p.directions.clone(),
        _ => sc
            .directions
            .iter()
            .map(|d| ShowDirection {
                name: d.name.clone(),
                direction: d.direction,
                required: 1.0,
            })
            .collect(),
    };
    if let Some(k) = opts.direction {
        if k >= directions.len() {
            let range = if directions.is_empty() {
                "there are none: the scenario has no [[direction]]".to_string()
            } else {
                format!(
                    "it must lie in 0 to {} ({} directions: {})",
                    directions.len() - 1,
                    directions.len(),
                    directions
                        .iter()
                        .enumerate()
                        .map(|(i, d)| format!("{i} '{}'", d.name))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            };
            return Err(Error::input(
                Source::CommandLine,
                "--direction",
                format!("{k} is out of range: {range}"),
            ));
        }
    }
    let mut ws = Workspace::new(&grasp);
    let run = |d: &ShowDirection, ws: &mut Workspace| -> Result<AlphaMax> {
        if sc.linear {
            alpha_max_linear(&grasp, &pre, &d.direction, &sc.settings, ws)
        } else {
            alpha_max(&grasp, &pre, &d.direction, &sc.settings, ws)
        }
        .map_err(|e| sc.locate_error(e))
    };
    let mut results = Vec::with_capacity(directions.len());
    for d in &directions {
        results.push(run(d, &mut ws)?);
    }
    let chosen = opts.direction.or_else(|| {
        (0..results.len()).min_by(|&a, &b| {
            let m = |k: usize| results[k].alpha_max / directions[k].required;
            m(a).total_cmp(&m(b))
        })
    });
    // Re-run the chosen direction last: the workspace then holds its limit state, whose
    // deformed contact frames turn the limit's forces into W.
    let limit = match chosen {
        Some(k) => {
            let r = run(&directions[k], &mut ws)?;
            // Force components by the contact layout (a soft contact's m_n follows its
            // force in the workspace, docs/model.md section 11.3).
            let lay = &ws.eval.grasp.layout;
            let exact = r == results[k]
                && r.limit.f_c.iter().enumerate().all(|(i, f)| {
                    let o = lay.offset(i);
                    (0..3).all(|a| f[a].to_bits() == ws.eval.f_c[o + a].to_bits())
                });
            if !exact {
                return Err(Error::Internal(
                    "show: the workspace does not hold the limit state of the direction shown"
                        .into(),
                ));
            }
            Some((k, r, ws.eval.frames.clone()))
        }
        None => None,
    };

    let hand = grasp.hand;
    let n = grasp.n_contacts();
    let x_wo = pre.state.x_wo;
    let x_wo_limit = limit.as_ref().map(|(_, r, _)| {
        let d = r.limit.displacement;
        let rv = r.limit.rotation;
        x_wo * Isometry3::from_parts(
            Translation3::new(d[0], d[1], d[2]),
            UnitQuaternion::from_scaled_axis(Vector3::new(rv[0], rv[1], rv[2])),
        )
    });
    let binding = limit.as_ref().map(|(_, r, _)| r.binding);
    let mut contacts = Vec::with_capacity(n);
    for i in 0..n {
        let x_wc = x_wo * pre.frames[i];
        let f_c: [f64; 3] = pre.layout.force(&pre.f_c, i).into();
        let f_w = x_wc.rotation * Vector3::from(f_c);
        let (f_c_limit, f_w_limit, p_w_limit) = match (&limit, &x_wo_limit) {
            (Some((_, r, frames)), Some(xl)) => {
                let x = xl * frames[i];
                let fc = r.limit.f_c[i];
                let fw = x.rotation * Vector3::from(fc);
                let p = x.translation.vector;
                (Some(fc), Some([fw.x, fw.y, fw.z]), Some([p.x, p.y, p.z]))
            }
            _ => (None, None, None),
        };
        contacts.push(ContactView {
            index: i,
            finger: hand.fingers[grasp.fingers[i]].name.clone(),
            mu: grasp.mu[i],
            x_wc: Pose::of(&x_wc),
            cone_half_angle: grasp.mu[i].atan(),
            f_c_preload: f_c,
            f_w_preload: [f_w.x, f_w.y, f_w.z],
            f_c_limit,
            f_w_limit,
            p_w_limit,
            binding: binding.is_some_and(|b| {
                b.contact == Some(i)
                    && matches!(b.kind, ConstraintKind::Friction | ConstraintKind::Contact)
            }),
        });
    }

    let mut data = HandData::new(hand);
    forward_kinematics(hand, &mut data, &pre.state.q);
    let mut notes = Vec::new();
    let links = link_views(sc, hand, &pre.state.q, &mut notes)?;
    let pads = grasp
        .fingers
        .iter()
        .map(|&f| {
            let p = data.p_wpad[f];
            PadView {
                finger: hand.fingers[f].name.clone(),
                centre: [p.x, p.y, p.z],
                radius: hand.fingers[f].pad.radius,
            }
        })
        .collect();
    let object = object_view(
        sc,
        &grasp,
        &x_wo,
        x_wo_limit.as_ref(),
        limit.as_ref().map(|(k, r, _)| (&directions[*k], r)),
        opts.exaggeration,
    );
    if object.cylinder.is_none() && object.mesh.is_none() {
        notes.push(object.note.clone());
    }

    let fmax = contacts
        .iter()
        .flat_map(|c| {
            let mut v = vec![c.f_w_preload];
            v.extend(c.f_w_limit);
            v
        })
        .map(|f| Vector3::from(f).norm())
        .fold(0.0, f64::max);
    // Forces drawn so that the largest arrow is about 40 mm, at a 1-2-5 scale.
    let force_scale = if fmax > 0.0 {
        nice_floor(0.04 / fmax)
    } else {
        1e-3
    };
    let direction = limit.as_ref().map(|(k, r, _)| {
        let d = &directions[*k];
        let w = d.direction.wrench_w;
        DirectionView {
            index: *k,
            name: d.name.clone(),
            wrench: [w[0], w[1], w[2], w[3], w[4], w[5]],
            required: d.required,
            alpha_max: r.alpha_max,
            binding: BindingView {
                kind: r.binding.kind,
                label: label(&r.binding, hand, &grasp.fingers),
                contact: r.binding.contact,
                joint: r.binding.joint.map(|j| hand.joints[j].name.clone()),
            },
            limit: r.limit.clone(),
        }
    });
    let summaries = directions
        .iter()
        .zip(&results)
        .enumerate()
        .map(|(i, (d, r))| DirectionSummary {
            index: i,
            name: d.name.clone(),
            alpha_max: r.alpha_max,
            required: d.required,
            binding_label: label(&r.binding, hand, &grasp.fingers),
        })
        .collect();
    if directions.is_empty() {
        notes.push("no disturbance direction: the preload only".into());
    }
    let counts = Counts {
        links: links.len(),
        visuals: links
            .iter()
            .flat_map(|l| &l.visuals)
            .filter(|v| !matches!(v.geometry, Geometry::Mesh { drawn: false, .. }))
            .count(),
        contacts: n,
        cones: n,
    };
    Ok(Scene {
        title: match plan {
            Some(p) => format!("{}: best grasp of {}", sc.path.display(), p.path.display()),
            None => format!("{}", sc.path.display()),
        },
        scenario: sc.path.display().to_string(),
        plan: plan.map(|p| p.path.display().to_string()),
        hand: hand.name.clone(),
        variant: sc.variants[0].label.clone(),
        mode: if sc.linear { "linear" } else { "continuation" },
        lambda,
        units: "SI: m, N (forces), N m (moments), rad; positions and vectors in W (the palm), poses X_WA with row-major R_WA",
        joint_order: hand.joints.iter().map(|j| j.name.clone()).collect(),
        q: pre.state.q.clone(),
        links,
        pads,
        object,
        contacts,
        direction,
        directions: summaries,
        scales: Scales {
            force: force_scale,
            cone_height: 0.02,
            direction: 0.06,
        },
        counts,
        notes,
    })
}

/// The largest 1, 2 or 5 times a power of ten not above `v` (> 0): a readable scale.
pub fn nice_floor(v: f64) -> f64 {
    let e = v.log10().floor();
    let base = 10f64.powf(e);
    let m = v / base;
    let k = if m >= 5.0 {
        5.0
    } else if m >= 2.0 {
        2.0
    } else {
        1.0
    };
    k * base
}

#[cfg(test)]
mod tests {
    use super::nice_floor;

    #[test]
    fn nice_floor_is_a_one_two_five_value_not_above() {
        for (v, want) in [(0.0042, 0.002), (7.0, 5.0), (1.0, 1.0), (350.0, 200.0)] {
            let got = nice_floor(v);
            assert!((got - want).abs() <= 1e-12 * want, "{v}: {got} != {want}");
        }
    }
}
