//! Kinematics of every hand in `robots/` and of the public URDFs in `../shared/robots/`:
//! forward kinematics against an independent URDF walk and hand-worked poses, point and
//! angular Jacobians against central finite differences of forward kinematics, and
//! inverse kinematics round trips and unreachable targets.

mod common;

use common::{Rng, TestHand, all_hands, random_configuration, shared_robots_dir, split_pose};
use graspwell::Error;
use graspwell::hand::{
    HandData, HandModel, IkSettings, IkTarget, JointKind, angular_jacobian, forward_kinematics,
    inverse_kinematics, point_jacobian,
};
use nalgebra::{Matrix3xX, Point3, Vector3};

/// Configurations drawn per hand for the Jacobian and FK checks.
const CONFIGS: usize = 20;

/// World position of a point `p_tp` fixed in finger `k`'s tip link at configuration q.
fn point_at(
    model: &HandModel,
    data: &mut HandData,
    q: &[f64],
    k: usize,
    p_tp: &Vector3<f64>,
) -> Vector3<f64> {
    forward_kinematics(model, data, q);
    (data.x_wt[k] * Point3::from(*p_tp)).coords
}

#[test]
fn forward_kinematics_matches_an_independent_urdf_walk() {
    let hands = all_hands("forward_kinematics_matches_an_independent_urdf_walk (shared URDFs)");
    let mut rng = Rng::new(0x005e_edf0);
    for TestHand {
        label,
        model,
        robot,
    } in &hands
    {
        let mut data = HandData::new(model);
        for _ in 0..CONFIGS {
            let q = random_configuration(model, &mut rng, 0.0);
            forward_kinematics(model, &mut data, &q);
            for (k, f) in model.fingers.iter().enumerate() {
                let (r, t) = split_pose(&common::oracle_link_pose(robot, model, &q, &f.tip_link));
                let x = data.x_wt[k];
                let r_err = (x.rotation.to_rotation_matrix().into_inner() - r)
                    .abs()
                    .max();
                let t_err = (x.translation.vector - t).abs().max();
                let pad = r * Vector3::from(f.pad.p_tpad) + t;
                let pad_err = (data.p_wpad[k].coords - pad).abs().max();
                // Both sides round a product of at most ~15 transforms of entries <= 1
                // and lengths <= 0.3 m: agreement to 1e-12 (dimensionless / m) is ~1e4
                // ulps, while any modelling difference is >= 1e-5 (URDF precision).
                assert!(
                    r_err <= 1e-12 && t_err <= 1e-12 && pad_err <= 1e-12,
                    "{label}, finger {}: FK differs from the URDF walk at q = {q:?}: rotation {r_err:e}, tip {t_err:e} m, pad {pad_err:e} m",
                    f.name
                );
            }
        }
    }
}

/// Poses worked out by hand from the URDF numbers (SOURCES.md and the files).
#[test]
fn forward_kinematics_hand_worked_poses() {
    let Some(dir) = shared_robots_dir("forward_kinematics_hand_worked_poses") else {
        return;
    };
    let spec = |f: &str| common::SHARED_ROBOTS.iter().find(|r| r.file == f).unwrap();

    // Franka hand: both fingers are mounted 0.0584 m above fr3_hand and slide along +y of
    // their frames; the right finger's frame is turned by pi about z, so the mimic joint
    // (multiplier 1) opens it towards -y. The pad point (0, 0.00758, 0.04525) of each
    // finger is therefore at (0, +-(d + 0.00758), 0.0584 + 0.04525) at opening d.
    let franka = common::shared_hand(&dir, spec("franka_hand.urdf"));
    let m = &franka.model;
    assert_eq!(m.nq(), 1, "franka: the mimic joint is not a variable");
    let mut data = HandData::new(m);
    for d in [0.0, 0.013, 0.04] {
        forward_kinematics(m, &mut data, &[d]);
        let z = 0.0584 + 0.04525;
        let want = [
            Vector3::new(0.0, d + 0.00758, z),
            Vector3::new(0.0, -(d + 0.00758), z),
        ];
        for (k, w) in want.iter().enumerate() {
            let err = (data.p_wpad[k].coords - w).norm();
            // The pi rotation enters as cos/sin of 3.141592653589793 (error ~1e-16).
            assert!(
                err <= 1e-14,
                "franka finger {k} at d = {d}: {:?} != {w:?}",
                data.p_wpad[k]
            );
        }
    }

    // Allegro index at q = 0: joint_0.0 sits at (0, 0.0435, -0.001542) turned by
    // roll = -0.08726646255 about x, and the chain then runs straight along its z:
    // 0.0164 + 0.054 + 0.0384 + 0.0267 = 0.1355 m to link_3.0_tip. Rx(roll) (0, 0, L) =
    // (0, -L sin roll, L cos roll). The tested point (0.006, -0.004, 0.011) is in the
    // tip frame, which has the same rotation.
    let allegro = common::shared_hand(&dir, spec("allegro_right.urdf"));
    let m = &allegro.model;
    let mut data = HandData::new(m);
    let mut q = vec![0.0; m.nq()];
    // joint_12.0 has lower limit 0.263; FK does not care, but keep q in range anyway.
    q[m.joint_index("joint_12.0").unwrap()] = 0.263;
    forward_kinematics(m, &mut data, &q);
    let (s, c) = (-0.08726646255f64).sin_cos();
    let l = 0.1355;
    let tip = Vector3::new(0.0, 0.0435 - l * s, -0.001542 + l * c);
    let off = Vector3::new(0.006, -0.004 * c - 0.011 * s, -0.004 * s + 0.011 * c);
    let k = m.finger_index("link_3.0_tip").unwrap();
    let err = (data.x_wt[k].translation.vector - tip).norm()
        + (data.p_wpad[k].coords - (tip + off)).norm();
    assert!(
        err <= 1e-14,
        "allegro index at q = 0: tip {:?}, pad {:?}",
        data.x_wt[k].translation.vector,
        data.p_wpad[k]
    );
}

/// Central-difference step (rad or m). The central difference of a smooth p(q) errs by
/// h^2/6 |p'''| (truncation) plus about eps |p| / h (round-off in the two FK
/// evaluations). For these hands |p| and |p'''| are below ~0.3 m, so h = 1e-5 gives an
/// error of ~1e-11 m per column, near the optimum h ~ eps^(1/3).
const FD_STEP: f64 = 1e-5;

/// Relative error bound. Columns are m/rad (revolute) or m/m (prismatic), so each
/// column's error is divided by the largest column norm of the same joint kind on that
/// finger: the scale of how fast the point moves per unit joint motion. (Dividing column
/// by column would blow up the finite-difference noise on a column that is nearly zero
/// because the joint axis passes close to the point.) The expected error is ~1e-9 on
/// columns of 1e-2..1e-1 m; a wrong axis, sign, lever arm or mimic multiplier is O(1).
const JAC_REL_TOL: f64 = 1e-6;

/// Compare an analytic Jacobian of finger `k` (3 x n_q) with central differences of
/// `eval(q)`; returns the relative error as defined at [`JAC_REL_TOL`].
fn fd_relative_error(
    model: &HandModel,
    k: usize,
    q: &[f64],
    jac: &Matrix3xX<f64>,
    mut eval: impl FnMut(&[f64]) -> Vector3<f64>,
    what: &str,
) -> f64 {
    let on_chain: Vec<bool> = (0..model.nq())
        .map(|v| model.fingers[k].joints.iter().any(|j| j.var == v))
        .collect();
    let mut fd = Matrix3xX::zeros(model.nq());
    for v in 0..model.nq() {
        let mut qp = q.to_vec();
        let mut qm = q.to_vec();
        qp[v] += FD_STEP;
        qm[v] -= FD_STEP;
        let col = (eval(&qp) - eval(&qm)) / (2.0 * FD_STEP);
        fd.set_column(v, &col);
        if !on_chain[v] {
            // Off the chain, the finger does not move at all: both exactly zero.
            assert!(
                col == Vector3::zeros() && jac.column(v) == Vector3::zeros(),
                "finger {}: {what} column of '{}' (not on the chain) is not zero",
                model.fingers[k].name,
                model.joints[v].name
            );
        }
    }
    let kind_scale = |kind: JointKind| {
        (0..model.nq())
            .filter(|&v| on_chain[v] && model.joints[v].kind == kind)
            .map(|v| jac.column(v).norm().max(fd.column(v).norm()))
            .fold(0.0, f64::max)
    };
    let scale = [
        kind_scale(JointKind::Revolute),
        kind_scale(JointKind::Prismatic),
    ];
    let mut worst: f64 = 0.0;
    for v in (0..model.nq()).filter(|&v| on_chain[v]) {
        let s = match model.joints[v].kind {
            JointKind::Revolute => scale[0],
            JointKind::Prismatic => scale[1],
        };
        let e = (fd.column(v) - jac.column(v)).norm();
        if s == 0.0 {
            // Only possible for the angular Jacobian of a purely prismatic chain.
            assert_eq!(e, 0.0, "{what}: nonzero error on an all-zero Jacobian");
            continue;
        }
        worst = worst.max(e / s);
    }
    worst
}

#[test]
fn point_jacobian_matches_central_differences() {
    let hands = all_hands("point_jacobian_matches_central_differences (shared URDFs)");
    let mut rng = Rng::new(0x1ac0b1);
    for TestHand { label, model, .. } in &hands {
        let mut data = HandData::new(model);
        let mut fd_data = HandData::new(model);
        let mut jac = Matrix3xX::zeros(model.nq());
        let mut worst: f64 = 0.0;
        for _ in 0..CONFIGS {
            // Keep q +- h inside the limits.
            let q = random_configuration(model, &mut rng, 2.0 * FD_STEP);
            forward_kinematics(model, &mut data, &q);
            for (k, f) in model.fingers.iter().enumerate() {
                // The pad centre (the hand's nonzero tip offset) and a random material
                // point of the tip link, as the grasp's J uses.
                let pad = Vector3::from(f.pad.p_tpad);
                assert!(
                    pad.norm() > 0.0,
                    "{label}: finger {} has a zero tip offset",
                    f.name
                );
                for p_tp in [pad, pad + rng.vec3(0.01)] {
                    point_jacobian(model, &data, k, &p_tp, &mut jac);
                    let e = fd_relative_error(
                        model,
                        k,
                        &q,
                        &jac,
                        |qq| point_at(model, &mut fd_data, qq, k, &p_tp),
                        "point Jacobian",
                    );
                    assert!(
                        e <= JAC_REL_TOL,
                        "{label}, finger {}: point Jacobian relative error {e:e} at q = {q:?}, point {p_tp:?}",
                        f.name
                    );
                    worst = worst.max(e);
                }
            }
        }
        eprintln!("{label}: largest point-Jacobian relative error {worst:.2e}");
    }
}

#[test]
fn angular_jacobian_matches_central_differences() {
    let hands = all_hands("angular_jacobian_matches_central_differences (shared URDFs)");
    let mut rng = Rng::new(0xa9a9);
    for TestHand { label, model, .. } in &hands {
        let mut data = HandData::new(model);
        let mut fd_data = HandData::new(model);
        let mut jac = Matrix3xX::zeros(model.nq());
        for _ in 0..CONFIGS {
            let q = random_configuration(model, &mut rng, 2.0 * FD_STEP);
            forward_kinematics(model, &mut data, &q);
            for (k, f) in model.fingers.iter().enumerate() {
                angular_jacobian(model, &data, k, &mut jac);
                // omega: R(q + h e_v) R(q - h e_v)^T = exp([2 h omega_v]x) + O(h^3), in W.
                let mut rot = |qq: &[f64]| {
                    forward_kinematics(model, &mut fd_data, qq);
                    fd_data.x_wt[k].rotation
                };
                let on_chain: Vec<bool> = (0..model.nq())
                    .map(|v| f.joints.iter().any(|j| j.var == v))
                    .collect();
                let mut fd = Matrix3xX::zeros(model.nq());
                for v in 0..model.nq() {
                    let mut qp = q.clone();
                    let mut qm = q.clone();
                    qp[v] += FD_STEP;
                    qm[v] -= FD_STEP;
                    let d = rot(&qp) * rot(&qm).inverse();
                    fd.set_column(v, &(d.scaled_axis() / (2.0 * FD_STEP)));
                }
                // Angular columns are a unit axis times the mimic multiplier (0.5 to 1
                // rad/rad here), so an absolute bound is a relative one.
                for (v, &on) in on_chain.iter().enumerate() {
                    let e = (fd.column(v) - jac.column(v)).norm();
                    if !on {
                        assert!(
                            jac.column(v) == Vector3::zeros(),
                            "{label}: off-chain column"
                        );
                    }
                    assert!(
                        e <= JAC_REL_TOL,
                        "{label}, finger {}: angular Jacobian column '{}' error {e:e} at q = {q:?}",
                        f.name,
                        model.joints[v].name
                    );
                }
            }
        }
    }
}

/// IK round trip: random in-limit q*, every finger's target at FK(q*), solved from the
/// mid-range configuration; the residual is measured again with a fresh FK.
#[test]
fn inverse_kinematics_round_trip() {
    let hands = all_hands("inverse_kinematics_round_trip (shared URDFs)");
    let mut rng = Rng::new(0x1c_1c);
    let settings = IkSettings::default();
    for TestHand { label, model, .. } in &hands {
        let mut data = HandData::new(model);
        let mut check = HandData::new(model);
        let mut worst: f64 = 0.0;
        for trial in 0..10 {
            let q_star = random_configuration(model, &mut rng, 1e-3);
            forward_kinematics(model, &mut check, &q_star);
            let targets: Vec<IkTarget> = (0..model.fingers.len())
                .map(|k| IkTarget {
                    finger: k,
                    p_w: check.p_wpad[k],
                })
                .collect();
            let mut q = model.mid_configuration();
            let res = inverse_kinematics(model, &mut data, &targets, &mut q, &settings)
                .unwrap_or_else(|e| panic!("{label}, trial {trial}: {e} (q* = {q_star:?})"));
            assert!(res <= 1e-9, "{label}: reported residual {res:e} m");
            for (v, j) in model.joints.iter().enumerate() {
                assert!(
                    j.within_limits(q[v], 0.0),
                    "{label}: IK left joint '{}' at {} outside [{}, {}]",
                    j.name,
                    q[v],
                    j.lower,
                    j.upper
                );
            }
            forward_kinematics(model, &mut check, &q);
            for t in &targets {
                let r = (check.p_wpad[t.finger] - t.p_w).norm();
                assert!(
                    r <= 1e-9,
                    "{label}, finger {}: pad is {r:e} m from its target after IK (reported {res:e})",
                    model.fingers[t.finger].name
                );
                worst = worst.max(r);
            }
        }
        eprintln!("{label}: largest IK round-trip residual {worst:.2e} m");
    }
}

/// A bound on how far a pad centre can be from W's origin: the triangle inequality over
/// the chain's fixed translations, the tip offset and the prismatic travel.
fn reach_bound(model: &HandModel, k: usize) -> f64 {
    let f = &model.fingers[k];
    let mut r = f.x_last_t.translation.vector.norm() + Vector3::from(f.pad.p_tpad).norm();
    for j in &f.joints {
        r += j.x_prev_j.translation.vector.norm();
        if j.kind == JointKind::Prismatic {
            let v = &model.joints[j.var];
            r += (j.multiplier * v.lower + j.offset)
                .abs()
                .max((j.multiplier * v.upper + j.offset).abs());
        }
    }
    r
}

#[test]
fn inverse_kinematics_reports_a_far_target_as_unreachable() {
    let hands = all_hands("inverse_kinematics_reports_a_far_target_as_unreachable (shared URDFs)");
    let settings = IkSettings::default();
    for TestHand { label, model, .. } in &hands {
        let mut data = HandData::new(model);
        let k = model.fingers.len() - 1;
        let bound = reach_bound(model, k);
        let target = Point3::new(3.0, -2.0, 6.0); // 7 m from the palm
        let dist = target.coords.norm();
        assert!(bound < 1.0, "{label}: reach bound {bound} m");
        let mut q = model.mid_configuration();
        let err = inverse_kinematics(
            model,
            &mut data,
            &[IkTarget {
                finger: k,
                p_w: target,
            }],
            &mut q,
            &settings,
        )
        .expect_err(&format!("{label}: a target {dist} m away was reached"));
        let Error::Unreachable {
            finger,
            target: t,
            residual,
        } = &err
        else {
            panic!("{label}: expected Error::Unreachable, got {err:?}");
        };
        assert_eq!(finger, &model.fingers[k].name);
        assert_eq!(t, &[3.0, -2.0, 6.0]);
        // The residual is the distance of the best configuration's pad from the target
        // (q receives that configuration), and at least the distance minus the reach.
        let mut check = HandData::new(model);
        forward_kinematics(model, &mut check, &q);
        let actual = (check.p_wpad[k] - target).norm();
        assert!(
            (residual - actual).abs() <= 1e-12,
            "{label}: residual {residual} vs actual {actual}"
        );
        assert!(
            *residual >= dist - bound && *residual <= dist + bound,
            "{label}: residual {residual}"
        );
        for (v, j) in model.joints.iter().enumerate() {
            assert!(
                j.within_limits(q[v], 0.0),
                "{label}: best q outside the limits"
            );
        }
        assert!(err.to_string().contains("unreachable"), "{err}");
    }
}

/// A target just beyond the Franka hand's travel: the left pad moves on the segment
/// x = 0, z = 0.10365, y in [0.00758, 0.04758] (opening 0 to 0.04 m), so the best it can
/// do for (0, 0.1, 0.10365) is the end of the segment, 0.1 - 0.04758 = 0.05242 m away,
/// with the joint at its upper limit.
#[test]
fn inverse_kinematics_residual_of_a_target_beyond_the_franka_travel() {
    let Some(dir) =
        shared_robots_dir("inverse_kinematics_residual_of_a_target_beyond_the_franka_travel")
    else {
        return;
    };
    let spec = common::SHARED_ROBOTS
        .iter()
        .find(|r| r.file == "franka_hand.urdf")
        .unwrap();
    let hand = common::shared_hand(&dir, spec);
    let model = &hand.model;
    let mut data = HandData::new(model);
    let mut q = model.mid_configuration();
    let target = Point3::new(0.0, 0.1, 0.0584 + 0.04525);
    let err = inverse_kinematics(
        model,
        &mut data,
        &[IkTarget {
            finger: 0,
            p_w: target,
        }],
        &mut q,
        &IkSettings::default(),
    )
    .expect_err("the target is beyond the travel");
    match err {
        Error::Unreachable { residual, .. } => {
            assert!(
                (residual - (0.1 - 0.04758)).abs() <= 1e-12,
                "residual {residual}"
            );
        }
        e => panic!("expected Unreachable, got {e:?}"),
    }
    assert_eq!(q, vec![0.04], "the joint should stop at its upper limit");
}

/// The test hand's mimic joints, worked out from its URDF: b_mimic = -0.5 a_spin + 0.1
/// and b_slide = 2 a_slide - 0.01 are not variables, and their limits bound their
/// sources: b_mimic in [-2, 2] gives a_spin in [(2 - 0.1)/-0.5, (-2 - 0.1)/-0.5] =
/// [-3.8, 4.2] (the multiplier is negative, so the ends swap), b_slide in [-0.1, 0.1]
/// gives a_slide in [-0.045, 0.055], which its own [-0.02, 0.03] lies inside.
#[test]
fn mimic_joints_follow_their_source_with_multiplier_and_offset() {
    let hand = common::mimic_mix_hand();
    let m = &hand.model;
    let names: Vec<&str> = m.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["a_slide", "a_spin", "b_hinge"]);
    let lim = |n: &str| {
        let j = &m.joints[m.joint_index(n).unwrap()];
        (j.lower, j.upper)
    };
    let (lo, hi) = lim("a_spin");
    assert!(
        (lo + 3.8).abs() <= 1e-15 && (hi - 4.2).abs() <= 1e-15,
        "a_spin limits [{lo}, {hi}]"
    );
    assert_eq!(lim("a_slide"), (-0.02, 0.03));
    assert_eq!(lim("b_hinge"), (-1.0, 1.0));
    let b = &m.fingers[m.finger_index("b").unwrap()];
    let coupling: Vec<(&str, usize, f64, f64)> = b
        .joints
        .iter()
        .map(|j| (j.name.as_str(), j.var, j.multiplier, j.offset))
        .collect();
    assert_eq!(
        coupling,
        [
            ("b_hinge", 2, 1.0, 0.0),
            ("b_mimic", 1, -0.5, 0.1),
            ("b_slide", 0, 2.0, -0.01)
        ]
    );
    // A mimic joint's name resolves to its source's variable.
    assert_eq!(m.joint_index("b_mimic"), Some(1));
}

/// Regression: a LEAP hand configuration whose four targets inverse kinematics used to
/// report unreachable (thumb residual 2.3 cm) although each finger alone converges from
/// the mid-range start. In the stacked solve the thumb ended in a local minimum at its
/// limits, and every restart re-drew all four fingers at once, from Halton points whose
/// bases (41..53 for the thumb's variables 12..15) put the first starts on a diagonal.
#[test]
fn inverse_kinematics_restarts_only_the_fingers_not_yet_placed() {
    let Some(dir) =
        shared_robots_dir("inverse_kinematics_restarts_only_the_fingers_not_yet_placed")
    else {
        return;
    };
    let spec = common::SHARED_ROBOTS
        .iter()
        .find(|r| r.file == "leap_right.urdf")
        .unwrap();
    let hand = common::shared_hand(&dir, spec);
    let model = &hand.model;
    let q_star = [
        1.0164207594611945,
        0.06332891355087944,
        1.1426678710269416,
        0.4978530853770312,
        0.7509553566792959,
        -0.8338075205028673,
        1.6302760537335343,
        0.02450399715118262,
        0.4341161242499813,
        -0.9707143654995631,
        0.053261905490214034,
        0.534009748499987,
        1.7160068867822953,
        1.219389281591353,
        0.8829507556263894,
        1.5773354205922343,
    ];
    let mut data = HandData::new(model);
    forward_kinematics(model, &mut data, &q_star);
    let targets: Vec<IkTarget> = (0..model.fingers.len())
        .map(|k| IkTarget {
            finger: k,
            p_w: data.p_wpad[k],
        })
        .collect();
    let mut q = model.mid_configuration();
    inverse_kinematics(model, &mut data, &targets, &mut q, &IkSettings::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let mut check = HandData::new(model);
    forward_kinematics(model, &mut check, &q);
    for t in &targets {
        assert!((check.p_wpad[t.finger] - t.p_w).norm() <= 1e-9);
    }
    for (v, j) in model.joints.iter().enumerate() {
        assert!(j.within_limits(q[v], 0.0));
    }
}
