//! The real `graspwell` binary on the hand tools: `graspwell hand` and
//! `graspwell kinematics`, good input and the bad input of issue 2.
//!
//! Kinematics results are compared with the library called directly: that checks the
//! command line's plumbing (argument parsing, joint order, JSON precision), while the
//! kinematics themselves are checked against finite differences in tests/kinematics.rs.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

#[path = "../../tests/support/exact_json.rs"]
mod exact_json;
use exact_json::{exact_json, num};
use graspwell::hand::{HandData, forward_kinematics, load_hand, point_jacobian};
use nalgebra::{Matrix3xX, Vector3};
use serde_json::Value;

fn fixtures() -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).join("tests/fixtures/cli")
}

fn good_hand() -> PathBuf {
    fixtures().join("two_finger.toml")
}

fn shared_robots() -> Option<PathBuf> {
    let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).join("../shared/robots");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "skipping: {} is absent (the shared robot URDFs sit beside the repository)",
            dir.display()
        );
        None
    }
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_graspwell"))
        .args(args)
        .output()
        .expect("cannot start the graspwell binary")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Run, expect success, return stdout.
fn run_ok(args: &[&str]) -> String {
    let o = run(args);
    assert!(
        o.status.success(),
        "graspwell {args:?} failed ({:?}):\n{}",
        o.status.code(),
        stderr(&o)
    );
    stdout(&o)
}

/// Run, expect success, parse stdout as JSON with every number kept as its exact text
/// (a JSON string): serde_json's default float parsing may be off by one ulp, and this
/// test checks that the output carries every bit. Read numbers with [`num`].
fn run_json(args: &[&str]) -> Value {
    let out = run_ok(args);
    exact_json(&out)
}

/// Run, expect a bad-input failure: exit code 2, one `error:` line on stderr that
/// contains every string of `expect` (the file, the field, what is wrong), no panic.
fn run_bad(args: &[&str], expect: &[&str]) -> String {
    let o = run(args);
    let err = stderr(&o);
    assert_eq!(
        o.status.code(),
        Some(2),
        "graspwell {args:?}: expected exit code 2, stderr:\n{err}"
    );
    assert!(
        !err.contains("panicked"),
        "graspwell {args:?} panicked:\n{err}"
    );
    assert!(
        err.starts_with("error: "),
        "graspwell {args:?}: stderr should start with 'error: ':\n{err}"
    );
    for e in expect {
        assert!(
            err.contains(e),
            "graspwell {args:?}: stderr should contain {e:?}:\n{err}"
        );
    }
    assert!(o.stdout.is_empty(), "nothing on stdout after an error");
    err
}

/// A scratch folder with copies of the good fixture hand, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        static N: AtomicUsize = AtomicUsize::new(0);
        let dir = std::env::temp_dir().join(format!(
            "graspwell-cli-{}-{}-{name}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&dir).unwrap();
        for f in ["two_finger.toml", "two_finger.urdf"] {
            std::fs::copy(fixtures().join(f), dir.join(f)).unwrap();
        }
        Scratch(dir)
    }

    /// Write `file` as a copy of fixture `from` with `old` replaced by `new` (which
    /// must occur).
    fn variant(&self, from: &str, file: &str, old: &str, new: &str) -> String {
        let text = std::fs::read_to_string(fixtures().join(from)).unwrap();
        assert!(text.contains(old), "{old:?} is not in {from}");
        self.write(file, &text.replacen(old, new, 1))
    }

    fn write(&self, file: &str, text: &str) -> String {
        let p = self.0.join(file);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    }

    fn path(&self, file: &str) -> String {
        self.0.join(file).to_str().unwrap().to_string()
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(num)
        .collect()
}

/// The command-line spelling of q: shortest exact decimal forms, so parsing them back
/// gives the same f64.
fn q_arg(q: &[f64]) -> String {
    q.iter()
        .map(|v| format!("{v}"))
        .collect::<Vec<_>>()
        .join(",")
}

// ---------------------------------------------------------------- good input

#[test]
fn hand_summary_lists_every_finger_and_joint() {
    let path = good_hand();
    let out = run_ok(&["hand", path.to_str().unwrap()]);
    let model = load_hand(&path).unwrap().model;
    assert!(out.contains("hand 'two_finger'"), "{out}");
    assert!(out.contains("two_finger.urdf"), "{out}");
    for f in &model.fingers {
        assert!(out.contains(&format!("finger '{}'", f.name)), "{out}");
        assert!(out.contains(&format!("tip link '{}'", f.tip_link)), "{out}");
        for j in &f.joints {
            assert!(out.contains(&j.name), "joint {} missing:\n{out}", j.name);
        }
    }
    assert!(out.contains("joint order of q (n_q = 5)"), "{out}");
    for (i, j) in model.joints.iter().enumerate() {
        assert!(out.contains(&format!("q[{i}] {}", j.name)), "{out}");
    }
    // Units and the things URDF cannot say.
    for s in [
        "kp 400 N/m",
        "kp 3 N m/rad",
        "effort 20 N ",
        "limits [0, 0.04] m",
        "limits unbounded",
        "mimics 'b_j1': value = 0.5 * q[4] + 0.1 rad",
        "compliance normal 2e-5 m/N, tangential 1e-5 m/N; mu 0.8",
        "radius 0.008 m",
    ] {
        assert!(out.contains(s), "{s:?} missing:\n{out}");
    }
}

#[test]
fn hand_json_matches_the_model() {
    let path = good_hand();
    let v = run_json(&["hand", path.to_str().unwrap(), "--json"]);
    let model = load_hand(&path).unwrap().model;
    assert_eq!(v["name"], "two_finger");
    assert_eq!(v["bare_urdf"], false);
    assert_eq!(num(&v["n_q"]), model.nq() as f64);
    let order: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(v["joint_order"], serde_json::json!(order));
    for (i, j) in model.joints.iter().enumerate() {
        let jv = &v["joints"][i];
        assert_eq!(jv["name"], j.name.as_str());
        assert_eq!(num(&jv["kp"]), model.kp[i]);
    }
    // The continuous joint: unbounded limits and no effort limit are null.
    assert_eq!(v["joints"][2]["kind"], "revolute");
    assert!(v["joints"][2]["lower"].is_null() && v["joints"][2]["upper"].is_null());
    assert_eq!(v["joints"][3]["kind"], "prismatic");
    assert_eq!(num(&v["joints"][3]["upper"]), 0.04);
    let b = &v["fingers"][1];
    assert_eq!(b["name"], "b");
    assert_eq!(floats(&b["pad"]["tip_offset"]), vec![0.0, 0.005, 0.02]);
    assert_eq!(num(&b["pad"]["compliance_normal"]), 3.0e-5);
    assert_eq!(num(&b["pad"]["mu"]), 0.6);
    let mimic = &b["joints"][2];
    assert_eq!(mimic["name"], "b_j2");
    assert_eq!(mimic["mimics"], "b_j1");
    assert_eq!(num(&mimic["q_index"]), 4.0);
    assert_eq!(num(&mimic["multiplier"]), 0.5);
    assert_eq!(num(&mimic["offset"]), 0.1);
}

/// The JSON carries the library's numbers bit for bit.
#[test]
fn kinematics_json_equals_the_library() {
    let path = good_hand();
    let model = load_hand(&path).unwrap().model;
    // Within the limits, not round numbers, a negative first value (clap must take it).
    let q = [
        -0.3141592653589793,
        1.234567890123,
        -2.5,
        0.0123456789,
        0.987654321,
    ];
    let v = run_json(&[
        "kinematics",
        path.to_str().unwrap(),
        "--q",
        &q_arg(&q),
        "--json",
    ]);
    assert_eq!(floats(&v["q"]), q.to_vec());
    assert_eq!(v["q_source"], "given");
    assert_eq!(v["warnings"].as_array().unwrap().len(), 0);

    let mut data = HandData::new(&model);
    forward_kinematics(&model, &mut data, &q);
    let mut jac = Matrix3xX::zeros(model.nq());
    assert_eq!(v["fingers"].as_array().unwrap().len(), model.fingers.len());
    for (k, f) in model.fingers.iter().enumerate() {
        let fv = &v["fingers"][k];
        assert_eq!(fv["name"], f.name.as_str());
        let p = data.p_wpad[k];
        assert_eq!(
            floats(&fv["p_wpad"]),
            vec![p.x, p.y, p.z],
            "finger {}",
            f.name
        );
        let t = data.x_wt[k].translation.vector;
        assert_eq!(floats(&fv["x_wt"]["translation"]), vec![t.x, t.y, t.z]);
        let r = data.x_wt[k].rotation.to_rotation_matrix();
        for i in 0..3 {
            let row = floats(&fv["x_wt"]["rotation"][i]);
            assert_eq!(row, vec![r[(i, 0)], r[(i, 1)], r[(i, 2)]]);
        }
        // The quaternion is the same rotation, with w >= 0.
        let qv = floats(&fv["x_wt"]["quaternion_wxyz"]);
        assert!(qv[0] >= 0.0);
        let uq = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            qv[0], qv[1], qv[2], qv[3],
        ));
        assert!((uq.to_rotation_matrix().matrix() - r.matrix()).amax() < 1e-15);

        point_jacobian(&model, &data, k, &Vector3::from(f.pad.p_tpad), &mut jac);
        for i in 0..3 {
            let row = floats(&fv["jacobian"][i]);
            assert_eq!(row.len(), model.nq());
            let want: Vec<f64> = jac.row(i).iter().copied().collect();
            assert_eq!(row, want, "finger {} Jacobian row {i}", f.name);
        }
    }
}

#[test]
fn kinematics_table_shows_order_poses_and_jacobians() {
    let path = good_hand();
    let out = run_ok(&[
        "kinematics",
        path.to_str().unwrap(),
        "--q",
        "0,0.1,0.2,0.01,0.3",
    ]);
    let order = out.find("q[0] a_j1").expect("joint order first");
    let finger = out.find("finger 'a'").unwrap();
    assert!(order < finger, "{out}");
    for s in [
        "p_WT (m)",
        "R_WT",
        "quat (w x y z)",
        "pad centre p_W (m)",
        "Jacobian of the pad centre in W",
        "finger 'b'",
        "b_slide",
    ] {
        assert!(out.contains(s), "{s:?} missing:\n{out}");
    }
}

#[test]
fn kinematics_without_q_uses_the_mid_range() {
    let path = good_hand();
    let model = load_hand(&path).unwrap().model;
    let v = run_json(&["kinematics", path.to_str().unwrap(), "--json"]);
    assert_eq!(v["q_source"], "mid_range");
    assert_eq!(floats(&v["q"]), model.mid_configuration());
    let out = run_ok(&["kinematics", path.to_str().unwrap()]);
    assert!(
        out.contains("--q not given, using the mid-range configuration"),
        "{out}"
    );
}

#[test]
fn kinematics_takes_q_by_name() {
    let path = good_hand();
    let model = load_hand(&path).unwrap().model;
    let v = run_json(&[
        "kinematics",
        path.to_str().unwrap(),
        "--q",
        "b_j1=0.25, a_j3=-1.5",
        "--json",
    ]);
    let mut want = model.mid_configuration();
    want[4] = 0.25;
    want[2] = -1.5;
    assert_eq!(floats(&v["q"]), want);
    // The same q given positionally gives the same output.
    let v2 = run_json(&[
        "kinematics",
        path.to_str().unwrap(),
        "--q",
        &q_arg(&want),
        "--json",
    ]);
    assert_eq!(v["fingers"], v2["fingers"]);
}

#[test]
fn kinematics_refuses_a_mimic_joint_by_name() {
    let path = good_hand();
    run_bad(
        &["kinematics", path.to_str().unwrap(), "--q", "b_j2=0.3"],
        &["--q[0]", "b_j2", "mimic of 'b_j1'", "give 'b_j1' instead"],
    );
}

#[test]
fn kinematics_warns_outside_the_limits() {
    let path = good_hand();
    let o = run(&[
        "kinematics",
        path.to_str().unwrap(),
        "--q",
        "a_j1=0.9",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("warning: --q: joint 'a_j1' value 0.9 is outside its limits [-0.5, 0.5] rad"),
        "{err}"
    );
    let v = exact_json(&stdout(&o));
    assert_eq!(v["warnings"].as_array().unwrap().len(), 1);
}

#[test]
fn bare_urdf_with_tips_franka_hand() {
    let Some(dir) = shared_robots() else { return };
    let urdf = dir.join("franka_hand.urdf");
    let urdf = urdf.to_str().unwrap();
    // The rubber pad centres (SOURCES.md), and q by name.
    let tips = "fr3_leftfinger@0:0.00758:0.04525,fr3_rightfinger@0:0.00758:0.04525";
    let v = run_json(&[
        "kinematics",
        urdf,
        "--tips",
        tips,
        "--q",
        "fr3_finger_joint1=0.03",
        "--json",
    ]);
    assert_eq!(v["joint_order"], serde_json::json!(["fr3_finger_joint1"]));
    assert_eq!(v["fingers"][0]["name"], "fr3_leftfinger");
    assert_eq!(v["fingers"][0]["base"], "fr3_hand");
    assert_eq!(
        floats(&v["fingers"][0]["p_tpad"]),
        vec![0.0, 0.00758, 0.04525]
    );
    // The right finger is the left one turned by pi about z, and its joint mimics the
    // left one's: the pads sit mirror-symmetric and open in opposite directions.
    let l = floats(&v["fingers"][0]["p_wpad"]);
    let r = floats(&v["fingers"][1]["p_wpad"]);
    assert!((l[1] - (0.03 + 0.00758)).abs() < 1e-12, "{l:?}");
    assert!(
        (l[1] + r[1]).abs() < 1e-12 && (l[2] - r[2]).abs() < 1e-12,
        "{l:?} {r:?}"
    );
    assert!((l[2] - (0.0584 + 0.04525)).abs() < 1e-12, "{l:?}");
    let jl: Vec<f64> = (0..3)
        .map(|i| floats(&v["fingers"][0]["jacobian"][i])[0])
        .collect();
    let jr: Vec<f64> = (0..3)
        .map(|i| floats(&v["fingers"][1]["jacobian"][i])[0])
        .collect();
    assert!((jl[1] - 1.0).abs() < 1e-12 && jl[0].abs() < 1e-12, "{jl:?}");
    assert!((jr[1] + 1.0).abs() < 1e-12 && jr[0].abs() < 1e-12, "{jr:?}");
    // The same q in the printed order.
    let v2 = run_json(&["kinematics", urdf, "--tips", tips, "--q", "0.03", "--json"]);
    assert_eq!(v["fingers"], v2["fingers"]);
    // The summary of the bare URDF names the mimic.
    let out = run_ok(&["hand", urdf, "--tips", tips]);
    assert!(out.contains("mimics 'fr3_finger_joint1'"), "{out}");
    // Naming the mimic is refused, naming its source.
    run_bad(
        &[
            "kinematics",
            urdf,
            "--tips",
            tips,
            "--q",
            "fr3_finger_joint2=0.01",
        ],
        &["--q[0]", "fr3_finger_joint2", "fr3_finger_joint1"],
    );
}

#[test]
fn every_shared_urdf_runs_with_its_leaf_links_as_tips() {
    let Some(dir) = shared_robots() else { return };
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap().flatten() {
        let p = e.path();
        if p.extension().is_none_or(|x| x != "urdf") {
            continue;
        }
        let robot = graspwell::hand::read_urdf(&p).unwrap();
        let parents: Vec<&str> = robot
            .joints
            .iter()
            .map(|j| j.parent.link.as_str())
            .collect();
        let leaves: Vec<&str> = robot
            .links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|l| !parents.contains(l))
            .collect();
        let v = run_json(&[
            "kinematics",
            p.to_str().unwrap(),
            "--tips",
            &leaves.join(","),
            "--json",
        ]);
        assert_eq!(
            v["fingers"].as_array().unwrap().len(),
            leaves.len(),
            "{}",
            p.display()
        );
        n += 1;
    }
    assert!(n >= 1, "no URDF in {}", dir.display());
}

/// The README's first steps, and every bundled hand: `hand` and `kinematics` run, and
/// the JSON equals the library at an in-limit q away from the mid-range.
#[test]
fn readme_first_steps_and_every_bundled_hand() {
    let robots = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).join("robots");
    let paper = robots.join("paper_hand.toml");
    assert!(paper.is_file(), "the README runs {}", paper.display());
    let out = run_ok(&["hand", paper.to_str().unwrap()]);
    assert!(out.contains("hand 'paper_hand'"), "{out}");
    let out = run_ok(&["kinematics", paper.to_str().unwrap()]);
    assert!(out.contains("using the mid-range configuration"), "{out}");

    for e in std::fs::read_dir(&robots).unwrap().flatten() {
        let p = e.path();
        if p.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        let model = load_hand(&p).unwrap().model;
        let q: Vec<f64> = model
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| {
                let (lo, hi) = (j.lower.max(-3.0), j.upper.min(3.0));
                lo + (0.2 + 0.6 * ((i as f64 * 0.618034).fract())) * (hi - lo)
            })
            .collect();
        let ps = p.to_str().unwrap();
        run_ok(&["hand", ps]);
        let v = run_json(&["kinematics", ps, "--q", &q_arg(&q), "--json"]);
        assert_eq!(floats(&v["q"]), q, "{ps}");
        let mut data = HandData::new(&model);
        forward_kinematics(&model, &mut data, &q);
        let mut jac = Matrix3xX::zeros(model.nq());
        for (k, f) in model.fingers.iter().enumerate() {
            let pw = data.p_wpad[k];
            assert_eq!(
                floats(&v["fingers"][k]["p_wpad"]),
                vec![pw.x, pw.y, pw.z],
                "{ps}"
            );
            point_jacobian(&model, &data, k, &Vector3::from(f.pad.p_tpad), &mut jac);
            for i in 0..3 {
                let want: Vec<f64> = jac.row(i).iter().copied().collect();
                assert_eq!(floats(&v["fingers"][k]["jacobian"][i]), want, "{ps}");
            }
        }
    }
}

#[test]
fn exact_number_parsing_helper() {
    let v = exact_json(r#"{"a\"1": [-1.5e-3, 0.44999999999999996], "b": "x2", "n": 12}"#);
    assert_eq!(floats(&v["a\"1"]), vec![-1.5e-3, 0.44999999999999996]);
    assert_eq!(v["b"], "x2");
    assert_eq!(num(&v["n"]), 12.0);
}

#[test]
fn help_and_version_exit_zero() {
    for args in [&["--help"][..], &["--version"], &["kinematics", "--help"]] {
        let o = run(args);
        assert_eq!(o.status.code(), Some(0), "{args:?}");
        assert!(!stdout(&o).is_empty());
    }
}

// ---------------------------------------------------------------- bad input

#[test]
fn bad_missing_file() {
    let s = Scratch::new("missing");
    let p = s.path("nothere.toml");
    run_bad(&["hand", &p], &[&p, "cannot read file", "No such file"]);
    run_bad(&["kinematics", &p], &[&p, "cannot read file"]);
}

#[test]
fn bad_missing_urdf_named_by_the_hand_file() {
    let s = Scratch::new("nourdf");
    let p = s.variant(
        "two_finger.toml",
        "h.toml",
        "\"two_finger.urdf\"",
        "\"gone.urdf\"",
    );
    run_bad(
        &["hand", &p],
        &["h.toml", ": urdf:", "gone.urdf", "cannot read"],
    );
}

#[test]
fn bad_malformed_urdf() {
    let s = Scratch::new("badurdf");
    // An element never closed: the message names the file and the line.
    s.variant(
        "two_finger.urdf",
        "bad.urdf",
        "    <mimic joint=\"b_j1\" multiplier=\"0.5\" offset=\"0.1\"/>\n  </joint>",
        "    <mimic joint=\"b_j1\" multiplier=\"0.5\" offset=\"0.1\"/>",
    );
    let h = s.variant(
        "two_finger.toml",
        "h.toml",
        "\"two_finger.urdf\"",
        "\"bad.urdf\"",
    );
    let err = run_bad(
        &["hand", &h],
        &["bad.urdf", "malformed URDF", "line 75", "opened at line 68"],
    );
    assert!(err.contains("<joint>"), "{err}");
    // A number that is not one.
    let u = s.variant(
        "two_finger.urdf",
        "num.urdf",
        "upper=\"0.04\"",
        "upper=\"4 cm\"",
    );
    run_bad(
        &["hand", &u, "--tips", "a_tip"],
        &[
            "num.urdf",
            "malformed URDF",
            "line 59",
            "upper=\"4 cm\"",
            "'cm' is not a number",
        ],
    );
    // Not XML at all.
    let u = s.write("junk.urdf", "this is not a URDF\n");
    run_bad(
        &["kinematics", &u, "--tips", "a"],
        &["junk.urdf", "malformed URDF"],
    );
}

#[test]
fn bad_malformed_toml() {
    let s = Scratch::new("badtoml");
    let p = s.variant(
        "two_finger.toml",
        "h.toml",
        "[[finger]]\nname = \"b\"",
        "[[finger]\nname = \"b\"",
    );
    run_bad(&["hand", &p], &["h.toml", "line 15", "`[[finger]`"]);
    // A value of the wrong type: the line and the table name the field.
    let p = s.variant("two_finger.toml", "t.toml", "mu = 0.6", "mu = \"high\"");
    run_bad(
        &["hand", &p],
        &[
            "t.toml",
            "line 23 (in finger[1])",
            "`mu = \"high\"`",
            "expected f64",
        ],
    );
}

#[test]
fn bad_unknown_field() {
    let s = Scratch::new("unknown");
    let p = s.variant(
        "two_finger.toml",
        "h.toml",
        "mu = 0.8\n",
        "mu = 0.8\nfriction = 0.5\n",
    );
    run_bad(
        &["hand", &p],
        &[
            "h.toml",
            "line 14 (in finger[0])",
            "unknown field `friction`",
            "expected one of",
        ],
    );
}

#[test]
fn bad_missing_field() {
    let s = Scratch::new("missingfield");
    let p = s.variant("two_finger.toml", "h.toml", "mu = 0.6\n", "");
    run_bad(
        &["hand", &p],
        &["h.toml", "finger[1]", "missing field `mu`"],
    );
}

#[test]
fn bad_missing_link() {
    let s = Scratch::new("missinglink");
    let p = s.variant(
        "two_finger.toml",
        "h.toml",
        "tip = \"a_tip\"",
        "tip = \"a_fingertip\"",
    );
    run_bad(
        &["hand", &p],
        &[
            "h.toml",
            "two_finger.urdf",
            "finger[0]",
            ".tip",
            "'a_fingertip' is not in the URDF",
        ],
    );
    let p = s.variant(
        "two_finger.toml",
        "b.toml",
        "base = \"palm\"",
        "base = \"hand\"",
    );
    run_bad(
        &["hand", &p],
        &["b.toml", "finger[1]", ".base", "'hand' is not in the URDF"],
    );
}

#[test]
fn bad_no_chain_from_base_to_tip() {
    let s = Scratch::new("nochain");
    // Finger a's base is on another branch than b's tip.
    let p = s.variant(
        "two_finger.toml",
        "h.toml",
        "tip = \"a_tip\"",
        "tip = \"b_tip\"",
    );
    run_bad(
        &["hand", &p],
        &[
            "h.toml",
            "finger[0]",
            ".tip",
            "'b_tip' is not below base link 'mount_a'",
            "no chain",
        ],
    );
}

#[test]
fn bad_tip_not_below_base() {
    let s = Scratch::new("notbelow");
    // The tip is an ancestor of the base.
    let p = s.variant(
        "two_finger.toml",
        "h.toml",
        "base = \"mount_a\"\ntip = \"a_tip\"",
        "base = \"a_dist\"\ntip = \"a_prox\"",
    );
    run_bad(
        &["hand", &p],
        &[
            "h.toml",
            "finger[0]",
            ".tip",
            "not below base link 'a_dist'",
        ],
    );
    // The tip is the base.
    let p = s.variant(
        "two_finger.toml",
        "same.toml",
        "base = \"palm\"",
        "base = \"b_tip\"",
    );
    run_bad(
        &["hand", &p],
        &["same.toml", "finger[1]", "is the base link itself"],
    );
    // A base that moves: it must be fixed in the palm.
    let p = s.variant(
        "two_finger.toml",
        "moving.toml",
        "base = \"mount_a\"",
        "base = \"a_base\"",
    );
    run_bad(
        &["hand", &p],
        &["moving.toml", "finger[0]", ".base", "a_j1", "not fixed"],
    );
}

#[test]
fn bad_zero_joint_axis() {
    let s = Scratch::new("zeroaxis");
    s.variant(
        "two_finger.urdf",
        "z.urdf",
        "<axis xyz=\"0 0 1\"/>",
        "<axis xyz=\"0 0 0\"/>",
    );
    let p = s.variant(
        "two_finger.toml",
        "h.toml",
        "\"two_finger.urdf\"",
        "\"z.urdf\"",
    );
    run_bad(
        &["hand", &p],
        &["z.urdf", "joint 'a_j1'", "axis (0 0 0) is zero", "non-zero"],
    );
}

#[test]
fn bad_compliance() {
    let s = Scratch::new("compliance");
    let p = s.variant(
        "two_finger.toml",
        "nan.toml",
        "normal = 2.0e-5",
        "normal = nan",
    );
    run_bad(
        &["hand", &p],
        &[
            "nan.toml",
            "finger[0].pad_compliance.normal",
            "NaN",
            "finite and >= 0 m/N",
        ],
    );
    let p = s.variant(
        "two_finger.toml",
        "inf.toml",
        "normal = 3.0e-5",
        "normal = inf",
    );
    run_bad(
        &["hand", &p],
        &["inf.toml", "finger[1].pad_compliance.normal", "inf"],
    );
    let p = s.variant(
        "two_finger.toml",
        "neg.toml",
        "tangential = 1.0e-5",
        "tangential = -1.0e-5",
    );
    run_bad(
        &["hand", &p],
        &[
            "neg.toml",
            "finger[0].pad_compliance.tangential",
            "-0.00001",
            ">= 0",
        ],
    );
    let p = s.variant(
        "two_finger.toml",
        "rad.toml",
        "pad_radius = 0.01",
        "pad_radius = -0.01",
    );
    run_bad(
        &["hand", &p],
        &["rad.toml", "finger[1].pad_radius", ">= 0 m"],
    );
}

#[test]
fn bad_gain() {
    let s = Scratch::new("gain");
    let p = s.variant(
        "two_finger.toml",
        "zero.toml",
        "kp = [3.0, 2.5, 2.0]",
        "kp = [3.0, 0.0, 2.0]",
    );
    run_bad(
        &["hand", &p],
        &["zero.toml", "finger[0].kp[1]", "joint 'a_j2'", "> 0"],
    );
    let p = s.variant(
        "two_finger.toml",
        "neg.toml",
        "kp = [400.0, 4.0]",
        "kp = [400.0, -4.0]",
    );
    run_bad(
        &["hand", &p],
        &["neg.toml", "finger[1].kp[1]", "joint 'b_j1'", "> 0"],
    );
    let p = s.variant(
        "two_finger.toml",
        "nan.toml",
        "kp = [400.0, 4.0]",
        "kp = [nan, 4.0]",
    );
    run_bad(
        &["hand", &p],
        &["nan.toml", "finger[1].kp[0]", "b_slide", "finite"],
    );
    let p = s.variant(
        "two_finger.toml",
        "count.toml",
        "kp = [400.0, 4.0]",
        "kp = [400.0, 4.0, 4.0]",
    );
    run_bad(
        &["hand", &p],
        &[
            "count.toml",
            "finger[1].kp",
            "expected 2 gains",
            "b_slide",
            "got 3",
        ],
    );
}

#[test]
fn bad_mu() {
    let s = Scratch::new("mu");
    let p = s.variant("two_finger.toml", "h.toml", "mu = 0.6", "mu = -0.1");
    run_bad(&["hand", &p], &["h.toml", "finger[1].mu", "-0.1", ">= 0"]);
}

#[test]
fn bad_joint_vector() {
    let path = good_hand();
    let p = path.to_str().unwrap();
    run_bad(
        &["kinematics", p, "--q", "0.1,0.2"],
        &[
            "--q",
            "got 2 values",
            "two_finger.toml",
            "has 5 joints",
            "a_j1, a_j2, a_j3, b_slide, b_j1",
        ],
    );
    run_bad(
        &["kinematics", p, "--q", "0,0,0,0,0,0"],
        &["--q", "got 6 values"],
    );
    run_bad(
        &["kinematics", p, "--q", "0,0,nan,0,0"],
        &["--q[2]", "a_j3", "not finite"],
    );
    run_bad(
        &["kinematics", p, "--q", "0,0,inf,0,0"],
        &["--q[2]", "not finite"],
    );
    run_bad(
        &["kinematics", p, "--q", "0,0,x,0,0"],
        &["--q[2]", "'x' is not a number"],
    );
    run_bad(&["kinematics", p, "--q", ""], &["--q"]);
    run_bad(
        &["kinematics", p, "--q", "a_j1=0.1,0.2"],
        &["--q[1]", "not name=value"],
    );
    run_bad(
        &["kinematics", p, "--q", "a_j9=0.1"],
        &["--q[0]", "no joint variable 'a_j9'", "a_j1, a_j2"],
    );
    run_bad(
        &["kinematics", p, "--q", "a_j1=0.1,a_j1=0.2"],
        &["--q[1]", "given twice"],
    );
}

#[test]
fn bad_tips() {
    let urdf = fixtures().join("two_finger.urdf");
    let u = urdf.to_str().unwrap();
    run_bad(&["kinematics", u], &["--tips", "two_finger.urdf is a URDF"]);
    run_bad(
        &["hand", good_hand().to_str().unwrap(), "--tips", "a_tip"],
        &["--tips", "hand description file"],
    );
    run_bad(
        &["kinematics", u, "--tips", "a_tip,nail"],
        &[
            "--tips[1]",
            "'nail' is not in",
            "two_finger.urdf",
            "a_tip, b_tip",
        ],
    );
    run_bad(
        &["kinematics", u, "--tips", "a_tip@1:2"],
        &["--tips[0]", "expected x:y:z"],
    );
    run_bad(
        &["kinematics", u, "--tips", "a_tip@1:two:3"],
        &[
            "--tips[0]",
            "coordinate 'two' of link 'a_tip' is not a number",
        ],
    );
    run_bad(
        &["kinematics", u, "--tips", "a_tip,a_tip"],
        &["two_finger.urdf", "--tips[1]", "used twice"],
    );
    run_bad(
        &["kinematics", u, "--tips", "palm"],
        &["two_finger.urdf", "--tips[0]", "base link itself"],
    );
}

#[test]
fn bad_usage_exits_2() {
    let o = run(&["kinematics", good_hand().to_str().unwrap(), "--frobnicate"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--frobnicate"));
    let o = run(&["teleport"]);
    assert_eq!(o.status.code(), Some(2));
    let o = run(&[]);
    assert_eq!(o.status.code(), Some(2));
}
