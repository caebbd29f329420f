//! The FE rod through scenario files (docs/model.md section 11.2): the default beam
//! model, the element count picked from a target accuracy (checked against a much
//! finer mesh), beam contacts at any angle around the section (checked by turning the
//! whole layout about the axis, and against the closed forms of a cantilever), and the
//! planner on a default (FE) beam.

use std::f64::consts::{FRAC_PI_2, PI};
use std::path::{Path, PathBuf};

use graspwell::Error;
use graspwell::analysis::{Direction, Settings, TaskDirection, Workspace, alpha_max, preload};
use graspwell::io::{Scenario, load_scenario, parse_scenario};
use graspwell::object::ObjectKind;
use graspwell::object::fe_rod::{ELEMENTS_MIN, FeContacts, RodSpec, SectionShape, relative_change};
use graspwell::planner::{Outcome, Planner, evaluate_candidate, workspace};
use nalgebra::{Isometry3, Matrix3, Vector3};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The file `base` (under the crate root) with `edits` (exact text, first occurrence)
/// applied, parsed as a file beside it (so that its hand path resolves).
fn edited(base: &str, edits: &[(&str, &str)]) -> graspwell::Result<Scenario> {
    let path = root().join(base);
    let mut text = std::fs::read_to_string(&path).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "{from:?} in {base}");
        text = text.replacen(from, to, 1);
    }
    parse_scenario(&text, &path.with_file_name("edited.toml"))
}

const PAPER_LINE: &str = "model = \"paper\"                 # the paper's beam (docs/model.md 3.3), for its numbers; the default is the FE rod (11.2)\n";

fn assert_field(r: graspwell::Result<Scenario>, field: &str) {
    match r {
        Err(Error::Input {
            field: f, message, ..
        }) => {
            assert_eq!(f, field, "{message}")
        }
        other => panic!("expected an input error on {field}, got {other:?}"),
    }
}

fn alpha(sc: &Scenario, e: f64, dir: usize) -> f64 {
    let s = Settings {
        alpha_tolerance: 1e-10,
        step_tolerance: 1e-8,
        ..sc.settings
    };
    let g = sc.grasp(Some(e)).unwrap();
    let pre = preload(&g, &sc.squeeze, &sc.q_start, &s).unwrap();
    let mut ws = Workspace::new(&g);
    alpha_max(&g, &pre, &sc.directions[dir].direction, &s, &mut ws)
        .unwrap()
        .alpha_max
}

// ---------------------------------------------------------------------------------
// The default model and the paper's examples.
// ---------------------------------------------------------------------------------

/// The paper's examples say model = "paper" and get the paper's beam; without the line
/// the same file is the FE rod, the same one as the FE example (whose fields are the
/// defaults: 16 elements, nu = 0.3), to the last bit.
#[test]
fn a_beam_is_the_fe_rod_unless_it_says_paper() {
    for f in [
        "examples/paper_table1.toml",
        "examples/paper_fig4.toml",
        "examples/paper_plan.toml",
    ] {
        let sc = load_scenario(&root().join(f)).unwrap();
        let g = sc.grasp(Some(15e9)).unwrap();
        assert!(matches!(g.object.kind, ObjectKind::Beam(_)), "{f}");
        let sc = edited(f, &[(PAPER_LINE, "")]).unwrap();
        let g = sc.grasp(Some(15e9)).unwrap();
        assert!(
            matches!(g.object.kind, ObjectKind::Fe(_)),
            "{f} without model"
        );
    }
    let default = edited("examples/paper_table1.toml", &[(PAPER_LINE, "")]).unwrap();
    let fe = load_scenario(&root().join("examples/paper_table1_fe.toml")).unwrap();
    assert_eq!(alpha(&default, 15e9, 0), alpha(&fe, 15e9, 0));
    // j_z is the paper's beam's: without a model it says to add model = "paper".
    match edited(
        "examples/paper_table1.toml",
        &[
            (PAPER_LINE, ""),
            ("diameter = 0.01", "diameter = 0.01\nj_z = 4.9e-10"),
        ],
    ) {
        Err(Error::Input { field, message, .. }) => {
            assert_eq!(field, "object.j_z");
            assert!(message.contains("model = \"paper\""), "{message}");
        }
        other => panic!("{other:?}"),
    }
}

// ---------------------------------------------------------------------------------
// The element count from a target accuracy.
// ---------------------------------------------------------------------------------

fn table1_spec() -> (RodSpec, Vec<Isometry3<f64>>) {
    let sc = load_scenario(&root().join("examples/paper_table1_fe.toml")).unwrap();
    let spec = RodSpec {
        length: 0.3,
        shape: SectionShape::Circle { d: 0.01 },
        poisson_ratio: 0.3,
        elements: 16,
        allowable_stress: None,
        material_stress: Vec::new(),
        shear: false,
    };
    (spec, sc.x0_oc.clone())
}

/// The count picked for a target accuracy gives compliances (points and section
/// rotations) within that accuracy of a 512-element mesh: the rule's promise checked
/// against a mesh 2^8 times finer than the smallest. With nodes at every contact the
/// elements are exact for point loads (docs/model.md 11.2, "Mesh"), so the smallest
/// count meets any accuracy down to round-off; the check is what makes that a result.
#[test]
fn the_count_picked_for_an_accuracy_meets_it_against_a_much_finer_mesh() {
    let (spec, x0) = table1_spec();
    let layout = |n: usize| {
        let mut s = spec.clone();
        s.elements = n;
        FeContacts::new(s.rod(15e9).unwrap(), &x0).unwrap()
    };
    let fine = layout(512);
    for acc in [1e-2, 1e-3, 1e-4, 1e-6] {
        let n = spec.elements_for_accuracy(15e9, &x0, acc).unwrap();
        let c = layout(n);
        let err = relative_change(&c.c_o, &fine.c_o).max(relative_change(&c.t_o, &fine.t_o));
        println!("accuracy {acc:e}: {n} elements, change against 512: {err:.3e}");
        assert!(err <= acc, "accuracy {acc:e}: {n} elements are {err:e} off");
        assert_eq!(
            n, ELEMENTS_MIN,
            "exact elements: the smallest count suffices"
        );
    }
    // The scenario field picks the same count and gives the same alpha_max as the count.
    let by_acc = edited(
        "examples/paper_table1_fe.toml",
        &[("elements = 16", "accuracy = 1e-3")],
    )
    .unwrap();
    let by_n = edited(
        "examples/paper_table1_fe.toml",
        &[("elements = 16", &format!("elements = {ELEMENTS_MIN}"))],
    )
    .unwrap();
    assert_eq!(alpha(&by_acc, 15e9, 0), alpha(&by_n, 15e9, 0));
    for (edit, field) in [
        ("elements = 16\naccuracy = 1e-3", "object.accuracy"),
        ("accuracy = 0.0", "object.accuracy"),
        ("accuracy = 1e-7", "object.accuracy"),
        ("accuracy = 1.5", "object.accuracy"),
    ] {
        assert_field(
            edited("examples/paper_table1_fe.toml", &[("elements = 16", edit)]),
            field,
        );
    }
    assert_field(
        edited(
            "examples/paper_table1.toml",
            &[("diameter = 0.01", "diameter = 0.01\naccuracy = 1e-3")],
        ),
        "object.accuracy",
    );
}

// ---------------------------------------------------------------------------------
// Beam contacts at any angle around the section.
// ---------------------------------------------------------------------------------

const SIDES: [(&str, f64); 4] = [
    ("+y", 0.0),
    ("+z", FRAC_PI_2),
    ("-y", PI),
    ("-z", -FRAC_PI_2),
];

/// `angle` is measured about O's x from +y towards +z, so the sides are 0, pi/2, pi,
/// -pi/2: a contact given by its side's angle has the side's frame (to round-off of
/// cos and sin).
#[test]
fn a_sides_angle_gives_the_sides_frame() {
    let base = "examples/paper_table1_fe.toml";
    let sc_side = load_scenario(&root().join(base)).unwrap();
    for (side, a) in SIDES {
        let from = "x = 0.0\nside = \"+y\"";
        let sc_s = edited(base, &[(from, &format!("x = 0.0\nside = \"{side}\""))]);
        let sc_a = edited(base, &[(from, &format!("x = 0.0\nangle = {a:?}"))]);
        match (sc_s, sc_a) {
            (Ok(s), Ok(a)) => {
                let (p, q) = (&s.x0_oc[0], &a.x0_oc[0]);
                assert!((p.translation.vector - q.translation.vector).norm() < 1e-17);
                assert!(p.rotation.angle_to(&q.rotation) < 1e-15, "{side}");
            }
            // A load on the supports' side pushes the rod off: both refused alike.
            (Err(e), Err(f)) => assert_eq!(e.to_string(), f.to_string(), "{side}"),
            (s, a) => panic!("{side}: side {s:?} vs angle {a:?}"),
        }
    }
    assert!(sc_side.x0_oc[0].translation.vector.y > 0.0);
    assert_field(
        edited(base, &[("side = \"+y\"", "side = \"+y\"\nangle = 0.0")]),
        "contact[0].angle",
    );
    assert_field(
        edited(base, &[("side = \"+y\"", "angle = nan")]),
        "contact[0].angle",
    );
    // The paper's beam covers its own layout only: a contact off the sides is refused.
    assert_field(
        edited(
            "examples/paper_table1.toml",
            &[("side = \"+y\"", "angle = 0.3")],
        ),
        "contact",
    );
}

/// Turning the object by phi about its axis (roll) and every contact by -phi around
/// the section puts every contact at the same place in the world, with the same frame:
/// a round rod is axially symmetric, so alpha_max must not change (and the angle's
/// sense must be the roll's). An error in either sense would move the contacts.
#[test]
fn a_layout_turned_about_the_axis_gives_the_same_result() {
    let base = "examples/paper_table1_fe.toml";
    let reference = load_scenario(&root().join(base)).unwrap();
    let a_ref: Vec<f64> = (0..3).map(|d| alpha(&reference, 15e9, d)).collect();
    for phi in [0.3, -1.1, 2.5] {
        let mut edits: Vec<(String, String)> = vec![(
            "rpy = [0.0, 0.0, 0.0]".into(),
            format!("rpy = [{phi:?}, 0.0, 0.0]"),
        )];
        for (side, a) in [("+y", 0.0), ("-y", PI), ("-y", PI)] {
            edits.push((
                format!("side = \"{side}\""),
                format!("angle = {:?}", a - phi),
            ));
        }
        let e: Vec<(&str, &str)> = edits
            .iter()
            .map(|(a, b)| (a.as_str(), b.as_str()))
            .collect();
        let sc = edited(base, &e).unwrap();
        // The same contact frames in W (R_WO x0_oc).
        let g0 = reference.grasp(Some(15e9)).unwrap();
        let g1 = sc.grasp(Some(15e9)).unwrap();
        for i in 0..3 {
            let w0 = g0.x_wo * reference.x0_oc[i];
            let w1 = g1.x_wo * sc.x0_oc[i];
            assert!(
                (w0.translation.vector - w1.translation.vector).norm() < 1e-15,
                "phi {phi}: contact {i}"
            );
            assert!(w0.rotation.angle_to(&w1.rotation) < 1e-12, "phi {phi}");
        }
        for (d, a0) in a_ref.iter().enumerate() {
            let a1 = alpha(&sc, 15e9, d);
            assert!(
                (a1 - a0).abs() <= 1e-7 * a0,
                "phi {phi} dir {d}: {a1} vs {a0}"
            );
        }
    }
}

/// Two contacts on opposite sides at an arbitrary angle, on the two halves of the rod
/// held at O: each is a cantilever of its distance a from O, loaded at the surface
/// (arm r). In its contact frame (x along the axis, y around the section, z the
/// inward normal) the closed forms are: normal a^3 / (3 E I); around the section
/// a^3 / (3 E I) + r^2 a / (G J); along the axis a / (E A) + r^2 a / (E I) (the arm's
/// moment r F turns the section by r F a / (E I)); the axial-normal coupling
/// r a^2 / (2 E I) in magnitude; the halves are independent (zero cross blocks).
#[test]
fn a_contact_at_any_angle_has_the_cantilever_compliances() {
    let (d, e, nu): (f64, f64, f64) = (0.012, 20e9, 0.33);
    let base = "examples/paper_table1_fe.toml";
    for ang in [0.3, 1.9, -2.4] {
        let sc = edited(
            base,
            &[
                ("diameter = 0.01 ", &format!("diameter = {d} ")),
                ("poisson_ratio = 0.3", &format!("poisson_ratio = {nu}")),
                (
                    "x = 0.0\nside = \"+y\"",
                    &format!("x = 0.07\nangle = {ang:?}"),
                ),
                ("side = \"-y\"", &format!("angle = {:?}", ang + PI)),
                // The third contact on the first one's half, far side, at x = 0.12.
                ("side = \"-y\"", &format!("angle = {:?}", ang + PI)),
            ],
        );
        let sc = match sc {
            Ok(s) => s,
            Err(err) => panic!("angle {ang}: {err}"),
        };
        let g = sc.grasp(Some(e)).unwrap();
        let c = g.object.c_obj.clone().unwrap();
        let i = PI * d.powi(4) / 64.0;
        let (a_area, j, gm, r) = (PI * d * d / 4.0, 2.0 * i, e / (2.0 * (1.0 + nu)), 0.5 * d);
        let xs: Vec<f64> = sc.x0_oc.iter().map(|x| x.translation.vector.x).collect();
        for (k, &x) in xs.iter().enumerate() {
            let a = x.abs();
            let b = Matrix3::from_fn(|p, q| c[(3 * k + p, 3 * k + q)]);
            let want = [
                a / (e * a_area) + r * r * a / (e * i),
                a.powi(3) / (3.0 * e * i) + r * r * a / (gm * j),
                a.powi(3) / (3.0 * e * i),
            ];
            for q in 0..3 {
                let rel = (b[(q, q)] - want[q]).abs() / want[q];
                assert!(
                    rel < 1e-9,
                    "angle {ang} contact {k} axis {q}: {} vs {}",
                    b[(q, q)],
                    want[q]
                );
            }
            let coupling = r * a * a / (2.0 * e * i);
            assert!(
                (b[(0, 2)].abs() - coupling).abs() < 1e-9 * coupling,
                "angle {ang}"
            );
            assert!(b[(0, 1)].abs() < 1e-9 * want[0] && b[(1, 2)].abs() < 1e-9 * want[2]);
        }
        // Contacts on opposite halves of O do not see each other.
        for (k, l) in [(0usize, 1usize)] {
            if xs[k] * xs[l] < 0.0 {
                let m = (0..3)
                    .flat_map(|p| (0..3).map(move |q| (p, q)))
                    .map(|(p, q)| c[(3 * k + p, 3 * l + q)].abs())
                    .fold(0.0, f64::max);
                assert!(m < 1e-12 * c.abs().max(), "angle {ang}");
            }
        }
    }
}

// ---------------------------------------------------------------------------------
// The planner on a default (FE) beam.
// ---------------------------------------------------------------------------------

/// examples/paper_plan.toml without its model line plans on the FE rod: the planner
/// finds feasible grasps, and its best one evaluated on its own (the single-candidate
/// path) gives the planner's score. The paper's beam scores the same design
/// differently (the model is really the FE rod's).
#[test]
fn the_planner_plans_on_a_default_fe_beam() {
    let sc = edited("examples/paper_plan.toml", &[(PAPER_LINE, "")]).unwrap();
    let paper = load_scenario(&root().join("examples/paper_plan.toml")).unwrap();
    assert!(matches!(
        sc.grasp(None).unwrap().object.kind,
        ObjectKind::Fe(_)
    ));
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let dirs: Vec<TaskDirection> = [[-s, 0.0, -s], [1.0, 0.0, 0.0], [s, 0.0, s]]
        .iter()
        .enumerate()
        .map(|(k, f)| TaskDirection {
            name: format!("d{k}"),
            direction: Direction::force(*f),
            required: 1.0,
        })
        .collect();
    let result = Planner::from_scenario(&sc, &dirs)
        .unwrap()
        .budget(48)
        .seed(3)
        .threads(1)
        .run()
        .unwrap();
    assert!(result.counts.feasible > 0, "{:?}", result.counts);
    let best = result.best.expect("a feasible grasp");
    let mut ws = workspace(&sc).unwrap();
    match evaluate_candidate(&sc, &best.design, &dirs, &mut ws).unwrap() {
        Outcome::Feasible(c) => assert_eq!(c.score, best.score),
        other => panic!("{other:?}"),
    }
    let mut ws = workspace(&paper).unwrap();
    if let Outcome::Feasible(c) = evaluate_candidate(&paper, &best.design, &dirs, &mut ws).unwrap()
    {
        assert!((c.score - best.score).abs() > 1e-6 * best.score);
    }
    let _: PathBuf = root().into();
    let _ = Vector3::<f64>::zeros();
}

/// `shear = true` makes the rod's elements Timoshenko's: every contact's normal
/// compliance grows by the shear term a / (k G A) of its distance a from O (the
/// closed form of tests/fe_rod.rs), and the paper's beam refuses the field.
#[test]
fn shear_in_a_scenario_adds_the_shear_compliance() {
    let base = "examples/paper_table1_fe.toml";
    let eb = load_scenario(&root().join(base)).unwrap();
    let tim = edited(base, &[("elements = 16", "elements = 16\nshear = true")]).unwrap();
    let (e, nu, d) = (15e9, 0.3, 0.01);
    let c0 = eb.grasp(Some(e)).unwrap().object.c_obj.unwrap();
    let c1 = tim.grasp(Some(e)).unwrap().object.c_obj.unwrap();
    let k = 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu);
    let kga = k * e / (2.0 * (1.0 + nu)) * PI * d * d / 4.0;
    for (i, x) in eb.x0_oc.iter().enumerate() {
        let a = x.translation.vector.x.abs();
        let extra = c1[(3 * i + 2, 3 * i + 2)] - c0[(3 * i + 2, 3 * i + 2)];
        assert!(
            (extra - a / kga).abs() <= 1e-9 * c0[(3 * i + 2, 3 * i + 2)].max(a / kga),
            "contact {i}: {extra} vs {}",
            a / kga
        );
    }
    assert_field(
        edited(
            "examples/paper_table1.toml",
            &[("diameter = 0.01", "diameter = 0.01\nshear = true")],
        ),
        "object.shear",
    );
}
