//! Scenario objects with a shape (issue 9, step 1): contacts by surface coordinates
//! against closed forms, user-given points and normals checked against the surface, a
//! rigid box held by two opposed point contacts against 2 mu N, and a mesh grasp
//! against the equal primitive grasp.
//!
//! The hand is a two-finger gripper written here: each finger a Cartesian chain of
//! three prismatic joints (x, y, z of W), the two facing each other along x, so that a box centred on W's origin is squeezed
//! between its -x and +x faces.

use std::path::{Path, PathBuf};

#[path = "support/cartesian_hand.rs"]
mod cartesian_hand;
use cartesian_hand::finger_urdf;

use graspwell::analysis::{
    ConstraintKind, Direction, Workspace, alpha_max, alpha_max_linear, preload,
};
use graspwell::error::Error;
use graspwell::io::{Scenario, load_scenario};
use graspwell::shape::SurfacePoint;
use nalgebra::{Isometry3, Vector3};

const MU: f64 = 0.5;
const SQUEEZE: f64 = 10.0;

/// The gripper: "left" pushing +x from x = -0.07 m, "right" pushing -x from +0.07 m.
fn gripper_urdf() -> String {
    format!(
        "<robot name=\"block_gripper\">\n  <link name=\"palm\"/>\n{}{}</robot>",
        finger_urdf("left", -0.07, 0.0, 1.0),
        finger_urdf("right", 0.07, 0.0, -1.0)
    )
}

const HAND: &str = r#"name = "block_gripper"
urdf = "gripper.urdf"

[[finger]]
name = "left"
base = "palm"
tip = "left_tip"
tip_offset = [0.0, 0.0, 0.0]
pad_radius = 0.005
pad_compliance = { normal = 1.0e-5, tangential = 2.0e-5 }
kp = [2000.0, 1000.0, 1000.0]
mu = 0.5

[[finger]]
name = "right"
base = "palm"
tip = "right_tip"
tip_offset = [0.0, 0.0, 0.0]
pad_radius = 0.005
pad_compliance = { normal = 1.0e-5, tangential = 4.0e-5 }
kp = [2000.0, 500.0, 1500.0]
mu = 0.5
"#;

fn meshes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/meshes")
}

/// A fresh directory with the gripper's URDF and hand file.
fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "graspwell-shape-scenario-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("gripper.urdf"), gripper_urdf()).unwrap();
    std::fs::write(d.join("gripper.toml"), HAND).unwrap();
    d
}

/// A scenario of the gripper holding the object `object` (the `[object]` table's
/// body) by the contacts `left` and `right` (each a `[[contact]]` body without the
/// finger), written to `d` and loaded.
fn scenario(
    d: &Path,
    file: &str,
    object: &str,
    left: &str,
    right: &str,
) -> Result<Scenario, Error> {
    let text = format!(
        r#"hand = "gripper.toml"

[object]
{object}

[[contact]]
finger = "left"
{left}

[[contact]]
finger = "right"
{right}

[squeeze]
lambda = {SQUEEZE}

[analysis]
alpha_cap = 1000.0
alpha_tolerance = 1e-9
"#
    );
    let p = d.join(file);
    std::fs::write(&p, text).unwrap();
    load_scenario(&p)
}

fn message(e: &Error) -> String {
    e.to_string()
}

fn assert_frame(x: &Isometry3<f64>, p: [f64; 3], n_in: [f64; 3], tol: f64, what: &str) {
    let got_p = x.translation.vector;
    let got_n = x.rotation * Vector3::z();
    assert!(
        (got_p - Vector3::from(p)).norm() <= tol,
        "{what}: point {got_p:?} vs {p:?}"
    );
    assert!(
        (got_n - Vector3::from(n_in)).norm() <= tol,
        "{what}: inward normal {got_n:?} vs {n_in:?}"
    );
}

const BOX: &str = "kind = \"rigid\"\nshape = \"box\"\nsize = [0.10, 0.06, 0.04]";

#[test]
fn contacts_by_surface_coordinates_sit_where_closed_forms_say() {
    let d = dir("coords");
    // Box: face -x at (u, v) = (z, y) (the -x face's axes are z then y).
    let s = scenario(
        &d,
        "box.toml",
        BOX,
        "face = \"-x\"\nuv = [0.01, -0.02]",
        "face = \"+x\"\nuv = [-0.005, 0.015]",
    )
    .unwrap();
    assert_frame(
        &s.x0_oc[0],
        [-0.05, -0.02, 0.01],
        [1.0, 0.0, 0.0],
        1e-15,
        "box -x",
    );
    assert_frame(
        &s.x0_oc[1],
        [0.05, -0.005, 0.015],
        [-1.0, 0.0, 0.0],
        1e-15,
        "box +x",
    );
    assert!(matches!(s.surface_points[0], SurfacePoint::Face { .. }));

    // Cylinder: side at angle a, height h; cap at polar (r, phi).
    let (r, a, h) = (0.03, 2.5_f64, 0.01);
    let s = scenario(
        &d,
        "cyl.toml",
        "kind = \"rigid\"\nshape = \"cylinder\"\nradius = 0.03\nheight = 0.08",
        &format!("angle = {a}\nh = {h}"),
        "cap = \"+z\"\nr = 0.02\nphi = 1.0",
    )
    .unwrap();
    assert_frame(
        &s.x0_oc[0],
        [r * a.cos(), r * a.sin(), h],
        [-a.cos(), -a.sin(), 0.0],
        1e-15,
        "cylinder side",
    );
    assert_frame(
        &s.x0_oc[1],
        [0.02 * 1f64.cos(), 0.02 * 1f64.sin(), 0.04],
        [0.0, 0.0, -1.0],
        1e-15,
        "cylinder cap",
    );

    // Sphere: azimuth and elevation.
    let (az, el) = (-0.7_f64, 0.4_f64);
    let s = scenario(
        &d,
        "sph.toml",
        "kind = \"rigid\"\nshape = \"sphere\"\nradius = 0.05",
        &format!("azimuth = {az}\nelevation = {el}"),
        "azimuth = 3.0\nelevation = -1.2",
    )
    .unwrap();
    let out = Vector3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
    assert_frame(
        &s.x0_oc[0],
        (out * 0.05).into(),
        (-out).into(),
        1e-15,
        "sphere",
    );

    // A point alone is projected onto the closest surface point: 1 mm outside the
    // +y face of the box lands on the face with its normal.
    let s = scenario(
        &d,
        "proj.toml",
        BOX,
        "point = [0.01, 0.031, 0.005]",
        "point = [0.049, 0.0, 0.0]",
    )
    .unwrap();
    assert_frame(
        &s.x0_oc[0],
        [0.01, 0.03, 0.005],
        [0.0, -1.0, 0.0],
        1e-15,
        "projected +y",
    );
    assert_frame(
        &s.x0_oc[1],
        [0.05, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        1e-15,
        "projected +x",
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn points_and_normals_are_checked_against_the_surface() {
    let d = dir("checked");
    let good = "point = [-0.05, 0.01, 0.0]\nnormal = [1.0, 0.0, 0.0]";
    let other = "face = \"+x\"\nuv = [0.0, 0.0]";
    scenario(&d, "ok.toml", BOX, good, other).unwrap();
    // 1e-7 m off: within the 1e-6 m tolerance.
    scenario(
        &d,
        "near.toml",
        BOX,
        "point = [-0.0500001, 0.01, 0.0]\nnormal = [1.0, 0.0, 0.0]",
        other,
    )
    .unwrap();
    for (name, left, needles) in [
        (
            "off.toml",
            "point = [-0.04999, 0.01, 0.0]\nnormal = [1.0, 0.0, 0.0]",
            &[
                "off.toml",
                "contact[0].point",
                "from the box's surface",
                "tolerance 1.0e-6 m",
            ][..],
        ),
        (
            "tilted.toml",
            "point = [-0.05, 0.01, 0.0]\nnormal = [1.0, 0.01, 0.0]",
            &[
                "contact[0].point",
                "rad from the surface's",
                "tolerance 1.0e-3 rad",
            ][..],
        ),
        (
            "outward.toml",
            "point = [-0.05, 0.01, 0.0]\nnormal = [-1.0, 0.0, 0.0]",
            &["contact[0].point", "rad from the surface's"][..],
        ),
        (
            "outside_face.toml",
            "face = \"-x\"\nuv = [0.0, 0.031]",
            &[
                "contact[0].face",
                "v = 0.031",
                "outside the surface's range",
            ][..],
        ),
        (
            "bad_face.toml",
            "face = \"x\"\nuv = [0.0, 0.0]",
            &["contact[0].face", "'x' is not one of"][..],
        ),
        (
            "mixed.toml",
            "face = \"-x\"\nuv = [0.0, 0.0]\nangle = 1.0",
            &["contact[0].angle", "does not go with face + uv"][..],
        ),
        (
            "far.toml",
            "point = [-0.2, 0.0, 0.0]",
            &["contact[0].point", "farther than", "in O, in m"][..],
        ),
        (
            "sphere_coords.toml",
            "azimuth = 0.0\nelevation = 0.0",
            &[
                "contact[0].point",
                "missing: a contact on a box takes face + uv",
            ][..],
        ),
    ] {
        let e = scenario(&d, name, BOX, left, other).unwrap_err();
        let m = message(&e);
        for n in needles {
            assert!(m.contains(n), "{name}: '{n}' not in: {m}");
        }
    }
    // Object fields.
    for (name, object, needles) in [
        (
            "unknown_shape.toml",
            "kind = \"rigid\"\nshape = \"cone\"",
            &["object.shape", "unknown shape 'cone'"][..],
        ),
        (
            "zero_size.toml",
            "kind = \"rigid\"\nshape = \"box\"\nsize = [0.1, 0.0, 0.04]",
            &["object.size[1]", "must be finite and > 0"][..],
        ),
        (
            "no_radius.toml",
            "kind = \"rigid\"\nshape = \"sphere\"",
            &["object.radius", "missing"][..],
        ),
        (
            "wrong_field.toml",
            "kind = \"rigid\"\nshape = \"box\"\nsize = [0.1, 0.06, 0.04]\nradius = 0.02",
            &[
                "object.radius",
                "does not apply to a rigid object of shape \"box\" (it takes size)",
            ][..],
        ),
        (
            "beam_box.toml",
            "kind = \"beam\"\nshape = \"box\"",
            &["object.shape", "a beam object's shape is \"beam\""][..],
        ),
        (
            "missing_mesh.toml",
            "kind = \"rigid\"\nshape = \"mesh\"\nfile = \"nope.stl\"",
            &["object.file", "nope.stl"][..],
        ),
        (
            "bad_scale.toml",
            "kind = \"rigid\"\nshape = \"mesh\"\nfile = \"x.stl\"\nscale = -1.0",
            &["object.scale", "must be finite and > 0"][..],
        ),
    ] {
        let e = scenario(&d, name, object, good, other).unwrap_err();
        let m = message(&e);
        for n in needles {
            assert!(m.contains(n), "{name}: '{n}' not in: {m}");
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// alpha_max of a loaded scenario along a force direction in W: linear mode or the
/// continuation.
fn alpha(s: &Scenario, force: [f64; 3], linear: bool) -> (f64, ConstraintKind) {
    let g = s.grasp(None).unwrap();
    let pre = preload(&g, &s.squeeze, &s.q_start, &s.settings).unwrap();
    let mut ws = Workspace::new(&g);
    let dir = Direction::force(force);
    let r = if linear {
        alpha_max_linear(&g, &pre, &dir, &s.settings, &mut ws).unwrap()
    } else {
        alpha_max(&g, &pre, &dir, &s.settings, &mut ws).unwrap()
    };
    (r.alpha_max, r.binding.kind)
}

fn mesh_box(file: &str) -> String {
    format!(
        "kind = \"rigid\"\nshape = \"mesh\"\nfile = \"{}\"",
        meshes_dir().join(file).display()
    )
}

/// Two opposed contacts on the box's -x and +x faces at the centre of the faces: a
/// load at the centre, tangential to the faces, is shared equally whatever the pad
/// compliances and leaves the normal forces at N (the moment balance about the axis
/// normal to the load and the contact line), so each contact slips at mu N and
/// alpha_max = 2 mu N. The same for the box primitive and the box mesh
/// (examples/meshes/box.obj, the same 0.10 x 0.06 x 0.04 m box), contacts given by
/// face coordinates, by checked point + normal and by projected points.
#[test]
fn a_rigid_box_held_by_two_opposed_contacts_gives_two_mu_n_as_primitive_and_as_mesh() {
    let d = dir("two_mu_n");
    let expected = 2.0 * MU * SQUEEZE;
    let cases = [
        (
            "primitive",
            BOX.to_string(),
            "face = \"-x\"\nuv = [0.0, 0.0]",
            "face = \"+x\"\nuv = [0.0, 0.0]",
        ),
        (
            "primitive_checked",
            BOX.to_string(),
            "point = [-0.05, 0.0, 0.0]\nnormal = [1.0, 0.0, 0.0]",
            "point = [0.05, 0.0, 0.0]\nnormal = [-1.0, 0.0, 0.0]",
        ),
        (
            "mesh",
            mesh_box("box.obj"),
            "point = [-0.05, 0.0, 0.0]",
            "point = [0.05, 0.0, 0.0]",
        ),
        (
            "mesh_checked",
            mesh_box("box.obj"),
            "point = [-0.05, 0.0, 0.0]\nnormal = [1.0, 0.0, 0.0]",
            "point = [0.05, 0.0, 0.0]\nnormal = [-1.0, 0.0, 0.0]",
        ),
    ];
    let mut continuation = Vec::new();
    for (name, object, left, right) in &cases {
        let s = scenario(&d, &format!("{name}.toml"), object, left, right).unwrap();
        for force in [[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]] {
            let (a, kind) = alpha(&s, force, true);
            assert!(
                (a - expected).abs() <= 1e-9 * expected,
                "{name}, {force:?}: alpha_max {a} vs 2 mu N = {expected}"
            );
            assert_eq!(kind, ConstraintKind::Friction, "{name}, {force:?}");
        }
        continuation.push(alpha(&s, [0.0, 0.0, -1.0], false).0);
    }
    // The mesh grasp and the equal primitive grasp, followed with the geometry
    // updated (not a closed form): the same to 1e-6.
    for (k, a) in continuation.iter().enumerate() {
        assert!(
            (a - continuation[0]).abs() <= 1e-6 * continuation[0],
            "{}: continuation alpha_max {a} vs the primitive's {}",
            cases[k].0,
            continuation[0]
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// The bottle mesh (examples/meshes/bottle.stl, radius 35 mm on its body, smoothed
/// normals) and the cylinder of its body: contacts projected from the same points on
/// opposite sides of the body give the same alpha_max within the facet error. The
/// smoothed normal on a 96-segment body is the cylinder's to 1e-15 at the vertex
/// columns, so the contacts are put on a vertex column (angle 0 and pi).
#[test]
fn a_mesh_grasp_and_the_equal_primitive_grasp_agree_to_1e_6() {
    let d = dir("bottle");
    let bottle = format!(
        "kind = \"rigid\"\nshape = \"mesh\"\nfile = \"{}\"\nposition = [0.0, 0.0, -0.075]",
        meshes_dir().join("bottle.stl").display()
    );
    // The cylinder of the body, with O at the bottle's O (the bottom's centre): the
    // disturbance is a force at O, so the two O must coincide. Its height, 0.30 m
    // centred on O, is the body's extended below the bottom; only the contacts' frames
    // and O enter a rigid grasp.
    let cylinder = "kind = \"rigid\"\nshape = \"cylinder\"\nradius = 0.035\nheight = 0.30\nposition = [0.0, 0.0, -0.075]";
    // Points on the body at z = 0.075 m of O (the body's mid-height, between rings).
    let sb = scenario(
        &d,
        "bottle.toml",
        &bottle,
        "point = [-0.035, 0.0, 0.075]",
        "point = [0.035, 0.0, 0.075]",
    )
    .unwrap();
    let sc = scenario(
        &d,
        "cylinder.toml",
        cylinder,
        "angle = 3.141592653589793\nh = 0.075",
        "angle = 0.0\nh = 0.075",
    )
    .unwrap();
    for i in 0..2 {
        let pb = sb.x_wo * sb.x0_oc[i];
        let pc = sc.x_wo * sc.x0_oc[i];
        assert!(
            // STL stores f32: 0.035 m is kept to 1.5e-10 m.
            (pb.translation.vector - pc.translation.vector).norm() < 1e-9,
            "contact {i}: {:?} vs {:?}",
            pb.translation.vector,
            pc.translation.vector
        );
    }
    for force in [[0.0, 0.0, -1.0], [0.0, 1.0, 0.0]] {
        let (ab, _) = alpha(&sb, force, false);
        let (ac, _) = alpha(&sc, force, false);
        assert!(
            (ab - ac).abs() <= 1e-6 * ac,
            "{force:?}: bottle {ab} vs cylinder {ac}"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}
