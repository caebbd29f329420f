//! The finite-element rod (src/object/fe_rod.rs, docs/model.md section 11.2) against
//! closed forms of beam theory, energy, symmetry and convergence; never against
//! numbers the code produced.
//!
//! The rod is held at the section through O's origin (x = 0), so each half is a
//! cantilever of the length from O to the load. Textbook results used (Gere,
//! Mechanics of Materials; Roark, table 8.1):
//!
//! * cantilever of length a, tip force P: deflection P a^3 / (3 E I), slope
//!   P a^2 / (2 E I);
//! * axial force P at distance a: P a / (E A); torque T: twist T a / (G J);
//! * a force P at the surface, arm r from the axis: the section's rigid rotation
//!   theta adds theta x r to the displacement (section rigid in its plane);
//! * simply supported span L, central load P: central deflection relative to the
//!   supports P L^3 / (48 E I), support slope P L^2 / (16 E I); a load at a from one
//!   support (b = L - a): deflection under it P a^2 b^2 / (3 E I L).

use std::f64::consts::PI;

use graspwell::error::{FeRodError, ObjectError};
use graspwell::grasp::contact_frame;
use graspwell::object::beam::Beam;
use graspwell::object::fe_rod::{
    FeContacts, FeRod, PointLoad, RodMaterial, SectionShape, element_stiffness,
};
use graspwell::object::{ObjectKind, ObjectModel};
use nalgebra::{DMatrix, DVector, Isometry3, Point3, SMatrix, Vector3};

const E: f64 = 69e9;
const NU: f64 = 0.33;
const D: f64 = 0.012;
const L: f64 = 0.3;

fn mat(e: f64) -> RodMaterial {
    RodMaterial::from_poisson(e, NU).unwrap()
}

fn circle_rod(elements: usize) -> FeRod {
    FeRod::new(L, SectionShape::Circle { d: D }, mat(E), elements).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The compliance block (point i displacement per unit force at point j, O axes).
fn block(c: &DMatrix<f64>, i: usize, j: usize, r: usize, s: usize) -> f64 {
    c[(3 * i + r, 3 * j + s)]
}

/// Contact on the round surface at axial position `x` and angle `phi` around the axis
/// (phi = 0 at +y, pi/2 at +z), pushing inwards.
fn round_contact(x: f64, phi: f64) -> Isometry3<f64> {
    let out = Vector3::new(0.0, phi.cos(), phi.sin());
    contact_frame(
        Point3::from(Vector3::new(x, 0.0, 0.0) + out * (0.5 * D)),
        &-out,
        &Vector3::x(),
    )
}

#[test]
fn element_has_the_six_rigid_modes_in_its_null_space() {
    let sec = SectionShape::Rectangle {
        width: 0.02,
        height: 0.01,
    }
    .properties()
    .unwrap();
    let l = 0.05;
    let k = element_stiffness(&sec, &mat(E), l);
    assert!((k - k.transpose()).abs().max() <= 1e-12 * k.abs().max());
    // Rigid motion (u0, theta0) of the element: node at x moves by u0 + theta0 x (x,0,0)
    // and turns by theta0.
    for m in 0..6 {
        let mut u0 = Vector3::zeros();
        let mut th = Vector3::zeros();
        if m < 3 {
            u0[m] = 1.0;
        } else {
            th[m - 3] = 1.0;
        }
        let mut q = SMatrix::<f64, 12, 1>::zeros();
        for (end, x) in [(0, 0.0), (1, l)] {
            let p = u0 + th.cross(&Vector3::new(x, 0.0, 0.0));
            for r in 0..3 {
                q[6 * end + r] = p[r];
                q[6 * end + 3 + r] = th[r];
            }
        }
        let f = k * q;
        assert!(
            f.abs().max() <= 1e-9 * k.abs().max(),
            "rigid mode {m} loads the element: {f}"
        );
    }
}

#[test]
fn cantilever_tip_deflection_and_slope_in_both_planes() {
    // A rectangle, so that I_y != I_z and a swapped plane cannot pass.
    let (w, h) = (0.02, 0.008);
    let shape = SectionShape::Rectangle {
        width: w,
        height: h,
    };
    let sec = shape.properties().unwrap();
    let rod = FeRod::new(L, shape, mat(E), 10).unwrap();
    // Points on the axis at the ends (nodes): pure bending, no arm.
    let a = 0.5 * L;
    let pts = [Vector3::new(a, 0.0, 0.0), Vector3::new(-a, 0.0, 0.0)];
    let (c, t) = rod.point_compliance(&pts);
    for i in 0..2 {
        let s = if i == 0 { 1.0 } else { -1.0 };
        // y deflection: E I_z; z deflection: E I_y.
        assert!(rel(block(&c, i, i, 1, 1), a.powi(3) / (3.0 * E * sec.i_z)) < 1e-12);
        assert!(rel(block(&c, i, i, 2, 2), a.powi(3) / (3.0 * E * sec.i_y)) < 1e-12);
        // Slopes: theta_z = v' (sign with the direction away from O), theta_y = -w'.
        assert!(rel(block(&t, i, i, 2, 1), s * a * a / (2.0 * E * sec.i_z)) < 1e-12);
        assert!(rel(block(&t, i, i, 1, 2), -s * a * a / (2.0 * E * sec.i_y)) < 1e-12);
        // The two halves are independent cantilevers.
        let j = 1 - i;
        for r in 0..3 {
            for q in 0..3 {
                assert_eq!(block(&c, i, j, r, q), 0.0);
            }
        }
    }
}

#[test]
fn axial_and_torsion_of_a_round_bar() {
    let rod = circle_rod(12);
    let sec = *rod.section();
    let g = E / (2.0 * (1.0 + NU));
    let a = 0.1; // a node (12 elements of 25 mm)
    // On the axis: axial P a / (E A).
    let (c, _) = rod.point_compliance(&[Vector3::new(a, 0.0, 0.0)]);
    assert!(rel(block(&c, 0, 0, 0, 0), a / (E * sec.area)) < 1e-12);
    // Surface point at +y: a torque from a force along z, T = R P about x.
    let r = 0.5 * D;
    let (c, t) = rod.point_compliance(&[Vector3::new(a, r, 0.0)]);
    let twist = r * a / (g * sec.j);
    assert!(rel(block(&t, 0, 0, 0, 2), twist) < 1e-12);
    // z displacement: cantilever bending plus the twist's R theta_x.
    assert!(
        rel(
            block(&c, 0, 0, 2, 2),
            a.powi(3) / (3.0 * E * sec.i_y) + r * twist
        ) < 1e-12
    );
    // Axial force at the surface: also a bending moment R P about z, so the surface
    // point moves by P a (1 / (E A) + R^2 / (E I_z)) along x.
    let axial = a * (1.0 / (E * sec.area) + r * r / (E * sec.i_z));
    assert!(rel(block(&c, 0, 0, 0, 0), axial) < 1e-12);
    // J of a circle is its polar moment pi d^4 / 32.
    assert!(rel(sec.j, PI * D.powi(4) / 32.0) < 1e-15);
}

#[test]
fn simply_supported_centre_load_relative_to_the_supports() {
    // Supports on +y at +-s (pushing -y), load at O on -y pushing +y: held at the load
    // section, the supports move relative to it as the simply supported beam's
    // supports relative to its centre.
    let s = 0.12;
    let span = 2.0 * s;
    let rod = circle_rod(40);
    let sec = *rod.section();
    let x0 = vec![
        round_contact(0.0, PI),
        round_contact(-s, 0.0),
        round_contact(s, 0.0),
    ];
    let fe = FeContacts::new(rod, &x0).unwrap();
    let p = 10.0;
    let f = [
        Vector3::new(0.0, p, 0.0),
        Vector3::new(0.0, -p / 2.0, 0.0),
        Vector3::new(0.0, -p / 2.0, 0.0),
    ];
    let u = fe.rod.nodal_displacements(&[
        PointLoad {
            point: x0[0].translation.vector,
            force: f[0],
        },
        PointLoad {
            point: x0[1].translation.vector,
            force: f[1],
        },
        PointLoad {
            point: x0[2].translation.vector,
            force: f[2],
        },
    ]);
    let delta = p * span.powi(3) / (48.0 * E * sec.i_z);
    let slope = p * span * span / (16.0 * E * sec.i_z);
    // The load pushes +y at the centre: the span bows towards +y, so v' < 0 right of
    // the centre and > 0 left of it.
    for (k, sign) in [(1, 1.0), (2, -1.0)] {
        let (d, th) = fe.rod.surface_motion(&u, &x0[k].translation.vector);
        // Relative to the centre the supports move against the load, by delta.
        assert!(
            rel(d.y, -delta) < 1e-10,
            "support {k}: {} vs {}",
            d.y,
            -delta
        );
        // Their sections turn by the support slope (theta_z = v').
        assert!(rel(th.z, sign * slope) < 1e-10);
    }
    // The same through C_obj: the stored energy is half the work P delta, and the
    // contact-frame compliance energy agrees with the O-frame one.
    let energy = fe.energy_o(&f);
    assert!(
        rel(energy, 0.5 * p * delta) < 1e-10,
        "{energy} vs {}",
        0.5 * p * delta
    );
    assert!(rel(fe.rod.strain_energy(&u), 0.5 * p * delta) < 1e-10);
}

/// Three contacts in the paper's layout (supports on +y pushing -y at x2 < x3, load
/// on -y pushing +y at x1 between them) and a self-equilibrated normal load.
fn three_point(x1: f64, x2: f64, x3: f64, p: f64) -> (Vec<Isometry3<f64>>, [Vector3<f64>; 3]) {
    let x0 = vec![
        round_contact(x1, PI),
        round_contact(x2, 0.0),
        round_contact(x3, 0.0),
    ];
    let l = x3 - x2;
    let f = [
        Vector3::new(0.0, p, 0.0),
        Vector3::new(0.0, -p * (x3 - x1) / l, 0.0),
        Vector3::new(0.0, -p * (x1 - x2) / l, 0.0),
    ];
    (x0, f)
}

#[test]
fn three_point_bending_agrees_with_the_paper_where_the_paper_is_exact() {
    // For self-equilibrated normal loads on the paper's layout, rigid motions do no
    // work, so the stored energy does not depend on where the rod is held: the
    // paper's 1/2 sum k_i^-1 f_i^2 (eq. 22) and the FE energy are both the simply
    // supported beam's P^2 a^2 b^2 / (6 E I L). The load's deflection relative to the
    // chord through the supports is P a^2 b^2 / (3 E I L). Off-centre load, load
    // between nodes, hold at O between the supports but not at the load.
    let (x1, x2, x3, p) = (0.0371, -0.09, 0.11, 7.0);
    let (x0, f) = three_point(x1, x2, x3, p);
    let rod = circle_rod(400);
    let i = rod.section().i_z;
    let fe = FeContacts::new(rod, &x0).unwrap();
    let (a, b, l) = (x1 - x2, x3 - x1, x3 - x2);
    let exact = p * p * a * a * b * b / (6.0 * E * i * l);
    let beam = Beam::new(E, i, &x0).unwrap();
    let fz = [p, p * b / l, p * a / l];
    let paper: f64 = (0..3).map(|k| 0.5 * beam.k_inv[k] * fz[k] * fz[k]).sum();
    assert!(rel(paper, exact) < 1e-12, "paper {paper} vs {exact}");
    // The FE converges as h^3 at loads between nodes; 400 elements: 1e-7.
    let fe_energy = fe.energy_o(&f);
    assert!(rel(fe_energy, exact) < 1e-6, "fe {fe_energy} vs {exact}");
    let d: Vec<Vector3<f64>> = (0..3)
        .map(|k| {
            (0..3)
                .map(|j| fe.c_o.fixed_view::<3, 3>(3 * k, 3 * j) * f[j])
                .sum()
        })
        .collect();
    let chord = (b * d[1].y + a * d[2].y) / l;
    let exact_delta = p * a * a * b * b / (3.0 * E * i * l);
    assert!(rel(d[0].y - chord, exact_delta) < 1e-6);
}

#[test]
fn compliance_is_symmetric_and_positive_definite_on_any_layout() {
    // Five contacts at assorted positions and angles (none at the hold, none sharing a
    // section), loads between nodes.
    let x0: Vec<Isometry3<f64>> = [
        (-0.131, 0.3),
        (-0.052, 2.0),
        (0.013, -1.1),
        (0.077, 3.9),
        (0.144, 5.5),
    ]
    .iter()
    .map(|&(x, phi)| round_contact(x, phi))
    .collect();
    let rod = circle_rod(30);
    let fe = FeContacts::new(rod, &x0).unwrap();
    let scale = fe.c_o.abs().max();
    let asym = (&fe.c_o - fe.c_o.transpose()).abs().max();
    assert!(
        asym <= 1e-12 * scale,
        "Maxwell-Betti: asymmetry {asym:e} of {scale:e}"
    );
    let model = ObjectModel::fe(x0.clone(), circle_rod(30)).unwrap();
    let c = model.c_obj.clone().unwrap();
    let eig = c.clone().symmetric_eigen();
    assert!(eig.eigenvalues.min() > 0.0, "{}", eig.eigenvalues);
    // The energy 1/2 f^T C_obj f, in contact frames, equals the element strain energy
    // of the FE solution for the same loads (several load sets).
    for seed in 0..4 {
        let f_c = DVector::from_fn(15, |k, _| ((k * 7 + seed * 13) % 11) as f64 - 5.0);
        let loads: Vec<PointLoad> = (0..5)
            .map(|k| PointLoad {
                point: x0[k].translation.vector,
                force: x0[k].rotation * Vector3::new(f_c[3 * k], f_c[3 * k + 1], f_c[3 * k + 2]),
            })
            .collect();
        let u = fe.rod.nodal_displacements(&loads);
        let strain = fe.rod.strain_energy(&u);
        // Round-off of the solve, whose condition grows as (L / h)^3.
        assert!(
            rel(model.energy(&f_c), strain) < 1e-9,
            "{} vs {strain}",
            model.energy(&f_c)
        );
    }
}

#[test]
fn deflection_converges_at_third_order_at_a_load_between_nodes() {
    // The load sits at an element's midpoint for every mesh (element counts 2 x 3^m,
    // the load at (k + 1/2) of the coarsest h): nodal values are exact for Hermite
    // elements, the interpolated deflection under the load is in error by c h^3.
    // Coarsest mesh: 2 elements of L / 2; the load at the right one's midpoint.
    let a = 0.25 * L;
    let i = PI * D.powi(4) / 64.0;
    let exact = a.powi(3) / (3.0 * E * i);
    let mut errors = Vec::new();
    for m in 0..5 {
        let n = 2 * 3usize.pow(m);
        let rod = circle_rod(n);
        let (c, t) = rod.point_compliance(&[Vector3::new(a, 0.0, 0.0)]);
        errors.push((rel(block(&c, 0, 0, 1, 1), exact), t[(2, 1)]));
    }
    for w in errors.windows(2) {
        let order = (w[0].0 / w[1].0).ln() / 3f64.ln();
        assert!(
            (order - 3.0).abs() < 0.05,
            "observed order {order}: {errors:?}"
        );
    }
    // And the finest is accurate.
    assert!(errors[4].0 < 1e-5);
}

#[test]
fn compliance_scales_as_one_over_e_and_vanishes_in_the_rigid_limit() {
    let x0 = three_point(0.02, -0.1, 0.1, 1.0).0;
    let c1 = ObjectModel::fe(
        x0.clone(),
        FeRod::new(L, SectionShape::Circle { d: D }, mat(E), 20).unwrap(),
    )
    .unwrap()
    .c_obj
    .unwrap();
    for k in [10.0, 1e3, 1e6] {
        let ck = ObjectModel::fe(
            x0.clone(),
            FeRod::new(L, SectionShape::Circle { d: D }, mat(E * k), 20).unwrap(),
        )
        .unwrap()
        .c_obj
        .unwrap();
        let diff = (&ck * k - &c1).abs().max();
        assert!(diff <= 1e-10 * c1.abs().max(), "E x {k}: {diff:e}");
        assert!(ck.abs().max() <= c1.abs().max() / k * (1.0 + 1e-10));
    }
}

#[test]
fn deformed_frames_follow_the_forces_linearly_and_turn_with_the_section() {
    // 30 elements of 10 mm: the supports at +-0.1 m are nodes, where the slope is
    // exact.
    let (x0, f) = three_point(0.0, -0.1, 0.1, 5.0);
    let model = ObjectModel::fe(x0.clone(), circle_rod(30)).unwrap();
    let ObjectKind::Fe(fe) = &model.kind else {
        panic!("an FE object")
    };
    let mut out = x0.clone();
    model.contact_frames(&f, &Vector3::zeros(), &mut out);
    let i = fe.rod.section().i_z;
    let slope = 5.0 * 0.2 * 0.2 / (16.0 * E * i);
    // The load pushes +y at O: support 2 (x = +0.1) turns by -slope about z
    // (theta_z = v' < 0), support 1 by +slope.
    for (k, s) in [(1, 1.0), (2, -1.0)] {
        let turn = out[k].rotation * x0[k].rotation.inverse();
        let v = turn.scaled_axis();
        assert!(
            rel(v.z, s * slope) < 1e-10,
            "contact {k}: {v} vs {}",
            s * slope
        );
        assert!(v.x.abs() + v.y.abs() < 1e-12 * slope, "{v}");
    }
    // The contact at O does not move.
    assert!((out[0].translation.vector - x0[0].translation.vector).norm() == 0.0);
    // The directional derivative of the points is the compliance times dF.
    let df = [
        Vector3::new(0.1, 0.2, -0.3),
        Vector3::new(-0.2, 0.05, 0.1),
        Vector3::new(0.0, 0.3, 0.0),
    ];
    let mut jvp = [Vector3::zeros(); 3];
    model.contact_points_jvp(
        &out,
        &f,
        &Vector3::zeros(),
        &df,
        &Vector3::zeros(),
        &mut jvp,
    );
    // The points are linear in the forces, so a difference of any size is exact up to
    // the round-off of p0 (0.1 m) over h.
    let h = 1.0;
    let fp: Vec<Vector3<f64>> = (0..3).map(|k| f[k] + df[k] * h).collect();
    let mut outp = x0.clone();
    model.contact_frames(&fp, &Vector3::zeros(), &mut outp);
    for k in 0..3 {
        let fd = (outp[k].translation.vector - out[k].translation.vector) / h;
        assert!(
            (fd - jvp[k]).norm() <= 1e-8 * jvp[k].norm(),
            "{fd} vs {}",
            jvp[k]
        );
    }
}

#[test]
fn bad_sections_materials_meshes_and_layouts_are_refused() {
    let m = mat(E);
    let err = |r: Result<FeRod, FeRodError>| r.expect_err("refused");
    assert!(matches!(
        err(FeRod::new(
            L,
            SectionShape::Tube {
                outer: 0.01,
                inner: 0.01
            },
            m,
            10
        )),
        FeRodError::TubeInner { .. }
    ));
    assert!(matches!(
        err(FeRod::new(L, SectionShape::Circle { d: -1.0 }, m, 10)),
        FeRodError::Size {
            field: "diameter",
            ..
        }
    ));
    assert!(matches!(
        err(FeRod::new(f64::NAN, SectionShape::Circle { d: D }, m, 10)),
        FeRodError::Size {
            field: "length",
            ..
        }
    ));
    assert!(matches!(
        err(FeRod::new(L, SectionShape::Circle { d: D }, m, 1)),
        FeRodError::Elements { got: 1 }
    ));
    assert!(matches!(
        err(FeRod::new(
            L,
            SectionShape::Circle { d: D },
            RodMaterial::new(0.0, 1e9),
            10
        )),
        FeRodError::Modulus { .. }
    ));
    assert!(matches!(
        RodMaterial::from_poisson(E, 0.5),
        Err(FeRodError::PoissonRatio { .. })
    ));
    let fe = |x0: Vec<Isometry3<f64>>| match ObjectModel::fe(x0, circle_rod(10)) {
        Err(ObjectError::FeRod(e)) => e,
        other => panic!("expected an FE rod error, got {other:?}"),
    };
    assert!(matches!(
        fe(vec![round_contact(0.1, 0.0)]),
        FeRodError::ContactCount { got: 1 }
    ));
    assert!(matches!(
        fe(vec![round_contact(0.1, 0.0), round_contact(0.2, 0.0)]),
        FeRodError::OffRod { contact: 1, .. }
    ));
    let off = contact_frame(Point3::new(0.05, 0.01, 0.0), &-Vector3::y(), &Vector3::x());
    assert!(matches!(
        fe(vec![round_contact(0.1, 0.0), off]),
        FeRodError::OffSurface { contact: 1, .. }
    ));
    // Two contacts on the same side, or at 100 degrees around the section: no squeeze.
    assert!(matches!(
        fe(vec![round_contact(0.1, 0.0), round_contact(-0.1, 0.0)]),
        FeRodError::OneSided
    ));
    assert!(matches!(
        fe(vec![round_contact(0.1, 0.0), round_contact(-0.1, 1.75)]),
        FeRodError::OneSided
    ));
    // Three at 120 degrees hold it.
    assert!(
        ObjectModel::fe(
            vec![
                round_contact(0.1, 0.0),
                round_contact(-0.1, 2.1),
                round_contact(0.05, 4.2)
            ],
            circle_rod(10)
        )
        .is_ok()
    );
    let tilted = contact_frame(
        Point3::new(0.05, 0.5 * D, 0.0),
        &Vector3::new(0.3, -1.0, 0.0),
        &Vector3::z(),
    );
    assert!(matches!(
        fe(vec![tilted, round_contact(0.1, 0.0)]),
        FeRodError::NotInwardNormal { contact: 0 }
    ));
}

// ---------------------------------------------------------------------------------
// The FE rod as the analysis' object model, on the paper's grasp
// (examples/paper_table1_fe.toml: the Table 1 scenario with model = "fe").
// ---------------------------------------------------------------------------------

mod analysis {
    use std::path::{Path, PathBuf};

    use graspwell::Error;
    use graspwell::analysis::{Settings, Workspace, alpha_max, alpha_max_linear, preload};
    use graspwell::io::{Scenario, load_scenario, parse_scenario};
    use graspwell::object::ObjectModel;

    fn fe_path() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/paper_table1_fe.toml")
    }

    /// The FE scenario with `edits` (exact text replacements) applied, parsed as if it
    /// were a file beside the original (so that its hand path resolves).
    fn edited(edits: &[(&str, &str)]) -> graspwell::Result<Scenario> {
        let mut text = std::fs::read_to_string(fe_path()).unwrap();
        for (from, to) in edits {
            assert!(text.contains(from), "{from} in the scenario");
            text = text.replacen(from, to, 1);
        }
        parse_scenario(&text, &fe_path().with_file_name("fe_edited.toml"))
    }

    fn alpha(sc: &Scenario, e: f64, dir: usize, s: &Settings) -> f64 {
        let g = sc.grasp(Some(e)).unwrap();
        let pre = preload(&g, &sc.squeeze, &sc.q_start, s).unwrap();
        let mut ws = Workspace::new(&g);
        alpha_max(&g, &pre, &sc.directions[dir].direction, s, &mut ws)
            .unwrap()
            .alpha_max
    }

    /// alpha_max along (-s, 0, -s) at 15 GPa against the element count. The mesh has
    /// nodes at O and at every contact section, where a prismatic Euler-Bernoulli rod's
    /// response to point loads is represented exactly (cubic, resp. linear, between
    /// loads): the compliance is beam theory's at any element count, so alpha_max must
    /// not change with it beyond round-off. The contacts at x = +-0.1 m are nodes of no
    /// 2^k mesh of the 0.3 m rod, so the refinement is what is tested.
    #[test]
    fn alpha_max_does_not_depend_on_the_element_count() {
        let s = Settings {
            alpha_tolerance: 1e-10,
            step_tolerance: 1e-8,
            ..load_scenario(&fe_path()).unwrap().settings
        };
        // Up to 256: the solve's round-off grows as elements^3 (1e-9 relative at 256).
        let counts = [2usize, 3, 4, 16, 64, 256];
        let mut a = Vec::new();
        for n in counts {
            let sc = edited(&[("elements = 16", &format!("elements = {n}"))]).unwrap();
            a.push(alpha(&sc, 15e9, 0, &s));
        }
        for (n, v) in counts.iter().zip(&a) {
            println!("elements {n:4}: alpha_max {v:.10} N");
        }
        for v in &a {
            assert!((v - a[0]).abs() <= 1e-8 * a[0], "{a:?}");
        }
    }

    /// As E grows the FE rod's alpha_max tends to the rigid object's, with
    /// (alpha(E) - alpha_rigid) E constant (C_obj is exactly proportional to 1/E).
    #[test]
    fn alpha_max_tends_to_the_rigid_result_as_one_over_e() {
        let sc = load_scenario(&fe_path()).unwrap();
        let s = Settings {
            alpha_tolerance: 1e-11,
            step_tolerance: 1e-8,
            ..sc.settings
        };
        let mut rg = sc.grasp(None).unwrap();
        rg.object = ObjectModel::rigid(sc.x0_oc.clone());
        let rpre = preload(&rg, &sc.squeeze, &sc.q_start, &s).unwrap();
        let mut rws = Workspace::new(&rg);
        let dir = &sc.directions[0].direction;
        let rigid_l = alpha_max_linear(&rg, &rpre, dir, &s, &mut rws)
            .unwrap()
            .alpha_max;
        let rigid_c = alpha_max(&rg, &rpre, dir, &s, &mut rws).unwrap().alpha_max;
        let mut consts = Vec::new();
        for e in [1e13, 1e14, 1e15] {
            let g = sc.grasp(Some(e)).unwrap();
            let pre = preload(&g, &sc.squeeze, &sc.q_start, &s).unwrap();
            let mut ws = Workspace::new(&g);
            let a_l = alpha_max_linear(&g, &pre, dir, &s, &mut ws)
                .unwrap()
                .alpha_max;
            let a_c = alpha_max(&g, &pre, dir, &s, &mut ws).unwrap().alpha_max;
            let (cl, cc) = ((a_l - rigid_l) * e, (a_c - rigid_c) * e);
            println!(
                "E {e:e}: (alpha - rigid) E = {cl:.6e} (linear), {cc:.6e} (continuation) N Pa"
            );
            assert!(((a_l - rigid_l) / rigid_l).abs() > 1e-8, "resolved");
            consts.push((cl, cc));
        }
        for (name, c) in [
            ("linear", consts.iter().map(|p| p.0).collect::<Vec<_>>()),
            ("continuation", consts.iter().map(|p| p.1).collect()),
        ] {
            let (lo, hi) = (
                c.iter().copied().fold(f64::INFINITY, f64::min),
                c.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            );
            assert!(
                lo * hi > 0.0 && hi - lo <= 0.05 * lo.abs().min(hi.abs()),
                "{name}: {c:?} not constant within 5 %"
            );
        }
    }

    /// The paper hand and grasp are mirror-symmetric in the plane x = 0
    /// (robots/README.md), and so is the FE rod held at O: mirrored directions give
    /// equal alpha_max (within 3 brackets) at both moduli.
    #[test]
    fn mirrored_directions_give_equal_alpha_max() {
        let sc = load_scenario(&fe_path()).unwrap();
        let s = sc.settings;
        let name = |n: &str| sc.directions.iter().position(|d| d.name == n).unwrap();
        for e in [15e9, 69e9] {
            for (a, b) in [
                ("(-s, 0, -s)", "(s, 0, -s)"),
                ("(s, 0, s)", "(-s, 0, s)"),
                ("(-1, 0, 0)", "(1, 0, 0)"),
            ] {
                let (x, y) = (alpha(&sc, e, name(a), &s), alpha(&sc, e, name(b), &s));
                assert!(
                    (x - y).abs() <= 3.0 * s.alpha_tolerance * x,
                    "E {e:e}: {a} {x} vs {b} {y}"
                );
            }
        }
    }

    fn assert_field(r: graspwell::Result<Scenario>, field: &str) {
        match r {
            Err(Error::Input { field: f, .. }) => assert_eq!(f, field),
            other => panic!("expected an input error on {field}, got {other:?}"),
        }
    }

    #[test]
    fn bad_fe_fields_are_refused_naming_the_field() {
        assert_field(
            edited(&[("model = \"fe\"", "model = \"tet\"")]),
            "object.model",
        );
        assert_field(
            edited(&[("elements = 16", "elements = 1")]),
            "object.elements",
        );
        assert_field(
            edited(&[("elements = 16", "elements = 16\ninner_diameter = 0.01")]),
            "object.inner_diameter",
        );
        assert_field(
            edited(&[("poisson_ratio = 0.3", "poisson_ratio = 0.7")]),
            "object.poisson_ratio",
        );
        // FE fields on the paper's model would be ignored: refused.
        assert_field(
            edited(&[("model = \"fe\"", "model = \"paper\"")]),
            "object.elements",
        );
        assert_field(
            edited(&[("model = \"fe\"", "model = \"fe\"\nj_z = 1e-9")]),
            "object.j_z",
        );
        // A contact beyond the rod.
        assert_field(
            edited(&[("length = 0.3 ", "length = 0.15 ")]),
            "contact[1].x",
        );
        // A tube is accepted.
        let sc = edited(&[("elements = 16", "elements = 16\ninner_diameter = 0.006")]).unwrap();
        assert!(sc.grasp(Some(15e9)).is_ok());
        let _ = Path::new("");
    }
}

// ---------------------------------------------------------------------------------
// The stress limit (docs/model.md section 11.2, "Stress").
// ---------------------------------------------------------------------------------

mod stress {
    use super::*;
    use graspwell::analysis::{
        ConstraintKind, Settings, Workspace, alpha_max, alpha_max_linear, preload,
    };
    use graspwell::io::parse_scenario;
    use graspwell::object::fe_rod::material_allowable_stress;
    use std::path::PathBuf;

    fn fe_contacts(x0: &[Isometry3<f64>]) -> FeContacts {
        FeContacts::new(circle_rod(12), x0).unwrap()
    }

    /// Contact-frame components of forces given in O, for frames `x0`.
    fn in_frames(x0: &[Isometry3<f64>], f: &[Vector3<f64>]) -> Vec<f64> {
        x0.iter()
            .zip(f)
            .flat_map(|(x, f)| {
                let v = x.rotation.inverse() * f;
                [v.x, v.y, v.z]
            })
            .collect()
    }

    #[test]
    fn cantilever_bending_and_axial_stress_closed_forms() {
        // One contact at x = a on +y (and a dummy one at O, which loads only the hold).
        let a = 0.1;
        let x0 = vec![round_contact(a, 0.0), round_contact(0.0, PI)];
        let fe = fe_contacts(&x0);
        let sec = *fe.rod.section();
        let (r, c) = (0.5 * D, 0.5 * D);
        // Transverse push along -y at the surface: M = P a at O, sigma = P a c / I.
        let p = 10.0;
        let f = [Vector3::new(0.0, -p, 0.0), Vector3::zeros()];
        let site = fe.max_stress(&x0, &x0, &in_frames(&x0, &f));
        assert!(rel(site.stress, p * a * c / sec.i_z) < 1e-12);
        assert_eq!((site.x, site.contact), (0.0, None));
        // A tangential force along z also bends (in the x-z plane) and twists (no
        // normal stress from the twist): M_y = P a at O.
        let f = [Vector3::new(0.0, 0.0, p), Vector3::zeros()];
        let site = fe.max_stress(&x0, &x0, &in_frames(&x0, &f));
        assert!(rel(site.stress, p * a * c / sec.i_y) < 1e-12);
        // An axial force at the surface: N = P and a moment R P all along [0, a].
        let f = [Vector3::new(p, 0.0, 0.0), Vector3::zeros()];
        let site = fe.max_stress(&x0, &x0, &in_frames(&x0, &f));
        assert!(rel(site.stress, p / sec.area + p * r * c / sec.i_z) < 1e-12);
    }

    #[test]
    fn section_forces_from_statics_equal_the_fe_element_forces() {
        // Assorted loads on five contacts: the stress of every contact section, from
        // the statics of the hold, against the section forces the FE solution carries
        // (element end forces K_e u_e).
        let x0: Vec<Isometry3<f64>> = [
            (-0.131, 0.3),
            (-0.052, 2.0),
            (0.013, -1.1),
            (0.077, 3.9),
            (0.144, 5.5),
        ]
        .iter()
        .map(|&(x, phi)| round_contact(x, phi))
        .collect();
        let fe = fe_contacts(&x0);
        let f: Vec<Vector3<f64>> = (0..5)
            .map(|k| Vector3::new(1.0 + k as f64, -2.0 + 0.7 * k as f64, 3.0 - k as f64))
            .collect();
        let loads: Vec<PointLoad> = (0..5)
            .map(|k| PointLoad {
                point: x0[k].translation.vector,
                force: f[k],
            })
            .collect();
        let u = fe.rod.nodal_displacements(&loads);
        let f_c = in_frames(&x0, &f);
        for k in 0..5 {
            let x = x0[k].translation.vector.x;
            let node = fe
                .rod
                .nodes()
                .iter()
                .position(|&n| n == x)
                .expect("a node at the contact");
            let w = fe.element_end_forces(&u, node);
            let from_fe = fe.section_stress(w[0], w[4], w[5]);
            let (from_statics, sx, contact) = fe.stress_at(k, &x0, &x0, &f_c);
            assert_eq!((sx, contact), (x, Some(k)));
            assert!(
                rel(from_statics, from_fe) < 1e-9,
                "contact {k}: {from_statics} vs {from_fe}"
            );
        }
    }

    #[test]
    fn named_materials_have_documented_allowable_stresses() {
        // Strength / 1.5: 100 MPa (wood), 276 MPa (6061-T6), 235 MPa (S235).
        assert!(rel(material_allowable_stress("wood").unwrap(), 100e6 / 1.5) < 1e-15);
        assert!(rel(material_allowable_stress("aluminum").unwrap(), 276e6 / 1.5) < 1e-15);
        assert!(rel(material_allowable_stress("steel").unwrap(), 235e6 / 1.5) < 1e-15);
        assert!(material_allowable_stress("glass").is_none());
    }

    fn scenario(edits: &[(&str, &str)]) -> graspwell::Result<graspwell::io::Scenario> {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/paper_table1_fe.toml");
        let mut text = std::fs::read_to_string(&path).unwrap();
        for (from, to) in edits {
            assert!(text.contains(from));
            text = text.replacen(from, to, 1);
        }
        parse_scenario(&text, &path.with_file_name("fe_stress.toml"))
    }

    /// With an allowable stress of 12 MPa (the preload alone puts 10.2 MPa at O: the
    /// supports' 10 N at 0.1 m), the stress binds. Linear mode's alpha_max must put the
    /// stress at O, recomputed here by hand from the limit forces (M = sum x_i x F_i
    /// of the contacts right of O, sigma = |N| / A + |M| c / I), at the allowable value;
    /// the continuation with geometry updates off must find the same limit within its
    /// bracket.
    #[test]
    fn the_stress_constraint_binds_where_the_section_reaches_the_allowable_stress() {
        let sc = scenario(&[(
            "poisson_ratio = 0.3",
            "poisson_ratio = 0.3\nallowable_stress = 1.2e7",
        )])
        .unwrap();
        let s = Settings {
            alpha_tolerance: 1e-9,
            step_tolerance: 1e-8,
            ..sc.settings
        };
        let g = sc.grasp(Some(15e9)).unwrap();
        let pre = preload(&g, &sc.squeeze, &sc.q_start, &s).unwrap();
        let mut ws = Workspace::new(&g);
        let dir = &sc.directions[0].direction;
        let lin = alpha_max_linear(&g, &pre, dir, &s, &mut ws).unwrap();
        assert_eq!(
            lin.binding.kind,
            ConstraintKind::Stress,
            "{:?}",
            lin.binding
        );
        let (sec_area, i) = (PI * 0.01f64.powi(2) / 4.0, PI * 0.01f64.powi(4) / 64.0);
        let stress_at_o = |frames: &[Isometry3<f64>], f_c: &[[f64; 3]]| {
            let mut worst: f64 = 0.0;
            for side in [1.0, -1.0] {
                let (mut n, mut m) = (Vector3::zeros(), Vector3::zeros());
                for (x, f) in frames.iter().zip(f_c) {
                    let p = g.object.x0_oc[frames.iter().position(|y| y == x).unwrap()]
                        .translation
                        .vector;
                    if p.x * side > 0.0 {
                        let fo = x.rotation * Vector3::from(*f);
                        n += fo;
                        m += p.cross(&fo);
                    }
                }
                worst = worst.max(n.x.abs() / sec_area + m.y.hypot(m.z) * 0.005 / i);
            }
            worst
        };
        let sigma = stress_at_o(&pre.frames, &lin.limit.f_c);
        assert!(rel(sigma, 1.2e7) < 1e-6, "stress at the limit {sigma} Pa");
        let frozen = Settings {
            update_geometry: false,
            ..s
        };
        let mut ws2 = Workspace::new(&g);
        let cont = alpha_max(&g, &pre, dir, &frozen, &mut ws2).unwrap();
        assert_eq!(cont.binding.kind, ConstraintKind::Stress);
        assert!(
            cont.alpha_max <= lin.alpha_max * (1.0 + 1e-9)
                && cont.alpha_max >= lin.alpha_max * (1.0 - 3e-9),
            "continuation {} vs linear {}",
            cont.alpha_max,
            lin.alpha_max
        );
        // With geometry updates the limit moves little (the rod turns by 1e-4 rad).
        let full = alpha_max(&g, &pre, dir, &s, &mut ws2).unwrap();
        assert_eq!(full.binding.kind, ConstraintKind::Stress);
        assert!(rel(full.alpha_max, lin.alpha_max) < 0.02);
        // No limit given: friction binds as before.
        let free = scenario(&[]).unwrap();
        let g = free.grasp(Some(15e9)).unwrap();
        let pre = preload(&g, &free.squeeze, &free.q_start, &s).unwrap();
        let mut ws = Workspace::new(&g);
        let r = alpha_max_linear(&g, &pre, dir, &s, &mut ws).unwrap();
        assert_eq!(r.binding.kind, ConstraintKind::Friction);
    }

    #[test]
    fn bad_allowable_stresses_are_refused_naming_the_field() {
        for (edit, field) in [
            ("allowable_stress = -1.0", "object.allowable_stress"),
            ("allowable_stress = \"yield\"", "object.allowable_stress"),
            // "material" needs the variants given by material.
            ("allowable_stress = \"material\"", "object.allowable_stress"),
        ] {
            match scenario(&[(
                "poisson_ratio = 0.3",
                &format!("poisson_ratio = 0.3\n{edit}"),
            )]) {
                Err(graspwell::Error::Input { field: f, .. }) => assert_eq!(f, field, "{edit}"),
                other => panic!("{edit}: {other:?}"),
            }
        }
        // By material: wood's documented value applies to the wood column.
        let sc = scenario(&[
            (
                "young_modulus = [15.0e9, 69.0e9]",
                "material = [\"wood\", \"aluminium\"]",
            ),
            (
                "poisson_ratio = 0.3",
                "poisson_ratio = 0.3\nallowable_stress = \"material\"",
            ),
        ])
        .unwrap();
        let g = sc.grasp(Some(15e9)).unwrap();
        let ObjectKind::Fe(fe) = &g.object.kind else {
            panic!("FE")
        };
        assert_eq!(fe.rod.allowable_stress(), 100e6 / 1.5);
    }
}

/// The cone programme models the stress limit (docs/model.md section 6): a
/// stress-limited rod is optimised, not refused, and its optimal squeeze keeps the
/// rod's own stress measure within the allowable stress at alpha = 0 (the binding
/// cases are in tests/optimal_stress.rs).
#[test]
fn the_cone_programme_optimises_a_stress_limited_rod() {
    use graspwell::analysis::{SqueezeStatus, TaskDirection, Workspace, optimal_squeeze, preload};
    let path =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/paper_table1_fe.toml");
    let text = std::fs::read_to_string(&path).unwrap().replacen(
        "poisson_ratio = 0.3",
        "poisson_ratio = 0.3\nallowable_stress = 1e8",
        1,
    );
    let sc = graspwell::io::parse_scenario(&text, &path).unwrap();
    let g = sc.grasp(Some(15e9)).unwrap();
    let pre = preload(&g, &sc.squeeze, &sc.q_start, &sc.settings).unwrap();
    let mut ws = Workspace::new(&g);
    let dirs = [TaskDirection {
        name: "d".into(),
        direction: sc.directions[0].direction,
        required: 1.0,
    }];
    let r = optimal_squeeze(&g, &pre, &dirs, &sc.settings, &mut ws).unwrap();
    assert_eq!(r.status, SqueezeStatus::Optimal, "{:?}", r.status);
    assert!(r.margin > 0.0);
    let graspwell::object::ObjectKind::Fe(fe) = &g.object.kind else {
        panic!("FE rod expected")
    };
    let sigma = fe.max_stress(&g.object.x0_oc, &pre.frames, &r.f_int).stress;
    assert!(sigma <= 1e8 * (1.0 + 1e-6), "{sigma} Pa");
}

// ---------------------------------------------------------------------------------
// Timoshenko shear (docs/model.md section 11.2, "Shear").
// ---------------------------------------------------------------------------------

/// A thick cantilever in Timoshenko elements: the tip deflection under a tip force P is
/// P a^3 / (3 E I) + P a / (k G A) (Timoshenko and Gere; Cowper's k), in both planes of
/// a rectangle (I_y != I_z, one k), at any element count (the element is exact for end
/// loads); the section's rotation at the tip stays P a^2 / (2 E I) (the shear strain
/// turns the axis, not the section). Euler-Bernoulli elements miss the shear term,
/// and its share is the (d / L)^2 order the docs state.
#[test]
fn timoshenko_cantilever_deflection_has_the_shear_term() {
    let nu = 0.3;
    let m = RodMaterial::from_poisson(E, nu).unwrap();
    let (w, h, len) = (0.04, 0.02, 0.2);
    let shape = SectionShape::Rectangle {
        width: w,
        height: h,
    };
    let sec = shape.properties().unwrap();
    let k = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
    assert_eq!(shape.shear_coefficient(nu), k);
    let a = 0.5 * len;
    let pts = [Vector3::new(a, 0.0, 0.0), Vector3::new(-a, 0.0, 0.0)];
    let shear = a / (k * m.shear_modulus * sec.area);
    for n in [2usize, 3, 10, 64] {
        let rod = FeRod::new(len, shape, m, n).unwrap().with_shear().unwrap();
        assert_eq!(rod.shear_coefficient(), Some(k));
        let (c, t) = rod.point_compliance(&pts);
        for i in 0..2 {
            let s = if i == 0 { 1.0 } else { -1.0 };
            let want_y = a.powi(3) / (3.0 * E * sec.i_z) + shear;
            let want_z = a.powi(3) / (3.0 * E * sec.i_y) + shear;
            assert!(rel(block(&c, i, i, 1, 1), want_y) < 1e-10, "{n} elements");
            assert!(rel(block(&c, i, i, 2, 2), want_z) < 1e-10, "{n} elements");
            assert!(rel(block(&t, i, i, 2, 1), s * a * a / (2.0 * E * sec.i_z)) < 1e-10);
            assert!(rel(block(&t, i, i, 1, 2), -s * a * a / (2.0 * E * sec.i_y)) < 1e-10);
            // Axial and twist do not change.
            assert!(rel(block(&c, i, i, 0, 0), a / (E * sec.area)) < 1e-10);
        }
    }
    // The Euler-Bernoulli rod lacks exactly the shear term.
    let eb = FeRod::new(len, shape, m, 4).unwrap();
    let (c, _) = eb.point_compliance(&pts);
    assert!(rel(block(&c, 0, 0, 1, 1), a.powi(3) / (3.0 * E * sec.i_z)) < 1e-12);
    // Cowper's circle and the thin-tube limit (k -> 1/2 for nu = 0, m -> 1).
    let circle = SectionShape::Circle { d: 0.01 };
    assert_eq!(circle.shear_coefficient(nu), 6.0 * 1.3 / (7.0 + 1.8));
    let thin = SectionShape::Tube {
        outer: 0.01,
        inner: 0.01 * (1.0 - 1e-9),
    };
    assert!((thin.shear_coefficient(0.0) - 0.5).abs() < 1e-6);
}
