//! Helpers shared by the integration tests: a seeded random generator, the hands to
//! test on (every hand file in `robots/`, and the public URDFs in `../shared/robots/`
//! with the tips of their SOURCES.md), random in-limit configurations, and an
//! independent forward-kinematics oracle that walks the URDF tree with plain 4 x 4
//! homogeneous matrices.

// Each test binary compiles this module and uses only part of it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use graspwell::error::Source;
use graspwell::hand::{FingerSpec, HandModel, JointKind, Pad, build_hand, load_hand, read_urdf};
use nalgebra::{Matrix3, Matrix4, Vector3};

/// SplitMix64: a tiny seeded generator, so every run draws the same configurations and a
/// failure reproduces exactly.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// A vector with entries uniform in [-s, s).
    pub fn vec3(&mut self, s: f64) -> Vector3<f64> {
        Vector3::new(self.range(-s, s), self.range(-s, s), self.range(-s, s))
    }

    /// A unit vector, uniform on the sphere (rejection from the cube).
    pub fn unit3(&mut self) -> Vector3<f64> {
        loop {
            let v = self.vec3(1.0);
            let n = v.norm();
            if n > 0.1 && n <= 1.0 {
                return v / n;
            }
        }
    }
}

/// The crate root (where Cargo.toml is).
pub fn crate_root() -> PathBuf {
    repo_root()
}

/// Every hand description file `robots/*.toml`, sorted. Fails when there is none: the
/// issue requires the bundled hands, and a test over an empty list would check nothing.
pub fn robot_hand_files() -> Vec<PathBuf> {
    let dir = crate_root().join("robots");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(
        !files.is_empty(),
        "no hand description file (*.toml) in {}",
        dir.display()
    );
    files
}

/// `../shared/robots` relative to the crate root, or `None` (with a message on stderr
/// saying which test skips) when the folder is absent.
pub fn shared_robots_dir(test: &str) -> Option<PathBuf> {
    let dir = crate_root().join("../shared/robots");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "SKIPPED {test}: {} is absent, so the public hand URDFs cannot be tested",
            dir.display()
        );
        None
    }
}

/// One public URDF of `../shared/robots/SOURCES.md`: the file, its root link, its tip
/// links, and the counts that SOURCES.md lists (as urdf-rs reports them).
pub struct SharedRobot {
    pub file: &'static str,
    pub root: &'static str,
    pub tips: &'static [&'static str],
    pub links: usize,
    pub joints: usize,
    /// Every joint that is not fixed, mimic joints included.
    pub movable: usize,
    pub mimic: usize,
    /// The point of each tip link tested (m, in the tip link).
    pub offset: [f64; 3],
}

/// A generic point off every joint axis and off the tip frame's origin, so the Jacobian
/// of a point (not just of the tip frame) is tested.
const GENERIC_OFFSET: [f64; 3] = [0.006, -0.004, 0.011];

/// The six hands of SOURCES.md, with the values of its table.
pub const SHARED_ROBOTS: &[SharedRobot] = &[
    SharedRobot {
        file: "allegro_right.urdf",
        root: "palm_link",
        tips: &[
            "link_3.0_tip",
            "link_7.0_tip",
            "link_11.0_tip",
            "link_15.0_tip",
        ],
        links: 21,
        joints: 20,
        movable: 16,
        mimic: 0,
        offset: GENERIC_OFFSET,
    },
    SharedRobot {
        file: "leap_right.urdf",
        root: "base",
        tips: &[
            "index_tip_head",
            "middle_tip_head",
            "ring_tip_head",
            "thumb_tip_head",
        ],
        links: 22,
        joints: 21,
        movable: 16,
        mimic: 0,
        offset: GENERIC_OFFSET,
    },
    SharedRobot {
        file: "barrett_hand.urdf",
        root: "base_link",
        tips: &[
            "finger_1_dist_link",
            "finger_2_dist_link",
            "finger_3_dist_link",
        ],
        links: 9,
        joints: 8,
        movable: 8,
        mimic: 0,
        offset: GENERIC_OFFSET,
    },
    SharedRobot {
        file: "robotiq_3f.urdf",
        root: "palm",
        tips: &["finger_1_link_3", "finger_2_link_3", "finger_middle_link_3"],
        links: 13,
        joints: 12,
        movable: 11,
        mimic: 0,
        offset: GENERIC_OFFSET,
    },
    SharedRobot {
        file: "franka_hand.urdf",
        root: "fr3_hand",
        tips: &["fr3_leftfinger", "fr3_rightfinger"],
        links: 4,
        joints: 3,
        movable: 2,
        mimic: 1,
        // The centre of the rubber pad's collision box (SOURCES.md).
        offset: [0.0, 0.00758, 0.04525],
    },
    SharedRobot {
        file: "schunk_sdh.urdf",
        root: "base_link",
        tips: &[
            "sdh_finger_13_link",
            "sdh_finger_23_link",
            "sdh_thumb_3_link",
        ],
        links: 13,
        joints: 12,
        movable: 8,
        mimic: 1,
        offset: GENERIC_OFFSET,
    },
];

/// A hand under test, with the URDF it came from (for the oracle).
pub struct TestHand {
    pub label: String,
    pub model: HandModel,
    pub robot: urdf_rs::Robot,
}

/// Build a shared URDF's hand: one finger per tip, mounted on the root link, with the
/// tested point as pad centre.
pub fn shared_hand(dir: &Path, r: &SharedRobot) -> TestHand {
    let path = dir.join(r.file);
    let robot = read_urdf(&path).unwrap_or_else(|e| panic!("{e}"));
    let specs: Vec<FingerSpec> = r
        .tips
        .iter()
        .map(|t| FingerSpec {
            name: t.to_string(),
            base_link: r.root.to_string(),
            tip_link: t.to_string(),
            pad: Pad {
                p_tpad: r.offset,
                ..Pad::default()
            },
        })
        .collect();
    let model = build_hand(
        r.file,
        &robot,
        &Source::from(path.as_path()),
        &specs,
        &|i| format!("tip {}", r.tips[i]),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    TestHand {
        label: r.file.to_string(),
        model,
        robot,
    }
}

/// A small hand written for the tests, for what the real hands lack: mimic joints with
/// a multiplier other than 1 and a nonzero offset (one revolute, one prismatic), a
/// continuous joint, a non-unit axis, revolute and prismatic joints on one chain, and a
/// fixed joint with a rotation after the last movable joint.
pub const MIMIC_MIX_URDF: &str = r#"<?xml version="1.0"?>
<robot name="mimic_mix">
  <link name="palm"/>
  <link name="a1"/>
  <link name="a2"/>
  <link name="a_tip"/>
  <link name="b1"/>
  <link name="b2"/>
  <link name="b3"/>
  <joint name="a_slide" type="prismatic">
    <parent link="palm"/>
    <child link="a1"/>
    <origin xyz="0.02 0.01 0.03" rpy="0.3 -0.2 0.1"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-0.02" upper="0.03" effort="20" velocity="0.1"/>
  </joint>
  <joint name="a_spin" type="continuous">
    <parent link="a1"/>
    <child link="a2"/>
    <origin xyz="0 0 0.05" rpy="0 0.4 0"/>
    <axis xyz="1 1 0"/>
  </joint>
  <joint name="a_fix" type="fixed">
    <parent link="a2"/>
    <child link="a_tip"/>
    <origin xyz="0.01 0 0.04" rpy="0.2 0 -0.7"/>
  </joint>
  <joint name="b_hinge" type="revolute">
    <parent link="palm"/>
    <child link="b1"/>
    <origin xyz="-0.03 0 0.02" rpy="0 0 2.5"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1" upper="1" effort="2" velocity="1"/>
  </joint>
  <joint name="b_mimic" type="revolute">
    <parent link="b1"/>
    <child link="b2"/>
    <origin xyz="0 0.02 0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="2" velocity="1"/>
    <mimic joint="a_spin" multiplier="-0.5" offset="0.1"/>
  </joint>
  <joint name="b_slide" type="prismatic">
    <parent link="b2"/>
    <child link="b3"/>
    <origin xyz="0 0 0.04" rpy="0.5 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="20" velocity="0.1"/>
    <mimic joint="a_slide" multiplier="2.0" offset="-0.01"/>
  </joint>
</robot>
"#;

/// The [`MIMIC_MIX_URDF`] hand: finger "a" ends in `a_tip`, finger "b" in `b3`.
pub fn mimic_mix_hand() -> TestHand {
    let robot = urdf_rs::read_from_string(MIMIC_MIX_URDF).unwrap();
    let specs: Vec<FingerSpec> = [("a", "a_tip"), ("b", "b3")]
        .iter()
        .map(|(name, tip)| FingerSpec {
            name: name.to_string(),
            base_link: "palm".into(),
            tip_link: tip.to_string(),
            pad: Pad {
                p_tpad: GENERIC_OFFSET,
                ..Pad::default()
            },
        })
        .collect();
    let model = build_hand("mimic_mix", &robot, &Source::Api, &specs, &|i| {
        format!("finger {i}")
    })
    .unwrap_or_else(|e| panic!("{e}"));
    TestHand {
        label: "mimic_mix (tests/common)".into(),
        model,
        robot,
    }
}

/// Every hand to test kinematics on: each `robots/*.toml`, the [`MIMIC_MIX_URDF`] hand,
/// then each shared URDF (if the folder is there; otherwise a message says they were
/// skipped).
pub fn all_hands(test: &str) -> Vec<TestHand> {
    let mut out = vec![mimic_mix_hand()];
    for f in robot_hand_files() {
        let loaded = load_hand(&f).unwrap_or_else(|e| panic!("{e}"));
        let robot = read_urdf(&loaded.urdf_path).unwrap();
        out.push(TestHand {
            label: f.file_name().unwrap().to_string_lossy().into_owned(),
            model: loaded.model,
            robot,
        });
    }
    if let Some(dir) = shared_robots_dir(test) {
        for r in SHARED_ROBOTS {
            out.push(shared_hand(&dir, r));
        }
    }
    out
}

/// A random configuration with every variable at least `margin` inside its limits
/// (unbounded sides replaced by +-pi rad or +-0.1 m).
pub fn random_configuration(model: &HandModel, rng: &mut Rng, margin: f64) -> Vec<f64> {
    model
        .joints
        .iter()
        .map(|j| {
            let span = match j.kind {
                JointKind::Revolute => std::f64::consts::PI,
                JointKind::Prismatic => 0.1,
            };
            let lo = if j.lower.is_finite() { j.lower } else { -span };
            let hi = if j.upper.is_finite() { j.upper } else { span };
            let m = margin.min(0.25 * (hi - lo));
            rng.range(lo + m, hi - m)
        })
        .collect()
}

// ---------------------------------------------------------------------------
// Independent forward kinematics: walk from a link up to the root with 4 x 4 matrices
// built from the URDF text as urdf-rs parsed it, with explicit rpy and Rodrigues
// formulas. It shares no code with graspwell::hand (no Isometry3, no quaternions, no
// chain model), so agreement checks the chain extraction, the fixed-joint folding, the
// rpy convention and the mimic handling of the crate.
// ---------------------------------------------------------------------------

/// URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll), written out.
pub fn rpy_matrix(r: f64, p: f64, y: f64) -> Matrix3<f64> {
    let (sr, cr) = r.sin_cos();
    let (sp, cp) = p.sin_cos();
    let (sy, cy) = y.sin_cos();
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cr, -sr, 0.0, sr, cr);
    let ry = Matrix3::new(cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp);
    let rz = Matrix3::new(cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0);
    rz * ry * rx
}

/// Rotation by `angle` about the unit vector `u` (Rodrigues).
pub fn axis_angle_matrix(u: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let k = Matrix3::new(0.0, -u.z, u.y, u.z, 0.0, -u.x, -u.y, u.x, 0.0);
    Matrix3::identity() + k * angle.sin() + k * k * (1.0 - angle.cos())
}

fn homogeneous(r: &Matrix3<f64>, t: &Vector3<f64>) -> Matrix4<f64> {
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(r);
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(t);
    m
}

/// Value of URDF joint `name` at q: its own variable, or (mimic) multiplier * source +
/// offset with the URDF defaults 1 and 0. Variables are looked up by name in the model's
/// joint list (the only thing taken from the crate: the order of q).
fn oracle_joint_value(robot: &urdf_rs::Robot, model: &HandModel, q: &[f64], name: &str) -> f64 {
    let j = robot.joints.iter().find(|j| j.name == name).unwrap();
    match &j.mimic {
        Some(m) => {
            let src = oracle_joint_value(robot, model, q, &m.joint);
            m.multiplier.unwrap_or(1.0) * src + m.offset.unwrap_or(0.0)
        }
        None => {
            let v = model
                .joints
                .iter()
                .position(|v| v.name == name)
                .unwrap_or_else(|| panic!("joint '{name}' is not a variable of the model"));
            q[v]
        }
    }
}

/// X_root,link as a 4 x 4 matrix, by walking the URDF from `link` to the root.
pub fn oracle_link_pose(
    robot: &urdf_rs::Robot,
    model: &HandModel,
    q: &[f64],
    link: &str,
) -> Matrix4<f64> {
    let mut t = Matrix4::identity();
    let mut cur = link.to_string();
    while let Some(j) = robot.joints.iter().find(|j| j.child.link == cur) {
        let [x, y, z] = j.origin.xyz.0;
        let [r, p, yaw] = j.origin.rpy.0;
        let origin = homogeneous(&rpy_matrix(r, p, yaw), &Vector3::new(x, y, z));
        let a = Vector3::from(j.axis.xyz.0).normalize();
        let motion = match j.joint_type {
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                let v = oracle_joint_value(robot, model, q, &j.name);
                homogeneous(&axis_angle_matrix(&a, v), &Vector3::zeros())
            }
            urdf_rs::JointType::Prismatic => {
                let v = oracle_joint_value(robot, model, q, &j.name);
                homogeneous(&Matrix3::identity(), &(a * v))
            }
            urdf_rs::JointType::Fixed => Matrix4::identity(),
            ref other => panic!("oracle: joint type {other:?} not handled"),
        };
        t = origin * motion * t;
        cur = j.parent.link.clone();
    }
    t
}

/// Rotation and translation parts of a 4 x 4 pose.
pub fn split_pose(t: &Matrix4<f64>) -> (Matrix3<f64>, Vector3<f64>) {
    (
        t.fixed_view::<3, 3>(0, 0).into_owned(),
        t.fixed_view::<3, 1>(0, 3).into_owned(),
    )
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
