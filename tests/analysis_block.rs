//! Two opposed fingers, each a single prismatic joint, squeezing a rigid block with
//! normal force N under a tangential load at the block centre.
//!
//! Independent oracle: with the load at the centre, moment balance about the axis
//! normal to both the load and the line of the contacts forces the two tangential
//! forces to be equal whatever the pad compliances, and the normal forces do not
//! change (the block's motion, a translation along the load plus a rotation about that
//! axis, moves the contacts tangentially only). Each contact slips at mu N, so
//! alpha_max = 2 mu N. This grasp has a rank-5 G (the block may spin about the line
//! through the contacts): the analysis must work on range(G), not report instability.

use graspwell::analysis::{
    ConstraintKind, Direction, Grasp, Settings, Squeeze, Workspace, alpha_max, alpha_max_linear,
    preload,
};
use graspwell::error::Source;
use graspwell::grasp::contact_frame;
use graspwell::hand::{FingerSpec, HandModel, Pad, build_hand};
use graspwell::object::ObjectModel;
use nalgebra::{Isometry3, Point3, Vector3};

const URDF: &str = r#"<robot name="block_gripper">
  <link name="palm"/>
  <link name="left_tip"/>
  <link name="right_tip"/>
  <joint name="left" type="prismatic">
    <parent link="palm"/><child link="left_tip"/>
    <origin xyz="-0.05 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="1000" velocity="1"/>
  </joint>
  <joint name="right" type="prismatic">
    <parent link="palm"/><child link="right_tip"/>
    <origin xyz="0.05 0 0"/><axis xyz="-1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="1000" velocity="1"/>
  </joint>
</robot>"#;

const HALF_WIDTH: f64 = 0.02;
const MU: f64 = 0.5;
const SQUEEZE: f64 = 10.0;

fn hand(c_t: [f64; 2]) -> HandModel {
    let robot = urdf_rs::read_from_string(URDF).expect("test URDF parses");
    let pad = |c_t: f64| Pad {
        p_tpad: [0.0; 3],
        radius: 0.005,
        c_normal: 1.0e-5,
        c_tangential: c_t,
        mu: MU,
    };
    let specs = [
        FingerSpec {
            name: "left".into(),
            base_link: "palm".into(),
            tip_link: "left_tip".into(),
            pad: pad(c_t[0]),
        },
        FingerSpec {
            name: "right".into(),
            base_link: "palm".into(),
            tip_link: "right_tip".into(),
            pad: pad(c_t[1]),
        },
    ];
    let mut h = build_hand("block_gripper", &robot, &Source::Api, &specs, &|i| {
        format!("finger[{i}]")
    })
    .unwrap();
    h.kp = vec![2000.0, 2000.0];
    h
}

fn block_grasp(h: &HandModel) -> Grasp<'_> {
    let up = Vector3::z();
    let frames = vec![
        contact_frame(Point3::new(-HALF_WIDTH, 0.0, 0.0), &Vector3::x(), &up),
        contact_frame(Point3::new(HALF_WIDTH, 0.0, 0.0), &-Vector3::x(), &up),
    ];
    Grasp {
        hand: h,
        object: ObjectModel::rigid(frames),
        fingers: vec![0, 1],
        x_wo: Isometry3::identity(),
        kp: h.kp.clone(),
        mu: vec![MU, MU],
    }
}

fn squeeze() -> Squeeze {
    Squeeze {
        lambda: SQUEEZE,
        pattern: None,
    }
}

#[test]
fn linear_mode_gives_two_mu_n_also_with_unequal_pads() {
    for c_t in [[2.0e-5, 2.0e-5], [1.0e-5, 4.0e-5]] {
        let h = hand(c_t);
        let g = block_grasp(&h);
        let settings = Settings::default();
        let pre = preload(&g, &squeeze(), &h.mid_configuration(), &settings).unwrap();
        assert_eq!(
            pre.g_rank, 5,
            "two point contacts give a rank-5 grasp matrix"
        );
        let mut ws = Workspace::new(&g);
        for dir in [[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]] {
            let r = alpha_max_linear(&g, &pre, &Direction::force(dir), &settings, &mut ws).unwrap();
            let expected = 2.0 * MU * SQUEEZE;
            assert!(
                (r.alpha_max - expected).abs() <= 1e-9 * expected,
                "c_t {c_t:?}, direction {dir:?}: alpha_max {} vs 2 mu N = {expected}",
                r.alpha_max
            );
            assert_eq!(r.binding.kind, ConstraintKind::Friction);
            // Both contacts slip together: the tangential forces are equal.
            let t: Vec<f64> = r.limit.f_c.iter().map(|f| f[0].hypot(f[1])).collect();
            assert!(
                (t[0] - t[1]).abs() <= 1e-9 * expected,
                "tangential split {t:?}"
            );
        }
    }
}

#[test]
fn continuation_without_updates_matches_linear_and_with_updates_stays_within_half_a_percent() {
    let h = hand([1.0e-5, 4.0e-5]);
    let g = block_grasp(&h);
    let pre = preload(&g, &squeeze(), &h.mid_configuration(), &Settings::default()).unwrap();
    let mut ws = Workspace::new(&g);
    let dir = Direction::force([0.0, 0.0, 1.0]);
    let expected = 2.0 * MU * SQUEEZE;
    let frozen = Settings {
        update_geometry: false,
        ..Settings::default()
    };
    let r = alpha_max(&g, &pre, &dir, &frozen, &mut ws).unwrap();
    assert!(
        (r.alpha_max - expected).abs() <= 2.0 * frozen.alpha_tolerance * expected,
        "frozen continuation {} vs {expected}",
        r.alpha_max
    );
    // With geometry updates the block turns a little about the axis normal to the load
    // and the contact line (the pads' tangential compliances differ), so the
    // world-fixed load gains a component along the contact normals that unloads one
    // contact: a small, first-order-in-rotation change.
    let r = alpha_max(&g, &pre, &dir, &Settings::default(), &mut ws).unwrap();
    assert_eq!(r.binding.kind, ConstraintKind::Friction);
    let rel = (r.alpha_max - expected).abs() / expected;
    assert!(
        rel <= 5e-3,
        "continuation {} vs {expected}: {rel:.2e}",
        r.alpha_max
    );
    assert!(
        r.limit.max_residual_rel <= 1e-9,
        "equilibrium residual {:.2e}",
        r.limit.max_residual_rel
    );
}

#[test]
fn a_moment_about_the_contact_line_is_uncontrollable() {
    let h = hand([2.0e-5, 2.0e-5]);
    let g = block_grasp(&h);
    let settings = Settings::default();
    let pre = preload(&g, &squeeze(), &h.mid_configuration(), &settings).unwrap();
    let mut ws = Workspace::new(&g);
    let dir = Direction::wrench([0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
    for r in [
        alpha_max(&g, &pre, &dir, &settings, &mut ws).unwrap(),
        alpha_max_linear(&g, &pre, &dir, &settings, &mut ws).unwrap(),
    ] {
        assert_eq!(r.alpha_max, 0.0);
        assert_eq!(r.binding.kind, ConstraintKind::Uncontrollable);
    }
}
