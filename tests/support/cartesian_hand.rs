//! Test hands whose fingers are Cartesian chains (three prismatic joints along x, y, z of
//! W, limits +-0.1 m), so that reach is a box and the hand's compliance is diagonal: the
//! grippers of `tests/plan_pose.rs` and `cli/tests/plan_shape.rs`, and their task of
//! unit forces along +-y and +-z of W.

// Each user compiles this module and uses only part of it.
#![allow(dead_code)]

use graspwell::analysis::{Direction, TaskDirection};

/// URDF lines of finger `name`: a chain of prismatic joints from `palm`, the first at
/// (x, 0, z) m along `axis` times x of W, then along y and z of W, to link `{name}_tip`.
pub fn finger_urdf(name: &str, x: f64, z: f64, axis: f64) -> String {
    finger_urdf_with(name, x, z, axis, "", "")
}

/// [`finger_urdf`] with URDF elements (e.g. `<collision>`) inside the link `{name}_y`
/// (`mid`, the middle of the chain) and the tip link (`tip`).
pub fn finger_urdf_with(name: &str, x: f64, z: f64, axis: f64, mid: &str, tip: &str) -> String {
    format!(
        r#"  <link name="{name}_x"/>
  <link name="{name}_y">{mid}</link>
  <link name="{name}_tip">{tip}</link>
  <joint name="{name}_jx" type="prismatic">
    <parent link="palm"/><child link="{name}_x"/>
    <origin xyz="{x} 0 {z}"/><axis xyz="{axis} 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="1000" velocity="1"/>
  </joint>
  <joint name="{name}_jy" type="prismatic">
    <parent link="{name}_x"/><child link="{name}_y"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.1" effort="1000" velocity="1"/>
  </joint>
  <joint name="{name}_jz" type="prismatic">
    <parent link="{name}_y"/><child link="{name}_tip"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="1000" velocity="1"/>
  </joint>
"#
    )
}

/// The hand file's `[[finger]]` table of finger `name`: a 5 mm pad (normal compliance
/// 1e-5 m/N, tangential 2e-5 m/N), gains `kp` (N/m), mu = 0.5.
pub fn finger_toml(name: &str, kp: [f64; 3]) -> String {
    format!(
        r#"[[finger]]
name = "{name}"
base = "palm"
tip = "{name}_tip"
tip_offset = [0.0, 0.0, 0.0]
pad_radius = 0.005
pad_compliance = {{ normal = 1.0e-5, tangential = 2.0e-5 }}
kp = {kp:?}
mu = 0.5

"#
    )
}

/// Unit forces along +y, -y, +z and -z of W, each required to reach 1 N.
pub fn directions() -> Vec<TaskDirection> {
    [
        ("+y", [0.0, 1.0, 0.0]),
        ("-y", [0.0, -1.0, 0.0]),
        ("+z", [0.0, 0.0, 1.0]),
        ("-z", [0.0, 0.0, -1.0]),
    ]
    .iter()
    .map(|(n, f)| TaskDirection {
        name: n.to_string(),
        direction: Direction::force(*f),
        required: 1.0,
    })
    .collect()
}
