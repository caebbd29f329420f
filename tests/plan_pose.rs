//! Object-pose search (issue 9, item 5): `[search.object_pose]` lets the planner choose
//! where the object sits in the hand together with contacts, gains and squeeze.
//!
//! The hand is a two-finger gripper written here: each finger a Cartesian chain of
//! three prismatic joints (x, y, z of W, limits +-0.1 m), "left" pushing +x from
//! x = -0.07 m, "right" pushing -x from x = +0.07 m, equal gains; its palm carries a
//! collision box under the object (z in [-0.08, -0.04] m). The object is a rigid
//! 0.10 x 0.06 x 0.04 m box, its contacts at the centres of its -x and +x faces (given
//! in O: they move with the object). Facts checked, each independent of the search:
//! - symmetry: the task (+-y, +-z) and the grasp are symmetric under the mirrors
//!   y -> -y and z -> -z, and a rotation about z tilts the grasp line against the
//!   load, so the best pose has no rotation; a brute-force scan over the rotation
//!   (evaluate_candidate on poses built here) confirms it, and the planner's best
//!   score lies within 1 % of the centred pose's;
//! - reach and collision, in closed form: a pose with |y| > 0.1 m puts a contact out of
//!   the y joints' reach, one with z < -0.02 m puts the box into the palm's box;
//! - determinism: the result's JSON is the same for 1 and 2 threads.

use std::path::{Path, PathBuf};

#[path = "support/cartesian_hand.rs"]
mod cartesian_hand;
use cartesian_hand::{directions, finger_toml, finger_urdf};

/// Both fingers' gains, N/m.
const KP: [f64; 3] = [1000.0, 400.0, 400.0];

use graspwell::io::{Scenario, load_scenario};
use graspwell::planner::{
    Design, Outcome, Planner, PoseRange, SearchSpace, check_grasp, evaluate_candidate, workspace,
};

const SCENARIO: &str = r#"hand = "duo.toml"

[object]
kind = "rigid"
shape = "box"
size = [0.10, 0.06, 0.04]

[[contact]]
finger = "left"
face = "-x"
uv = [0.0, 0.0]

[[contact]]
finger = "right"
face = "+x"
uv = [0.0, 0.0]

[squeeze]
lambda = 10.0
"#;

/// The hand and a scenario with `search` appended, in a fresh directory.
fn setup(name: &str, search: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("graspwell-plan-pose-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let urdf = format!(
        "<robot name=\"duo\">\n  <link name=\"palm\">\n    <collision><origin xyz=\"0 0 -0.06\"/><geometry><box size=\"0.3 0.3 0.04\"/></geometry></collision>\n  </link>\n{}{}</robot>\n",
        finger_urdf("left", -0.07, 0.0, 1.0),
        finger_urdf("right", 0.07, 0.0, -1.0),
    );
    std::fs::write(d.join("duo.urdf"), urdf).unwrap();
    let hand = format!(
        "name = \"duo\"\nurdf = \"duo.urdf\"\n\n{}{}",
        finger_toml("left", KP),
        finger_toml("right", KP)
    );
    std::fs::write(d.join("duo.toml"), hand).unwrap();
    let sc = d.join("scenario.toml");
    std::fs::write(&sc, format!("{SCENARIO}\n{search}")).unwrap();
    sc
}

fn load(p: &Path) -> Scenario {
    load_scenario(p).unwrap_or_else(|e| panic!("{e}"))
}

fn score(sc: &Scenario, d: &Design) -> Option<f64> {
    let mut ws = workspace(sc).unwrap();
    match evaluate_candidate(sc, d, &directions(), &mut ws).unwrap() {
        Outcome::Feasible(c) => Some(c.score),
        _ => None,
    }
}

const SYMMETRIC: &str = r#"[search]
budget = 300
seed = 3
refine = 0.3

[search.object_pose]
x = [-0.01, 0.01]
rz = [-0.3, 0.3]
"#;

#[test]
fn the_centred_unrotated_pose_is_optimal_by_symmetry_and_the_search_finds_it() {
    let sc = load(&setup("symmetric", SYMMETRIC));
    let centred = Design::from_scenario(&sc);
    let s0 = score(&sc, &centred).expect("the centred pose is feasible");
    // Brute force over the rotation about z (poses built here): none beats the
    // unrotated pose, and the scan is symmetric (rz -> -rz is the mirror y -> -y).
    for k in 1..=6 {
        let a = 0.05 * k as f64;
        let at = |rz: f64| {
            let mut d = centred.clone();
            d.x_wo = PoseRange::pose(&sc.x_wo, [0.0; 3], [0.0, 0.0, rz]);
            score(&sc, &d).expect("feasible")
        };
        let (plus, minus) = (at(a), at(-a));
        assert!(plus <= s0 * (1.0 + 1e-9), "rz = {a}: {plus} > {s0}");
        assert!(
            (plus - minus).abs() <= 1e-6 * s0,
            "rz = +-{a}: {plus} vs {minus}"
        );
    }
    let r = Planner::from_scenario(&sc, &directions())
        .unwrap()
        .threads(2)
        .run()
        .unwrap();
    let best = r.best.as_ref().expect("feasible");
    assert!(
        (best.score - s0).abs() <= 0.01 * s0,
        "best {} vs the centred pose's {s0}",
        best.score
    );
    let pose = best.object_pose.as_ref().expect("the pose is reported");
    assert!(pose.position[0].abs() <= 0.01 + 1e-12);
    // The best rotation is small: the quaternion's z part is sin(rz / 2).
    assert!(pose.quaternion_wxyz[3].abs() < (0.3f64 / 2.0).sin());
}

const REACH: &str = r#"[search]
budget = 400
seed = 1
refine = 0.2

[search.object_pose]
y = [-0.15, 0.15]
z = [-0.03, 0.0]
"#;

#[test]
fn pose_search_never_returns_an_unreachable_or_colliding_grasp() {
    let sc = load(&setup("reach", REACH));
    let r = Planner::from_scenario(&sc, &directions())
        .unwrap()
        .threads(2)
        .top(16)
        .run()
        .unwrap();
    let c = &r.counts;
    // A third of the y range is out of reach, a third of the z range in the palm.
    assert!(c.by_reason.unreachable > 0, "{c:?}");
    assert!(c.by_reason.collision > 0, "{c:?}");
    assert!(!r.top.is_empty());
    for cand in &r.top {
        let p = cand.object_pose.as_ref().unwrap().position;
        assert!(
            p[1].abs() <= 0.1 + 1e-9,
            "out of the y joints' reach: {p:?}"
        );
        assert!(p[2] >= -0.02 - 1e-9, "the box is in the palm: {p:?}");
        // Placing and preloading the design again succeeds.
        check_grasp(&sc, &cand.design, &directions()).unwrap();
    }
}

#[test]
fn pose_search_is_byte_identical_for_one_and_two_threads() {
    let sc = load(&setup("threads", REACH));
    let run = |t: usize| {
        let r = Planner::from_scenario(&sc, &directions())
            .unwrap()
            .budget(150)
            .threads(t)
            .run()
            .unwrap();
        serde_json::to_string(&r).unwrap()
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert!(one.contains("\"object_pose\""));
}

#[test]
fn empty_pose_ranges_are_refused_naming_the_file_and_field() {
    for (search, field) in [
        (
            "[search.object_pose]\nx = [0.01, -0.01]\n",
            "search.object_pose.x",
        ),
        ("[search.object_pose]\n", "search.object_pose"),
        (
            "[search.object_pose]\nrz = [-4.0, 0.0]\n",
            "search.object_pose.rz",
        ),
        (
            "[search.object_pose]\nroll = [0.0, 0.1]\n",
            "search.object_pose.roll",
        ),
    ] {
        let path = setup("bad", &format!("[search]\n{search}"));
        let sc = load(&path);
        let e = SearchSpace::from_scenario(&sc).unwrap_err().to_string();
        assert!(e.contains(&path.display().to_string()), "{e}");
        assert!(e.contains(field), "{field}: {e}");
    }
}

#[test]
fn the_bundled_box_pose_example_plans_a_grasp_within_its_pose_range() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let sc = load(&root.join("examples/box_pose_plan.toml"));
    let task = graspwell::io::load_task(&root.join("examples/shape_task.toml")).unwrap();
    let space = SearchSpace::from_scenario(&sc).unwrap();
    let pr = space.object_pose.expect("the example searches the pose");
    let r = Planner::from_scenario(&sc, &task.directions)
        .unwrap()
        .budget(200)
        .threads(2)
        .run()
        .unwrap();
    let best = r.best.as_ref().expect("a feasible grasp");
    let p = best.object_pose.as_ref().unwrap().position;
    for (iv, v) in pr.position.iter().zip(p) {
        assert!(
            iv.min - 1e-12 <= v && v <= iv.max + 1e-12,
            "{v} outside {iv:?}"
        );
    }
}
