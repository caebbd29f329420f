//! The public hand URDFs of `../shared/robots/` load, and their counts are those of
//! SOURCES.md. Skipped, with a message, when the folder is absent.

mod common;

use std::collections::HashSet;

use common::{SHARED_ROBOTS, shared_hand, shared_robots_dir};
use graspwell::hand::read_urdf;

/// Every URDF in the folder is one SOURCES.md lists (so a new file is not silently
/// left untested), and every listed one is there.
#[test]
fn shared_folder_holds_exactly_the_listed_urdfs() {
    let Some(dir) = shared_robots_dir("shared_folder_holds_exactly_the_listed_urdfs") else {
        return;
    };
    let mut present: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".urdf"))
        .collect();
    present.sort();
    let mut listed: Vec<String> = SHARED_ROBOTS.iter().map(|r| r.file.to_string()).collect();
    listed.sort();
    assert_eq!(present, listed);
}

#[test]
fn every_shared_urdf_loads_with_the_counts_of_sources_md() {
    let Some(dir) = shared_robots_dir("every_shared_urdf_loads_with_the_counts_of_sources_md")
    else {
        return;
    };
    for r in SHARED_ROBOTS {
        let robot = read_urdf(&dir.join(r.file)).unwrap_or_else(|e| panic!("{e}"));
        // The parse: counts as SOURCES.md's table gives them.
        let movable: Vec<&urdf_rs::Joint> = robot
            .joints
            .iter()
            .filter(|j| !matches!(j.joint_type, urdf_rs::JointType::Fixed))
            .collect();
        let mimic: HashSet<&str> = movable
            .iter()
            .filter(|j| j.mimic.is_some())
            .map(|j| j.name.as_str())
            .collect();
        assert_eq!(robot.links.len(), r.links, "{}: links", r.file);
        assert_eq!(robot.joints.len(), r.joints, "{}: joints", r.file);
        assert_eq!(movable.len(), r.movable, "{}: movable joints", r.file);
        assert_eq!(mimic.len(), r.mimic, "{}: mimic joints", r.file);
        let children: HashSet<&str> = robot.joints.iter().map(|j| j.child.link.as_str()).collect();
        let roots: Vec<&str> = robot
            .links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|l| !children.contains(l))
            .collect();
        assert_eq!(roots, vec![r.root], "{}: root link", r.file);

        // The hand model with the SOURCES.md tips.
        let hand = shared_hand(&dir, r);
        let m = &hand.model;
        assert_eq!(m.fingers.len(), r.tips.len(), "{}: fingers", r.file);
        // Mimic joints are folded into their source's variable.
        assert_eq!(
            m.nq(),
            r.movable - r.mimic,
            "{}: n_q = movable - mimic",
            r.file
        );
        // The tips cover every movable joint once: each finger chain holds the movable
        // joints between the root and its tip, and the chains are disjoint.
        let mut on_chains: Vec<&str> = m
            .fingers
            .iter()
            .flat_map(|f| f.joints.iter().map(|j| j.name.as_str()))
            .collect();
        on_chains.sort();
        let mut want: Vec<&str> = movable.iter().map(|j| j.name.as_str()).collect();
        want.sort();
        assert_eq!(
            on_chains, want,
            "{}: movable joints on the finger chains",
            r.file
        );
        // The variables are the non-mimic movable joints, each once.
        let mut vars: Vec<&str> = m.joints.iter().map(|v| v.name.as_str()).collect();
        vars.sort();
        let mut want_vars: Vec<&str> = want
            .iter()
            .copied()
            .filter(|n| !mimic.contains(n))
            .collect();
        want_vars.sort();
        assert_eq!(vars, want_vars, "{}: joint variables", r.file);
        // A mimic chain joint is driven by its source's variable with the URDF's
        // multiplier and offset (defaults 1 and 0).
        for f in &m.fingers {
            for cj in &f.joints {
                let j = movable.iter().find(|j| j.name == cj.name).unwrap();
                let (src, mult, off) = match &j.mimic {
                    Some(mm) => (
                        mm.joint.as_str(),
                        mm.multiplier.unwrap_or(1.0),
                        mm.offset.unwrap_or(0.0),
                    ),
                    None => (j.name.as_str(), 1.0, 0.0),
                };
                assert_eq!(m.joints[cj.var].name, src, "{}: joint {}", r.file, cj.name);
                assert_eq!(
                    (cj.multiplier, cj.offset),
                    (mult, off),
                    "{}: joint {}",
                    r.file,
                    cj.name
                );
            }
        }
        // Limits and efforts come from the URDF (an effort of 0, as in the Barrett file,
        // means "not given": infinite).
        for v in &m.joints {
            let j = movable.iter().find(|j| j.name == v.name).unwrap();
            assert_eq!(
                (v.lower, v.upper),
                (j.limit.lower, j.limit.upper),
                "{}: {}",
                r.file,
                v.name
            );
            let effort = if j.limit.effort > 0.0 {
                j.limit.effort
            } else {
                f64::INFINITY
            };
            assert_eq!(v.effort, effort, "{}: {} effort", r.file, v.name);
        }
    }
}
