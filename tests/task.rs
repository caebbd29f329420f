//! Task files (issue 4, item 2): explicit directions, the disturbances m (g - a) derived
//! from a straight move or from waypoints, the bundled example tasks, and the bad input
//! (every error names the file and the field).
//!
//! The expected loads are computed by hand here from w = m (g - a), independently of
//! the library's derivation.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use graspwell::Error;
use graspwell::analysis::TaskDirection;
use graspwell::io::{
    Waypoint, load_scenario, load_task, move_directions, straight_accelerations, straight_move,
    waypoint_accelerations, waypoint_move,
};

const S: f64 = std::f64::consts::FRAC_1_SQRT_2;
const G: [f64; 3] = [0.0, 0.0, -9.81];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A task file with `text` in a fresh temporary directory.
fn write_task(text: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "graspwell_task_{}_{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("task.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn force(d: &TaskDirection) -> [f64; 3] {
    let w = d.direction.wrench_w;
    assert_eq!(
        [w[3], w[4], w[5]],
        [0.0; 3],
        "{}: a derived load has no moment",
        d.name
    );
    [w[0], w[1], w[2]]
}

fn close(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    a.iter().zip(&b).all(|(x, y)| (x - y).abs() <= tol)
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

/// Assert that `got` holds exactly the (unit force direction, required) pairs of `want`,
/// in any order.
fn assert_directions(got: &[TaskDirection], want: &[([f64; 3], f64)], tol: f64) {
    assert_eq!(
        got.len(),
        want.len(),
        "directions: {:#?}\nexpected: {want:?}",
        got.iter()
            .map(|d| (force(d), d.required))
            .collect::<Vec<_>>()
    );
    for (f, s) in want {
        assert!(
            got.iter()
                .any(|d| close(force(d), *f, tol) && (d.required - s).abs() <= tol * s.max(1.0)),
            "no direction {f:?} with required {s}: got {:?}",
            got.iter()
                .map(|d| (force(d), d.required))
                .collect::<Vec<_>>()
        );
    }
    for d in got {
        assert!(d.required.is_finite() && d.required > 0.0, "{}", d.name);
        assert!(!d.name.is_empty());
    }
}

// ---------------------------------------------------------------------------------
// Derivation

#[test]
fn straight_move_gives_the_hand_computed_loads() {
    // m = 0.2 kg, g = (0, 0, -9.81), peak 3 m/s^2 along x.
    // Speeding up, a = +3 x: w = 0.2 (-3, 0, -9.81); braking, a = -3 x: 0.2 (3, 0, -9.81);
    // cruise, a = 0: 0.2 (0, 0, -9.81).
    let n = (9.0f64 + 9.81 * 9.81).sqrt();
    let want = [
        ([-3.0 / n, 0.0, -9.81 / n], 0.2 * n),
        ([3.0 / n, 0.0, -9.81 / n], 0.2 * n),
        ([0.0, 0.0, -1.0], 0.2 * 9.81),
    ];
    let got = straight_move(0.2, G, [1.0, 0.0, 0.0], 3.0).unwrap();
    assert_directions(&got, &want, 1e-12);
    // The direction is normalised: a longer vector along x gives the same loads.
    let got = straight_move(0.2, G, [5.0, 0.0, 0.0], 3.0).unwrap();
    assert_directions(&got, &want, 1e-12);
    // The pure function on the same accelerations agrees.
    let acc = straight_accelerations([2.0, 0.0, 0.0], 3.0);
    assert_eq!(acc, [[3.0, 0.0, 0.0], [-3.0, 0.0, 0.0], [0.0; 3]]);
    assert_directions(&move_directions(0.2, G, &acc), &want, 1e-12);
}

#[test]
fn straight_move_off_axis() {
    // Along (1, 1, 0)/sqrt(2) at 2 m/s^2, m = 0.5 kg: a = +-(sqrt 2, sqrt 2, 0).
    let r = 2.0f64.sqrt();
    let up = [-r, -r, -9.81];
    let down = [r, r, -9.81];
    let norm = (2.0 * 2.0 + 9.81f64 * 9.81).sqrt();
    let want = [
        (unit(up), 0.5 * norm),
        (unit(down), 0.5 * norm),
        ([0.0, 0.0, -1.0], 0.5 * 9.81),
    ];
    let got = straight_move(0.5, G, [1.0, 1.0, 0.0], 2.0).unwrap();
    assert_directions(&got, &want, 1e-12);
}

#[test]
fn gravity_off_gives_exactly_two_opposite_directions() {
    let got = straight_move(0.2, [0.0; 3], [0.0, 0.0, 2.0], 3.0).unwrap();
    // a = +3 z: w = -0.6 z; a = -3 z: w = +0.6 z; cruise: zero load, skipped.
    assert_directions(
        &got,
        &[([0.0, 0.0, -1.0], 0.6), ([0.0, 0.0, 1.0], 0.6)],
        1e-12,
    );
    let (a, b) = (force(&got[0]), force(&got[1]));
    assert_eq!([a[0] + b[0], a[1] + b[1], a[2] + b[2]], [0.0; 3]);
}

#[test]
fn zero_loads_are_skipped_not_nan() {
    assert!(move_directions(1.0, [0.0; 3], &[[0.0; 3], [0.0; 3]]).is_empty());
    // A zero peak under gravity: one direction (straight down), not three.
    let got = straight_move(1.0, G, [1.0, 0.0, 0.0], 0.0).unwrap();
    assert_directions(&got, &[([0.0, 0.0, -1.0], 9.81)], 1e-12);
    // A free fall (a = g) is a zero load too.
    let got = move_directions(1.0, G, &[G, [1.0, 0.0, -9.81]]);
    assert_directions(&got, &[([-1.0, 0.0, 0.0], 1.0)], 1e-12);
    // No load at all from the API is an error naming the move.
    let e = straight_move(1.0, [0.0; 3], [1.0, 0.0, 0.0], 0.0).unwrap_err();
    assert!(e.to_string().contains("move"), "{e}");
}

#[test]
fn near_equal_directions_are_merged_keeping_the_larger_magnitude() {
    // Both loads point straight down: (0, 0, -10.81) and (0, 0, -11.81) N.
    let got = move_directions(1.0, G, &[[0.0, 0.0, 1.0], [0.0, 0.0, 2.0]]);
    assert_directions(&got, &[([0.0, 0.0, -1.0], 11.81)], 1e-12);
    // 1e-7 apart is not merged.
    let got = move_directions(1.0, [0.0; 3], &[[1.0, 0.0, 0.0], [1.0, 1e-7, 0.0]]);
    assert_eq!(got.len(), 2);
}

/// p(t) = p0 + v0 t + a t^2 / 2 at the given times.
fn parabola(p0: [f64; 3], v0: [f64; 3], a: [f64; 3], times: &[f64]) -> Vec<Waypoint> {
    times
        .iter()
        .map(|&t| Waypoint {
            t,
            p: std::array::from_fn(|i| p0[i] + v0[i] * t + 0.5 * a[i] * t * t),
        })
        .collect()
}

#[test]
fn waypoints_of_a_parabola_give_its_constant_acceleration() {
    let a = [1.5, -0.5, 2.0];
    // Non-uniform times: the divided difference is exact for quadratics all the same.
    let times = [0.0, 0.3, 0.45, 0.9, 1.0, 1.6];
    let w = parabola([0.1, 0.0, 0.2], [0.2, 0.1, -0.3], a, &times);
    let acc = waypoint_accelerations(&w);
    assert_eq!(acc.len(), times.len());
    assert_eq!(acc[0], [0.0; 3], "at rest at the start");
    assert_eq!(acc[acc.len() - 1], [0.0; 3], "at rest at the end");
    for (k, ak) in acc[1..acc.len() - 1].iter().enumerate() {
        assert!(close(*ak, a, 1e-9), "waypoint {}: {ak:?} != {a:?}", k + 1);
    }
    // Through the checked API, under gravity: the load at a (four equal ones merged)
    // and the load at rest.
    let m = 0.3;
    let wa = [m * -a[0], m * -a[1], m * (-9.81 - a[2])];
    let na = (wa[0] * wa[0] + wa[1] * wa[1] + wa[2] * wa[2]).sqrt();
    let got = waypoint_move(m, G, &w).unwrap();
    assert_directions(&got, &[(unit(wa), na), ([0.0, 0.0, -1.0], m * 9.81)], 1e-9);
    // Gravity off: the rest loads vanish, one direction remains.
    let got = waypoint_move(m, [0.0; 3], &w).unwrap();
    let n = m * (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    assert_directions(&got, &[(unit([-a[0], -a[1], -a[2]]), n)], 1e-9);
}

#[test]
fn waypoint_task_file() {
    // p(t) = (t^2, 0, 0): a = (2, 0, 0) at the interior waypoints.
    let path = write_task(
        "[move]\nmass = 0.5\n\
         waypoints = [ { t = 0.0, p = [0.0, 0.0, 0.0] }, { t = 0.5, p = [0.25, 0.0, 0.0] },\n\
         { t = 1.0, p = [1.0, 0.0, 0.0] }, { t = 2.0, p = [4.0, 0.0, 0.0] } ]\n",
    );
    let task = load_task(&path).unwrap();
    assert_eq!(task.path, path);
    let w: [f64; 3] = [-0.5 * 2.0, 0.0, -0.5 * 9.81];
    let n = (w[0] * w[0] + w[2] * w[2]).sqrt();
    assert_directions(
        &task.directions,
        &[(unit(w), n), ([0.0, 0.0, -1.0], 0.5 * 9.81)],
        1e-12,
    );
}

#[test]
fn move_task_file_options() {
    // Gravity off: two opposite directions.
    let path = write_task(
        "[move]\nmass = 2.0\ngravity = false\n\
         straight = { direction = [0.0, 3.0, 0.0], peak_acceleration = 0.5 }\n",
    );
    let task = load_task(&path).unwrap();
    assert_directions(
        &task.directions,
        &[([0.0, -1.0, 0.0], 1.0), ([0.0, 1.0, 0.0], 1.0)],
        1e-12,
    );
    // A custom g (a tilted palm: gravity along -x in W).
    let path = write_task(
        "[move]\nmass = 1.0\ng = [-9.81, 0.0, 0.0]\n\
         straight = { direction = [0.0, 0.0, 1.0], peak_acceleration = 1.0 }\n",
    );
    let task = load_task(&path).unwrap();
    let n = (9.81f64 * 9.81 + 1.0).sqrt();
    assert_directions(
        &task.directions,
        &[
            ([-9.81 / n, 0.0, -1.0 / n], n),
            ([-9.81 / n, 0.0, 1.0 / n], n),
            ([-1.0, 0.0, 0.0], 9.81),
        ],
        1e-12,
    );
}

#[test]
fn explicit_directions_are_used_as_given() {
    let path = write_task(
        "[[direction]]\nname = \"lift\"\nforce = [0.0, 0.0, -2.0]\nrequired = 4.9\n\n\
         [[direction]]\nwrench = [1.0, 0.0, 0.0, 0.0, 0.5, 0.0]\n",
    );
    let task = load_task(&path).unwrap();
    assert_eq!(task.directions.len(), 2);
    let (a, b) = (&task.directions[0], &task.directions[1]);
    assert_eq!(a.name, "lift");
    assert_eq!(a.required, 4.9);
    assert_eq!(
        a.direction.wrench_w.as_slice(),
        &[0.0, 0.0, -2.0, 0.0, 0.0, 0.0]
    );
    assert_eq!(b.required, 1.0, "default s_j");
    assert_eq!(
        b.direction.wrench_w.as_slice(),
        &[1.0, 0.0, 0.0, 0.0, 0.5, 0.0]
    );
    assert!(!b.name.is_empty());
}

// ---------------------------------------------------------------------------------
// The bundled examples

/// Eq. 26, in Table 1's order.
const EQ26: [(&str, [f64; 3]); 6] = [
    ("(-s, 0, -s)", [-S, 0.0, -S]),
    ("(s, 0, s)", [S, 0.0, S]),
    ("(-1, 0, 0)", [-1.0, 0.0, 0.0]),
    ("(1, 0, 0)", [1.0, 0.0, 0.0]),
    ("(-s, 0, s)", [-S, 0.0, S]),
    ("(s, 0, -s)", [S, 0.0, -S]),
];

#[test]
fn paper_task_gives_the_six_directions_of_eq_26() {
    let task = load_task(&root().join("examples/paper_task.toml")).unwrap();
    assert_eq!(task.directions.len(), 6);
    for (d, (name, f)) in task.directions.iter().zip(EQ26) {
        assert_eq!(d.name, name);
        assert!(close(force(d), f, 1e-15), "{name}: {:?}", force(d));
        assert_eq!(d.required, 1.0);
    }
    // The same as the Table 1 scenario's directions.
    let scenario = load_scenario(&root().join("examples/paper_table1.toml")).unwrap();
    assert_eq!(scenario.directions.len(), 6);
    for (t, s) in task.directions.iter().zip(&scenario.directions) {
        assert_eq!(t.name, s.name);
        assert_eq!(t.direction, s.direction);
    }
    // The derivation in the file's comments: a move in the x-z plane along x and the two
    // diagonals, speeding up and braking, without gravity.
    let u = [[1.0, 0.0, 0.0], [S, 0.0, S], [S, 0.0, -S]];
    let acc: Vec<[f64; 3]> = u
        .iter()
        .flat_map(|&u| straight_accelerations(u, 1.0))
        .collect();
    let derived = move_directions(1.0, [0.0; 3], &acc);
    let want: Vec<([f64; 3], f64)> = EQ26.iter().map(|&(_, f)| (f, 1.0)).collect();
    assert_directions(&derived, &want, 1e-15);
}

#[test]
fn pick_and_place_task_gives_what_its_comments_say() {
    let task = load_task(&root().join("examples/pick_and_place_task.toml")).unwrap();
    // The numbers as printed in the file's comments (6 decimals).
    assert_directions(
        &task.directions,
        &[
            ([-0.292441, 0.0, -0.956283], 2.051693),
            ([0.292441, 0.0, -0.956283], 2.051693),
            ([0.0, 0.0, -1.0], 1.962),
        ],
        1e-6,
    );
    // Order and labels: speed up, brake, cruise.
    let names: Vec<&str> = task.directions.iter().map(|d| d.name.as_str()).collect();
    assert!(names[0].starts_with("speed up"), "{names:?}");
    assert!(names[1].starts_with("brake"), "{names:?}");
    assert!(names[2].starts_with("cruise"), "{names:?}");
}

// ---------------------------------------------------------------------------------
// Bad input

/// Load `text` as a task, expecting an input error naming the file and `field`.
fn bad(text: &str, field: &str) -> String {
    let path = write_task(text);
    let e = load_task(&path).expect_err(text);
    assert_eq!(e.exit_code(), 2, "{e}");
    let msg = e.to_string();
    match &e {
        Error::Input { field: f, .. } => assert!(
            f.contains(field),
            "field {f:?} should name {field:?}: {msg}\nfor:\n{text}"
        ),
        other => panic!("expected Error::Input, got {other:?}"),
    }
    assert!(
        msg.contains(path.to_str().unwrap()),
        "message should name the file: {msg}"
    );
    assert!(msg.contains(field), "message should name {field}: {msg}");
    msg
}

const STRAIGHT: &str = "straight = { direction = [1.0, 0.0, 0.0], peak_acceleration = 3.0 }";
const WAYPOINTS: &str = "waypoints = [ { t = 0.0, p = [0.0, 0.0, 0.0] }, \
    { t = 0.5, p = [0.1, 0.0, 0.05] }, { t = 1.0, p = [0.2, 0.0, 0.0] } ]";

#[test]
fn empty_task() {
    let m = bad("", "direction");
    assert!(m.contains("move"), "{m}");
    bad("# only a comment\n", "direction");
}

#[test]
fn directions_and_move_together() {
    let m = bad(
        &format!("[[direction]]\nforce = [1.0, 0.0, 0.0]\n\n[move]\nmass = 1.0\n{STRAIGHT}\n"),
        "move",
    );
    assert!(m.contains("direction"), "{m}");
}

#[test]
fn zero_norm_directions() {
    bad(
        "[[direction]]\nforce = [0.0, 0.0, 0.0]\n",
        "direction[0].force",
    );
    bad(
        "[[direction]]\nforce = [1.0, 0.0, 0.0]\n[[direction]]\nwrench = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\n",
        "direction[1].wrench",
    );
}

#[test]
fn non_finite_directions() {
    bad(
        "[[direction]]\nforce = [nan, 0.0, 0.0]\n",
        "direction[0].force",
    );
    bad(
        "[[direction]]\nforce = [0.0, inf, 0.0]\n",
        "direction[0].force",
    );
    bad(
        "[[direction]]\nwrench = [1.0, 0.0, 0.0, 0.0, -inf, 0.0]\n",
        "direction[0].wrench",
    );
}

#[test]
fn force_and_wrench_or_neither() {
    bad(
        "[[direction]]\nforce = [1.0, 0.0, 0.0]\nwrench = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]\n",
        "direction[0]",
    );
    bad("[[direction]]\nname = \"nothing\"\n", "direction[0]");
}

#[test]
fn required_not_positive_or_not_finite() {
    for r in ["0.0", "-1.0", "nan", "inf"] {
        bad(
            &format!("[[direction]]\nforce = [1.0, 0.0, 0.0]\nrequired = {r}\n"),
            "direction[0].required",
        );
    }
}

#[test]
fn bad_mass() {
    for m in ["0.0", "-0.2", "nan", "inf"] {
        bad(&format!("[move]\nmass = {m}\n{STRAIGHT}\n"), "move.mass");
        bad(&format!("[move]\nmass = {m}\n{WAYPOINTS}\n"), "move.mass");
    }
}

#[test]
fn non_finite_g() {
    bad(
        &format!("[move]\nmass = 1.0\ng = [0.0, 0.0, nan]\n{STRAIGHT}\n"),
        "move.g",
    );
    bad(
        &format!("[move]\nmass = 1.0\ng = [inf, 0.0, -9.81]\n{WAYPOINTS}\n"),
        "move.g",
    );
    // g with gravity off is a contradiction.
    bad(
        &format!("[move]\nmass = 1.0\ngravity = false\ng = [0.0, 0.0, -9.81]\n{STRAIGHT}\n"),
        "move.g",
    );
}

#[test]
fn bad_straight_move() {
    bad(
        "[move]\nmass = 1.0\nstraight = { direction = [0.0, 0.0, 0.0], peak_acceleration = 3.0 }\n",
        "move.straight.direction",
    );
    bad(
        "[move]\nmass = 1.0\nstraight = { direction = [1.0, nan, 0.0], peak_acceleration = 3.0 }\n",
        "move.straight.direction",
    );
    bad(
        "[move]\nmass = 1.0\nstraight = { direction = [1.0, 0.0, 0.0], peak_acceleration = -3.0 }\n",
        "move.straight.peak_acceleration",
    );
    bad(
        "[move]\nmass = 1.0\nstraight = { direction = [1.0, 0.0, 0.0], peak_acceleration = inf }\n",
        "move.straight.peak_acceleration",
    );
}

#[test]
fn bad_waypoints() {
    bad("[move]\nmass = 1.0\nwaypoints = []\n", "move.waypoints");
    bad(
        "[move]\nmass = 1.0\nwaypoints = [ { t = 0.0, p = [0.0, 0.0, 0.0] }, { t = 1.0, p = [1.0, 0.0, 0.0] } ]\n",
        "move.waypoints",
    );
    // Equal and decreasing times.
    bad(
        "[move]\nmass = 1.0\nwaypoints = [ { t = 0.0, p = [0.0, 0.0, 0.0] }, \
         { t = 0.5, p = [0.1, 0.0, 0.0] }, { t = 0.5, p = [0.2, 0.0, 0.0] } ]\n",
        "move.waypoints[2].t",
    );
    bad(
        "[move]\nmass = 1.0\nwaypoints = [ { t = 0.0, p = [0.0, 0.0, 0.0] }, \
         { t = -0.5, p = [0.1, 0.0, 0.0] }, { t = 1.0, p = [0.2, 0.0, 0.0] } ]\n",
        "move.waypoints[1].t",
    );
    bad(
        "[move]\nmass = 1.0\nwaypoints = [ { t = 0.0, p = [0.0, 0.0, 0.0] }, \
         { t = 0.5, p = [0.1, nan, 0.0] }, { t = 1.0, p = [0.2, 0.0, 0.0] } ]\n",
        "move.waypoints[1].p",
    );
}

#[test]
fn move_without_path_or_with_both() {
    bad("[move]\nmass = 1.0\n", "move");
    bad(
        &format!("[move]\nmass = 1.0\n{STRAIGHT}\n{WAYPOINTS}\n"),
        "move.waypoints",
    );
}

#[test]
fn move_without_load() {
    let m = bad(
        "[move]\nmass = 1.0\ngravity = false\n\
         straight = { direction = [1.0, 0.0, 0.0], peak_acceleration = 0.0 }\n",
        "move",
    );
    assert!(m.contains("no load"), "{m}");
}

/// An unknown field: the error names the file, where it is (line and table), and the
/// unknown key.
fn unknown(text: &str, key: &str, table: &str) {
    let path = write_task(text);
    let e = load_task(&path).expect_err(text);
    assert_eq!(e.exit_code(), 2, "{e}");
    let msg = e.to_string();
    assert!(matches!(e, Error::Input { .. }), "{e:?}");
    assert!(msg.contains(path.to_str().unwrap()), "{msg}");
    assert!(msg.contains(key), "should name {key}: {msg}");
    assert!(msg.contains(table), "should name {table}: {msg}");
}

#[test]
fn unknown_fields() {
    unknown(
        "frame = \"W\"\n[[direction]]\nforce = [1.0, 0.0, 0.0]\n",
        "frame",
        "frame",
    );
    unknown(
        "[[direction]]\nforse = [1.0, 0.0, 0.0]\n",
        "forse",
        "direction",
    );
    unknown(
        &format!("[move]\nmas = 1.0\nmass = 1.0\n{STRAIGHT}\n"),
        "mas",
        "move",
    );
    unknown(
        "[move]\nmass = 1.0\nstraight = { direction = [1.0, 0.0, 0.0], peak = 3.0 }\n",
        "peak",
        "move",
    );
    unknown(
        "[move]\nmass = 1.0\nwaypoints = [ { t = 0.0, p = [0.0, 0.0, 0.0], v = 1.0 }, \
         { t = 0.5, p = [0.1, 0.0, 0.0] }, { t = 1.0, p = [0.2, 0.0, 0.0] } ]\n",
        "`v`",
        "move",
    );
}

#[test]
fn missing_file_names_it() {
    let path = Path::new("/nonexistent/graspwell/task.toml");
    let e = load_task(path).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert!(
        e.to_string().contains("/nonexistent/graspwell/task.toml"),
        "{e}"
    );
}

#[test]
fn api_errors_name_the_argument() {
    let field_of = |e: Error| match e {
        Error::Input { field, .. } => field,
        other => panic!("{other:?}"),
    };
    assert_eq!(
        field_of(straight_move(0.0, G, [1.0, 0.0, 0.0], 1.0).unwrap_err()),
        "mass"
    );
    assert_eq!(
        field_of(straight_move(1.0, G, [0.0; 3], 1.0).unwrap_err()),
        "straight.direction"
    );
    assert_eq!(
        field_of(straight_move(1.0, G, [1.0, 0.0, 0.0], -1.0).unwrap_err()),
        "straight.peak_acceleration"
    );
    assert_eq!(
        field_of(waypoint_move(1.0, [f64::NAN, 0.0, 0.0], &[]).unwrap_err()),
        "g"
    );
    assert_eq!(
        field_of(waypoint_move(1.0, G, &[]).unwrap_err()),
        "waypoints"
    );
}
