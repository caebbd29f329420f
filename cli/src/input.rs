//! What the user names on the command line: the hand (a hand description file, or a
//! bare URDF with `--tips`) and the joint configuration `--q`.

use std::path::{Path, PathBuf};

use graspwell::error::{Error, Result, Source};
use graspwell::hand::{
    HandModel, MAX_LENGTH, UrdfTree, check_configuration, load_hand, read_urdf, urdf_tree,
};

/// A hand loaded for a command.
#[derive(Debug)]
pub(crate) struct Hand {
    pub model: HandModel,
    /// The file named on the command line.
    pub file: PathBuf,
    /// The URDF behind the hand (the same file for a bare URDF).
    pub urdf: PathBuf,
    /// True for a bare URDF with `--tips`: no pads, gains or friction.
    pub bare: bool,
}

/// A bare URDF is recognised by `--tips`; these extensions without `--tips` are an
/// error rather than an attempt to parse XML as TOML.
fn looks_like_urdf(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf") || e.eq_ignore_ascii_case("xml"))
}

/// Load the hand named by `file` (and `tips`, for a bare URDF).
pub(crate) fn load(file: &Path, tips: Option<&str>) -> Result<Hand> {
    match tips {
        None if looks_like_urdf(file) => {
            // A user inspecting an unfamiliar URDF needs the candidates to pick from.
            let candidates = match read_urdf(file).and_then(|robot| {
                let tree = urdf_tree(&robot, &Source::from(file))?;
                Ok(candidate_tips(&robot, &tree))
            }) {
                Ok(c) => format!("; {c}"),
                Err(e) => format!(" (and the URDF does not load: {e})"),
            };
            Err(Error::input(
                Source::CommandLine,
                "--tips",
                format!(
                    "{} is a URDF: name its fingertips with --tips LINK[@x:y:z],... or give a hand description file (.toml){candidates}",
                    file.display()
                ),
            ))
        }
        None => {
            let h = load_hand(file)?;
            Ok(Hand {
                model: h.model,
                file: h.path,
                urdf: h.urdf_path,
                bare: false,
            })
        }
        Some(_)
            if file
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("toml")) =>
        {
            Err(Error::input(
                Source::CommandLine,
                "--tips",
                format!(
                    "{} is a hand description file, which names its fingers itself; --tips is for a bare URDF",
                    file.display()
                ),
            ))
        }
        Some(tips) => load_bare(file, tips),
    }
}

/// A bare URDF: each tip becomes a finger named after its link, mounted on the root.
fn load_bare(file: &Path, tips: &str) -> Result<Hand> {
    let tips = parse_tips(tips)?;
    let robot = read_urdf(file)?;
    // W is the root; the tree is checked here so that the candidates below can be
    // listed along it.
    let tree = urdf_tree(&robot, &Source::from(file))?;
    let root = tree.root.to_string();
    for (i, t) in tips.iter().enumerate() {
        if !tree.links.contains(t.link.as_str()) {
            return Err(Error::input(
                Source::CommandLine,
                format!("--tips[{i}]"),
                format!(
                    "link '{}' is not in {}; {}",
                    t.link,
                    file.display(),
                    candidate_tips(&robot, &tree)
                ),
            ));
        }
    }
    let tips: Vec<(String, [f64; 3])> = tips.into_iter().map(|t| (t.link, t.p_tp)).collect();
    let model = graspwell::hand::hand_from_tips(&robot, &root, file, &tips, "--tips")?;
    Ok(Hand {
        model,
        file: file.to_path_buf(),
        urdf: file.to_path_buf(),
        bare: true,
    })
}

/// At most this many candidate tips are listed; at most this many links of a chain.
const MAX_TIPS_SHOWN: usize = 20;
const MAX_CHAIN_SHOWN: usize = 8;

/// The leaf links of a URDF (the likely fingertips), then each one's chain of links
/// from the root, for messages: "candidate tip links (the leaf links): a, b; their
/// chains from the root 'r': r > x > a; r > b". Long lists and chains are cut short,
/// since a URDF can have thousands of links.
fn candidate_tips(robot: &urdf_rs::Robot, tree: &UrdfTree) -> String {
    let leaves = tree.leaves(robot);
    let more = if leaves.len() > MAX_TIPS_SHOWN {
        format!(", and {} more", leaves.len() - MAX_TIPS_SHOWN)
    } else {
        String::new()
    };
    let shown = &leaves[..leaves.len().min(MAX_TIPS_SHOWN)];
    let chains: Vec<String> = shown
        .iter()
        .map(|&leaf| {
            let chain = tree.chain(robot, leaf);
            if chain.len() > MAX_CHAIN_SHOWN {
                format!(
                    "{} > ... > {} ({} links)",
                    chain[..2].join(" > "),
                    chain[chain.len() - 3..].join(" > "),
                    chain.len()
                )
            } else {
                chain.join(" > ")
            }
        })
        .collect();
    format!(
        "candidate tip links (the leaf links): {}{more}; their chains from the root '{}': {}",
        shown.join(", "),
        tree.root,
        chains.join("; ")
    )
}

/// One `--tips` entry: a point fixed in a link.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Tip {
    pub link: String,
    /// The point in the link's frame (m).
    pub p_tp: [f64; 3],
}

/// Parse `LINK[@x:y:z],LINK2,...` (coordinates in m, in the link's frame).
pub(crate) fn parse_tips(s: &str) -> Result<Vec<Tip>> {
    let bad =
        |i: usize, msg: String| Error::input(Source::CommandLine, format!("--tips[{i}]"), msg);
    let mut out = Vec::new();
    for (i, item) in s.split(',').enumerate() {
        let item = item.trim();
        let (link, point) = match item.rsplit_once('@') {
            Some((l, p)) => (l.trim(), Some(p)),
            None => (item, None),
        };
        if link.is_empty() {
            return Err(bad(
                i,
                format!("'{item}' has no link name; expected LINK or LINK@x:y:z (m)"),
            ));
        }
        let mut p_tp = [0.0; 3];
        if let Some(p) = point {
            let parts: Vec<&str> = p.split(':').collect();
            if parts.len() != 3 {
                return Err(bad(
                    i,
                    format!(
                        "point '{p}' of link '{link}' has {} coordinates; expected x:y:z (m)",
                        parts.len()
                    ),
                ));
            }
            for (c, part) in parts.iter().enumerate() {
                let v: f64 = part.trim().parse().map_err(|_| {
                    bad(
                        i,
                        format!("coordinate '{part}' of link '{link}' is not a number; expected x:y:z (m)"),
                    )
                })?;
                if !v.is_finite() {
                    return Err(bad(
                        i,
                        format!("coordinate {v} of link '{link}' is not a finite length (m)"),
                    ));
                }
                if v.abs() > MAX_LENGTH {
                    return Err(bad(
                        i,
                        format!(
                            "coordinate {v:e} m of link '{link}' is beyond {MAX_LENGTH:e} m in magnitude"
                        ),
                    ));
                }
                p_tp[c] = v;
            }
        }
        if out.len() == graspwell::hand::MAX_FINGERS {
            return Err(bad(
                i,
                format!(
                    "more than {} tips: a hand may have at most {} fingers",
                    graspwell::hand::MAX_FINGERS,
                    graspwell::hand::MAX_FINGERS
                ),
            ));
        }
        out.push(Tip {
            link: link.to_string(),
            p_tp,
        });
    }
    Ok(out)
}

/// A configuration for a command: values in the model's joint order.
#[derive(Debug, Clone)]
pub(crate) struct Configuration {
    pub q: Vec<f64>,
    /// True when `--q` was omitted and the mid-range configuration is used.
    pub mid_range: bool,
    /// Joints outside their limits (the kinematics are computed all the same).
    pub warnings: Vec<String>,
}

/// The configuration from `--q` (or the mid-range one when it is absent).
///
/// Values are given in the printed joint order, or as `name=value` pairs where joints
/// not named take their mid-range value. A mimic joint is not a variable: naming it is
/// refused with a message naming its source joint (its value follows from the source,
/// and accepting both could contradict). Out-of-limit values give warnings, not
/// errors: users debug their hand models with this.
pub(crate) fn configuration(hand: &Hand, q: Option<&str>) -> Result<Configuration> {
    let model = &hand.model;
    let Some(s) = q else {
        return Ok(Configuration {
            q: model.mid_configuration(),
            mid_range: true,
            warnings: Vec::new(),
        });
    };
    let items: Vec<&str> = s.split(',').map(str::trim).collect();
    let q = if items.iter().any(|it| it.contains('=')) {
        named(hand, &items)?
    } else {
        positional(hand, &items)?
    };
    check_configuration(model, &q, false, Source::CommandLine, "--q")?;
    let warnings = model
        .joints
        .iter()
        .zip(&q)
        .filter(|(j, v)| !j.within_limits(**v, 1e-12))
        .map(|(j, v)| {
            format!(
                "--q: joint '{}' value {v} is outside its limits [{}, {}] {}; computing the kinematics anyway",
                j.name,
                super::num(j.lower),
                super::num(j.upper),
                unit(j.kind)
            )
        })
        .collect();
    Ok(Configuration {
        q,
        mid_range: false,
        warnings,
    })
}

pub(crate) fn unit(kind: graspwell::hand::JointKind) -> &'static str {
    match kind {
        graspwell::hand::JointKind::Revolute => "rad",
        graspwell::hand::JointKind::Prismatic => "m",
    }
}

/// The joint order, for messages; the first 50 names of a longer one.
fn joint_list(model: &HandModel) -> String {
    const SHOWN: usize = 50;
    let mut s = model
        .joints
        .iter()
        .take(SHOWN)
        .map(|j| j.name.as_str())
        .collect::<Vec<_>>()
        .join(", ");
    if model.nq() > SHOWN {
        s += &format!(", and {} more", model.nq() - SHOWN);
    }
    s
}

fn parse_value(field: String, text: &str, what: &str) -> Result<f64> {
    text.parse().map_err(|_| {
        Error::input(
            Source::CommandLine,
            field,
            format!("{what} '{text}' is not a number; expected a joint value in rad (revolute) or m (prismatic)"),
        )
    })
}

fn positional(hand: &Hand, items: &[&str]) -> Result<Vec<f64>> {
    let model = &hand.model;
    if items.len() != model.nq() {
        return Err(Error::input(
            Source::CommandLine,
            "--q",
            format!(
                "got {} value{}, but hand '{}' ({}) has {} joints, in this order: {}; give one value per joint, or name=value pairs",
                items.len(),
                if items.len() == 1 { "" } else { "s" },
                model.name,
                hand.file.display(),
                model.nq(),
                joint_list(model)
            ),
        ));
    }
    items
        .iter()
        .enumerate()
        .map(|(i, it)| parse_value(format!("--q[{i}]"), it, "value"))
        .collect()
}

fn named(hand: &Hand, items: &[&str]) -> Result<Vec<f64>> {
    let model = &hand.model;
    let mut q = model.mid_configuration();
    let mut seen = vec![false; model.nq()];
    // Looked up by name, not by a scan per item: both lists can be long.
    let index: std::collections::HashMap<&str, usize> = model
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name.as_str(), i))
        .collect();
    for (i, it) in items.iter().enumerate() {
        let field = format!("--q[{i}]");
        let bad = |msg: String| Error::input(Source::CommandLine, field.clone(), msg);
        let Some((name, value)) = it.split_once('=') else {
            return Err(bad(format!(
                "'{it}' is not name=value; give either all values in the joint order or all as name=value pairs"
            )));
        };
        let name = name.trim();
        let value = parse_value(field.clone(), value.trim(), &format!("value of '{name}'"))?;
        let Some(&v) = index.get(name) else {
            if let Some(cj) = model
                .fingers
                .iter()
                .flat_map(|f| &f.joints)
                .find(|cj| cj.name == name)
            {
                let src = &model.joints[cj.var];
                return Err(bad(format!(
                    "joint '{name}' is a mimic of '{}' (value = {} * {} + {} {}) and follows it; give '{}' instead",
                    src.name,
                    cj.multiplier,
                    src.name,
                    cj.offset,
                    unit(cj.kind),
                    src.name
                )));
            }
            return Err(bad(format!(
                "hand '{}' ({}) has no joint variable '{name}'; its joints are: {}",
                model.name,
                hand.file.display(),
                joint_list(model)
            )));
        };
        if seen[v] {
            return Err(bad(format!("joint '{name}' is given twice")));
        }
        seen[v] = true;
        q[v] = value;
    }
    Ok(q)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tips_parse_links_and_points() {
        let t = parse_tips("a, b.0_tip@0.1:-2e-3:0 ,c").unwrap();
        assert_eq!(t.len(), 3);
        assert_eq!(
            t[0],
            Tip {
                link: "a".into(),
                p_tp: [0.0; 3]
            }
        );
        assert_eq!(t[1].link, "b.0_tip");
        assert_eq!(t[1].p_tp, [0.1, -2e-3, 0.0]);
        for bad in [
            "",
            "a,,b",
            "@1:2:3",
            "a@1:2",
            "a@1:x:3",
            "a@1:inf:3",
            "a@1:1e300:0",
        ] {
            assert!(parse_tips(bad).is_err(), "{bad}");
        }
    }
}
