//! The structured state evaluation (per-finger couplings of J C_q J^T, the Cholesky
//! factor of C by its diagonal blocks, the fixed-size inverse of K_O) against the
//! straightforward dense one, built here independently of src/grasp.rs: J column by
//! column from the point and angular Jacobians, C = C_obj + C_tip + J C_q J^T as dense
//! products, G from its definition (docs/model.md sections 1 and 11.3), K = C^-1 by a
//! dense LU, K_O = G K G^T. On a rigid object with point contacts (the bundled box
//! plan's hand, C block-diagonal by finger), soft contacts (the Franka gripper, whose
//! fingers share a mimic variable), the paper beam (C_obj dense) and the FE rod.

mod common;

use graspwell::analysis::preload;
use graspwell::grasp::{GraspData, compute_grasp};
use graspwell::hand::{HandData, angular_jacobian, forward_kinematics, point_jacobian};
use graspwell::io::load_scenario;
use nalgebra::{DMatrix, Matrix3xX, Vector3};

/// Largest |a - b| over the largest |b|.
fn rel_diff(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    let scale = b.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b.iter())
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

fn check(file: &str) {
    let root = common::crate_root();
    let sc = load_scenario(&root.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
    let grasp = sc.grasp(None).unwrap();
    let pre = preload(&grasp, &sc.squeeze, &sc.q_start, &sc.settings).unwrap();
    let hand = grasp.hand;
    let layout = &pre.layout;
    let (n, m, nq) = (grasp.n_contacts(), layout.dim(), hand.nq());
    let q = &pre.state.q;
    let mut data = HandData::new(hand);
    forward_kinematics(hand, &mut data, q);

    // The structured evaluation (the library's).
    let mut gd = GraspData::with_layout(hand, layout.clone());
    let structured = |gd: &mut GraspData| {
        compute_grasp(
            hand,
            &data,
            &grasp.x_wo,
            &grasp.fingers,
            &pre.frames,
            &pre.p_tc,
            &grasp.kp,
            grasp.object.c_obj.as_ref(),
            gd,
        )
        .unwrap()
    };
    structured(&mut gd);
    // Twice on the same buffers: the cached couplings and blocks give the same.
    let k_o_first = gd.k_o;
    structured(&mut gd);
    assert_eq!(k_o_first, gd.k_o, "{file}: second evaluation differs");

    // The dense one, from the definitions.
    let mut j = DMatrix::zeros(m, nq);
    let mut g = DMatrix::zeros(6, m);
    let mut c_tip = DMatrix::zeros(m, m);
    let mut jac = Matrix3xX::zeros(nq);
    let mut jw = Matrix3xX::zeros(nq);
    for i in 0..n {
        let k = grasp.fingers[i];
        let o = layout.offset(i);
        let x_oc = &pre.frames[i];
        let r_wc = (grasp.x_wo.rotation * x_oc.rotation).to_rotation_matrix();
        point_jacobian(hand, &data, k, &pre.p_tc[i], &mut jac);
        let jc = r_wc.matrix().transpose() * &jac;
        j.view_mut((o, 0), (3, nq)).copy_from(&jc);
        let r_oc = x_oc.rotation.to_rotation_matrix();
        let p = x_oc.translation.vector;
        for a in 0..3 {
            let e: Vector3<f64> = r_oc.matrix().column(a).into();
            g.view_mut((0, o + a), (3, 1)).copy_from(&e);
            g.view_mut((3, o + a), (3, 1)).copy_from(&p.cross(&e));
        }
        let pad = &hand.fingers[k].pad;
        let c_s = hand.fingers[k].structural_compliance;
        c_tip[(o, o)] = pad.c_tangential + c_s;
        c_tip[(o + 1, o + 1)] = pad.c_tangential + c_s;
        c_tip[(o + 2, o + 2)] = pad.c_normal + c_s;
        if layout.model(i).is_soft() {
            angular_jacobian(hand, &data, k, &mut jw);
            let z_w = r_wc * Vector3::z();
            for v in 0..nq {
                j[(o + 3, v)] = z_w.dot(&jw.column(v));
            }
            let z_o = r_oc * Vector3::z();
            g.view_mut((3, o + 3), (3, 1)).copy_from(&z_o);
            c_tip[(o + 3, o + 3)] = layout.model(i).torsional_compliance();
        }
    }
    let c_q = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
        nq,
        grasp.kp.iter().map(|k| 1.0 / k),
    ));
    let mut c = &c_tip + &j * c_q * j.transpose();
    if let Some(co) = grasp.object.c_obj.as_ref() {
        for a in 0..n {
            for b in 0..n {
                let (oa, ob) = (layout.offset(a), layout.offset(b));
                for r in 0..3 {
                    for s in 0..3 {
                        c[(oa + r, ob + s)] += co[(3 * a + r, 3 * b + s)];
                    }
                }
            }
        }
    }
    let k = c.clone().lu().try_inverse().expect("C invertible");
    let k_o = &g * &k * g.transpose();
    let kgt = &k * g.transpose();

    let tol = 1e-12;
    let d_j = rel_diff(&gd.j, &j);
    let d_g = rel_diff(&gd.g, &g);
    let d_c = rel_diff(&gd.c, &c);
    let d_ko = rel_diff(&DMatrix::from_column_slice(6, 6, gd.k_o.as_slice()), &k_o);
    let d_kgt = rel_diff(&gd.kgt, &kgt);
    eprintln!(
        "{file}: m = {m}, n_q = {nq}: J {d_j:.1e}, G {d_g:.1e}, C {d_c:.1e}, K_O {d_ko:.1e}, K G^T {d_kgt:.1e}"
    );
    for (name, d) in [
        ("J", d_j),
        ("G", d_g),
        ("C", d_c),
        ("K_O", d_ko),
        ("K G^T", d_kgt),
    ] {
        assert!(d <= tol, "{file}: {name} differs by {d:e} relative");
    }
}

#[test]
fn rigid_point_contacts_block_diagonal_c() {
    check("examples/box_plan.toml");
}

#[test]
fn paper_beam_dense_c_obj() {
    check("examples/paper_table1.toml");
}

#[test]
fn fe_rod() {
    check("examples/paper_table1_fe.toml");
}

#[test]
fn soft_contacts_franka() {
    if common::shared_robots_dir("structured_evaluation").is_none() {
        return;
    }
    check("examples/franka_soft.toml");
}
