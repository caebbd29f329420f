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
use graspwell::hand::{HandData, HandModel, forward_kinematics, point_jacobian};
use graspwell::object::{ObjectModel, circle_second_moment};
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
    Results {
        linear: Vec<AlphaMax>,
        continuation: Vec<AlphaMax>,
    },
    Refused(String),
}

/// Preload `sc` on `hand` and evaluate every direction in linear mode and by
/// continuation, checking that every number reported is finite.
fn evaluate(case: &str, sc: &Scene, hand: &HandModel, settings: &Settings) -> Outcome {
    evaluate_with(case, sc, hand, settings, None)
}

/// [`evaluate`] with an explicit squeeze pattern (`None`: the default).
fn evaluate_with(
    case: &str,
    sc: &Scene,
    hand: &HandModel,
    settings: &Settings,
    pattern: Option<Vec<f64>>,
) -> Outcome {
    let run = || -> Outcome {
        let g = scene::grasp(sc, hand);
        let squeeze = graspwell::analysis::Squeeze {
            lambda: sc.lambda,
            pattern: pattern.clone(),
        };
        let pre = match scene::try_preload_with(&g, &squeeze, settings) {
            Ok(p) => p,
            Err(e) => return Outcome::Refused(e.0),
        };
        check_preload_finite(case, &pre);
        let dirs = scene::directions(sc);
        let mut ws = Workspace::new(&g);
        let (mut linear, mut continuation) = (Vec::new(), Vec::new());
        let frozen = Settings {
            update_geometry: false,
            ..*settings
        };
        for d in &dirs {
            let mut three = Vec::new();
            for mode in 0..3 {
                let r = match mode {
                    0 => alpha_max_linear(&g, &pre, d, settings, &mut ws),
                    1 => alpha_max(&g, &pre, d, &frozen, &mut ws),
                    _ => alpha_max(&g, &pre, d, settings, &mut ws),
                };
                match r {
                    Ok(r) => {
                        check_finite(case, &r);
                        three.push(r);
                    }
                    Err(e) if scene::is_named_refusal(&e) => {
                        return Outcome::Refused(e.to_string());
                    }
                    Err(e) => panic!("{case}: an error that names no physical cause: {e}"),
                }
            }
            // The oracle that holds for every grasp (docs/model.md section 2): with the
            // geometry frozen, the continuation follows the closed form of linear mode,
            // and its feasible bracket end lies within alpha_tolerance of it. Plus
            // round-off: the continuation accumulates every contact's force over its
            // steps and corrects them all by the equilibrium residual, which is
            // round-off of the *largest* forces, so the binding contact's forces carry
            // an absolute error ~1e-14 f_max (a hundred steps of 1e-16), i.e. a relative
            // error 1e-14 f_max / f_min on a contact that pushes with f_min. Negligible
            // unless one contact carries almost nothing (the degenerate layouts below).
            let (a_l, a_f) = (three[0].alpha_max, three[1].alpha_max);
            let f_max = pre.f_c.iter().map(|f| f.abs()).fold(0.0, f64::max);
            let f_min = (0..pre.f_c.len() / 3)
                .map(|i| pre.f_c[3 * i + 2])
                .fold(f64::INFINITY, f64::min);
            let tol = settings.alpha_tolerance + 1e-12 + 1e-14 * f_max / f_min;
            // And at alpha_max = 0 (a joint at its limit from the start, now that a
            // nearly straight finger whose pad complies is accepted, issue 10) the
            // relative bound is 0: the bracket's feasible end then lies within
            // round-off of the load against the forces, 1e-15 f_max (N per unit of
            // the unit directions here).
            assert!(
                (a_l - a_f).abs() <= tol * a_l + 1e-15 * f_max,
                "{case}: linear mode {a_l} vs frozen continuation {a_f} ({:?} / {:?})",
                three[0].binding,
                three[1].binding
            );
            assert_eq!(three[0].binding, three[1].binding, "{case}");
            continuation.push(three.pop().unwrap());
            linear.push(three.swap_remove(0));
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

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(f64::MIN_POSITIVE)
}

/// The results of a case that must be accepted.
fn results(case: &str, o: Outcome) -> (Vec<AlphaMax>, Vec<AlphaMax>) {
    match o {
        Outcome::Results {
            linear,
            continuation,
        } => (linear, continuation),
        Outcome::Refused(m) => panic!("{case}: refused: {m}"),
    }
}

/// Sharper than the defaults, so that the oracles compare well below 1e-6.
fn tight() -> Settings {
    Settings {
        alpha_tolerance: 1e-9,
        ..Settings::default()
    }
}

/// A list of numbers in scientific notation, for the printed report.
fn sci(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.3e}"))
        .collect::<Vec<_>>()
        .join(", ")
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

// ---------------------------------------------------------------------------------
// Nearly straight fingers.
// ---------------------------------------------------------------------------------

/// The object raised from the reference height (0.09 m) to the top of the fingers'
/// workspace: the fingers straighten (the distal joints f*_j3 approach 0, a straight
/// finger, which is also their lower limit) and their pad Jacobians approach rank 2.
/// The highest reachable height z* is found by bisection (to 1e-9 m), then the grasp is
/// evaluated at z* - d for d from 1 mm down to 1e-8 m. Every height must give finite
/// results that pass the linear-mode oracle, or a named refusal (singular
/// configuration, unreachable); at least the 1 mm case must be accepted, and the sweep
/// must reach a finger within 0.01 rad of straight whose pad Jacobian has s_min / s_max
/// below 1e-3 (computed here). At the last heights the distal joint, ~3e-5 rad from its
/// straight stop, reaches that joint limit under a small servo deflection, so the joint
/// limit binds and alpha_max drops (from ~15 N to ~1.6 N): the physics of a finger
/// resting on its stop, not a numerical failure.
#[test]
fn nearly_straight_fingers_give_finite_results_or_a_named_refusal() {
    let at = |z: f64| {
        let mut sc = reference(ObjectSpec::Rigid);
        sc.p_wo[2] = z;
        sc
    };
    let reachable = |z: f64| {
        let sc = at(z);
        let hand = scene::scene_hand(&sc);
        scene::try_preload(&scene::grasp(&sc, &hand), sc.lambda, &tight()).is_ok()
    };
    let (mut lo, mut hi) = (0.09, 0.13);
    assert!(reachable(lo) && !reachable(hi));
    while hi - lo > 1e-9 {
        let mid = 0.5 * (lo + hi);
        if reachable(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    println!("highest reachable object height {lo:.9} m");
    let (mut straightest, mut worst_sv) = (f64::INFINITY, f64::INFINITY);
    for d in [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8] {
        let sc = at(lo - d);
        let hand = scene::scene_hand(&sc);
        let case = format!("object {d:e} m below the top of the workspace");
        match evaluate(&case, &sc, &hand, &tight()) {
            Outcome::Results { continuation, .. } => {
                let g = scene::grasp(&sc, &hand);
                let pre = scene::try_preload(&g, sc.lambda, &tight()).unwrap();
                let q3 = [2, 5, 8]
                    .iter()
                    .map(|&j| pre.state.q[j])
                    .fold(f64::INFINITY, f64::min);
                straightest = straightest.min(q3);
                worst_sv = worst_sv.min(pad_jacobian_conditioning(&hand, &pre));
                println!(
                    "{case}: smallest distal angle {q3:.3e} rad, alpha_max {:?}",
                    continuation
                        .iter()
                        .map(|r| (r.alpha_max, r.binding.kind))
                        .collect::<Vec<_>>()
                );
            }
            Outcome::Refused(m) => {
                assert!(d < 1e-3, "{case}: refused: {m}");
                println!("{case}: refused: {m}");
            }
        }
    }
    println!("smallest s_min / s_max of a pad Jacobian: {worst_sv:.3e}");
    assert!(
        straightest < 0.01 && worst_sv < 1e-3,
        "the fingers never came near straight ({straightest} rad, s_min / s_max {worst_sv})"
    );
}

/// Smallest ratio s_min / s_max over the fingers of the 3 x 3 Jacobians of their pad
/// centres at the preloaded configuration (computed here with nalgebra's SVD).
fn pad_jacobian_conditioning(hand: &HandModel, pre: &Preloaded) -> f64 {
    let mut data = HandData::new(hand);
    forward_kinematics(hand, &mut data, &pre.state.q);
    let mut jac = nalgebra::Matrix3xX::zeros(hand.nq());
    let mut worst = f64::INFINITY;
    for (k, f) in hand.fingers.iter().enumerate() {
        point_jacobian(
            hand,
            &data,
            k,
            &nalgebra::Vector3::from(f.pad.p_tpad),
            &mut jac,
        );
        let cols: Vec<usize> = f.joints.iter().map(|j| j.var).collect();
        let sub = nalgebra::DMatrix::from_fn(3, cols.len(), |r, c| jac[(r, cols[c])]);
        let sv = sub.singular_values();
        worst = worst.min(sv.min() / sv.max());
    }
    worst
}

// ---------------------------------------------------------------------------------
// Near-zero compliances.
// ---------------------------------------------------------------------------------

/// Pads of 1e-12 m/N against the exact limit of rigid pads (C_tip = 0, so C = J C_q J^T
/// with the servos' 2e-5 .. 4e-5 m/N): alpha_max may differ only by the compliance the
/// pads add, a relative change of order 1e-12 / 2e-5 = 5e-8 (times an O(1) sensitivity):
/// 1e-6 allows a sensitivity of 20.
#[test]
fn pads_of_a_picometre_per_newton_agree_with_rigid_pads() {
    let s = tight();
    let mut sc = reference(ObjectSpec::Beam { e: 15e9 });
    sc.pads = [[1e-12; 2]; 3];
    let hand = scene::scene_hand(&sc);
    let (lin, cont) = results("pads 1e-12 m/N", evaluate("pads 1e-12 m/N", &sc, &hand, &s));
    sc.pads = [[0.0; 2]; 3];
    let hand0 = scene::scene_hand(&sc);
    let (lin0, cont0) = results("rigid pads", evaluate("rigid pads", &sc, &hand0, &s));
    for (a, b) in lin.iter().chain(&cont).zip(lin0.iter().chain(&cont0)) {
        println!("pads 1e-12: {} vs rigid pads {}", a.alpha_max, b.alpha_max);
        assert!(
            rel(a.alpha_max, b.alpha_max) <= 1e-6,
            "{} vs {}",
            a.alpha_max,
            b.alpha_max
        );
        assert_eq!(a.binding, b.binding);
    }
}

/// Servo gains of 1e12 N m/rad (servo compliance ~5e-15 m/N at the pads) against gains
/// of 1e15: both are the limit of rigid servos, where only the pads (1e-5 m/N) and the
/// beam comply, so alpha_max may differ by the servo compliance over the pads', 5e-10,
/// times an O(1) sensitivity: 1e-8. Very high gains, not infinite ones: the hand files
/// require finite gains.
#[test]
fn servo_gains_of_1e12_agree_with_the_rigid_servo_limit() {
    let s = tight();
    let mut sc = reference(ObjectSpec::Beam { e: 15e9 });
    let mut out = Vec::new();
    for kp in [1e12, 1e15] {
        sc.kp = vec![kp; 9];
        let hand = scene::scene_hand(&sc);
        let case = format!("kp {kp:e}");
        out.push(results(&case, evaluate(&case, &sc, &hand, &s)));
    }
    for (a, b) in out[0]
        .0
        .iter()
        .chain(&out[0].1)
        .zip(out[1].0.iter().chain(&out[1].1))
    {
        println!("kp 1e12: {} vs 1e15: {}", a.alpha_max, b.alpha_max);
        assert!(
            rel(a.alpha_max, b.alpha_max) <= 1e-8,
            "{} vs {}",
            a.alpha_max,
            b.alpha_max
        );
        assert_eq!(a.binding, b.binding);
    }
}

/// Everything nearly rigid at once: pads 1e-12 m/N, servos 1.5e9 N m/rad, a beam of
/// 1.5e17 Pa (each compliance of the reference grasp times 1e-7). By the similarity law
/// (tests/properties.rs: displacements are compliance times force, so compliances x s
/// and forces x s leave the geometry unchanged and scale every force by s) this grasp
/// under the squeeze lambda is the reference grasp under s lambda, with alpha_max / s:
/// the reference grasp at 2 uN of squeeze, which is numerically unremarkable. They must
/// agree as the similarity property does: 1e-9 in linear mode, and 1e-9 plus the bracket
/// (alpha_tolerance) for the continuation.
#[test]
fn an_almost_rigid_grasp_is_the_reference_grasp_at_a_tiny_squeeze() {
    let s = tight();
    let k = 1e-7;
    let reference_sc = reference(ObjectSpec::Beam { e: 15e9 });
    let mut stiff = reference_sc.clone();
    stiff.pads = [[1e-5 * k, 1.5e-5 * k]; 3];
    stiff.kp = vec![150.0 / k; 9];
    stiff.object = ObjectSpec::Beam { e: 15e9 / k };
    let mut tiny = reference_sc.clone();
    tiny.lambda *= k;
    let hand_s = scene::scene_hand(&stiff);
    let (lin_s, cont_s) = results("stiff", evaluate("stiff", &stiff, &hand_s, &s));
    // The effort limits are forces too: they scale with the squeeze.
    let mut hand_t = scene::scene_hand(&tiny);
    for j in &mut hand_t.joints {
        j.effort *= k;
    }
    let s_t = Settings {
        alpha_cap: s.alpha_cap * k,
        ..s
    };
    let (lin_t, cont_t) = results(
        "tiny squeeze",
        evaluate("tiny squeeze", &tiny, &hand_t, &s_t),
    );
    for (m, (a, b)) in lin_s
        .iter()
        .zip(&lin_t)
        .chain(cont_s.iter().zip(&cont_t))
        .enumerate()
    {
        let tol = if m < lin_s.len() {
            1e-9
        } else {
            1e-9 + s.alpha_tolerance
        };
        println!(
            "almost rigid: {} vs {} / {k:e} = {}",
            a.alpha_max,
            b.alpha_max,
            b.alpha_max / k
        );
        assert!(
            rel(a.alpha_max, b.alpha_max / k) <= tol,
            "almost rigid {} vs similar {}",
            a.alpha_max,
            b.alpha_max / k
        );
        assert_eq!(a.binding, b.binding);
    }
}

// ---------------------------------------------------------------------------------
// Young moduli from rubber to beyond diamond.
// ---------------------------------------------------------------------------------

/// The reference beam with E from 1e6 to 1e15 Pa. Soft beams deform by far more than
/// the model (or the hand) covers: each E must give finite results that pass the
/// linear-mode oracle, or a named refusal. Stiff beams tend to the rigid object: the
/// difference from the rigid result is of order 1/E (C_obj ~ 1/E), so from 1e12 Pa on
/// it must shrink tenfold per decade of E (a factor between 5 and 20), and at 1e15 Pa be
/// below 1e-5 relative, in both modes.
///
/// The continuation runs at step_tolerance 1e-8 and alpha_tolerance 1e-10 here: at
/// 1e15 Pa the difference from the rigid result is ~1e-7 relative, and the default 1e-6
/// bracket (or Heun's error at 1e-5) would swamp it.
#[test]
fn young_moduli_from_1e6_to_1e15_pa() {
    let s = Settings {
        alpha_tolerance: 1e-10,
        step_tolerance: 1e-8,
        ..Settings::default()
    };
    let rigid = reference(ObjectSpec::Rigid);
    let hand = scene::scene_hand(&rigid);
    let (lin_r, cont_r) = results("rigid", evaluate("rigid", &rigid, &hand, &s));
    let mut diffs: Vec<(f64, Vec<f64>)> = Vec::new();
    let mut refused = Vec::new();
    for k in 6..=15 {
        let e = 10f64.powi(k);
        let sc = reference(ObjectSpec::Beam { e });
        let case = format!("E = {e:e} Pa");
        match evaluate(&case, &sc, &hand, &s) {
            Outcome::Results {
                linear,
                continuation,
            } => {
                let d: Vec<f64> = linear
                    .iter()
                    .zip(&lin_r)
                    .chain(continuation.iter().zip(&cont_r))
                    .map(|(a, b)| (a.alpha_max - b.alpha_max) / b.alpha_max)
                    .collect();
                println!("{case}: relative difference from rigid {}", sci(&d));
                diffs.push((e, d));
            }
            Outcome::Refused(m) => {
                println!("{case}: refused: {m}");
                refused.push(e);
            }
        }
    }
    // Refusals only at the soft end.
    assert!(
        refused.iter().all(|&e| e < 1e10),
        "refused at {refused:?} Pa"
    );
    let at = |e: f64| &diffs.iter().find(|(x, _)| *x == e).expect("accepted").1;
    for k in 12..15 {
        let (d1, d2) = (at(10f64.powi(k)), at(10f64.powi(k + 1)));
        for (a, b) in d1.iter().zip(d2) {
            let ratio = a / b;
            assert!(
                (5.0..=20.0).contains(&ratio),
                "E 1e{k} -> 1e{}: difference from rigid {a:.3e} -> {b:.3e} (ratio {ratio:.2})",
                k + 1
            );
        }
    }
    assert!(at(1e15).iter().all(|d| d.abs() <= 1e-5));
}

// ---------------------------------------------------------------------------------
// The load contact almost over a support (the end of the supported span).
// ---------------------------------------------------------------------------------

/// The load contact C_1 moved to a distance a of the support C_2 (x_2 = -0.04 m, x_3 =
/// 0.1 m, L = 0.14 m; the paper hand reaches both), the end of the supported span. The
/// statics of the layout (the lever rule) then leave the far support C_3 only a / L of
/// the load's push: the grasp degenerates as a -> 0.
///
/// * With the default squeeze (the normals projected onto null(G), which has axial
///   components), C_3's tiny push cannot carry its share of them: below some a the
///   library must refuse with "no squeezing grasp"; above it, results.
/// * With an explicit, purely normal squeeze in the lever-rule proportions (1, (L - a) /
///   L, a / L), internal for every a > 0, each a down to 1e-9 m must give finite results
///   that pass the linear-mode oracle (or a named refusal). The rigid limit is then one
///   of E, not of a: as a -> 0 the beam's local compliances vanish (k_1^-1 ~ a^2, k_2^-1
///   ~ a^2, k_3^-1 ~ a, eq. 22), but so does C_3's push (~ a), while the beam still turns
///   the frames of the two 20 N contacts by slopes ~ a / (E J_z), whose 20 N x slope
///   is of C_3's order: the relative effect on alpha_max stays of order L^2 lambda /
///   (E J_z) (1e-3 at 15 GPa, seen) whatever a. So at each a the difference from the
///   rigid object must shrink tenfold from 15 to 150 GPa (a factor between 5 and 20).
/// * At a = 0 the layout is not one the beam model covers: a named error.
#[test]
fn a_load_contact_almost_over_a_support_is_degenerate_but_handled() {
    let s = tight();
    let base = |object: ObjectSpec, a: f64| {
        let mut sc = reference(object);
        sc.x = [-0.04 + a, -0.04, 0.1];
        sc
    };
    let mut refused_from = None;
    for a in [5e-2, 2e-2, 1e-2, 1e-3, 1e-5, 1e-7, 1e-9] {
        let sc = base(ObjectSpec::Beam { e: 15e9 }, a);
        let hand = scene::scene_hand(&sc);
        let case = format!("default squeeze, a = {a:e} m");
        match evaluate(&case, &sc, &hand, &s) {
            Outcome::Results { .. } => {
                assert!(refused_from.is_none(), "{case} accepted after a refusal")
            }
            Outcome::Refused(m) => {
                assert!(m.contains("no squeezing grasp"), "{case}: {m}");
                refused_from.get_or_insert(a);
            }
        }
    }
    let refused_from = refused_from.expect("the degenerate layouts were refused");
    assert!(
        (1e-3..2e-2).contains(&refused_from),
        "refused from a = {refused_from}"
    );

    let l = 0.14;
    for a in [1e-2, 1e-3, 1e-5, 1e-7, 1e-9] {
        let lever = Some(vec![0.0, 0.0, 1.0, 0.0, 0.0, (l - a) / l, 0.0, 0.0, a / l]);
        let mut out = Vec::new();
        for object in [
            ObjectSpec::Beam { e: 15e9 },
            ObjectSpec::Beam { e: 150e9 },
            ObjectSpec::Rigid,
        ] {
            let sc = base(object, a);
            let hand = scene::scene_hand(&sc);
            let case = format!("lever-rule squeeze, a = {a:e} m, {:?}", sc.object);
            match evaluate_with(&case, &sc, &hand, &s, lever.clone()) {
                Outcome::Results {
                    linear,
                    continuation,
                } => out.push(linear.into_iter().chain(continuation).collect::<Vec<_>>()),
                Outcome::Refused(m) => panic!("{case}: refused: {m}"),
            }
        }
        let diff = |k: usize| -> Vec<f64> {
            out[k]
                .iter()
                .zip(&out[2])
                .map(|(b, r)| {
                    assert_eq!(b.binding.kind, r.binding.kind, "a = {a:e}");
                    (b.alpha_max - r.alpha_max) / r.alpha_max
                })
                .collect()
        };
        let (d15, d150) = (diff(0), diff(1));
        println!(
            "lever-rule squeeze, a = {a:e} m: alpha_max {}; beam vs rigid at 15 GPa {}, at 150 GPa {}",
            sci(&out[2].iter().map(|r| r.alpha_max).collect::<Vec<_>>()),
            sci(&d15),
            sci(&d150)
        );
        for (x, y) in d15.iter().zip(&d150) {
            let ratio = x / y;
            assert!(
                (5.0..=20.0).contains(&ratio),
                "a = {a:e}: difference from rigid {x:.3e} at 15 GPa, {y:.3e} at 150 GPa"
            );
        }
    }
    let err = ObjectModel::beam(
        scene::contact_frames([-0.04, -0.04, 0.1]),
        15e9,
        circle_second_moment(0.01),
    )
    .expect_err("a load contact on a support is not a beam layout")
    .to_string();
    assert!(err.contains("strictly between"), "{err}");
}

// ---------------------------------------------------------------------------------
// Tiny loads: small deformations.
// ---------------------------------------------------------------------------------

/// With a tiny squeeze every force, and with it every deformation and motion of the
/// object, is tiny, so the continuation's geometry updates change nothing at first
/// order: alpha_max with updates must approach linear mode's closed form, the
/// difference shrinking like the squeeze (a factor between 5 and 20 per decade), down
/// to a squeeze of 1 uN (where alpha_max is ~1e-6 N, the first step and the force scale
/// of step control are 1e-7 N: the step control must be scale-free).
#[test]
fn with_tiny_forces_the_continuation_tends_to_linear_mode() {
    let s = tight();
    let mut diffs = Vec::new();
    for lambda in [1e-2, 1e-3, 1e-4, 1e-5, 1e-6] {
        let mut sc = reference(ObjectSpec::Beam { e: 15e9 });
        sc.lambda = lambda;
        let hand = scene::scene_hand(&sc);
        let case = format!("lambda = {lambda:e} N");
        let (lin, cont) = results(&case, evaluate(&case, &sc, &hand, &s));
        let d: Vec<f64> = lin
            .iter()
            .zip(&cont)
            .map(|(l, c)| {
                assert_eq!(l.binding, c.binding, "{case}");
                (c.alpha_max - l.alpha_max) / l.alpha_max
            })
            .collect();
        println!("{case}: continuation vs linear {}", sci(&d));
        diffs.push(d);
    }
    for w in diffs.windows(2) {
        for (a, b) in w[0].iter().zip(&w[1]) {
            // Below the bracket (1e-9) the difference no longer measures geometry.
            if b.abs() < 1e-8 {
                continue;
            }
            let ratio = a / b;
            assert!(
                (5.0..=20.0).contains(&ratio),
                "difference {a:.3e} -> {b:.3e}"
            );
        }
    }
    assert!(diffs.last().unwrap().iter().all(|d| d.abs() <= 1e-6));
}

// ---------------------------------------------------------------------------------
// Contacts at the physical ends of the beam (scenario files).
// ---------------------------------------------------------------------------------

/// A scenario of the paper's grasp on a beam of length `length` (m) with the supports at
/// x = -x_s and +x_s (m) and the load at 0, written to a temporary file.
fn beam_end_scenario(name: &str, length: f64, x_s: f64) -> std::path::PathBuf {
    let hand = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots/paper_hand.toml");
    let text = format!(
        r#"hand = "{}"

[object]
kind = "beam"
model = "paper"
position = [0.0, 0.0, 0.09]
rpy = [0.0, 0.0, 0.0]
length = {length:e}
diameter = 0.01
young_modulus = [15.0e9]

[[contact]]
finger = "f1"
x = 0.0
side = "+y"

[[contact]]
finger = "f2"
x = {:e}
side = "-y"

[[contact]]
finger = "f3"
x = {x_s:e}
side = "-y"

[squeeze]
lambda = 20.0

[analysis]
alpha_cap = 1000.0
alpha_tolerance = 1e-9

[[direction]]
name = "axial"
force = [1.0, 0.0, 0.0]

[[direction]]
name = "diagonal"
force = [0.7071067811865476, 0.0, -0.7071067811865476]
"#,
        hand.display(),
        -x_s
    );
    let dir = std::env::temp_dir().join(format!("graspwell-robustness-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// Supports at the very ends of a 0.2 m beam (x = +-0.1 m = +-length / 2, the reference
/// grasp's supports), 1e-9 m inside them, and 1e-9 m beyond them. The beam model of
/// docs/model.md section 3 is the span between the supports (it has no overhang beyond them,
/// so its length only says where contacts may go): contacts exactly at the ends are
/// accepted, their results finite and continuous with those 1e-9 m inside (alpha_max
/// changes at most by its slope in x, ~alpha / 0.1 m, times 1e-9 m, plus the bracket:
/// 1e-7 relative), and a contact off the beam is an input error naming the contact's x.
#[test]
fn supports_at_the_ends_of_the_beam() {
    let mut out = Vec::new();
    for (name, x_s) in [("at the ends", 0.1), ("1e-9 m inside", 0.1 - 1e-9)] {
        let path = beam_end_scenario(&name.replace(' ', "_"), 0.2, x_s);
        let sc = graspwell::io::load_scenario(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        let g = sc.grasp(None).unwrap();
        let pre = graspwell::analysis::preload(&g, &sc.squeeze, &sc.q_start, &sc.settings)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        check_preload_finite(name, &pre);
        let mut ws = Workspace::new(&g);
        let r: Vec<AlphaMax> = sc
            .directions
            .iter()
            .map(|d| {
                let r = alpha_max(&g, &pre, &d.direction, &sc.settings, &mut ws).unwrap();
                check_finite(name, &r);
                r
            })
            .collect();
        println!(
            "supports {name}: alpha_max {:?}",
            r.iter().map(|r| r.alpha_max).collect::<Vec<_>>()
        );
        out.push(r);
    }
    for (a, b) in out[0].iter().zip(&out[1]) {
        assert!(
            rel(a.alpha_max, b.alpha_max) <= 1e-7,
            "{} vs {}",
            a.alpha_max,
            b.alpha_max
        );
        assert_eq!(a.binding, b.binding);
    }
    let path = beam_end_scenario("beyond", 0.2, 0.1 + 1e-9);
    match graspwell::io::load_scenario(&path) {
        Err(e @ graspwell::Error::Input { .. }) => {
            let m = e.to_string();
            println!("beyond the end: {m}");
            assert!(m.contains(".x") && m.contains("off the beam"), "{m}");
        }
        other => panic!("a support 1e-9 m beyond the end: {other:?}"),
    }
    std::fs::remove_dir_all(path.parent().unwrap()).ok();
}
