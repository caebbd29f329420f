//! Numerical robustness (issue 5, item 5): grasps at the edges of what the model covers
//! (fingers nearly straight, near-zero compliances, very soft and very stiff beams,
//! contacts almost on top of each other or at the beam's end, tiny loads). The result
//! must be either correct (finite, and agreeing with an independent check where one
//! exists: the rigid limit as E grows, the closed form of linear mode for small
//! deformations, the limits of zero compliance) or a named, typed failure; never a
//! panic, a NaN or an infinity.
//!
//! Grasps are those of tests/support/scene.rs (the paper hand on the two-against-one
//! layout), built in code so that one quantity at a time can be pushed to its extreme.

#[path = "support/scene.rs"]
mod scene;

use std::panic::{AssertUnwindSafe, catch_unwind};

use graspwell::analysis::{
    AlphaMax, Direction, Preloaded, Settings, Workspace, alpha_max, alpha_max_linear,
};
use graspwell::hand::HandModel;
use scene::{ObjectSpec, Scene};

/// The reference grasp of robots/README.md: contacts at x = 0 (load), -0.1, +0.1 m,
/// p_WO = (0, 0, 0.09) m, the bundled hand's gains (150 N m/rad), pads (1e-5 / 1.5e-5
/// m/N) and mu (0.5), the paper's 20 N squeeze, and three of the paper's eq. 26
/// directions (axial, and the two diagonals in the x-z plane).
fn reference(object: ObjectSpec) -> Scene {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    Scene {
        x: [0.0, -0.1, 0.1],
        p_wo: [0.0, 0.0, 0.09],
        roll: 0.0,
        object,
        kp: vec![150.0; 9],
        pads: [[1.0e-5, 1.5e-5]; 3],
        mu: [0.5; 3],
        lambda: 20.0,
        effort: 1.0,
        dirs: vec![
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [-s, 0.0, -s, 0.0, 0.0, 0.0],
            [s, 0.0, -s, 0.0, 0.0, 0.0],
        ],
    }
}

/// What one evaluation of a grasp gave: every direction's result in both modes, or the
/// library's refusal. A panic is caught and reported as a failure of the test with the
/// case's name; so is an error that names no physical cause.
#[derive(Debug)]
enum Outcome {
    // Read by the tests of the next commits.
    #[allow(dead_code)]
    Results {
        linear: Vec<AlphaMax>,
        continuation: Vec<AlphaMax>,
    },
    Refused(String),
}

/// Preload `sc` on `hand` and evaluate every direction in linear mode and by
/// continuation, checking that every number reported is finite.
fn evaluate(case: &str, sc: &Scene, hand: &HandModel, settings: &Settings) -> Outcome {
    let run = || -> Outcome {
        let g = scene::grasp(sc, hand);
        let pre = match scene::try_preload(&g, sc.lambda, settings) {
            Ok(p) => p,
            Err(e) => return Outcome::Refused(e.0),
        };
        check_preload_finite(case, &pre);
        let dirs = scene::directions(sc);
        let mut ws = Workspace::new(&g);
        let (mut linear, mut continuation) = (Vec::new(), Vec::new());
        for d in &dirs {
            for (lin, out) in [(true, &mut linear), (false, &mut continuation)] {
                let r = if lin {
                    alpha_max_linear(&g, &pre, d, settings, &mut ws)
                } else {
                    alpha_max(&g, &pre, d, settings, &mut ws)
                };
                match r {
                    Ok(r) => {
                        check_finite(case, &r);
                        out.push(r);
                    }
                    Err(e) if scene::is_named_refusal(&e) => {
                        return Outcome::Refused(e.to_string());
                    }
                    Err(e) => panic!("{case}: an error that names no physical cause: {e}"),
                }
            }
        }
        Outcome::Results {
            linear,
            continuation,
        }
    };
    match catch_unwind(AssertUnwindSafe(run)) {
        Ok(o) => o,
        Err(p) => {
            let msg = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            panic!("{case}: the library panicked: {msg}")
        }
    }
}

fn check_preload_finite(case: &str, pre: &Preloaded) {
    let finite = pre.f_c.iter().all(|v| v.is_finite())
        && pre.state.q.iter().all(|v| v.is_finite())
        && pre.q_ref.iter().all(|v| v.is_finite())
        && pre.net_wrench.is_finite();
    assert!(
        finite,
        "{case}: the preload has a non-finite value: {pre:?}"
    );
}

fn check_finite(case: &str, r: &AlphaMax) {
    let l = &r.limit;
    let finite = r.alpha_max.is_finite()
        && r.alpha_max >= 0.0
        && l.f_c.iter().flatten().all(|v| v.is_finite())
        && l.q.iter().all(|v| v.is_finite())
        && l.torques.iter().all(|v| v.is_finite())
        && l.displacement
            .iter()
            .chain(&l.rotation)
            .all(|v| v.is_finite())
        && l.energy.is_finite()
        && l.work.is_finite()
        && l.max_residual.is_finite()
        && l.max_residual_rel.is_finite();
    assert!(finite, "{case}: a non-finite or negative result: {r:?}");
}

// ---------------------------------------------------------------------------------
// Soft objects: the preload's fixed point of deformed frames.
// ---------------------------------------------------------------------------------

/// A soft compliance-matrix object, 3e-5 m/N along every contact axis (as compliant at
/// the contacts as the paper's 15 GPa beam) plus a coupling that moves each contact
/// point around the beam (along its frame's y) by 0.5 c per newton of normal force: with
/// the beam's 5 mm radius as the lever arm of moments about its axis, that changes
/// null(G) noticeably as the squeeze grows. The preload must still be internal, G f = 0
/// at the frames that carry it, to round-off: the net wrench, computed here from the
/// contact points the object model gives for the preload forces, must be below 1e-12 of
/// the terms summed. (Regression: the preload iterated the frames' fixed point a fixed
/// four times, which left a net wrench of 3.5e-6 N of 42 (8e-8 relative) here, 3e-8 N at
/// 1e-5 m/N and 2e-3 N at 1e-4 m/N.) Much softer (1 m/N), the preload must be refused by
/// name (the fixed point cannot settle, or the fingers cannot follow).
#[test]
fn the_preload_of_a_soft_object_is_internal_or_refused_by_name() {
    let settings = Settings::default();
    let soft = |c: f64| {
        // Column 3i of B has 3 in rows 3i+1 and 3i+2: 0.5 c B B^T / 9 adds 0.5 c to the
        // (y, y), (z, z), (y, z) and (z, y) entries of contact i's block.
        let mut b = vec![0.0; 81];
        for i in 0..3 {
            b[(3 * i + 2) * 9 + 3 * i] = 3.0;
            b[(3 * i + 1) * 9 + 3 * i] = 3.0;
        }
        ObjectSpec::Matrix {
            diag: vec![c; 9],
            coupling: b,
        }
    };
    let c = 3.0e-5;
    let sc = reference(soft(c));
    let hand = scene::scene_hand(&sc);
    let g = scene::grasp(&sc, &hand);
    let pre = scene::try_preload(&g, sc.lambda, &settings).expect("a 1 mm deformation is valid");
    let (r, scale) = scene::equilibrium_residual(&g, &Direction::force([0.0; 3]), &pre.state);
    println!(
        "soft object: preload net wrench {:.3e} (scale {scale:.3e})",
        r.norm()
    );
    assert!(
        r.norm() <= 1e-12 * scale,
        "soft object: preload net wrench {:.3e} (scale {scale:.3e})",
        r.norm()
    );
    // The deformation is real: the load contact (normal -y of O, frame y = +z of O)
    // moved by C f, f its preload force in its frame.
    let mut frames = g.object.x0_oc.clone();
    g.object
        .contact_frames(&pre.state.f_o, &nalgebra::Vector3::zeros(), &mut frames);
    let moved = frames[0].translation.vector - g.object.x0_oc[0].translation.vector;
    let (fx, fy, fz) = (pre.f_c[0], pre.f_c[1], pre.f_c[2]);
    let d_c = nalgebra::Vector3::new(
        c * fx,
        1.5 * c * fy + 0.5 * c * fz,
        0.5 * c * fy + 1.5 * c * fz,
    );
    let want = nalgebra::Vector3::new(d_c.x, -d_c.z, d_c.y);
    assert!(
        (moved - want).norm() <= 1e-12,
        "load contact moved {moved:?} m, not C f = {want:?}"
    );

    let sc = reference(soft(1.0));
    let hand = scene::scene_hand(&sc);
    match evaluate("1 m/N object", &sc, &hand, &settings) {
        Outcome::Refused(m) => println!("1 m/N object: refused: {m}"),
        Outcome::Results { .. } => panic!("1 m/N object: 20 m of deformation was accepted"),
    }
}
