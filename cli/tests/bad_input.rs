//! Every kind of bad input, one table (issue 5, item 1): the hand file, the URDF it
//! names, the scenario (its object shape and mesh file too), its `[search]` space, the task
//! and the command line.
//!
//! Each row is a case: edits of the bundled files (examples/*.toml, robots/*), copied
//! into a scratch folder of its own, the arguments of the real `graspwell` binary run
//! there, the exit code expected (2 for bad input), the file and the field the message
//! must name, and more words it must contain (what is wrong). Every case also checks
//! that nothing panicked, that stderr is one `error:` message, and that stdout carries
//! no NaN or infinity. The unedited files are run first by every command used below
//! and must succeed, so that each case fails for its own edit only.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// One change to the scratch copy of the bundled files.
#[derive(Clone, Copy)]
enum Edit {
    /// In `file`, replace the first occurrence of `old` (which must occur) by `new`.
    Replace(&'static str, &'static str, &'static str),
    /// Write `file` with this text.
    Write(&'static str, &'static str),
    /// Delete `file`.
    Remove(&'static str),
    /// Cut `file` off where `marker` (which must occur) starts.
    Cut(&'static str, &'static str),
    /// Make `file` this many bytes long without writing them (a sparse file: a file
    /// over a size cap costs the test nothing).
    Grow(&'static str, u64),
}

use Edit::{Cut, Grow, Remove, Replace, Write};

struct Case {
    name: &'static str,
    edits: &'static [Edit],
    args: &'static [&'static str],
    code: i32,
    /// The file (or `command line`) the message must name.
    file: &'static str,
    /// The field the message must name.
    field: &'static str,
    /// More words the message must contain: what is wrong, what is expected.
    also: &'static [&'static str],
}

const HAND: &str = "robots/paper_hand.toml";
const URDF: &str = "robots/paper_hand.urdf";
const T1: &str = "examples/paper_table1.toml";
const PLAN: &str = "examples/paper_plan.toml";
const TASK: &str = "examples/paper_task.toml";
const MOVE: &str = "examples/pick_and_place_task.toml";
const CL: &str = "command line";
const BOX: &str = "examples/box_plan.toml";
const BOTTLE: &str = "examples/bottle_plan.toml";
const STL: &str = "examples/meshes/bottle.stl";
const SHAPE_TASK: &str = "examples/shape_task.toml";
const POSE: &str = "examples/box_pose_plan.toml";

const HAND_CMD: &[&str] = &["hand", HAND];
const EVAL: &[&str] = &["evaluate", T1];
/// `plan FILE --task TASK` with four candidates on one thread: enough to reach every
/// check of the files, fast.
macro_rules! plan_cmd {
    ($file:expr, $task:expr) => {
        &[
            "plan",
            $file,
            "--task",
            $task,
            "--budget",
            "4",
            "--threads",
            "1",
        ]
    };
}
const PLAN_CMD: &[&str] = plan_cmd!(PLAN, TASK);
const BOX_CMD: &[&str] = plan_cmd!(BOX, SHAPE_TASK);
const BOTTLE_CMD: &[&str] = plan_cmd!(BOTTLE, SHAPE_TASK);
const POSE_CMD: &[&str] = plan_cmd!(POSE, SHAPE_TASK);
const SQUEEZE_MOVE: &[&str] = &["optimize-squeeze", T1, "--task", MOVE];
const SWEEP: &[&str] = &[
    "sweep", T1, "--param", "lambda", "--from", "10", "--to", "30", "--steps", "3",
];

/// f1's joint lines and its abduction joint's limit, in robots/paper_hand.urdf.
const F1_J1: &str = r#"<joint name="f1_j1" type="revolute">"#;
const F1_J1_LIMIT: &str = r#"<limit lower="-0.5" upper="0.5" effort="5.0" velocity="3.0"/>"#;
const F1_J1_AXIS: &str = r#"<axis xyz="0.0 1.0 0.0"/>"#;
const AXIAL: &str = "force = [-1.0, 0.0, 0.0]";

#[rustfmt::skip]
const CASES: &[Case] = &[
    // ------------------------------------------------------------ hand file (TOML)
    Case { name: "hand_mu_nan", edits: &[Replace(HAND, "mu = 0.5", "mu = nan")], args: HAND_CMD, code: 2,
        file: HAND, field: "finger[0].mu", also: &["finite", ">= 0"] },
    Case { name: "hand_mu_negative", edits: &[Replace(HAND, "mu = 0.5", "mu = -0.5")], args: HAND_CMD, code: 2,
        file: HAND, field: "finger[0].mu", also: &["-0.5", ">= 0"] },
    Case { name: "hand_kp_zero", edits: &[Replace(HAND, "kp = [150.0, 150.0, 150.0]", "kp = [150.0, 0.0, 150.0]")],
        args: HAND_CMD, code: 2, file: HAND, field: "finger[0].kp[1]", also: &["f1_j2", "> 0"] },
    Case { name: "hand_kp_inf", edits: &[Replace(HAND, "kp = [150.0, 150.0, 150.0]", "kp = [inf, 150.0, 150.0]")],
        args: HAND_CMD, code: 2, file: HAND, field: "finger[0].kp[0]", also: &["finite"] },
    Case { name: "hand_kp_wrong_length", edits: &[Replace(HAND, "kp = [150.0, 150.0, 150.0]", "kp = [150.0, 150.0]")],
        args: HAND_CMD, code: 2, file: HAND, field: "finger[0].kp", also: &["expected 3 gains", "got 2"] },
    Case { name: "hand_pad_compliance_negative",
        edits: &[Replace(HAND, "normal = 1.0e-5", "normal = -1.0e-5")], args: HAND_CMD, code: 2,
        file: HAND, field: "finger[0].pad_compliance.normal", also: &[">= 0", "m/N"] },
    Case { name: "hand_pad_compliance_nan",
        edits: &[Replace(HAND, "tangential = 1.5e-5", "tangential = nan")], args: HAND_CMD, code: 2,
        file: HAND, field: "finger[0].pad_compliance.tangential", also: &["finite"] },
    Case { name: "hand_pad_radius_inf", edits: &[Replace(HAND, "pad_radius = 0.008", "pad_radius = inf")],
        args: HAND_CMD, code: 2, file: HAND, field: "finger[0].pad_radius", also: &["finite"] },
    Case { name: "hand_tip_offset_wrong_length",
        edits: &[Replace(HAND, "tip_offset = [0.0, 0.0, 0.045]", "tip_offset = [0.0, 0.045]")], args: HAND_CMD,
        code: 2, file: HAND, field: "tip_offset", also: &["line ", "finger[0]", "length 3"] },
    Case { name: "hand_tip_offset_nan",
        edits: &[Replace(HAND, "tip_offset = [0.0, 0.0, 0.045]", "tip_offset = [0.0, 0.0, nan]")], args: HAND_CMD,
        code: 2, file: HAND, field: "finger[0].tip_offset[2]", also: &["finite"] },
    Case { name: "hand_unknown_tip_link", edits: &[Replace(HAND, "tip = \"f1_distal\"", "tip = \"f1_distl\"")],
        args: HAND_CMD, code: 2, file: HAND, field: "finger[0].tip", also: &["f1_distl", "not in the URDF", URDF] },
    Case { name: "hand_base_not_fixed", edits: &[Replace(HAND, "base = \"palm\"", "base = \"f1_knuckle\"")],
        args: HAND_CMD, code: 2, file: HAND, field: "finger[0].base", also: &["f1_j1", "not fixed"] },
    Case { name: "hand_duplicate_finger_name", edits: &[Replace(HAND, "name = \"f2\"", "name = \"f1\"")],
        args: HAND_CMD, code: 2, file: HAND, field: "finger[1].name", also: &["'f1'", "used twice", "finger[0]"] },
    Case { name: "hand_empty_name", edits: &[Replace(HAND, "name = \"paper_hand\"", "name = \"\"")],
        args: HAND_CMD, code: 2, file: HAND, field: "name", also: &["empty"] },
    Case { name: "hand_unknown_field", edits: &[Replace(HAND, "mu = 0.5", "mu = 0.5\nfriction = 0.5")],
        args: HAND_CMD, code: 2, file: HAND, field: "friction", also: &["unknown field", "finger[0]", "line "] },
    Case { name: "hand_missing_field", edits: &[Replace(HAND, "pad_radius = 0.008\n", "")], args: HAND_CMD,
        code: 2, file: HAND, field: "pad_radius", also: &["missing field"] },
    Case { name: "hand_malformed_toml", edits: &[Replace(HAND, "name = \"paper_hand\"", "name = \"paper_hand")],
        args: HAND_CMD, code: 2, file: HAND, field: "line ", also: &["name = \"paper_hand"] },
    Case { name: "hand_no_fingers", edits: &[Write(HAND, "name = \"h\"\nurdf = \"paper_hand.urdf\"\nfinger = []\n")],
        args: HAND_CMD, code: 2, file: HAND, field: "finger", also: &["no [[finger]]"] },
    Case { name: "hand_missing_urdf", edits: &[Remove(URDF)], args: HAND_CMD, code: 2,
        file: HAND, field: "urdf", also: &["cannot read URDF", URDF] },
    Case { name: "hand_missing_file", edits: &[Remove(HAND)], args: HAND_CMD, code: 2,
        file: HAND, field: "cannot read file", also: &[] },
    // ------------------------------------------------------------ shapes (issue 9)
    Case { name: "shape_unknown", edits: &[Replace(BOX, "shape = \"box\"", "shape = \"boxx\"")], args: BOX_CMD,
        code: 2, file: BOX, field: "object.shape", also: &["unknown shape 'boxx'", "cylinder", "mesh"] },
    Case { name: "shape_size_zero", edits: &[Replace(BOX, "size = [0.12, 0.0368, 0.03]", "size = [0.12, 0.0, 0.03]")],
        args: BOX_CMD, code: 2, file: BOX, field: "object.size[1]", also: &["0 m", "> 0"] },
    Case { name: "shape_size_negative",
        edits: &[Replace(BOX, "size = [0.12, 0.0368, 0.03]", "size = [0.12, -0.0368, 0.03]")],
        args: BOX_CMD, code: 2, file: BOX, field: "object.size[1]", also: &["-0.0368 m", "> 0"] },
    Case { name: "shape_contact_outside_the_face", edits: &[Replace(BOX, "uv = [-0.0078, 0.0]", "uv = [0.5, 0.0]")],
        args: BOX_CMD, code: 2, file: BOX, field: "contact[0]", also: &["u = 0.5", "outside", "[-0.015, 0.015]"] },
    Case { name: "shape_region_outside_the_face", edits: &[Replace(BOX, "u = [-0.012, 0.0]", "u = [0.2, 0.3]")],
        args: BOX_CMD, code: 2, file: BOX, field: "search.contact[0].region[0]",
        also: &["[0.2, 0.3]", "outside", "[-0.015, 0.015]"] },
    Case { name: "shape_region_unknown_face", edits: &[Replace(BOX, "face = \"+y\", u", "face = \"+w\", u")],
        args: BOX_CMD, code: 2, file: BOX, field: "search.contact[0].region[0]", also: &["\"+w\"", "\"-z\""] },
    Case { name: "mesh_missing", edits: &[Remove(STL)], args: BOTTLE_CMD, code: 2,
        file: BOTTLE, field: "object.file", also: &[STL, "No such file"] },
    Case { name: "mesh_empty", edits: &[Write(STL, "")], args: BOTTLE_CMD, code: 2,
        file: BOTTLE, field: "object.file", also: &[STL, "empty"] },
    Case { name: "mesh_not_a_mesh", edits: &[Write(STL, "hello world, no mesh\n")], args: BOTTLE_CMD, code: 2,
        file: BOTTLE, field: "object.file", also: &[STL, "not a readable STL mesh"] },
    Case { name: "mesh_no_triangles", edits: &[Write(STL, "solid x\nendsolid x\n")], args: BOTTLE_CMD, code: 2,
        file: BOTTLE, field: "object.file", also: &[STL, "no triangles"] },
    Case { name: "mesh_over_the_size_cap", edits: &[Grow(STL, 70 << 20)], args: BOTTLE_CMD, code: 2,
        file: BOTTLE, field: "object.file", also: &[STL, "larger than the cap", "64 MiB"] },
    Case { name: "mesh_region_with_no_surface",
        edits: &[Replace(BOTTLE, "centre = [0.01363, 0.03224, 0.075]", "centre = [0.5, 0.5, 0.5]")],
        args: BOTTLE_CMD, code: 2, file: BOTTLE, field: "search.contact[0].region[0]", also: &["no surface"] },
    // ------------------------------------------------------------ object-pose search
    Case { name: "pose_range_reversed", edits: &[Replace(POSE, "x = [-0.005, 0.005]", "x = [0.005, -0.005]")],
        args: POSE_CMD, code: 2, file: POSE, field: "search.object_pose.x", also: &["empty", "0.005 m > max = -0.005 m"] },
    Case { name: "pose_range_not_finite", edits: &[Replace(POSE, "z = [0.065, 0.075]", "z = [0.065, nan]")],
        args: POSE_CMD, code: 2, file: POSE, field: "search.object_pose.z", also: &["must be finite"] },
    Case { name: "pose_rotation_beyond_pi", edits: &[Replace(POSE, "rz = [-0.1, 0.1]", "rz = [-4.0, 0.1]")],
        args: POSE_CMD, code: 2, file: POSE, field: "search.object_pose.rz", also: &["[-pi, pi]", "rad"] },
    Case { name: "pose_unknown_coordinate", edits: &[Replace(POSE, "rz = [-0.1, 0.1]", "roll = [-0.1, 0.1]")],
        args: POSE_CMD, code: 2, file: POSE, field: "search.object_pose.roll", also: &["unknown field", "rx, ry, rz"] },
    Case { name: "pose_range_not_a_pair", edits: &[Replace(POSE, "x = [-0.005, 0.005]", "x = [0.005]")],
        args: POSE_CMD, code: 2, file: POSE, field: "search.object_pose.x", also: &["not a range [min, max]"] },
    Case { name: "pose_range_of_text", edits: &[Replace(POSE, "x = [-0.005, 0.005]", "x = \"wide\"")],
        args: POSE_CMD, code: 2, file: POSE, field: "search.object_pose.x", also: &["not a range [min, max]"] },
    // ------------------------------------------------------------ URDF
    Case { name: "urdf_malformed_xml", edits: &[Replace(URDF, F1_J1, r#"<joint name="f1_j1" type="revolute""#)],
        args: HAND_CMD, code: 2, file: URDF, field: "URDF", also: &["malformed URDF", "line 38"] },
    Case { name: "urdf_limit_inverted",
        edits: &[Replace(URDF, F1_J1_LIMIT, r#"<limit lower="0.5" upper="-0.5" effort="5.0" velocity="3.0"/>"#)],
        args: HAND_CMD, code: 2, file: URDF, field: "joint 'f1_j1'", also: &["lower 0.5 > upper -0.5"] },
    Case { name: "urdf_limit_nan",
        edits: &[Replace(URDF, F1_J1_LIMIT, r#"<limit lower="nan" upper="0.5" effort="5.0" velocity="3.0"/>"#)],
        args: HAND_CMD, code: 2, file: URDF, field: "joint 'f1_j1'", also: &["not a number"] },
    Case { name: "urdf_limit_infinite",
        edits: &[Replace(URDF, F1_J1_LIMIT, r#"<limit lower="-inf" upper="0.5" effort="5.0" velocity="3.0"/>"#)],
        args: HAND_CMD, code: 2, file: URDF, field: "joint 'f1_j1'", also: &["finite", "continuous"] },
    Case { name: "urdf_limit_missing", edits: &[Replace(URDF, F1_J1_LIMIT, "")], args: HAND_CMD, code: 2,
        file: URDF, field: "joint 'f1_j1'", also: &["no <limit>"] },
    Case { name: "urdf_effort_negative",
        edits: &[Replace(URDF, F1_J1_LIMIT, r#"<limit lower="-0.5" upper="0.5" effort="-5.0" velocity="3.0"/>"#)],
        args: HAND_CMD, code: 2, file: URDF, field: "joint 'f1_j1'", also: &["effort -5", "negative"] },
    Case { name: "urdf_velocity_nan",
        edits: &[Replace(URDF, F1_J1_LIMIT, r#"<limit lower="-0.5" upper="0.5" effort="5.0" velocity="nan"/>"#)],
        args: HAND_CMD, code: 2, file: URDF, field: "joint 'f1_j1'", also: &["velocity"] },
    Case { name: "urdf_axis_zero", edits: &[Replace(URDF, F1_J1_AXIS, r#"<axis xyz="0.0 0.0 0.0"/>"#)],
        args: HAND_CMD, code: 2, file: URDF, field: "joint 'f1_j1'", also: &["axis", "zero"] },
    Case { name: "urdf_axis_wrong_length", edits: &[Replace(URDF, F1_J1_AXIS, r#"<axis xyz="0.0 1.0"/>"#)],
        args: HAND_CMD, code: 2, file: URDF, field: "URDF", also: &["expected 3 found 2"] },
    Case { name: "urdf_origin_inf",
        edits: &[Replace(URDF, r#"<origin xyz="0.0 0.065 0.015""#, r#"<origin xyz="0.0 inf 0.015""#)],
        args: HAND_CMD, code: 2, file: URDF, field: "joint 'f1_j1'", also: &["origin", "non-finite"] },
    Case { name: "urdf_unknown_joint_type", edits: &[Replace(URDF, F1_J1, r#"<joint name="f1_j1" type="hinge">"#)],
        args: HAND_CMD, code: 2, file: URDF, field: "URDF", also: &["unknown variant `hinge`", "revolute"] },
    Case { name: "urdf_floating_joint", edits: &[Replace(URDF, F1_J1, r#"<joint name="f1_j1" type="floating">"#)],
        args: HAND_CMD, code: 2, file: URDF, field: "joint 'f1_j1'", also: &["Floating", "not supported"] },
    Case { name: "urdf_mimic_unknown_joint",
        edits: &[Replace(URDF, F1_J1_LIMIT, r#"<limit lower="-0.5" upper="0.5" effort="5.0" velocity="3.0"/><mimic joint="f9_j1"/>"#)],
        args: HAND_CMD, code: 2, file: URDF, field: "joint 'f1_j1'.mimic", also: &["f9_j1", "does not exist"] },
    Case { name: "urdf_mimic_zero_multiplier",
        edits: &[Replace(URDF, F1_J1_LIMIT, r#"<limit lower="-0.5" upper="0.5" effort="5.0" velocity="3.0"/><mimic joint="f1_j2" multiplier="0"/>"#)],
        args: HAND_CMD, code: 2, file: URDF, field: "joint 'f1_j1'", also: &["multiplier 0"] },
    Case { name: "urdf_unknown_parent_link",
        edits: &[Replace(URDF, r#"<parent link="f1_knuckle"/>"#, r#"<parent link="f1_knukle"/>"#)],
        args: HAND_CMD, code: 2, file: URDF, field: "joint 'f1_j2'", also: &["f1_knukle", "does not exist"] },
    // ------------------------------------------------------------ scenario
    Case { name: "scn_lambda_zero", edits: &[Replace(T1, "lambda = 20.0", "lambda = 0.0")], args: EVAL, code: 2,
        file: T1, field: "squeeze.lambda", also: &["> 0"] },
    Case { name: "scn_lambda_nan", edits: &[Replace(T1, "lambda = 20.0", "lambda = nan")], args: EVAL, code: 2,
        file: T1, field: "squeeze.lambda", also: &["finite"] },
    Case { name: "scn_lambda_huge", edits: &[Replace(T1, "lambda = 20.0", "lambda = 1e300")], args: EVAL, code: 2,
        file: T1, field: "squeeze.lambda", also: &["deforms the object without bound"] },
    Case { name: "scn_young_modulus_negative",
        edits: &[Replace(T1, "young_modulus = [15.0e9, 69.0e9]", "young_modulus = [-15.0e9, 69.0e9]")], args: EVAL,
        code: 2, file: T1, field: "object.young_modulus[0]", also: &["Pa", "> 0"] },
    Case { name: "scn_young_modulus_inf",
        edits: &[Replace(T1, "young_modulus = [15.0e9, 69.0e9]", "young_modulus = [15.0e9, inf]")], args: EVAL,
        code: 2, file: T1, field: "object.young_modulus[1]", also: &["finite"] },
    Case { name: "scn_diameter_zero", edits: &[Replace(T1, "diameter = 0.01 ", "diameter = 0.0 ")], args: EVAL,
        code: 2, file: T1, field: "object.diameter", also: &["> 0"] },
    Case { name: "scn_length_negative", edits: &[Replace(T1, "length = 0.3 ", "length = -0.3 ")], args: EVAL,
        code: 2, file: T1, field: "contact[0].x", also: &["off the beam"] },
    Case { name: "scn_e_max_zero", edits: &[Replace(T1, "diameter = 0.01 ", "e_max = 0.0\ndiameter = 0.01 ")],
        args: EVAL, code: 2, file: T1, field: "object.e_max", also: &["> 0"] },
    Case { name: "scn_unknown_material",
        edits: &[Replace(T1, "young_modulus = [15.0e9, 69.0e9]", "material = [\"wood\", \"balsa\"]")], args: EVAL,
        code: 2, file: T1, field: "object.material[1]", also: &["balsa", "wood"] },
    Case { name: "scn_unknown_kind", edits: &[Replace(T1, "kind = \"beam\"", "kind = \"bean\"")], args: EVAL,
        code: 2, file: T1, field: "object.kind", also: &["bean", "rigid"] },
    Case { name: "scn_rigid_with_beam_fields", edits: &[Replace(T1, "kind = \"beam\"", "kind = \"rigid\"")],
        args: EVAL, code: 2, file: T1, field: "object.length", also: &["does not apply to a rigid object"] },
    Case { name: "scn_unknown_finger", edits: &[Replace(T1, "finger = \"f3\"", "finger = \"f9\"")], args: EVAL,
        code: 2, file: T1, field: "contact[2].finger", also: &["f9", "f1"] },
    Case { name: "scn_duplicate_contact_finger", edits: &[Replace(T1, "finger = \"f3\"", "finger = \"f2\"")],
        args: EVAL, code: 2, file: T1, field: "contact[2].finger", also: &["two contacts"] },
    Case { name: "scn_contact_off_the_beam",
        edits: &[Replace(T1, "finger = \"f3\"\nx = 0.1", "finger = \"f3\"\nx = 0.2")], args: EVAL, code: 2,
        file: T1, field: "contact[2].x", also: &["off the beam", "0.15"] },
    Case { name: "scn_contact_bad_side", edits: &[Replace(T1, "side = \"+y\"", "side = \"+x\"")], args: EVAL,
        code: 2, file: T1, field: "contact[0].side", also: &["+x", "-y"] },
    Case { name: "scn_contact_unreachable",
        edits: &[Replace(T1, "position = [0.0, 0.0, 0.09]", "position = [0.0, 0.0, 1.0]")], args: EVAL, code: 2,
        file: T1, field: "object.position", also: &["unreachable", "contact["] },
    Case { name: "scn_singular_configuration",
        edits: &[Replace(T1, "position = [0.0, 0.0, 0.09]", "position = [0.0, 0.0, 0.015]"),
                 Replace(T1, "diameter = 0.01 ", "diameter = 0.002 "),
                 Replace(T1, "finger = \"f2\"\nx = -0.1", "finger = \"f2\"\nx = -0.08"),
                 Replace(T1, "finger = \"f3\"\nx = 0.1", "finger = \"f3\"\nx = 0.08")],
        // Stretched fingers: their pads comply, so the rank is no error (issue 10),
        // but the fingers cannot follow the pads' compression.
        args: EVAL, code: 2, file: T1, field: "contact[", also: &["cannot follow", "residual"] },
    Case { name: "scn_contact_mu_negative", edits: &[Replace(T1, "side = \"+y\"", "side = \"+y\"\nmu = -0.1")],
        args: EVAL, code: 2, file: T1, field: "contact[0].mu", also: &[">= 0"] },
    Case { name: "scn_contact_kp_zero",
        edits: &[Replace(T1, "side = \"+y\"", "side = \"+y\"\nkp = [0.0, 150.0, 150.0]")], args: EVAL, code: 2,
        file: T1, field: "contact[0].kp[0]", also: &["> 0"] },
    Case { name: "scn_contact_kp_wrong_length",
        edits: &[Replace(T1, "side = \"+y\"", "side = \"+y\"\nkp = [150.0]")], args: EVAL, code: 2,
        file: T1, field: "contact[0].kp", also: &["expected 3 gains", "got 1"] },
    Case { name: "scn_direction_zero", edits: &[Replace(T1, AXIAL, "force = [0.0, 0.0, 0.0]")], args: EVAL, code: 2,
        file: T1, field: "direction[2]", also: &["zero vector"] },
    Case { name: "scn_direction_nan", edits: &[Replace(T1, AXIAL, "force = [nan, 0.0, 0.0]")], args: EVAL, code: 2,
        file: T1, field: "direction[2]", also: &["non-finite"] },
    Case { name: "scn_direction_wrong_length", edits: &[Replace(T1, AXIAL, "force = [-1.0, 0.0]")], args: EVAL,
        code: 2, file: T1, field: "force = [-1.0, 0.0]", also: &["line ", "direction[2]", "length 3"] },
    Case { name: "scn_direction_huge", edits: &[Replace(T1, AXIAL, "force = [-1e300, 0.0, 0.0]")], args: EVAL,
        code: 2, file: T1, field: "direction[2]", also: &["alpha_cap", "exceeds"] },
    Case { name: "scn_direction_force_and_wrench",
        edits: &[Replace(T1, AXIAL, "force = [-1.0, 0.0, 0.0]\nwrench = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]")],
        args: EVAL, code: 2, file: T1, field: "direction[2]", also: &["exactly one of force"] },
    Case { name: "scn_unknown_table", edits: &[Replace(T1, "[[direction]]", "[[directions]]")], args: EVAL,
        code: 2, file: T1, field: "directions", also: &["unknown field"] },
    Case { name: "scn_no_direction", edits: &[Cut(T1, "# The six directions")], args: EVAL, code: 2,
        file: T1, field: "direction", also: &["no [[direction]] entries"] },
    Case { name: "scn_no_contact", edits: &[Cut(T1, "# C_1, the load")], args: EVAL, code: 2,
        file: T1, field: "contact", also: &["missing field"] },
    Case { name: "scn_unknown_field", edits: &[Replace(T1, "alpha_cap = 1000.0", "alpha_capp = 1000.0")],
        args: EVAL, code: 2, file: T1, field: "alpha_capp", also: &["unknown field", "analysis"] },
    Case { name: "scn_unknown_mode", edits: &[Replace(T1, "mode = \"continuation\"", "mode = \"nonlinear\"")],
        args: EVAL, code: 2, file: T1, field: "analysis.mode", also: &["nonlinear", "linear"] },
    Case { name: "scn_alpha_cap_negative", edits: &[Replace(T1, "alpha_cap = 1000.0", "alpha_cap = -1000.0")],
        args: EVAL, code: 2, file: T1, field: "analysis.alpha_cap", also: &["> 0"] },
    Case { name: "scn_alpha_tolerance_too_big",
        edits: &[Replace(T1, "alpha_tolerance = 1e-6", "alpha_tolerance = 5.0")], args: EVAL, code: 2,
        file: T1, field: "analysis.alpha_tolerance", also: &["must lie in"] },
    Case { name: "scn_step_tolerance_below_round_off",
        edits: &[Replace(T1, "alpha_cap = 1000.0", "alpha_cap = 1000.0\nstep_tolerance = 1e-300")], args: EVAL,
        code: 2, file: T1, field: "analysis.step_tolerance", also: &["must lie in"] },
    Case { name: "scn_preload_steps_zero", edits: &[Replace(T1, "lambda = 20.0", "lambda = 20.0\nsteps = 0")],
        args: EVAL, code: 2, file: T1, field: "squeeze.steps", also: &["must lie in [1,"] },
    Case { name: "scn_preload_steps_huge",
        edits: &[Replace(T1, "lambda = 20.0", "lambda = 20.0\nsteps = 1000000000000")], args: EVAL, code: 2,
        file: T1, field: "squeeze.steps", also: &["must lie in [1,"] },
    Case { name: "scn_pattern_wrong_length",
        edits: &[Replace(T1, "lambda = 20.0", "lambda = 20.0\npattern = [0.0, 0.0, 1.0]")], args: EVAL, code: 2,
        file: T1, field: "squeeze.pattern", also: &["expected 9 values", "got 3"] },
    Case { name: "scn_q_start_wrong_length",
        edits: &[Replace(T1, "alpha_cap = 1000.0", "alpha_cap = 1000.0\nq_start = [0.0, 0.0]")], args: EVAL,
        code: 2, file: T1, field: "analysis.q_start", also: &["expected 9 joint values"] },
    Case { name: "scn_q_start_nan",
        edits: &[Replace(T1, "alpha_cap = 1000.0", "alpha_cap = 1000.0\nq_start = [nan, 0.5, 1.0, 0.0, 0.5, 1.0, 0.0, 0.5, 1.0]")],
        args: EVAL, code: 2, file: T1, field: "analysis.q_start[0]", also: &["not finite"] },
    Case { name: "scn_missing_hand_file", edits: &[Remove(HAND)], args: EVAL, code: 2,
        file: T1, field: ": hand:", also: &["cannot read hand file", HAND] },
    Case { name: "scn_missing_file", edits: &[Remove(T1)], args: EVAL, code: 2,
        file: T1, field: "cannot read file", also: &[] },
    Case { name: "scn_malformed_toml", edits: &[Replace(T1, "[squeeze]", "[squeeze")], args: EVAL, code: 2,
        file: T1, field: "line ", also: &["[squeeze"] },
    Case { name: "scn_wrong_type", edits: &[Replace(T1, "lambda = 20.0", "lambda = \"hard\"")], args: EVAL,
        code: 2, file: T1, field: "lambda = \"hard\"", also: &["invalid type", "squeeze"] },
    // ------------------------------------------------------------ [search] space
    Case { name: "search_lambda_inverted", edits: &[Replace(PLAN, "lambda = [5.0, 40.0]", "lambda = [40.0, 5.0]")],
        args: PLAN_CMD, code: 2, file: PLAN, field: "search.lambda", also: &["inverted"] },
    Case { name: "search_lambda_nan", edits: &[Replace(PLAN, "lambda = [5.0, 40.0]", "lambda = [nan, 40.0]")],
        args: PLAN_CMD, code: 2, file: PLAN, field: "search.lambda", also: &["finite"] },
    Case { name: "search_lambda_not_a_range", edits: &[Replace(PLAN, "lambda = [5.0, 40.0]", "lambda = [5.0]")],
        args: PLAN_CMD, code: 2, file: PLAN, field: "search.lambda", also: &["range [min, max]"] },
    Case { name: "search_gain_scale_zero",
        edits: &[Replace(PLAN, "gain_scale = [0.5, 2.0]", "gain_scale = [0.0, 2.0]")], args: PLAN_CMD, code: 2,
        file: PLAN, field: "search.gain_scale", also: &["positive"] },
    Case { name: "search_gain_scale_huge",
        edits: &[Replace(PLAN, "gain_scale = [0.5, 2.0]", "gain_scale = [1e-300, 1e300]")], args: PLAN_CMD,
        code: 2, file: PLAN, field: "search.gain_scale", also: &["must lie within"] },
    Case { name: "search_budget_zero", edits: &[Replace(PLAN, "budget = 5000", "budget = 0")],
        args: &["plan", PLAN, "--task", TASK, "--threads", "1"], code: 2, file: PLAN, field: "search.budget",
        also: &["at least 1"] },
    Case { name: "search_refine_one", edits: &[Replace(PLAN, "refine = 0.4 ", "refine = 1.0 ")], args: PLAN_CMD,
        code: 2, file: PLAN, field: "search.refine", also: &["[0, 1)"] },
    Case { name: "search_unknown_gains_mode",
        edits: &[Replace(PLAN, "gains = \"per_finger\"", "gains = \"per_hand\"")], args: PLAN_CMD, code: 2,
        file: PLAN, field: "search.gains", also: &["per_joint"] },
    Case { name: "search_x_off_the_beam", edits: &[Replace(PLAN, "x = [-0.14, -0.06]", "x = [-0.2, -0.06]")],
        args: PLAN_CMD, code: 2, file: PLAN, field: "search.contact[0].x", also: &["off the beam"] },
    Case { name: "search_sides_empty", edits: &[Replace(PLAN, "sides = [\"-y\"]", "sides = []")], args: PLAN_CMD,
        code: 2, file: PLAN, field: "search.contact[0].sides", also: &["empty"] },
    Case { name: "search_side_twice", edits: &[Replace(PLAN, "sides = [\"-y\"]", "sides = [\"-y\", \"-y\"]")],
        args: PLAN_CMD, code: 2, file: PLAN, field: "search.contact[0].sides[1]", also: &["twice"] },
    Case { name: "search_unknown_finger",
        edits: &[Replace(PLAN, "finger = \"f2\"\nx = [", "finger = \"f9\"\nx = [")], args: PLAN_CMD, code: 2,
        file: PLAN, field: "search.contact[0].finger", also: &["f9"] },
    Case { name: "search_finger_twice",
        edits: &[Replace(PLAN, "finger = \"f1\"\nx = [", "finger = \"f2\"\nx = [")], args: PLAN_CMD, code: 2,
        file: PLAN, field: "search.contact[2].finger", also: &["twice"] },
    Case { name: "search_unknown_field", edits: &[Replace(PLAN, "seed = 1", "seeed = 1")], args: PLAN_CMD, code: 2,
        file: PLAN, field: "search.seeed", also: &["unknown field"] },
    Case { name: "search_missing_table", edits: &[], args: &["plan", T1, "--task", TASK, "--budget", "4"], code: 2,
        file: T1, field: "search", also: &["no [search] table"] },
    // ------------------------------------------------------------ task
    Case { name: "task_direction_nan", edits: &[Replace(TASK, AXIAL, "force = [nan, 0.0, 0.0]")], args: PLAN_CMD,
        code: 2, file: TASK, field: "direction[2].force", also: &["non-finite"] },
    Case { name: "task_direction_huge", edits: &[Replace(TASK, AXIAL, "force = [-1e300, 0.0, 0.0]")],
        args: PLAN_CMD, code: 2, file: TASK, field: "direction[2]", also: &["alpha_cap", PLAN] },
    Case { name: "task_required_zero", edits: &[Replace(TASK, AXIAL, "force = [-1.0, 0.0, 0.0]\nrequired = 0.0")],
        args: PLAN_CMD, code: 2, file: TASK, field: "direction[2].required", also: &["> 0"] },
    Case { name: "task_empty", edits: &[Write(TASK, "# nothing\n")], args: PLAN_CMD, code: 2,
        file: TASK, field: "direction", also: &["empty"] },
    Case { name: "task_unknown_field", edits: &[Replace(TASK, AXIAL, "forse = [-1.0, 0.0, 0.0]")], args: PLAN_CMD,
        code: 2, file: TASK, field: "forse", also: &["unknown field"] },
    Case { name: "task_mass_zero", edits: &[Replace(MOVE, "mass = 0.2", "mass = 0.0")], args: SQUEEZE_MOVE,
        code: 2, file: MOVE, field: "move.mass", also: &["> 0"] },
    Case { name: "task_mass_huge", edits: &[Replace(MOVE, "mass = 0.2", "mass = 1e300")], args: SQUEEZE_MOVE,
        code: 2, file: MOVE, field: "move", also: &["beyond"] },
    Case { name: "task_mass_tiny", edits: &[Replace(MOVE, "mass = 0.2", "mass = 1e-300")], args: SQUEEZE_MOVE,
        code: 2, file: MOVE, field: "move.mass", also: &["too small"] },
    Case { name: "task_peak_negative",
        edits: &[Replace(MOVE, "peak_acceleration = 3.0", "peak_acceleration = -3.0")], args: SQUEEZE_MOVE,
        code: 2, file: MOVE, field: "move.straight.peak_acceleration", also: &[">= 0"] },
    Case { name: "task_straight_zero_direction",
        edits: &[Replace(MOVE, "direction = [1.0, 0.0, 0.0]", "direction = [0.0, 0.0, 0.0]")], args: SQUEEZE_MOVE,
        code: 2, file: MOVE, field: "move.straight.direction", also: &["zero vector"] },
    Case { name: "task_waypoint_times_not_increasing",
        edits: &[Replace(MOVE, "straight = { direction = [1.0, 0.0, 0.0], peak_acceleration = 3.0 }",
            "waypoints = [{ t = 0.0, p = [0, 0, 0] }, { t = 0.5, p = [0.1, 0, 0] }, { t = 0.5, p = [0.2, 0, 0] }]")],
        args: SQUEEZE_MOVE, code: 2, file: MOVE, field: "move.waypoints[2].t", also: &["increase strictly"] },
    Case { name: "task_missing_file", edits: &[Remove(TASK)], args: PLAN_CMD, code: 2,
        file: TASK, field: "cannot read file", also: &[] },
    // ------------------------------------------------------------ command line
    Case { name: "cli_q_nan", edits: &[], args: &["kinematics", HAND, "--q", "f1_j1=nan"], code: 2,
        file: CL, field: "--q[0]", also: &["f1_j1", "not finite"] },
    Case { name: "cli_q_wrong_count", edits: &[], args: &["kinematics", HAND, "--q", "0.1,0.2"], code: 2,
        file: CL, field: "--q", also: &["got 2 values", "9 joints"] },
    Case { name: "cli_q_unknown_joint", edits: &[], args: &["kinematics", HAND, "--q", "f9_j1=0.1"], code: 2,
        file: CL, field: "--q[0]", also: &["f9_j1", "f1_j1"] },
    Case { name: "cli_q_not_a_number", edits: &[], args: &["kinematics", HAND, "--q", "f1_j1=abc"], code: 2,
        file: CL, field: "--q[0]", also: &["'abc' is not a number"] },
    Case { name: "cli_tips_on_a_hand_file", edits: &[], args: &["hand", HAND, "--tips", "f1_distal"], code: 2,
        file: CL, field: "--tips", also: &["hand description file"] },
    Case { name: "cli_urdf_without_tips", edits: &[], args: &["hand", URDF], code: 2,
        file: CL, field: "--tips", also: &["is a URDF"] },
    Case { name: "cli_tips_unknown_link", edits: &[], args: &["hand", URDF, "--tips", "f1_tip"], code: 2,
        file: CL, field: "--tips[0]", also: &["f1_tip", "f1_distal"] },
    Case { name: "cli_tips_bad_point", edits: &[], args: &["hand", URDF, "--tips", "f1_distal@0:nan:0"], code: 2,
        file: CL, field: "--tips[0]", also: &["finite"] },
    Case { name: "cli_sweep_one_step", edits: &[],
        args: &["sweep", T1, "--param", "lambda", "--from", "10", "--to", "30", "--steps", "1"], code: 2,
        file: CL, field: "--steps", also: &["at least 2"] },
    Case { name: "cli_sweep_too_many_steps", edits: &[],
        args: &["sweep", T1, "--param", "lambda", "--from", "10", "--to", "30", "--steps", "1000000000000"],
        code: 2, file: CL, field: "--steps", also: &["more than"] },
    Case { name: "cli_sweep_inverted", edits: &[],
        args: &["sweep", T1, "--param", "lambda", "--from", "30", "--to", "10", "--steps", "3"], code: 2,
        file: CL, field: "--from/--to", also: &["inverted"] },
    Case { name: "cli_sweep_nan", edits: &[],
        args: &["sweep", T1, "--param", "lambda", "--from", "nan", "--to", "10", "--steps", "3"], code: 2,
        file: CL, field: "--from/--to", also: &["finite"] },
    Case { name: "cli_sweep_unknown_param", edits: &[],
        args: &["sweep", T1, "--param", "stiffness", "--from", "1", "--to", "2", "--steps", "3"], code: 2,
        file: CL, field: "--param", also: &["stiffness", "mu_scale"] },
    Case { name: "cli_budget_zero", edits: &[], args: &["plan", PLAN, "--task", TASK, "--budget", "0"], code: 2,
        file: CL, field: "--budget", also: &["at least 1"] },
    Case { name: "cli_threads_zero", edits: &[], args: &["plan", PLAN, "--task", TASK, "--threads", "0"], code: 2,
        file: CL, field: "--threads", also: &["at least 1"] },
    Case { name: "cli_threads_too_many", edits: &[],
        args: &["plan", PLAN, "--task", TASK, "--budget", "4", "--threads", "100000"], code: 2,
        file: CL, field: "--threads", also: &["more than"] },
    Case { name: "cli_top_zero", edits: &[], args: &["plan", PLAN, "--task", TASK, "--top", "0"], code: 2,
        file: CL, field: "--top", also: &["at least 1"] },
    Case { name: "cli_budget_not_a_number", edits: &[], args: &["plan", PLAN, "--task", TASK, "--budget", "many"],
        code: 2, file: "'many'", field: "--budget", also: &["invalid value"] },
    Case { name: "cli_missing_task", edits: &[], args: &["plan", PLAN], code: 2,
        file: "<TASK>", field: "--task", also: &["required"] },
    Case { name: "cli_unknown_command", edits: &[], args: &["evalute", T1], code: 2,
        file: "'evalute'", field: "unrecognized subcommand", also: &[] },
    // A contact type per contact (README "Soft-finger contacts"; the constraints
    // worktree's rows, kept together): the [[contact]] entry's own contact model.
    Case { name: "scn_contact_type_unknown",
        edits: &[Replace(BOX, "finger = \"thumb\"", "finger = \"thumb\"\ncontact = \"sticky\"")], args: BOX_CMD,
        code: 2, file: BOX, field: "contact[0].contact", also: &["unknown contact model 'sticky'", "\"point\" or \"soft\""] },
    Case { name: "scn_contact_soft_without_friction_length",
        edits: &[Replace(BOX, "finger = \"thumb\"", "finger = \"thumb\"\ncontact = \"soft\"\ntorsional_compliance = 0.5")], args: BOX_CMD,
        code: 2, file: BOX, field: "contact[0].friction_length", also: &["is missing", "gives none in its hand file"] },
    Case { name: "scn_contact_soft_negative_torsional_compliance",
        edits: &[Replace(BOX, "finger = \"thumb\"", "finger = \"thumb\"\ncontact = \"soft\"\ntorsional_compliance = -0.5\nfriction_length = 0.004")], args: BOX_CMD,
        code: 2, file: BOX, field: "contact[0].torsional_compliance", also: &["-0.5", ">= 0"] },
    Case { name: "scn_contact_soft_negative_friction_length",
        edits: &[Replace(BOX, "finger = \"thumb\"", "finger = \"thumb\"\ncontact = \"soft\"\ntorsional_compliance = 0.5\nfriction_length = -0.004")], args: BOX_CMD,
        code: 2, file: BOX, field: "contact[0].friction_length", also: &["-0.004", "> 0"] },
    Case { name: "scn_contact_torsion_on_a_point_contact",
        edits: &[Replace(BOX, "finger = \"thumb\"", "finger = \"thumb\"\nfriction_length = 0.004")], args: BOX_CMD,
        code: 2, file: BOX, field: "contact[0].friction_length", also: &["only meaningful for a soft-finger contact"] },
    Case { name: "scn_contact_soft_on_a_beam",
        edits: &[Replace(T1, "finger = \"f1\"", "finger = \"f1\"\ncontact = \"soft\"\ntorsional_compliance = 0.5\nfriction_length = 0.004")], args: EVAL,
        code: 2, file: T1, field: "contact[0].contact", also: &["soft-finger contact", "beam"] },
    // A tolerance below round-off at the grasp's scale, refused with the smallest that works.
    Case { name: "scn_ik_tolerance_below_round_off",
        edits: &[Replace(T1, "alpha_cap = 1000.0", "alpha_cap = 1000.0\nik_tolerance = 1e-20")], args: EVAL,
        code: 2, file: T1, field: "analysis.ik_tolerance", also: &["below the round-off", "smallest value that works is"] },
    Case { name: "scn_track_tolerance_below_round_off",
        edits: &[Replace(T1, "alpha_cap = 1000.0", "alpha_cap = 1000.0\ntrack_tolerance = 1e-20")], args: EVAL,
        code: 2, file: T1, field: "analysis.track_tolerance", also: &["below the round-off", "smallest value that works is"] },
];

/// The commands above on the unedited files: each must succeed.
const GOOD: &[&[&str]] = &[
    HAND_CMD,
    POSE_CMD,
    EVAL,
    PLAN_CMD,
    SQUEEZE_MOVE,
    SWEEP,
    BOX_CMD,
    BOTTLE_CMD,
];

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

/// A scratch copy of examples/*.toml, examples/meshes/* and robots/* for one case,
/// removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        let dir =
            std::env::temp_dir().join(format!("graspwell-bad-input-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        for sub in ["examples", "examples/meshes", "robots"] {
            std::fs::create_dir_all(dir.join(sub)).unwrap();
            for e in std::fs::read_dir(root().join(sub)).unwrap() {
                let p = e.unwrap().path();
                let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
                if matches!(ext, "toml" | "urdf" | "stl" | "obj") {
                    std::fs::copy(&p, dir.join(sub).join(p.file_name().unwrap())).unwrap();
                }
            }
        }
        Scratch(dir)
    }

    fn apply(&self, case: &str, edit: &Edit) {
        match *edit {
            Replace(file, old, new) => {
                let p = self.0.join(file);
                let text = std::fs::read_to_string(&p).unwrap();
                assert!(text.contains(old), "case {case}: {old:?} is not in {file}");
                std::fs::write(&p, text.replacen(old, new, 1)).unwrap();
            }
            Write(file, text) => std::fs::write(self.0.join(file), text).unwrap(),
            Remove(file) => std::fs::remove_file(self.0.join(file)).unwrap(),
            Cut(file, marker) => {
                let p = self.0.join(file);
                let text = std::fs::read_to_string(&p).unwrap();
                let at = text
                    .find(marker)
                    .unwrap_or_else(|| panic!("case {case}: {marker:?} is not in {file}"));
                std::fs::write(&p, &text[..at]).unwrap();
            }
            Grow(file, bytes) => std::fs::File::options()
                .write(true)
                .open(self.0.join(file))
                .and_then(|f| f.set_len(bytes))
                .unwrap(),
        }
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

/// What is wrong with the outcome of `case`, if anything.
fn check(case: &Case, o: &Output) -> Option<String> {
    let err = String::from_utf8_lossy(&o.stderr);
    let out = String::from_utf8_lossy(&o.stdout);
    let mut problems = Vec::new();
    if o.status.code() != Some(case.code) {
        problems.push(format!(
            "exit code {:?}, expected {}",
            o.status.code(),
            case.code
        ));
    }
    if err.contains("panicked") {
        problems.push("panicked".into());
    }
    let bad_words = non_finite_words(&out);
    if !bad_words.is_empty() {
        problems.push(format!("stdout has {bad_words:?}"));
    }
    if case.code == 2 {
        if !err.starts_with("error: ") {
            problems.push("stderr does not start with 'error: '".into());
        }
        for want in [case.file, case.field].iter().chain(case.also) {
            if !err.contains(want) {
                problems.push(format!("stderr lacks {want:?}"));
            }
        }
        if !out.is_empty() {
            problems.push("stdout is not empty after an error".into());
        }
    }
    (!problems.is_empty()).then(|| {
        format!(
            "case {} (graspwell {}): {}\nstderr:\n{err}",
            case.name,
            case.args.join(" "),
            problems.join("; ")
        )
    })
}

#[test]
fn the_unedited_files_are_good_input() {
    let s = Scratch::new("good");
    for args in GOOD {
        let o = run(&s.0, args);
        assert!(
            o.status.success(),
            "graspwell {}: {}",
            args.join(" "),
            String::from_utf8_lossy(&o.stderr)
        );
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(non_finite_words(&out).is_empty(), "{out}");
    }
}

#[test]
fn every_bad_input_is_refused_naming_the_file_and_the_field() {
    let mut names = std::collections::HashSet::new();
    for c in CASES {
        assert!(names.insert(c.name), "two cases named {}", c.name);
        assert!(
            c.code != 2 || (!c.file.is_empty() && !c.field.is_empty()),
            "case {}: a bad-input case names its file and field",
            c.name
        );
    }
    let bad = CASES.iter().filter(|c| c.code == 2).count();
    assert!(bad >= 60, "only {bad} bad-input cases");
    // Two workers: the cases are independent processes in folders of their own.
    let next = std::sync::atomic::AtomicUsize::new(0);
    let failures = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..2 {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(case) = CASES.get(i) else { break };
                    let s = Scratch::new(case.name);
                    for e in case.edits {
                        s.apply(case.name, e);
                    }
                    if let Some(p) = check(case, &run(&s.0, case.args)) {
                        failures.lock().unwrap().push(p);
                    }
                }
            });
        }
    });
    let failures = failures.into_inner().unwrap();
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n\n{}",
        failures.len(),
        CASES.len(),
        failures.join("\n")
    );
}

/// `--top` larger than anything the budget can fill is not an error (the ranked list
/// holds what was found), and must not reserve memory for 10^11 entries: that aborted
/// the process before.
#[test]
fn a_huge_top_is_not_an_allocation() {
    let s = Scratch::new("top");
    let args: Vec<&str> = PLAN_CMD
        .iter()
        .copied()
        .chain(["--top", "99999999999"])
        .collect();
    let o = run(&s.0, &args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(!err.contains("memory allocation"), "{err}");
}
