//! Hostile hand files and URDFs (issue 12, classes 1 to 3): structures that are not a
//! tree, files that never end or are too large, deep nesting, a large file with one bad
//! tag, and finite values that overflow on the way to a result.
//!
//! Each case is generated in a scratch folder of its own. Where the command line is what
//! a user meets, the real binary is run and must exit 2 with one `error:` message naming
//! the file and the field, without a panic and without a NaN or infinity on stdout;
//! elsewhere the library is called and its typed error checked the same way.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use graspwell::error::{Error, Source};
use graspwell::hand::{
    FingerSpec, HandData, MAX_XML_DEPTH, Pad, build_hand, forward_kinematics, parse_urdf, read_urdf,
};

/// A scratch folder for one case, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!(
            "graspwell-faults-files-{}-{name}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    fn write(&self, file: &str, text: &str) -> PathBuf {
        let p = self.0.join(file);
        std::fs::write(&p, text).unwrap();
        p
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_graspwell"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("cannot start the graspwell binary")
}

/// Words of `text` that spell a NaN or an infinity as a number.
fn non_finite_words(text: &str) -> Vec<String> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '.'))
        .map(str::to_ascii_lowercase)
        .filter(|w| matches!(w.as_str(), "nan" | "inf" | "infinity"))
        .collect()
}

/// Run `args` in `dir`; expect exit 2, one `error:` message on stderr containing every
/// word of `want`, nothing on stdout, no panic. Returns stderr.
fn refused(dir: &Path, args: &[&str], want: &[&str]) -> String {
    let o = run(dir, args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(2), "graspwell {args:?}: {err}");
    assert!(!err.contains("panicked"), "graspwell {args:?}: {err}");
    assert!(err.starts_with("error: "), "graspwell {args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "graspwell {args:?}: {err}");
    assert!(out.is_empty(), "graspwell {args:?}: stdout {out}");
    for w in want {
        assert!(
            err.contains(w),
            "graspwell {args:?}: stderr lacks {w:?}: {err}"
        );
    }
    err
}

/// Run `args` in `dir`; expect success and finite numbers on stdout. Returns stdout.
fn accepted(dir: &Path, args: &[&str]) -> String {
    let o = run(dir, args);
    let err = String::from_utf8_lossy(&o.stderr);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "graspwell {args:?}: {err}");
    assert!(
        non_finite_words(&out).is_empty(),
        "graspwell {args:?}: {out}"
    );
    out
}

/// A URDF with these links and joints; each joint is (name, type, parent, child, the
/// elements inside it besides parent and child).
fn urdf(links: &[&str], joints: &[(&str, &str, &str, &str, &str)]) -> String {
    let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"hostile\">\n");
    for l in links {
        s += &format!("  <link name=\"{l}\"/>\n");
    }
    for (name, kind, parent, child, extra) in joints {
        s += &format!(
            "  <joint name=\"{name}\" type=\"{kind}\">\n    <parent link=\"{parent}\"/>\n    <child link=\"{child}\"/>\n    {extra}\n  </joint>\n"
        );
    }
    s + "</robot>\n"
}

const REV: &str = r#"<origin xyz="0 0 0.05" rpy="0 0 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="2" velocity="2"/>"#;
const PRIS: &str = r#"<origin xyz="0 0 0.05" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="20" velocity="0.1"/>"#;

/// A good two-joint finger palm -> l1 -> tip, with `j2`'s elements replaceable.
fn finger_urdf(j2: &str) -> String {
    urdf(
        &["palm", "l1", "tip"],
        &[
            ("j1", "revolute", "palm", "l1", REV),
            ("j2", "revolute", "l1", "tip", j2),
        ],
    )
}

/// A hand file for the finger palm -> ... -> `tip` of `urdf_file`, with `tip_offset`.
fn hand_toml(urdf_file: &str, tip: &str, kp: &str, tip_offset: &str) -> String {
    format!(
        "name = \"h\"\nurdf = \"{urdf_file}\"\n\n[[finger]]\nname = \"f\"\nbase = \"palm\"\ntip = \"{tip}\"\n\
         tip_offset = {tip_offset}\npad_radius = 0.008\npad_compliance = {{ normal = 2.0e-5, tangential = 1.0e-5 }}\n\
         kp = {kp}\nmu = 0.8\n"
    )
}

/// Build the one-finger hand palm -> `tip` of the URDF `text` through the library.
fn build(text: &str, tip: &str) -> graspwell::Result<graspwell::hand::HandModel> {
    let path = Path::new("hostile.urdf");
    let robot = parse_urdf(text, path)?;
    let spec = FingerSpec {
        name: "f".into(),
        base_link: "palm".into(),
        tip_link: tip.into(),
        pad: Pad::default(),
    };
    build_hand("h", &robot, &Source::from(path), &[spec], &|i| {
        format!("finger[{i}]")
    })
}

/// The input error of `r`, as (field, message); panics on success or another error.
fn input_error<T: std::fmt::Debug>(r: graspwell::Result<T>) -> (String, String) {
    match r {
        Err(Error::Input {
            origin,
            field,
            message,
        }) => {
            assert_eq!(origin, Source::from(Path::new("hostile.urdf")));
            (field, message)
        }
        other => panic!("expected an input error, got {other:?}"),
    }
}

// ---- Class 1: URDF structure ----------------------------------------------------------

/// A joint whose parent and child are one link used to hang the tip-to-root walk while
/// memory grew; the real binary must refuse it, naming the joint.
#[test]
fn a_joint_from_a_link_to_itself_is_refused_by_the_binary() {
    let s = Scratch::new("self-loop");
    s.write(
        "h.urdf",
        &urdf(
            &["palm", "l1", "tip"],
            &[
                ("j1", "revolute", "palm", "l1", REV),
                ("j2", "revolute", "tip", "tip", REV),
            ],
        ),
    );
    s.write(
        "h.toml",
        &hand_toml("h.urdf", "tip", "[3.0]", "[0.0, 0.0, 0.0]"),
    );
    refused(
        &s.0,
        &["hand", "h.toml"],
        &["h.urdf", "joint 'j2'", "itself"],
    );
    refused(
        &s.0,
        &["kinematics", "h.urdf", "--tips", "tip"],
        &["h.urdf", "joint 'j2'", "itself"],
    );
}

/// A cycle cut off from the root (every link in it has one parent, so the root count
/// alone did not see it) is refused, naming the joints of the cycle.
#[test]
fn a_cycle_detached_from_the_root_is_refused_naming_its_joints() {
    let text = urdf(
        &["palm", "l1", "tip", "c1", "c2", "c3"],
        &[
            ("j1", "revolute", "palm", "l1", REV),
            ("j2", "revolute", "l1", "tip", REV),
            ("k1", "fixed", "c1", "c2", ""),
            ("k2", "fixed", "c2", "c3", ""),
            ("k3", "fixed", "c3", "c1", ""),
        ],
    );
    let (field, msg) = input_error(build(&text, "tip"));
    assert!(field.starts_with("joint 'k"), "{field}: {msg}");
    for w in ["'k1'", "'k2'", "'k3'", "cycle", "root link 'palm'", "tree"] {
        assert!(msg.contains(w), "{w}: {msg}");
    }
    // The fingertip on the cycle itself: the same refusal, not an endless walk.
    let (_, msg) = input_error(build(&text, "c1"));
    assert!(msg.contains("cycle"), "{msg}");
}

/// A cycle through the root leaves no root at all.
#[test]
fn a_cycle_through_every_link_is_refused() {
    let text = urdf(
        &["palm", "l1", "tip"],
        &[
            ("j1", "revolute", "palm", "l1", REV),
            ("j2", "revolute", "l1", "tip", REV),
            ("j3", "fixed", "tip", "palm", ""),
        ],
    );
    let (field, msg) = input_error(build(&text, "tip"));
    assert!(field.starts_with("joint 'j"), "{field}: {msg}");
    for w in [
        "'j1'",
        "'j2'",
        "'j3'",
        "cycle",
        "no link is left without a parent",
    ] {
        assert!(msg.contains(w), "{w}: {msg}");
    }
}

#[test]
fn a_link_with_two_parents_is_refused_naming_both_joints() {
    let text = urdf(
        &["palm", "l1", "tip"],
        &[
            ("j1", "revolute", "palm", "l1", REV),
            ("j2", "revolute", "l1", "tip", REV),
            ("j3", "fixed", "palm", "tip", ""),
        ],
    );
    let (field, msg) = input_error(build(&text, "tip"));
    assert_eq!(field, "joint 'j3'");
    for w in ["'tip'", "two parent joints", "'j2'", "'j3'"] {
        assert!(msg.contains(w), "{w}: {msg}");
    }
}

#[test]
fn several_roots_are_refused_naming_them_and_long_lists_are_cut_short() {
    let mut links = vec!["palm".to_string(), "l1".into(), "tip".into()];
    links.extend((0..50).map(|i| format!("stray{i}")));
    let refs: Vec<&str> = links.iter().map(String::as_str).collect();
    let text = urdf(
        &refs,
        &[
            ("j1", "revolute", "palm", "l1", REV),
            ("j2", "revolute", "l1", "tip", REV),
        ],
    );
    let (field, msg) = input_error(build(&text, "tip"));
    assert_eq!(field, "links");
    for w in ["found 51", "'palm'", "'stray0'", "and 41 more"] {
        assert!(msg.contains(w), "{w}: {msg}");
    }
    assert!(!msg.contains("stray49"), "{msg}");
}

/// 50,000 nested elements overflowed the stack of the recursive XML reader (abort,
/// exit 134); they are refused before it runs, naming the line where the limit is
/// passed.
#[test]
fn fifty_thousand_nested_elements_are_refused_not_a_stack_overflow() {
    let s = Scratch::new("deep");
    let n = 50_000;
    let mut text = String::from("<robot name=\"deep\">\n<link name=\"palm\"/>\n");
    for _ in 0..n {
        text += "<gazebo>\n";
    }
    text += &"</gazebo>".repeat(n);
    text += "\n</robot>\n";
    s.write("deep.urdf", &text);
    s.write(
        "h.toml",
        &hand_toml("deep.urdf", "palm", "[]", "[0.0, 0.0, 0.0]"),
    );
    // <robot> is depth 1 on line 1, the k-th <gazebo> depth k + 1 on line k + 2.
    let line = format!("line {}:", MAX_XML_DEPTH + 2);
    let depth = format!("nested {} elements deep", MAX_XML_DEPTH + 1);
    refused(
        &s.0,
        &["hand", "h.toml"],
        &["deep.urdf", "URDF", &line, &depth],
    );
    refused(
        &s.0,
        &["hand", "deep.urdf", "--tips", "palm"],
        &["deep.urdf", "URDF", &line, &depth],
    );
}

/// Nesting just within the bound still loads: the bound does not refuse real files.
#[test]
fn nesting_at_the_bound_loads() {
    let mut text = String::from("<robot name=\"r\">\n<link name=\"palm\"/>\n");
    let n = MAX_XML_DEPTH - 1; // plus <robot>
    text += &"<gazebo>".repeat(n);
    text += &"</gazebo>".repeat(n);
    text += "\n</robot>\n";
    let robot = parse_urdf(&text, Path::new("hostile.urdf")).unwrap();
    assert_eq!(robot.links.len(), 1);
}

// ---- Class 2: size and time -----------------------------------------------------------

/// A hand file whose `urdf` is /dev/zero read until memory ran out; a directory or a
/// FIFO is refused the same way, by what it is, before it is opened.
#[test]
fn a_urdf_that_is_not_a_regular_file_is_refused_naming_the_hand_files_field() {
    let s = Scratch::new("devices");
    s.write(
        "zero.toml",
        &hand_toml("/dev/zero", "tip", "[3.0]", "[0.0, 0.0, 0.0]"),
    );
    refused(
        &s.0,
        &["hand", "zero.toml"],
        &[
            "zero.toml",
            "urdf:",
            "/dev/zero",
            "character device",
            "not a regular file",
        ],
    );
    std::fs::create_dir(s.0.join("dir.urdf")).unwrap();
    s.write(
        "dir.toml",
        &hand_toml("dir.urdf", "tip", "[3.0]", "[0.0, 0.0, 0.0]"),
    );
    refused(
        &s.0,
        &["hand", "dir.toml"],
        &["dir.toml", "urdf:", "dir.urdf", "a directory"],
    );
    refused(
        &s.0,
        &["hand", "dir.urdf", "--tips", "tip"],
        &["dir.urdf", "a directory"],
    );
    // A FIFO would block the open until a writer came; skipped where mkfifo is absent.
    let fifo = s.0.join("pipe.urdf");
    match Command::new("mkfifo").arg(&fifo).status() {
        Ok(st) if st.success() => {
            s.write(
                "pipe.toml",
                &hand_toml("pipe.urdf", "tip", "[3.0]", "[0.0, 0.0, 0.0]"),
            );
            refused(
                &s.0,
                &["hand", "pipe.toml"],
                &["pipe.toml", "urdf:", "FIFO"],
            );
            refused(&s.0, &["evaluate", "pipe.urdf"], &["pipe.urdf", "FIFO"]);
        }
        _ => eprintln!("SKIPPED the FIFO case: mkfifo is not available"),
    }
}

/// Every reader of the library goes through the cap: hand file, URDF, scenario, task.
#[test]
fn every_file_read_refuses_non_regular_files() {
    let s = Scratch::new("every-reader");
    let dir = s.0.join("d.toml");
    std::fs::create_dir(&dir).unwrap();
    let msgs = [
        graspwell::hand::load_hand(&dir).unwrap_err().to_string(),
        read_urdf(&dir).unwrap_err().to_string(),
        graspwell::io::load_scenario(&dir).unwrap_err().to_string(),
        graspwell::io::load_task(&dir).unwrap_err().to_string(),
    ];
    for m in msgs {
        assert!(
            m.contains("d.toml") && m.contains("is a directory, not a regular file"),
            "{m}"
        );
    }
}

/// A file over the 16 MiB cap is refused with the cap named; one just under it is read
/// (and then parsed: here a URDF padded with a long comment).
#[test]
fn a_urdf_over_the_read_cap_is_refused_and_one_under_it_is_read() {
    let s = Scratch::new("cap");
    let cap = graspwell::fsio::MAX_FILE_BYTES as usize;
    let head = finger_urdf(REV);
    let pad = |n: usize| format!("{head}<!--{}-->\n", " ".repeat(n - head.len() - 8));
    s.write("under.urdf", &pad(cap));
    s.write("over.urdf", &pad(cap + 1));
    assert_eq!(
        std::fs::metadata(s.0.join("under.urdf")).unwrap().len() as usize,
        cap
    );
    refused(
        &s.0,
        &["hand", "over.urdf", "--tips", "tip"],
        &["over.urdf", "larger than 16777216 bytes", "16 MiB"],
    );
    let out = accepted(&s.0, &["hand", "under.urdf", "--tips", "tip"]);
    assert!(out.contains("hand 'hostile'"), "{out}");
}

/// A 5 MB URDF with one malformed tag near its end: the line hint used to rescan the
/// text from the start for every tag (128 s); it is one pass now. The hint must name
/// the right line of the big file.
#[test]
fn the_line_hint_on_a_five_megabyte_urdf_names_the_bad_tag() {
    let mut text =
        String::from("<?xml version=\"1.0\"?>\n<robot name=\"big\">\n  <link name=\"palm\"/>\n");
    let mut lines = 3;
    let mut i = 0;
    while text.len() < 5_000_000 {
        text += &format!(
            "  <link name=\"l{i}\">\n    <visual><origin xyz=\"0 0 0.01\" rpy=\"0 0 0\"/><geometry><box size=\"0.01 0.01 0.01\"/></geometry></visual>\n  </link>\n"
        );
        lines += 3;
        i += 1;
    }
    let bad_line = lines + 1;
    text += "  <link name=\"bad\"><visual><origin xyz=\"0 zero 0\"/></visual></link>\n";
    text += "</robot>\n";
    let msg = match parse_urdf(&text, Path::new("big.urdf")) {
        Err(Error::Input { field, message, .. }) => {
            assert_eq!(field, "URDF");
            message
        }
        other => panic!(
            "expected a malformed-URDF error, got {:?}",
            other.map(|r| r.name)
        ),
    };
    assert!(
        msg.contains(&format!(
            "at line {bad_line}: <origin xyz=\"0 zero 0\">: 'zero' is not a number"
        )),
        "{msg}"
    );
}

// ---- Class 3: finite inputs that overflow ---------------------------------------------

/// Joint origins near 1e308 summed to infinity along the chain.
#[test]
fn a_joint_origin_near_the_largest_double_is_refused() {
    let (field, msg) = input_error(build(
        &finger_urdf(
            r#"<origin xyz="1e308 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="2" velocity="2"/>"#,
        ),
        "tip",
    ));
    assert_eq!(field, "joint 'j2'");
    assert!(
        msg.contains("origin xyz has 1e308 m") && msg.contains("1e3 m"),
        "{msg}"
    );
}

/// A limit of 1e308 rad made the joint range (upper - lower) infinite.
#[test]
fn a_huge_joint_limit_is_refused() {
    let (field, msg) = input_error(build(
        &finger_urdf(
            r#"<origin xyz="0 0 0.05" rpy="0 0 0"/><axis xyz="1 0 0"/><limit lower="-1e308" upper="1e308" effort="2" velocity="2"/>"#,
        ),
        "tip",
    ));
    assert_eq!(field, "joint 'j2'");
    assert!(
        msg.contains("limit [-1e308, 1e308]") && msg.contains("continuous"),
        "{msg}"
    );
}

/// A mimic of a mimic with multipliers 1e200 each: the composed multiplier 1e400 is
/// infinite; refused at the joint where the bound is passed.
#[test]
fn a_mimic_of_a_mimic_with_huge_multipliers_is_refused() {
    let text = urdf(
        &["palm", "l1", "l2", "tip"],
        &[
            ("j1", "revolute", "palm", "l1", REV),
            (
                "j2",
                "revolute",
                "l1",
                "l2",
                &format!(r#"{REV}<mimic joint="j1" multiplier="1e200"/>"#),
            ),
            (
                "j3",
                "revolute",
                "l2",
                "tip",
                &format!(r#"{REV}<mimic joint="j2" multiplier="1e200"/>"#),
            ),
        ],
    );
    // Refused at j2, the first joint on the chain whose multiplier is out of range.
    let (field, msg) = input_error(build(&text, "tip"));
    assert_eq!(field, "joint 'j2'.mimic");
    assert!(msg.contains("composed") && msg.contains("1e200"), "{msg}");
    // Multipliers of 1e4 each are fine alone; composed, 1e8 is out of range at j3.
    let text = text.replace("1e200", "1e4");
    let (field, msg) = input_error(build(&text, "tip"));
    assert_eq!(field, "joint 'j3'.mimic");
    assert!(
        msg.contains("1e8") && msg.contains("from 'j3' to 'j1'"),
        "{msg}"
    );
    // A single multiplier of 1e-320 (subnormal) divides the mimic's limits to infinity.
    let text = urdf(
        &["palm", "l1", "tip"],
        &[
            ("j1", "revolute", "palm", "l1", REV),
            (
                "j2",
                "revolute",
                "l1",
                "tip",
                &format!(r#"{REV}<mimic joint="j1" multiplier="1e-320"/>"#),
            ),
        ],
    );
    let (field, msg) = input_error(build(&text, "tip"));
    assert_eq!(field, "joint 'j2'.mimic");
    assert!(msg.contains("[1e-6, 1e6]"), "{msg}");
}

/// A chain of mimics longer than the bound is refused (resolving it is then bounded
/// work per joint, not a walk the length of the file).
#[test]
fn a_long_chain_of_mimics_is_refused() {
    let n = graspwell::hand::MAX_MIMIC_DEPTH + 2;
    let names: Vec<String> = (0..=n).map(|i| format!("l{i}")).collect();
    let mut links: Vec<&str> = vec!["palm"];
    links.extend(names.iter().map(String::as_str));
    let extras: Vec<String> = (0..=n)
        .map(|i| {
            if i == 0 {
                REV.to_string()
            } else {
                format!(r#"{REV}<mimic joint="j{}"/>"#, i - 1)
            }
        })
        .collect();
    let jnames: Vec<String> = (0..=n).map(|i| format!("j{i}")).collect();
    let joints: Vec<(&str, &str, &str, &str, &str)> = (0..=n)
        .map(|i| {
            (
                jnames[i].as_str(),
                "revolute",
                links[i],
                links[i + 1],
                extras[i].as_str(),
            )
        })
        .collect();
    let (field, msg) = input_error(build(&urdf(&links, &joints), links[n + 1]));
    assert!(field.ends_with(".mimic"), "{field}: {msg}");
    assert!(msg.contains("more than 16 mimics"), "{msg}");
}

/// An axis like (1e300, 1e300, 0) has a norm that overflows: normalising it naively
/// gave a zero axis and a non-unit quaternion. It is the axis (1, 1, 0) / sqrt 2.
#[test]
fn an_axis_whose_norm_overflows_is_the_same_as_its_scaled_copy() {
    let axis = |a: &str| {
        format!(
            r#"<origin xyz="0 0 0.05" rpy="0 0 0"/><axis xyz="{a}"/><limit lower="-1" upper="1" effort="2" velocity="2"/>"#
        )
    };
    let huge = build(&finger_urdf(&axis("1e300 1e300 0")), "tip").unwrap();
    let unit = build(&finger_urdf(&axis("1 1 0")), "tip").unwrap();
    let q = [0.3, -0.7];
    let (mut dh, mut du) = (HandData::new(&huge), HandData::new(&unit));
    forward_kinematics(&huge, &mut dh, &q);
    forward_kinematics(&unit, &mut du, &q);
    let (xh, xu) = (dh.x_wt[0], du.x_wt[0]);
    assert!((xh.rotation.quaternion().norm() - 1.0).abs() <= 1e-15);
    assert!((xh.translation.vector - xu.translation.vector).norm() <= 1e-15);
    assert!(xh.rotation.angle_to(&xu.rotation) <= 1e-15);
}

/// The same through the binary: finite JSON and a unit quaternion.
#[test]
fn kinematics_with_an_overflowing_axis_prints_finite_numbers_and_a_unit_quaternion() {
    let s = Scratch::new("axis-cli");
    s.write(
        "h.urdf",
        &finger_urdf(
            r#"<origin xyz="0 0 0.05" rpy="0 0 0"/><axis xyz="1e300 1e300 0"/><limit lower="-1" upper="1" effort="2" velocity="2"/>"#,
        ),
    );
    let out = accepted(
        &s.0,
        &[
            "kinematics",
            "h.urdf",
            "--tips",
            "tip",
            "--q",
            "0.3,-0.7",
            "--json",
        ],
    );
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let qt: Vec<f64> = v["fingers"][0]["x_wt"]["quaternion_wxyz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let n: f64 = qt.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!((n - 1.0).abs() <= 1e-15, "{qt:?}");
}

/// A tip offset of 1e300 m, in the hand file or in --tips, is refused by name.
#[test]
fn a_huge_tip_offset_is_refused() {
    let s = Scratch::new("tip-offset");
    s.write("h.urdf", &finger_urdf(REV));
    s.write(
        "h.toml",
        &hand_toml("h.urdf", "tip", "[3.0, 3.0]", "[0.0, 1e300, 0.0]"),
    );
    refused(
        &s.0,
        &["hand", "h.toml"],
        &["h.toml", "finger[0].tip_offset[1]", "1e300 m", "1e3 m"],
    );
    refused(
        &s.0,
        &["kinematics", "h.urdf", "--tips", "tip@0:0:-1e300"],
        &["command line", "--tips[0]", "1e300 m", "1e3 m"],
    );
}

/// Prismatic q near 1e308 moved the tip to infinity (computed anyway, as an out-of-limit
/// value is): refused by name now, while an out-of-limit value within the bound still
/// computes with a warning.
#[test]
fn a_prismatic_joint_value_near_the_largest_double_is_refused() {
    let s = Scratch::new("prismatic-q");
    s.write(
        "h.urdf",
        &urdf(
            &["palm", "car", "tip"],
            &[
                ("slide", "prismatic", "palm", "car", PRIS),
                ("j1", "revolute", "car", "tip", REV),
            ],
        ),
    );
    refused(
        &s.0,
        &[
            "kinematics",
            "h.urdf",
            "--tips",
            "tip",
            "--q",
            "slide=1e308",
        ],
        &["command line", "--q[0]", "slide", "1e308", "1e3 m"],
    );
    let o = run(
        &s.0,
        &[
            "kinematics",
            "h.urdf",
            "--tips",
            "tip",
            "--q",
            "slide=2.5",
            "--json",
        ],
    );
    assert!(o.status.success());
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(non_finite_words(&out).is_empty(), "{out}");
    assert!(String::from_utf8_lossy(&o.stderr).contains("warning: --q: joint 'slide' value 2.5"));
}

/// A task's `required` of 1e-320 (subnormal) overflowed the margin to infinity.
#[test]
fn a_subnormal_required_is_refused_naming_the_field() {
    let s = Scratch::new("required");
    let p = s.write(
        "task.toml",
        "[[direction]]\nforce = [0.0, 0.0, -1.0]\nrequired = 1e-320\n",
    );
    let m = graspwell::io::load_task(&p).unwrap_err().to_string();
    assert!(
        m.contains("task.toml") && m.contains("direction[0].required") && m.contains("1e-12"),
        "{m}"
    );
}

// ---- Small things ---------------------------------------------------------------------

/// A prismatic joint's gain is in N/m, in the table and in the JSON, per joint.
#[test]
fn hand_prints_the_unit_of_each_joints_gain() {
    let fixtures = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).join("tests/fixtures/cli");
    let out = accepted(&fixtures, &["hand", "two_finger.toml"]);
    let slide = out
        .lines()
        .find(|l| l.contains("b_slide") && l.contains("kp"))
        .unwrap();
    assert!(
        slide.contains("kp 400 N/m") && !slide.contains("rad"),
        "{slide}"
    );
    let j1 = out
        .lines()
        .find(|l| l.contains("b_j1") && l.contains("kp"))
        .unwrap();
    assert!(j1.contains("kp 4 N m/rad"), "{j1}");
    let v: serde_json::Value =
        serde_json::from_str(&accepted(&fixtures, &["hand", "two_finger.toml", "--json"])).unwrap();
    for j in v["joints"].as_array().unwrap() {
        let prismatic = j["kind"] == "prismatic";
        assert_eq!(
            j["kp_unit"],
            if prismatic { "N/m" } else { "N m/rad" },
            "{j}"
        );
        assert_eq!(j["unit"], if prismatic { "m" } else { "rad" }, "{j}");
        assert_eq!(j["effort_unit"], if prismatic { "N" } else { "N m" }, "{j}");
    }
    assert_eq!(v["joints"][3]["name"], "b_slide");
    assert_eq!(v["joints"][3]["kp_unit"], "N/m");
}

/// `graspwell hand X.urdf` without --tips lists the leaf links with their chains.
#[test]
fn a_bare_urdf_without_tips_lists_the_candidate_tips() {
    let fixtures = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).join("tests/fixtures/cli");
    refused(
        &fixtures,
        &["hand", "two_finger.urdf"],
        &[
            "command line",
            "--tips",
            "candidate tip links (the leaf links): a_tip, b_tip;",
            "their chains from the root 'palm': palm > mount_a > a_base > a_prox > a_dist > a_tip; palm > b_carriage > b_prox > b_tip",
        ],
    );
    // And for a tip that is not there, the same list.
    refused(
        &fixtures,
        &["hand", "two_finger.urdf", "--tips", "a_tipp"],
        &[
            "--tips[0]",
            "'a_tipp'",
            "a_tip, b_tip;",
            "palm > mount_a > a_base",
        ],
    );
    // A long chain is cut short, and so is a long list of leaves.
    let s = Scratch::new("many-leaves");
    let names: Vec<String> = (0..30).map(|i| format!("c{i}")).collect();
    let mut links: Vec<&str> = vec!["palm"];
    links.extend(names.iter().map(String::as_str));
    let jn: Vec<String> = (0..30).map(|i| format!("k{i}")).collect();
    // c0 .. c9 in a chain below the palm; c10 .. c29 leaves on the palm.
    let joints: Vec<(&str, &str, &str, &str, &str)> = (0..30)
        .map(|i| {
            let parent = if (1..10).contains(&i) {
                links[i]
            } else {
                "palm"
            };
            (jn[i].as_str(), "fixed", parent, links[i + 1], "")
        })
        .collect();
    s.write("many.urdf", &urdf(&links, &joints));
    let err = refused(&s.0, &["hand", "many.urdf"], &["--tips", "and 1 more;"]);
    assert!(
        err.contains("palm > c0 > ... > c7 > c8 > c9 (11 links)"),
        "{err}"
    );
    assert!(!err.contains("c29"), "{err}");
}

/// A TOML error on a 100 kB line quotes an excerpt around the error, not the line: a
/// 16 MiB file on one line must not become a 16 MiB message.
#[test]
fn a_toml_error_on_a_huge_line_quotes_an_excerpt() {
    let s = Scratch::new("toml-line");
    let n = 50_000;
    s.write(
        "deep.toml",
        &format!("name = {}{}\n", "[".repeat(n), "]".repeat(n)),
    );
    let err = refused(
        &s.0,
        &["hand", "deep.toml"],
        &["deep.toml", "line 1", "...`"],
    );
    assert!(err.len() < 400, "{} bytes: {err}", err.len());
    // A short line is quoted whole, as before.
    s.write("short.toml", "name = \"h\"\nurdf = 3\n");
    refused(
        &s.0,
        &["hand", "short.toml"],
        &["short.toml", "line 2: `urdf = 3`"],
    );
}

/// A hand at every bound at once (origins of 1000 m, prismatic strokes of +-1000 m,
/// a mimic chain whose multiplier composes to 1e6, joint values of 1000): the bounds
/// are what keeps the kinematics finite, so at the bounds every printed number is
/// finite and every quaternion a unit one.
#[test]
fn a_hand_at_every_bound_has_finite_kinematics() {
    let s = Scratch::new("at-bounds");
    let far = r#"<origin xyz="1000 -1000 1000" rpy="1000 -1000 3"/><axis xyz="1e300 -1e300 1e300"/><limit lower="-1000" upper="1000" effort="1e300" velocity="1e300"/>"#;
    let n = 30;
    let names: Vec<String> = (0..n).map(|i| format!("l{i}")).collect();
    let mut links: Vec<&str> = vec!["palm"];
    links.extend(names.iter().map(String::as_str));
    let jn: Vec<String> = (0..n).map(|i| format!("j{i}")).collect();
    // Every third joint a mimic of the one before, itself a mimic every sixth: the
    // composed multiplier reaches 1e3 * 1e3 = 1e6.
    let extras: Vec<String> = (0..n)
        .map(|i| match i % 3 {
            2 => format!(
                r#"{far}<mimic joint="j{}" multiplier="1e3" offset="0.5"/>"#,
                i - 1
            ),
            1 if i % 6 == 1 && i > 1 => {
                format!(
                    r#"{far}<mimic joint="j{}" multiplier="-1e3" offset="0.5"/>"#,
                    i - 1
                )
            }
            _ => far.to_string(),
        })
        .collect();
    let joints: Vec<(&str, &str, &str, &str, &str)> = (0..n)
        .map(|i| {
            let kind = if i % 2 == 0 { "prismatic" } else { "revolute" };
            (
                jn[i].as_str(),
                kind,
                links[i],
                links[i + 1],
                extras[i].as_str(),
            )
        })
        .collect();
    // Mimics must be of their source's kind: make each mimic and its source prismatic.
    let joints: Vec<(&str, &str, &str, &str, &str)> = joints
        .into_iter()
        .map(|(name, _, p, c, e)| (name, "prismatic", p, c, e))
        .collect();
    s.write("h.urdf", &urdf(&links, &joints));
    let tip = links[n];
    let hand = accepted(
        &s.0,
        &[
            "hand",
            "h.urdf",
            "--tips",
            &format!("{tip}@1000:-1000:1000"),
            "--json",
        ],
    );
    let v: serde_json::Value = serde_json::from_str(&hand).unwrap();
    let order: Vec<String> = v["joint_order"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap().to_string())
        .collect();
    assert!(order.len() < n, "the mimics are not variables");
    let q: Vec<String> = order.iter().map(|j| format!("{j}=1000")).collect();
    let out = accepted(
        &s.0,
        &[
            "kinematics",
            "h.urdf",
            "--tips",
            &format!("{tip}@1000:-1000:1000"),
            "--q",
            &q.join(","),
            "--json",
        ],
    );
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let f = &v["fingers"][0];
    let all = |x: &serde_json::Value| -> Vec<f64> {
        fn walk(x: &serde_json::Value, out: &mut Vec<f64>) {
            match x {
                serde_json::Value::Array(a) => a.iter().for_each(|y| walk(y, out)),
                serde_json::Value::Object(o) => o.values().for_each(|y| walk(y, out)),
                serde_json::Value::Number(n) => out.push(n.as_f64().unwrap()),
                serde_json::Value::Null => out.push(f64::NAN),
                _ => {}
            }
        }
        let mut out = Vec::new();
        walk(x, &mut out);
        out
    };
    let numbers = all(f);
    assert!(numbers.len() > 3 * order.len(), "{f}");
    assert!(numbers.iter().all(|x| x.is_finite()), "{f}");
    // The prismatic travel alone is at least 1000 m along unit axes: far, but finite.
    let p: Vec<f64> = all(&f["p_wpad"]);
    assert!(p.iter().map(|x| x * x).sum::<f64>().sqrt() > 1e3, "{p:?}");
    let qt = all(&f["x_wt"]["quaternion_wxyz"]);
    let norm = qt.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!((norm - 1.0).abs() <= 1e-12, "{qt:?}");
}

/// More fingers than a hand has are refused, in the hand file and in --tips.
#[test]
fn too_many_fingers_are_refused() {
    let s = Scratch::new("fingers");
    s.write("h.urdf", &finger_urdf(REV));
    let n = graspwell::hand::MAX_FINGERS + 1;
    let mut toml = String::from("name = \"h\"\nurdf = \"h.urdf\"\n");
    for i in 0..n {
        toml += &format!(
            "\n[[finger]]\nname = \"f{i}\"\nbase = \"palm\"\ntip = \"tip\"\ntip_offset = [0.0, 0.0, 0.0]\n\
             pad_radius = 0.008\npad_compliance = {{ normal = 2.0e-5, tangential = 1.0e-5 }}\nkp = [3.0, 3.0]\nmu = 0.8\n"
        );
    }
    s.write("h.toml", &toml);
    refused(
        &s.0,
        &["hand", "h.toml"],
        &["h.toml", "finger:", "65 [[finger]] entries", "at most 64"],
    );
    let tips = vec!["tip"; n].join(",");
    refused(
        &s.0,
        &["hand", "h.urdf", "--tips", &tips],
        &["--tips[64]", "at most 64 fingers"],
    );
}

/// A finger of 5,000 joints: loaded, printed and its kinematics computed, with the joint
/// order and every number intact (no recursion along the chain, no list cut short
/// where the user asked for all of it).
#[test]
fn a_chain_of_five_thousand_joints_loads_and_prints() {
    let s = Scratch::new("long-chain");
    let n = 5000;
    let names: Vec<String> = (0..n).map(|i| format!("l{i}")).collect();
    let mut links: Vec<&str> = vec!["palm"];
    links.extend(names.iter().map(String::as_str));
    let jn: Vec<String> = (0..n).map(|i| format!("j{i}")).collect();
    let joints: Vec<(&str, &str, &str, &str, &str)> = (0..n)
        .map(|i| (jn[i].as_str(), "revolute", links[i], links[i + 1], REV))
        .collect();
    s.write("h.urdf", &urdf(&links, &joints));
    let tips = format!("--tips={}", links[n]);
    let out = accepted(&s.0, &["hand", "h.urdf", &tips, "--json"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["n_q"], n);
    assert_eq!(v["joint_order"][n - 1], format!("j{}", n - 1));
    let out = accepted(&s.0, &["kinematics", "h.urdf", &tips]);
    assert!(
        out.contains(&format!("q[{}] j{}", n - 1, n - 1)),
        "the joint order is printed whole"
    );
    // With every joint at 0 the chain is straight up: 5,000 origins of 0.05 m.
    let q = vec!["0"; n].join(",");
    let out = accepted(&s.0, &["kinematics", "h.urdf", &tips, "--q", &q, "--json"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let z = v["fingers"][0]["x_wt"]["translation"][2].as_f64().unwrap();
    assert!((z - 0.05 * n as f64).abs() <= 1e-9, "{z}");
    // A wrong count names the count and cuts the joint list short.
    let err = refused(
        &s.0,
        &["kinematics", "h.urdf", &tips, "--q", "0,0"],
        &["--q", "got 2 values", "5000 joints", "and 4950 more"],
    );
    assert!(err.len() < 2000, "{} bytes", err.len());
}
