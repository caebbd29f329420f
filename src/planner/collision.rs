//! Collision of the hand's links with the object (docs/model.md, "Shapes"): the URDF's
//! `<collision>` geometry of every link whose pose the hand model knows (links fixed in
//! W, and the links of each finger's chain), posed by forward kinematics at the
//! candidate's placed configuration q, tested against the object's shape at X_WO.
//!
//! The pad's body (the tip link of a finger in contact and every link fixed to it, e.g.
//! the distal link when the URDF's tip is a fixed child link) is not tested: it carries
//! the pad, which touches the object by design, and its collision geometry usually
//! encloses the pad or reaches past it. Links that no finger's chain moves and that are not fixed in W (a finger the
//! hand file does not name) have no known pose and are not tested either.

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

use crate::error::{Error, Result};
use crate::hand::{HandModel, JointKind};
use crate::shape::{NormalMode, Shape, from_urdf_geometry, intersects};

/// One collision element of a link.
#[derive(Debug, Clone)]
struct Element {
    shape: Shape,
    /// X_LG: the element's pose in its link frame.
    x_lg: Isometry3<f64>,
}

/// A link with collision geometry and how its pose follows q.
#[derive(Debug, Clone)]
struct Link {
    name: String,
    /// The finger whose chain moves it, `None` for a link fixed in W.
    finger: Option<usize>,
    /// Movable joints of that chain above the link (0: fixed in W).
    segment: usize,
    /// X from the frame after the `segment`-th movable joint (W for 0) to the link.
    x_seg_l: Isometry3<f64>,
    elements: Vec<Element>,
}

/// The hand's collision geometry, built once per scenario from its URDF.
#[derive(Debug, Clone, Default)]
pub struct HandCollision {
    links: Vec<Link>,
    /// Collision elements that could not be used (a mesh file missing or refused),
    /// each with the link and why: reported, never silently dropped.
    pub skipped: Vec<String>,
}

fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = p.xyz.0;
    let [r, pi, yaw] = p.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, pi, yaw),
    )
}

fn movable(j: &urdf_rs::Joint) -> bool {
    matches!(
        j.joint_type,
        urdf_rs::JointType::Revolute
            | urdf_rs::JointType::Continuous
            | urdf_rs::JointType::Prismatic
    )
}

impl HandCollision {
    /// The collision geometry of the hand `model` built from the URDF at `urdf` (read
    /// and validated again, through the project's reader). Errors name the URDF.
    pub fn from_urdf(model: &HandModel, urdf: &Path) -> Result<Self> {
        let robot = crate::hand::read_urdf(urdf)?;
        let parent: HashMap<&str, &urdf_rs::Joint> = robot
            .joints
            .iter()
            .map(|j| (j.child.link.as_str(), j))
            .collect();
        // Joints from the root to `link`, root first.
        let up = |link: &str| {
            let mut chain = Vec::new();
            let mut at = link;
            while let Some(j) = parent.get(at) {
                chain.push(*j);
                at = j.parent.link.as_str();
                if chain.len() > robot.joints.len() {
                    break;
                }
            }
            chain.reverse();
            chain
        };
        // Where each link's pose comes from: (finger, segment, X_seg_L).
        let mut placement: HashMap<String, (Option<usize>, usize, Isometry3<f64>)> = HashMap::new();
        for link in &robot.links {
            let chain = up(&link.name);
            if chain.iter().all(|j| !movable(j)) {
                let x = chain
                    .iter()
                    .fold(Isometry3::identity(), |x, j| x * pose(&j.origin));
                placement.insert(link.name.clone(), (None, 0, x));
            }
        }
        for (k, finger) in model.fingers.iter().enumerate() {
            let chain = up(&finger.tip_link);
            let mut x = Isometry3::identity();
            let mut segment = 0;
            for j in chain {
                x *= pose(&j.origin);
                if movable(j) {
                    let expected = finger.joints.get(segment).map(|c| c.name.as_str());
                    if expected != Some(j.name.as_str()) {
                        return Err(Error::Internal(format!(
                            "collision model: finger '{}' joint {segment} is '{}' in the URDF, '{:?}' in the hand model",
                            finger.name, j.name, expected
                        )));
                    }
                    segment += 1;
                    x = Isometry3::identity();
                }
                placement
                    .entry(j.child.link.clone())
                    .or_insert((Some(k), segment, x));
            }
        }
        let mut out = HandCollision::default();
        for link in &robot.links {
            let Some(&(finger, segment, x_seg_l)) = placement.get(&link.name) else {
                continue;
            };
            let mut elements = Vec::new();
            for (c, col) in link.collision.iter().enumerate() {
                let field = format!("link '{}' collision[{c}]", link.name);
                match from_urdf_geometry(&col.geometry, urdf, &field, NormalMode::Face) {
                    Ok((shape, _)) => elements.push(Element {
                        shape,
                        x_lg: pose(&col.origin),
                    }),
                    Err(e) => out.skipped.push(format!("{field}: {e}")),
                }
            }
            if !elements.is_empty() {
                out.links.push(Link {
                    name: link.name.clone(),
                    finger,
                    segment,
                    x_seg_l,
                    elements,
                });
            }
        }
        Ok(out)
    }

    /// Number of links with collision geometry.
    pub fn n_links(&self) -> usize {
        self.links.len()
    }

    /// The first link (in URDF order) whose collision geometry intersects `object` at
    /// X_WO `x_wo` at the configuration `q` (touching counts), skipping the pad bodies
    /// (the tip link and the links fixed to it) of the fingers in `contact_fingers`. `None` when the hand is clear.
    pub fn first_hit(
        &self,
        model: &HandModel,
        q: &[f64],
        contact_fingers: &[usize],
        object: &Shape,
        x_wo: &Isometry3<f64>,
    ) -> Result<Option<String>> {
        // Frames after each movable joint, per finger (index 0: W).
        let mut frames: Vec<Vec<Isometry3<f64>>> = Vec::with_capacity(model.fingers.len());
        for f in &model.fingers {
            let mut x = Isometry3::identity();
            let mut seg = Vec::with_capacity(f.joints.len() + 1);
            seg.push(x);
            for j in &f.joints {
                let v = j.multiplier * q[j.var] + j.offset;
                let motion = match j.kind {
                    JointKind::Revolute => Isometry3::from_parts(
                        Translation3::identity(),
                        UnitQuaternion::from_axis_angle(&j.axis_j, v),
                    ),
                    JointKind::Prismatic => Isometry3::from_parts(
                        Translation3::from(j.axis_j.into_inner() * v),
                        UnitQuaternion::identity(),
                    ),
                };
                x = x * j.x_prev_j * motion;
                seg.push(x);
            }
            frames.push(seg);
        }
        for link in &self.links {
            // The pad's own rigid body: the tip link and every link fixed to it (the
            // distal link and the tip link of a URDF that puts the tip on a fixed joint).
            let pad_body = link.finger.is_some_and(|k| {
                contact_fingers.contains(&k) && link.segment == model.fingers[k].joints.len()
            });
            if pad_body {
                continue;
            }
            let x_wl = match link.finger {
                None => link.x_seg_l,
                Some(k) => frames[k][link.segment] * link.x_seg_l,
            };
            for e in &link.elements {
                if intersects(&e.shape, &(x_wl * e.x_lg), object, x_wo)? {
                    return Ok(Some(link.name.clone()));
                }
            }
        }
        Ok(None)
    }

    /// The pose X_WL of link `name` at `q`, when the model knows it (for tests).
    pub fn link_pose(&self, model: &HandModel, q: &[f64], name: &str) -> Option<Isometry3<f64>> {
        let link = self.links.iter().find(|l| l.name == name)?;
        match link.finger {
            None => Some(link.x_seg_l),
            Some(k) => {
                let f = &model.fingers[k];
                let mut x = Isometry3::identity();
                for j in &f.joints[..link.segment] {
                    let v = j.multiplier * q[j.var] + j.offset;
                    let motion = match j.kind {
                        JointKind::Revolute => Isometry3::from_parts(
                            Translation3::identity(),
                            UnitQuaternion::from_axis_angle(&j.axis_j, v),
                        ),
                        JointKind::Prismatic => Isometry3::from_parts(
                            Translation3::from(j.axis_j.into_inner() * v),
                            UnitQuaternion::identity(),
                        ),
                    };
                    x = x * j.x_prev_j * motion;
                }
                Some(x * link.x_seg_l)
            }
        }
    }
}
