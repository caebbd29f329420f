//! First-order rolling contact kinematics (src/object/rolling.rs, docs/model.md 11.4)
//! against closed forms: a sphere rolling on a plane (the contact point moves r theta),
//! two spheres and a sphere on a cylinder (planar circles rolling: the arc is
//! theta R r / (R + r)), and the common normal (the frame's turn relative to the
//! object minus its turn relative to the pad is the relative rotation).

use graspwell::object::rolling::{cylinder, plane, roll, sphere, surface_curvature};
use graspwell::shape::{Shape, SurfacePoint};
use nalgebra::Vector3;

const TOL: f64 = 1e-14;

#[test]
fn a_sphere_on_a_plane_moves_the_contact_r_theta() {
    let r = 0.008;
    let th = 0.013;
    // The pad turns about the contact frame's y: the ball rolls along theta x n, n = -z.
    let k = roll(&plane(), &sphere(r), &Vector3::new(0.0, th, 0.0)).unwrap();
    let want = Vector3::new(0.0, th, 0.0).cross(&-Vector3::z()) * r;
    assert!((k.d.x - want.x).abs() < TOL && (k.d.y - want.y).abs() < TOL);
    assert!((k.d.norm() - r * th).abs() < TOL);
    // The plane's normal does not turn; relative to the ball it turns by -theta.
    assert!(k.phi_object.norm() < TOL);
    assert!((k.phi_pad - Vector3::new(0.0, -th, 0.0)).norm() < TOL);
    // Spin about the normal moves nothing.
    let s = roll(&plane(), &sphere(r), &Vector3::new(0.0, 0.0, 0.4)).unwrap();
    assert!(s.d.norm() < TOL && s.phi_object.norm() < TOL);
}

#[test]
fn spheres_and_a_cylinder_roll_like_circles() {
    let (big, r, th) = (0.005, 0.008, 0.0153);
    let arc = th * big * r / (big + r);
    // Sphere on sphere: any tangent axis.
    for axis in [Vector3::x(), Vector3::y(), Vector3::new(0.6, 0.8, 0.0)] {
        let k = roll(&sphere(big), &sphere(r), &(axis * th)).unwrap();
        assert!((k.d.norm() - arc).abs() < TOL);
        // The normal turns relative to the object by r / (R + r) of theta.
        assert!((k.phi_object.norm() - th * r / (big + r)).abs() < TOL);
        assert!((k.phi_object - k.phi_pad - axis * th).norm() < TOL);
    }
    // Sphere on a cylinder along x (the rod): turning about x rolls around the
    // section like the two circles; turning about y rolls along the straight axis like
    // a plane (r theta), and the normal does not turn there.
    let rod = cylinder(big, 0.0);
    let around = roll(&rod, &sphere(r), &Vector3::new(th, 0.0, 0.0)).unwrap();
    assert!(around.d.x.abs() < TOL && (around.d.y.abs() - arc).abs() < TOL);
    assert!((around.phi_object.norm() - th * r / (big + r)).abs() < TOL);
    let along = roll(&rod, &sphere(r), &Vector3::new(0.0, th, 0.0)).unwrap();
    assert!(along.d.y.abs() < TOL && (along.d.x.abs() - r * th).abs() < TOL);
    assert!(along.phi_object.norm() < TOL);
    // The same cylinder turned by 90 degrees in the tangent plane swaps the two.
    let turned = roll(
        &cylinder(big, std::f64::consts::FRAC_PI_2),
        &sphere(r),
        &Vector3::new(0.0, th, 0.0),
    )
    .unwrap();
    assert!((turned.d.x.abs() - arc).abs() < 1e-12);
    // Two flat surfaces: the contact is not determined by the rotation.
    assert!(roll(&plane(), &plane(), &Vector3::x()).is_none());
}

#[test]
fn every_curved_shape_has_its_curvature() {
    let r = 0.02;
    let side = SurfacePoint::Side { angle: 0.4, h: 0.0 };
    for shape in [
        Shape::Cylinder {
            radius: r,
            half_height: 0.05,
        },
        Shape::Capsule {
            radius: r,
            half_height: 0.05,
        },
        Shape::beam(r, 0.3).unwrap(),
    ] {
        assert_eq!(
            surface_curvature(&shape, &side),
            Some(cylinder(r, 0.0)),
            "{shape:?}"
        );
    }
    let ball = SurfacePoint::Sphere {
        azimuth: 0.3,
        elevation: 0.2,
    };
    assert_eq!(
        surface_curvature(&Shape::Sphere { radius: r }, &ball),
        Some(sphere(r))
    );
}
