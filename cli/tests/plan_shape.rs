//! Placement search on a shape (issue 9, step 2): `[[search.contact]]` regions of a
//! box's faces sampled through the shape's charts, the planner against an exhaustive
//! grid over the same face (within 1 %), byte-identical results for 1 and 2 threads
//! (library and `graspwell plan --threads`), and refusals of bad regions.
//!
//! The hand is a three-finger gripper written here: each finger a Cartesian chain of
//! three prismatic joints (x, y, z of W); "left" faces +x from x = -0.07 m, "upper" and
//! "lower" face -x from x = +0.07 m at z = +-0.015 m. The object is a rigid
//! 0.10 x 0.06 x 0.04 m box centred on W's origin. The case is symmetric under the
//! mirrors y -> -y and z -> -z (hand, box, the right contacts and the task's +-y and
//! +-z directions map onto themselves), so the grid's optimum for the left contact on
//! the -x face lies on the face's centre lines.

use std::path::{Path, PathBuf};

#[path = "../../tests/support/cartesian_hand.rs"]
mod cartesian_hand;
use cartesian_hand::{directions, finger_toml, finger_urdf};
use std::process::Command;

use graspwell::io::{Scenario, load_scenario};
use graspwell::planner::{
    Design, Outcome, Placement, Planner, SearchSpace, evaluate_candidate, workspace,
};
use graspwell::shape::{BoxFace, SurfacePoint};

const BOX: &str = r#"[object]
kind = "rigid"
shape = "box"
size = [0.10, 0.06, 0.04]
"#;

const CONTACTS: &str = r#"
[[contact]]
finger = "left"
face = "-x"
uv = [0.0, 0.0]

[[contact]]
finger = "upper"
face = "+x"
uv = [0.0, 0.015]

[[contact]]
finger = "lower"
face = "+x"
uv = [0.0, -0.015]

[squeeze]
lambda = 10.0
"#;

const TASK: &str = r#"[[direction]]
name = "+y"
force = [0.0, 1.0, 0.0]

[[direction]]
name = "-y"
force = [0.0, -1.0, 0.0]

[[direction]]
name = "+z"
force = [0.0, 0.0, 1.0]

[[direction]]
name = "-z"
force = [0.0, 0.0, -1.0]
"#;

/// The hand, a scenario with `search` appended and the task, in a fresh directory.
fn setup(name: &str, search: &str) -> (PathBuf, PathBuf) {
    let d = std::env::temp_dir().join(format!(
        "graspwell-plan-shape-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let urdf = format!(
        "<robot name=\"tri\">\n  <link name=\"palm\"/>\n{}{}{}</robot>\n",
        finger_urdf("left", -0.07, 0.0, 1.0),
        finger_urdf("upper", 0.07, 0.015, -1.0),
        finger_urdf("lower", 0.07, -0.015, -1.0)
    );
    std::fs::write(d.join("tri.urdf"), urdf).unwrap();
    let hand = format!(
        "name = \"tri\"\nurdf = \"tri.urdf\"\n\n{}{}{}",
        finger_toml("left", [2000.0, 800.0, 800.0]),
        finger_toml("upper", [1000.0, 400.0, 400.0]),
        finger_toml("lower", [1000.0, 400.0, 400.0])
    );
    std::fs::write(d.join("tri.toml"), hand).unwrap();
    let sc = d.join("scenario.toml");
    std::fs::write(
        &sc,
        format!("hand = \"tri.toml\"\n\n{BOX}{CONTACTS}\n{search}"),
    )
    .unwrap();
    let task = d.join("task.toml");
    std::fs::write(&task, TASK).unwrap();
    (sc, task)
}

const SEARCH: &str = r#"[search]
budget = 300
seed = 2
refine = 0.3

[[search.contact]]
finger = "left"
region = [{ face = "-x", u = [-0.015, 0.015], v = [-0.025, 0.025] }]
"#;

fn load(p: &Path) -> Scenario {
    load_scenario(p).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn placement_search_on_a_box_face_finds_the_grid_optimum_within_one_percent() {
    let (path, _) = setup("grid", SEARCH);
    let sc = load(&path);
    let dirs = directions();
    // Exhaustive grid over the same rectangle of the -x face, by evaluate_candidate on
    // designs built here (independent of the search's sampling), in two threads. The
    // -x face's (u, v) are (z, y).
    const N: usize = 21;
    let points: Vec<(f64, f64)> = (0..N * N)
        .map(|k| {
            let (i, j) = (k / N, k % N);
            (
                -0.015 + 0.03 * i as f64 / (N - 1) as f64,
                -0.025 + 0.05 * j as f64 / (N - 1) as f64,
            )
        })
        .collect();
    let grid = std::thread::scope(|s| {
        let handles: Vec<_> = points
            .chunks(points.len().div_ceil(2))
            .map(|chunk| {
                let (sc, dirs) = (&sc, &dirs);
                s.spawn(move || {
                    let mut ws = workspace(sc).unwrap();
                    chunk
                        .iter()
                        .map(|&(u, v)| {
                            let mut d = Design::from_scenario(sc);
                            d.placements[0] = Placement::Surface {
                                point: SurfacePoint::Face {
                                    face: BoxFace::MinusX,
                                    u,
                                    v,
                                },
                            };
                            match evaluate_candidate(sc, &d, dirs, &mut ws).unwrap() {
                                Outcome::Feasible(c) => (c.score, u, v),
                                _ => (f64::NEG_INFINITY, u, v),
                            }
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect::<Vec<_>>()
    });
    let best =
        grid.iter().copied().fold(
            (f64::NEG_INFINITY, 0.0, 0.0),
            |a, b| if b.0 > a.0 { b } else { a },
        );
    assert!(best.0 > 0.0, "the grid has a feasible grasp");
    // Symmetry: the score is even in u and in v (mirrors z -> -z and y -> -y), so the
    // grid's values at (u, v) and (-u, -v) agree.
    for &(s, u, v) in &grid {
        let m = grid
            .iter()
            .find(|g| (g.1 + u).abs() < 1e-12 && (g.2 + v).abs() < 1e-12)
            .unwrap();
        assert!(
            (s - m.0).abs() <= 1e-6 * s.abs().max(1e-12),
            "score at ({u}, {v}) {s} vs at the mirror point {}",
            m.0
        );
    }
    // The known optimum: the face's centre, where the symmetric case puts it.
    assert!(
        best.1.abs() < 1e-12 && best.2.abs() < 1e-12,
        "grid optimum {best:?} is not at the face's centre"
    );
    let result = Planner::from_scenario(&sc, &dirs)
        .unwrap()
        .threads(2)
        .run()
        .unwrap();
    let found = result.best.as_ref().expect("a feasible candidate");
    eprintln!(
        "grid best {:.6} at (u, v) = ({:.4}, {:.4}); planner {:.6} at {:?}",
        best.0, best.1, best.2, found.score, found.contacts[0].surface
    );
    assert!(
        found.score >= 0.99 * best.0,
        "planner {} vs grid {}",
        found.score,
        best.0
    );
    // The reported best is a real evaluation of its design, and its contact lies in the
    // region searched.
    let mut ws = workspace(&sc).unwrap();
    let Outcome::Feasible(again) = evaluate_candidate(&sc, &found.design, &dirs, &mut ws).unwrap()
    else {
        panic!("the best design is feasible again")
    };
    assert_eq!(again.score, found.score);
    let Some(SurfacePoint::Face { face, u, v }) = found.contacts[0].surface else {
        panic!("a face placement: {:?}", found.contacts[0])
    };
    assert_eq!(face, BoxFace::MinusX);
    assert!(u.abs() <= 0.015 && v.abs() <= 0.025);
    assert!(result.counts.refine > 0 && result.counts.global > 0);
}

#[test]
fn same_plan_whatever_the_thread_count_library_and_cli() {
    let search = r#"[search]
budget = 120
seed = 5
lambda = [5.0, 20.0]
gain_scale = [0.5, 2.0]

[[search.contact]]
finger = "left"
region = [{ face = "-x" }, { face = "-y", u = [-0.04, -0.03], v = [-0.01, 0.01] }]

[[search.contact]]
finger = "upper"
region = [{ face = "+x", u = [-0.02, 0.02], v = [0.005, 0.02] }]
"#;
    let (path, task) = setup("threads", search);
    let sc = load(&path);
    let dirs = directions();
    let run = |threads: usize| {
        Planner::from_scenario(&sc, &dirs)
            .unwrap()
            .batch_size(16)
            .top(5)
            .threads(threads)
            .run()
            .unwrap()
    };
    let one = serde_json::to_string(&run(1)).unwrap();
    let two = serde_json::to_string(&run(2)).unwrap();
    assert_eq!(one, two);
    assert!(
        one.contains("\"surface\""),
        "contacts carry their surface point"
    );
    // The binary: --threads 1 and 2 give the same bytes.
    let exe = env!("CARGO_BIN_EXE_graspwell");
    let out = |threads: &str| {
        let o = Command::new(exe)
            .args([
                "plan",
                path.to_str().unwrap(),
                "--task",
                task.to_str().unwrap(),
            ])
            .args(["--threads", threads, "--json"])
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "plan --threads {threads}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        o.stdout
    };
    assert_eq!(out("1"), out("2"));
    // Global designs sample the regions: every left contact on -x or the -y strip.
    let space = SearchSpace::from_scenario(&sc).unwrap();
    for d in space.global_designs(&sc, 5, 64).unwrap() {
        match d.placements[0] {
            Placement::Surface {
                point:
                    SurfacePoint::Face {
                        face: BoxFace::MinusX,
                        ..
                    },
            } => {}
            Placement::Surface {
                point:
                    SurfacePoint::Face {
                        face: BoxFace::MinusY,
                        u,
                        v,
                    },
            } => assert!(v.abs() <= 0.01 + 1e-15 && (-0.04 - 1e-15..=-0.03 + 1e-15).contains(&u)),
            other => panic!("left placement {other:?}"),
        }
    }
}

#[test]
fn bad_regions_are_refused_with_the_file_and_field() {
    for (name, region, needles) in [
        (
            "off_face",
            "region = [{ face = \"-x\", u = [-0.03, 0.0] }]",
            &["scenario.toml", "search.contact[0].region", "outside"][..],
        ),
        (
            "wrong_kind",
            "region = [{ axis = [1.0, 0.0, 0.0], half_angle = 0.3 }]",
            &["search.contact[0].region[0]", "does not apply to a box"][..],
        ),
        (
            "bad_face",
            "region = [{ face = \"x\" }]",
            &["search.contact[0].region[0]", "is not one of"][..],
        ),
        (
            "empty",
            "region = [{ face = \"-x\", u = [0.01, 0.01] }]",
            &["search.contact[0].region", "no surface"][..],
        ),
        (
            "mixed_keys",
            "region = [{ face = \"-x\", r = [0.0, 0.01] }]",
            &["search.contact[0].region[0]", "'r' does not go with 'face'"][..],
        ),
        (
            "beam_ranges",
            "x = [0.0, 0.01]",
            &[
                "search.contact[0].x",
                "give the object a shape and search a region",
            ][..],
        ),
    ] {
        let search = format!("[search]\n[[search.contact]]\nfinger = \"left\"\n{region}\n");
        let (path, _) = setup(name, &search);
        let sc = load(&path);
        let e = SearchSpace::from_scenario(&sc).unwrap_err().to_string();
        for n in needles {
            assert!(e.contains(n), "{name}: '{n}' not in: {e}");
        }
    }
}

/// The bundled shape examples (a box, a cylinder and the bottle mesh, each held by the
/// bundled four-finger hand): each loads, its own grasp holds against gravity, and a
/// small plan against examples/shape_task.toml finds a feasible grasp whose contacts
/// lie on the shape.
#[test]
fn the_bundled_shape_examples_plan_a_feasible_grasp() {
    let root = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."));
    let task = graspwell::io::load_task(&root.join("examples/shape_task.toml"))
        .unwrap_or_else(|e| panic!("{e}"));
    for name in ["box_plan.toml", "cylinder_plan.toml", "bottle_plan.toml"] {
        let sc = load(&root.join("examples").join(name));
        assert!(sc.shape.is_some(), "{name}");
        let mut ws = workspace(&sc).unwrap();
        let own = evaluate_candidate(&sc, &Design::from_scenario(&sc), &task.directions, &mut ws)
            .unwrap();
        assert!(
            matches!(own, Outcome::Feasible(ref c) if c.score > 1.0),
            "{name}: {own:?}"
        );
        let r = Planner::from_scenario(&sc, &task.directions)
            .unwrap()
            .budget(60)
            .threads(2)
            .run()
            .unwrap();
        let best = r
            .best
            .as_ref()
            .unwrap_or_else(|| panic!("{name}: no feasible grasp"));
        assert!(best.score > 1.0, "{name}: {}", best.score);
        for c in &best.contacts {
            let sp = c.surface.expect("a surface point");
            let p = graspwell::shape::surface_frame(sc.shape.as_ref().unwrap(), &sp).unwrap();
            assert!(
                (p.translation.vector - nalgebra::Vector3::from(c.p_oc)).norm() < 1e-12,
                "{name}: {c:?}"
            );
        }
    }
}

/// The shape examples with public hands of `../shared/robots` (Allegro and LEAP each
/// holding a sphere between thumb, index and middle fingertips; the Allegro pinching a
/// box, a pen and the same pen as a mesh in mm; the LEAP holding a box, a can and the
/// same can as the pen's mesh stretched per axis): each loads, its own grasp is
/// feasible (reach and collision checked) and holds the task's required loads, and a
/// small plan finds a feasible grasp. Skipped, with a message, where `../shared/robots`
/// is absent.
#[test]
fn the_shared_robot_examples_plan_a_feasible_grasp_where_present() {
    let root = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."));
    let shared = root.join("../shared/robots");
    if !shared.is_dir() {
        eprintln!(
            "skipped: {} is absent (the Allegro and LEAP examples need the shared robots)",
            shared.display()
        );
        return;
    }
    let task = graspwell::io::load_task(&root.join("examples/shape_task.toml"))
        .unwrap_or_else(|e| panic!("{e}"));
    for (name, urdf) in [
        ("allegro_sphere.toml", "allegro_right.urdf"),
        ("leap_sphere.toml", "leap_right.urdf"),
        ("allegro_box.toml", "allegro_right.urdf"),
        ("allegro_pen.toml", "allegro_right.urdf"),
        ("allegro_pen_mesh.toml", "allegro_right.urdf"),
        ("leap_box.toml", "leap_right.urdf"),
        ("leap_can.toml", "leap_right.urdf"),
        ("leap_can_mesh.toml", "leap_right.urdf"),
    ] {
        if !shared.join(urdf).is_file() {
            eprintln!("skipped {name}: {urdf} is not in {}", shared.display());
            continue;
        }
        let sc = load(&root.join("examples").join(name));
        let mut ws = workspace(&sc).unwrap();
        let own = evaluate_candidate(&sc, &Design::from_scenario(&sc), &task.directions, &mut ws)
            .unwrap();
        assert!(
            matches!(own, Outcome::Feasible(ref c) if c.score > 1.0),
            "{name}: {own:?}"
        );
        let r = Planner::from_scenario(&sc, &task.directions)
            .unwrap()
            .budget(30)
            .threads(2)
            .run()
            .unwrap();
        assert!(r.best.is_some_and(|b| b.score > 1.0), "{name}");
    }
}

/// The Allegro's pen as a mesh (`examples/meshes/pen_mm.stl`, a 64-sided prism in mm read
/// with `scale = 0.001` and smoothed normals) and as the cylinder primitive: the contacts
/// lie on the prism's vertex lines, where the smoothed normal is the radial one and the
/// surface point is on the true cylinder, so the two grasps are the same up to the
/// single-precision vertices of STL (a relative 1e-7 of the radius) and give the same
/// preload forces and the same alpha_max along every task direction to 1e-6. Skipped,
/// with a message, where `../shared/robots` is absent.
#[test]
fn the_pen_mesh_and_the_pen_cylinder_hold_alike() {
    let root = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."));
    let urdf = root.join("../shared/robots/allegro_right.urdf");
    if !urdf.is_file() {
        eprintln!("skipped: {} is absent", urdf.display());
        return;
    }
    let task = graspwell::io::load_task(&root.join("examples/shape_task.toml"))
        .unwrap_or_else(|e| panic!("{e}"));
    let run = |name: &str| {
        let sc = load(&root.join("examples").join(name));
        let mut ws = workspace(&sc).unwrap();
        match evaluate_candidate(&sc, &Design::from_scenario(&sc), &task.directions, &mut ws)
            .unwrap()
        {
            Outcome::Feasible(c) => c,
            o => panic!("{name}: {o:?}"),
        }
    };
    let (mesh, cyl) = (run("allegro_pen_mesh.toml"), run("allegro_pen.toml"));
    assert_eq!(mesh.directions.len(), task.directions.len());
    assert_eq!(cyl.directions.len(), task.directions.len());
    for (k, (a, b)) in mesh.directions.iter().zip(&cyl.directions).enumerate() {
        let (a, b) = (a.alpha_max, b.alpha_max);
        assert!(
            ((a - b) / b).abs() < 1e-6 && b.is_finite() && b > 0.0,
            "direction {k}: mesh {a}, cylinder {b}"
        );
    }
    // Preload forces are in each contact's frame, whose tangent axes differ between the
    // shapes (a mesh's x is O's x projected, a cylinder side's the axis): compare the
    // normal components and the tangential magnitudes, to 1e-6 of the squeeze (10 N).
    for (fa, fb) in mesh.preload_forces.iter().zip(&cyl.preload_forces) {
        let t = |f: &[f64; 3]| f[0].hypot(f[1]);
        assert!((fa[2] - fb[2]).abs() < 1e-5, "{fa:?} {fb:?}");
        assert!((t(fa) - t(fb)).abs() < 1e-5, "{fa:?} {fb:?}");
    }
}
