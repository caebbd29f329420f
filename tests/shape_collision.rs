//! Collision of the hand's links with the object (issue 9, step 3), on hand-made cases:
//! a two-finger Cartesian gripper (three prismatic joints per finger, x, y, z of W)
//! squeezing a rigid 0.10 x 0.06 x 0.04 m box between its -x and +x faces, with a
//! collision box (edge 0.01 m) on the left finger's middle link placed, at the grasp's
//! configuration, through the object, 0.1 mm into it, 0.1 mm clear of it or far from
//! it; and a collision sphere on the pad link at the pad, which touches the object by
//! design and is not counted.
//!
//! At the grasp the left finger's pad centre is at (-0.055, 0, 0) in W (the -x face at
//! -0.05 plus the 0.005 m pad radius), so the middle link's frame (after the y joint,
//! q_y = 0) is at (-0.055, 0, 0) with W's axes: a collision origin (dx, dy, 0) in that
//! link puts the box's centre at (-0.055 + dx, dy, 0).

use std::path::PathBuf;

#[path = "support/cartesian_hand.rs"]
mod cartesian_hand;
use cartesian_hand::{finger_urdf, finger_urdf_with};

use graspwell::analysis::{Direction, TaskDirection};
use graspwell::io::{Scenario, load_scenario};
use graspwell::planner::{
    Design, HandCollision, Outcome, Planner, Reason, evaluate_candidate, workspace,
};

fn urdf(middle_collision: &str, tip_collision: &str) -> String {
    format!(
        "<robot name=\"g\">\n  <link name=\"palm\"><collision><origin xyz=\"0 0 -0.2\"/><geometry><box size=\"0.2 0.1 0.02\"/></geometry></collision></link>\n{}{}</robot>\n",
        finger_urdf_with("left", -0.07, 0.0, 1.0, middle_collision, tip_collision),
        finger_urdf("right", 0.07, 0.0, -1.0)
    )
}

const HAND: &str = r#"name = "g"
urdf = "g.urdf"

[[finger]]
name = "left"
base = "palm"
tip = "left_tip"
tip_offset = [0.0, 0.0, 0.0]
pad_radius = 0.005
pad_compliance = { normal = 1.0e-5, tangential = 2.0e-5 }
kp = [2000.0, 1000.0, 1000.0]
mu = 0.5

[[finger]]
name = "right"
base = "palm"
tip = "right_tip"
tip_offset = [0.0, 0.0, 0.0]
pad_radius = 0.005
pad_compliance = { normal = 1.0e-5, tangential = 2.0e-5 }
kp = [2000.0, 1000.0, 1000.0]
mu = 0.5
"#;

const SCENARIO: &str = r#"hand = "g.toml"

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

[search]
budget = 12
"#;

fn case(name: &str, middle: &str, tip: &str) -> (PathBuf, Scenario) {
    let d = std::env::temp_dir().join(format!(
        "graspwell-shape-collision-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("g.urdf"), urdf(middle, tip)).unwrap();
    std::fs::write(d.join("g.toml"), HAND).unwrap();
    let p = d.join("scenario.toml");
    std::fs::write(&p, SCENARIO).unwrap();
    let sc = load_scenario(&p).unwrap_or_else(|e| panic!("{name}: {e}"));
    (d, sc)
}

fn cube_at(dx: f64, dy: f64) -> String {
    format!(
        "<collision><origin xyz=\"{dx} {dy} 0\"/><geometry><box size=\"0.01 0.01 0.01\"/></geometry></collision>"
    )
}

fn dirs() -> Vec<TaskDirection> {
    vec![TaskDirection {
        name: "-z".into(),
        direction: Direction::force([0.0, 0.0, -1.0]),
        required: 1.0,
    }]
}

fn outcome(sc: &Scenario) -> Outcome {
    let mut ws = workspace(sc).unwrap();
    evaluate_candidate(sc, &Design::from_scenario(sc), &dirs(), &mut ws).unwrap()
}

#[test]
fn a_link_through_or_into_the_object_makes_the_candidate_infeasible_naming_the_link() {
    // Box centre x = -0.055 + dx; its +x face at -0.05 + dx: dx = 0.03 puts the box
    // deep inside the object, dx = 1e-4 0.1 mm into the -x face (off the pad: dy =
    // 0.02 m, still over the face, |y| < 0.03).
    for (name, dx, dy) in [("through", 0.03, 0.0), ("into", 1e-4, 0.02)] {
        let (d, sc) = case(name, &cube_at(dx, dy), "");
        match outcome(&sc) {
            Outcome::Infeasible(inf) => {
                assert_eq!(inf.reason, Reason::Collision, "{name}: {}", inf.message);
                assert!(inf.message.contains("'left_y'"), "{name}: {}", inf.message);
            }
            other => panic!("{name}: expected a collision, got {other:?}"),
        }
        // The planner counts them by reason, and its example names the link.
        let r = Planner::from_scenario(&sc, &dirs()).unwrap().run().unwrap();
        assert_eq!(r.counts.by_reason.collision, r.counts.evaluated, "{name}");
        assert_eq!(r.counts.feasible, 0);
        let json = serde_json::to_string(&r).unwrap();
        assert!(json.contains("left_y"), "{name}: {json}");
        let _ = std::fs::remove_dir_all(&d);
    }
}

#[test]
fn a_link_clear_of_the_object_and_the_pad_link_at_its_pad_are_feasible() {
    for (name, middle, tip) in [
        // 0.1 mm clear of the -x face.
        ("clear", cube_at(-1e-4, 0.02), String::new()),
        // Far away.
        ("far", cube_at(-0.03, 0.0), String::new()),
        // The pad link's own sphere at the pad (radius 0.005 m about the pad centre):
        // it touches the object at the contact, as the pad does.
        (
            "pad",
            String::new(),
            "<collision><geometry><sphere radius=\"0.005\"/></geometry></collision>".to_string(),
        ),
    ] {
        let (d, sc) = case(name, &middle, &tip);
        assert!(
            sc.collision.as_ref().unwrap().n_links() >= 1,
            "{name}: the collision model has the links"
        );
        match outcome(&sc) {
            Outcome::Feasible(c) => assert!(c.score > 0.0, "{name}"),
            other => panic!("{name}: expected feasible, got {other:?}"),
        }
        let _ = std::fs::remove_dir_all(&d);
    }
}

#[test]
fn link_poses_of_the_collision_model_follow_the_kinematics() {
    // The collision model's own chain walk (from the URDF) against the hand model's
    // forward kinematics, at an arbitrary configuration.
    let (d, sc) = case(
        "poses",
        &cube_at(0.01, 0.0),
        "<collision><geometry><sphere radius=\"0.004\"/></geometry></collision>",
    );
    let model = &sc.hand.model;
    let col = HandCollision::from_urdf(model, &sc.hand.urdf_path).unwrap();
    let q = [0.013, -0.021, 0.034, 0.002, 0.011, -0.017];
    let mut data = graspwell::hand::HandData::new(model);
    graspwell::hand::forward_kinematics(model, &mut data, &q);
    let tip = col.link_pose(model, &q, "left_tip").unwrap();
    assert!((tip.translation.vector - data.x_wt[0].translation.vector).norm() < 1e-15);
    // The middle link: after the x and y joints, W's axes: (-0.07 + qx, qy, 0).
    let mid = col.link_pose(model, &q, "left_y").unwrap();
    let expected = nalgebra::Vector3::new(-0.07 + 0.013, -0.021, 0.0);
    assert!(
        (mid.translation.vector - expected).norm() < 1e-15,
        "{mid:?}"
    );
    // The palm is fixed in W.
    assert!(
        col.link_pose(model, &q, "palm")
            .unwrap()
            .translation
            .vector
            .norm()
            < 1e-15
    );
    let _ = std::fs::remove_dir_all(&d);
}
