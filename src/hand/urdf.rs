//! Building a [`HandModel`] from a URDF file and a list of fingers.
//!
//! W is the URDF root link. Each finger is the serial chain from W to its tip link; the
//! joints between W and the finger's base link must be fixed (the palm is fixed in W),
//! the movable joints between base and tip are the finger's. Revolute, continuous,
//! prismatic and fixed joints are supported; a mimic joint follows its source joint
//! (value = multiplier * source + offset, URDF defaults 1 and 0) and is not a variable of
//! its own. Floating, planar and spherical joints on a finger's chain are refused.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use super::model::{
    ChainJoint, Finger, HandModel, JointKind, JointVar, MAX_FINGERS, MAX_JOINT_VALUE, MAX_LENGTH,
    MAX_MIMIC_DEPTH, MIMIC_MULTIPLIER_RANGE, Pad,
};
use crate::error::{Error, Result, Source};

/// What the caller says about one finger before the URDF is read.
#[derive(Debug, Clone)]
pub struct FingerSpec {
    /// Finger name, unique in the hand.
    pub name: String,
    /// URDF link the finger is mounted on (S_k).
    pub base_link: String,
    /// URDF link the pad is fixed in (T_k).
    pub tip_link: String,
    /// The pad.
    pub pad: Pad,
}

/// Read and parse a URDF file (a regular file of at most [`crate::fsio::MAX_FILE_BYTES`]).
/// Errors name the file.
pub fn read_urdf(path: &Path) -> Result<urdf_rs::Robot> {
    parse_urdf(&crate::fsio::read_text(path)?, path)
}

/// Parse the URDF `text` of the file `path` (named in errors). A malformed document's
/// error adds the line to blame where the crate's URDF diagnosis finds one, since urdf-rs
/// reports most XML and number errors without a position. A document nested deeper
/// than [`MAX_XML_DEPTH`] is refused before the XML parser sees it: that parser
/// recurses once per level and would overflow the stack.
pub fn parse_urdf(text: &str, path: &Path) -> Result<urdf_rs::Robot> {
    if let Some(at) = super::urdf_hint::too_deep(text) {
        return Err(Error::input(path, "URDF", format!("nested too deep: {at}")));
    }
    urdf_rs::read_from_string(text).map_err(|e| {
        let message = match super::urdf_hint::diagnose(text) {
            Some(h) => format!("malformed URDF: {e}; at {h}"),
            None => format!("malformed URDF: {e}"),
        };
        Error::input(path, "URDF", message)
    })
}

/// Deepest element nesting accepted in a URDF (real ones nest 4 to 8 deep).
pub const MAX_XML_DEPTH: usize = super::urdf_hint::MAX_DEPTH;

/// Pose of a URDF `<origin>` as an isometry (URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll)).
fn pose_to_isometry(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = pose.xyz.0;
    let [r, p, yaw] = pose.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, p, yaw),
    )
}

/// The kinematic tree of a URDF, checked to be one: every link declared once, every
/// joint named once and joining two declared, distinct links, every link with at most
/// one parent joint, exactly one root, and every link reachable from it (so no cycle,
/// attached or detached). Links that no finger uses are fine; links cut off from the
/// root are refused, since their poses are undefined.
#[derive(Debug, Clone)]
pub struct UrdfTree<'a> {
    /// The root link: frame W.
    pub root: &'a str,
    /// Every link's name.
    pub links: HashSet<&'a str>,
    /// Each link's parent joint (an index into `robot.joints`); the root has none.
    pub parent_joint: HashMap<&'a str, usize>,
    /// Each joint's index in `robot.joints`, by name.
    pub joint_by_name: HashMap<&'a str, usize>,
}

impl UrdfTree<'_> {
    /// The links from the root down to `link`, root first (`link` must be in the tree).
    pub fn chain<'r>(&self, robot: &'r urdf_rs::Robot, link: &'r str) -> Vec<&'r str> {
        let mut out = vec![link];
        let mut l = link;
        // At most one step per link: the tree has no cycle.
        while let Some(&ji) = self.parent_joint.get(l) {
            l = robot.joints[ji].parent.link.as_str();
            out.push(l);
            if out.len() > self.links.len() {
                break;
            }
        }
        out.reverse();
        out
    }

    /// The leaf links (no child joint), in the URDF's order: the likely fingertips.
    pub fn leaves<'r>(&self, robot: &'r urdf_rs::Robot) -> Vec<&'r str> {
        let parents: HashSet<&str> = robot
            .joints
            .iter()
            .map(|j| j.parent.link.as_str())
            .collect();
        robot
            .links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|l| !parents.contains(l))
            .collect()
    }
}

/// At most this many names in one error message; a hostile URDF can have 100,000.
const MAX_NAMES_SHOWN: usize = 10;

/// `names` quoted and joined, the first [`MAX_NAMES_SHOWN`] only.
fn name_list<S: AsRef<str>>(names: &[S]) -> String {
    let mut s: Vec<String> = names
        .iter()
        .take(MAX_NAMES_SHOWN)
        .map(|n| format!("'{}'", n.as_ref()))
        .collect();
    if names.len() > MAX_NAMES_SHOWN {
        s.push(format!("and {} more", names.len() - MAX_NAMES_SHOWN));
    }
    s.join(", ")
}

/// Check that `robot` is a tree (see [`UrdfTree`]) and index it. `source` names the
/// URDF in errors, which name the joint or link at fault. Linear in the URDF's size,
/// and done before any walk along the tree, which a self-loop or a cycle would make
/// endless.
pub fn urdf_tree<'a>(robot: &'a urdf_rs::Robot, source: &Source) -> Result<UrdfTree<'a>> {
    let err = |field: String, msg: String| Error::input(source.clone(), field, msg);
    let mut links: HashSet<&str> = HashSet::with_capacity(robot.links.len());
    for l in &robot.links {
        if !links.insert(l.name.as_str()) {
            return Err(err(
                format!("link '{}'", l.name),
                "link declared twice".into(),
            ));
        }
    }
    let mut parent_joint: HashMap<&str, usize> = HashMap::with_capacity(robot.joints.len());
    let mut joint_by_name: HashMap<&str, usize> = HashMap::with_capacity(robot.joints.len());
    for (i, j) in robot.joints.iter().enumerate() {
        let field = format!("joint '{}'", j.name);
        if joint_by_name.insert(j.name.as_str(), i).is_some() {
            return Err(err(field, "joint declared twice".into()));
        }
        for l in [&j.parent.link, &j.child.link] {
            if !links.contains(l.as_str()) {
                return Err(err(
                    field.clone(),
                    format!("refers to link '{l}', which does not exist"),
                ));
            }
        }
        if j.parent.link == j.child.link {
            return Err(err(
                field,
                format!(
                    "joins link '{}' to itself (parent = child); a joint joins a parent link to a different child link",
                    j.child.link
                ),
            ));
        }
        if let Some(&prev) = parent_joint.get(j.child.link.as_str()) {
            return Err(err(
                field,
                format!(
                    "link '{}' has two parent joints, '{}' and '{}'; in a URDF tree every link has at most one",
                    j.child.link, robot.joints[prev].name, j.name
                ),
            ));
        }
        parent_joint.insert(j.child.link.as_str(), i);
    }
    let roots: Vec<&str> = robot
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|l| !parent_joint.contains_key(l))
        .collect();
    if roots.len() > 1 || robot.links.is_empty() {
        return Err(err(
            "links".into(),
            format!(
                "expected exactly one root link (a link no joint has as child), found {}: {}",
                roots.len(),
                name_list(&roots)
            ),
        ));
    }
    // Every link reachable from the root, by a search down the child joints.
    let mut children: HashMap<&str, Vec<&str>> = HashMap::new();
    for j in &robot.joints {
        children
            .entry(j.parent.link.as_str())
            .or_default()
            .push(j.child.link.as_str());
    }
    let mut reached: HashSet<&str> = HashSet::with_capacity(robot.links.len());
    let mut todo: Vec<&str> = roots.clone();
    while let Some(l) = todo.pop() {
        if reached.insert(l) {
            todo.extend(children.get(l).into_iter().flatten());
        }
    }
    if let Some(cut) = robot
        .links
        .iter()
        .map(|l| l.name.as_str())
        .find(|l| !reached.contains(l))
    {
        // With one parent per link and no way up to the root, the walk up from `cut`
        // must come back to a link it passed: that loop is the cycle to name.
        let mut seen: HashMap<&str, usize> = HashMap::new();
        let mut walk: Vec<usize> = Vec::new();
        let mut l = cut;
        while let Some(&ji) = parent_joint.get(l) {
            if let Some(&at) = seen.get(l) {
                let cycle: Vec<&str> = walk[at..]
                    .iter()
                    .rev()
                    .map(|&ji| robot.joints[ji].name.as_str())
                    .collect();
                return Err(err(
                    format!("joint '{}'", cycle[0]),
                    format!(
                        "joints {} form a cycle (link '{l}' is its own ancestor), {}; a URDF must be a tree",
                        name_list(&cycle),
                        roots.first().map_or(
                            "and no link is left without a parent joint to be the root".to_string(),
                            |r| format!("cut off from the root link '{r}'")
                        )
                    ),
                ));
            }
            seen.insert(l, walk.len());
            walk.push(ji);
            l = robot.joints[ji].parent.link.as_str();
        }
        // Unreachable: roots.len() == 1 and l has no parent, so l is that root.
        return Err(Error::Internal(format!(
            "link '{cut}' was not reached from the root but leads up to it"
        )));
    }
    Ok(UrdfTree {
        root: roots[0],
        links,
        parent_joint,
        joint_by_name,
    })
}

/// The hand of a bare URDF `file` with one finger per tip: `tips` are (link, pad
/// centre p_TP in that link's frame, m), each finger named after its link and mounted on
/// the URDF root `root` (frame W), with a default pad. The hand is named after the
/// robot, or the file's stem when the URDF names none. Errors name finger `i` as
/// `{field}[i] (link)` (`--tips` on the command line, `tips` in an API). The links are
/// expected to be in the URDF (callers check, to say what the candidates are).
pub fn hand_from_tips(
    robot: &urdf_rs::Robot,
    root: &str,
    file: &Path,
    tips: &[(String, [f64; 3])],
    field: &str,
) -> Result<HandModel> {
    let specs: Vec<FingerSpec> = tips
        .iter()
        .map(|(link, p)| FingerSpec {
            name: link.clone(),
            base_link: root.to_string(),
            tip_link: link.clone(),
            pad: Pad {
                p_tpad: *p,
                ..Pad::default()
            },
        })
        .collect();
    let name = if robot.name.is_empty() {
        file.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    } else {
        robot.name.clone()
    };
    build_hand(&name, robot, &Source::from(file), &specs, &|i| {
        format!("{field}[{i}] ({})", specs[i].tip_link)
    })
}

/// Build the hand model for `fingers` on `robot`. `source` names the URDF in errors;
/// `finger_field` gives the field prefix used for finger `i` in errors (for example
/// `finger[0]` in a hand file or `--tips` on the command line).
pub fn build_hand(
    name: &str,
    robot: &urdf_rs::Robot,
    source: &Source,
    fingers: &[FingerSpec],
    finger_field: &dyn Fn(usize) -> String,
) -> Result<HandModel> {
    let err = |field: String, msg: String| Error::input(source.clone(), field, msg);

    if fingers.len() > MAX_FINGERS {
        return Err(err(
            finger_field(MAX_FINGERS),
            format!(
                "{} fingers: a hand may have at most {MAX_FINGERS}",
                fingers.len()
            ),
        ));
    }
    let tree = urdf_tree(robot, source)?;
    for j in &robot.joints {
        validate_joint(j).map_err(|m| err(format!("joint '{}'", j.name), m))?;
    }
    let (link_set, parent_joint, joint_by_name) =
        (&tree.links, &tree.parent_joint, &tree.joint_by_name);

    // Resolve a joint to (source joint index, multiplier, offset), following mimics.
    let resolve = |start: usize| -> std::result::Result<(usize, f64, f64), String> {
        let (mut idx, mut m, mut o) = (start, 1.0f64, 0.0f64);
        for _ in 0..=MAX_MIMIC_DEPTH {
            let j = &robot.joints[idx];
            let Some(mimic) = &j.mimic else {
                return Ok((idx, m, o));
            };
            let Some(&src) = joint_by_name.get(mimic.joint.as_str()) else {
                return Err(format!(
                    "mimics joint '{}', which does not exist",
                    mimic.joint
                ));
            };
            if src == idx {
                return Err(format!("joint '{}' mimics itself", j.name));
            }
            let (mm, mo) = (mimic.multiplier.unwrap_or(1.0), mimic.offset.unwrap_or(0.0));
            if !mm.is_finite() || !mo.is_finite() {
                return Err("mimic multiplier and offset must be finite".into());
            }
            if kind_of(&robot.joints[src].joint_type) != kind_of(&j.joint_type) {
                return Err(format!(
                    "mimics joint '{}', which is of another type",
                    mimic.joint
                ));
            }
            // value_j = mm * value_src + mo, value_src = m' q + o'. m is within the
            // range and o within the bound before this step, so neither product
            // overflows to NaN; an infinite result fails the checks below.
            o += m * mo;
            m *= mm;
            let (lo, hi) = MIMIC_MULTIPLIER_RANGE;
            if !(lo..=hi).contains(&m.abs()) {
                return Err(format!(
                    "the multiplier {m:e} composed along the mimics from '{}' to '{}' is outside [{lo:e}, {hi:e}] in magnitude (this multiplier: {mm:e})",
                    robot.joints[start].name, robot.joints[src].name
                ));
            }
            if o.is_nan() || o.abs() > MAX_JOINT_VALUE {
                return Err(format!(
                    "the offset {o:e} composed along the mimics from '{}' to '{}' is beyond {MAX_JOINT_VALUE:e} (rad or m) in magnitude (this offset: {mo:e})",
                    robot.joints[start].name, robot.joints[src].name
                ));
            }
            idx = src;
        }
        Err(format!(
            "follows more than {MAX_MIMIC_DEPTH} mimics in a row (a mimic of a mimic of ...), or the mimics form a cycle"
        ))
    };

    let mut var_of: HashMap<usize, usize> = HashMap::new();
    let mut vars: Vec<JointVar> = Vec::new();
    let mut out_fingers = Vec::with_capacity(fingers.len());
    let mut seen_names: HashMap<&str, usize> = HashMap::new();

    for (fi, spec) in fingers.iter().enumerate() {
        let ff = finger_field(fi);
        if let Some(prev) = seen_names.insert(spec.name.as_str(), fi) {
            return Err(err(
                format!("{ff}.name"),
                format!(
                    "finger name '{}' is used twice (also by {})",
                    spec.name,
                    finger_field(prev)
                ),
            ));
        }
        for (field, link) in [("base", &spec.base_link), ("tip", &spec.tip_link)] {
            if !link_set.contains(link.as_str()) {
                return Err(err(
                    format!("{ff}.{field}"),
                    format!("link '{link}' is not in the URDF"),
                ));
            }
        }
        // Walk from the tip up to the root.
        let mut path: Vec<usize> = Vec::new(); // joints, tip to root
        let mut link = spec.tip_link.as_str();
        let mut base_depth = None;
        loop {
            if link == spec.base_link {
                base_depth = Some(path.len());
            }
            match parent_joint.get(link) {
                Some(&ji) => {
                    path.push(ji);
                    link = robot.joints[ji].parent.link.as_str();
                }
                None => break,
            }
        }
        let Some(base_depth) = base_depth else {
            return Err(err(
                format!("{ff}.tip"),
                format!(
                    "tip link '{}' is not below base link '{}': there is no chain from base to tip",
                    spec.tip_link, spec.base_link
                ),
            ));
        };
        if base_depth == 0 {
            return Err(err(
                format!("{ff}.tip"),
                format!("tip link '{}' is the base link itself", spec.tip_link),
            ));
        }
        path.reverse(); // root to tip
        let n_above_base = path.len() - base_depth;
        for &ji in &path[..n_above_base] {
            let j = &robot.joints[ji];
            if !matches!(j.joint_type, urdf_rs::JointType::Fixed) {
                return Err(err(
                    format!("{ff}.base"),
                    format!(
                        "joint '{}' between the URDF root and base link '{}' is not fixed; a finger's base must be fixed in the palm",
                        j.name, spec.base_link
                    ),
                ));
            }
        }

        // A set, not a scan of the path per joint: a hostile chain of 100,000 joints
        // would make that quadratic.
        let below_base: HashSet<usize> = path[n_above_base..].iter().copied().collect();
        let mut chain = Vec::new();
        let mut x_acc = Isometry3::identity();
        let mut own_vars: Vec<usize> = Vec::new();
        let mut owned: HashSet<usize> = HashSet::new();
        for &ji in &path {
            let j = &robot.joints[ji];
            x_acc *= pose_to_isometry(&j.origin);
            let Some(kind) = kind_of(&j.joint_type) else {
                if matches!(j.joint_type, urdf_rs::JointType::Fixed) {
                    continue;
                }
                return Err(err(
                    format!("joint '{}'", j.name),
                    format!(
                        "joint type {:?} is not supported on a finger (revolute, continuous, prismatic, fixed)",
                        j.joint_type
                    ),
                ));
            };
            let (src, m, o) =
                resolve(ji).map_err(|m| err(format!("joint '{}'.mimic", j.name), m))?;
            let var = match var_of.get(&src) {
                Some(&v) => v,
                None => {
                    let s = &robot.joints[src];
                    let (lower, upper) = limits_of(s);
                    let effort = if s.limit.effort > 0.0 {
                        s.limit.effort
                    } else {
                        f64::INFINITY
                    };
                    vars.push(JointVar {
                        name: s.name.clone(),
                        kind,
                        lower,
                        upper,
                        effort,
                        velocity: s.limit.velocity,
                    });
                    var_of.insert(src, vars.len() - 1);
                    vars.len() - 1
                }
            };
            if src != ji {
                // The mimic joint's own limits bound the source variable too.
                let (lo, hi) = limits_of(j);
                let (a, b) = ((lo - o) / m, (hi - o) / m);
                let (a, b) = if m < 0.0 { (b, a) } else { (a, b) };
                let v = &mut vars[var];
                v.lower = v.lower.max(a);
                v.upper = v.upper.min(b);
                if v.lower > v.upper {
                    return Err(err(
                        format!("joint '{}'.limit", j.name),
                        format!(
                            "the limits of mimic joint '{}' and of its source '{}' do not overlap",
                            j.name, v.name
                        ),
                    ));
                }
            }
            chain.push(ChainJoint {
                name: j.name.clone(),
                x_prev_j: x_acc,
                axis_j: unit_axis(j.axis.xyz.0),
                kind,
                var,
                multiplier: m,
                offset: o,
            });
            // The finger owns (holds the servo of) a variable whose source joint is on
            // its own chain; a mimic of another finger's joint is driven from there.
            if below_base.contains(&src) && owned.insert(var) {
                own_vars.push(var);
            }
            x_acc = Isometry3::identity();
        }
        out_fingers.push(Finger {
            name: spec.name.clone(),
            base_link: spec.base_link.clone(),
            tip_link: spec.tip_link.clone(),
            joints: chain,
            x_last_t: x_acc,
            own_vars,
            pad: spec.pad.clone(),
            structural_compliance: 0.0,
            contact: crate::contact::ContactModel::Point,
        });
    }
    let max_chain_len = out_fingers
        .iter()
        .map(|f| f.joints.len())
        .max()
        .unwrap_or(0);
    let nq = vars.len();
    Ok(HandModel {
        name: name.to_string(),
        fingers: out_fingers,
        joints: vars,
        kp: vec![f64::NAN; nq],
        max_chain_len,
    })
}

fn kind_of(t: &urdf_rs::JointType) -> Option<JointKind> {
    match t {
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => Some(JointKind::Revolute),
        urdf_rs::JointType::Prismatic => Some(JointKind::Prismatic),
        _ => None,
    }
}

fn limits_of(j: &urdf_rs::Joint) -> (f64, f64) {
    match j.joint_type {
        urdf_rs::JointType::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
        _ => (j.limit.lower, j.limit.upper),
    }
}

/// The unit vector along `a`, scaled by its largest component first so that the norm
/// of an axis like (1e300, 1e300, 0) does not overflow to infinity (which would make
/// the "unit" axis zero and the joint's rotation a non-unit quaternion). `a` must be
/// finite and not zero ([`validate_joint`]).
fn unit_axis(a: [f64; 3]) -> Unit<Vector3<f64>> {
    let big = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    Unit::new_normalize(Vector3::from(a) / big)
}

/// Checks that do not depend on the chain: a finite origin within [`MAX_LENGTH`], a
/// usable axis, limits within [`MAX_JOINT_VALUE`], and bounded mimic parameters.
fn validate_joint(j: &urdf_rs::Joint) -> std::result::Result<(), String> {
    if j.origin
        .xyz
        .0
        .iter()
        .chain(j.origin.rpy.0.iter())
        .any(|v| !v.is_finite())
    {
        return Err("origin has a non-finite value".into());
    }
    if let Some(v) = j.origin.xyz.0.iter().find(|v| v.abs() > MAX_LENGTH) {
        return Err(format!(
            "origin xyz has {v:e} m, beyond {MAX_LENGTH:e} m in magnitude; a hand is not that large (unit error?)"
        ));
    }
    if kind_of(&j.joint_type).is_none() {
        return Ok(());
    }
    let a = j.axis.xyz.0;
    let big = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // The norm from the scaled axis: |a| = big * |a / big| cannot overflow on the way.
    let norm = if big > 0.0 && big.is_finite() {
        big * (Vector3::from(a) / big).norm()
    } else {
        0.0
    };
    if a.iter().any(|v| !v.is_finite()) || norm < 1e-12 {
        return Err(format!(
            "axis ({} {} {}) is zero or not finite; a revolute or prismatic joint needs a finite non-zero <axis xyz>",
            a[0], a[1], a[2]
        ));
    }
    let l = &j.limit;
    if !matches!(j.joint_type, urdf_rs::JointType::Continuous) {
        let (lo, hi) = (l.lower, l.upper);
        // urdf-rs reads a missing <limit> as all zeros: a joint that cannot move, which
        // is never what a revolute or prismatic joint of a finger means (the URDF
        // specification requires the element for both).
        if lo == 0.0 && hi == 0.0 && l.effort == 0.0 && l.velocity == 0.0 {
            return Err(format!(
                "{:?} joint has no <limit> (or an all-zero one): give <limit lower upper effort velocity>, rad or m",
                j.joint_type
            ));
        }
        if lo.is_nan() || hi.is_nan() || lo > hi {
            return Err(format!("limit lower {lo} > upper {hi}, or not a number"));
        }
        // An unbounded revolute joint is `continuous`; an infinite bound would put the
        // mid-range start of inverse kinematics at infinity, and a huge one overflows
        // the range upper - lower.
        if !lo.is_finite() || !hi.is_finite() {
            return Err(format!(
                "limit [{lo}, {hi}] must be finite (an unbounded revolute joint is type=\"continuous\")"
            ));
        }
        if lo.abs() > MAX_JOINT_VALUE || hi.abs() > MAX_JOINT_VALUE {
            return Err(format!(
                "limit [{lo:e}, {hi:e}] is beyond {MAX_JOINT_VALUE:e} (rad or m) in magnitude (an unbounded revolute joint is type=\"continuous\")"
            ));
        }
    }
    if l.effort.is_nan() || l.effort < 0.0 {
        return Err(format!(
            "limit effort {} is negative or not a number",
            l.effort
        ));
    }
    if !l.velocity.is_finite() || l.velocity < 0.0 {
        return Err(format!(
            "limit velocity {} is negative or not a finite number (rad/s or m/s)",
            l.velocity
        ));
    }
    if let Some(m) = &j.mimic {
        // value = multiplier * source + offset: a zero multiplier would freeze the joint
        // and turn the mimic's limits into 0/0 bounds on its source.
        if m.multiplier == Some(0.0) {
            return Err(format!(
                "mimic of '{}' has multiplier 0: the joint would not move; make it fixed instead",
                m.joint
            ));
        }
    }
    Ok(())
}
