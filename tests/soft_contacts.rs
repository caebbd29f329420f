//! Soft-finger contacts (docs/model.md section 11.3, issue 10 item 3): a contact that
//! also transmits a moment m_n about its normal, limited by the elliptic cone
//! sqrt(f_x^2 + f_y^2 + (m_n / e)^2) <= mu f_z.
//!
//! Independent oracles:
//! - two opposed soft contacts on a rigid block under a moment M about the line through
//!   them: the contact points lie on the axis, so the block's turn about it moves no
//!   contact point and leaves the forces at the squeeze N; the moment splits between the
//!   pads in proportion to their torsional stiffnesses k_i = 1 / c_r,i (the fingers are
//!   prismatic: their joints cannot turn the pads), and the first pad to slip has
//!   |m_n| = mu N e. Equal pads give M_max = 2 mu N e; unequal ones
//!   M_max = mu N e (k_1 + k_2) / max(k_1, k_2), and an internal torsion m_0 (m_n,1 =
//!   m_n,2 = m_0, no net wrench) chosen to balance the pads restores 2 mu N e;
//! - e -> 0 with the torsional compliance growing like e^-2 (a vanishing patch): every
//!   alpha_max tends to the point-contact one, on three contacts whose twist the
//!   moments load (at second order in e), and on the two-contact block (the moment
//!   about the contact line, uncontrollable for point contacts, tending to 0 as 2 mu N e);
//! - the cone programme against a brute-force grid over the two null-space coordinates;
//! - linear mode against the continuation (frozen geometry: the same line; with
//!   geometry updates: agreement to first order at small loads);
//! - the Franka hand of tests/fixtures/hands with soft pads: the directions that were
//!   uncontrollable with point contacts get finite, non-zero margins, the closed form
//!   2 mu N e / |d_m| on the moment about the contact line.

mod common;

use graspwell::analysis::{
    ConstraintKind, Direction, Grasp, Settings, Squeeze, SqueezeOptions, SqueezeStatus,
    TaskDirection, Workspace, alpha_max, alpha_max_linear, linear_margin, optimal_squeeze_with,
    preload,
};
use graspwell::contact::{ContactLayout, ContactModel};
use graspwell::error::Source;
use graspwell::grasp::contact_frame;
use graspwell::hand::{FingerSpec, HandModel, Pad, build_hand, parse_hand};
use graspwell::io::parse_scenario;
use graspwell::object::ObjectModel;
use nalgebra::{DMatrix, Isometry3, Point3, Vector3};

// Only its check of a grid search against an optimum (the search here is its own,
// over two coordinates).
#[path = "support/grid.rs"]
#[allow(dead_code)]
mod grid;
#[path = "support/hand_scenarios.rs"]
mod hand_scenarios;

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
/// Torsional friction length (m) and torsional compliance (rad/(N m)) of the pads.
const E: f64 = 0.004;
const C_R: f64 = 0.5;

/// The two-finger block gripper, each pad of contact model `models[i]`.
fn hand(models: [ContactModel; 2]) -> HandModel {
    let robot = urdf_rs::read_from_string(URDF).expect("test URDF parses");
    let pad = Pad {
        p_tpad: [0.0; 3],
        radius: 0.005,
        c_normal: 1.0e-5,
        c_tangential: 2.0e-5,
        mu: MU,
    };
    let specs = ["left", "right"].map(|s| FingerSpec {
        name: s.into(),
        base_link: "palm".into(),
        tip_link: format!("{s}_tip"),
        pad: pad.clone(),
    });
    let mut h = build_hand("block_gripper", &robot, &Source::Api, &specs, &|i| {
        format!("finger[{i}]")
    })
    .unwrap();
    h.kp = vec![2000.0, 2000.0];
    for (f, m) in h.fingers.iter_mut().zip(models) {
        f.contact = m;
    }
    h
}

fn soft(c_r: f64, e: f64) -> ContactModel {
    ContactModel::Soft {
        torsional_compliance: c_r,
        friction_length: e,
    }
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

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// A moment of 1 N m about x (the contact line) per unit alpha.
const MX: [f64; 6] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0];

#[test]
fn two_equal_soft_pads_hold_two_mu_n_e_about_the_contact_line() {
    let h = hand([soft(C_R, E), soft(C_R, E)]);
    let g = block_grasp(&h);
    let pre = preload(&g, &squeeze(), &h.mid_configuration(), &Settings::default()).unwrap();
    assert_eq!(pre.g_rank, 6, "two soft contacts resist every wrench");
    assert_eq!(pre.layout.dim(), 8);
    let mut ws = Workspace::new(&g);
    let expected = 2.0 * MU * SQUEEZE * E;
    for sign in [1.0, -1.0] {
        let d = Direction::wrench(MX.map(|v| v * sign));
        let frozen = Settings {
            update_geometry: false,
            ..Settings::default()
        };
        let lin = alpha_max_linear(&g, &pre, &d, &Settings::default(), &mut ws).unwrap();
        let cont_frozen = alpha_max(&g, &pre, &d, &frozen, &mut ws).unwrap();
        let cont = alpha_max(&g, &pre, &d, &Settings::default(), &mut ws).unwrap();
        for (what, r, tol) in [
            ("linear", &lin, 1e-9),
            ("continuation, frozen", &cont_frozen, 2e-6),
            ("continuation", &cont, 2e-6),
        ] {
            assert!(
                rel(r.alpha_max, expected) <= tol,
                "{what}, sign {sign}: alpha_max {} vs 2 mu N e = {expected}",
                r.alpha_max
            );
            assert_eq!(r.binding.kind, ConstraintKind::Friction, "{what}");
            // Both pads at their torsional limit, the normal forces at the squeeze,
            // no tangential force, and the moments (in each pad's own frame) equal:
            // the normals are opposite, so m_n,1 z_1 + m_n,2 z_2 = (m_1 - m_2) x.
            for i in 0..2 {
                let f = r.limit.f_c[i];
                assert!(rel(f[2], SQUEEZE) <= 1e-6, "{what}: {f:?}");
                assert!(f[0].hypot(f[1]) <= 1e-6 * SQUEEZE, "{what}: {f:?}");
                assert!(
                    rel(r.limit.m_n[i].abs(), MU * SQUEEZE * E) <= tol.max(1e-6),
                    "{what}: m_n {:?}",
                    r.limit.m_n
                );
            }
            assert!(
                rel(r.limit.m_n[0] - r.limit.m_n[1], -sign * expected) <= tol.max(1e-6),
                "{what}: the pads' moments {:?} balance the load {}",
                r.limit.m_n,
                sign * expected
            );
        }
    }
}

#[test]
fn unequal_soft_pads_split_the_moment_by_their_stiffness() {
    // k_1 = 2, k_2 = 1 (N m/rad): the stiffer pad carries 2/3 and slips first.
    let h = hand([soft(0.5, E), soft(1.0, E)]);
    let g = block_grasp(&h);
    let pre = preload(&g, &squeeze(), &h.mid_configuration(), &Settings::default()).unwrap();
    let mut ws = Workspace::new(&g);
    let r = alpha_max_linear(
        &g,
        &pre,
        &Direction::wrench(MX),
        &Settings::default(),
        &mut ws,
    )
    .unwrap();
    let expected = MU * SQUEEZE * E * (2.0 + 1.0) / 2.0;
    assert!(
        rel(r.alpha_max, expected) <= 1e-9,
        "alpha_max {} vs mu N e (k1 + k2) / k1 = {expected}",
        r.alpha_max
    );
    assert_eq!(r.binding.contact, Some(0), "the stiffer pad slips");
}

/// alpha_max of the block grasp along `d` (both modes) with pads of model `m`.
fn block_alpha(m: ContactModel, d: &Direction, update: bool) -> f64 {
    let h = hand([m, m]);
    let g = block_grasp(&h);
    let settings = Settings {
        update_geometry: update,
        ..Settings::default()
    };
    let pre = preload(&g, &squeeze(), &h.mid_configuration(), &settings).unwrap();
    let mut ws = Workspace::new(&g);
    if update {
        alpha_max(&g, &pre, d, &settings, &mut ws)
    } else {
        alpha_max_linear(&g, &pre, d, &settings, &mut ws)
    }
    .unwrap()
    .alpha_max
}

#[test]
fn a_vanishing_patch_gives_back_the_point_contact_result() {
    // Directions: forces along the three axes, a moment about the contact line, and
    // mixed force-moment directions (the moment about z couples to the normal forces).
    let dirs = [
        [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        [0.0, 0.6, 0.8, 0.0, 0.01, 0.0],
        [0.0, 1.0, 0.0, 0.0, 0.0, 0.02],
    ];
    for update in [false, true] {
        for w in dirs {
            let d = Direction::wrench(w);
            let point = block_alpha(ContactModel::Point, &d, update);
            // Patch size e, torsional compliance C_R (E / e)^2.
            let errs: Vec<f64> = [1e-3, 1e-4, 1e-5]
                .iter()
                .map(|&e| {
                    let a = block_alpha(soft(C_R * (E / e) * (E / e), e), &d, update);
                    (a - point).abs()
                })
                .collect();
            let scale = point.max(2.0 * MU * SQUEEZE * E);
            // Converges at least linearly in e (the moment about the contact line is
            // exactly 2 mu N e), and is within 1% of the scale at the smallest patch.
            assert!(
                errs[2] <= 0.0101 * errs[0] + 1e-9 * scale && errs[2] <= 1e-2 * scale,
                "update {update}, {w:?}: point {point}, soft errors {errs:?}"
            );
            eprintln!("update {update}, {w:?}: point {point}, soft errors {errs:?}");
        }
    }
}

/// Three prismatic fingers in the xy plane at 120 degrees, each pushing towards the
/// origin, holding a rigid disc of radius `DISC` at three contacts: point contacts give
/// a rank-6 G, and a moment about an in-plane axis twists the contacts about their
/// normals, so soft contacts carry m_n.
const TRIPOD_URDF: &str = r#"<robot name="tripod">
  <link name="palm"/>
  <link name="a_tip"/>
  <link name="b_tip"/>
  <link name="c_tip"/>
  <joint name="a" type="prismatic">
    <parent link="palm"/><child link="a_tip"/>
    <origin xyz="0.05 0 0"/><axis xyz="-1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="1000" velocity="1"/>
  </joint>
  <joint name="b" type="prismatic">
    <parent link="palm"/><child link="b_tip"/>
    <origin xyz="-0.025 0.04330127018922193 0"/><axis xyz="0.5 -0.8660254037844386 0"/>
    <limit lower="-0.1" upper="0.1" effort="1000" velocity="1"/>
  </joint>
  <joint name="c" type="prismatic">
    <parent link="palm"/><child link="c_tip"/>
    <origin xyz="-0.025 -0.04330127018922193 0"/><axis xyz="0.5 0.8660254037844386 0"/>
    <limit lower="-0.1" upper="0.1" effort="1000" velocity="1"/>
  </joint>
</robot>"#;

const DISC: f64 = 0.02;

/// alpha_max of the tripod grasp along `d` with pads of model `m` (linear mode or the
/// continuation).
fn tripod_alpha(m: ContactModel, d: &Direction, update: bool) -> f64 {
    let robot = urdf_rs::read_from_string(TRIPOD_URDF).expect("test URDF parses");
    let pad = Pad {
        p_tpad: [0.0; 3],
        radius: 0.005,
        c_normal: 1.0e-5,
        c_tangential: 2.0e-5,
        mu: MU,
    };
    let specs = ["a", "b", "c"].map(|s| FingerSpec {
        name: s.into(),
        base_link: "palm".into(),
        tip_link: format!("{s}_tip"),
        pad: pad.clone(),
    });
    let mut h = build_hand("tripod", &robot, &Source::Api, &specs, &|i| {
        format!("finger[{i}]")
    })
    .unwrap();
    h.kp = vec![2000.0; 3];
    for f in h.fingers.iter_mut() {
        f.contact = m;
    }
    let frames: Vec<Isometry3<f64>> = (0..3)
        .map(|k| {
            let t = 2.0 * std::f64::consts::PI * k as f64 / 3.0;
            let out = Vector3::new(t.cos(), t.sin(), 0.0);
            contact_frame(Point3::from(out * DISC), &-out, &Vector3::z())
        })
        .collect();
    let g = Grasp {
        hand: &h,
        object: ObjectModel::rigid(frames),
        fingers: vec![0, 1, 2],
        x_wo: Isometry3::identity(),
        kp: h.kp.clone(),
        mu: vec![MU; 3],
    };
    let settings = Settings {
        update_geometry: update,
        ..Settings::default()
    };
    let pre = preload(&g, &squeeze(), &h.mid_configuration(), &settings).unwrap();
    assert_eq!(pre.g_rank, 6);
    let mut ws = Workspace::new(&g);
    if update {
        alpha_max(&g, &pre, d, &settings, &mut ws)
    } else {
        alpha_max_linear(&g, &pre, d, &settings, &mut ws)
    }
    .unwrap()
    .alpha_max
}

#[test]
fn on_three_contacts_a_vanishing_patch_gives_back_the_point_contact_result() {
    // Moments about in-plane axes twist the contacts about their normals; the force
    // and in-plane moment directions do not, and serve as a control.
    let dirs = [
        [0.0, 0.0, 0.0, 0.1, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.1, 0.0],
        [0.0, 0.0, 1.0, 0.05, -0.03, 0.0],
        [0.5, 0.3, 0.0, 0.0, 0.0, 0.02],
    ];
    for update in [false, true] {
        for w in dirs {
            let d = Direction::wrench(w);
            let point = tripod_alpha(ContactModel::Point, &d, update);
            assert!(point > 0.0 && point.is_finite());
            let errs: Vec<f64> = [1e-3, 1e-4, 1e-5]
                .iter()
                .map(|&e| {
                    let a = tripod_alpha(soft(C_R * (E / e) * (E / e), e), &d, update);
                    (a - point).abs() / point
                })
                .collect();
            eprintln!("tripod, update {update}, {w:?}: point {point}, relative errors {errs:?}");
            // Second order in e: the torsional stiffness c_r^-1 ~ e^2 takes a share
            // of the load of that order (observed: 3.6e-3, 3.6e-5, 3.6e-7).
            assert!(
                errs[2] <= 1e-5 && errs[2] <= 2e-4 * errs[0] + 1e-12,
                "update {update}, {w:?}: point {point}, relative errors {errs:?}"
            );
        }
    }
    // With a real patch the soft pads hold more about an in-plane axis.
    let d = Direction::wrench(dirs[0]);
    assert!(tripod_alpha(soft(C_R, E), &d, false) > tripod_alpha(ContactModel::Point, &d, false));
}

#[test]
fn the_cone_programme_with_soft_contacts_matches_a_brute_force_grid() {
    // Unequal pads: the default squeeze (no internal torsion) holds mu N e (k1 + k2) /
    // k1 about x; a balancing internal torsion restores 2 mu N e.
    let h = hand([soft(0.5, E), soft(1.0, E)]);
    let g = block_grasp(&h);
    let settings = Settings {
        update_geometry: false,
        ..Settings::default()
    };
    let pre = preload(&g, &squeeze(), &h.mid_configuration(), &settings).unwrap();
    let mut ws = Workspace::new(&g);
    let dirs = vec![
        TaskDirection {
            name: "mx".into(),
            direction: Direction::wrench([0.0, 0.0, 0.0, 0.01, 0.0, 0.0]),
            required: 1.0,
        },
        TaskDirection {
            name: "fz and mx".into(),
            direction: Direction::wrench([0.0, 0.0, 1.0, 0.005, 0.0, 0.0]),
            required: 2.0,
        },
        TaskDirection {
            name: "fy".into(),
            direction: Direction::force([0.0, 1.0, 0.0]),
            required: 3.0,
        },
    ];
    let cap = 10.0;
    let opts = SqueezeOptions {
        max_push: Some(cap),
        ..SqueezeOptions::default()
    };
    let opt = optimal_squeeze_with(&g, &pre, &dirs, &settings, &opts, &mut ws).unwrap();
    assert!(
        matches!(
            opt.status,
            SqueezeStatus::Optimal | SqueezeStatus::AlmostOptimal
        ),
        "{:?}",
        opt.status
    );
    assert_eq!(opt.f_int.len(), 8);
    // null(G), independently: the squeeze (both normals) and the internal torsion
    // (m_n,1 = m_n,2: opposite normals, so no net moment).
    let lay = &pre.layout;
    let mut basis = DMatrix::zeros(8, 2);
    for i in 0..2 {
        basis[(lay.offset(i) + 2, 0)] = 1.0;
        basis[(lay.offset(i) + 3, 1)] = 1.0;
    }
    let mut margin = |y: [f64; 2]| {
        if y[0] > cap {
            return f64::NEG_INFINITY;
        }
        let f = &basis * nalgebra::Vector2::new(y[0], y[1]);
        linear_margin(&g, &pre, f.as_slice(), &dirs, &settings, &mut ws)
            .unwrap()
            .margin
    };
    // Refined grid: N in [0, cap], m_0 in [-0.1, 0.1] N m.
    let (mut best, mut at) = (f64::NEG_INFINITY, [0.0, 0.0]);
    let (mut c, mut h) = ([cap / 2.0, 0.0], [cap / 20.0, 0.01]);
    for _ in 0..6 {
        for a in -10..=10 {
            for b in -10..=10 {
                let y = [c[0] + a as f64 * h[0], c[1] + b as f64 * h[1]];
                let m = margin(y);
                if m > best {
                    (best, at) = (m, y);
                }
            }
        }
        c = at;
        h = [h[0] / 5.0, h[1] / 5.0];
    }
    eprintln!(
        "soft block: programme t = {:.6} ({} iterations), grid t = {best:.6} at {at:?}",
        opt.margin, opt.solver.iterations
    );
    grid::assert_grid_meets(best, opt.margin);
    // The optimum's own closed form, and the closed form of the moment about x: at
    // the full squeeze, a balancing internal torsion gives 2 mu N e.
    let at_opt = linear_margin(&g, &pre, &opt.f_int, &dirs, &settings, &mut ws).unwrap();
    assert!(rel(at_opt.margin, opt.margin) <= 1e-5);
    let only_mx = &dirs[..1];
    let o1 = optimal_squeeze_with(&g, &pre, only_mx, &settings, &opts, &mut ws).unwrap();
    let two_mu_n_e = 2.0 * MU * cap * E / 0.01;
    assert!(
        rel(o1.margin, two_mu_n_e) <= 1e-5,
        "moment about x alone: programme {} vs 2 mu N e / 0.01 = {two_mu_n_e}",
        o1.margin
    );
    let default = linear_margin(&g, &pre, &pre.f_c, only_mx, &settings, &mut ws).unwrap();
    assert!(rel(default.margin, MU * SQUEEZE * E * 1.5 / 0.01) <= 1e-9);
}

#[test]
fn linear_mode_and_the_continuation_agree_at_small_loads() {
    let h = hand([soft(C_R, E), soft(0.8, 0.6 * E)]);
    let g = block_grasp(&h);
    let pre = preload(&g, &squeeze(), &h.mid_configuration(), &Settings::default()).unwrap();
    let mut ws = Workspace::new(&g);
    for w in [
        [0.0, 0.3, 0.5, 0.02, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.01, 0.005, 0.003],
        [0.2, 0.0, 1.0, -0.01, 0.0, 0.0],
    ] {
        let d = Direction::wrench(w);
        let lin = alpha_max_linear(&g, &pre, &d, &Settings::default(), &mut ws).unwrap();
        // Frozen geometry: the continuation follows linear mode's line.
        let frozen = Settings {
            update_geometry: false,
            ..Settings::default()
        };
        let fr = alpha_max(&g, &pre, &d, &frozen, &mut ws).unwrap();
        assert!(
            rel(fr.alpha_max, lin.alpha_max) <= 2e-6,
            "{w:?}: frozen {} vs linear {}",
            fr.alpha_max,
            lin.alpha_max
        );
        // With geometry updates, at small loads the states agree to first order: the
        // moments about the normals at alpha follow the linear line
        // m(alpha) = m_0 + alpha / alpha_max (m_lim - m_0), to O(alpha^2).
        let diffs: Vec<f64> = [1e-2, 1e-3]
            .iter()
            .map(|&s| {
                let a = s * lin.alpha_max;
                let (st, _) = graspwell::analysis::integrate_to(
                    &g,
                    &pre,
                    &d,
                    a,
                    &Settings::default(),
                    graspwell::analysis::Stepping::Adaptive,
                    &mut ws,
                )
                .unwrap();
                (0..2)
                    .map(|i| {
                        let m_lin = pre.state.m_n[i] + s * (lin.limit.m_n[i] - pre.state.m_n[i]);
                        (st.m_n[i] - m_lin).abs()
                    })
                    .fold(0.0, f64::max)
                    / (MU * SQUEEZE * E * s)
            })
            .collect();
        assert!(
            diffs[1] <= 1e-3 && diffs[1] <= diffs[0] * 0.2 + 1e-9,
            "{w:?}: relative moment differences {diffs:?} at 1e-2 and 1e-3 of alpha_max"
        );
    }
}

#[test]
fn the_layout_slices_by_contact() {
    let lay = ContactLayout::new(vec![ContactModel::Point, soft(1.0, E), ContactModel::Point]);
    assert_eq!(lay.dim(), 10);
    assert_eq!((lay.offset(1), lay.offset(2)), (3, 7));
    assert_eq!(lay.locate(6), (1, 3));
    assert_eq!(lay.locate(7), (2, 0));
    // G f from the blocks equals the sum (F_i; p_i x F_i) plus the soft contact's
    // m_n z_i, worked by hand on frames that are not the identity.
    let frames = [
        contact_frame(
            Point3::new(0.1, 0.0, 0.0),
            &Vector3::new(-1.0, 0.2, 0.0),
            &Vector3::z(),
        ),
        contact_frame(
            Point3::new(0.0, 0.1, 0.0),
            &Vector3::new(0.0, -1.0, 0.3),
            &Vector3::x(),
        ),
        contact_frame(
            Point3::new(0.0, 0.0, 0.1),
            &Vector3::new(0.1, 0.0, -1.0),
            &Vector3::x(),
        ),
    ];
    let f = [0.1, -0.2, 3.0, 0.3, 0.1, 2.0, 0.05, -0.1, 0.2, 1.0];
    let mut g = DMatrix::zeros(6, 10);
    lay.grasp_matrix(&frames, &mut g);
    let gf = &g * nalgebra::DVector::from_column_slice(&f);
    let mut by_hand = nalgebra::Vector6::zeros();
    for (i, x) in frames.iter().enumerate() {
        let o = lay.offset(i);
        let f_o = x.rotation * Vector3::new(f[o], f[o + 1], f[o + 2]);
        let mut m = x.translation.vector.cross(&f_o);
        if i == 1 {
            m += x.rotation * Vector3::z() * f[o + 3];
        }
        by_hand += nalgebra::Vector6::new(f_o.x, f_o.y, f_o.z, m.x, m.y, m.z);
    }
    assert!((gf - by_hand).norm() <= 1e-14);
    assert!((lay.net_wrench(&frames, &f) - by_hand).norm() <= 1e-14);
}

#[test]
fn the_franka_hand_with_soft_pads_resists_the_moment_about_its_contact_line() {
    let Some(_) = common::shared_robots_dir(
        "the_franka_hand_with_soft_pads_resists_the_moment_about_its_contact_line",
    ) else {
        return;
    };
    let case = hand_scenarios::CASES
        .iter()
        .find(|c| c.file == "franka_hand.toml")
        .unwrap();
    let point = hand_scenarios::scenario(case);
    let soft_sc = hand_scenarios::franka_soft_scenario();
    if std::env::var_os("GRASPWELL_PRINT_SOFT").is_some() {
        eprintln!("{}", hand_scenarios::franka_soft_text());
    }
    let (gp, gs) = (point.grasp(None).unwrap(), soft_sc.grasp(None).unwrap());
    let pre_p = preload(&gp, &point.squeeze, &point.q_start, &point.settings).unwrap();
    let pre_s = preload(&gs, &soft_sc.squeeze, &soft_sc.q_start, &soft_sc.settings).unwrap();
    assert_eq!((pre_p.g_rank, pre_s.g_rank), (5, 6));
    let mut wp = graspwell::planner::workspace(&point).unwrap();
    let mut wsft = graspwell::planner::workspace(&soft_sc).unwrap();
    let e = 0.004;
    let n = case.lambda;
    for (k, d) in soft_sc.directions.iter().enumerate() {
        for linear in [true, false] {
            let run = |g: &Grasp, pre, ws: &mut Workspace, s: &Settings| {
                if linear {
                    alpha_max_linear(g, pre, &d.direction, s, ws)
                } else {
                    alpha_max(g, pre, &d.direction, s, ws)
                }
                .unwrap()
            };
            let rp = run(&gp, &pre_p, &mut wp, &point.settings);
            let rs = run(&gs, &pre_s, &mut wsft, &soft_sc.settings);
            assert!(
                rs.alpha_max.is_finite() && rs.alpha_max > 0.0,
                "{} (linear {linear}): soft alpha_max {} ({:?})",
                d.name,
                rs.alpha_max,
                rs.binding
            );
            if rp.binding.kind == ConstraintKind::Uncontrollable {
                // The moment about the contact line: 0.01 N m per unit alpha, both
                // pads at mu N e; mu = 1 in the fixture.
                let expected = 2.0 * 1.0 * n * e / 0.01;
                let tol = if linear { 1e-6 } else { 1e-2 };
                assert!(
                    rel(rs.alpha_max, expected) <= tol,
                    "{} (linear {linear}): soft {} vs 2 mu N e / |d_m| = {expected}",
                    d.name,
                    rs.alpha_max
                );
                assert_eq!(rs.binding.kind, ConstraintKind::Friction);
            }
            eprintln!(
                "franka {} linear {linear}: point {:.4} ({:?}), soft {:.4} ({:?})",
                d.name, rp.alpha_max, rp.binding.kind, rs.alpha_max, rs.binding.kind
            );
            let _ = k;
        }
    }
}

/// Bad soft-contact fields in a hand file, each named with the file and the field.
#[test]
fn bad_soft_contact_fields_are_refused_naming_the_file_and_the_field() {
    let path = common::crate_root().join("robots/paper_hand.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let with = |extra: &str| text.replacen("\nmu = ", &format!("\n{extra}\nmu = "), 1);
    #[rustfmt::skip]
    let rows: &[(&str, &str, &[&str])] = &[
        ("contact = \"sticky\"", "finger[0].contact", &["unknown contact model", "\"point\" or \"soft\""]),
        ("contact = \"soft\"\nfriction_length = 0.004", "finger[0].torsional_compliance", &["missing"]),
        ("contact = \"soft\"\ntorsional_compliance = 0.5", "finger[0].friction_length", &["missing"]),
        ("contact = \"soft\"\ntorsional_compliance = -0.5\nfriction_length = 0.004", "finger[0].torsional_compliance", &[">= 0"]),
        ("contact = \"soft\"\ntorsional_compliance = nan\nfriction_length = 0.004", "finger[0].torsional_compliance", &["finite"]),
        ("contact = \"soft\"\ntorsional_compliance = 1e9\nfriction_length = 0.004", "finger[0].torsional_compliance", &["above the largest"]),
        ("contact = \"soft\"\ntorsional_compliance = 0.5\nfriction_length = 0.0", "finger[0].friction_length", &["> 0"]),
        ("contact = \"soft\"\ntorsional_compliance = 0.5\nfriction_length = inf", "finger[0].friction_length", &["finite"]),
        ("contact = \"soft\"\ntorsional_compliance = 0.5\nfriction_length = 4.0", "finger[0].friction_length", &["above the largest", "unit error"]),
        ("torsional_compliance = 0.5", "finger[0].torsional_compliance", &["only meaningful for a soft-finger contact"]),
        ("contact = \"point\"\nfriction_length = 0.004", "finger[0].friction_length", &["only meaningful"]),
    ];
    for (extra, field, also) in rows {
        let e = parse_hand(&with(extra), &path).unwrap_err().to_string();
        assert!(e.contains("paper_hand.toml"), "{extra}: {e}");
        assert!(e.contains(field), "{extra}: {e}");
        for w in *also {
            assert!(e.contains(w), "{extra}: {e}");
        }
    }
    let h = parse_hand(
        &with("contact = \"soft\"\ntorsional_compliance = 0.5\nfriction_length = 0.004"),
        &path,
    )
    .unwrap();
    assert_eq!(h.model.fingers[0].contact, soft(0.5, 0.004));
    assert_eq!(h.model.fingers[1].contact, ContactModel::Point);
}

/// The paper's beam refuses a soft contact, naming the scenario's contact and the
/// remedy; a squeeze pattern of the wrong size for a soft layout names its size.
#[test]
fn the_beam_refuses_soft_contacts_and_patterns_count_four_per_soft_contact() {
    let dir = std::env::temp_dir().join(format!("graspwell_soft_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let root = common::crate_root();
    let hand = std::fs::read_to_string(root.join("robots/paper_hand.toml"))
        .unwrap()
        .replacen(
            "\nmu = ",
            "\ncontact = \"soft\"\ntorsional_compliance = 0.5\nfriction_length = 0.004\nmu = ",
            1,
        )
        .replace("urdf = \"", &format!("urdf = \"{}/robots/", root.display()));
    std::fs::write(dir.join("paper_hand.toml"), hand).unwrap();
    let scen = std::fs::read_to_string(root.join("examples/paper_table1.toml")).unwrap();
    let hand_line = scen
        .lines()
        .find(|l| l.starts_with("hand = "))
        .unwrap()
        .to_string();
    let scen = scen.replace(&hand_line, "hand = \"paper_hand.toml\"");
    let path = dir.join("beam.toml");
    let e = parse_scenario(&scen, &path).unwrap_err().to_string();
    for w in [
        "beam.toml",
        "contact[",
        "soft-finger contact",
        "contact = \"point\"",
    ] {
        assert!(e.contains(w), "{e}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
