//! The hand as drawn: every URDF link's world pose at a posture and its visual
//! geometry, STL meshes read from disk (m), so the picture is the URDF's, not the model's.

use std::collections::HashMap;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::{Geometry, LinkView, Pose, TriMesh, Visual};
use crate::error::Result;
use crate::hand::HandModel;
use crate::io::Scenario;

/// URDF `<origin>` as an isometry (rpy: R = Rz(yaw) Ry(pitch) Rx(roll)).
fn origin(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = pose.xyz.0;
    let [r, p, yaw] = pose.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, p, yaw),
    )
}

/// World pose X_WL of every URDF link at the joint vector `q`, by walking the tree from
/// the root (W). Joints on a finger's chain take their value from q (mimic joints
/// through their multiplier and offset); movable joints on no chain stay at 0, where
/// the hand model keeps them too.
pub fn link_poses(
    robot: &urdf_rs::Robot,
    hand: &HandModel,
    q: &[f64],
) -> HashMap<String, Isometry3<f64>> {
    let mut value: HashMap<&str, f64> = HashMap::new();
    for f in &hand.fingers {
        for j in &f.joints {
            value.insert(j.name.as_str(), j.multiplier * q[j.var] + j.offset);
        }
    }
    let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
    let mut is_child: HashMap<&str, ()> = HashMap::new();
    for j in &robot.joints {
        children.entry(j.parent.link.as_str()).or_default().push(j);
        is_child.insert(j.child.link.as_str(), ());
    }
    let mut out = HashMap::new();
    let mut stack: Vec<(&str, Isometry3<f64>)> = robot
        .links
        .iter()
        .filter(|l| !is_child.contains_key(l.name.as_str()))
        .map(|l| (l.name.as_str(), Isometry3::identity()))
        .collect();
    while let Some((name, x)) = stack.pop() {
        if out.contains_key(name) {
            continue; // a malformed tree with a cycle: each link once
        }
        out.insert(name.to_string(), x);
        for j in children.get(name).into_iter().flatten() {
            let v = value.get(j.name.as_str()).copied().unwrap_or(0.0);
            let a = Vector3::from(j.axis.xyz.0);
            let a = if a.norm() > 0.0 {
                a.normalize()
            } else {
                Vector3::x()
            };
            let motion = match j.joint_type {
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                    Isometry3::from_parts(
                        Translation3::identity(),
                        UnitQuaternion::from_scaled_axis(a * v),
                    )
                }
                urdf_rs::JointType::Prismatic => {
                    Isometry3::from_parts(Translation3::from(a * v), UnitQuaternion::identity())
                }
                _ => Isometry3::identity(),
            };
            stack.push((j.child.link.as_str(), x * origin(&j.origin) * motion));
        }
    }
    out
}

/// The links with visual geometry at `q`, in URDF order.
pub(super) fn link_views(
    sc: &Scenario,
    hand: &HandModel,
    q: &[f64],
    notes: &mut Vec<String>,
) -> Result<Vec<LinkView>> {
    let robot = crate::hand::read_urdf(&sc.hand.urdf_path)?;
    let poses = link_poses(&robot, hand, q);
    let finger_of = |link: &str| -> Option<String> {
        hand.fingers
            .iter()
            .find(|f| f.tip_link == link || chain_has(&robot, &f.base_link, &f.tip_link, link))
            .map(|f| f.name.clone())
    };
    let urdf_dir = sc
        .hand
        .urdf_path
        .parent()
        .unwrap_or(std::path::Path::new("."));
    let mut missing = 0;
    let mut out = Vec::new();
    for l in &robot.links {
        if l.visual.is_empty() {
            continue;
        }
        let Some(x_wl) = poses.get(&l.name) else {
            continue;
        };
        let visuals = l
            .visual
            .iter()
            .map(|v| {
                let geometry = match &v.geometry {
                    urdf_rs::Geometry::Box { size } => Geometry::Box { size: size.0 },
                    urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
                        radius: *radius,
                        length: *length,
                    },
                    urdf_rs::Geometry::Capsule { radius, length } => Geometry::Capsule {
                        radius: *radius,
                        length: *length,
                    },
                    urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
                    urdf_rs::Geometry::Mesh { filename, scale } => {
                        let scale = scale.map_or([1.0; 3], |s| s.0);
                        let (mesh, reason) = match read_mesh(urdf_dir, filename, scale) {
                            Ok(m) => (Some(m), None),
                            Err(why) => {
                                missing += 1;
                                (None, Some(why))
                            }
                        };
                        Geometry::Mesh {
                            filename: filename.clone(),
                            scale,
                            drawn: mesh.is_some(),
                            mesh,
                            reason,
                        }
                    }
                };
                Visual {
                    x_wv: Pose::of(&(x_wl * origin(&v.origin))),
                    geometry,
                }
            })
            .collect();
        out.push(LinkView {
            name: l.name.clone(),
            finger: finger_of(&l.name),
            x_wl: Pose::of(x_wl),
            visuals,
        });
    }
    if missing > 0 {
        let first = out
            .iter()
            .flat_map(|l: &LinkView| &l.visuals)
            .find_map(|v| match &v.geometry {
                Geometry::Mesh {
                    filename,
                    reason: Some(r),
                    ..
                } => Some(format!("{filename}: {r}")),
                _ => None,
            })
            .unwrap_or_default();
        notes.push(format!(
            "{missing} mesh visual(s) of the URDF are not drawn (only STL files that can be found are read; first: {first})"
        ));
    }
    Ok(out)
}

/// Where a URDF mesh filename points: a `file://` or plain path (relative to the URDF's
/// folder), or `package://PKG/REST`, looked for as REST and PKG/REST below the URDF's
/// folder and its three nearest parents (a package folder is not known here).
pub fn resolve_mesh(urdf_dir: &std::path::Path, filename: &str) -> Option<std::path::PathBuf> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let sub = rest.split_once('/').map_or(rest, |(_, s)| s);
        return urdf_dir
            .ancestors()
            .take(4)
            .flat_map(|d| [d.join(sub), d.join(rest)])
            .find(|p| p.is_file());
    }
    let path = std::path::Path::new(filename.strip_prefix("file://").unwrap_or(filename));
    let p = if path.is_absolute() {
        path.to_path_buf()
    } else {
        urdf_dir.join(path)
    };
    p.is_file().then_some(p)
}

/// Read an STL mesh file of a URDF visual, scaled, in its visual frame (m).
fn read_mesh(
    urdf_dir: &std::path::Path,
    filename: &str,
    scale: [f64; 3],
) -> std::result::Result<TriMesh, String> {
    let path = resolve_mesh(urdf_dir, filename).ok_or_else(|| "file not found".to_string())?;
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    if ext.as_deref() != Some("stl") {
        return Err(format!(
            "{} files are not read (STL only)",
            ext.unwrap_or_else(|| "extension-less".into())
        ));
    }
    // The cap of every input file: a mesh larger than that would make a page no
    // browser opens comfortably.
    let len = std::fs::metadata(&path)
        .map_err(|e| format!("cannot inspect: {e}"))?
        .len();
    if len > crate::fsio::MAX_FILE_BYTES {
        return Err(format!(
            "{len} bytes, more than the {} MiB read from any input file",
            crate::fsio::MAX_FILE_BYTES >> 20
        ));
    }
    let mut f = std::fs::File::open(&path).map_err(|e| format!("cannot open: {e}"))?;
    let m = stl_io::read_stl(&mut f).map_err(|e| format!("not a readable STL file: {e}"))?;
    let n = m.vertices.len();
    let mut triangles = Vec::with_capacity(m.faces.len());
    for t in &m.faces {
        if t.vertices.iter().any(|&v| v >= n) {
            return Err("a triangle names a vertex the file does not have".into());
        }
        triangles.push(t.vertices.map(|v| v as u32));
    }
    let vertices: Vec<[f64; 3]> = m
        .vertices
        .iter()
        .map(|v| {
            [
                f64::from(v[0]) * scale[0],
                f64::from(v[1]) * scale[1],
                f64::from(v[2]) * scale[2],
            ]
        })
        .collect();
    if vertices.iter().flatten().any(|x| !x.is_finite()) {
        return Err("a vertex is not finite".into());
    }
    Ok(TriMesh {
        vertices,
        triangles,
    })
}

/// Whether `link` lies on the chain from `base` (exclusive) to `tip` (inclusive).
fn chain_has(robot: &urdf_rs::Robot, base: &str, tip: &str, link: &str) -> bool {
    let parent: HashMap<&str, &str> = robot
        .joints
        .iter()
        .map(|j| (j.child.link.as_str(), j.parent.link.as_str()))
        .collect();
    let mut cur = tip;
    for _ in 0..robot.links.len() {
        if cur == base {
            return false;
        }
        if cur == link {
            return true;
        }
        match parent.get(cur) {
            Some(p) => cur = p,
            None => return false,
        }
    }
    false
}
