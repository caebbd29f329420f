//! Every public hand of `../shared/robots` evaluates and plans (issue 10), from the hand
//! files of `tests/fixtures/hands/` (which point at those URDFs by relative path).
//!
//! Each scenario is built from forward kinematics at a chosen posture, so that the
//! contacts are reachable by construction: the pads' centres at that posture, an object
//! frame O at their centroid, each contact on its pad's sphere on the side facing the
//! centroid with the inward normal pointing at the centroid. Every normal line then
//! passes through O's origin, so pure normal forces a_i n_i with sum a_i n_i = 0 are an
//! internal force (no net force, and no moment about O); the squeeze pattern is the
//! least-squares such a (closest to all ones), computed here, not by the library.
//!
//! Skipped, with a message, when `../shared/robots` is absent.

#[path = "../../tests/common/mod.rs"]
mod common;

use graspwell::analysis::{
    AlphaMax, ConstraintKind, Direction, Settings, Stepping, TaskDirection, UNCONTROLLABLE_REMEDY,
    alpha_max, alpha_max_linear, integrate_to, preload, result_label,
};
use graspwell::hand::{HandData, angular_jacobian, forward_kinematics, parse_hand, point_jacobian};
use graspwell::io::{Scenario, parse_scenario};
use graspwell::planner::{Planner, workspace};
use nalgebra::Vector3;

#[path = "../../tests/support/hand_scenarios.rs"]
mod hand_scenarios;

use hand_scenarios::{CASES, DIRECTIONS, HandCase, fixtures, scenario, scenario_text};

/// Directions that no contact layout of two point contacts can resist: the moment
/// about the line through the Franka hand's contacts (W's y at this posture).
fn uncontrollable_expected(case: &HandCase, d: usize) -> bool {
    case.file == "franka_hand.toml" && (d == 8 || d == 9)
}

/// The equilibrium residual of a state of a rigid object, from the contact forces and
/// the contacts' undeformed positions in O alone (not the library's residual):
/// sum_i (f_i; p_OCi x f_i) + R_OW alpha (d_f; d_m), relative to the load and the
/// largest contact force.
fn equilibrium_residual(sc: &Scenario, s: &graspwell::analysis::State, d: &Direction) -> f64 {
    let r_ow = s.x_wo.rotation.inverse();
    let w = d.wrench_w * s.alpha;
    let mut f = r_ow * Vector3::new(w[0], w[1], w[2]);
    let mut m = r_ow * Vector3::new(w[3], w[4], w[5]);
    let mut scale = w.norm();
    for (x, fi) in sc.x0_oc.iter().zip(&s.f_o) {
        f += fi;
        m += x.translation.vector.cross(fi);
        scale = scale.max(fi.norm());
    }
    (f.norm() + m.norm()) / scale
}

/// The binding constraint of `r` is active at its limit state, checked from the limit
/// state's forces, joint values and torques against the hand's data.
fn check_binding(sc: &Scenario, r: &AlphaMax, what: &str) {
    let b = r.binding;
    let f_scale = r
        .limit
        .f_c
        .iter()
        .map(|f| (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt())
        .fold(0.0, f64::max);
    match b.kind {
        ConstraintKind::Friction => {
            let i = b.contact.unwrap();
            let f = r.limit.f_c[i];
            let gap = f[0].hypot(f[1]) - sc.mu[i] * f[2];
            assert!(gap.abs() <= 1e-4 * f_scale, "{what}: friction gap {gap} N");
        }
        ConstraintKind::Contact => {
            let i = b.contact.unwrap();
            assert!(
                r.limit.f_c[i][2].abs() <= 1e-4 * f_scale,
                "{what}: normal force {} N",
                r.limit.f_c[i][2]
            );
        }
        ConstraintKind::Effort => {
            let j = b.joint.unwrap();
            let e = sc.hand.model.joints[j].effort;
            let t = r.limit.torques[j].abs();
            assert!((t - e).abs() <= 1e-4 * e, "{what}: torque {t} against {e}");
        }
        ConstraintKind::JointLimit => {
            let j = b.joint.unwrap();
            let jv = &sc.hand.model.joints[j];
            let q = r.limit.q[j];
            let gap = (q - jv.lower).abs().min((q - jv.upper).abs());
            assert!(gap <= 1e-6, "{what}: {q} is {gap} from a limit");
        }
        ConstraintKind::Cap => assert_eq!(r.alpha_max, sc.settings.alpha_cap, "{what}"),
        other => panic!("{what}: unexpected binding {other:?}"),
    }
}

#[test]
fn every_public_hand_evaluates_in_both_modes() {
    let Some(_) = common::shared_robots_dir("every_public_hand_evaluates_in_both_modes") else {
        return;
    };
    for case in CASES {
        let sc = scenario(case);
        let g = sc.grasp(None).unwrap();
        let pre = preload(&g, &sc.squeeze, &sc.q_start, &sc.settings)
            .unwrap_or_else(|e| panic!("{}: preload: {e}", case.file));
        let mut ws = workspace(&sc).unwrap();
        let mut cont = Vec::new();
        for (k, d) in sc.directions.iter().enumerate() {
            let what = format!("{} {}", case.file, d.name);
            let r = alpha_max(&g, &pre, &d.direction, &sc.settings, &mut ws)
                .unwrap_or_else(|e| panic!("{what}: {e}"));
            let l = alpha_max_linear(&g, &pre, &d.direction, &sc.settings, &mut ws)
                .unwrap_or_else(|e| panic!("{what}: linear: {e}"));
            if uncontrollable_expected(case, k) {
                // Explained by `a_parallel_gripper_explains_its_uncontrollable_moment`.
                assert_eq!(r.binding.kind, ConstraintKind::Uncontrollable, "{what}");
                cont.push(r.alpha_max);
                continue;
            }
            for (mode, x) in [("continuation", &r), ("linear", &l)] {
                assert!(
                    x.alpha_max.is_finite() && x.alpha_max > 0.0,
                    "{what} ({mode}): alpha_max {} ({:?})",
                    x.alpha_max,
                    x.binding
                );
                check_binding(&sc, x, &format!("{what} ({mode})"));
            }
            // Equilibrium halfway to the limit, from the forces alone.
            let (s, _) = integrate_to(
                &g,
                &pre,
                &d.direction,
                0.5 * r.alpha_max,
                &sc.settings,
                Stepping::Adaptive,
                &mut ws,
            )
            .unwrap();
            let res = equilibrium_residual(&sc, &s, &d.direction);
            assert!(res < 1e-6, "{what}: equilibrium residual {res:e}");
            // Small loads: the continuation and linear mode (frozen geometry) differ by
            // a second-order term, so doubling the load quadruples their difference.
            let frozen = Settings {
                update_geometry: false,
                ..sc.settings
            };
            let diff = |a: f64, ws: &mut graspwell::analysis::Workspace| {
                let st = |set: &Settings, ws: &mut graspwell::analysis::Workspace| {
                    integrate_to(&g, &pre, &d.direction, a, set, Stepping::Fixed(4), ws)
                        .unwrap()
                        .0
                };
                let (x, y) = (st(&sc.settings, ws), st(&frozen, ws));
                x.f_o
                    .iter()
                    .zip(&y.f_o)
                    .map(|(p, q)| (p - q).norm())
                    .fold(0.0, f64::max)
            };
            let a = 0.02 * r.alpha_max;
            let (d1, d2) = (diff(a, &mut ws), diff(2.0 * a, &mut ws));
            // (Where the geometry does not change the response at all, as for the
            // Franka hand's forces, the two agree to round-off.)
            let ratio = d2 / d1;
            assert!(
                d2 <= 1e-12 * case.lambda || (3.0..5.0).contains(&ratio),
                "{what}: continuation - linear at {a:e} and twice that: {d1:e}, {d2:e}"
            );
            cont.push(r.alpha_max);
        }
        for &(a, b) in case.mirror {
            let rel = (cont[a] - cont[b]).abs() / cont[a].max(cont[b]);
            assert!(
                rel < 1e-6,
                "{}: mirror directions {} and {}: {} against {}",
                case.file,
                DIRECTIONS[a].0,
                DIRECTIONS[b].0,
                cont[a],
                cont[b]
            );
        }
    }
}

#[test]
fn every_public_hand_plans_a_feasible_grasp() {
    let Some(_) = common::shared_robots_dir("every_public_hand_plans_a_feasible_grasp") else {
        return;
    };
    for case in CASES {
        let sc = scenario(case);
        let task: Vec<TaskDirection> = sc
            .directions
            .iter()
            .enumerate()
            .filter(|(k, _)| !uncontrollable_expected(case, *k))
            .map(|(_, d)| TaskDirection {
                name: d.name.clone(),
                direction: d.direction,
                required: 1.0,
            })
            .collect();
        let plan = Planner::from_scenario(&sc, &task)
            .unwrap()
            .budget(48)
            .seed(1)
            .run()
            .unwrap_or_else(|e| panic!("{}: {e}", case.file));
        let best = plan
            .best
            .as_ref()
            .unwrap_or_else(|| panic!("{}: no feasible grasp: {:?}", case.file, plan.no_feasible));
        assert!(best.score.is_finite() && best.score > 0.0, "{}", case.file);
        // The score is the smallest margin over the task, each margin alpha_max / 1.
        let worst = best
            .directions
            .iter()
            .map(|x| x.margin)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(best.score, worst);
        assert!((1.0..=4.0).contains(&best.lambda), "{}", case.file);
    }
}

#[test]
fn a_parallel_gripper_explains_its_uncontrollable_moment() {
    let Some(_) =
        common::shared_robots_dir("a_parallel_gripper_explains_its_uncontrollable_moment")
    else {
        return;
    };
    let case = CASES.iter().find(|c| c.file == "franka_hand.toml").unwrap();
    let sc = scenario(case);
    let g = sc.grasp(None).unwrap();
    let pre = preload(&g, &sc.squeeze, &sc.q_start, &sc.settings).unwrap();
    let mut ws = workspace(&sc).unwrap();
    // The line through the two contacts, from the scenario's contact points.
    let axis = (sc.x0_oc[1].translation.vector - sc.x0_oc[0].translation.vector).normalize();
    for k in [8, 9] {
        let d = &sc.directions[k];
        for linear in [false, true] {
            let r = if linear {
                alpha_max_linear(&g, &pre, &d.direction, &sc.settings, &mut ws)
            } else {
                alpha_max(&g, &pre, &d.direction, &sc.settings, &mut ws)
            }
            .unwrap();
            assert_eq!(
                (r.alpha_max, r.binding.kind),
                (0.0, ConstraintKind::Uncontrollable)
            );
            let u = r.unresisted.expect("the unresisted wrench is named");
            let m = Vector3::new(u[3], u[4], u[5]);
            let f = Vector3::new(u[0], u[1], u[2]);
            assert!(f.norm() < 1e-9, "{u:?}");
            assert!(
                m.cross(&axis).norm() < 1e-9,
                "{u:?} against the line {axis}"
            );
            let text = result_label(&r, sc.e_max, &sc.hand.model, &sc.fingers);
            assert!(
                text.contains("no contact force resists the moment about"),
                "{text}"
            );
            for w in ["soft-finger", "contact layout"] {
                assert!(UNCONTROLLABLE_REMEDY.contains(w));
            }
        }
    }
    // Controllable directions carry no such explanation.
    let r = alpha_max(&g, &pre, &sc.directions[0].direction, &sc.settings, &mut ws).unwrap();
    assert_eq!(r.unresisted, None);
}

#[test]
fn fingers_with_fewer_than_three_joints_report_what_they_cannot_follow() {
    let Some(_) = common::shared_robots_dir(
        "fingers_with_fewer_than_three_joints_report_what_they_cannot_follow",
    ) else {
        return;
    };
    for case in CASES {
        let sc = scenario(case);
        let m = &sc.hand.model;
        let g = sc.grasp(None).unwrap();
        let pre = preload(&g, &sc.squeeze, &sc.q_start, &sc.settings).unwrap();
        // Defaults: the placement tolerance 1e-9 of the grasp's scale, the tracking
        // one 1 % of the pad deformation lambda max (c_n + c_s).
        let scale = sc
            .x0_oc
            .iter()
            .map(|x| (sc.x_wo * x).translation.vector.norm())
            .fold(1e-3, f64::max);
        assert!((pre.ik_tolerance - 1e-9 * scale).abs() <= 1e-12 * pre.ik_tolerance);
        let deformation = sc.squeeze.lambda
            * sc.fingers
                .iter()
                .map(|&k| m.fingers[k].pad.c_normal + m.fingers[k].structural_compliance)
                .fold(0.0, f64::max);
        assert!((pre.track_tolerance - 0.01 * deformation).abs() <= 1e-12 * deformation);
        for (i, &k) in sc.fingers.iter().enumerate() {
            let f = &m.fingers[k];
            // The rank of the pad's Jacobian at the placement.
            let mut data = HandData::new(m);
            forward_kinematics(m, &mut data, &pre.q_placed);
            let mut jac = nalgebra::Matrix3xX::zeros(m.nq());
            point_jacobian(m, &data, k, &Vector3::from(f.pad.p_tpad), &mut jac);
            let sv = jac.singular_values();
            let rank = sv.iter().filter(|&&v| v > 1e-6 * sv.max()).count();
            let u = pre.untracked[i];
            assert!(u <= pre.track_tolerance, "{} {}: {u}", case.file, f.name);
            // Never more than the pad's whole compression C_tip f.
            let fc = &pre.f_c[3 * i..3 * i + 3];
            let (ct, cn) = (f.pad.c_tangential, f.pad.c_normal);
            let comp = Vector3::new(ct * fc[0], ct * fc[1], cn * fc[2]).norm();
            assert!(u <= comp, "{} {}: {u} > {comp}", case.file, f.name);
            if rank == 3 {
                assert!(u <= pre.ik_tolerance, "{} {}: {u}", case.file, f.name);
            }
        }
    }
}

#[test]
fn a_tolerance_below_round_off_is_refused_with_the_smallest_that_works() {
    let Some(_) = common::shared_robots_dir(
        "a_tolerance_below_round_off_is_refused_with_the_smallest_that_works",
    ) else {
        return;
    };
    let case = &CASES[0];
    for field in ["ik_tolerance", "track_tolerance"] {
        let text = scenario_text(case, case.lambda)
            .replace("[analysis]\n", &format!("[analysis]\n{field} = 1e-20\n"));
        let e = parse_scenario(&text, &fixtures().join("generated.toml")).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains(&format!("analysis.{field}")), "{msg}");
        // The floor: 1000 ulps of the largest contact coordinate.
        let sc = scenario(case);
        let scale = sc
            .x0_oc
            .iter()
            .map(|x| (sc.x_wo * x).translation.vector.norm())
            .fold(1e-3, f64::max);
        let floor = format!("{:.3e}", 1e3 * f64::EPSILON * scale);
        assert!(
            msg.contains(&format!("smallest value that works is {floor} m")),
            "{msg}"
        );
    }
}

#[test]
fn a_planar_finger_with_a_rigid_pad_is_refused_naming_the_direction() {
    let Some(_) = common::shared_robots_dir(
        "a_planar_finger_with_a_rigid_pad_is_refused_naming_the_direction",
    ) else {
        return;
    };
    let case = CASES.iter().find(|c| c.file == "robotiq_3f.toml").unwrap();
    let mut sc = scenario(case);
    let fm = sc.hand.model.finger_index("fm").unwrap();
    sc.hand.model.fingers[fm].pad.c_tangential = 0.0;
    sc.hand.model.fingers[fm].pad.c_normal = 0.0;
    let g = sc.grasp(None).unwrap();
    let e = preload(&g, &sc.squeeze, &sc.q_start, &sc.settings).unwrap_err();
    let graspwell::Error::RigidFinger {
        finger,
        direction_w,
        ..
    } = &e
    else {
        panic!("expected RigidFinger, got {e:?}");
    };
    assert_eq!(finger, "fm");
    // fm's three joints are parallel: the rigid direction is their common axis.
    let m = &sc.hand.model;
    let mut data = HandData::new(m);
    forward_kinematics(m, &mut data, &sc.q_start);
    let mut jac = nalgebra::Matrix3xX::zeros(m.nq());
    angular_jacobian(m, &data, fm, &mut jac);
    let axis = jac.column(m.fingers[fm].joints[0].var).normalize();
    let d = Vector3::from(*direction_w);
    assert!(
        d.cross(&axis).norm() < 1e-6,
        "{d} against the joint axis {axis}"
    );
    assert!(e.to_string().contains("structural_compliance"), "{e}");
    // A structural compliance fixes it.
    sc.hand.model.fingers[fm].structural_compliance = 1e-6;
    let g = sc.grasp(None).unwrap();
    preload(&g, &sc.squeeze, &sc.q_start, &sc.settings).unwrap();
}

/// `graspwell evaluate` on the generated scenario of `case`, written to a scratch
/// folder (its hand by absolute path): text and JSON.
fn cli_evaluate(case: &HandCase) -> (String, serde_json::Value) {
    let dir = std::env::temp_dir().join(format!(
        "graspwell-hands-{}-{}",
        case.file.trim_end_matches(".toml"),
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let hand = fixtures().join(case.file);
    let text = scenario_text(case, case.lambda).replace(
        &format!("hand = \"{}\"", case.file),
        &format!("hand = {:?}", hand.display().to_string()),
    );
    let path = dir.join("grasp.toml");
    std::fs::write(&path, text).unwrap();
    let run = |json: bool| {
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_graspwell"));
        c.arg("evaluate").arg(&path);
        if json {
            c.arg("--json");
        }
        let o = c.output().unwrap();
        assert!(
            o.status.success(),
            "{}: {}",
            case.file,
            String::from_utf8_lossy(&o.stderr)
        );
        String::from_utf8(o.stdout).unwrap()
    };
    let (text, json) = (run(false), run(true));
    if std::env::var_os("GRASPWELL_KEEP").is_none() {
        std::fs::remove_dir_all(&dir).ok();
    }
    (text, serde_json::from_str(&json).unwrap())
}

#[test]
fn evaluate_reports_untracked_preload_and_unresisted_wrenches() {
    let Some(_) =
        common::shared_robots_dir("evaluate_reports_untracked_preload_and_unresisted_wrenches")
    else {
        return;
    };
    // Barrett f3 has two joints: the text says what it left to its pad, the JSON
    // gives every contact's untracked part and the tolerances.
    let case = CASES
        .iter()
        .find(|c| c.file == "barrett_hand.toml")
        .unwrap();
    let (text, json) = cli_evaluate(case);
    assert!(
        text.contains("finger 'f3' (contact 2) follows the object in the least-squares sense"),
        "{text}"
    );
    let u = json["preload_untracked"][0].as_array().unwrap();
    assert_eq!(u.len(), 3);
    let track = json["track_tolerance"].as_f64().unwrap();
    let f3 = u[2].as_f64().unwrap();
    assert!(
        f3 > json["ik_tolerance"].as_f64().unwrap() && f3 <= track,
        "{json}"
    );
    // The Franka hand: the moment about the line through its contacts is explained.
    let case = CASES.iter().find(|c| c.file == "franka_hand.toml").unwrap();
    let (text, json) = cli_evaluate(case);
    let row = text.lines().find(|l| l.starts_with("+my")).unwrap();
    assert!(
        row.contains(
            "0.000 (uncontrollable direction: no contact force resists the moment about (0.000, 1.000, 0.000) (W)"
        ),
        "{row}"
    );
    // The remedy once, under the table, and in the cell's JSON label.
    assert_eq!(text.matches(UNCONTROLLABLE_REMEDY).count(), 1, "{text}");
    let cell = &json["cells"][8][0];
    assert_eq!(cell["binding"]["kind"], "uncontrollable");
    assert!(
        cell["binding_label"]
            .as_str()
            .unwrap()
            .ends_with(UNCONTROLLABLE_REMEDY)
    );
    let m = cell["unresisted"].as_array().unwrap();
    assert_eq!(m.len(), 6);
    // Controllable rows have none.
    assert!(json["cells"][0][0]["unresisted"].is_null());
}

#[test]
fn a_bad_structural_compliance_is_refused_naming_the_file_and_the_field() {
    let path = common::crate_root().join("robots/paper_hand.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let with = |v: &str| {
        text.replacen(
            "\nmu = ",
            &format!("\nstructural_compliance = {v}\nmu = "),
            1,
        )
    };
    for (v, what) in [
        ("-1e-6", ">= 0 m/N"),
        ("nan", "finite"),
        ("2.0", "above the largest"),
    ] {
        let e = parse_hand(&with(v), &path).unwrap_err().to_string();
        for w in ["paper_hand.toml", "finger[0].structural_compliance", what] {
            assert!(e.contains(w), "{v}: {e}");
        }
    }
    let h = parse_hand(&with("1e-6"), &path).unwrap();
    assert_eq!(h.model.fingers[0].structural_compliance, 1e-6);
    assert_eq!(h.model.fingers[1].structural_compliance, 0.0);
}
