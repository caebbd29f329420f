//! First-order rolling contact kinematics (src/object/rolling.rs, docs/model.md 11.4)
//! against closed forms: a sphere rolling on a plane (the contact point moves r theta),
//! two spheres and a sphere on a cylinder (planar circles rolling: the arc is
//! theta R r / (R + r)), and the common normal (the frame's turn relative to the
//! object minus its turn relative to the pad is the relative rotation); the rolled
//! contact frame of the analysis (`rolled_offset`, `relative_rotation`) against the
//! exact rolling of a ball around a cylinder's section (first order: its point error
//! falls as the square of the rotation).

use graspwell::object::rolling::{
    check_curvature, cylinder, plane, relative_rotation, roll, rolled_offset, sphere,
    surface_curvature,
};
use graspwell::shape::{Shape, SurfacePoint};
use nalgebra::Vector3;
use nalgebra::{Matrix2, UnitQuaternion};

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

#[test]
fn the_rolled_frame_is_exact_rolling_to_first_order() {
    // A ball of radius r rolls without sliding around the section of a cylinder of
    // radius big (axis along the surface frame's x, the axis at (0, 0, big) in the
    // frame: z points into the object). Turning the ball by theta about x relative to
    // the cylinder carries its centre around the axis by psi = theta r / (big + r) (the
    // coin around a coin), so the contact point sits at angle psi on the section:
    // (0, +-big sin psi, big (1 - cos psi)), with the inward normal towards the axis.
    let (big, r) = (0.005, 0.008);
    let k = cylinder(big, 0.0);
    let mut errors = Vec::new();
    for theta in [0.02, 0.01, 0.005] {
        let off = rolled_offset(&k, r, &Vector3::new(theta, 0.0, 0.0)).unwrap();
        let psi = theta * r / (big + r);
        let p = off.translation.vector;
        let sign = p.y.signum();
        let exact = Vector3::new(0.0, sign * big * psi.sin(), big * (1.0 - psi.cos()));
        errors.push((p - exact).norm());
        // The arc: r_eff theta with r_eff = big r / (big + r).
        assert!((p.y.abs() - big * r / (big + r) * theta).abs() < 1e-15);
        // The normal turns by exactly psi about the axis (circles: no higher terms).
        let z = off.rotation * Vector3::z();
        let z_exact = UnitQuaternion::from_scaled_axis(Vector3::x() * (sign * psi)) * Vector3::z();
        assert!((z - z_exact).norm() < 1e-15, "{z} {z_exact}");
        // The point lies on the normal line through the axis, to first order.
        let axis_to_p = p - Vector3::new(0.0, 0.0, big);
        assert!(axis_to_p.cross(&z).norm() < 2.0 * big * psi * psi);
    }
    // Second order: halving theta quarters the point's error.
    for w in errors.windows(2) {
        assert!((w[0] / w[1] - 4.0).abs() < 0.05, "{errors:?}");
    }
}

#[test]
fn the_relative_rotation_is_the_pads_turn_in_the_surface_frame() {
    let r_ws = UnitQuaternion::from_euler_angles(0.3, -1.1, 2.0);
    let r_st0 = UnitQuaternion::from_euler_angles(-0.7, 0.2, 0.4);
    for turn in [
        Vector3::new(0.01, -0.02, 0.005),
        Vector3::new(0.0, 0.0, 0.3),
        Vector3::zeros(),
    ] {
        // The pad turned by `turn` about the surface frame's axes since the reference.
        let r_wt = r_ws * UnitQuaternion::from_scaled_axis(turn) * r_st0;
        let theta = relative_rotation(&r_ws, &r_wt, &r_st0);
        assert!((theta - turn).norm() < 1e-14, "{theta} {turn}");
        // Turning the object and the pad together changes nothing.
        let common = UnitQuaternion::from_euler_angles(0.5, 0.1, -0.2);
        let again = relative_rotation(&(common * r_ws), &(common * r_wt), &r_st0);
        assert!((again - turn).norm() < 1e-14);
    }
}

#[test]
fn curvatures_must_be_convex_and_symmetric() {
    assert!(check_curvature(&cylinder(0.01, 0.3)).is_none());
    assert!(check_curvature(&sphere(0.02)).is_none());
    assert!(check_curvature(&plane()).is_none());
    assert!(check_curvature(&(-sphere(0.02))).is_some());
    assert!(check_curvature(&Matrix2::new(1.0, 2.0, 0.0, 1.0)).is_some());
    assert!(check_curvature(&Matrix2::new(f64::NAN, 0.0, 0.0, 1.0)).is_some());
    // A saddle (one positive, one negative curvature) is not convex either.
    assert!(check_curvature(&Matrix2::new(10.0, 0.0, 0.0, -1.0)).is_some());
}
