//! Loss of stability along the load path (docs/model.md section 5.1, stability): under a dead load
//! the tangent stiffness K_T of a grasp can turn singular before any contact slips
//! (det M = det K_T / det K_O reaches 0). Beyond that point the equilibrium the path
//! follows is unstable (K_T has a negative eigenvalue; hand and load are conservative),
//! so alpha_max is there, with the stability constraint binding. Before det M was part of the stability margin, the
//! continuation crept towards alpha* for 100,000 steps and gave up ("stalls"), or
//! stepped past it onto the unstable branch.
//!
//! The grasp: the Allegro Hand pinching the 12.8 mm pen of `examples/allegro_pen.toml`,
//! with the contacts, gains and squeeze of a design the planner met (the 20th global
//! candidate of that file's plan, seed 1), loaded upwards (+z of W): the pen turns in
//! the hand as the load grows (about 0.6 rad at 7 N) until, at alpha*, det M reaches 0
//! and the grasp loses stability. Independent check: the equilibrium path followed by
//! `integrate_to` alone (no constraints) is continuous up to alpha* and, 1 % beyond it,
//! has snapped to an equilibrium turned far away. Skipped, with a message, where
//! `../shared/robots` is absent.

use std::path::PathBuf;

use graspwell::analysis::{self, Direction, Stepping, Workspace};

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

#[test]
fn alpha_max_stops_where_the_grasp_loses_stability_and_the_pen_snaps() {
    let urdf = root().join("../shared/robots/allegro_right.urdf");
    if !urdf.is_file() {
        eprintln!("skipped: {} is absent", urdf.display());
        return;
    }
    let dir = std::env::temp_dir().join(format!("graspwell_limit_point_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("pen_fold.toml");
    std::fs::write(&path, scenario_text()).unwrap();
    let sc = graspwell::io::load_scenario(&path).unwrap_or_else(|e| panic!("{e}"));
    std::fs::remove_dir_all(&dir).ok();
    let (grasp, squeeze) = sc.variant_grasp(0).unwrap();
    let pre = analysis::preload(&grasp, &squeeze, &sc.q_start, &sc.settings).unwrap();
    let d = Direction::force([0.0, 0.0, 1.0]);
    let mut ws = Workspace::new(&grasp);
    let r = analysis::alpha_max(&grasp, &pre, &d, &sc.settings, &mut ws)
        .unwrap_or_else(|e| panic!("alpha_max: {e}"));
    assert_eq!(
        r.binding.kind,
        analysis::ConstraintKind::Stability,
        "{:?} at {}",
        r.binding,
        r.alpha_max
    );
    let a_star = r.alpha_max;
    assert!(a_star > 1.0 && a_star < 20.0, "{a_star}");

    // The equilibrium path itself, followed by integrate_to (step control only, no
    // constraints): continuous up to alpha*, and just beyond it the pen snaps to
    // another equilibrium, turned far from the one it had (the grasp has failed).
    let r_wo_at = |f: f64, ws: &mut Workspace| {
        let (s, _) = analysis::integrate_to(
            &grasp,
            &pre,
            &d,
            a_star * f,
            &sc.settings,
            Stepping::Adaptive,
            ws,
        )
        .unwrap_or_else(|e| panic!("integrate_to {f} alpha*: {e}"));
        s.x_wo.rotation
    };
    let (r_a, r_b) = (r_wo_at(0.99, &mut ws), r_wo_at(0.999, &mut ws));
    let r_c = r_wo_at(1.01, &mut ws);
    let (before, after) = (r_a.angle_to(&r_b), r_b.angle_to(&r_c));
    assert!(
        before < 0.02,
        "the path turns {before} rad from 0.99 to 0.999 alpha*"
    );
    assert!(
        after > 0.3,
        "the path turns only {after} rad from 0.999 to 1.01 alpha*: no snap at alpha* = {a_star}"
    );
}
