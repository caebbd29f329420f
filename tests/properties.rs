//! Property tests (issue 5, item 3): physics invariants of alpha_max on randomised
//! valid grasps of `robots/paper_hand` (tests/support/scene.rs: random contact
//! placements within reach, object pose, gains, pads, squeeze, mu, a rigid, matrix or
//! beam object, random wrench directions).
//!
//! Each property runs a fixed number of proptest cases from a fixed ChaCha seed, so a
//! run is reproducible on any machine and CI sees the same cases every time; failure
//! persistence is off for the same reason (a failing case is reproduced by the seed and
//! reported, shrunk, in the panic message). A drawn grasp that the library refuses with
//! a named reason (unreachable contact, singular finger, no squeezing grasp, ...) is
//! rejected (`prop_assume`-style) and another is drawn; each property asserts that at
//! least half of the draws were valid grasps, so the properties are exercised.
//!
//! Tolerances are tied to what the solver guarantees:
//! * `alpha_tolerance` (relative): alpha_max of the continuation is the feasible end of a
//!   final bracket at most that wide, so two results on the same path differ by at most
//!   that much (plus round-off);
//! * IK solves pad positions to `IkSettings::tolerance` = 1e-12 m; with lever arms of
//!   centimetres that moves joint angles, J and the forces by ~1e-10 relative;
//! * linear mode is a closed form: round-off only, amplified by the conditioning of
//!   K_O (stiffnesses spread over ~4 decades here), hence 1e-9 relative.

#[path = "support/scene.rs"]
mod scene;

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use graspwell::analysis::{
    AlphaMax, Binding, ConstraintKind, Direction, Grasp, Preloaded, Settings, State, Stepping,
    Workspace, alpha_max, alpha_max_linear, integrate_to,
};
use graspwell::hand::{HandData, forward_kinematics, point_jacobian};
use nalgebra::{DVector, Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::collection::vec;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use scene::{ObjectSpec, Scene};

// ---------------------------------------------------------------------------------
// Runner and strategies.
// ---------------------------------------------------------------------------------

/// Valid cases per property: the whole file then runs in a few seconds (most of it the
/// limit-state property, which integrates each path twice at a tight step tolerance).
const CASES: u32 = 64;

/// Fixed seed of every property (any 32 bytes; changing it draws other cases).
const SEED: [u8; 32] = *b"graspwell issue 5 property seed!";

/// Run `body` on `cases` valid draws of `strategy`, deterministically. `body` returns
/// `Err(reject(..))` for a draw the library refuses as invalid. Asserts that at least
/// half of all draws were valid and returns the wall time (s).
fn run<S: Strategy>(
    name: &str,
    cases: u32,
    strategy: S,
    body: impl Fn(S::Value, &Counters) -> Result<(), TestCaseError>,
) where
    S::Value: std::fmt::Debug,
{
    let config = Config {
        cases,
        failure_persistence: None,
        max_global_rejects: 4 * cases,
        // Shrinking re-runs whole analyses: bound it so a failure reports in seconds.
        max_shrink_iters: 64,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &SEED));
    let counters = Counters::default();
    let t0 = Instant::now();
    let result = runner.run(&strategy, |v| body(v, &counters));
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
    let valid = counters.valid.load(Ordering::Relaxed);
    let invalid = counters.invalid.load(Ordering::Relaxed);
    let checks = counters.checks.load(Ordering::Relaxed);
    eprintln!(
        "{name}: {valid} valid grasps, {invalid} refused, {checks} checks, {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    assert!(valid >= cases as usize, "{name}: only {valid} valid cases");
    assert!(
        invalid <= valid,
        "{name}: {invalid} of {} draws were refused: the strategy rarely makes valid grasps",
        valid + invalid
    );
    assert!(checks > 0, "{name}: no assertion was exercised");
}

#[derive(Default)]
struct Counters {
    valid: AtomicUsize,
    invalid: AtomicUsize,
    /// Assertions evaluated on results (properties that apply only to some results count
    /// them, so a property that never applies fails).
    checks: AtomicUsize,
}

impl Counters {
    fn reject(&self, why: scene::Invalid) -> TestCaseError {
        self.invalid.fetch_add(1, Ordering::Relaxed);
        TestCaseError::reject(why.0)
    }
    fn check(&self) {
        self.checks.fetch_add(1, Ordering::Relaxed);
    }
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

fn object_strategy() -> impl Strategy<Value = ObjectSpec> {
    prop_oneof![
        Just(ObjectSpec::Rigid),
        (vec(log_uniform(1e-6, 3e-5), 9), vec(-1.0..1.0f64, 81))
            .prop_map(|(diag, coupling)| ObjectSpec::Matrix { diag, coupling }),
        // Softwood to steel.
        log_uniform(5e9, 2e11).prop_map(|e| ObjectSpec::Beam { e }),
    ]
}

/// A wrench direction: a unit force and a moment of up to 0.01 N m per N (the load
/// applied up to 1 cm off O's origin); one in four is a force close to W's +-y, the
/// contact normals' axis, which unloads one side's contacts while the tangential forces
/// stay small, so that losing a contact (not only friction) binds in some cases.
fn direction_strategy() -> impl Strategy<Value = [f64; 6]> {
    let random = (
        (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
            .prop_filter("a direction", |(a, b, c)| (a * a + b * b + c * c) > 0.04),
        (-0.01..0.01f64, -0.01..0.01f64, -0.01..0.01f64),
    )
        .prop_map(|((a, b, c), (m1, m2, m3))| {
            let n = (a * a + b * b + c * c).sqrt();
            [a / n, b / n, c / n, m1, m2, m3]
        });
    let normal = (
        prop_oneof![Just(-1.0), Just(1.0)],
        -0.05..0.05f64,
        -0.05..0.05f64,
    )
        .prop_map(|(s, a, c)| {
            let n = (1.0 + a * a + c * c).sqrt();
            [a / n, s / n, c / n, 0.0, 0.0, 0.0]
        });
    prop_oneof![3 => random, 1 => normal]
}

/// Random grasps of the paper's layout within the paper hand's reach (the reference
/// grasp of robots/README.md has contacts at x = 0, -0.1, +0.1 m and p_WO = (0, 0,
/// 0.09) m), with gains, pads and squeeze around the bundled hand's values.
fn scene_strategy(object: impl Strategy<Value = ObjectSpec>) -> impl Strategy<Value = Scene> {
    (
        (-0.02..0.02f64, -0.12..-0.08f64, 0.08..0.12f64),
        (-0.005..0.005f64, -0.005..0.005f64, 0.085..0.095f64),
        -0.15..0.15f64,
        object,
        vec(log_uniform(50.0, 500.0), 9),
        vec((log_uniform(2e-6, 3e-5), log_uniform(2e-6, 3e-5)), 3),
        (0.3..1.0f64, 0.3..1.0f64, 0.3..1.0f64),
        5.0..40.0f64,
        prop_oneof![Just(1.0), 0.3..1.0f64],
        vec(direction_strategy(), 2),
    )
        .prop_map(
            |(x, p, roll, object, kp, pads, mu, lambda, effort, dirs)| Scene {
                x: [x.0, x.1, x.2],
                p_wo: [p.0, p.1, p.2],
                roll,
                object,
                kp,
                pads: [
                    [pads[0].0, pads[0].1],
                    [pads[1].0, pads[1].1],
                    [pads[2].0, pads[2].1],
                ],
                mu: [mu.0, mu.1, mu.2],
                lambda,
                effort,
                dirs,
            },
        )
}

fn any_scene() -> impl Strategy<Value = Scene> {
    scene_strategy(object_strategy())
}

/// A random rigid motion: rotation about a random axis by up to pi, translation up to
/// 1 m along each axis.
fn motion_strategy() -> impl Strategy<Value = Isometry3<f64>> {
    (
        (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
            .prop_filter("an axis", |(a, b, c)| (a * a + b * b + c * c) > 0.04),
        0.0..std::f64::consts::PI,
        (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
    )
        .prop_map(|((a, b, c), angle, (x, y, z))| {
            let axis = nalgebra::Unit::new_normalize(Vector3::new(a, b, c));
            Isometry3::from_parts(
                Translation3::new(x, y, z),
                UnitQuaternion::from_axis_angle(&axis, angle),
            )
        })
}

/// The settings of these tests: the library's defaults, except a tighter bracket
/// (1e-9 relative) so that agreement is checked well below the default 1e-6.
fn settings() -> Settings {
    Settings {
        alpha_tolerance: 1e-9,
        ..Settings::default()
    }
}

fn linear_settings() -> Settings {
    Settings {
        update_geometry: false,
        ..settings()
    }
}

/// alpha_max along every direction of a scene, in one mode.
fn all_alpha(
    g: &Grasp,
    pre: &Preloaded,
    dirs: &[Direction],
    s: &Settings,
    linear: bool,
) -> Vec<AlphaMax> {
    let mut ws = Workspace::new(g);
    dirs.iter()
        .map(|d| {
            if linear {
                alpha_max_linear(g, pre, d, s, &mut ws)
            } else {
                alpha_max(g, pre, d, s, &mut ws)
            }
            .unwrap_or_else(|e| panic!("alpha_max failed on a valid preloaded grasp: {e}"))
        })
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(f64::MIN_POSITIVE)
}

/// Constraints that scale with the forces (cones and the push): a grasp similar in the
/// sense of [`similarity_law`] has the same alpha_max along them.
fn homogeneous(b: &Binding) -> bool {
    matches!(b.kind, ConstraintKind::Contact | ConstraintKind::Friction)
}

/// Preload a scene's grasp, counting it valid, or reject the draw (named refusal).
fn preload_or_reject(
    g: &Grasp,
    lambda: f64,
    s: &Settings,
    c: &Counters,
) -> Result<Preloaded, TestCaseError> {
    let pre = scene::try_preload(g, lambda, s).map_err(|e| c.reject(e))?;
    c.valid.fetch_add(1, Ordering::Relaxed);
    Ok(pre)
}

/// The largest value seen of a deviation, for the report printed with --nocapture.
#[derive(Default)]
struct Worst(std::sync::Mutex<f64>);

impl Worst {
    fn see(&self, v: f64) {
        let mut w = self.0.lock().unwrap();
        if v > *w {
            *w = v;
        }
    }
    fn get(&self) -> f64 {
        *self.0.lock().unwrap()
    }
}

// ---------------------------------------------------------------------------------
// 0. Mounting the hand (the library's way to place the hand in a scene).
// ---------------------------------------------------------------------------------

/// `HandModel::mount(X)` must move every tip pose to X X_WT and turn every point
/// Jacobian by R: checked against the unmounted hand's kinematics composed with X here.
/// Tolerance: round-off of a few 4 x 4 compositions with translations up to 1 m (1e-14 m).
#[test]
fn mounting_the_hand_moves_every_tip_and_jacobian_rigidly() {
    let q_strategy = vec(-0.3..1.2f64, 9);
    run(
        "mount",
        CASES,
        (motion_strategy(), q_strategy),
        |(x, q), c| {
            c.valid.fetch_add(1, Ordering::Relaxed);
            let hand = scene::paper_hand();
            let mut moved = hand.clone();
            moved.mount(&x);
            let (mut d0, mut d1) = (HandData::new(hand), HandData::new(&moved));
            forward_kinematics(hand, &mut d0, &q);
            forward_kinematics(&moved, &mut d1, &q);
            let (mut j0, mut j1) = (
                nalgebra::Matrix3xX::zeros(hand.nq()),
                nalgebra::Matrix3xX::zeros(hand.nq()),
            );
            let p = Vector3::new(0.003, -0.002, 0.04);
            for k in 0..hand.fingers.len() {
                let want = x * d0.x_wt[k];
                let got = d1.x_wt[k];
                prop_assert!((want.translation.vector - got.translation.vector).norm() <= 1e-14);
                prop_assert!(want.rotation.angle_to(&got.rotation) <= 1e-14);
                point_jacobian(hand, &d0, k, &p, &mut j0);
                point_jacobian(&moved, &d1, k, &p, &mut j1);
                let want_j = x.rotation.to_rotation_matrix().matrix() * &j0;
                prop_assert!((want_j - &j1).abs().max() <= 1e-14);
                c.check();
            }
            Ok(())
        },
    );
}

// ---------------------------------------------------------------------------------
// 1. Rigid motion of the whole scene.
// ---------------------------------------------------------------------------------

/// A wrench direction of the moved scene: force and moment (about O's origin, which
/// moves with the scene) turned by R.
fn rotate_direction(x: &Isometry3<f64>, d: &Direction) -> Direction {
    let w = d.wrench_w;
    let f = x.rotation * Vector3::new(w[0], w[1], w[2]);
    let m = x.rotation * Vector3::new(w[3], w[4], w[5]);
    Direction::wrench([f.x, f.y, f.z, m.x, m.y, m.z])
}

/// Physics does not depend on where the scene is: mounting the hand at X, putting the
/// object at X X_WO and turning the directions by R_X leaves every alpha_max and binding
/// constraint unchanged, in linear mode and in the continuation.
///
/// Tolerance: both scenes solve the same equations in different coordinates, so they
/// differ by round-off and by the IK tolerance (1e-12 m on pad positions, i.e. ~1e-10
/// relative on J and the forces with centimetre lever arms) in linear mode: 1e-9
/// relative. The continuation takes the same steps (step control sees the same errors
/// to round-off) and brackets the same crossing; each result is the feasible end of a
/// final bracket, within alpha_tolerance below that crossing, so they differ by at most
/// alpha_tolerance on top: 1e-9 + alpha_tolerance (seen: up to 9.8e-10 in 400 cases).
#[test]
fn a_rigid_motion_of_the_whole_scene_leaves_alpha_max_unchanged() {
    let worst = [Worst::default(), Worst::default()];
    run(
        "rigid motion",
        CASES,
        (any_scene(), motion_strategy()),
        |(sc, x), c| {
            let s = settings();
            let hand = scene::scene_hand(&sc);
            let g = scene::grasp(&sc, &hand);
            let pre = preload_or_reject(&g, sc.lambda, &s, c)?;
            let mut moved_hand = hand.clone();
            moved_hand.mount(&x);
            let mut g2 = scene::grasp(&sc, &moved_hand);
            g2.x_wo = x * g.x_wo;
            let pre2 = scene::try_preload(&g2, sc.lambda, &s)
                .map_err(|e| TestCaseError::fail(format!("the moved scene is refused: {}", e.0)))?;
            let dirs = scene::directions(&sc);
            let dirs2: Vec<Direction> = dirs.iter().map(|d| rotate_direction(&x, d)).collect();
            for (m, linear) in [(0usize, true), (1, false)] {
                let s = if linear {
                    linear_settings()
                } else {
                    settings()
                };
                let a1 = all_alpha(&g, &pre, &dirs, &s, linear);
                let a2 = all_alpha(&g2, &pre2, &dirs2, &s, linear);
                let tol = if linear {
                    1e-9
                } else {
                    1e-9 + s.alpha_tolerance
                };
                for (r1, r2) in a1.iter().zip(&a2) {
                    let d = rel(r1.alpha_max, r2.alpha_max);
                    worst[m].see(d);
                    prop_assert!(
                        d <= tol,
                        "linear {linear}: alpha_max {} here, {} moved (rel {d:.2e} > {tol:.1e})",
                        r1.alpha_max,
                        r2.alpha_max
                    );
                    prop_assert_eq!(r1.binding, r2.binding);
                    c.check();
                }
            }
            Ok(())
        },
    );
    eprintln!(
        "rigid motion: largest relative change linear {:.2e}, continuation {:.2e}",
        worst[0].get(),
        worst[1].get()
    );
}

// ---------------------------------------------------------------------------------
// 2. mu monotonicity.
// ---------------------------------------------------------------------------------

/// Set an energy limit `factor` times the preload's stored energy (deformable objects
/// only; a rigid object stores none).
fn set_energy_limit(g: &mut Grasp, pre: &Preloaded, factor: Option<f64>) {
    if let (Some(f), Some(c)) = (factor, g.object.c_obj.as_ref()) {
        let fc = DVector::from_column_slice(&pre.f_c);
        let e = 0.5 * fc.dot(&(c * &fc));
        g.object.e_max = f * e;
    }
}

fn energy_factor() -> impl Strategy<Value = Option<f64>> {
    prop_oneof![Just(None), (1.05..4.0f64).prop_map(Some)]
}

/// The quasi-static path does not depend on mu (friction enters only the cone
/// constraints), and a larger mu only widens the cones, so alpha_max never decreases as
/// mu grows (each contact's mu scaled by its own factor in [1, 2]; with and without an
/// energy limit).
///
/// Tolerance: in linear mode the two closed forms use the same f_0 and df_1, so only the
/// root of the cone quadratic moves: 1e-12 relative for round-off. The continuation
/// follows exactly the same steps for both mu (step control does not look at mu), and
/// each result is the feasible end of a bracket of relative width alpha_tolerance below
/// its crossing, so alpha(mu2) >= alpha(mu1) (1 - alpha_tolerance).
#[test]
fn alpha_max_never_decreases_when_mu_grows() {
    run(
        "mu monotone",
        CASES,
        (any_scene(), vec(0.0..1.0f64, 3), energy_factor()),
        |(sc, grow, ef), c| {
            let s = settings();
            let hand = scene::scene_hand(&sc);
            let mut g = scene::grasp(&sc, &hand);
            let pre = preload_or_reject(&g, sc.lambda, &s, c)?;
            set_energy_limit(&mut g, &pre, ef);
            let mut g2 = g.clone();
            for (m, u) in g2.mu.iter_mut().zip(&grow) {
                *m *= 1.0 + u;
            }
            let pre2 = scene::try_preload(&g2, sc.lambda, &s).map_err(|e| {
                TestCaseError::fail(format!("a larger mu made the grasp invalid: {}", e.0))
            })?;
            let dirs = scene::directions(&sc);
            for linear in [true, false] {
                let s = if linear {
                    linear_settings()
                } else {
                    settings()
                };
                let a1 = all_alpha(&g, &pre, &dirs, &s, linear);
                let a2 = all_alpha(&g2, &pre2, &dirs, &s, linear);
                let tol = if linear { 1e-12 } else { s.alpha_tolerance };
                for (r1, r2) in a1.iter().zip(&a2) {
                    prop_assert!(
                        r2.alpha_max >= r1.alpha_max * (1.0 - tol),
                        "linear {linear}: mu {:?} -> {:?}: alpha_max {} -> {} ({:?} -> {:?})",
                        g.mu,
                        g2.mu,
                        r1.alpha_max,
                        r2.alpha_max,
                        r1.binding,
                        r2.binding
                    );
                    c.check();
                }
            }
            Ok(())
        },
    );
}

// ---------------------------------------------------------------------------------
// 3. Scaling laws.
// ---------------------------------------------------------------------------------

/// The scene `sc` with the squeeze scaled by `c` and every compliance (pads, servo
/// 1/k_p, object) by 1/c.
fn similar_scene(sc: &Scene, c: f64) -> Scene {
    let mut s2 = sc.clone();
    s2.lambda *= c;
    for k in &mut s2.kp {
        *k *= c;
    }
    for p in &mut s2.pads {
        p[0] /= c;
        p[1] /= c;
    }
    s2.object = match &sc.object {
        ObjectSpec::Rigid => ObjectSpec::Rigid,
        ObjectSpec::Matrix { diag, coupling } => ObjectSpec::Matrix {
            diag: diag.iter().map(|d| d / c).collect(),
            coupling: coupling.clone(),
        },
        ObjectSpec::Beam { e } => ObjectSpec::Beam { e: e * c },
    };
    s2
}

/// The similarity law of the quasi-static grasp, of which the two scaling
/// statements are special cases (see [`squeeze_and_compliance_scaling_in_linear_mode`]):
/// every displacement of the model is a compliance times a force (pad compression
/// C_tip f, servo deflection C_q J^T f, object deformation C_obj f and the beam's slopes
/// ~ f / (E J_z), the object's motion K_O^-1 w), so scaling the squeeze, the load and
/// every force limit by c and every compliance by 1/c leaves every displacement, hence
/// the whole geometry of the preload and of the path, unchanged, and scales every force
/// by c. Force limits: the friction cones and f_z >= 0 are homogeneous; the energy
/// 1/2 f^T C_obj f scales by c, so E_max is scaled by c; the joint torques J^T f scale
/// by c, so the effort limits are scaled by c; joint limits see unchanged q. Then
/// alpha_max scales by c exactly, in linear mode and in the continuation, along every
/// constraint.
///
/// Tolerance: linear mode, round-off and IK (1e-9, module docs). The continuation's
/// step control is scale-free (errors relative to the largest preload force, first step
/// proportional to it), so both paths take the same steps and cross at the same point,
/// each result within alpha_tolerance below it: 1e-9 + alpha_tolerance (seen: up to
/// 9.9e-10 in 400 cases).
#[test]
fn similarity_squeeze_times_c_compliances_over_c_scales_alpha_max_by_c() {
    let worst = [Worst::default(), Worst::default()];
    run(
        "similarity",
        CASES,
        (any_scene(), log_uniform(0.2, 5.0), energy_factor()),
        |(sc, cf, ef), c| {
            let s = settings();
            let hand = scene::scene_hand(&sc);
            let mut g = scene::grasp(&sc, &hand);
            let pre = preload_or_reject(&g, sc.lambda, &s, c)?;
            set_energy_limit(&mut g, &pre, ef);
            let sc2 = similar_scene(&sc, cf);
            let mut hand2 = scene::scene_hand(&sc2);
            for j in &mut hand2.joints {
                j.effort *= cf;
            }
            let mut g2 = scene::grasp(&sc2, &hand2);
            g2.object.e_max = g.object.e_max * cf;
            let pre2 = scene::try_preload(&g2, sc2.lambda, &s).map_err(|e| {
                TestCaseError::fail(format!("the similar grasp is refused: {}", e.0))
            })?;
            let dirs = scene::directions(&sc);
            for (m, linear) in [(0usize, true), (1, false)] {
                let s = if linear {
                    linear_settings()
                } else {
                    settings()
                };
                let s2 = Settings {
                    alpha_cap: s.alpha_cap * cf,
                    ..s
                };
                let a1 = all_alpha(&g, &pre, &dirs, &s, linear);
                let a2 = all_alpha(&g2, &pre2, &dirs, &s2, linear);
                let tol = if linear {
                    1e-9
                } else {
                    1e-9 + s.alpha_tolerance
                };
                for (r1, r2) in a1.iter().zip(&a2) {
                    let d = rel(r1.alpha_max * cf, r2.alpha_max);
                    worst[m].see(d);
                    prop_assert!(
                        d <= tol,
                        "linear {linear}, c = {cf}: alpha_max {} -> {} (c alpha = {}; rel {d:.2e}); {:?} -> {:?}",
                        r1.alpha_max,
                        r2.alpha_max,
                        r1.alpha_max * cf,
                        r1.binding,
                        r2.binding
                    );
                    prop_assert_eq!(r1.binding, r2.binding);
                    c.check();
                }
            }
            Ok(())
        },
    );
    eprintln!(
        "similarity: largest relative deviation linear {:.2e}, continuation {:.2e}",
        worst[0].get(),
        worst[1].get()
    );
}

/// The statements, in linear mode without an energy limit: (a) scaling the
/// squeeze by c scales alpha_max by c, (b) scaling every compliance by one factor
/// leaves alpha_max unchanged. Linear mode freezes the geometry at the *preloaded*
/// state, and the preload itself moves the geometry by compliance times squeeze (pads
/// compress, the object deforms, the fingers follow), so (a) and (b) alone hold only
/// where the preload does not change the geometry; in general only their combination,
/// the similarity law above, is exact. (By that law, scaling the compliances by s is the
/// same as scaling the squeeze by s and alpha_max by 1/s, so (a) and (b) are one
/// statement.) They are checked exactly here on grasps whose preload leaves the geometry
/// alone: a rigid object held by rigid pads (C_tip = 0, so C = J C_q J^T; the fingers
/// then stay where they were placed), with random gains, placements and squeeze.
/// [`squeeze_scaling_fails_only_at_first_order_in_the_preload_deformation`] shows how
/// (a) fails on compliant grasps.
///
/// f(alpha) = f_0 + alpha df_1 with f_0 = lambda f_hat and df_1 = -K G^T K_O^-1 d, which
/// does not change when K is scaled; so (a) holds for the homogeneous constraints
/// (cones, f_z >= 0), not for effort and joint limits (absolute bounds), and (b) for
/// every force constraint (joint limits see the servo deflection, which scales with the
/// compliance). Each is asserted where the binding constraints of both results are of
/// those kinds, and the test asserts that most cases are.
///
/// Tolerance: closed forms at the same geometry, round-off only: 1e-12 relative.
#[test]
fn squeeze_and_compliance_scaling_in_linear_mode() {
    let skipped = AtomicUsize::new(0);
    run(
        "linear scaling",
        CASES,
        (
            scene_strategy(Just(ObjectSpec::Rigid)),
            log_uniform(0.2, 5.0),
            log_uniform(0.01, 100.0),
        ),
        |(mut sc, cf, sf), c| {
            sc.pads = [[0.0; 2]; 3];
            let s = linear_settings();
            let hand = scene::scene_hand(&sc);
            let g = scene::grasp(&sc, &hand);
            let pre = preload_or_reject(&g, sc.lambda, &s, c)?;
            prop_assert_eq!(&pre.state.q, &pre.q_placed, "the preload moved rigid pads");
            let dirs = scene::directions(&sc);
            let a1 = all_alpha(&g, &pre, &dirs, &s, true);
            // (a) squeeze times c.
            let pre_c =
                scene::try_preload(&g, sc.lambda * cf, &s).map_err(|e| TestCaseError::fail(e.0))?;
            let a_c = all_alpha(&g, &pre_c, &dirs, &s, true);
            // (b) every compliance times s: here the servos' (rigid pads and object).
            let mut g_s = g.clone();
            for k in &mut g_s.kp {
                *k /= sf;
            }
            let pre_s =
                scene::try_preload(&g_s, sc.lambda, &s).map_err(|e| TestCaseError::fail(e.0))?;
            let a_s = all_alpha(&g_s, &pre_s, &dirs, &s, true);
            for ((r1, rc), rs) in a1.iter().zip(&a_c).zip(&a_s) {
                if homogeneous(&r1.binding) && homogeneous(&rc.binding) {
                    let d = rel(rc.alpha_max, cf * r1.alpha_max);
                    prop_assert!(
                        d <= 1e-12,
                        "squeeze x {cf}: alpha_max {} -> {} (rel {d:.2e})",
                        r1.alpha_max,
                        rc.alpha_max
                    );
                    c.check();
                } else {
                    skipped.fetch_add(1, Ordering::Relaxed);
                }
                let force_limited = |b: &Binding| b.kind != ConstraintKind::JointLimit;
                if force_limited(&r1.binding) && force_limited(&rs.binding) {
                    let d = rel(rs.alpha_max, r1.alpha_max);
                    prop_assert!(
                        d <= 1e-12,
                        "compliance x {sf}: alpha_max {} -> {} (rel {d:.2e})",
                        r1.alpha_max,
                        rs.alpha_max
                    );
                    prop_assert_eq!(r1.binding, rs.binding);
                    c.check();
                } else {
                    skipped.fetch_add(1, Ordering::Relaxed);
                }
            }
            Ok(())
        },
    );
    let skipped = skipped.into_inner();
    eprintln!("linear scaling: {skipped} comparisons limited by effort or joint limits");
    // Four comparisons per case (two directions, two laws): at most a quarter skipped.
    assert!(
        skipped <= CASES as usize,
        "too few comparisons apply: {skipped} of {} skipped",
        4 * CASES
    );
}

/// On compliant grasps the squeeze-scaling statement of
/// [`squeeze_and_compliance_scaling_in_linear_mode`] is not exact, because the preloaded
/// geometry moves by compliance times squeeze: alpha(2 lambda) / 2 - alpha(lambda) is of
/// first order in that motion. Checked by dividing every compliance by 10 and by 100 (at
/// the same squeeze, so the preload's deformation shrinks ten- and a hundredfold): the
/// deviation must shrink by a factor between 5 and 20 from one to the other, i.e. like
/// the first power of the compliance (a second-order term would shrink it a
/// hundredfold; a deviation that does not shrink would be a discrepancy that no
/// compliance explains). Not at the drawn compliances themselves: the expansion
/// parameter is the preload's deformation over the lever arms, and about the beam's axis
/// the lever arm is its 5 mm radius, so the softest draws (5 GPa, 3e-5 m/N pads,
/// 50 N m/rad servos, 40 N) deform by about a lever arm and are not in the first-order
/// regime (seen: deviations 7.3e-6 and 7.7e-6 at compliances x1 and x1/10, then 8.3e-7 at
/// x1/100). Cases whose deviation at x1/10 is below 1e-7 relative are not counted: a
/// hundredth of it would be too close to the IK's 1e-10 to measure its order.
#[test]
fn squeeze_scaling_fails_only_at_first_order_in_the_preload_deformation() {
    let worst_ratio = std::sync::Mutex::new((f64::INFINITY, 0.0f64));
    run("first order", CASES, any_scene(), |sc, c| {
        let s = linear_settings();
        let stiffer = |k: f64| {
            // Every compliance / k: the similar scene at the original squeeze.
            let mut st = similar_scene(&sc, k);
            st.lambda = sc.lambda;
            st
        };
        let (sc10, sc100) = (stiffer(10.0), stiffer(100.0));
        let (hand, hand_s) = (scene::scene_hand(&sc10), scene::scene_hand(&sc100));
        let g = scene::grasp(&sc10, &hand);
        let pre = preload_or_reject(&g, sc.lambda, &s, c)?;
        let g_s = scene::grasp(&sc100, &hand_s);
        let dirs = scene::directions(&sc);
        let deviation = |g: &Grasp, pre: &Preloaded| -> Result<Vec<(f64, bool)>, TestCaseError> {
            let pre2 =
                scene::try_preload(g, 2.0 * sc.lambda, &s).map_err(|e| TestCaseError::fail(e.0))?;
            let a1 = all_alpha(g, pre, &dirs, &s, true);
            let a2 = all_alpha(g, &pre2, &dirs, &s, true);
            Ok(a1
                .iter()
                .zip(&a2)
                .map(|(r1, r2)| {
                    (
                        (r2.alpha_max / 2.0 - r1.alpha_max) / r1.alpha_max,
                        homogeneous(&r1.binding)
                            && homogeneous(&r2.binding)
                            && r1.binding == r2.binding,
                    )
                })
                .collect())
        };
        let pre_s =
            scene::try_preload(&g_s, sc.lambda, &s).map_err(|e| TestCaseError::fail(e.0))?;
        let d = deviation(&g, &pre)?;
        let d_s = deviation(&g_s, &pre_s)?;
        for ((d1, ok1), (d2, ok2)) in d.iter().zip(&d_s) {
            if !(*ok1 && *ok2) || d1.abs() < 1e-7 {
                continue;
            }
            let ratio = d1 / d2;
            let mut w = worst_ratio.lock().unwrap();
            *w = (w.0.min(ratio), w.1.max(ratio));
            prop_assert!(
                (5.0..=20.0).contains(&ratio),
                "deviation {d1:.3e} at a tenth of the compliances, {d2:.3e} at a hundredth: ratio {ratio:.2}"
            );
            c.check();
        }
        Ok(())
    });
    let w = worst_ratio.into_inner().unwrap();
    eprintln!(
        "first order: deviation ratios within [{:.2}, {:.2}]",
        w.0, w.1
    );
}

// ---------------------------------------------------------------------------------
// 4. The forces at the limit satisfy every constraint, and the binding one is active.
// ---------------------------------------------------------------------------------

/// Every constraint of docs/model.md section 5 as a margin (>= 0 while it holds), in its own
/// unit (N for forces, J, rad, N m), from contact forces in contact frames `f_c`, joint
/// values `q` and joint torques `tau`, computed here from its definition.
fn margins(g: &Grasp, f_c: &[[f64; 3]], q: &[f64], tau: &[f64]) -> Vec<(Binding, f64)> {
    let mut out = Vec::new();
    let b = |kind, contact, joint| Binding {
        kind,
        contact,
        joint,
    };
    for (i, f) in f_c.iter().enumerate() {
        out.push((b(ConstraintKind::Contact, Some(i), None), f[2]));
        out.push((
            b(ConstraintKind::Friction, Some(i), None),
            g.mu[i] * f[2] - f[0].hypot(f[1]),
        ));
    }
    if g.object.e_max.is_finite() {
        let fc = DVector::from_iterator(3 * f_c.len(), f_c.iter().flatten().copied());
        let c = g
            .object
            .c_obj
            .as_ref()
            .expect("an energy limit on a compliant object");
        out.push((
            b(ConstraintKind::Energy, None, None),
            g.object.e_max - 0.5 * fc.dot(&(c * &fc)),
        ));
    }
    for (j, jv) in g.hand.joints.iter().enumerate() {
        out.push((
            b(ConstraintKind::JointLimit, None, Some(j)),
            (q[j] - jv.lower).min(jv.upper - q[j]),
        ));
        out.push((
            b(ConstraintKind::Effort, None, Some(j)),
            jv.effort - tau[j].abs(),
        ));
    }
    out
}

/// The scale of each margin's unit, for relative tolerances: the preload force (N), E_max
/// (J), the joint range (rad), the effort limit (N m).
fn margin_scale(g: &Grasp, b: &Binding, f_scale: f64) -> f64 {
    match b.kind {
        ConstraintKind::Contact | ConstraintKind::Friction => f_scale,
        ConstraintKind::Energy => g.object.e_max,
        ConstraintKind::JointLimit => {
            let jv = &g.hand.joints[b.joint.unwrap()];
            jv.upper - jv.lower
        }
        ConstraintKind::Effort => g.hand.joints[b.joint.unwrap()].effort,
        _ => 1.0,
    }
}

/// Contact forces in contact frames (from the object model's frames at the state's
/// forces and load) and joint torques J^T f (from the hand's kinematics at the state's
/// q, J of the pads' material contact points), computed here for a state of the path.
fn state_forces(
    g: &Grasp,
    pre: &Preloaded,
    dir: &Direction,
    s: &State,
) -> (Vec<[f64; 3]>, Vec<f64>) {
    let r_ow = s.x_wo.rotation.inverse();
    let d = dir.wrench_w;
    let wf = r_ow * Vector3::new(d[0], d[1], d[2]) * s.alpha;
    let mut frames = g.object.x0_oc.clone();
    g.object.contact_frames(&s.f_o, &wf, &mut frames);
    let f_c: Vec<[f64; 3]> = frames
        .iter()
        .zip(&s.f_o)
        .map(|(x, f)| {
            let v = x.rotation.inverse() * f;
            [v.x, v.y, v.z]
        })
        .collect();
    let mut data = HandData::new(g.hand);
    forward_kinematics(g.hand, &mut data, &s.q);
    let mut jac = nalgebra::Matrix3xX::zeros(g.hand.nq());
    let mut tau = vec![0.0; g.hand.nq()];
    for (i, &k) in g.fingers.iter().enumerate() {
        point_jacobian(g.hand, &data, k, &pre.p_tc[i], &mut jac);
        let f_w = s.x_wo.rotation * s.f_o[i];
        for (j, t) in tau.iter_mut().enumerate() {
            *t += jac.column(j).dot(&f_w);
        }
    }
    (f_c, tau)
}

/// At the reported limit every constraint holds and the binding one is at its bound.
///
/// * Linear mode: the limit is the root of the binding constraint's quadratic, so its
///   margin is zero and every other margin is >= 0, to round-off: 1e-9 of the margin's
///   scale (module docs).
/// * Continuation: the limit is the feasible end of the final bracket, so every margin
///   is >= 0 up to the solver's accuracy. That accuracy is alpha_tolerance relative on
///   alpha, i.e. alpha_tolerance times the force scale on a force margin (a unit
///   direction changes the contact forces by O(1) N per N). The bracketing judges each
///   trial on its corrected state evaluated exactly, the state reported at the limit
///   (docs/model.md 5.2), but the last accepted step's end (the bracket's feasible end
///   when no trial is feasible) is judged with the kinematics of its uncorrected state,
///   so the joint torques there may differ by the correction's remainder. Tolerance:
///   alpha_tolerance of each margin's scale. The binding constraint must also be crossed
///   just beyond the limit. That is checked by integrating
///   the path (constraints ignored) to alpha_max (1 + 1e-6): the bracket is 1e-9 wide, and
///   with step_tolerance 1e-8 the two integrations' paths agree to ~1e-10 relative
///   (tests/accuracy_tight.rs measures the error at that setting), so 1e-6 leaves a
///   thousandfold margin over both. Crossings with a tangent contact are excluded
///   automatically: the margin there must be <= 0 at the probe, which holds for a genuine
///   crossing.
///
/// With and without energy limits (set between 1.05 and 4 times the preload's energy),
/// so that energy limits bind in some cases.
#[test]
fn the_forces_at_the_limit_satisfy_every_constraint_and_the_binding_one_is_active() {
    let kinds = std::sync::Mutex::new(std::collections::BTreeMap::<String, usize>::new());
    let zero = AtomicUsize::new(0);
    run(
        "limit state",
        CASES,
        (any_scene(), energy_factor()),
        |(sc, ef), c| {
            let s = Settings {
                step_tolerance: 1e-8,
                ..settings()
            };
            let hand = scene::scene_hand(&sc);
            let mut g = scene::grasp(&sc, &hand);
            let pre = preload_or_reject(&g, sc.lambda, &s, c)?;
            set_energy_limit(&mut g, &pre, ef);
            let f_scale = pre.state.f_o.iter().map(|f| f.norm()).fold(0.0, f64::max);
            let dirs = scene::directions(&sc);
            for linear in [true, false] {
                let s = if linear {
                    Settings {
                        update_geometry: false,
                        ..s
                    }
                } else {
                    s
                };
                for (d, r) in dirs.iter().zip(all_alpha(&g, &pre, &dirs, &s, linear)) {
                    prop_assert!(r.alpha_max.is_finite() && r.alpha_max >= 0.0);
                    prop_assert!(
                        r.active.contains(&r.binding),
                        "binding {:?} not among the active {:?}",
                        r.binding,
                        r.active
                    );
                    let tol = if linear { 1e-9 } else { s.alpha_tolerance };
                    let m = margins(&g, &r.limit.f_c, &r.limit.q, &r.limit.torques);
                    if r.alpha_max == 0.0 {
                        // Only when the preload itself already violates the binding
                        // constraint (docs/model.md section 5: e.g. motors too weak for the
                        // squeeze); the limit state is then the preload.
                        let v = m.iter().find(|(b, _)| *b == r.binding).map(|(_, v)| *v);
                        prop_assert!(
                            v.is_some_and(|v| v < 0.0),
                            "alpha_max = 0 with {:?} not violated by the preload (margin {v:?})",
                            r.binding
                        );
                        zero.fetch_add(1, Ordering::Relaxed);
                        continue;
                    }
                    *kinds
                        .lock()
                        .unwrap()
                        .entry(format!("{:?}", r.binding.kind))
                        .or_default() += 1;
                    for (b, v) in &m {
                        let scale = margin_scale(&g, b, f_scale);
                        prop_assert!(
                            *v >= -tol * scale,
                            "linear {linear}: {b:?} violated at the limit: margin {v:.3e} (scale {scale:.3e})"
                        );
                    }
                    if r.binding.kind == ConstraintKind::Cap {
                        continue;
                    }
                    // Stability is not among the margins computed here: with three
                    // contacts not on one line G has rank 6 and K_O is positive definite
                    // whenever C is, so stability cannot bind on these grasps.
                    let bm = m.iter().find(|(b, _)| *b == r.binding).map(|(_, v)| *v);
                    prop_assert!(bm.is_some(), "unexpected binding {:?}", r.binding);
                    let bm = bm.unwrap_or_default();
                    let scale = margin_scale(&g, &r.binding, f_scale);
                    if linear {
                        prop_assert!(
                            bm <= tol * scale,
                            "binding {:?} not at its bound: margin {bm:.3e}",
                            r.binding
                        );
                    } else {
                        let mut ws = Workspace::new(&g);
                        let beyond = r.alpha_max * (1.0 + 1e-6);
                        let (st, _) =
                            integrate_to(&g, &pre, d, beyond, &s, Stepping::Adaptive, &mut ws)
                                .map_err(|e| TestCaseError::fail(e.to_string()))?;
                        let (f_c, tau) = state_forces(&g, &pre, d, &st);
                        let mb = margins(&g, &f_c, &st.q, &tau);
                        let v = mb
                            .iter()
                            .find(|(b, _)| *b == r.binding)
                            .map_or(f64::NAN, |(_, v)| *v);
                        prop_assert!(
                            v < 0.0,
                            "binding {:?} still holds at alpha_max (1 + 1e-6): margin {v:.3e} (at the limit {bm:.3e})",
                            r.binding
                        );
                    }
                    c.check();
                }
            }
            Ok(())
        },
    );
    let kinds = kinds.into_inner().unwrap();
    let zero = zero.into_inner();
    eprintln!("limit state: bindings {kinds:?}; {zero} preloads already at a limit");
    assert!(zero <= CASES as usize, "{zero} results were alpha_max = 0");
    assert!(
        kinds.len() >= 3,
        "the limits exercised only {kinds:?}: the strategy should make several kinds bind"
    );
}

// ---------------------------------------------------------------------------------
// 5. Equilibrium.
// ---------------------------------------------------------------------------------

/// The preload carries no net wrench (G f_int = 0 at the preloaded geometry) and the
/// path stays in equilibrium, G f + w_ext,O = 0, at a third, two thirds and the whole of
/// alpha_max. The residual is computed here from the state (the object model's contact
/// points at the state's forces, each force's wrench summed, the world-fixed load turned
/// into the state's O).
///
/// Tolerance: 1e-12 of the sum of the magnitudes of the terms summed (forces, their
/// moments and the load). The preload's pattern is projected onto null(G) at the
/// deformed geometry, and the frames' fixed point is iterated until it no longer changes;
/// the path is corrected onto the equilibrium manifold at every step (docs/model.md section
/// 2), which leaves the residual at round-off (~1e-16 per term) times the few-hundred
/// steps' accumulation, far below 1e-12; a discretisation error of the correction would
/// show at the step tolerance, 1e-5, instead.
#[test]
fn the_preload_is_internal_and_the_path_stays_in_equilibrium() {
    let worst = [Worst::default(), Worst::default()];
    run("equilibrium", CASES, any_scene(), |sc, c| {
        let s = settings();
        let hand = scene::scene_hand(&sc);
        let g = scene::grasp(&sc, &hand);
        let pre = preload_or_reject(&g, sc.lambda, &s, c)?;
        let none = Direction::force([0.0; 3]);
        let (r, scale) = scene::equilibrium_residual(&g, &none, &pre.state);
        worst[0].see(r.norm() / scale);
        prop_assert!(
            r.norm() <= 1e-12 * scale,
            "preload net wrench {:.3e} (scale {scale:.3e})",
            r.norm()
        );
        c.check();
        let dirs = scene::directions(&sc);
        let results = all_alpha(&g, &pre, &dirs, &s, false);
        let mut ws = Workspace::new(&g);
        for (d, res) in dirs.iter().zip(&results) {
            for frac in [1.0 / 3.0, 2.0 / 3.0, 1.0] {
                let (st, _) = integrate_to(
                    &g,
                    &pre,
                    d,
                    frac * res.alpha_max,
                    &s,
                    Stepping::Adaptive,
                    &mut ws,
                )
                .map_err(|e| TestCaseError::fail(e.to_string()))?;
                prop_assert!((st.alpha - frac * res.alpha_max).abs() <= 1e-12 * res.alpha_max);
                let (r, scale) = scene::equilibrium_residual(&g, d, &st);
                worst[1].see(r.norm() / scale);
                prop_assert!(
                    r.norm() <= 1e-12 * scale,
                    "at alpha = {:.4}: residual {:.3e} (scale {scale:.3e})",
                    st.alpha,
                    r.norm()
                );
                c.check();
            }
        }
        Ok(())
    });
    eprintln!(
        "equilibrium: largest relative residual preload {:.2e}, path {:.2e}",
        worst[0].get(),
        worst[1].get()
    );
}
