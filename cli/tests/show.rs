//! `graspwell show` (issue 14): the data the pictures are drawn from, and bad input.
//!
//! The forces and the limit state in the page must be the evaluation's own, to the
//! last bit: the Scene embedded in the HTML written by the real binary is compared with
//! `graspwell evaluate --json` (numbers kept as printed text). The rest is checked
//! against what does not come from the view: the links against an independent URDF
//! walk (tests/common), the cones against atan(mu) of the hand file, the forces in W
//! against the equilibrium of the object, the contact points against the scenario's
//! placement, a plan's grasp against the plan file.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

#[path = "../../tests/common/mod.rs"]
mod common;
#[path = "../../tests/support/exact_json.rs"]
mod exact_json;

use exact_json::{exact_json, num};
use graspwell::io::load_scenario;
use graspwell::view::{Geometry, ShowOptions, build_scene, plan_file};
use nalgebra::{Matrix3, Vector3};
use serde_json::Value;

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

fn table1() -> PathBuf {
    root().join("examples/paper_table1.toml")
}

fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_graspwell"))
        .args(args)
        .output()
        .expect("cannot start the graspwell binary")
}

fn run_ok(args: &[&str]) -> String {
    let o = run(args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "graspwell {args:?} failed:\n{err}");
    assert!(!err.contains("panicked"), "{err}");
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Expect exit code 2, an `error:` naming every string of `expect`, nothing on stdout.
fn run_bad(args: &[&str], expect: &[&str]) -> String {
    let o = run(args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "graspwell {args:?}:\n{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.starts_with("error: "), "{err}");
    for e in expect {
        assert!(
            err.contains(e),
            "graspwell {args:?}: stderr should contain {e:?}:\n{err}"
        );
    }
    assert!(o.stdout.is_empty());
    err
}

/// A scratch folder, unique to this process and call, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        static N: AtomicUsize = AtomicUsize::new(0);
        let dir = std::env::temp_dir().join(format!(
            "graspwell-show-{}-{}-{name}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    fn path(&self, file: &str) -> PathBuf {
        self.0.join(file)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The Scene JSON embedded in a page written by `graspwell show`, numbers exact.
fn embedded_scene(html: &str) -> Value {
    let start = r#"<script id="scene-data" type="application/json">"#;
    let i = html.find(start).expect("the page embeds the scene") + start.len();
    let j = i + html[i..].find("</script>").expect("closed");
    exact_json(&html[i..j])
}

fn bits(v: &Value) -> u64 {
    num(v).to_bits()
}

#[test]
fn page_forces_and_limit_are_evaluate_json_bit_for_bit() {
    let dir = Scratch::new("bits");
    let eval = exact_json(&run_ok(&["evaluate", s(&table1()), "--json"]));
    let cells = eval["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 6);
    for (k, row) in cells.iter().enumerate() {
        let out = dir.path(&format!("k{k}.html"));
        let ks = k.to_string();
        run_ok(&["show", s(&table1()), "--direction", &ks, "--out", s(&out)]);
        let html = std::fs::read_to_string(&out).unwrap();
        let sc = embedded_scene(&html);
        // The first column (E = 15 GPa) is the one shown.
        let cell = &row[0];
        let d = &sc["direction"];
        assert_eq!(num(&d["index"]) as usize, k);
        assert_eq!(
            bits(&d["alpha_max"]),
            bits(&cell["alpha_max"]),
            "direction {k}"
        );
        assert_eq!(d["binding"]["kind"], cell["binding"]["kind"]);
        assert_eq!(d["binding"]["contact"], cell["binding"]["contact"]);
        assert_eq!(d["binding"]["label"], cell["binding_label"]);
        // The whole limit state, every number as printed.
        assert_eq!(d["limit"], cell["limit"], "direction {k}");
        let contacts = sc["contacts"].as_array().unwrap();
        assert_eq!(contacts.len(), 3);
        for (i, c) in contacts.iter().enumerate() {
            for a in 0..3 {
                assert_eq!(
                    bits(&c["f_c_preload"][a]),
                    bits(&eval["preload_forces"][0][i][a]),
                    "preload force {i}[{a}]"
                );
                assert_eq!(
                    bits(&c["f_c_limit"][a]),
                    bits(&cell["limit"]["f_c"][i][a]),
                    "limit force {i}[{a}], direction {k}"
                );
            }
            let binding = cell["binding"]["contact"].as_str() == Some(&i.to_string())
                && matches!(
                    cell["binding"]["kind"].as_str(),
                    Some("friction") | Some("contact")
                );
            assert_eq!(
                c["binding"],
                Value::Bool(binding),
                "contact {i}, direction {k}"
            );
        }
        // Size budget of the issue: under 2 MB without meshes.
        assert!(html.len() < 2_000_000, "{} bytes", html.len());
    }
}

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::from(a)
}

fn rot(r: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::new(
        r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
    )
}

#[test]
fn forces_in_w_balance_the_object_at_the_preload_and_at_the_limit() {
    // Re-expressed in W through the contact frames, the contact forces must balance:
    // internal at the preload, the disturbance alpha_max d at the limit (force and
    // moment about O, with the contact points of the limit state).
    let sc = load_scenario(&table1()).unwrap();
    for k in 0..sc.directions.len() {
        let scene = build_scene(
            &sc,
            None,
            &ShowOptions {
                direction: Some(k),
                exaggeration: None,
            },
        )
        .unwrap();
        let d = scene.direction.as_ref().unwrap();
        let o = v3(scene.object.x_wo.translation);
        let ol = v3(scene.object.x_wo_limit.unwrap().translation);
        let (mut f0, mut m0, mut f1, mut m1) = (
            Vector3::zeros(),
            Vector3::zeros(),
            Vector3::zeros(),
            Vector3::zeros(),
        );
        let mut fmax: f64 = 0.0;
        for c in &scene.contacts {
            let (fp, fl) = (v3(c.f_w_preload), v3(c.f_w_limit.unwrap()));
            // A rotation keeps the length of the force given in C.
            assert!((fp.norm() - v3(c.f_c_preload).norm()).abs() <= 1e-13 * fp.norm());
            assert!((fl.norm() - v3(c.f_c_limit.unwrap()).norm()).abs() <= 1e-13 * fl.norm());
            f0 += fp;
            m0 += (v3(c.x_wc.translation) - o).cross(&fp);
            f1 += fl;
            m1 += (v3(c.p_w_limit.unwrap()) - ol).cross(&fl);
            fmax = fmax.max(fp.norm()).max(fl.norm());
        }
        let load = Vector3::new(d.wrench[0], d.wrench[1], d.wrench[2]) * d.alpha_max;
        let moment = Vector3::new(d.wrench[3], d.wrench[4], d.wrench[5]) * d.alpha_max;
        assert!(f0.norm() <= 1e-9 * fmax, "preload net force {f0}");
        assert!(m0.norm() <= 1e-9 * fmax * 0.2, "preload net moment {m0}");
        assert!(
            (f1 + load).norm() <= 1e-9 * fmax,
            "limit: {f1} against {load}, direction {k}"
        );
        assert!(
            (m1 + moment).norm() <= 1e-9 * fmax * 0.2,
            "limit moment {m1}, direction {k}"
        );
    }
}

#[test]
fn contacts_sit_where_the_scenario_puts_them_and_cones_open_by_atan_mu() {
    let sc = load_scenario(&table1()).unwrap();
    let scene = build_scene(&sc, None, &ShowOptions::default()).unwrap();
    // examples/paper_table1.toml: p_WO = (0, 0, 0.09), R_WO = I, a 10 mm beam, contacts
    // f1 at x = 0 on +y, f2 at -0.1 and f3 at +0.1 on -y. The preload deforms the beam
    // and presses the contacts inwards by well under a millimetre.
    let want = [(0.0, 0.005), (-0.1, -0.005), (0.1, -0.005)];
    let fingers = ["f1", "f2", "f3"];
    for (c, ((x, y), f)) in scene.contacts.iter().zip(want.iter().zip(fingers)) {
        let p = v3(c.x_wc.translation);
        assert!(
            (p - Vector3::new(*x, *y, 0.09)).norm() < 5e-4,
            "contact {}: {p}",
            c.index
        );
        assert_eq!(c.finger, f);
        // Inward normal: towards the beam's axis.
        let z = rot(&c.x_wc.rotation).column(2).into_owned();
        assert!(
            (z - Vector3::new(0.0, -y.signum(), 0.0)).norm() < 1e-2,
            "{z}"
        );
        // mu = 0.5 for every finger of robots/paper_hand.toml.
        assert_eq!(c.mu, 0.5);
        assert_eq!(c.cone_half_angle.to_bits(), 0.5f64.atan().to_bits());
    }
    assert_eq!(scene.counts.cones, 3);
    assert_eq!(scene.counts.contacts, 3);
    // The beam: length and diameter of the scenario file.
    let b = scene.object.cylinder.unwrap();
    assert_eq!((b.length, b.radius), (0.3, 0.005));
    // The default direction is the one with the smallest alpha_max.
    let d = scene.direction.unwrap();
    let min = scene
        .directions
        .iter()
        .map(|x| x.alpha_max)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(d.alpha_max, min);
}

#[test]
fn links_are_the_urdf_links_with_visuals_at_an_independent_forward_kinematics() {
    let sc = load_scenario(&table1()).unwrap();
    let scene = build_scene(&sc, None, &ShowOptions::default()).unwrap();
    let robot = graspwell::hand::read_urdf(&root().join("robots/paper_hand.urdf")).unwrap();
    let with_visuals: Vec<&str> = robot
        .links
        .iter()
        .filter(|l| !l.visual.is_empty())
        .map(|l| l.name.as_str())
        .collect();
    assert!(with_visuals.len() >= 10, "{with_visuals:?}");
    let names: Vec<&str> = scene.links.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(names, with_visuals);
    assert_eq!(scene.counts.links, with_visuals.len());
    let visuals: usize = robot.links.iter().map(|l| l.visual.len()).sum();
    assert_eq!(scene.counts.visuals, visuals);
    let model = &sc.hand.model;
    assert_eq!(scene.joint_order.len(), model.nq());
    for l in &scene.links {
        let t = common::oracle_link_pose(&robot, model, &scene.q, &l.name);
        let (r, p) = common::split_pose(&t);
        assert!((v3(l.x_wl.translation) - p).norm() < 1e-12, "{}", l.name);
        assert!((rot(&l.x_wl.rotation) - r).norm() < 1e-12, "{}", l.name);
    }
    // Primitives as the URDF gives them: the palm is a 0.24 x 0.17 x 0.02 m box.
    let palm = scene.links.iter().find(|l| l.name == "palm").unwrap();
    assert_eq!(
        palm.visuals[0].geometry,
        Geometry::Box {
            size: [0.24, 0.17, 0.02]
        }
    );
    assert_eq!(palm.finger, None);
    let distal = scene.links.iter().find(|l| l.name == "f2_distal").unwrap();
    assert_eq!(distal.finger.as_deref(), Some("f2"));
}

#[test]
fn the_deflected_axis_is_the_beam_line_exaggerated_by_the_stated_factor() {
    let sc = load_scenario(&table1()).unwrap();
    let opts = |f| ShowOptions {
        direction: Some(0),
        exaggeration: f,
    };
    let one = build_scene(&sc, None, &opts(Some(1.0))).unwrap().object;
    let ten = build_scene(&sc, None, &opts(Some(10.0))).unwrap().object;
    assert_eq!(one.exaggeration, 1.0);
    assert_eq!(ten.exaggeration, 10.0);
    assert_eq!(one.deformed_axis.len(), ten.deformed_axis.len());
    // Offsets from the straight axis (the x axis of O at the limit) scale by the factor.
    let o = v3(one.x_wo_limit.unwrap().translation);
    let ex = rot(&one.x_wo_limit.unwrap().rotation)
        .column(0)
        .into_owned();
    let mut worst: f64 = 0.0;
    for (a, b) in one.deformed_axis.iter().zip(&ten.deformed_axis) {
        let off = |p: [f64; 3]| {
            let r = v3(p) - o;
            r - ex * r.dot(&ex)
        };
        let (oa, ob) = (off(*a), off(*b));
        assert!((ob - oa * 10.0).norm() <= 1e-12, "{oa} {ob}");
        worst = worst.max(oa.norm());
    }
    assert!(
        (worst - one.max_deflection).abs() <= 1e-12,
        "{worst} vs {}",
        one.max_deflection
    );
    // Sub-millimetre at these loads (a 10 mm wooden beam, tens of newtons).
    assert!(one.max_deflection > 1e-6 && one.max_deflection < 1e-3);
}

/// A plan of examples/paper_plan.toml, written by the binary.
fn plan_file(dir: &Scratch) -> PathBuf {
    let out = dir.path("best.json");
    run_ok(&[
        "plan",
        s(&root().join("examples/paper_plan.toml")),
        "--task",
        s(&root().join("examples/paper_task.toml")),
        "--budget",
        "40",
        "--threads",
        "1",
        "--out",
        s(&out),
    ]);
    out
}

#[test]
fn a_plan_shows_its_best_grasp_and_its_results() {
    let dir = Scratch::new("plan");
    let plan = plan_file(&dir);
    let out = dir.path("plan.html");
    let scen = root().join("examples/paper_plan.toml");
    run_ok(&["show", s(&scen), "--plan", s(&plan), "--out", s(&out)]);
    let scene = embedded_scene(&std::fs::read_to_string(&out).unwrap());
    let p = exact_json(&std::fs::read_to_string(&plan).unwrap());
    let best = &p["result"]["best"];
    assert_eq!(bits(&scene["lambda"]), bits(&best["lambda"]));
    // The plan's contacts, in order, at the plan's axial positions (the beam's axis is
    // O's x, R_WO = I in examples/paper_plan.toml).
    let o_x = num(&scene["object"]["x_wo"]["translation"][0]);
    for (i, c) in best["contacts"].as_array().unwrap().iter().enumerate() {
        let sc_c = &scene["contacts"][i];
        assert_eq!(sc_c["finger"], c["finger"]);
        let x = num(&sc_c["x_wc"]["translation"][0]) - o_x;
        assert!((x - num(&c["x"])).abs() < 1e-6, "contact {i}: {x}");
        for a in 0..3 {
            assert_eq!(
                bits(&sc_c["f_c_preload"][a]),
                bits(&best["preload_forces"][i][a])
            );
        }
    }
    // Every task direction's alpha_max as the plan found it, and by default the worst.
    let dirs = scene["directions"].as_array().unwrap();
    let want = best["directions"].as_array().unwrap();
    assert_eq!(dirs.len(), want.len());
    for (a, b) in dirs.iter().zip(want) {
        assert_eq!(a["name"], b["name"]);
        assert_eq!(
            bits(&a["alpha_max"]),
            bits(&b["alpha_max"]),
            "{}",
            a["name"]
        );
    }
    assert_eq!(scene["direction"]["index"], best["worst"]);
}

#[test]
fn svg_has_three_views_and_a_legend_with_units() {
    let dir = Scratch::new("svg");
    let svg = dir.path("g.svg");
    let stdout = run_ok(&[
        "show",
        s(&table1()),
        "--out",
        s(&dir.path("g.html")),
        "--svg",
        s(&svg),
    ]);
    assert!(stdout.contains("alpha_max"), "{stdout}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"));
    assert!(text.trim_end().ends_with("</svg>"));
    for v in [
        "front (x-z)",
        "side (y-z)",
        "top (x-y)",
        "20 mm",
        "1 N =",
        "alpha_max",
    ] {
        assert!(text.contains(v), "{v}");
    }
    // Three cones and the beam in each view, at least: hulls are polygons.
    assert!(text.matches("<polygon").count() >= 3 * 4);
}

#[test]
fn direction_out_of_range_names_the_range() {
    let dir = Scratch::new("range");
    run_bad(
        &[
            "show",
            s(&table1()),
            "--direction",
            "6",
            "--out",
            s(&dir.path("x.html")),
        ],
        &[
            "command line",
            "--direction",
            "6 is out of range",
            "0 to 5",
            "6 directions",
        ],
    );
    // With a plan, the range is that of the plan's task (the six directions of eq. 26).
    let plan = plan_file(&dir);
    let task = std::fs::read_to_string(root().join("examples/paper_task.toml")).unwrap();
    let n_task = task.matches("\n[[direction]]").count();
    assert_eq!(n_task, 6);
    run_bad(
        &[
            "show",
            s(&root().join("examples/paper_plan.toml")),
            "--plan",
            s(&plan),
            "--direction",
            "99",
            "--out",
            s(&dir.path("x.html")),
        ],
        &[
            "--direction",
            "99 is out of range",
            "0 to 5",
            "6 directions",
            "0 '(-s, 0, -s)'",
        ],
    );
    assert!(!dir.path("x.html").exists());
}

#[test]
fn a_plan_of_another_contact_count_or_hand_is_refused_with_the_reason() {
    let dir = Scratch::new("bad-plan");
    let plan = plan_file(&dir);
    let scen = root().join("examples/paper_plan.toml");
    let text = std::fs::read_to_string(&plan).unwrap();
    let edit = |name: &str, f: &dyn Fn(&mut Value)| {
        let mut v: Value = serde_json::from_str(&text).unwrap();
        f(&mut v["result"]["best"]);
        let p = dir.path(name);
        std::fs::write(&p, serde_json::to_string_pretty(&v).unwrap()).unwrap();
        p
    };
    let out = dir.path("x.html");
    // Another contact count.
    let two = edit("two.json", &|b| {
        b["contacts"].as_array_mut().unwrap().pop();
    });
    run_bad(
        &["show", s(&scen), "--plan", s(&two), "--out", s(&out)],
        &[
            "two.json",
            "result.best.contacts",
            "2 contacts",
            "has 3",
            "another scenario",
        ],
    );
    // Another hand: its joints are not the paper hand's.
    let other = edit("other.json", &|b| {
        for g in b["gains"].as_array_mut().unwrap() {
            let j = g["joint"].as_str().unwrap().replace('f', "index");
            g["joint"] = Value::String(j);
        }
    });
    run_bad(
        &["show", s(&scen), "--plan", s(&other), "--out", s(&out)],
        &[
            "other.json",
            "result.best.gains[0].joint",
            "'index1_j1'",
            "'f1_j1'",
            "another hand",
        ],
    );
    let fewer = edit("fewer.json", &|b| {
        b["gains"].as_array_mut().unwrap().truncate(4);
    });
    run_bad(
        &["show", s(&scen), "--plan", s(&fewer), "--out", s(&out)],
        &[
            "result.best.gains",
            "4 joint gains",
            "9 joint variables",
            "another hand",
        ],
    );
    // Other fingers at the contacts.
    let swapped = edit("swapped.json", &|b| {
        b["contacts"][0]["finger"] = Value::String("f3".into());
    });
    run_bad(
        &["show", s(&scen), "--plan", s(&swapped), "--out", s(&out)],
        &["result.best.contacts[0].finger", "'f3' in the plan"],
    );
    // Not a plan at all, and a plan without a grasp.
    let junk = dir.path("junk.json");
    std::fs::write(&junk, "[1, 2").unwrap();
    run_bad(
        &["show", s(&scen), "--plan", s(&junk), "--out", s(&out)],
        &["junk.json", "JSON", "line 1"],
    );
    let empty = dir.path("empty.json");
    std::fs::write(
        &empty,
        r#"{"status": "finished", "result": {"best": null}}"#,
    )
    .unwrap();
    run_bad(
        &["show", s(&scen), "--plan", s(&empty), "--out", s(&out)],
        &["empty.json", "result.best", "no feasible"],
    );
    assert!(!out.exists());
}

#[test]
fn output_files_are_checked_before_the_scene_and_never_written_over_an_input() {
    let dir = Scratch::new("outputs");
    let copy = dir.path("grasp.toml");
    let scen = std::fs::read_to_string(table1()).unwrap().replace(
        "../robots/",
        &format!("{}/", root().join("robots").display()),
    );
    std::fs::write(&copy, &scen).unwrap();
    // The page over the scenario itself.
    run_bad(
        &["show", s(&copy), "--out", s(&copy)],
        &["--out", "grasp.toml", "is an input of this run"],
    );
    assert_eq!(std::fs::read_to_string(&copy).unwrap(), scen);
    // The picture over the hand file or its URDF.
    let html = dir.path("g.html");
    for input in ["robots/paper_hand.toml", "robots/paper_hand.urdf"] {
        let before = std::fs::read(root().join(input)).unwrap();
        run_bad(
            &[
                "show",
                s(&copy),
                "--out",
                s(&html),
                "--svg",
                s(&root().join(input)),
            ],
            &["--svg", input, "is an input of this run"],
        );
        assert_eq!(std::fs::read(root().join(input)).unwrap(), before);
    }
    // The PNG over the plan file it reads.
    let plan = plan_file(&dir);
    let before = std::fs::read(&plan).unwrap();
    run_bad(
        &[
            "show",
            s(&root().join("examples/paper_plan.toml")),
            "--plan",
            s(&plan),
            "--out",
            s(&html),
            "--png",
            s(&plan),
        ],
        &["--png", "best.json", "is an input of this run"],
    );
    assert_eq!(std::fs::read(&plan).unwrap(), before);
    // Two options naming one file, a missing folder, a folder.
    run_bad(
        &["show", s(&copy), "--out", s(&html), "--svg", s(&html)],
        &["--svg", "is the same file as --out"],
    );
    let nowhere = dir.path("absent/g.html");
    run_bad(
        &["show", s(&copy), "--out", s(&nowhere)],
        &["--out", "absent/g.html"],
    );
    run_bad(
        &["show", s(&copy), "--out", s(&dir.path(""))],
        &["--out", "directory"],
    );
    assert!(!html.exists());
    // What is written is named on stderr; stdout holds the result only.
    let o = run(&[
        "show",
        s(&copy),
        "--out",
        s(&html),
        "--svg",
        s(&dir.path("g.svg")),
    ]);
    assert!(o.status.success());
    let (out, err) = (
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr),
    );
    assert!(err.contains(&format!("wrote {}", html.display())), "{err}");
    assert!(err.contains("g.svg"), "{err}");
    assert!(!out.contains("wrote"), "{out}");
    assert!(out.contains("alpha_max = "), "{out}");
    // No temporary file is left beside the outputs.
    let mut names: Vec<String> = std::fs::read_dir(&dir.0)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["best.json", "g.html", "g.svg", "grasp.toml"]);
}

/// Whether `tool` runs here (found on PATH).
fn has_tool(tool: &str) -> bool {
    Command::new(tool)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

#[test]
fn png_is_the_svg_rasterised_at_its_own_size_or_refused_without_a_converter() {
    let dir = Scratch::new("png");
    let (html, svg, png) = (dir.path("g.html"), dir.path("g.svg"), dir.path("g.png"));
    let scenario = table1();
    let args = [
        "show",
        s(&scenario),
        "--out",
        s(&html),
        "--svg",
        s(&svg),
        "--png",
        s(&png),
    ];
    // Without any converter on PATH: refused, naming both, and nothing written.
    let o = Command::new(env!("CARGO_BIN_EXE_graspwell"))
        .args(args)
        .env("PATH", dir.path("no-tools"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for e in ["g.png", "rsvg-convert", "magick", "--svg"] {
        assert!(err.contains(e), "{e}: {err}");
    }
    assert!(!html.exists() && !svg.exists() && !png.exists());
    if !has_tool("rsvg-convert") && !has_tool("magick") {
        eprintln!(
            "SKIPPED the PNG itself: neither rsvg-convert (Debian's librsvg2-bin) nor magick is installed"
        );
        return;
    }
    run_ok(&args);
    // The picture's size is the SVG's (its width and height, rounded up to pixels).
    let text = std::fs::read_to_string(&svg).unwrap();
    let attr = |name: &str| -> f64 {
        let head = &text[..text.find('>').unwrap()];
        let at = head.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        head[at..at + head[at..].find('"').unwrap()]
            .parse()
            .unwrap()
    };
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&png).unwrap()));
    let reader = decoder.read_info().unwrap();
    let info = reader.info();
    assert_eq!(f64::from(info.width), attr("width").ceil());
    assert!((f64::from(info.height) - attr("height")).abs() < 1.0);
}

#[test]
fn the_readme_picture_is_what_its_command_writes() {
    // README.md: `graspwell show examples/paper_table1.toml --svg docs/img/paper_grasp.svg`,
    // run from the repository's root (the picture names the scenario as given).
    let dir = Scratch::new("readme");
    let svg = dir.path("paper_grasp.svg");
    let o = Command::new(env!("CARGO_BIN_EXE_graspwell"))
        .current_dir(root())
        .args([
            "show",
            "examples/paper_table1.toml",
            "--out",
            s(&dir.path("grasp.html")),
            "--svg",
            s(&svg),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let made = std::fs::read_to_string(&svg).unwrap();
    let committed = std::fs::read_to_string(root().join("docs/img/paper_grasp.svg")).unwrap();
    assert!(
        made == committed,
        "docs/img/paper_grasp.svg is not what its command writes now: rerun the command of README.md's show section"
    );
}

#[test]
fn a_scenario_without_directions_shows_the_preload_and_refuses_any_direction_index() {
    let dir = Scratch::new("no-direction");
    let text = std::fs::read_to_string(table1()).unwrap();
    let text = text[..text.find("[[direction]]").unwrap()].replace(
        "../robots/",
        &format!("{}/", root().join("robots").display()),
    );
    let scen = dir.path("preload.toml");
    std::fs::write(&scen, text).unwrap();
    let out = dir.path("p.html");
    let stdout = run_ok(&["show", s(&scen), "--out", s(&out)]);
    assert_eq!(stdout, "no disturbance direction: the preload only\n");
    let sc = embedded_scene(&std::fs::read_to_string(&out).unwrap());
    assert!(sc["direction"].is_null());
    assert_eq!(sc["directions"].as_array().unwrap().len(), 0);
    // The preload's forces, and nothing at a limit that was not computed.
    let eval = load_scenario(&scen).unwrap();
    let scene = build_scene(&eval, None, &ShowOptions::default()).unwrap();
    assert_eq!(scene.contacts.len(), 3);
    for c in &scene.contacts {
        assert!(c.f_c_limit.is_none() && c.f_w_limit.is_none() && c.p_w_limit.is_none());
        assert!(!c.binding);
        // The finger pushes: a positive normal component (z of C is the inward normal).
        assert!(c.f_c_preload[2] > 0.0, "{:?}", c.f_c_preload);
    }
    assert!(scene.object.x_wo_limit.is_none());
    run_bad(
        &[
            "show",
            s(&scen),
            "--direction",
            "0",
            "--out",
            s(&dir.path("q.html")),
        ],
        &["--direction", "0 is out of range", "there are none"],
    );
}

#[test]
fn bad_exaggeration_is_refused() {
    let dir = Scratch::new("exaggerate");
    for bad in ["0.5", "nan", "inf", "-3"] {
        run_bad(
            &[
                "show",
                s(&table1()),
                "--exaggerate",
                bad,
                "--out",
                s(&dir.path("x.html")),
            ],
            &["command line", "--exaggerate", "[1, 1e9]"],
        );
    }
}

#[test]
fn library_plan_check_matches_the_cli() {
    // The library entry refuses the same file with the same reason as the binary.
    let dir = Scratch::new("lib-plan");
    let sc = load_scenario(&table1()).unwrap();
    let p = dir.path("p.json");
    std::fs::write(
        &p,
        r#"{"result": {"best": {"lambda": 20.0, "contacts": [], "gains": []}}}"#,
    )
    .unwrap();
    let e = plan_file::load_plan(&p, &sc).unwrap_err().to_string();
    assert!(
        e.contains("result.best.contacts") && e.contains("0 contacts"),
        "{e}"
    );
}

// ------------------------------------------------------------ sweep plots (issue 14.3)

/// Run a sweep with --csv and --plot; returns (CSV, SVG).
fn sweep(scenario: &Path, args: &[&str], dir: &Scratch) -> (String, String) {
    let (csv, svg) = (dir.path("s.csv"), dir.path("s.svg"));
    let mut a = vec!["sweep", s(scenario)];
    a.extend_from_slice(args);
    a.extend_from_slice(&["--csv", s(&csv), "--plot", s(&svg)]);
    run_ok(&a);
    (
        std::fs::read_to_string(&csv).unwrap(),
        std::fs::read_to_string(&svg).unwrap(),
    )
}

/// Every `<text>` of an SVG: its x attribute and its trimmed content.
fn svg_texts(svg: &str) -> Vec<(f64, String)> {
    svg.split("<text")
        .skip(1)
        .map(|t| {
            let x = t
                .split("x=\"")
                .nth(1)
                .and_then(|r| r.split('"').next())
                .and_then(|v| v.parse().ok())
                .unwrap_or(f64::NAN);
            let body = &t[t.find('>').unwrap() + 1..t.find("</text>").unwrap()];
            (x, body.trim().to_string())
        })
        .collect()
}

#[test]
fn sweep_plot_marks_every_change_of_binding_that_the_csv_records() {
    let dir = Scratch::new("sweep-changes");
    // Squeezing harder, the diagonal directions end at the effort limit of a joint:
    // the binding changes along the sweep.
    let (csv, svg) = sweep(
        &table1(),
        &[
            "--param", "lambda", "--from", "2", "--to", "80", "--steps", "40",
        ],
        &dir,
    );
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let n_dirs = (rows[0].len() - 1) / 2;
    let mut changes = 0;
    for k in 0..n_dirs {
        for w in rows.windows(2) {
            let (a, b) = (w[0][2 + 2 * k], w[1][2 + 2 * k]);
            if a != b {
                changes += 1;
                // The CSV writes ';' for ',' in labels; none of these have one.
                assert!(
                    svg_texts(&svg).iter().any(|(_, t)| t == b),
                    "change to {b:?} not marked"
                );
            }
        }
    }
    assert!(
        changes > 0,
        "this sweep was chosen because its binding changes"
    );
    // One ring per change in the plot, one more in the legend.
    assert_eq!(svg.matches("<circle").count(), changes + 1);
    assert!(svg.contains("binding constraint"));
    // A short title (the file name, not its path), the axis in its unit.
    let texts: Vec<String> = svg_texts(&svg).into_iter().map(|t| t.1).collect();
    assert!(texts.contains(&"alpha_max vs lambda (paper_table1.toml)".to_string()));
    assert!(texts.contains(&"lambda (N)".to_string()));
}

#[test]
fn sweep_plot_legend_names_the_curves_that_mirror_symmetry_lays_on_one_another() {
    // The paper's hand and beam are symmetric under x -> -x (f2 and f3 swap places), so
    // (s, 0, s) and (-s, 0, s), (-s, 0, -s) and (s, 0, -s), (-1, 0, 0) and (1, 0, 0) give
    // the same alpha_max: the later-drawn curve hides the earlier, and the legend says so.
    let dir = Scratch::new("sweep-under");
    let (csv, svg) = sweep(
        &table1(),
        &[
            "--param", "lambda", "--from", "2", "--to", "80", "--steps", "40",
        ],
        &dir,
    );
    // Fields: the value, then alpha_max and the binding of each direction in turn.
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let col = |k: usize| {
        rows.iter()
            .map(move |r| r[1 + 2 * k].parse::<f64>().unwrap())
    };
    for (a, b) in [(0, 5), (1, 4), (2, 3)] {
        let worst = col(a)
            .zip(col(b))
            .map(|(x, y)| (x - y).abs() / y.abs().max(1.0))
            .fold(0.0, f64::max);
        assert!(worst < 1e-6, "directions {a} and {b}: {worst}");
    }
    let texts: Vec<String> = svg_texts(&svg).into_iter().map(|(_, t)| t).collect();
    let line = |name: &str| {
        let i = texts.iter().position(|t| t == name).unwrap();
        texts[i + 1].clone()
    };
    assert!(
        line("(-s, 0, -s)").ends_with("; under (s, 0, -s)"),
        "{texts:?}"
    );
    assert!(
        line("(s, 0, s)").ends_with("; under (-s, 0, s)"),
        "{texts:?}"
    );
    assert!(
        line("(-1, 0, 0)").ends_with("; under (1, 0, 0)"),
        "{texts:?}"
    );
    for visible in ["(1, 0, 0)", "(-s, 0, s)", "(s, 0, -s)"] {
        assert!(!line(visible).contains("under"), "{visible}: {texts:?}");
    }
}

#[test]
fn sweep_plot_legend_lists_what_fits_and_counts_the_rest() {
    // Table 1 with 14 directions (the six and eight more in the x-y plane).
    let dir = Scratch::new("sweep-many");
    let mut text = std::fs::read_to_string(table1()).unwrap().replace(
        "../robots/",
        &format!("{}/", root().join("robots").display()),
    );
    for i in 0..8 {
        let t = std::f64::consts::PI * f64::from(i) / 8.0;
        text.push_str(&format!(
            "\n[[direction]]\nname = \"xy {i}\"\nforce = [{:?}, {:?}, 0.0]\n",
            t.cos(),
            t.sin()
        ));
    }
    let scen = dir.path("many.toml");
    std::fs::write(&scen, text).unwrap();
    let (csv, svg) = sweep(
        &scen,
        &[
            "--param", "lambda", "--from", "10", "--to", "20", "--steps", "2",
        ],
        &dir,
    );
    assert_eq!(
        csv.lines().next().unwrap().matches("alpha_max ").count(),
        14
    );
    let texts: Vec<String> = svg_texts(&svg).into_iter().map(|(_, t)| t).collect();
    // 11 named, then the count of the other 3.
    for name in ["(-s, 0, -s)", "xy 0", "xy 4"] {
        assert!(texts.iter().any(|t| t == name), "{name}: {texts:?}");
    }
    for name in ["xy 5", "xy 6", "xy 7"] {
        assert!(!texts.iter().any(|t| t == name), "{name}: {texts:?}");
    }
    assert!(
        texts.iter().any(|t| t == "and 3 more directions"),
        "{texts:?}"
    );
}

#[test]
fn sweep_plot_ticks_read_in_gpa_and_the_legend_stays_off_the_curves() {
    let dir = Scratch::new("sweep-gpa");
    let (_, svg) = sweep(
        &root().join("examples/paper_fig4.toml"),
        &[
            "--param",
            "young_modulus",
            "--from",
            "1.5e10",
            "--to",
            "5e10",
            "--steps",
            "8",
        ],
        &dir,
    );
    let texts = svg_texts(&svg);
    let has = |t: &str| texts.iter().any(|(_, x)| x == t);
    assert!(has("young_modulus (GPa)"), "axis unit: {texts:?}");
    for t in ["15", "20", "50"] {
        assert!(has(t), "tick {t}: {texts:?}");
    }
    assert!(!svg.contains("e10"), "no exponent in the ticks");
    // No change of binding on this sweep: no rings.
    assert_eq!(svg.matches("<circle").count(), 0);
    // The legend (the direction's name) lies right of the plot area (x > 640 px).
    let (x, _) = texts
        .iter()
        .find(|(_, t)| t == "(1, 0, 0)")
        .expect("legend entry");
    assert!(*x > 640.0, "legend at x = {x}");
}

// ------------------------------------------------------------------- mesh visuals

/// A tetrahedron in millimetres, as an ASCII STL (values exact in f32).
const TETRA_STL: &str = "solid tetra
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 100 0
  vertex 100 0 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 100 0 0
  vertex 0 0 20
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0 20
  vertex 0 100 0
 endloop
endfacet
facet normal 1 1 1
 outer loop
  vertex 100 0 0
  vertex 0 100 0
  vertex 0 0 20
 endloop
endfacet
endsolid tetra
";

#[test]
fn stl_mesh_visuals_are_drawn_and_missing_ones_are_named() {
    let dir = Scratch::new("mesh");
    let urdf = std::fs::read_to_string(root().join("robots/paper_hand.urdf")).unwrap();
    let palm_box = r#"<geometry><box size="0.24 0.17 0.02"/></geometry>"#;
    assert_eq!(urdf.matches(palm_box).count(), 1);
    let knuckle = r#"<geometry><cylinder radius="0.009" length="0.015"/></geometry>"#;
    let urdf = urdf
        .replacen(
            palm_box,
            r#"<geometry><mesh filename="package://paper_hand/meshes/palm.stl" scale="0.001 0.001 0.001"/></geometry>"#,
            1,
        )
        .replacen(
            knuckle,
            r#"<geometry><mesh filename="meshes/absent.stl"/></geometry>"#,
            1,
        )
        .replacen(
            knuckle,
            r#"<geometry><mesh filename="meshes/huge.stl"/></geometry>"#,
            1,
        );
    std::fs::create_dir_all(dir.path("meshes")).unwrap();
    std::fs::write(dir.path("meshes/palm.stl"), TETRA_STL).unwrap();
    // One byte over the 16 MiB cap of every input file (sparse: costs no disk).
    std::fs::File::create(dir.path("meshes/huge.stl"))
        .unwrap()
        .set_len(graspwell::fsio::MAX_FILE_BYTES + 1)
        .unwrap();
    std::fs::write(dir.path("paper_hand.urdf"), urdf).unwrap();
    std::fs::copy(
        root().join("robots/paper_hand.toml"),
        dir.path("paper_hand.toml"),
    )
    .unwrap();
    let scen = std::fs::read_to_string(table1())
        .unwrap()
        .replace("../robots/paper_hand.toml", "paper_hand.toml");
    std::fs::write(dir.path("grasp.toml"), scen).unwrap();
    let sc = load_scenario(&dir.path("grasp.toml")).unwrap();
    let scene = build_scene(&sc, None, &ShowOptions::default()).unwrap();

    let palm = scene.links.iter().find(|l| l.name == "palm").unwrap();
    match &palm.visuals[0].geometry {
        Geometry::Mesh {
            drawn: true,
            mesh: Some(m),
            scale,
            ..
        } => {
            assert_eq!(*scale, [0.001; 3]);
            assert_eq!(m.triangles.len(), 4);
            let mut v = m.vertices.clone();
            v.sort_by(|a, b| a.partial_cmp(b).unwrap());
            assert_eq!(
                v,
                [
                    [0.0, 0.0, 0.0],
                    [0.0, 0.0, 20.0 * 0.001],
                    [0.0, 100.0 * 0.001, 0.0],
                    [100.0 * 0.001, 0.0, 0.0]
                ]
            );
        }
        other => panic!("palm: {other:?}"),
    }
    let k = scene.links.iter().find(|l| l.name == "f1_knuckle").unwrap();
    match &k.visuals[0].geometry {
        Geometry::Mesh {
            drawn: false,
            mesh: None,
            reason: Some(r),
            ..
        } => assert_eq!(r, "file not found"),
        other => panic!("f1_knuckle: {other:?}"),
    }
    let k = scene.links.iter().find(|l| l.name == "f2_knuckle").unwrap();
    match &k.visuals[0].geometry {
        Geometry::Mesh {
            drawn: false,
            mesh: None,
            reason: Some(r),
            ..
        } => assert_eq!(
            r,
            &format!(
                "{} bytes, more than the 16 MiB read from any input file",
                16 * 1024 * 1024 + 1
            )
        ),
        other => panic!("f2_knuckle: {other:?}"),
    }
    assert!(
        scene
            .notes
            .iter()
            .any(|n| n.contains("2 mesh visual(s)") && n.contains("meshes/absent.stl")),
        "{:?}",
        scene.notes
    );
    // The drawn visuals: all of the URDF's but the missing and the oversized mesh.
    let robot = graspwell::hand::read_urdf(&dir.path("paper_hand.urdf")).unwrap();
    let all: usize = robot.links.iter().map(|l| l.visual.len()).sum();
    assert_eq!(scene.counts.visuals, all - 2);
    // And the page holds the triangles.
    let out = dir.path("mesh.html");
    run_ok(&["show", s(&dir.path("grasp.toml")), "--out", s(&out)]);
    let html = std::fs::read_to_string(&out).unwrap();
    assert!(html.contains(r#""triangles":[["#), "the mesh is embedded");
    // The mesh read is an input of the run: not to be written over.
    run_bad(
        &[
            "show",
            s(&dir.path("grasp.toml")),
            "--out",
            s(&out),
            "--svg",
            s(&dir.path("meshes/palm.stl")),
        ],
        &["--svg", "palm.stl", "is an input of this run"],
    );
    assert_eq!(
        std::fs::read(dir.path("meshes/palm.stl")).unwrap(),
        TETRA_STL.as_bytes()
    );
}

/// An object with a shape is drawn as that shape: the box scenario's triangles have
/// every vertex on the box of the scenario's `size` (a closed form, not the shape
/// module's), spanning it; the bottle's are the mesh file's own triangles.
#[test]
fn objects_with_a_shape_are_drawn_as_their_shape() {
    let sc = load_scenario(&root().join("examples/box_plan.toml")).unwrap();
    let scene = build_scene(&sc, None, &ShowOptions::default()).unwrap();
    let m = scene.object.mesh.as_ref().expect("the box is drawn");
    assert!(scene.object.cylinder.is_none());
    // examples/box_plan.toml: size = [0.12, 0.0368, 0.03] m.
    let h = [0.06, 0.0184, 0.015];
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for v in &m.vertices {
        let on_a_face = (0..3).any(|a| (v[a].abs() - h[a]).abs() <= 1e-12);
        let inside = (0..3).all(|a| v[a].abs() <= h[a] + 1e-12);
        assert!(on_a_face && inside, "vertex {v:?} is not on the box");
        for a in 0..3 {
            lo[a] = lo[a].min(v[a]);
            hi[a] = hi[a].max(v[a]);
        }
    }
    for a in 0..3 {
        assert!((lo[a] + h[a]).abs() <= 1e-12 && (hi[a] - h[a]).abs() <= 1e-12);
    }
    assert!(m.triangles.len() >= 12);
    assert!(
        m.triangles
            .iter()
            .all(|t| t.iter().all(|&i| (i as usize) < m.vertices.len()))
    );
    assert!(
        scene.object.note.contains("box 0.12 x 0.0368 x 0.03 m"),
        "{}",
        scene.object.note
    );

    let sc = load_scenario(&root().join("examples/bottle_plan.toml")).unwrap();
    let scene = build_scene(&sc, None, &ShowOptions::default()).unwrap();
    let m = scene.object.mesh.as_ref().expect("the bottle is drawn");
    let graspwell::io::scenario::Scenario {
        shape: Some(graspwell::shape::Shape::Mesh(mesh)),
        ..
    } = &sc
    else {
        panic!("the bottle scenario has a mesh shape");
    };
    assert_eq!(m.triangles.len(), mesh.triangles().len());
    assert_eq!(m.vertices.len(), mesh.vertices().len());
}

/// The FE rod's axis at the limit: held at O's section (no offset there), offsets from
/// the straight axis scale by the stated factor, and the largest equals the reported
/// deflection.
#[test]
fn the_fe_rod_axis_is_held_at_o_and_scales_by_the_stated_factor() {
    let sc = load_scenario(&root().join("examples/paper_table1_fe.toml")).unwrap();
    let opts = |f| ShowOptions {
        direction: Some(2),
        exaggeration: f,
    };
    let one = build_scene(&sc, None, &opts(Some(1.0))).unwrap().object;
    let ten = build_scene(&sc, None, &opts(Some(10.0))).unwrap().object;
    assert!(
        one.cylinder.is_some() && one.note.contains("FE rod"),
        "{}",
        one.note
    );
    assert_eq!(one.deformed_axis.len(), ten.deformed_axis.len());
    let o = v3(one.x_wo_limit.unwrap().translation);
    let ex = rot(&one.x_wo_limit.unwrap().rotation)
        .column(0)
        .into_owned();
    let mut worst: f64 = 0.0;
    let mut at_o = f64::INFINITY;
    for (a, b) in one.deformed_axis.iter().zip(&ten.deformed_axis) {
        let (ra, rb) = (v3(*a) - o, v3(*b) - o);
        let (xa, xb) = (ra.dot(&ex), rb.dot(&ex));
        // Offsets from the undeformed axis point at the same parameter x (the sampled
        // x is the undeformed one; the axial displacement is part of the offset).
        let (oa, ob) = (ra - ex * xa, rb - ex * xb);
        assert!(
            (ob - oa * 10.0).norm() <= 1e-12 + 1e-9 * ob.norm(),
            "{oa} {ob}"
        );
        worst = worst.max(oa.norm());
        if xa.abs() < 1e-9 {
            at_o = oa.norm();
        }
    }
    assert!(at_o <= 1e-15, "offset at the hold {at_o}");
    assert!(worst > 1e-6 && worst < 1e-3, "{worst}");
    assert!(
        (worst - one.max_deflection).abs() <= 1e-12,
        "{worst} vs {}",
        one.max_deflection
    );
}
