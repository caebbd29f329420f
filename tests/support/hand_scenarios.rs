//! The grasps of the public hands used by `cli/tests/hands.rs` and `benches/hands.rs`:
//! the hand files of `tests/fixtures/hands/` and, for each, a scenario built from
//! forward kinematics at a chosen posture (see `cli/tests/hands.rs`).

// Each user compiles this module and uses only part of it.
#![allow(dead_code)]

use std::path::PathBuf;

use graspwell::hand::{HandData, forward_kinematics, load_hand};
use graspwell::io::{Scenario, parse_scenario};
use nalgebra::{DMatrix, DVector, Point3, Vector3};

/// One public hand: its fixture, the posture of the grasp (a fraction of each joint's
/// range, in the order of q) and whether the grasp has a mirror plane.
pub struct HandCase {
    pub file: &'static str,
    /// Fraction of each joint variable's range at the grasp posture.
    pub posture: &'static [f64],
    /// Squeeze lambda (N): LEAP's servos bear 0.95 N m, so it squeezes gently.
    pub lambda: f64,
    /// Pairs of directions (indices into [`DIRECTIONS`]) that the hand's mirror plane
    /// maps onto each other, so that their alpha_max agree.
    pub mirror: &'static [(usize, usize)],
}

pub const CASES: &[HandCase] = &[
    HandCase {
        file: "allegro_right.toml",
        lambda: 10.0,
        mirror: &[],
        posture: &[
            0.5, 0.55, 0.45, 0.45, //
            0.5, 0.55, 0.45, 0.45, //
            0.5, 0.55, 0.45, 0.45, //
            0.8, 0.6, 0.45, 0.45,
        ],
    },
    HandCase {
        file: "leap_right.toml",
        lambda: 2.0,
        mirror: &[],
        posture: &[
            0.5, 0.5, 0.5, 0.5, //
            0.5, 0.5, 0.5, 0.5, //
            0.5, 0.5, 0.5, 0.5, //
            0.5, 0.5, 0.5, 0.5,
        ],
    },
    HandCase {
        file: "barrett_hand.toml",
        lambda: 10.0,
        mirror: &[],
        posture: &[0.5, 0.6, 0.5, 0.5, 0.6, 0.5, 0.6, 0.5],
    },
    HandCase {
        file: "robotiq_3f.toml",
        lambda: 10.0,
        mirror: &[],
        posture: &[0.4, 0.2, 0.3, 0.3, 0.6, 0.2, 0.3, 0.3, 0.2, 0.3, 0.3],
    },
    HandCase {
        file: "franka_hand.toml",
        posture: &[0.5],
        lambda: 10.0,
        // Mirror y -> -y (the fingers' plane): fy and the moments about x and z flip;
        // mirror x -> -x: fx flips; z -> -z likewise.
        mirror: &[(0, 1), (2, 3), (4, 5), (6, 7), (10, 11)],
    },
    HandCase {
        file: "schunk_sdh.toml",
        posture: &[0.3, 0.5, 0.6, 0.5, 0.6, 0.5, 0.6],
        lambda: 10.0,
        // Mirror y -> -y (f1 and f2 mirror each other, the thumb lies in the plane).
        mirror: &[(2, 3), (6, 7), (10, 11)],
    },
];

pub fn fixtures() -> PathBuf {
    repo_root().join("tests/fixtures/hands")
}

/// The grasp scenario of `case` as TOML text (see the module doc), with its posture's
/// q as the placement start.
pub fn scenario_text(case: &HandCase, lambda: f64) -> String {
    let hand = load_hand(&fixtures().join(case.file)).unwrap_or_else(|e| panic!("{e}"));
    let m = &hand.model;
    assert_eq!(case.posture.len(), m.nq(), "{}: posture length", case.file);
    let q: Vec<f64> = m
        .joints
        .iter()
        .zip(case.posture)
        .map(|(j, t)| j.lower + t * (j.upper - j.lower))
        .collect();
    let mut data = HandData::new(m);
    forward_kinematics(m, &mut data, &q);
    let n = m.fingers.len();
    let pads: Vec<Point3<f64>> = data.p_wpad.clone();
    let c = pads.iter().map(|p| p.coords).sum::<Vector3<f64>>() / n as f64;
    let normals: Vec<Vector3<f64>> = pads.iter().map(|p| (c - p.coords).normalize()).collect();
    // a = 1 - N^T (N N^T)^+ N 1: the internal normal forces closest to all ones.
    let nm = DMatrix::from_fn(3, n, |r, k| normals[k][r]);
    let ones = DVector::from_element(n, 1.0);
    let nnt = &nm * nm.transpose();
    let pinv = nnt.pseudo_inverse(1e-12).unwrap();
    let a = &ones - nm.transpose() * (pinv * (&nm * &ones));
    let amax = a.max();
    assert!(
        a.min() > 0.1 * amax,
        "{}: the posture gives no squeeze that pushes at every contact: {a}",
        case.file
    );
    let mut t = format!(
        "hand = \"{}\"\n\n[object]\nkind = \"rigid\"\nposition = [{:?}, {:?}, {:?}]\n\n",
        case.file, c.x, c.y, c.z
    );
    let mut pattern = Vec::new();
    for k in 0..n {
        let rho = m.fingers[k].pad.radius;
        let p = pads[k].coords + normals[k] * rho - c;
        let nn = normals[k];
        t += &format!(
            "[[contact]]\nfinger = \"{}\"\npoint = [{:?}, {:?}, {:?}]\nnormal = [{:?}, {:?}, {:?}]\n\n",
            m.fingers[k].name, p.x, p.y, p.z, nn.x, nn.y, nn.z
        );
        pattern.extend([0.0, 0.0, a[k] / amax]);
    }
    t += &format!("[squeeze]\nlambda = {lambda:?}\npattern = {pattern:?}\n\n");
    t += &format!("[analysis]\nalpha_cap = 1000.0\nq_start = {q:?}\n\n");
    for (name, w) in DIRECTIONS {
        t += &format!("[[direction]]\nname = \"{name}\"\nwrench = {w:?}\n\n");
    }
    t += "[search]\nbudget = 48\nseed = 1\nlambda = [1.0, 4.0]\ngain_scale = [0.5, 2.0]\n";
    t
}

/// Unit forces (N) along +-x, +-y, +-z of W, then moments of 0.01 N m about them.
pub const DIRECTIONS: [(&str, [f64; 6]); 12] = [
    ("+fx", [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
    ("-fx", [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
    ("+fy", [0.0, 1.0, 0.0, 0.0, 0.0, 0.0]),
    ("-fy", [0.0, -1.0, 0.0, 0.0, 0.0, 0.0]),
    ("+fz", [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]),
    ("-fz", [0.0, 0.0, -1.0, 0.0, 0.0, 0.0]),
    ("+mx", [0.0, 0.0, 0.0, 0.01, 0.0, 0.0]),
    ("-mx", [0.0, 0.0, 0.0, -0.01, 0.0, 0.0]),
    ("+my", [0.0, 0.0, 0.0, 0.0, 0.01, 0.0]),
    ("-my", [0.0, 0.0, 0.0, 0.0, -0.01, 0.0]),
    ("+mz", [0.0, 0.0, 0.0, 0.0, 0.0, 0.01]),
    ("-mz", [0.0, 0.0, 0.0, 0.0, 0.0, -0.01]),
];

pub fn scenario(case: &HandCase) -> Scenario {
    let text = scenario_text(case, case.lambda);
    parse_scenario(&text, &fixtures().join("generated.toml"))
        .unwrap_or_else(|e| panic!("{}: {e}\n{text}", case.file))
}

/// The Franka hand's grasp of [`scenario_text`] with soft-finger pads
/// (`franka_hand_soft.toml`, docs/model.md section 11.3) and the default squeeze (the
/// generated pattern has 3 values per contact; a soft contact takes 4).
pub fn franka_soft_text() -> String {
    let case = CASES.iter().find(|c| c.file == "franka_hand.toml").unwrap();
    scenario_text(case, case.lambda)
        .replace(
            "hand = \"franka_hand.toml\"",
            "hand = \"franka_hand_soft.toml\"",
        )
        .lines()
        .filter(|l| !l.starts_with("pattern = "))
        .collect::<Vec<_>>()
        .join("\n")
}

/// [`franka_soft_text`], parsed.
pub fn franka_soft_scenario() -> Scenario {
    let text = franka_soft_text();
    parse_scenario(&text, &fixtures().join("generated.toml"))
        .unwrap_or_else(|e| panic!("franka_hand_soft.toml: {e}\n{text}"))
}

/// The repository root: the manifest directory of the test's package, whose tests are
/// either the library's (the root) or the command line's (`cli/`, one level down).
fn repo_root() -> PathBuf {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    if manifest.ends_with("cli") {
        manifest.parent().expect("cli/ has a parent").to_path_buf()
    } else {
        manifest
    }
}
