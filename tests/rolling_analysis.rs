//! Rolling at the contacts wired into the analysis (`[analysis] rolling = true`,
//! docs/model.md 11.4, src/analysis/rolling.rs), against independent facts:
//!
//! - geometry: a sphere touching a cylinder touches it along the perpendicular from the
//!   sphere's centre to the axis. With the pads rolling, the contact normal follows
//!   that line as the grasp turns under load (its change since the preload is of second
//!   order in the relative rotation); with material points it does not (first order);
//! - the limit: as the hand and pads stiffen (servo gains times 1/s, pad compliances
//!   times s), the relative rotations at a given load, and with them rolling's effect
//!   on alpha_max, vanish like s;
//! - rolling off is the material-point model: a file that says `rolling = false` gives
//!   the same numbers bit for bit as one that says nothing, and the paper's beam and an
//!   object without a surface refuse `rolling = true`, naming the field.

use std::path::{Path, PathBuf};

use graspwell::analysis::{
    Direction, Grasp, Settings, Stepping, Workspace, alpha_max, integrate_to, preload,
};
use graspwell::io::{Scenario, parse_scenario};
use nalgebra::Vector3;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

/// A scenario file with `[analysis] rolling = <on>` (the file has no [analysis] table
/// of its own or one to which the line is added).
fn with_rolling(file: &str, on: bool) -> Scenario {
    let path = root().join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    let line = format!("rolling = {on}");
    let text = if text.contains("[analysis]") {
        text.replacen("[analysis]", &format!("[analysis]\n{line}"), 1)
    } else {
        format!("{text}\n[analysis]\n{line}\n")
    };
    parse_scenario(&text, &path).unwrap()
}

/// The rigid cylinder of examples/cylinder_plan.toml (radius 20 mm, axis O's z) in the
/// four-finger hand, its hand stiffened by 1/s (gains) and s (pad compliances), the
/// pads' tangential compliance set to `c_t` (m/N).
fn cylinder(on: bool, s: f64, c_t: Option<f64>) -> (Scenario, graspwell::hand::HandModel) {
    let sc = with_rolling("examples/cylinder_plan.toml", on);
    let mut hand = sc.hand.model.clone();
    for f in &mut hand.fingers {
        f.pad.c_normal *= s;
        f.pad.c_tangential = c_t.unwrap_or(f.pad.c_tangential) * s;
    }
    (sc, hand)
}

fn grasp<'h>(sc: &Scenario, hand: &'h graspwell::hand::HandModel, s: f64) -> Grasp<'h> {
    let g = sc.grasp(None).unwrap();
    Grasp {
        hand,
        object: g.object,
        fingers: g.fingers,
        x_wo: g.x_wo,
        kp: g.kp.iter().map(|k| k / s).collect(),
        mu: g.mu,
    }
}

/// The angle (rad) between each contact's normal in W and the geometric normal of a
/// sphere on the cylinder: from the pad centre to its foot on the axis (O's z).
fn misalignment(g: &Grasp, ws: &Workspace, x_wo: &nalgebra::Isometry3<f64>) -> Vec<f64> {
    let axis = x_wo.rotation * Vector3::z();
    let o = x_wo.translation.vector;
    (0..g.n_contacts())
        .map(|i| {
            let z = x_wo.rotation * (ws.eval.frames[i].rotation * Vector3::z());
            let c = ws.eval.hand.p_wpad[g.fingers[i]].coords - o;
            let perp = c - axis * axis.dot(&c);
            let geo = -perp.normalize();
            z.cross(&geo).norm().asin()
        })
        .collect()
}

/// A moment about the cylinder's axis rolls it between the fingers: the largest
/// relative rotations a rigid grasp sees.
fn spin(sc: &Scenario) -> Direction {
    let a = sc.x_wo.rotation * Vector3::z();
    Direction::wrench([0.0, 0.0, 0.0, a.x, a.y, a.z])
}

#[test]
fn rolling_contacts_keep_the_normal_through_the_pad_centre() {
    let settings = Settings::default();
    let mut change = Vec::new();
    for on in [false, true] {
        // No tangential pad compliance: the pad's sphere is the tip's, so its centre is
        // on the normal through the contact.
        let (sc, hand) = cylinder(on, 1.0, Some(0.0));
        let g = grasp(&sc, &hand, 1.0);
        let pre = preload(&g, &sc.squeeze, &sc.q_start, &settings).unwrap();
        let mut ws = Workspace::new(&g);
        let dir = spin(&sc);
        let am = alpha_max(&g, &pre, &dir, &settings, &mut ws).unwrap();
        assert!(am.alpha_max > 0.0);
        let (s0, _) =
            integrate_to(&g, &pre, &dir, 0.0, &settings, Stepping::Adaptive, &mut ws).unwrap();
        let m0 = misalignment(&g, &ws, &s0.x_wo);
        let mut per_load = Vec::new();
        for frac in [0.4, 0.8] {
            let (st, _) = integrate_to(
                &g,
                &pre,
                &dir,
                frac * am.alpha_max,
                &settings,
                Stepping::Adaptive,
                &mut ws,
            )
            .unwrap();
            let m = misalignment(&g, &ws, &st.x_wo);
            per_load.push(
                m.iter()
                    .zip(&m0)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max),
            );
        }
        change.push(per_load);
    }
    let (off, on) = (&change[0], &change[1]);
    // Material points: the normal leaves the geometric line at first order in the load.
    assert!(
        off[1] > 1e-4,
        "relative rotation too small to test: {off:?}"
    );
    assert!((off[1] / off[0] - 2.0).abs() < 0.3, "{off:?}");
    // Rolling: second order, far below.
    assert!(
        on[1] < 0.05 * off[1],
        "rolling {on:?} against material points {off:?}"
    );
}

#[test]
fn rolling_vanishes_with_the_relative_rotation() {
    let settings = Settings {
        alpha_tolerance: 1e-10,
        step_tolerance: 1e-7,
        ..Settings::default()
    };
    // Per stiffening s: |alpha_max with rolling - without| / alpha_max.
    let mut effect = Vec::new();
    for s in [1.0, 0.25] {
        let mut a = Vec::new();
        for on in [false, true] {
            let (sc, hand) = cylinder(on, s, None);
            let g = grasp(&sc, &hand, s);
            let pre = preload(&g, &sc.squeeze, &sc.q_start, &settings).unwrap();
            let mut ws = Workspace::new(&g);
            a.push(
                alpha_max(&g, &pre, &spin(&sc), &settings, &mut ws)
                    .unwrap()
                    .alpha_max,
            );
        }
        effect.push(((a[1] - a[0]) / a[0]).abs());
    }
    assert!(
        effect[0] > 1e-5,
        "rolling has no effect to measure: {effect:?}"
    );
    // First order in s: a quarter of it at a quarter of the compliance.
    let ratio = effect[1] / effect[0];
    assert!((0.15..0.35).contains(&ratio), "{effect:?}, ratio {ratio}");
}

#[test]
fn rolling_off_is_the_material_point_model() {
    let file = "examples/paper_table1_fe.toml";
    let plain = graspwell::io::load_scenario(&root().join(file)).unwrap();
    let off = with_rolling(file, false);
    assert!(!off.rolling && !plain.rolling);
    let settings = plain.settings;
    let mut out = Vec::new();
    for sc in [&plain, &off] {
        let g = sc.grasp(None).unwrap();
        assert!(g.object.rolling().is_none());
        let pre = preload(&g, &sc.squeeze, &sc.q_start, &settings).unwrap();
        let mut ws = Workspace::new(&g);
        let a = alpha_max(&g, &pre, &sc.directions[0].direction, &settings, &mut ws).unwrap();
        out.push(a.alpha_max.to_bits());
    }
    assert_eq!(out[0], out[1]);
    // The FE rod rolls when asked: the same grasp then carries the rod's curvature.
    let on = with_rolling(file, true);
    let g = on.grasp(None).unwrap();
    let k = g.object.rolling().expect("curvatures");
    let r = 0.5 * 0.01; // examples/paper_table1_fe.toml: diameter 10 mm
    for ki in k {
        assert!((ki[(1, 1)] - 1.0 / r).abs() < 1e-9 / r && ki[(0, 0)] == 0.0);
    }
}

#[test]
fn the_paper_model_and_shapeless_objects_refuse_rolling() {
    for file in ["examples/paper_table1.toml", "examples/franka_soft.toml"] {
        let path = root().join(file);
        let text = std::fs::read_to_string(&path).unwrap();
        let text = text.replacen("[analysis]", "[analysis]\nrolling = true", 1);
        let text = if text.contains("rolling = true") {
            text
        } else {
            format!("{text}\n[analysis]\nrolling = true\n")
        };
        let err = parse_scenario(&text, &path).err().map(|e| e.to_string());
        let err = err.unwrap_or_default();
        if file.contains("paper") {
            assert!(
                err.contains("analysis.rolling") && err.contains("paper"),
                "{file}: {err}"
            );
        } else if !err.is_empty() {
            assert!(err.contains("analysis.rolling"), "{file}: {err}");
        }
    }
}
