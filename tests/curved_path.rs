//! Loss of stability on a curved load path (docs/model.md section 5.1 item 4): the
//! Allegro Hand pinching the 12.8 mm pen of `examples/allegro_pen.toml`, with the
//! contacts, gains and squeeze of a design the planner met (the 20th global candidate of
//! that file's plan, seed 1), loaded upwards (+z of W). The pen turns in the hand as the
//! load grows (about 0.6 rad at 7 N) until, at alpha*, det M = det K_T / det K_O reaches
//! 0: the tangent stiffness under the dead load is singular there, the load path
//! branches, and past it the path the integrator follows depends on its step sizes
//! (Heun's method crept on for 100,000 steps and gave up, "stalls", and the planner
//! counted such designs as "other" failures after seconds each; without the det M
//! margin Kutta's method returns 7.65 N at step tolerance 1e-8 and 13.2 N at 1e-7).
//!
//! Checked, the second independently of det M and of the constraints: alpha_max stops
//! at alpha* with stability binding and converges on a reference at step tolerance
//! 1e-10 as the step tolerance tightens; and the equilibrium path followed by
//! `integrate_to` alone converges as the step tolerance tightens just below alpha* but
//! not just above it, where step control cannot follow it at all (the Dormand-Prince
//! pair stalls there; Kutta's method's tighter runs moved further apart): the path is
//! not unique beyond the point where alpha_max stopped. Skipped, with a message, where
//! `../shared/robots` is absent.

use std::path::PathBuf;

use graspwell::analysis::{self, ConstraintKind, Direction, Settings, Stepping, Workspace};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scenario_text() -> String {
    let hand = root().join("examples/hands/allegro.toml");
    format!(
        r#"hand = "{}"

[object]
kind = "rigid"
shape = "cylinder"
radius = 0.0064
height = 0.12
position = [0.1005, 0.02, 0.0072]
rpy = [-1.5707963267948966, 0.0, 0.0]

[[contact]]
finger = "thumb"
angle = 1.7796293972980495
h = 0.005967007909325391
kp = [3.290483334609886, 4.387311112813181, 3.290483334609886, 2.1936555564065907]

[[contact]]
finger = "index"
angle = -1.813766237041044
h = 0.02313549948609691
kp = [4.282287767731488, 5.709717023641985, 4.282287767731488, 2.8548585118209924]

[[contact]]
finger = "middle"
angle = -1.7685856121451093
h = -0.02961753235218722
kp = [3.882627843718099, 5.176837124957466, 3.882627843718099, 2.588418562478733]

[squeeze]
lambda = 10.85313730192869

[analysis]
q_start = [0,0.9,0.8,0.6,0,0.9,0.8,0.6,0,0.9,0.8,0.6,1.2,0.4,0.6,0.6]

[[direction]]
name = "+z"
force = [0.0, 0.0, 1.0]
"#,
        hand.display()
    )
}

/// The worst relative errors of alpha_max along `d`, stability binding at every run,
/// against a reference at step tolerance 1e-10 and bracket 1e-10: `[spread, e7, e8,
/// e9]`, the reference's own spread over three more runs at 1.1 to 1.35 times 1e-10,
/// then the worst over a cluster of eight step tolerances (1 to 2.15 times 1e-7, 1e-8
/// and 1e-9). Towards a stability limit the path's rates grow as 1 / det M and the
/// steps shrink with the distance left, so where the last steps fall, not the
/// tolerance alone, decides the error: each member of a cluster has its own step
/// sequence, and the worst of them is what the callers check, against the standards of
/// tests/accuracy_tight.rs for the benchmark sets (whose limits are friction, contact
/// and joint limits): within 5e-7 of the reference at the default tolerance, and a
/// reference converged to within 5e-8 (here both the reference's spread and the
/// cluster at 1e-9). Between them a fifth-order method's global error falls as
/// tol^(4/5), 6.3 per decade: at least fourfold from 1e-7 to 1e-8.
fn cluster_errors(
    grasp: &analysis::Grasp,
    pre: &analysis::Preloaded,
    d: &Direction,
    settings: &Settings,
    ws: &mut Workspace,
) -> [f64; 4] {
    const CLUSTER: [f64; 8] = [1.0, 1.1, 1.2, 1.35, 1.5, 1.7, 1.9, 2.15];
    let mut run = |tol: f64| {
        let with = Settings {
            step_tolerance: tol,
            alpha_tolerance: 1e-10,
            ..*settings
        };
        let a =
            analysis::alpha_max(grasp, pre, d, &with, ws).unwrap_or_else(|e| panic!("{tol}: {e}"));
        assert_eq!(
            a.binding.kind,
            ConstraintKind::Stability,
            "{tol}: {:?}",
            a.binding
        );
        a.alpha_max
    };
    let reference = run(1e-10);
    let mut worst = |tol: f64, members: &[f64]| {
        members
            .iter()
            .map(|m| ((run(tol * m) - reference) / reference).abs())
            .fold(0.0, f64::max)
    };
    let e = [
        worst(1e-10, &CLUSTER[1..4]),
        worst(1e-7, &CLUSTER),
        worst(1e-8, &CLUSTER),
        worst(1e-9, &CLUSTER),
    ];
    println!(
        "worst errors over the cluster: {:e} at 1e-7, {:e} at 1e-8, {:e} at 1e-9; the \
         reference's spread {:e}",
        e[1], e[2], e[3], e[0]
    );
    e
}

#[test]
fn alpha_max_stops_where_the_load_path_branches() {
    let urdf = root().join("../shared/robots/allegro_right.urdf");
    if !urdf.is_file() {
        eprintln!("skipped: {} is absent", urdf.display());
        return;
    }
    let dir = std::env::temp_dir().join(format!("graspwell_curved_path_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("pen.toml");
    std::fs::write(&path, scenario_text()).unwrap();
    let sc = graspwell::io::load_scenario(&path).unwrap_or_else(|e| panic!("{e}"));
    std::fs::remove_dir_all(&dir).ok();
    let (grasp, squeeze) = sc.variant_grasp(0).unwrap();
    let pre = analysis::preload(&grasp, &squeeze, &sc.q_start, &sc.settings).unwrap();
    let d = Direction::force([0.0, 0.0, 1.0]);
    let mut ws = Workspace::new(&grasp);
    let with = |step: f64, bracket: f64| Settings {
        step_tolerance: step,
        alpha_tolerance: bracket,
        ..sc.settings
    };
    let r = analysis::alpha_max(&grasp, &pre, &d, &sc.settings, &mut ws)
        .unwrap_or_else(|e| panic!("alpha_max: {e}"));
    assert_eq!(r.binding.kind, ConstraintKind::Stability, "{:?}", r.binding);
    assert!(r.steps < 1000, "{} steps", r.steps);
    let [spread, e7, e8, e9] = cluster_errors(&grasp, &pre, &d, &sc.settings, &mut ws);
    // (Measured 2.3e-7, 2.3e-8, 1.6e-8, spread 6.7e-9. Before the object's turn was in
    // the step-error norm (M8), the same clusters gave 3.7e-7 and 1.4e-7 at 1e-7 and
    // 1e-8: no convergence between them. The single runs this test checked then passed
    // by the luck of their step sequence.)
    assert!(
        spread <= 5e-8 && e7 <= 5e-7 && e8 <= e7 / 4.0 && e9 <= 5e-8,
        "worst errors {e7:e} at 1e-7, {e8:e} at 1e-8, {e9:e} at 1e-9; spread {spread:e}"
    );
    let a_star = r.alpha_max;

    // The path alone: the object's turn at f alpha* for step tolerances 1e-6, 1e-7,
    // 1e-8 against 1e-9 (rad); `Err` where step control could not follow the path.
    let spread = |f: f64, ws: &mut Workspace| {
        let mut turn = |tol: f64| {
            analysis::integrate_to(
                &grasp,
                &pre,
                &d,
                f * a_star,
                &with(tol, sc.settings.alpha_tolerance),
                Stepping::Adaptive,
                ws,
            )
            .map(|r| r.0.x_wo.rotation)
        };
        // (Once the tightest run stalls, the others are not run: each stall takes
        // the 100,000 steps of the guard.)
        match turn(1e-9) {
            Ok(b) => (
                [1e-6, 1e-7, 1e-8]
                    .map(|t| turn(t).map(|r| r.angle_to(&b)).map_err(|e| e.to_string())),
                None,
            ),
            Err(e) => ([0; 3].map(|_| Err(e.to_string())), Some(e)),
        }
    };
    let (below, _) = spread(0.999, &mut ws);
    let (above, stall) = spread(1.01, &mut ws);
    println!("turn differences below {below:?}, above {above:?}");
    // Below: the path is followed and converges: the turn's error falls over each
    // decade of tolerance, and by at least 25 over the two (measured: 3.8 and 13).
    let below: Vec<f64> = below
        .iter()
        .map(|r| r.clone().unwrap_or_else(|e| panic!("below alpha*: {e}")))
        .collect();
    assert!(
        below[0] < 1e-5 && below[1] < below[0] / 2.0 && below[2] < below[0] / 25.0,
        "{below:?}"
    );
    // Above: no convergence. Either step control cannot follow the path at all (it
    // stalls), or the runs at 1e-8 and 1e-9 differ by more than a thousand times what
    // they did below.
    let stalled = above.iter().any(|r| r.is_err());
    let apart = match &above {
        [Ok(a0), _, Ok(a2)] => *a2 > 1e3 * below[2].max(1e-9) && a2 > a0,
        _ => false,
    };
    assert!(stalled || apart, "{above:?} (below {below:?})");
    // A stall is a typed error, located on the setting that would change it.
    if let Some(e) = stall {
        assert!(
            matches!(e, graspwell::Error::Stalled { steps, .. } if steps == 100_000),
            "{e:?}"
        );
        match sc.locate_error(e) {
            graspwell::Error::Input { field, .. } => {
                assert_eq!(field, "analysis.step_tolerance (or squeeze.lambda)")
            }
            other => panic!("expected a located input error, got {other:?}"),
        }
    }
}

/// The Allegro sphere of `examples/allegro_sphere.toml` with the contacts, gains and
/// squeeze of a design its plan met (candidate 965 of `graspwell plan
/// examples/allegro_sphere.toml --task examples/shape_task.toml --budget 1000`), loaded
/// downwards (-z of W), its worst direction. Its stability limit is steep (det M falls
/// at about 64 per N just short of it, against 0.1 on the pen), so the steps that
/// approach it shrink to the floor of step control, 1e-14 alpha_cap, where a step is
/// taken without error control. Such steps once landed on another branch of the load
/// path, where det M is positive again, and the path went on past the limit: alpha_max
/// came out 8e-4 high at the default step tolerance (44.597 N against 44.5615), 9e-5 high
/// at 1e-8 before the turn was in the step-error norm, and the plan ranked the design by
/// it. Checked: the same convergence as the pen's, on the same standards.
#[test]
fn a_steep_stability_limit_is_not_stepped_past() {
    if !root().join("../shared/robots/allegro_right.urdf").is_file() {
        eprintln!("skipped: ../shared/robots/allegro_right.urdf is absent");
        return;
    }
    let text = format!(
        r#"hand = "{}"

[object]
kind = "rigid"
shape = "sphere"
radius = 0.014935
position = [0.100475, 0.022218, 0.012704]

[[contact]]
finger = "thumb"
azimuth = 2.0023021281211837
elevation = -1.2735912983381923
kp = [7.174712045012127, 9.566282726682836, 7.174712045012127, 4.783141363341418]

[[contact]]
finger = "index"
azimuth = 1.6453887384438248
elevation = 0.48527445394407787
kp = [2.835428994058492, 3.780571992077989, 2.835428994058492, 1.8902859960389946]

[[contact]]
finger = "middle"
azimuth = -1.7142822859320932
elevation = 0.6079648991888582
kp = [6.0, 8.0, 6.0, 4.0]

[squeeze]
lambda = 15.0

[analysis]
q_start = [0,0.9,0.8,0.6,0,0.9,0.8,0.6,0,0.9,0.8,0.6,1.2,0.4,0.6,0.6]

[[direction]]
name = "-z"
force = [0.0, 0.0, -1.0]
"#,
        root().join("examples/hands/allegro.toml").display()
    );
    let dir = std::env::temp_dir().join(format!("graspwell_steep_limit_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("sphere.toml");
    std::fs::write(&path, text).unwrap();
    let sc = graspwell::io::load_scenario(&path).unwrap_or_else(|e| panic!("{e}"));
    std::fs::remove_dir_all(&dir).ok();
    let (grasp, squeeze) = sc.variant_grasp(0).unwrap();
    let pre = analysis::preload(&grasp, &squeeze, &sc.q_start, &sc.settings).unwrap();
    let d = Direction::force([0.0, 0.0, -1.0]);
    let mut ws = Workspace::new(&grasp);
    let [spread, e7, e8, e9] = cluster_errors(&grasp, &pre, &d, &sc.settings, &mut ws);
    // (Measured 2.8e-7, 3.4e-8, 3.6e-9, spread 6.5e-11.)
    assert!(
        spread <= 5e-8 && e7 <= 5e-7 && e8 <= e7 / 4.0 && e9 <= 5e-8,
        "worst errors {e7:e} at 1e-7, {e8:e} at 1e-8, {e9:e} at 1e-9; spread {spread:e}"
    );
}
