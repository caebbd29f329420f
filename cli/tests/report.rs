//! The executable grasp report (`graspwell::report::GraspReport`) against independent
//! facts: forward kinematics of the URDF, walked by the test's own oracle
//! (tests/common), puts each pad's material point where the report says the contact
//! is; the preload forces are internal (zero net force and moment about O); the torques
//! are J^T f with J from finite differences of that oracle; the set-points follow the
//! servo law q_ref = q + tau / k_p (docs/model.md section 4.4); the reported pose maps
//! the contact points from O to W; the quaternion and the matrix are the same rotation.

#[path = "../../tests/common/mod.rs"]
mod common;

use common::{crate_root, oracle_link_pose, split_pose};
use graspwell::io::{Scenario, load_scenario};
use graspwell::report::GraspReport;
use graspwell::study::evaluate_table;
use nalgebra::{Isometry3, Matrix3, Quaternion, Translation3, UnitQuaternion, Vector3};

fn v3(a: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn m3(r: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| r[i][j])
}

/// The scenarios checked: the paper's beam (it deforms under the preload, two
/// variants), the FE rod, and the bundled four-finger hand on a rigid box, also with the
/// whole scene (hand and box) turned and moved rigidly, so that W is not the URDF root
/// and R_WO is not the identity. Each with X_WR, the pose of the URDF root in W.
fn scenarios() -> Vec<(Scenario, Isometry3<f64>)> {
    let mut out: Vec<(Scenario, Isometry3<f64>)> =
        ["paper_table1.toml", "paper_table1_fe.toml", "box_plan.toml"]
            .iter()
            .map(|f| {
                let sc = load_scenario(&crate_root().join("examples").join(f)).unwrap();
                (sc, Isometry3::identity())
            })
            .collect();
    let mut sc = load_scenario(&crate_root().join("examples/box_plan.toml")).unwrap();
    let x_wr = Isometry3::from_parts(
        Translation3::new(0.3, -0.2, 0.5),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.4, -0.9, 0.7)),
    );
    sc.hand.model.mount(&x_wr);
    sc.x_wo = x_wr * sc.x_wo;
    out.push((sc, x_wr));
    out
}

/// The tip link's pose in W at joint values `q` (in the order of the report's
/// `joints`), by the test's URDF oracle (which gives it in the URDF root R) and X_WR.
fn tip_pose(
    robot: &urdf_rs::Robot,
    sc: &Scenario,
    x_wr: &Isometry3<f64>,
    q: &[f64],
    tip: &str,
) -> (Matrix3<f64>, Vector3<f64>) {
    let (r, p) = split_pose(&oracle_link_pose(robot, &sc.hand.model, q, tip));
    let r_wr = x_wr.rotation.to_rotation_matrix().into_inner();
    (r_wr * r, r_wr * p + x_wr.translation.vector)
}

/// Scale of the grasp: its largest contact distance from W's origin (m).
fn scale(g: &GraspReport) -> f64 {
    g.contacts
        .iter()
        .map(|c| v3(&c.p_wc).norm())
        .fold(1e-3, f64::max)
}

/// Every report of every scenario: `f(scenario, its URDF, X_WR, report, variant)`.
fn each_report(
    mut f: impl FnMut(&Scenario, &urdf_rs::Robot, &Isometry3<f64>, &GraspReport, usize),
) {
    for (sc, x_wr) in scenarios() {
        let robot = urdf_rs::read_file(&sc.hand.urdf_path).unwrap();
        let t = evaluate_table(&sc).unwrap();
        assert_eq!(t.grasps.len(), t.variants.len(), "{}", sc.path.display());
        for (v, g) in t.grasps.iter().enumerate() {
            f(&sc, &robot, &x_wr, g, v);
        }
    }
}

#[test]
fn the_joint_order_and_names_are_the_urdf_joints_of_q() {
    each_report(|sc, robot, _, g, _| {
        let names: Vec<&str> = g.joints.iter().map(|j| j.name.as_str()).collect();
        let model: Vec<&str> = sc
            .hand
            .model
            .joints
            .iter()
            .map(|j| j.name.as_str())
            .collect();
        assert_eq!(names, model);
        for n in names {
            assert!(
                robot.joints.iter().any(|j| j.name == n),
                "'{n}' is a URDF joint"
            );
        }
    });
}

#[test]
fn at_q_contact_each_pads_material_point_is_at_the_contact_point_in_w() {
    each_report(|sc, robot, x_wr, g, v| {
        let q: Vec<f64> = g.joints.iter().map(|j| j.q_contact).collect();
        let at = format!("{} variant {v}", sc.path.display());
        // The contacts of the report are those of the end of the preload; on a rigid
        // object they are the undeformed ones that placement aimed at. On a beam the
        // preload moves them by its deformation: compare with the undeformed contacts.
        let deforms = !matches!(sc.object, graspwell::io::ObjectSpec::Rigid);
        for (i, c) in g.contacts.iter().enumerate() {
            let (r_wt, p_wt) = tip_pose(robot, sc, x_wr, &q, &c.tip_link);
            let p = p_wt + r_wt * v3(&c.p_tc);
            let target = if deforms {
                let x0 = sc.x_wo * sc.x0_oc[i];
                x0.translation.vector
            } else {
                v3(&c.p_wc)
            };
            let err = (p - target).norm();
            assert!(
                err <= 2.0 * g.preload.ik_tolerance,
                "{at}: contact {i}: material point {err:e} m from the contact (tolerance {:e})",
                g.preload.ik_tolerance
            );
            // p_TC lies on the pad's sphere, on the side of the contact's normal.
            let finger = &sc.hand.model.fingers[sc.fingers[i]];
            let off = v3(&c.p_tc) - v3(&finger.pad.p_tpad);
            assert!(
                (off.norm() - finger.pad.radius).abs() <= 1e-12,
                "{at}: contact {i}"
            );
            if !deforms && finger.pad.radius > 0.0 {
                let n = r_wt * off / finger.pad.radius;
                assert!((n - v3(&c.normal_wc)).norm() < 1e-6, "{at}: contact {i}");
            }
        }
        // After the preload, each pad's material point sits at the contact plus the
        // pad's compression R_WC C_tip f (docs/model.md section 4.3), up to what the
        // finger could not follow.
        let q: Vec<f64> = g.joints.iter().map(|j| j.q_preload).collect();
        for (i, c) in g.contacts.iter().enumerate() {
            let finger = &sc.hand.model.fingers[sc.fingers[i]];
            let (ct, cn, cs) = (
                finger.pad.c_tangential,
                finger.pad.c_normal,
                finger.structural_compliance,
            );
            let f = v3(&c.force_c);
            let comp = Vector3::new((ct + cs) * f.x, (ct + cs) * f.y, (cn + cs) * f.z);
            let target = v3(&c.p_wc) + m3(&c.r_wc) * comp;
            let (r_wt, p_wt) = tip_pose(robot, sc, x_wr, &q, &c.tip_link);
            let err = (p_wt + r_wt * v3(&c.p_tc) - target).norm();
            assert!(
                err <= c.untracked + 2.0 * g.preload.ik_tolerance,
                "{at}: contact {i}: {err:e} m off after the preload"
            );
            // The compression is real (tens of micrometres at these squeezes): the
            // check above does see the pad compressed.
            assert!(comp.norm() > 100.0 * g.preload.ik_tolerance, "{at}");
        }
    });
}

#[test]
fn the_preload_forces_are_internal_and_agree_between_frames() {
    each_report(|sc, _, _, g, v| {
        let at = format!("{} variant {v}", sc.path.display());
        let p_wo = v3(&g.x_wo.position);
        let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
        let mut f_max: f64 = 0.0;
        for (i, c) in g.contacts.iter().enumerate() {
            let r = m3(&c.r_wc);
            // A rotation whose z axis is the reported inward normal.
            assert!(
                (r.transpose() * r - Matrix3::identity()).amax() < 1e-12,
                "{at}"
            );
            assert!((r.determinant() - 1.0).abs() < 1e-12, "{at}");
            assert!((r.column(2) - v3(&c.normal_wc)).amax() < 1e-15, "{at}");
            assert!((m3(&c.r_oc).column(2) - v3(&c.normal_oc)).amax() < 1e-15);
            // force_w is force_c turned by R_WC; it pushes into the object.
            let f_w = v3(&c.force_w);
            assert!(
                (r * v3(&c.force_c) - f_w).norm() <= 1e-12 * f_w.norm(),
                "{at}: {i}"
            );
            assert!(f_w.dot(&v3(&c.normal_wc)) > 0.0, "{at}: contact {i} pushes");
            // Inside the friction cone.
            let fc = v3(&c.force_c);
            assert!(fc.x.hypot(fc.y) <= c.mu * fc.z * (1.0 + 1e-12), "{at}: {i}");
            force += f_w;
            moment += (v3(&c.p_wc) - p_wo).cross(&f_w);
            f_max = f_max.max(f_w.norm());
        }
        // G f = 0: no net force, no net moment about O (in W, the same statement).
        assert!(force.norm() <= 1e-9 * f_max, "{at}: net force {force}");
        assert!(
            moment.norm() <= 1e-9 * f_max * scale(g),
            "{at}: net moment {moment}"
        );
        // The hardest push is lambda.
        let push = g.contacts.iter().map(|c| c.force_c[2]).fold(0.0, f64::max);
        assert!((push - sc.squeeze.lambda).abs() <= 1e-12 * sc.squeeze.lambda);
        assert_eq!(g.preload.lambda, push);
    });
}

#[test]
fn tau_is_j_transpose_f_with_j_from_finite_differences_of_the_urdf() {
    each_report(|sc, robot, x_wr, g, v| {
        let at = format!("{} variant {v}", sc.path.display());
        let q: Vec<f64> = g.joints.iter().map(|j| j.q_preload).collect();
        let h = 1e-6;
        let mut tau = vec![0.0; q.len()];
        for c in &g.contacts {
            let point = |q: &[f64]| {
                let (r, p) = tip_pose(robot, sc, x_wr, q, &c.tip_link);
                p + r * v3(&c.p_tc)
            };
            for j in 0..q.len() {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[j] += h;
                qm[j] -= h;
                let col = (point(&qp) - point(&qm)) / (2.0 * h);
                tau[j] += col.dot(&v3(&c.force_w));
            }
        }
        let t_max = tau.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
        assert!(t_max > 0.1, "{at}: the squeeze loads the joints");
        for (j, (want, got)) in tau.iter().zip(&g.joints).enumerate() {
            // Central differences: error of order h^2 times the third derivative.
            assert!(
                (want - got.tau).abs() <= 1e-7 * t_max,
                "{at}: joint {j} ({}): tau {} against J^T f = {want}",
                got.name,
                got.tau
            );
        }
    });
}

#[test]
fn q_ref_follows_the_servo_law_and_q_ref_is_where_the_servos_hold_tau() {
    each_report(|sc, _, _, g, v| {
        for j in &g.joints {
            // Section 4.4 (M10): q_ref = q + C_q J^T f = q + tau / k_p, so the servo
            // torque k_p (q_ref - q) equals the joint's share of the preload.
            let want = j.tau / j.kp;
            let got = j.q_ref - j.q_preload;
            assert!(
                (got - want).abs() <= 1e-12 * (1.0 + j.q_ref.abs()),
                "{} variant {v}: joint {}: q_ref - q = {got}, tau / kp = {want}",
                sc.path.display(),
                j.name
            );
            assert_eq!(
                j.kp,
                sc.kp[sc.hand.model.joint_index(&j.name).unwrap()],
                "the scenario's gain"
            );
        }
        // A joint that carries load is commanded past where it stands: the servo
        // pushes by deflecting.
        assert!(
            g.joints
                .iter()
                .any(|j| (j.q_ref - j.q_preload).abs() > 1e-3)
        );
    });
}

#[test]
fn the_pose_maps_o_to_w_and_its_quaternion_is_its_matrix() {
    let mut turned = 0;
    each_report(|sc, _, _, g, v| {
        let at = format!("{} variant {v}", sc.path.display());
        let [w, x, y, z] = g.x_wo.quaternion_wxyz;
        assert!(w >= 0.0);
        let quat = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z));
        let r = m3(&g.x_wo.rotation);
        assert!(
            (quat.to_rotation_matrix().into_inner() - r).amax() < 1e-14,
            "{at}"
        );
        if (r - Matrix3::identity()).amax() > 0.1 {
            turned += 1;
        }
        // The scenario's own pose, as given in its file.
        assert!((v3(&g.x_wo.position) - sc.x_wo.translation.vector).norm() == 0.0);
        assert!((sc.x_wo.rotation.to_rotation_matrix().into_inner() - r).amax() < 1e-14);
        let p_wo = v3(&g.x_wo.position);
        for (i, c) in g.contacts.iter().enumerate() {
            let p = p_wo + r * v3(&c.p_oc);
            assert!(
                (p - v3(&c.p_wc)).norm() < 1e-14 * (1.0 + p.norm()),
                "{at}: {i}"
            );
            let n = r * v3(&c.normal_oc);
            assert!((n - v3(&c.normal_wc)).norm() < 1e-14, "{at}: {i}");
            assert!((r * m3(&c.r_oc) - m3(&c.r_wc)).amax() < 1e-14, "{at}: {i}");
        }
    });
    assert!(
        turned > 0,
        "a scene with R_WO far from the identity was checked"
    );
}

#[test]
fn each_direction_carries_the_tables_alpha_max_its_load_and_binding() {
    for (sc, _) in scenarios() {
        let t = evaluate_table(&sc).unwrap();
        for (v, g) in t.grasps.iter().enumerate() {
            assert_eq!(g.directions.len(), sc.directions.len());
            for (r, (d, want)) in g.directions.iter().zip(&sc.directions).enumerate() {
                let cell = &t.cells[r][v];
                assert_eq!(d.name, want.name);
                assert_eq!(d.alpha_max, cell.alpha_max);
                assert_eq!(d.binding.kind, cell.binding.kind);
                assert_eq!(d.binding.contact, cell.binding.contact);
                if let Some(c) = d.binding.contact {
                    let k = sc.fingers[c];
                    assert_eq!(
                        d.binding.finger.as_deref(),
                        Some(sc.hand.model.fingers[k].name.as_str())
                    );
                    assert!(d.binding.label.contains(&format!("contact {c}")));
                }
                for k in 0..6 {
                    assert_eq!(d.wrench_w[k], want.direction.wrench_w[k]);
                    assert_eq!(d.load_w[k], d.alpha_max * d.wrench_w[k]);
                }
                assert!(d.required.is_none() && d.margin.is_none());
            }
            assert_eq!(g.mode, if sc.linear { "linear" } else { "continuation" });
        }
    }
}

#[test]
fn a_planned_grasp_reports_its_own_design_and_the_plans_margins() {
    use graspwell::planner::Planner;
    let root = crate_root();
    let sc = load_scenario(&root.join("examples/paper_plan.toml")).unwrap();
    let task = graspwell::io::load_task(&root.join("examples/paper_task.toml")).unwrap();
    let plan = Planner::from_scenario(&sc, &task.directions)
        .unwrap()
        .budget(48)
        .seed(2)
        .threads(1)
        .run()
        .unwrap();
    let best = plan.best.as_ref().expect("a feasible grasp");
    let g = graspwell::report::best_grasp(&sc, &task.directions, &plan)
        .unwrap()
        .unwrap();
    // The contacts are the planned ones (in O) and the preload the planned one.
    for (c, planned) in g.contacts.iter().zip(&best.contacts) {
        assert_eq!(c.finger, planned.finger);
        // The paper's beam moves each contact point along its undeformed inward normal
        // by its local compliance times the push (docs/model.md section 3.3): inwards,
        // by a fraction of a millimetre at these squeezes, and not sideways.
        let (d, n0) = (v3(&c.p_oc) - v3(&planned.p_oc), v3(&planned.normal_oc));
        assert!(d.cross(&n0).norm() <= 1e-12, "{d}");
        assert!(d.dot(&n0) > 0.0 && d.dot(&n0) < 1e-3, "{d}");
    }
    for (c, f) in g.contacts.iter().zip(&best.preload_forces) {
        assert_eq!(&c.force_c, f, "the planner's own preload, bit for bit");
    }
    for (j, gain) in g.joints.iter().zip(&best.gains) {
        assert_eq!(j.name, gain.joint);
        assert_eq!(j.kp, gain.kp);
    }
    for (d, p) in g.directions.iter().zip(&best.directions) {
        assert_eq!(d.alpha_max, p.alpha_max);
        assert_eq!(d.required, Some(p.required));
        assert_eq!(d.margin, Some(p.margin));
    }
    assert_eq!(g.preload.energy, best.energy);
    // The report's servo law holds for the planned gains too.
    for j in &g.joints {
        assert!((j.q_ref - j.q_preload - j.tau / j.kp).abs() <= 1e-12 * (1.0 + j.q_ref.abs()));
    }
}

// ------------------------------------------------ docs/output.md covers every key

/// The sections of docs/output.md, keyed by the first backticked word of their `## `
/// heading (`graspwell.evaluate`, `grasp`, ...).
fn doc_sections() -> std::collections::HashMap<String, String> {
    let text = std::fs::read_to_string(crate_root().join("docs/output.md")).unwrap();
    let mut out = std::collections::HashMap::new();
    for part in text.split("\n## ").skip(1) {
        let heading = part.lines().next().unwrap_or("");
        let Some(id) = heading.split('`').nth(1) else {
            continue;
        };
        out.insert(id.to_string(), part.to_string());
    }
    out
}

/// Where a subtree is documented on its own: (a section the walk is in, the key path
/// there, the section documenting the subtree with paths relative to it).
const LINKS: &[(&str, &str, &str)] = &[
    ("graspwell.evaluate", "grasps[]", "grasp"),
    ("graspwell.evaluate", "cells[][]", "alpha_max"),
    ("graspwell.plan", "grasp", "grasp"),
    ("plan_result", "best", "candidate"),
    ("plan_result", "top[]", "candidate"),
    ("graspwell.plan_out", "result", "plan_result"),
    ("graspwell.plan_out", "best_so_far", "candidate"),
    ("graspwell.plan_out", "grasp", "grasp"),
];

struct DocWalk<'a> {
    doc: &'a std::collections::HashMap<String, String>,
    missing: std::collections::BTreeSet<String>,
    seen: usize,
}

impl DocWalk<'_> {
    fn documented(&self, sections: &[&str], path: &str) -> bool {
        let row = format!("| `{path}` |");
        sections
            .iter()
            .any(|s| self.doc.get(*s).is_some_and(|t| t.contains(&row)))
    }

    fn child(&mut self, v: &serde_json::Value, path: &str, sections: &[&str]) {
        match LINKS
            .iter()
            .find(|(s, p, _)| *p == path && sections.contains(s))
        {
            Some((_, _, target)) => self.walk(v, "", &[target]),
            None => self.walk(v, path, sections),
        }
    }

    fn walk(&mut self, v: &serde_json::Value, path: &str, sections: &[&str]) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, x) in m {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    self.seen += 1;
                    if !self.documented(sections, &p) {
                        self.missing.insert(format!("{sections:?}: `{p}`"));
                    }
                    self.child(x, &p, sections);
                }
            }
            serde_json::Value::Array(a) => {
                for x in a {
                    self.child(x, &format!("{path}[]"), sections);
                }
            }
            _ => {}
        }
    }
}

fn run_cli(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_graspwell"))
        .current_dir(crate_root())
        .args(args)
        .output()
        .unwrap()
}

fn json_of(o: &std::process::Output) -> serde_json::Value {
    assert!(
        o.status.code() == Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn docs_output_md_documents_every_key_of_every_json_output() {
    let doc = doc_sections();
    let dir = std::env::temp_dir().join(format!("graspwell-report-doc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("best.json");
    let jobs = dir.join("jobs.jsonl");
    let ex = crate_root().join("examples");
    std::fs::write(
        &jobs,
        format!(
            "{{\"name\": \"a\", \"scenario\": \"{}\", \"task\": \"{}\", \"budget\": 24}}\n",
            ex.join("paper_plan.toml").display(),
            ex.join("paper_task.toml").display()
        ),
    )
    .unwrap();
    let results = dir.join("results");
    let outputs: Vec<(&str, serde_json::Value)> = vec![
        (
            "graspwell.evaluate",
            json_of(&run_cli(&[
                "evaluate",
                "examples/paper_table1.toml",
                "--json",
            ])),
        ),
        (
            "graspwell.evaluate",
            json_of(&run_cli(&["evaluate", "examples/box_plan.toml", "--json"])),
        ),
        (
            "graspwell.plan",
            json_of(&run_cli(&[
                "plan",
                "examples/paper_plan.toml",
                "--task",
                "examples/paper_task.toml",
                "--budget",
                "24",
                "--json",
                "--out",
                out.to_str().unwrap(),
            ])),
        ),
        ("graspwell.plan_out", {
            let t = std::fs::read_to_string(&out).unwrap();
            serde_json::from_str(&t).unwrap()
        }),
        (
            "graspwell.plan",
            json_of(&run_cli(&[
                "plan",
                "examples/box_plan.toml",
                "--task",
                "examples/shape_task.toml",
                "--budget",
                "8",
                "--json",
            ])),
        ),
        (
            "graspwell.optimize_squeeze",
            json_of(&run_cli(&[
                "optimize-squeeze",
                "examples/paper_table1.toml",
                "--task",
                "examples/paper_task.toml",
                "--json",
            ])),
        ),
        (
            "graspwell.hand",
            json_of(&run_cli(&["hand", "robots/paper_hand.toml", "--json"])),
        ),
        (
            "graspwell.kinematics",
            json_of(&run_cli(&[
                "kinematics",
                "robots/paper_hand.toml",
                "--json",
            ])),
        ),
        (
            "batch",
            json_of(&run_cli(&[
                "batch",
                jobs.to_str().unwrap(),
                "--out",
                results.to_str().unwrap(),
                "--json",
            ])),
        ),
        ("graspwell.plan_out", {
            let t = std::fs::read_to_string(results.join("a.json")).unwrap();
            serde_json::from_str(&t).unwrap()
        }),
    ];
    let mut walk = DocWalk {
        doc: &doc,
        missing: Default::default(),
        seen: 0,
    };
    for (format, json) in &outputs {
        // Every JSON object a command prints names its format and version (the batch
        // summary is a list of jobs; its result files are `graspwell.plan_out`).
        if *format != "batch" {
            assert_eq!(json["format"], *format);
            assert_eq!(json["version"], graspwell::report::FORMAT_VERSION);
        }
        assert!(
            doc.contains_key(*format),
            "docs/output.md has no section `{format}`"
        );
        let sections: &[&str] = if *format == "graspwell.plan" {
            &["graspwell.plan", "plan_result"]
        } else {
            &[format]
        };
        walk.walk(json, "", sections);
    }
    assert!(walk.seen > 300, "the walk saw {} keys", walk.seen);
    assert!(
        walk.missing.is_empty(),
        "docs/output.md does not document (section: key):\n{}",
        walk.missing.iter().cloned().collect::<Vec<_>>().join("\n")
    );
    let _ = std::fs::remove_dir_all(&dir);
}
