//! Typed numerical errors and errors that name the right thing (issue 12, "Hardening
//! II", items of h-errors): each typed cause reached from a real input (edits of the
//! bundled example and hand files, copied into a scratch folder of their own), the
//! file and field it names, the planner's reason for each cause, the linear-mode panic
//! on a rigid object with an energy limit, every unreachable finger named, and the
//! amounts printed when the squeeze alone stores more than E_max.

use std::path::PathBuf;
use std::process::{Command, Output};

use graspwell::analysis::{Settings, Squeeze, alpha_max_linear, preload, result_label};
use graspwell::error::{Error, LayoutError, Miss, ObjectError, Source};
use graspwell::io::{Scenario, load_scenario};
use graspwell::object::{ObjectModel, circle_second_moment};
use graspwell::planner::{
    Design, Outcome, Placement, PreparedGrasp, Reason, evaluate_candidate, workspace,
};
use graspwell::study::evaluate_table;

/// A contact on a beam by its axial position (m, in O) and named side: the beam's chart.
fn beam(x: f64, side: &str) -> Placement {
    Placement::Surface {
        point: graspwell::shape::beam_point(x, side).unwrap(),
    }
}

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

const HAND: &str = "robots/paper_hand.toml";
const T1: &str = "examples/paper_table1.toml";
const PLAN: &str = "examples/paper_plan.toml";
/// tests/fixtures/cli_evaluate/rigid_rod.toml, copied beside the examples.
const ROD: &str = "examples/rigid_rod.toml";

/// A scratch copy of examples/*.toml, robots/* and the rigid rod fixture, removed on
/// drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!(
            "graspwell-faults-errors-{}-{name}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        for sub in ["examples", "robots"] {
            std::fs::create_dir_all(dir.join(sub)).unwrap();
            for e in std::fs::read_dir(root().join(sub)).unwrap() {
                let p = e.unwrap().path();
                let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
                if matches!(ext, "toml" | "urdf") {
                    std::fs::copy(&p, dir.join(sub).join(p.file_name().unwrap())).unwrap();
                }
            }
        }
        let rod =
            std::fs::read_to_string(root().join("tests/fixtures/cli_evaluate/rigid_rod.toml"))
                .unwrap()
                .replace("../../../robots/", "../robots/");
        std::fs::write(dir.join(ROD), rod).unwrap();
        Scratch(dir)
    }

    /// In `file`, replace the first occurrence of `old` (which must occur) by `new`.
    fn edit(&self, file: &str, old: &str, new: &str) -> &Self {
        let p = self.0.join(file);
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(text.contains(old), "{old:?} is not in {file}");
        std::fs::write(&p, text.replacen(old, new, 1)).unwrap();
        self
    }

    fn path(&self, file: &str) -> PathBuf {
        self.0.join(file)
    }

    fn run(&self, args: &[&str]) -> Output {
        Command::new(env!("CARGO_BIN_EXE_graspwell"))
            .args(args)
            .current_dir(&self.0)
            .output()
            .expect("cannot start the graspwell binary")
    }

    fn load(&self, file: &str) -> Result<Scenario, Error> {
        load_scenario(&self.path(file))
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Run, expect exit 2 with one `error:` line naming `file` and `field` (exactly, as the
/// text between the file and the message) and containing every word of `also`; no
/// panic and nothing on stdout. Returns stderr.
fn refused(s: &Scratch, args: &[&str], file: &str, field: &str, also: &[&str]) -> String {
    let o = s.run(args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "graspwell {args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(o.stdout.is_empty(), "stdout after an error");
    let head = format!("error: {file}: {field}: ");
    assert!(err.starts_with(&head), "expected {head:?}, got {err}");
    assert_eq!(err.lines().count(), 1, "one error line: {err}");
    for w in also {
        assert!(err.contains(w), "stderr lacks {w:?}: {err}");
    }
    err
}

/// The field and origin of an input error.
fn input_field(e: &Error) -> (&str, &Source) {
    match e {
        Error::Input { field, origin, .. } => (field.as_str(), origin),
        other => panic!("expected Error::Input, got {other:?}"),
    }
}

fn preload_of(sc: &Scenario) -> Result<graspwell::analysis::Preloaded, Error> {
    let g = sc.grasp(None)?;
    preload(&g, &sc.squeeze, &sc.q_start, &sc.settings)
}

// ---------------------------------------------------------------------------------
// The linear-mode panic: a rigid object with e_max.
// ---------------------------------------------------------------------------------

#[test]
fn linear_mode_on_a_rigid_object_with_e_max_runs_through_the_binary() {
    let s = Scratch::new("linear-rigid-emax");
    let plain = s.run(&["evaluate", ROD, "--linear", "--json"]);
    assert!(plain.status.success());
    s.edit(
        ROD,
        "rpy = [0.0, 0.0, 0.0]",
        "rpy = [0.0, 0.0, 0.0]\ne_max = 0.05",
    );
    let o = s.run(&["evaluate", ROD, "--linear", "--json"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    // A rigid object stores no energy: the limit changes nothing.
    let a: serde_json::Value = serde_json::from_slice(&plain.stdout).unwrap();
    let b: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(a["cells"], b["cells"]);
    assert_ne!(b["cells"][0][0]["binding"]["kind"], "energy");
}

#[test]
fn linear_mode_on_a_rigid_object_with_e_max_through_the_library() {
    let s = Scratch::new("linear-rigid-emax-lib");
    s.edit(
        ROD,
        "rpy = [0.0, 0.0, 0.0]",
        "rpy = [0.0, 0.0, 0.0]\ne_max = 0.05",
    );
    let sc = s.load(ROD).unwrap();
    assert_eq!(sc.e_max, 0.05);
    let mut g = sc.grasp(None).unwrap();
    assert_eq!(g.object.e_max, 0.05);
    let pre = preload(&g, &sc.squeeze, &sc.q_start, &sc.settings).unwrap();
    let mut ws = workspace(&sc).unwrap();
    let d = sc.directions[0].direction;
    let with = alpha_max_linear(&g, &pre, &d, &sc.settings, &mut ws).unwrap();
    g.object.e_max = f64::INFINITY;
    let without = alpha_max_linear(&g, &pre, &d, &sc.settings, &mut ws).unwrap();
    assert_eq!(with.alpha_max, without.alpha_max);
    assert_eq!(with.binding, without.binding);
    assert!(with.alpha_max > 0.0 && with.alpha_max.is_finite());
}

// ---------------------------------------------------------------------------------
// Misattribution: subnormal gains, moduli and sections; a huge pattern.
// ---------------------------------------------------------------------------------

const KP: &str = "kp = [150.0, 150.0, 150.0]";

#[test]
fn a_subnormal_gain_in_the_hand_file_names_that_file_and_field() {
    let s = Scratch::new("hand-kp-subnormal");
    s.edit(HAND, KP, "kp = [5e-324, 150.0, 150.0]");
    refused(
        &s,
        &["evaluate", T1],
        "examples/../robots/paper_hand.toml",
        "finger[0].kp[0]",
        &["5e-324", "f1_j1", "subnormal"],
    );
    let e = graspwell::hand::load_hand(&s.path(HAND)).unwrap_err();
    let (field, origin) = input_field(&e);
    assert_eq!(field, "finger[0].kp[0]");
    assert_eq!(origin, &Source::File(s.path(HAND)));
}

#[test]
fn a_subnormal_gain_in_a_scenario_names_its_contact_field() {
    let s = Scratch::new("scn-kp-subnormal");
    s.edit(
        T1,
        "finger = \"f2\"\nx = -0.1\nside = \"-y\"",
        "finger = \"f2\"\nx = -0.1\nside = \"-y\"\nkp = [150.0, 5e-324, 150.0]",
    );
    refused(
        &s,
        &["evaluate", T1],
        T1,
        "contact[1].kp[1]",
        &["5e-324", "subnormal"],
    );
    let e = s.load(T1).unwrap_err();
    assert_eq!(
        input_field(&e),
        ("contact[1].kp[1]", &Source::File(s.path(T1)))
    );
}

#[test]
fn a_subnormal_young_modulus_names_its_field() {
    let s = Scratch::new("scn-e-subnormal");
    s.edit(
        T1,
        "young_modulus = [15.0e9, 69.0e9]",
        "young_modulus = [15.0e9, 5e-324]",
    );
    refused(
        &s,
        &["evaluate", T1],
        T1,
        "object.young_modulus[1]",
        &["5e-324 Pa", "subnormal"],
    );
    let e = s.load(T1).unwrap_err();
    assert_eq!(input_field(&e).0, "object.young_modulus[1]");
}

#[test]
fn a_subnormal_j_z_names_its_field() {
    let s = Scratch::new("scn-jz-subnormal");
    s.edit(T1, "diameter = 0.01 ", "diameter = 0.01\nj_z = 5e-324 ");
    refused(
        &s,
        &["evaluate", T1],
        T1,
        "object.j_z",
        &["5e-324 m^4", "subnormal"],
    );
    let e = s.load(T1).unwrap_err();
    assert_eq!(input_field(&e).0, "object.j_z");
}

#[test]
fn a_bending_stiffness_that_underflows_names_the_modulus_and_the_section() {
    // Each is a normal f64, but E J_z = 1e-320 is subnormal: L^3 / (E J_z) overflows.
    let s = Scratch::new("scn-ej-underflow");
    s.edit(
        T1,
        "young_modulus = [15.0e9, 69.0e9]",
        "young_modulus = [1e-200]",
    )
    .edit(T1, "diameter = 0.01 ", "diameter = 0.01\nj_z = 1e-120 ");
    refused(
        &s,
        &["evaluate", T1],
        T1,
        "object.young_modulus[0] (with object.j_z)",
        &["bending stiffness", "not finite"],
    );
}

#[test]
fn object_model_errors_are_typed() {
    let sc = load_scenario(&root().join(T1)).unwrap();
    let x0 = sc.x0_oc.clone();
    let j = circle_second_moment(0.01);
    assert!(matches!(
        ObjectModel::beam(x0.clone(), 5e-324, j),
        Err(ObjectError::YoungModulus { value, .. }) if value == 5e-324
    ));
    assert!(matches!(
        ObjectModel::beam(x0.clone(), 15e9, 5e-324),
        Err(ObjectError::SecondMoment { value, .. }) if value == 5e-324
    ));
    assert!(matches!(
        ObjectModel::beam(x0.clone(), 1e-200, 1e-120),
        Err(ObjectError::BendingStiffness { .. })
    ));
    assert!(matches!(
        ObjectModel::beam(x0[..2].to_vec(), 15e9, j),
        Err(ObjectError::Layout(LayoutError::ContactCount { got: 2 }))
    ));
    // Load and a support swapped in x: the load (contact 0) at x = -0.1 is not between.
    let mut swapped = x0.clone();
    swapped[0].translation.vector.x = -0.1;
    swapped[1].translation.vector.x = 0.0;
    assert!(matches!(
        ObjectModel::beam(swapped, 15e9, j),
        Err(ObjectError::Layout(LayoutError::LoadNotBetween { x_load, .. })) if x_load == -0.1
    ));
    let c = nalgebra::DMatrix::<f64>::identity(6, 6);
    assert!(matches!(
        ObjectModel::matrix(x0.clone(), c),
        Err(ObjectError::MatrixShape {
            expected: 9,
            rows: 6,
            cols: 6
        })
    ));
    let mut c = nalgebra::DMatrix::<f64>::identity(9, 9) * 1e-5;
    c[(0, 1)] = 1e-5;
    assert!(matches!(
        ObjectModel::matrix(x0.clone(), c),
        Err(ObjectError::MatrixNotSymmetric { asymmetry }) if asymmetry == 1e-5
    ));
    let mut c = nalgebra::DMatrix::<f64>::identity(9, 9) * 1e-5;
    c[(4, 4)] = -1e-5;
    assert!(matches!(
        ObjectModel::matrix(x0, c),
        Err(ObjectError::MatrixNotPositiveSemiDefinite { min_eigenvalue }) if min_eigenvalue == -1e-5
    ));
}

/// The paper's squeeze 20 / 10 / 10 N as an explicit pattern: normals only, the
/// hardest push 1.
const UNIT_PATTERN: &str = "pattern = [0.0, 0.0, 1.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.5]";

#[test]
fn a_squeeze_pattern_scaled_to_1e308_is_told_its_magnitude() {
    let s = Scratch::new("pattern-huge");
    // The same pattern at scale 1 is good input and gives the default pattern's table:
    // the refusal below is for the magnitude only.
    s.edit(
        T1,
        "lambda = 20.0 ",
        &format!("lambda = 20.0\n{UNIT_PATTERN} "),
    );
    let unit = evaluate_table(&s.load(T1).unwrap()).unwrap();
    let default = evaluate_table(&load_scenario(&root().join(T1)).unwrap()).unwrap();
    for (a, b) in unit
        .cells
        .iter()
        .flatten()
        .zip(default.cells.iter().flatten())
    {
        assert!(
            (a.alpha_max - b.alpha_max).abs() <= 1e-9 * b.alpha_max,
            "{a:?} {b:?}"
        );
    }
    s.edit(
        T1,
        UNIT_PATTERN,
        "pattern = [0.0, 0.0, 1e308, 0.0, 0.0, 5e307, 0.0, 0.0, 5e307]",
    );
    let err = refused(
        &s,
        &["evaluate", T1],
        T1,
        "squeeze.pattern",
        &["1e308", "magnitude"],
    );
    assert!(!err.contains("no push"), "{err}");
    // The library's own check of a squeeze applies the same rule.
    let sc = load_scenario(&root().join(T1)).unwrap();
    let g = sc.grasp(None).unwrap();
    let sq = Squeeze {
        lambda: 20.0,
        pattern: Some(vec![0.0, 0.0, 1e308, 0.0, 0.0, 5e307, 0.0, 0.0, 5e307]),
    };
    let e = preload(&g, &sq, &sc.q_start, &Settings::default()).unwrap_err();
    assert_eq!(input_field(&e), ("squeeze.pattern", &Source::Api));
    assert!(e.to_string().contains("magnitude"), "{e}");
}

#[test]
fn a_pattern_with_a_net_wrench_is_typed_and_blames_the_pattern() {
    // Equal normal pushes on the rod: the internal squeeze is 2 : 1 : 1, so (1, 1, 1)
    // has (1/3, -1/3, -1/3) outside null(G): |that| / |(1, 1, 1)| = 1/3.
    let s = Scratch::new("pattern-net-wrench");
    s.edit(
        ROD,
        "lambda = 20.0",
        "lambda = 20.0\npattern = [0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]",
    );
    let sc = s.load(ROD).unwrap();
    match preload_of(&sc) {
        Err(Error::PatternNotInternal { outside }) => {
            assert!((outside - 1.0 / 3.0).abs() < 1e-9, "{outside}")
        }
        other => panic!("expected PatternNotInternal, got {other:?}"),
    }
    refused(
        &s,
        &["evaluate", ROD],
        ROD,
        "squeeze.pattern",
        &["not internal", "33.3 %"],
    );
}

// ---------------------------------------------------------------------------------
// Unreachable contacts: every one named.
// ---------------------------------------------------------------------------------

#[test]
fn evaluate_names_every_unreachable_finger() {
    // The beam 3 cm higher: no finger reaches its contact.
    let s = Scratch::new("unreachable-all");
    s.edit(
        T1,
        "position = [0.0, 0.0, 0.09]",
        "position = [0.0, 0.0, 0.12]",
    );
    let sc = s.load(T1).unwrap();
    let tol = sc.settings.ik.tolerance;
    match preload_of(&sc) {
        Err(Error::ContactsUnreachable { misses }) => {
            let who: Vec<(usize, &str)> = misses
                .iter()
                .map(|m| (m.contact, m.finger.as_str()))
                .collect();
            assert_eq!(who, [(0, "f1"), (1, "f2"), (2, "f3")]);
            // Targets: the contact point (surface of the 10 mm beam) moved out by the
            // pad radius 8 mm along the outward normal, in W.
            let want = [
                [0.0, 0.013, 0.12],
                [-0.1, -0.013, 0.12],
                [0.1, -0.013, 0.12],
            ];
            for (m, w) in misses.iter().zip(want) {
                for (t, w) in m.target.iter().zip(w) {
                    assert!((t - w).abs() < 1e-12, "{m:?}");
                }
                assert!(m.residual > tol && m.residual.is_finite(), "{m:?}");
            }
        }
        other => panic!("expected ContactsUnreachable, got {other:?}"),
    }
    let err = refused(
        &s,
        &["evaluate", T1],
        T1,
        "contact[0], contact[1], contact[2] (or object.position)",
        &["'f1' (contact 0)", "'f2' (contact 1)", "'f3' (contact 2)"],
    );
    assert_eq!(err.matches("residual").count(), 3, "{err}");
}

#[test]
fn only_the_unreachable_finger_is_named() {
    // The rod with f3 moved to the f1 side of the rod: f1 and f2 still reach theirs.
    let s = Scratch::new("unreachable-one");
    s.edit(
        ROD,
        "point = [0.1, -0.005, 0.0]\nnormal = [0.0, 1.0, 0.0]",
        "point = [0.1, 0.005, 0.0]\nnormal = [0.0, -1.0, 0.0]",
    );
    let sc = s.load(ROD).unwrap();
    match preload_of(&sc) {
        Err(Error::ContactsUnreachable { misses }) => {
            assert_eq!(misses.len(), 1, "{misses:?}");
            let Miss {
                contact, finger, ..
            } = &misses[0];
            assert_eq!((*contact, finger.as_str()), (2, "f3"));
        }
        other => panic!("expected ContactsUnreachable, got {other:?}"),
    }
    let err = refused(
        &s,
        &["evaluate", ROD],
        ROD,
        "contact[2] (or object.position)",
        &["'f3'"],
    );
    assert!(!err.contains("'f1'") && !err.contains("'f2'"), "{err}");
}

// ---------------------------------------------------------------------------------
// The squeeze alone above E_max.
// ---------------------------------------------------------------------------------

/// The number after `key` in `text`.
fn number_after(text: &str, key: &str) -> f64 {
    let at = text
        .find(key)
        .unwrap_or_else(|| panic!("{key:?} not in {text:?}"))
        + key.len();
    let rest = &text[at..];
    let end = rest
        .find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | 'e' | '-' | '+')))
        .unwrap_or(rest.len());
    rest[..end]
        .parse()
        .unwrap_or_else(|e| panic!("{rest:?}: {e}"))
}

#[test]
fn a_squeeze_above_e_max_prints_the_stored_energy_and_the_limit() {
    let s = Scratch::new("emax-squeeze");
    s.edit(
        T1,
        "rpy = [0.0, 0.0, 0.0]",
        "rpy = [0.0, 0.0, 0.0]\ne_max = 1e-6",
    );
    // Closed form of the preload's energy (eq. 22 at x = 0, -0.1, 0.1 on L = 0.2 m
    // between the supports, 20 / 10 / 10 N): k_1^-1 = 1e-4 / (1.2 E J),
    // k_2^-1 = k_3^-1 = 1e-3 / (6 E J), E_obj = 1/2 (20^2 k_1^-1 + 2 10^2 k_2^-1).
    let j = std::f64::consts::PI * 0.01f64.powi(4) / 64.0;
    let energy = |e: f64| 0.5 * (400.0 * 1e-4 / (1.2 * e * j) + 200.0 * 1e-3 / (6.0 * e * j));
    let want = [energy(15e9), energy(69e9)];

    let o = s.run(&["evaluate", T1]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    // The table's rows: after them come the executable grasps (tests/report.rs).
    let rows: Vec<&str> = text
        .lines()
        .skip(3)
        .take_while(|l| !l.starts_with("executable grasp"))
        .collect();
    assert_eq!(rows.len(), 6, "{text}");
    for row in &rows {
        let cells: Vec<&str> = row.split("0.000 (object energy: ").skip(1).collect();
        assert_eq!(cells.len(), 2, "{row}");
        for (cell, w) in cells.iter().zip(want) {
            let stored = number_after(cell, "the preload stores ");
            assert!(
                (stored - w).abs() <= 1e-3 * w,
                "{stored} against {w}: {row}"
            );
            assert!(cell.contains("above E_max = 1.000e-6 J"), "{row}");
        }
    }
    let o = s.run(&["evaluate", T1, "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for row in v["cells"].as_array().unwrap() {
        for (cell, w) in row.as_array().unwrap().iter().zip(want) {
            assert_eq!(cell["alpha_max"], 0.0);
            assert_eq!(cell["binding"]["kind"], "energy");
            let label = cell["binding_label"].as_str().unwrap();
            let stored = number_after(label, "the preload stores ");
            let energy = cell["limit"]["energy"].as_f64().unwrap();
            assert!((energy - w).abs() <= 1e-3 * w, "{energy} against {w}");
            assert!((stored - energy).abs() <= 1e-3 * energy, "{label}");
            assert!(label.contains("above E_max = 1.000e-6 J"), "{label}");
        }
    }
    // Below the limit the label is the plain one.
    let sc = load_scenario(&root().join(T1)).unwrap();
    let t = evaluate_table(&sc).unwrap();
    let c = &t.cells[0][0];
    assert_eq!(
        result_label(c, sc.e_max, &sc.hand.model, &sc.fingers),
        graspwell::analysis::label(&c.binding, &sc.hand.model, &sc.fingers)
    );
}

// ---------------------------------------------------------------------------------
// The planner's reasons: exhaustive over the typed causes, and from real candidates.
// ---------------------------------------------------------------------------------

fn miss() -> Vec<Miss> {
    vec![Miss {
        contact: 1,
        finger: "f2".into(),
        target: [0.0; 3],
        residual: 1e-3,
    }]
}

fn reasons(errors: Vec<Error>, want: Reason) {
    for e in errors {
        assert_eq!(Reason::of(&e), want, "{e:?}");
    }
}

#[test]
fn reason_unreachable() {
    reasons(
        vec![
            Error::Unreachable {
                finger: "f1".into(),
                target: [0.0; 3],
                residual: 1e-3,
            },
            Error::ContactsUnreachable { misses: miss() },
            Error::CannotFollow {
                lambda: 10.0,
                misses: miss(),
            },
        ],
        Reason::Unreachable,
    );
}

#[test]
fn reason_singular() {
    reasons(
        vec![Error::RigidFinger {
            contact: 0,
            finger: "f1".into(),
            direction_w: [0.0, 0.0, 1.0],
            direction_c: [0.0, 0.0, 1.0],
            compliance: 0.0,
            largest: 1e-3,
        }],
        Reason::Singular,
    );
}

#[test]
fn reason_energy() {
    reasons(
        vec![Error::PreloadEnergy {
            energy: 0.02,
            e_max: 0.01,
        }],
        Reason::Energy,
    );
}

#[test]
fn reason_layout() {
    reasons(
        vec![
            Error::Object(LayoutError::ContactCount { got: 2 }.into()),
            Error::Object(LayoutError::NormalAlongAxis { contact: 1 }.into()),
            Error::Object(LayoutError::NotTwoAgainstOne.into()),
            Error::Object(
                LayoutError::LoadNotBetween {
                    x_load: 0.2,
                    x_supports: [-0.1, 0.1],
                }
                .into(),
            ),
        ],
        Reason::Layout,
    );
}

#[test]
fn reason_no_squeeze() {
    reasons(
        vec![
            Error::PatternNotInternal { outside: 0.3 },
            Error::PatternPulls {
                contact: 0,
                finger: "f1".into(),
                normal: -0.1,
            },
            Error::PatternOutsideCone {
                contact: 0,
                finger: "f1".into(),
                tangential: 1.0,
                normal: 1.0,
                mu: 0.5,
            },
            Error::NoPush,
        ],
        Reason::NoSqueeze,
    );
}

#[test]
fn reason_unstable() {
    reasons(
        vec![
            Error::ComplianceNotPositiveDefinite {
                contact: 0,
                axis: 2,
            },
            Error::GraspStiffnessNotPositiveDefinite,
            Error::GeometricStiffnessCancels,
        ],
        Reason::Unstable,
    );
}

#[test]
fn reason_other() {
    reasons(
        vec![
            Error::SqueezeUnbounded {
                lambda: 1e300,
                increment: 1,
                steps: 10,
                frames_finite: false,
            },
            Error::FramesUnsettled { lambda: 10.0 },
            Error::Stalled {
                alpha: 1.0,
                steps: 100_000,
            },
            Error::RankChanged {
                rank: 5,
                preload_rank: 6,
            },
            Error::Object(ObjectError::MatrixNonFinite),
            Error::Object(ObjectError::YoungModulus {
                value: 0.0,
                problem: "must be finite and > 0",
            }),
            Error::input(Source::Api, "x", "bad"),
            Error::Internal("bug".into()),
        ],
        Reason::Other,
    );
}

fn plan_design(sc: &Scenario) -> Design {
    Design::from_scenario(sc)
}

/// An infeasible outcome's reason and message, and the typed error of the same design.
fn infeasible(sc: &Scenario, d: &Design) -> (Reason, String, Error) {
    let mut ws = workspace(sc).unwrap();
    let dirs: Vec<_> = sc
        .directions
        .iter()
        .map(|n| graspwell::analysis::TaskDirection {
            name: n.name.clone(),
            direction: n.direction,
            required: 1.0,
        })
        .collect();
    let (reason, message) = match evaluate_candidate(sc, d, &dirs, &mut ws).unwrap() {
        Outcome::Infeasible(i) => (i.reason, i.message),
        other => panic!("expected an infeasible candidate, got {other:?}"),
    };
    let e = PreparedGrasp::new(sc, d).expect_err("an infeasible design");
    assert_eq!(message, e.to_string());
    (reason, message, e)
}

#[test]
fn planner_reasons_of_real_candidates() {
    let s = Scratch::new("planner-reasons");
    let sc = s.load(PLAN).unwrap();
    assert!(!sc.directions.is_empty());

    // f2 on the +z side: no longer two-against-one.
    let mut d = plan_design(&sc);
    let Placement::Surface {
        point: graspwell::shape::SurfacePoint::Side { h: x, .. },
    } = d.placements[1]
    else {
        panic!("a beam scenario")
    };
    d.placements[1] = beam(x, "+z");
    let (r, m, e) = infeasible(&sc, &d);
    assert_eq!(r, Reason::Layout);
    assert!(
        matches!(
            e,
            Error::Object(ObjectError::Layout(LayoutError::NotTwoAgainstOne))
        ),
        "{e:?}"
    );
    assert!(m.contains("two contacts on one side"), "{m}");

    // The supports at the beam's ends with the hardest squeeze: above E_max = 0.01 J.
    let mut d = plan_design(&sc);
    d.lambda = 40.0;
    d.placements[1] = beam(-0.14, "-y");
    d.placements[2] = beam(0.14, "-y");
    let (r, _, e) = infeasible(&sc, &d);
    assert_eq!(r, Reason::Energy);
    match e {
        Error::PreloadEnergy { energy, e_max } => {
            assert_eq!(e_max, sc.e_max);
            assert!(energy > e_max, "{energy} {e_max}");
        }
        other => panic!("expected PreloadEnergy, got {other:?}"),
    }

    // The object lifted out of reach of every finger.
    let s2 = Scratch::new("planner-reasons-far");
    s2.edit(PLAN, "position = [", "position = [0.0, 0.0, 0.2] # was [");
    let far = s2.load(PLAN).unwrap();
    let (r, m, e) = infeasible(&far, &plan_design(&far));
    assert_eq!(r, Reason::Unreachable);
    assert!(
        matches!(&e, Error::ContactsUnreachable { misses } if misses.len() == 3),
        "{e:?}"
    );
    assert!(
        m.contains("'f1'") && m.contains("'f2'") && m.contains("'f3'"),
        "{m}"
    );

    // An explicit pattern with a net wrench.
    let s3 = Scratch::new("planner-reasons-pattern");
    s3.edit(
        PLAN,
        "[squeeze]",
        "[squeeze]\npattern = [0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]",
    );
    let pat = s3.load(PLAN).unwrap();
    let (r, _, e) = infeasible(&pat, &plan_design(&pat));
    assert_eq!(r, Reason::NoSqueeze);
    assert!(matches!(e, Error::PatternNotInternal { .. }), "{e:?}");
}

// ---------------------------------------------------------------------------------
// A grasp built in code whose object lacks the data its kind reads.
// ---------------------------------------------------------------------------------

#[test]
fn a_deformable_object_without_its_compliance_is_refused_not_a_panic() {
    let sc = load_scenario(&root().join(T1)).unwrap();
    // A matrix object whose compliance was taken away: the path would read it.
    let mut g = sc.grasp(None).unwrap();
    g.object.kind = graspwell::object::ObjectKind::Matrix;
    g.object.c_obj = None;
    let e = preload(&g, &sc.squeeze, &sc.q_start, &sc.settings).unwrap_err();
    assert_eq!(input_field(&e), ("grasp.object.c_obj", &Source::Api));
    // A compliance of the wrong size.
    let mut g = sc.grasp(None).unwrap();
    g.object.c_obj = Some(nalgebra::DMatrix::zeros(6, 6));
    let e = preload(&g, &sc.squeeze, &sc.q_start, &sc.settings).unwrap_err();
    assert_eq!(input_field(&e), ("grasp.object.c_obj", &Source::Api));
    assert!(e.to_string().contains("must be 9 x 9"), "{e}");
    // A subnormal gain handed in code is named like the file's.
    let mut g = sc.grasp(None).unwrap();
    g.kp[4] = 5e-324;
    let e = preload(&g, &sc.squeeze, &sc.q_start, &sc.settings).unwrap_err();
    assert_eq!(input_field(&e), ("grasp.kp[4]", &Source::Api));
    assert!(e.to_string().contains("subnormal"), "{e}");
}

#[test]
fn a_finger_that_cannot_follow_the_preload_is_typed_and_blames_its_contacts() {
    // A beam of 0.1 GPa bends so far under the squeeze that the supports' fingers
    // cannot keep their pads on it before lambda reaches 20 N.
    let s = Scratch::new("cannot-follow");
    s.edit(
        T1,
        "young_modulus = [15.0e9, 69.0e9]",
        "young_modulus = [1e8]",
    );
    let sc = s.load(T1).unwrap();
    let tol = sc.settings.ik.tolerance;
    let e = preload_of(&sc).unwrap_err();
    let Error::CannotFollow { lambda, misses } = &e else {
        panic!("expected CannotFollow, got {e:?}")
    };
    assert!(*lambda > 0.0 && *lambda <= 20.0, "{lambda}");
    assert!(!misses.is_empty());
    for m in misses {
        assert!(m.residual > tol, "{m:?}");
        assert_eq!(sc.hand.model.fingers[sc.fingers[m.contact]].name, m.finger);
    }
    assert_eq!(Reason::of(&e), Reason::Unreachable);
    let field: Vec<String> = misses
        .iter()
        .map(|m| format!("contact[{}]", m.contact))
        .collect();
    let field = format!(
        "{} (or squeeze.lambda, or analysis.track_tolerance)",
        field.join(", ")
    );
    refused(
        &s,
        &["evaluate", T1],
        T1,
        &field,
        &["cannot follow the object", "residual"],
    );
}

// ---------------------------------------------------------------------------------
// The two-finger fixture hand: a singular finger, and a default pattern that pulls.
// ---------------------------------------------------------------------------------

/// A scenario of tests/fixtures/cli/two_finger.toml on a rigid object, in a scratch
/// folder: finger a's contact at `ca` with inward normal +z, finger b's at `cb` with
/// inward normal -y (points in O = W, m).
fn two_finger(name: &str, ca: [f64; 3], cb: [f64; 3]) -> Scratch {
    two_finger_with(name, (ca, [0.0, 0.0, 1.0]), (cb, [0.0, -1.0, 0.0]))
}

/// [`two_finger`] with the inward normals given too.
fn two_finger_with(name: &str, a: ([f64; 3], [f64; 3]), b: ([f64; 3], [f64; 3])) -> Scratch {
    let ((ca, na), (cb, nb)) = (a, b);
    let s = Scratch::new(name);
    for f in ["two_finger.toml", "two_finger.urdf"] {
        std::fs::copy(
            root().join("tests/fixtures/cli").join(f),
            s.path("robots").join(f),
        )
        .unwrap();
    }
    let text = format!(
        "hand = \"../robots/two_finger.toml\"\n\n[object]\nkind = \"rigid\"\n\n\
         [[contact]]\nfinger = \"a\"\npoint = {ca:?}\nnormal = {na:?}\n\n\
         [[contact]]\nfinger = \"b\"\npoint = {cb:?}\nnormal = {nb:?}\n\n\
         [squeeze]\nlambda = 1.0\n\n[[direction]]\nforce = [1.0, 0.0, 0.0]\n"
    );
    std::fs::write(s.path("examples/two.toml"), text).unwrap();
    s
}

/// Finger b (a slide along y, then b_j1 with b_j2 mimicking it) at b_slide = 0.02 m,
/// b_j1 = -0.11048900738261684 rad, found by bisection on the z component of the b_j1
/// column of its pad Jacobian (`graspwell kinematics --json`): there the rotation moves
/// the pad along y only, as the slide does, and the 3 x 2 Jacobian has rank 1. The
/// contact is the pad centre moved out by the 10 mm pad radius. Finger a's contact is
/// its pad at a_j1 = 0.1, a_j2 = 0.5, a_j3 = 0.8 rad.
fn singular_b(name: &str) -> Scratch {
    two_finger(
        name,
        [
            0.0280975655774265,
            -0.02135529782754235,
            0.08803158619336805 + 0.008,
        ],
        [0.0, -0.021837738992702613 - 0.01, 0.09998035236417163],
    )
}

#[test]
fn a_singular_finger_with_a_compliant_pad_preloads() {
    // Rank 1 is fine: b's pad complies (3e-5 / 1.5e-5 m/N) along what its joints
    // cannot move, so the series compliance C is positive definite (issue 10).
    // The contacts face each other along the line between the pads, so that the
    // default squeeze pushes at both.
    let pa = [
        0.0280975655774265,
        -0.02135529782754235,
        0.08803158619336805,
    ];
    let pb = [0.0, -0.021837738992702613, 0.09998035236417163];
    let d: Vec<f64> = (0..3).map(|k| pb[k] - pa[k]).collect();
    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let n = [d[0] / l, d[1] / l, d[2] / l];
    let ca = [0, 1, 2].map(|k| pa[k] + 0.008 * n[k]);
    let cb = [0, 1, 2].map(|k| pb[k] - 0.01 * n[k]);
    let s = two_finger_with("singular_ok", (ca, n), (cb, n.map(|v| -v)));
    // At this posture b's joints move its pad along y only: the part of the pad's
    // compression normal to y cannot be followed, and is reported (issue 10). The
    // default tracking tolerance (1 % of the pad deformation) refuses that; a larger
    // one, given in the scenario, accepts it.
    s.edit(
        "examples/two.toml",
        "[squeeze]",
        "[analysis]\ntrack_tolerance = 1e-4\n\n[squeeze]",
    );
    let sc = s.load("examples/two.toml").unwrap();
    let pre = preload_of(&sc).unwrap();
    assert!(pre.f_c.iter().all(|f| f.is_finite()));
    assert_eq!(pre.track_tolerance, 1e-4);
    // Finger a (three joints) follows to the placement tolerance.
    assert!(pre.untracked[0] <= pre.ik_tolerance, "{:?}", pre.untracked);
    // Finger b misses by at most the component normal to y of its final compression
    // C_tip f_b = diag(c_t, c_t, c_n) f_b (contact frame; O = W here): following
    // along y alone leaves that much, and the least squares does no worse (as the
    // finger moves off the singular posture its second joint adds a little reach);
    // and by most of it, since the posture stays near the singular one.
    let f = &pre.f_c[3..6];
    let comp = pre.frames[1].rotation
        * nalgebra::Vector3::new(1.5e-5 * f[0], 1.5e-5 * f[1], 3.0e-5 * f[2]);
    let normal_to_y = comp.x.hypot(comp.z);
    assert!(normal_to_y > 1e-6, "{comp}");
    let u = pre.untracked[1];
    assert!(
        u <= normal_to_y * (1.0 + 1e-9) && u >= 0.5 * normal_to_y,
        "{u} vs {normal_to_y}"
    );
}

#[test]
fn a_rigid_direction_is_typed_and_names_the_finger_and_the_direction() {
    // The same posture with b's pad rigid: b can neither move nor comply along the two
    // directions normal to its slide (y), so C is singular there.
    let s = singular_b("singular");
    let hand = s.path("robots").join("two_finger.toml");
    let text = std::fs::read_to_string(&hand).unwrap();
    let rigid = text.replace(
        "pad_compliance = { normal = 3.0e-5, tangential = 1.5e-5 }",
        "pad_compliance = { normal = 0.0, tangential = 0.0 }",
    );
    assert_ne!(
        text, rigid,
        "the fixture's pad of b changed: update this test"
    );
    std::fs::write(&hand, rigid).unwrap();
    let sc = s.load("examples/two.toml").unwrap();
    let e = preload_of(&sc).unwrap_err();
    match &e {
        Error::RigidFinger {
            contact,
            finger,
            direction_w,
            compliance,
            largest,
            ..
        } => {
            assert_eq!((*contact, finger.as_str()), (1, "b"));
            // The direction named is one that neither joint moves: normal to y.
            assert!(direction_w[1].abs() < 1e-6, "{direction_w:?}");
            let norm = direction_w.iter().map(|v| v * v).sum::<f64>().sqrt();
            assert!((norm - 1.0).abs() < 1e-12);
            assert!(*compliance <= 1e-12 * largest, "{compliance} {largest}");
        }
        other => panic!("expected RigidFinger, got {other:?}"),
    }
    assert_eq!(Reason::of(&e), Reason::Singular);
    refused(
        &s,
        &["evaluate", "examples/two.toml"],
        "examples/two.toml",
        "contact[1]",
        &[
            "finger 'b'",
            "can neither move nor comply",
            "structural_compliance",
        ],
    );
}

#[test]
fn a_default_pattern_that_pulls_is_typed_and_blames_the_contact() {
    // Finger a's pad at a_j1 = 0, a_j2 = 0.5, a_j3 = 0; finger b's at mid-range. Two
    // contacts squeeze only along the line u between them: normal components
    // proportional to (u . n_a, -u . n_b), scaled so that the larger is 1. With
    // d = c_b - c_a, that is (1, d_y / d_z) here: b pulls.
    let ca = [
        0.016882392490130366,
        -0.007853486640990047,
        0.1141156877095245 + 0.008,
    ];
    let cb = [0.0, 0.019314703382773236 - 0.01, 0.08581219542201945];
    let s = two_finger("pulls", ca, cb);
    let sc = s.load("examples/two.toml").unwrap();
    let want = (cb[1] - ca[1]) / (cb[2] - ca[2]);
    assert!(want < 0.0);
    let e = preload_of(&sc).unwrap_err();
    match &e {
        Error::PatternPulls {
            contact,
            finger,
            normal,
        } => {
            assert_eq!((*contact, finger.as_str()), (1, "b"));
            assert!((normal - want).abs() < 1e-9, "{normal} against {want}");
        }
        other => panic!("expected PatternPulls, got {other:?}"),
    }
    assert_eq!(Reason::of(&e), Reason::NoSqueeze);
    // No explicit pattern: the contact is to blame, not squeeze.pattern.
    refused(
        &s,
        &["evaluate", "examples/two.toml"],
        "examples/two.toml",
        "contact[1]",
        &["pulls at contact 1", "finger 'b'"],
    );
}

#[test]
fn a_contact_compliance_that_is_not_positive_definite_is_typed_and_blames_its_contact() {
    // Finger b has two joint variables, so J C_q J^T has rank 2 at its contact; with a
    // pad without compliance and a rigid object, C has no compliance along one
    // direction there. The contacts face each other along the line between the pads
    // (a at a_j1 = 0.1, a_j2 = 0.5, a_j3 = 0.8 rad; b at mid-range), so that the
    // squeeze pushes at both and the failure is the compliance's.
    let pa = [
        0.0280975655774265,
        -0.02135529782754235,
        0.08803158619336805,
    ];
    let pb = [0.0, 0.019314703382773236, 0.08581219542201945];
    let d: Vec<f64> = (0..3).map(|k| pb[k] - pa[k]).collect();
    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let n = [d[0] / l, d[1] / l, d[2] / l];
    let ca = [0, 1, 2].map(|k| pa[k] + 0.008 * n[k]);
    let cb = [0, 1, 2].map(|k| pb[k] - 0.01 * n[k]);
    let s = two_finger_with("compliance-pd", (ca, n), (cb, n.map(|v| -v)));
    s.edit(
        "robots/two_finger.toml",
        "pad_compliance = { normal = 3.0e-5, tangential = 1.5e-5 }",
        "pad_compliance = { normal = 0.0, tangential = 0.0 }",
    );
    let sc = s.load("examples/two.toml").unwrap();
    let g = sc.grasp(None).unwrap();
    // Found at placement, before any path (issue 10): the finger and the direction.
    let e = preload(&g, &sc.squeeze, &sc.q_start, &sc.settings).unwrap_err();
    assert!(
        matches!(e, Error::RigidFinger { contact: 1, ref finger, .. } if finger == "b"),
        "{e:?}"
    );
    assert_eq!(Reason::of(&e), Reason::Singular);
    refused(
        &s,
        &["evaluate", "examples/two.toml"],
        "examples/two.toml",
        "contact[1]",
        &[
            "can neither move nor comply",
            "finger 'b'",
            "pad_compliance",
        ],
    );
}
