//! Grasp quantities of docs/model.md section 1: contact frames, G and null(G) against wrenches
//! summed directly, J against finite differences of the material contact point, the
//! assembly of C, K and K_O against plain matrix algebra, a two-finger case worked by
//! hand, and K_O of the paper grasp.

mod common;

use common::{Rng, random_configuration};
use graspwell::error::Source;
use graspwell::grasp::{
    GraspData, compute_grasp, contact_frame, grasp_matrix, hand_jacobian, null_space,
    pad_contact_point, place_fingers,
};
use graspwell::hand::{
    FingerSpec, HandData, IkSettings, Pad, build_hand, forward_kinematics, load_hand,
};
use nalgebra::{
    DMatrix, DVector, Isometry3, Matrix3, Matrix6, Point3, Translation3, UnitQuaternion, Vector3,
    Vector6,
};

/// Random contact frames in O: points within 0.1 m of O's origin, random inward normals
/// and tangent hints.
fn random_frames(rng: &mut Rng, n: usize) -> Vec<Isometry3<f64>> {
    (0..n)
        .map(|_| contact_frame(Point3::from(rng.vec3(0.1)), &rng.unit3(), &rng.unit3()))
        .collect()
}

/// Net force and moment about O's origin of forces f_i (in C_i) at the contacts,
/// summed contact by contact: F = sum R_OC f_i, M = sum p_OC x (R_OC f_i). The rotation
/// is applied through the isometry (a quaternion), not through a matrix like G's.
fn wrench_by_summing(x_oc: &[Isometry3<f64>], f: &[f64]) -> Vector6<f64> {
    let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
    for (i, x) in x_oc.iter().enumerate() {
        let f_o = x.transform_vector(&Vector3::new(f[3 * i], f[3 * i + 1], f[3 * i + 2]));
        force += f_o;
        moment += x.translation.vector.cross(&f_o);
    }
    Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z)
}

#[test]
fn contact_frame_has_z_along_the_normal_and_is_right_handed() {
    let mut rng = Rng::new(7);
    for trial in 0..200 {
        let p = Point3::from(rng.vec3(0.2));
        let n = rng.unit3() * rng.range(0.5, 3.0); // not necessarily unit
        // Every tenth hint is parallel to the normal, the degenerate case.
        let hint = if trial % 10 == 0 {
            n * 2.0
        } else {
            rng.unit3()
        };
        let x = contact_frame(p, &n, &hint);
        let r = x.rotation.to_rotation_matrix().into_inner();
        let (cx, cy, cz) = (r.column(0), r.column(1), r.column(2));
        assert!((r.transpose() * r - Matrix3::identity()).abs().max() <= 1e-14);
        assert!((r.determinant() - 1.0).abs() <= 1e-14, "left-handed frame");
        assert!((cz - n.normalize()).norm() <= 1e-14, "z is not the normal");
        assert!((cy - cz.cross(&cx)).norm() <= 1e-14, "y != z x x");
        assert_eq!(x.translation.vector, p.coords);
        if trial % 10 != 0 {
            // x is the hint made orthogonal to z.
            let h = hint - n.normalize() * n.normalize().dot(&hint);
            assert!(
                (cx - h.normalize()).norm() <= 1e-12,
                "x is not the projected hint"
            );
        }
    }
}

#[test]
fn grasp_matrix_gives_the_net_force_and_moment_of_the_contact_forces() {
    let mut rng = Rng::new(11);
    for trial in 0..300 {
        let n = 1 + trial % 6;
        let x_oc = random_frames(&mut rng, n);
        let mut g = DMatrix::zeros(6, 3 * n);
        grasp_matrix(&x_oc, &mut g);
        let f: Vec<f64> = (0..3 * n).map(|_| rng.range(-20.0, 20.0)).collect();
        let w = &g * DVector::from_column_slice(&f);
        let want = wrench_by_summing(&x_oc, &f);
        // Forces of <= 20 N at <= 0.17 m: entries <= ~120 N, ~20 N m; 1e-12 is ~1e3 ulps.
        let err = (w - DVector::from_column_slice(want.as_slice()))
            .abs()
            .max();
        assert!(
            err <= 1e-12,
            "n = {n}: G f differs from the summed wrench by {err:e}"
        );
    }
}

/// Rank of G known from the geometry, not from an SVD: one contact 3 (forces only), two
/// contacts 5 (no moment about the line through them), three or more not on a line 6,
/// any number on one line 5, all at one point 3.
#[test]
fn null_space_of_g_is_an_orthonormal_basis_of_internal_forces() {
    let mut rng = Rng::new(13);
    let mut layouts: Vec<(Vec<Isometry3<f64>>, usize)> = Vec::new();
    for n in 1..=6 {
        for _ in 0..20 {
            let rank = match n {
                1 => 3,
                2 => 5,
                _ => 6,
            };
            layouts.push((random_frames(&mut rng, n), rank));
        }
    }
    for n in 3..=5 {
        // On one line through a random point.
        let (p0, d) = (rng.vec3(0.05), rng.unit3());
        let line = (0..n)
            .map(|_| {
                contact_frame(
                    Point3::from(p0 + d * rng.range(-0.1, 0.1)),
                    &rng.unit3(),
                    &rng.unit3(),
                )
            })
            .collect();
        layouts.push((line, 5));
        // All at one point with different normals.
        let p = Point3::from(rng.vec3(0.05));
        let point = (0..n)
            .map(|_| contact_frame(p, &rng.unit3(), &rng.unit3()))
            .collect();
        layouts.push((point, 3));
    }
    for (x_oc, rank_want) in &layouts {
        let n = x_oc.len();
        let mut g = DMatrix::zeros(6, 3 * n);
        grasp_matrix(x_oc, &mut g);
        let (basis, rank) = null_space(&g, 1e-10).unwrap();
        assert_eq!(rank, *rank_want, "n = {n}: rank of G");
        assert_eq!(
            basis.shape(),
            (3 * n, 3 * n - rank_want),
            "n = {n}: null(G) dimension"
        );
        let gram = basis.transpose() * &basis;
        let ortho = (gram - DMatrix::identity(3 * n - rank, 3 * n - rank))
            .abs()
            .max();
        assert!(ortho <= 1e-13, "n = {n}: basis not orthonormal ({ortho:e})");
        for c in 0..basis.ncols() {
            let f: Vec<f64> = basis.column(c).iter().copied().collect();
            let w = wrench_by_summing(x_oc, &f).norm();
            // Unit force pattern at lever arms <= 0.17 m: zero to round-off.
            assert!(w <= 1e-14, "n = {n}: null(G) vector {c} has wrench {w:e}");
        }
    }
}

/// Per contact: R_CiW times the central difference of the material point's world
/// position X_WT(q) p_TC; the rotation R_CW = (R_WO R_OC)^T is formed from matrices here.
#[test]
fn hand_jacobian_is_the_material_point_velocity_in_contact_frames() {
    let mut rng = Rng::new(17);
    for file in common::robot_hand_files() {
        let model = load_hand(&file).unwrap().model;
        let mut data = HandData::new(&model);
        let mut fd_data = HandData::new(&model);
        for _ in 0..10 {
            let q = random_configuration(&model, &mut rng, 1e-4);
            forward_kinematics(&model, &mut data, &q);
            let fingers: Vec<usize> = (0..model.fingers.len()).collect();
            let n = fingers.len();
            let x_wo = Isometry3::from_parts(
                Translation3::from(rng.vec3(0.1)),
                UnitQuaternion::from_scaled_axis(rng.vec3(3.0)),
            );
            let x_oc = random_frames(&mut rng, n);
            let p_tc: Vec<Vector3<f64>> = fingers
                .iter()
                .map(|&k| {
                    Vector3::from(model.fingers[k].pad.p_tpad)
                        + rng.unit3() * model.fingers[k].pad.radius
                })
                .collect();
            let mut gd = GraspData::new(&model, n);
            hand_jacobian(&model, &data, &x_wo, &fingers, &x_oc, &p_tc, &mut gd);
            let h = 1e-6;
            let scale = gd.j.abs().max();
            for (i, &k) in fingers.iter().enumerate() {
                let r_wc = x_wo.rotation.to_rotation_matrix().into_inner()
                    * x_oc[i].rotation.to_rotation_matrix().into_inner();
                for v in 0..model.nq() {
                    let mut at = |dv: f64| {
                        let mut qq = q.clone();
                        qq[v] += dv;
                        forward_kinematics(&model, &mut fd_data, &qq);
                        (fd_data.x_wt[k] * Point3::from(p_tc[i])).coords
                    };
                    let fd = r_wc.transpose() * (at(h) - at(-h)) / (2.0 * h);
                    let got = gd.j.fixed_view::<3, 1>(3 * i, v).into_owned();
                    // Relative to the largest entry of J, as in tests/kinematics.rs.
                    let e = (fd - got).norm() / scale;
                    assert!(
                        e <= 1e-6,
                        "{}: contact {i}, joint {v}: J error {e:e}",
                        file.display()
                    );
                }
            }
        }
    }
}

/// The touching pad point p_TC is the point of the pad sphere that faces along the
/// inward normal: in W it is the pad centre plus rho times the unit normal.
#[test]
fn pad_contact_point_is_on_the_pad_sphere_along_the_normal() {
    let mut rng = Rng::new(23);
    for file in common::robot_hand_files() {
        let model = load_hand(&file).unwrap().model;
        let mut data = HandData::new(&model);
        for _ in 0..20 {
            let q = random_configuration(&model, &mut rng, 0.0);
            forward_kinematics(&model, &mut data, &q);
            for (k, f) in model.fingers.iter().enumerate() {
                let z_wc = rng.unit3() * rng.range(0.5, 2.0); // normalised inside
                let p_tc = pad_contact_point(&model, &data, k, &z_wc);
                let p_w = data.x_wt[k] * Point3::from(p_tc);
                let want = data.p_wpad[k] + z_wc.normalize() * f.pad.radius;
                assert!(
                    (p_w - want).norm() <= 1e-15,
                    "{}, finger {}: touching point {p_w:?}, want {want:?}",
                    file.display(),
                    f.name
                );
            }
        }
    }
}

/// C = C_obj + C_tip + J C_q J^T, K = C^-1, K_O = G K G^T, formed here with nalgebra
/// products and an LU inverse, from random configurations, frames, gains and a random
/// symmetric positive definite C_obj.
#[test]
fn compliance_and_stiffness_assembly_matches_plain_matrix_algebra() {
    let mut rng = Rng::new(19);
    for file in common::robot_hand_files() {
        let model = load_hand(&file).unwrap().model;
        let mut data = HandData::new(&model);
        for _ in 0..10 {
            let q = random_configuration(&model, &mut rng, 0.0);
            forward_kinematics(&model, &mut data, &q);
            let fingers: Vec<usize> = (0..model.fingers.len()).collect();
            let n = fingers.len();
            let m = 3 * n;
            let x_wo = Isometry3::from_parts(
                Translation3::from(rng.vec3(0.1)),
                UnitQuaternion::from_scaled_axis(rng.vec3(3.0)),
            );
            let x_oc = random_frames(&mut rng, n);
            let p_tc: Vec<Vector3<f64>> = fingers
                .iter()
                .map(|&k| {
                    pad_contact_point(
                        &model,
                        &data,
                        k,
                        &(x_wo * x_oc[k]).transform_vector(&Vector3::z()),
                    )
                })
                .collect();
            let kp: Vec<f64> = model.kp.iter().map(|k| k * rng.range(0.5, 2.0)).collect();
            let a = DMatrix::from_fn(m, m, |_, _| rng.range(-1.0, 1.0));
            let c_obj = (&a * a.transpose()) * 1e-5;
            let mut gd = GraspData::new(&model, n);
            compute_grasp(
                &model,
                &data,
                &x_wo,
                &fingers,
                &x_oc,
                &p_tc,
                &kp,
                Some(&c_obj),
                &mut gd,
            )
            .unwrap();

            let mut c_tip = DMatrix::zeros(m, m);
            for (i, &k) in fingers.iter().enumerate() {
                let pad = &model.fingers[k].pad;
                c_tip[(3 * i, 3 * i)] = pad.c_tangential;
                c_tip[(3 * i + 1, 3 * i + 1)] = pad.c_tangential;
                c_tip[(3 * i + 2, 3 * i + 2)] = pad.c_normal;
            }
            let c_q = DMatrix::from_diagonal(&DVector::from_iterator(
                kp.len(),
                kp.iter().map(|k| 1.0 / k),
            ));
            let c = &c_obj + c_tip + &gd.j * c_q * gd.j.transpose();
            let c_err = (&gd.c - &c).abs().max() / c.abs().max();
            assert!(c_err <= 1e-13, "{}: C error {c_err:e}", file.display());
            let k = c.clone().try_inverse().unwrap();
            let k_err = (&gd.k - &k).abs().max() / k.abs().max();
            // K inherits cond(C) (~1e3 here) times round-off.
            assert!(k_err <= 1e-10, "{}: K error {k_err:e}", file.display());
            let mut g = DMatrix::zeros(6, m);
            grasp_matrix(&x_oc, &mut g);
            let k_o = &g * &k * g.transpose();
            let ko_err = (DMatrix::from_column_slice(6, 6, gd.k_o.as_slice()) - &k_o)
                .abs()
                .max()
                / k_o.abs().max();
            assert!(ko_err <= 1e-10, "{}: K_O error {ko_err:e}", file.display());
        }
    }
}

// ---------------------------------------------------------------------------
// Two opposed prismatic fingers squeezing a block, worked by hand.
//
// The block's frame O sits at p_WO = (0, 0, h), axes along W's. Finger L slides along
// +x from (-0.1, 0, h); finger R is the mirror image, its frame turned by pi about z so
// that its +x axis (the slide) points along -x of W. Each tip link carries its pad centre
// at (d, 0, 0) (d = 0.02 m), radius rho. Contacts in O: C_L at (-a, 0, 0) with inward
// normal +x, C_R at (+a, 0, 0) with inward normal -x, both with tangent hint +y:
//   R_OCL = [e_y  e_z  e_x]   (columns x, y, z of C_L in O)
//   R_OCR = [e_y -e_z -e_x].
// Placement: the pad centre goes to p_C - rho z_C, i.e. x = -(a + rho) for L:
// -0.1 + q + d = -(a + rho), so q = 0.1 - d - a - rho for both fingers.
//
// J (3n x n_q, rows in C_i): any point of a sliding link moves with the axis, e_x for L
// and -e_x for R (in W = O's axes); in C_L, R_CLO e_x = (0, 0, 1); in C_R,
// R_CRO (-e_x) = (0, 0, 1). So J = [0 0 1 0 0 0; 0 0 0 0 0 1]^T, and with
// C_q = diag(1/k, 1/k):
//   J C_q J^T = diag(0, 0, 1/k, 0, 0, 1/k)
//   C   = C_tip + J C_q J^T = blockdiag(diag(c_t, c_t, c_n + 1/k) x 2)
//   K   = blockdiag(diag(k_t, k_t, k_n) x 2),  k_t = 1/c_t,  k_n = 1/(c_n + 1/k).
// K_O = sum_i G_i K_i G_i^T with G_i = [R_i; [p_i]x R_i]. Write S_i = R_i K_i R_i^T, the
// contact stiffness in O: k_t (x x^T + y y^T) + k_n z z^T = diag(k_n, k_t, k_t) for both
// contacts (their z is +-e_x). Then
//   G_i K_i G_i^T = [S, -S [p_i]x; [p_i]x S, -[p_i]x S [p_i]x].
// Translational block: 2 S = diag(2 k_n, 2 k_t, 2 k_t).
// Coupling: -S ([p_L]x + [p_R]x) = 0, since p_R = -p_L.
// Rotational block: for p = +-a e_x, [p]x = +-a M with M = [0 0 0; 0 0 -1; 0 1 0],
//   -[p]x S [p]x = a^2 M S M^T = a^2 diag(0, k_t, k_t) per contact.
// So K_O = diag(2 k_n, 2 k_t, 2 k_t, 0, 2 a^2 k_t, 2 a^2 k_t): no stiffness against a spin
// about the line through the contacts (G has rank 5), a tilt about y or z shears both
// pads tangentially at lever arm a. O's origin is at height h in W, so a G built from W
// positions instead of O's would show moment terms in h.
// ---------------------------------------------------------------------------

const SLIDERS_URDF: &str = r#"<?xml version="1.0"?>
<robot name="two_sliders">
  <link name="palm"/>
  <link name="left"/>
  <link name="right"/>
  <joint name="left_slide" type="prismatic">
    <parent link="palm"/>
    <child link="left"/>
    <origin xyz="-0.1 0 0.1" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.06" effort="50" velocity="0.1"/>
  </joint>
  <joint name="right_slide" type="prismatic">
    <parent link="palm"/>
    <child link="right"/>
    <origin xyz="0.1 0 0.1" rpy="0 0 3.141592653589793"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.06" effort="50" velocity="0.1"/>
  </joint>
</robot>
"#;

const H: f64 = 0.1; // height of O (and of the slides) above the palm, m
const A: f64 = 0.03; // half-width of the block, m
const D: f64 = 0.02; // pad centre along the slide in the tip link, m
const RHO: f64 = 0.008; // pad radius, m
const C_N: f64 = 2e-5; // pad normal compliance, m/N
const C_T: f64 = 1e-5; // pad tangential compliance, m/N

struct Sliders {
    model: graspwell::hand::HandModel,
    data: HandData,
    x_wo: Isometry3<f64>,
    x_oc: Vec<Isometry3<f64>>,
    p_tc: Vec<Vector3<f64>>,
    q: Vec<f64>,
}

fn sliders() -> Sliders {
    let robot = urdf_rs::read_from_string(SLIDERS_URDF).unwrap();
    let pad = Pad {
        p_tpad: [D, 0.0, 0.0],
        radius: RHO,
        c_normal: C_N,
        c_tangential: C_T,
        mu: 0.5,
    };
    let specs = [("L", "left"), ("R", "right")].map(|(name, tip)| FingerSpec {
        name: name.into(),
        base_link: "palm".into(),
        tip_link: tip.into(),
        pad: pad.clone(),
    });
    let model = build_hand("two_sliders", &robot, &Source::Api, &specs, &|i| {
        format!("finger {i}")
    })
    .unwrap();
    let mut data = HandData::new(&model);
    let x_wo = Isometry3::translation(0.0, 0.0, H);
    let x_oc = vec![
        contact_frame(Point3::new(-A, 0.0, 0.0), &Vector3::x(), &Vector3::y()),
        contact_frame(Point3::new(A, 0.0, 0.0), &-Vector3::x(), &Vector3::y()),
    ];
    let mut q = model.mid_configuration();
    place_fingers(
        &model,
        &mut data,
        &x_wo,
        &[0, 1],
        &x_oc,
        &mut q,
        &IkSettings::default(),
    )
    .unwrap();
    let p_tc = (0..2)
        .map(|i| {
            pad_contact_point(
                &model,
                &data,
                i,
                &(x_wo * x_oc[i]).transform_vector(&Vector3::z()),
            )
        })
        .collect();
    Sliders {
        model,
        data,
        x_wo,
        x_oc,
        p_tc,
        q,
    }
}

#[test]
fn two_opposed_sliders_match_the_closed_form() {
    let s = sliders();
    // Placement and frames, by hand.
    let q_want = 0.1 - D - A - RHO;
    for (i, q) in s.q.iter().enumerate() {
        assert!(
            (q - q_want).abs() <= 1e-12,
            "finger {i}: q = {q}, want {q_want}"
        );
    }
    let r_l = Matrix3::from_columns(&[Vector3::y(), Vector3::z(), Vector3::x()]);
    let r_r = Matrix3::from_columns(&[Vector3::y(), -Vector3::z(), -Vector3::x()]);
    for (x, r) in s.x_oc.iter().zip([r_l, r_r]) {
        assert!(
            (x.rotation.to_rotation_matrix().into_inner() - r)
                .abs()
                .max()
                <= 1e-15
        );
    }
    // The touching pad point, in each tip link: (d + rho, 0, 0) for both (R's tip link
    // is turned by pi, and its contact normal -e_x is +x in that link).
    for (i, p) in s.p_tc.iter().enumerate() {
        assert!(
            (p - Vector3::new(D + RHO, 0.0, 0.0)).norm() <= 1e-15,
            "finger {i}: p_TC = {p:?}"
        );
    }

    for k in [50.0, 2000.0, 1e5] {
        let kp = [k, k];
        let mut gd = GraspData::new(&s.model, 2);
        compute_grasp(
            &s.model,
            &s.data,
            &s.x_wo,
            &[0, 1],
            &s.x_oc,
            &s.p_tc,
            &kp,
            None,
            &mut gd,
        )
        .unwrap();
        let (k_t, k_n) = (1.0 / C_T, 1.0 / (C_N + 1.0 / k));

        let mut j_want = DMatrix::zeros(6, 2);
        j_want[(2, 0)] = 1.0;
        j_want[(5, 1)] = 1.0;
        assert!((&gd.j - j_want).abs().max() <= 1e-15, "J = {}", gd.j);

        let c_want = DMatrix::from_diagonal(&DVector::from_row_slice(&[
            C_T,
            C_T,
            C_N + 1.0 / k,
            C_T,
            C_T,
            C_N + 1.0 / k,
        ]));
        let c_err = (&gd.c - &c_want).abs().max() / c_want.abs().max();
        assert!(c_err <= 1e-14, "k = {k}: C = {}", gd.c);

        let k_want =
            DMatrix::from_diagonal(&DVector::from_row_slice(&[k_t, k_t, k_n, k_t, k_t, k_n]));
        let k_err = (&gd.k - &k_want).abs().max() / k_want.abs().max();
        assert!(k_err <= 1e-14, "k = {k}: K = {}", gd.k);

        let a2 = A * A;
        let k_o_want = Matrix6::from_diagonal(&Vector6::new(
            2.0 * k_n,
            2.0 * k_t,
            2.0 * k_t,
            0.0,
            2.0 * a2 * k_t,
            2.0 * a2 * k_t,
        ));
        let ko_err = (gd.k_o - k_o_want).abs().max() / k_o_want.abs().max();
        assert!(ko_err <= 1e-14, "k = {k}: K_O = {}", gd.k_o);
    }
}

/// Rigid servos: as k -> infinity, J C_q J^T = diag(0, 0, 1/k, 0, 0, 1/k) vanishes, C
/// tends to C_tip and K to C_tip^-1.
#[test]
fn two_opposed_sliders_rigid_limit() {
    let s = sliders();
    let c_tip = DMatrix::from_diagonal(&DVector::from_row_slice(&[C_T, C_T, C_N, C_T, C_T, C_N]));
    let k_rigid = DMatrix::from_diagonal(&DVector::from_row_slice(&[
        1.0 / C_T,
        1.0 / C_T,
        1.0 / C_N,
        1.0 / C_T,
        1.0 / C_T,
        1.0 / C_N,
    ]));
    let mut prev = f64::INFINITY;
    for e in 1..=12 {
        let k = 10f64.powi(e);
        let mut gd = GraspData::new(&s.model, 2);
        compute_grasp(
            &s.model,
            &s.data,
            &s.x_wo,
            &[0, 1],
            &s.x_oc,
            &s.p_tc,
            &[k, k],
            None,
            &mut gd,
        )
        .unwrap();
        let servo = &gd.c - &c_tip; // J C_q J^T
        let size = servo.abs().max();
        // It is exactly the normal 1/k terms, to the round-off of C's entries (a few
        // ulps of c_n + 1/k).
        let mut want = DMatrix::zeros(6, 6);
        want[(2, 2)] = 1.0 / k;
        want[(5, 5)] = 1.0 / k;
        let tol = 1e-15 * (C_N + 1.0 / k);
        assert!(
            (&servo - want).abs().max() <= tol,
            "k = {k}: J C_q J^T = {servo}"
        );
        assert!(size < prev, "k = {k}: the servo term did not shrink");
        prev = size;
        // K - C_tip^-1 on the normal entries: 1/(c_n + 1/k) - 1/c_n ~ -1/(k c_n^2).
        let dk = (&gd.k - &k_rigid).abs().max() / k_rigid.abs().max();
        let bound = 1.0 / (k * C_N * C_N) / k_rigid.abs().max();
        assert!(
            dk <= bound * (1.0 + 1e-9) + 1e-15,
            "k = {k}: K is {dk:e} from C_tip^-1"
        );
    }
    assert!(prev <= 1e-12, "the servo term did not vanish");
}

// ---------------------------------------------------------------------------
// The reference grasps documented in robots/README.md (object pose, contacts and joint
// angles there were computed by a separate script, not by this crate).
// ---------------------------------------------------------------------------

/// A documented grasp: contacts (p_OC, inward normal z_C in O) per finger, X_WO, and the
/// grasp joint angles in the code's q order.
struct Reference {
    file: &'static str,
    p_wo: [f64; 3],
    contacts: Vec<(&'static str, [f64; 3], [f64; 3])>,
    q: Vec<f64>,
}

/// robots/README.md section 1, "Reference grasp": the paper's beam (docs/model.md section 8),
/// 10 mm diameter, contacts at x = -0.1 (C_2), 0 (C_1, opposite side), +0.1 (C_3).
// The angles are copied verbatim from robots/README.md (17 significant digits).
#[allow(clippy::excessive_precision)]
fn paper_reference() -> Reference {
    let r = 0.005;
    let f2 = [0.26060239174734101, 0.14133814041820353, 1.2469056565659526];
    let mut q = vec![0.0, 0.13378652770933389, 1.3146718815464933];
    q.extend(f2);
    q.extend(f2); // f3 = f2 exactly (mirror)
    Reference {
        file: "paper_hand.toml",
        p_wo: [0.0, 0.0, 0.09],
        contacts: vec![
            ("f1", [0.0, r, 0.0], [0.0, -1.0, 0.0]),
            ("f2", [-0.1, -r, 0.0], [0.0, 1.0, 0.0]),
            ("f3", [0.1, -r, 0.0], [0.0, 1.0, 0.0]),
        ],
        q,
    }
}

/// robots/README.md section 2: a cylinder of radius 0.02 m between the thumb and three
/// fingers, beta = 0.4 rad.
// The angles are copied verbatim from robots/README.md (17 significant digits).
#[allow(clippy::excessive_precision)]
fn four_finger_reference() -> Reference {
    let (s, c) = (0.3894183423086505, 0.9210609940028851);
    let r = 0.02;
    Reference {
        file: "four_finger.toml",
        p_wo: [0.0, 0.0, 0.07],
        contacts: vec![
            ("thumb", [0.0, r * c, -r * s], [0.0, -c, s]),
            ("index", [-0.03, -r * c, r * s], [0.0, c, -s]),
            ("middle", [0.0, -r * c, r * s], [0.0, c, -s]),
            ("ring", [0.03, -r * c, r * s], [0.0, c, -s]),
        ],
        q: vec![
            0.0,
            0.033857592533826843,
            0.62696416269651778,
            0.53997457156455198,
            -0.036732685874169786,
            0.055958697477725465,
            0.96558213445360375,
            0.64891976610569013,
            0.0,
            -0.027214938328607524,
            1.204347265318517,
            0.49366399980498721,
            0.036732685874169779,
            0.12517250850787245,
            0.82089083559843956,
            0.72439725393070731,
        ],
    }
}

struct Grasp {
    model: graspwell::hand::HandModel,
    data: HandData,
    x_wo: Isometry3<f64>,
    fingers: Vec<usize>,
    x_oc: Vec<Isometry3<f64>>,
    p_tc: Vec<Vector3<f64>>,
}

/// The grasp at joint angles `q`: contact frames with x along O's x (the object's axis,
/// as the README's frames have it) and the touching pad points at q.
fn grasp_at(reference: &Reference, q: &[f64]) -> Grasp {
    let path = common::crate_root().join("robots").join(reference.file);
    let model = load_hand(&path).unwrap_or_else(|e| panic!("{e}")).model;
    let mut data = HandData::new(&model);
    forward_kinematics(&model, &mut data, q);
    let x_wo = Isometry3::translation(reference.p_wo[0], reference.p_wo[1], reference.p_wo[2]);
    let fingers: Vec<usize> = reference
        .contacts
        .iter()
        .map(|(name, _, _)| model.finger_index(name).unwrap())
        .collect();
    let x_oc: Vec<Isometry3<f64>> = reference
        .contacts
        .iter()
        .map(|(_, p, z)| contact_frame(Point3::from(*p), &Vector3::from(*z), &Vector3::x()))
        .collect();
    let p_tc = fingers
        .iter()
        .zip(&x_oc)
        .map(|(&k, x)| {
            pad_contact_point(
                &model,
                &data,
                k,
                &(x_wo * x).transform_vector(&Vector3::z()),
            )
        })
        .collect();
    Grasp {
        model,
        data,
        x_wo,
        fingers,
        x_oc,
        p_tc,
    }
}

/// Eigenvalues of a symmetric 6 x 6 matrix, ascending (nalgebra's symmetric eigen
/// solver, not the crate's Cholesky).
fn eigenvalues(k: &Matrix6<f64>) -> Vec<f64> {
    let mut e: Vec<f64> = k.symmetric_eigen().eigenvalues.iter().copied().collect();
    e.sort_by(f64::total_cmp);
    e
}

/// Placing the paper hand's fingers on the beam contacts from the mid-range
/// configuration finds the documented grasp angles, and K_O there is symmetric positive
/// definite.
#[test]
fn paper_grasp_placement_and_stiffness() {
    let reference = paper_reference();
    let g0 = grasp_at(&reference, &reference.q);
    let model = &g0.model;
    let mut data = HandData::new(model);
    let mut q = model.mid_configuration();
    let res = place_fingers(
        model,
        &mut data,
        &g0.x_wo,
        &g0.fingers,
        &g0.x_oc,
        &mut q,
        &IkSettings::default(),
    )
    .unwrap_or_else(|e| panic!("placing the paper grasp: {e}"));
    assert!(res <= 1e-9, "placement residual {res:e} m");
    // A pad-centre error of 1e-12 m moves q by at most that over the smallest Jacobian
    // singular value (0.026 m, README): 4e-11 rad.
    for (v, (got, want)) in q.iter().zip(&reference.q).enumerate() {
        assert!(
            (got - want).abs() <= 1e-9,
            "joint {}: placed at {got}, README gives {want}",
            model.joints[v].name
        );
    }
    // The documented pad centres (README table): p_WC - rho z_WC, rho = 0.008.
    let pads = [
        [0.0, 0.013, 0.09],
        [-0.1, -0.013, 0.09],
        [0.1, -0.013, 0.09],
    ];
    for (&k, want) in g0.fingers.iter().zip(pads) {
        let err = (g0.data.p_wpad[k].coords - Vector3::from(want)).norm();
        assert!(
            err <= 1e-12,
            "finger {k}: pad centre {:?} at the README's q",
            g0.data.p_wpad[k]
        );
    }
    // The touching points in the tip links, printed to 1e-6 m in the README.
    let p_tc_doc = [
        [0.0, -0.000976, 0.052940],
        [0.0, 0.001452, 0.052867],
        [0.0, 0.001452, 0.052867],
    ];
    for (p, want) in g0.p_tc.iter().zip(p_tc_doc) {
        assert!(
            (p - Vector3::from(want)).abs().max() <= 5e-7,
            "p_TC {p:?}, README {want:?}"
        );
    }

    let mut gd = GraspData::new(model, 3);
    compute_grasp(
        model,
        &g0.data,
        &g0.x_wo,
        &g0.fingers,
        &g0.x_oc,
        &g0.p_tc,
        &model.kp,
        None,
        &mut gd,
    )
    .unwrap();
    // The material-point Jacobian's singular values (per contact, 3 x 3 on the finger's
    // own joints; a rotation into C_i does not change them), printed to 1e-5 m.
    let sv_doc = [
        [0.09553, 0.07500, 0.02963],
        [0.09749, 0.07762, 0.02854],
        [0.09749, 0.07762, 0.02854],
    ];
    for (i, &k) in g0.fingers.iter().enumerate() {
        let cols: Vec<usize> = model.fingers[k].own_vars.clone();
        let block = DMatrix::from_fn(3, 3, |r, c| gd.j[(3 * i + r, cols[c])]);
        let mut sv: Vec<f64> = block.singular_values().iter().copied().collect();
        sv.sort_by(|a, b| b.total_cmp(a));
        for (s, d) in sv.iter().zip(sv_doc[i]) {
            assert!(
                (s - d).abs() <= 5e-6,
                "contact {i}: singular values {sv:?}, README {:?}",
                sv_doc[i]
            );
        }
    }
    // The servo compliance J C_q J^T along the normals, printed to 2 digits:
    // 2.4e-5 m/N (f1), 2.7e-5 m/N (f2, f3).
    for (i, want) in [2.4e-5, 2.7e-5, 2.7e-5].iter().enumerate() {
        let servo = gd.c[(3 * i + 2, 3 * i + 2)] - model.fingers[g0.fingers[i]].pad.c_normal;
        assert!(
            (servo - want).abs() <= 0.05e-5,
            "contact {i}: servo normal compliance {servo:e}"
        );
    }

    // K_O: symmetric to round-off, positive definite with a margin far above round-off.
    let k_o = gd.k_o;
    let asym = (k_o - k_o.transpose()).abs().max() / k_o.abs().max();
    assert!(asym <= 1e-14, "K_O asymmetry {asym:e}");
    let eig = eigenvalues(&k_o);
    eprintln!("paper grasp K_O eigenvalues: {eig:?}");
    // The eigenvalues mix N/m and N m/rad; the smallest is the spin about the beam axis,
    // held only by tangential pad stiffness at the 5 mm radius (~ sum k_t r^2, about
    // 1 N m/rad), the largest ~1e5 N/m.
    assert!(
        eig[0] > 1e-9 * eig[5],
        "K_O is not positive definite: eigenvalues {eig:?}"
    );
    // With the hand exactly mirror-symmetric in x = 0 (README), K_O commutes with the
    // mirror acting on twists/wrenches, T = diag(M, -M) = diag(-1, 1, 1, 1, -1, -1)
    // (moments are pseudo-vectors): the entries coupling the two parities vanish.
    let t = Matrix6::from_diagonal(&Vector6::new(-1.0, 1.0, 1.0, 1.0, -1.0, -1.0));
    let mirror = (t * k_o * t - k_o).abs().max() / k_o.abs().max();
    assert!(mirror <= 1e-12, "K_O is not mirror-symmetric: {mirror:e}");
}

/// The four-finger hand's documented grasp: the README's angles put every pad centre at
/// p_WC - rho z_WC, and K_O there is symmetric positive definite. (The hand is redundant,
/// so placement from another start may find other angles; the README says so.)
#[test]
fn four_finger_grasp_stiffness() {
    let reference = four_finger_reference();
    let g = grasp_at(&reference, &reference.q);
    let model = &g.model;
    for (i, &k) in g.fingers.iter().enumerate() {
        let x_wc = g.x_wo * g.x_oc[i];
        let want = x_wc.translation.vector
            - x_wc.transform_vector(&Vector3::z()) * model.fingers[k].pad.radius;
        let err = (g.data.p_wpad[k].coords - want).norm();
        assert!(
            err <= 1e-12,
            "{}: pad centre {err:e} m off its contact",
            model.fingers[k].name
        );
    }
    let p_tc_doc = [
        [0.007251, 0.0, 0.016509],
        [-0.000152, 0.002659, 0.030597],
        [0.0, 0.002660, 0.030598],
        [0.000152, 0.002659, 0.029597],
    ];
    for (p, want) in g.p_tc.iter().zip(p_tc_doc) {
        assert!(
            (p - Vector3::from(want)).abs().max() <= 5e-7,
            "p_TC {p:?}, README {want:?}"
        );
    }
    let mut gd = GraspData::new(model, g.fingers.len());
    compute_grasp(
        model, &g.data, &g.x_wo, &g.fingers, &g.x_oc, &g.p_tc, &model.kp, None, &mut gd,
    )
    .unwrap();
    let k_o = gd.k_o;
    let asym = (k_o - k_o.transpose()).abs().max() / k_o.abs().max();
    assert!(asym <= 1e-14, "K_O asymmetry {asym:e}");
    let eig = eigenvalues(&k_o);
    eprintln!("four-finger grasp K_O eigenvalues: {eig:?}");
    assert!(
        eig[0] > 1e-9 * eig[5],
        "K_O is not positive definite: eigenvalues {eig:?}"
    );
}
