//! The shape layer (`graspwell::shape`) against independent facts: surface points,
//! normals and projections against closed forms written out here; a primitive's own
//! mesh converging to it; the three mesh readers agreeing; every refusal and repair on
//! hand-made meshes; area-uniform sampling against area fractions; collision against
//! hand-made cases with closed-form distances.

mod common;

use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, FRAC_PI_4, FRAC_PI_6, PI, TAU};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use common::Rng;
use graspwell::Error;
use graspwell::error::Source;
use graspwell::grasp::contact_frame;
use graspwell::shape::*;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

fn meshes_dir() -> PathBuf {
    common::crate_root().join("examples/meshes")
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("graspwell-shape-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn message(e: &Error) -> String {
    e.to_string()
}

fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) -> bool {
    (a - b).norm() <= tol
}

/// A frame is orthonormal, right-handed, its z the given inward normal, its origin the
/// given point.
fn check_frame(x: &Isometry3<f64>, p: &Vector3<f64>, n_in: &Vector3<f64>, what: &str) {
    let r = x.rotation.to_rotation_matrix();
    let m = r.matrix();
    let (ex, ey, ez) = (
        m.column(0).into_owned(),
        m.column(1).into_owned(),
        m.column(2).into_owned(),
    );
    assert!(
        (m.transpose() * m - nalgebra::Matrix3::identity()).norm() < 1e-12,
        "{what}: not orthonormal"
    );
    assert!(
        (m.determinant() - 1.0).abs() < 1e-12,
        "{what}: not right-handed"
    );
    assert!(
        close(&ex.cross(&ey), &ez, 1e-12),
        "{what}: x cross y is not z"
    );
    assert!(
        close(&ez, n_in, 1e-12),
        "{what}: z {ez:?} is not the inward normal {n_in:?}"
    );
    assert!(
        close(&x.translation.vector, p, 1e-12),
        "{what}: origin {:?}, expected {p:?}",
        x.translation.vector
    );
}

fn bx() -> Shape {
    Shape::cuboid([0.1, 0.2, 0.3]).unwrap()
}
fn cyl() -> Shape {
    Shape::cylinder(0.05, 0.1).unwrap()
}
fn sph() -> Shape {
    Shape::sphere(0.04).unwrap()
}
fn cap() -> Shape {
    Shape::capsule(0.02, 0.05).unwrap()
}
fn beam() -> Shape {
    Shape::beam(0.01, 0.5).unwrap()
}

// ---------------------------------------------------------------- surface frames

/// A shape, a surface point on it, and the expected point, inward normal and tangent.
type Case = (Shape, SurfacePoint, [f64; 3], [f64; 3], [f64; 3]);

#[test]
fn surface_frames_match_closed_forms_on_every_primitive() {
    let (s3, h) = (3f64.sqrt() / 2.0, 0.5f64.sqrt());
    // (shape, point, expected p, expected inward n, expected tangent x)
    let cases: Vec<Case> = vec![
        // Box face +y: u along z, v along x.
        (
            bx(),
            SurfacePoint::Face {
                face: BoxFace::PlusY,
                u: 0.05,
                v: -0.04,
            },
            [-0.04, 0.2, 0.05],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
        ),
        // Box face -x: u along z, v along y.
        (
            bx(),
            SurfacePoint::Face {
                face: BoxFace::MinusX,
                u: 0.25,
                v: 0.1,
            },
            [-0.1, 0.1, 0.25],
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
        ),
        // Box face -z: u along y, v along x.
        (
            bx(),
            SurfacePoint::Face {
                face: BoxFace::MinusZ,
                u: -0.15,
                v: 0.05,
            },
            [0.05, -0.15, -0.3],
            [0.0, 0.0, 1.0],
            [0.0, 1.0, 0.0],
        ),
        (
            cyl(),
            SurfacePoint::Side {
                angle: FRAC_PI_3,
                h: 0.02,
            },
            [0.025, 0.05 * s3, 0.02],
            [-0.5, -s3, 0.0],
            [0.0, 0.0, 1.0],
        ),
        (
            cyl(),
            SurfacePoint::Cap {
                end: End::Plus,
                r: 0.03,
                phi: FRAC_PI_4,
            },
            [0.03 * h, 0.03 * h, 0.1],
            [0.0, 0.0, -1.0],
            [h, h, 0.0],
        ),
        (
            cyl(),
            SurfacePoint::Cap {
                end: End::Minus,
                r: 0.0,
                phi: 0.0,
            },
            [0.0, 0.0, -0.1],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
        ),
        (
            sph(),
            SurfacePoint::Sphere {
                azimuth: FRAC_PI_6,
                elevation: FRAC_PI_4,
            },
            [0.04 * h * s3, 0.04 * h * 0.5, 0.04 * h],
            [-h * s3, -h * 0.5, -h],
            [-h * s3, -h * 0.5, h],
        ),
        (
            sph(),
            SurfacePoint::Sphere {
                azimuth: 0.0,
                elevation: 0.0,
            },
            [0.04, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
        ),
        (
            cap(),
            SurfacePoint::Side {
                angle: PI,
                h: -0.05,
            },
            [-0.02, 0.0, -0.05],
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
        ),
        (
            cap(),
            SurfacePoint::Dome {
                end: End::Plus,
                azimuth: 0.0,
                elevation: FRAC_PI_2,
            },
            [0.0, 0.0, 0.07],
            [0.0, 0.0, -1.0],
            [-1.0, 0.0, 0.0],
        ),
        (
            cap(),
            SurfacePoint::Dome {
                end: End::Minus,
                azimuth: FRAC_PI_2,
                elevation: FRAC_PI_6,
            },
            [0.0, 0.02 * s3, -0.06],
            [0.0, -s3, 0.5],
            [0.0, 0.5, s3],
        ),
        (
            beam(),
            SurfacePoint::Side {
                angle: FRAC_PI_4,
                h: 0.1,
            },
            [0.1, 0.01 * h, 0.01 * h],
            [0.0, -h, -h],
            [1.0, 0.0, 0.0],
        ),
        (
            beam(),
            SurfacePoint::Cap {
                end: End::Minus,
                r: 0.005,
                phi: FRAC_PI_2,
            },
            [-0.25, 0.0, 0.005],
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
        ),
    ];
    for (shape, sp, p, n, x) in cases {
        let what = format!("{} at {sp:?}", shape.kind());
        let f = surface_frame(&shape, &sp).unwrap();
        check_frame(&f, &Vector3::from(p), &Vector3::from(n), &what);
        let ex = f.rotation * Vector3::x();
        assert!(
            close(&ex, &Vector3::from(x), 1e-12),
            "{what}: x {ex:?}, expected {x:?}"
        );
        // The inward normal points into the solid: a step along it is inside.
        let inside = Point3::from(Vector3::from(p) + Vector3::from(n) * 1e-4);
        assert!(
            signed_distance(&shape, &inside) < 0.0,
            "{what}: the normal does not point in"
        );
    }
}

#[test]
fn beam_side_angles_reproduce_the_papers_beam_frames_bit_for_bit() {
    // The paper's beam frames (docs/model.md): origin x e_x + r n_out, z = -n_out, x
    // along the axis, built here from the outward normals directly.
    let (r, shape) = (0.01, beam());
    for (side, angle, out) in [
        ("+y", 0.0, Vector3::y()),
        ("+z", FRAC_PI_2, Vector3::z()),
        ("-y", PI, -Vector3::y()),
        ("-z", -FRAC_PI_2, -Vector3::z()),
    ] {
        assert_eq!(beam_side_angle(side), Some(angle));
        assert_eq!(beam_side_name(angle), Some(side));
        for x in [-0.2, 0.0, 0.0371, 0.25] {
            let ours = surface_frame(&shape, &beam_point(x, side).unwrap()).unwrap();
            let paper = contact_frame(
                Point3::from(Vector3::new(x, 0.0, 0.0) + out * r),
                &-out,
                &Vector3::x(),
            );
            assert_eq!(ours, paper, "side {side} at x = {x}");
        }
    }
}

#[test]
fn mesh_surface_points_are_barycentric_combinations_with_facet_normals() {
    let (m, _) = read_mesh(
        &meshes_dir().join("bottle.stl"),
        &MeshOptions {
            normals: NormalMode::Face,
            ..Default::default()
        },
    )
    .unwrap();
    let m = Arc::new(m);
    let shape = Shape::Mesh(m.clone());
    for t in [0usize, 17, 2500, 4991] {
        let [a, b, c] = m.corners(t);
        let bary = [0.2, 0.3, 0.5];
        let p = a.coords * 0.2 + b.coords * 0.3 + c.coords * 0.5;
        let n_out = (b - a).cross(&(c - a)).normalize();
        let f = surface_frame(
            &shape,
            &SurfacePoint::Mesh {
                triangle: t as u32,
                bary,
            },
        )
        .unwrap();
        check_frame(&f, &p, &-n_out, &format!("bottle triangle {t}"));
        // Tangent x: O's x projected on the tangent plane.
        let ex = f.rotation * Vector3::x();
        let want = (Vector3::x() - n_out * n_out.x).normalize();
        assert!(
            close(&ex, &want, 1e-12),
            "triangle {t}: x {ex:?}, expected {want:?}"
        );
    }
}

// ---------------------------------------------------------------- projection

/// Closest point on the box surface and the signed distance, by hand.
fn box_closed_form(h: [f64; 3], q: Vector3<f64>) -> (Vector3<f64>, f64) {
    let inside = (0..3).all(|i| q[i].abs() <= h[i]);
    if inside {
        // Nearest face.
        let (i, d) = (0..3)
            .map(|i| (i, h[i] - q[i].abs()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        let mut p = q;
        p[i] = h[i] * q[i].signum();
        (p, -d)
    } else {
        let p = Vector3::new(
            q.x.clamp(-h[0], h[0]),
            q.y.clamp(-h[1], h[1]),
            q.z.clamp(-h[2], h[2]),
        );
        (p, (q - p).norm())
    }
}

/// Cylinder about z, radius r, half height hh: the closest point and signed distance.
fn cylinder_closed_form(r: f64, hh: f64, q: Vector3<f64>) -> (Vector3<f64>, f64) {
    let rho = q.x.hypot(q.y);
    let radial = if rho > 0.0 {
        Vector3::new(q.x / rho, q.y / rho, 0.0)
    } else {
        Vector3::x()
    };
    let (dr, dz) = (rho - r, q.z.abs() - hh);
    if dr <= 0.0 && dz <= 0.0 {
        if dr > dz {
            (radial * r + Vector3::z() * q.z, dr)
        } else {
            (Vector3::new(q.x, q.y, hh * q.z.signum()), dz)
        }
    } else {
        let p = radial * rho.min(r) + Vector3::z() * q.z.clamp(-hh, hh);
        (p, (q - p).norm())
    }
}

#[test]
fn projection_and_signed_distance_match_closed_forms() {
    let mut rng = Rng::new(9);
    for _ in 0..400 {
        let q = rng.vec3(0.4);
        let qp = Point3::from(q);
        // Box.
        let (p, d) = box_closed_form([0.1, 0.2, 0.3], q);
        let pr = project(&bx(), &qp);
        assert!(
            close(&pr.geometry.p_o.coords, &p, 1e-12),
            "box: {q:?} -> {:?}, expected {p:?}",
            pr.geometry.p_o
        );
        assert!(
            (signed_distance(&bx(), &qp) - d).abs() < 1e-12,
            "box distance at {q:?}"
        );
        // Sphere.
        let pr = project(&sph(), &qp);
        assert!(
            close(&pr.geometry.p_o.coords, &(q * (0.04 / q.norm())), 1e-12),
            "sphere at {q:?}"
        );
        assert!(
            close(&pr.geometry.n_in, &(-q / q.norm()), 1e-12),
            "sphere normal at {q:?}"
        );
        assert!((signed_distance(&sph(), &qp) - (q.norm() - 0.04)).abs() < 1e-12);
        // Cylinder about z.
        let (p, d) = cylinder_closed_form(0.05, 0.1, q);
        let pr = project(&cyl(), &qp);
        assert!(
            close(&pr.geometry.p_o.coords, &p, 1e-12),
            "cylinder: {q:?} -> {:?}, expected {p:?}",
            pr.geometry.p_o
        );
        assert!(
            (signed_distance(&cyl(), &qp) - d).abs() < 1e-12,
            "cylinder distance at {q:?}"
        );
        // Beam: a cylinder about x; the same closed form on permuted coordinates.
        let (p, d) = cylinder_closed_form(0.01, 0.25, Vector3::new(q.y, q.z, q.x));
        let pr = project(&beam(), &qp);
        assert!(
            close(&pr.geometry.p_o.coords, &Vector3::new(p.z, p.x, p.y), 1e-12),
            "beam at {q:?}"
        );
        assert!(
            (signed_distance(&beam(), &qp) - d).abs() < 1e-12,
            "beam distance at {q:?}"
        );
        // Capsule: distance to the segment minus the radius.
        let c = Vector3::new(0.0, 0.0, q.z.clamp(-0.05, 0.05));
        let dist = (q - c).norm();
        let pr = project(&cap(), &qp);
        assert!(
            close(
                &pr.geometry.p_o.coords,
                &(c + (q - c) * (0.02 / dist)),
                1e-12
            ),
            "capsule at {q:?}"
        );
        assert!((signed_distance(&cap(), &qp) - (dist - 0.02)).abs() < 1e-12);
        assert_eq!(pr.inside, dist < 0.02);
    }
}

#[test]
fn projection_of_a_surface_point_returns_its_coordinates() {
    let cases = [
        (
            bx(),
            SurfacePoint::Face {
                face: BoxFace::PlusZ,
                u: 0.03,
                v: -0.07,
            },
        ),
        (
            cyl(),
            SurfacePoint::Side {
                angle: 2.0,
                h: -0.03,
            },
        ),
        (
            cyl(),
            SurfacePoint::Cap {
                end: End::Minus,
                r: 0.02,
                phi: -1.0,
            },
        ),
        (
            sph(),
            SurfacePoint::Sphere {
                azimuth: -2.5,
                elevation: 0.3,
            },
        ),
        (
            cap(),
            SurfacePoint::Dome {
                end: End::Minus,
                azimuth: 1.0,
                elevation: 0.4,
            },
        ),
        (
            beam(),
            SurfacePoint::Side {
                angle: -0.7,
                h: 0.2,
            },
        ),
    ];
    for (shape, sp) in cases {
        let g = surface_geometry(&shape, &sp).unwrap();
        let pr = project(&shape, &(g.p_o + g.n_in * -1e-3));
        let g2 = surface_geometry(&shape, &pr.point).unwrap();
        assert!(
            close(&g.p_o.coords, &g2.p_o.coords, 1e-12),
            "{} {sp:?} -> {:?}",
            shape.kind(),
            pr.point
        );
        assert!((pr.distance - 1e-3).abs() < 1e-12);
    }
}

// ---------------------------------------------------------------- a primitive's own mesh

/// Largest error of closest point (m) and of smoothed and facet normals (rad) of the
/// mesh of `shape` at `res`, over the true surface points `pts` (with true normals).
fn mesh_errors(shape: &Shape, res: usize, pts: &[(Vector3<f64>, Vector3<f64>)]) -> (f64, f64, f64) {
    let smooth = Shape::Mesh(Arc::new(
        to_mesh(shape, res, NormalMode::default()).unwrap(),
    ));
    let face = Shape::Mesh(Arc::new(to_mesh(shape, res, NormalMode::Face).unwrap()));
    let (mut ep, mut es, mut ef) = (0f64, 0f64, 0f64);
    for (p, n) in pts {
        let a = project(&smooth, &Point3::from(*p));
        let b = project(&face, &Point3::from(*p));
        ep = ep.max((a.geometry.p_o.coords - p).norm());
        es = es.max(a.geometry.n_in.angle(n));
        ef = ef.max(b.geometry.n_in.angle(n));
    }
    (ep, es, ef)
}

#[test]
fn a_primitives_own_mesh_converges_to_it_with_smoothed_normals_at_second_order() {
    let mut rng = Rng::new(3);
    // True surface points and inward normals away from the rims (the rims are sharp:
    // creased, not smoothed).
    let cyl_pts: Vec<_> = (0..300)
        .map(|_| {
            let (a, z) = (rng.range(0.0, TAU), rng.range(-0.08, 0.08));
            (
                Vector3::new(0.05 * a.cos(), 0.05 * a.sin(), z),
                -Vector3::new(a.cos(), a.sin(), 0.0),
            )
        })
        .collect();
    let sph_pts: Vec<_> = (0..300)
        .map(|_| {
            let u = rng.unit3();
            (u * 0.04, -u)
        })
        .collect();
    for (shape, pts) in [(cyl(), &cyl_pts), (sph(), &sph_pts)] {
        let e: Vec<(f64, f64, f64)> = [16, 32, 64]
            .iter()
            .map(|&n| mesh_errors(&shape, n, pts))
            .collect();
        for w in e.windows(2) {
            let (p0, s0, f0) = w[0];
            let (p1, s1, f1) = w[1];
            // Closest point and smoothed normal: second order (ratio 1/4 when the
            // resolution doubles; 0.3 allows for the sampled maximum).
            assert!(
                p1 <= 0.3 * p0,
                "{}: point error {p0:.3e} -> {p1:.3e}",
                shape.kind()
            );
            assert!(
                s1 <= 0.3 * s0,
                "{}: smoothed normal error {s0:.3e} -> {s1:.3e}",
                shape.kind()
            );
            // A facet's normal converges at first order only (ratio 1/2).
            assert!(
                f1 >= 0.4 * f0,
                "{}: facet normal error {f0:.3e} -> {f1:.3e}",
                shape.kind()
            );
            assert!(s1 < f1, "{}: smoothing must beat facets", shape.kind());
        }
        eprintln!(
            "{} mesh errors at 16, 32, 64 segments (point m, smoothed rad, facet rad): {:?}",
            shape.kind(),
            e
        );
        // The cylinder's mesh is inscribed: no surface point is farther from it than the
        // sagitta of a segment, R (1 - cos(pi / n)).
        if shape.kind() == "cylinder" {
            for (k, n) in [16.0, 32.0, 64.0].iter().enumerate() {
                let sagitta = 0.05 * (1.0 - (PI / n).cos());
                assert!(
                    e[k].0 <= sagitta * (1.0 + 1e-9),
                    "n = {n}: {} > sagitta {sagitta}",
                    e[k].0
                );
            }
        }
    }
}

#[test]
fn a_box_mesh_keeps_exact_face_normals() {
    let m = Shape::Mesh(Arc::new(to_mesh(&bx(), 4, NormalMode::default()).unwrap()));
    let mut rng = Rng::new(5);
    for _ in 0..300 {
        let face = BoxFace::ALL[(rng.next_u64() % 6) as usize];
        let (iu, iv) = face.uv_axes();
        let h = [0.1, 0.2, 0.3];
        let (u, v) = (rng.range(-h[iu], h[iu]), rng.range(-h[iv], h[iv]));
        let g = surface_geometry(&bx(), &SurfacePoint::Face { face, u, v }).unwrap();
        let pr = project(&m, &g.p_o);
        assert_eq!(
            pr.geometry.n_in,
            -face.outward(),
            "face {} at ({u}, {v})",
            face.name()
        );
        assert!((pr.geometry.p_o - g.p_o).norm() < 1e-15);
    }
}

// ---------------------------------------------------------------- reading meshes

fn ascii_stl(m: &Mesh) -> String {
    let mut s = String::from("solid box\n");
    for t in 0..m.triangles().len() {
        let n = m.face_normal(t);
        s += &format!(
            "facet normal {} {} {}\n outer loop\n",
            n.x as f32, n.y as f32, n.z as f32
        );
        for p in m.corners(t) {
            s += &format!("  vertex {} {} {}\n", p.x as f32, p.y as f32, p.z as f32);
        }
        s += " endloop\nendfacet\n";
    }
    s + "endsolid box\n"
}

fn binary_stl(m: &Mesh) -> Vec<u8> {
    let tris: Vec<stl_io::Triangle> = (0..m.triangles().len())
        .map(|t| {
            let n = m.face_normal(t);
            stl_io::Triangle {
                normal: stl_io::Normal::new([n.x as f32, n.y as f32, n.z as f32]),
                vertices: m
                    .corners(t)
                    .map(|p| stl_io::Vertex::new([p.x as f32, p.y as f32, p.z as f32])),
            }
        })
        .collect();
    let mut out = Vec::new();
    stl_io::write_stl(&mut out, tris.iter()).unwrap();
    out
}

/// The triangles of a mesh as sorted lists of corner coordinates (f32, as in files).
fn triangle_set(m: &Mesh) -> Vec<[[u32; 3]; 3]> {
    let mut v: Vec<[[u32; 3]; 3]> = (0..m.triangles().len())
        .map(|t| {
            let mut c = m
                .corners(t)
                .map(|p| [p.x as f32, p.y as f32, p.z as f32].map(f32::to_bits));
            // Rotate so that the smallest corner comes first (keeps the orientation).
            let k = (0..3).min_by_key(|&i| c[i]).unwrap();
            c.rotate_left(k);
            c
        })
        .collect();
    v.sort();
    v
}

#[test]
fn stl_binary_stl_ascii_and_obj_read_the_same_mesh() {
    let obj = meshes_dir().join("box.obj");
    let (from_obj, repairs) = read_mesh(&obj, &MeshOptions::default()).unwrap();
    assert!(repairs.is_empty(), "{repairs:?}");
    assert_eq!(from_obj.triangles().len(), 108);
    assert!(
        (from_obj.volume() - 0.1 * 0.06 * 0.04).abs() < 1e-12,
        "volume {}",
        from_obj.volume()
    );
    let (a, b) = (tmp("box_ascii.stl"), tmp("box_binary.STL"));
    std::fs::write(&a, ascii_stl(&from_obj)).unwrap();
    std::fs::write(&b, binary_stl(&from_obj)).unwrap();
    let (from_ascii, r1) = read_mesh(&a, &MeshOptions::default()).unwrap();
    let (from_binary, r2) = read_mesh(&b, &MeshOptions::default()).unwrap();
    assert!(r1.is_empty() && r2.is_empty());
    for m in [&from_ascii, &from_binary] {
        assert_eq!(
            m.vertices().len(),
            from_obj.vertices().len(),
            "welded vertices"
        );
        assert_eq!(triangle_set(m), triangle_set(&from_obj));
        assert!((m.volume() - 0.1 * 0.06 * 0.04).abs() < 1e-9);
        assert!((m.surface_area() - 2.0 * (0.1 * 0.06 + 0.1 * 0.04 + 0.06 * 0.04)).abs() < 1e-9);
    }
}

#[test]
fn the_committed_bottle_is_closed_outward_and_has_the_stated_profile() {
    let (m, repairs) =
        read_mesh(&meshes_dir().join("bottle.stl"), &MeshOptions::default()).unwrap();
    assert!(repairs.is_empty(), "{repairs:?}");
    assert_eq!(m.triangles().len(), 4992);
    // Volume of the stated profile revolved with 96 segments: each section is a regular
    // 96-gon of the profile's radius, area (n/2) r^2 sin(2 pi/n); frusta between rings.
    let mut prof: Vec<(f64, f64)> = (0..6).map(|i| (0.035, 0.15 * i as f64 / 5.0)).collect();
    for i in 1..16 {
        let s = i as f64 / 16.0;
        prof.push((
            0.013 + 0.022 * 0.5 * (1.0 + (PI * s).cos()),
            0.15 + 0.04 * s,
        ));
    }
    prof.extend((0..5).map(|i| (0.013, 0.19 + 0.03 * i as f64 / 4.0)));
    let n = 96.0;
    let k = 0.5 * n * (TAU / n).sin();
    let v: f64 = prof
        .windows(2)
        .map(|w| {
            let ((r0, z0), (r1, z1)) = (w[0], w[1]);
            k * (z1 - z0) * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0
        })
        .sum();
    assert!(
        (m.volume() - v).abs() < 1e-6 * v,
        "volume {} vs {v}",
        m.volume()
    );
}

#[test]
fn scale_factors_scale_the_mesh() {
    let obj = meshes_dir().join("box.obj");
    let (m, _) = read_mesh(&obj, &MeshOptions::scaled(1000.0)).unwrap();
    assert!((m.volume() - 0.1 * 0.06 * 0.04 * 1e9).abs() < 1e-3);
    assert!((m.size() - 50.0).abs() < 1e-9);
    let (m, _) = read_mesh(
        &obj,
        &MeshOptions {
            scale: [2.0, 1.0, 0.5],
            ..Default::default()
        },
    )
    .unwrap();
    assert!((m.volume() - 0.1 * 0.06 * 0.04).abs() < 1e-12);
    let max_x = m.vertices().iter().map(|p| p.x).fold(f64::MIN, f64::max);
    assert!((max_x - 0.1).abs() < 1e-15);
    let e = read_mesh(&obj, &MeshOptions::scaled(0.0)).unwrap_err();
    assert!(
        message(&e).contains("scale") && message(&e).contains("positive"),
        "{e}"
    );
}

// ---------------------------------------------------------------- refusals

fn assert_refused(r: graspwell::Result<impl std::fmt::Debug>, needles: &[&str]) {
    let e = r.expect_err("must be refused");
    let m = message(&e);
    for n in needles {
        assert!(m.contains(n), "'{m}' should mention '{n}'");
    }
    assert_eq!(e.exit_code(), 2, "{m}");
}

#[test]
fn mesh_files_missing_empty_not_a_mesh_unknown_or_too_large_are_refused() {
    let missing = tmp("no_such_mesh.stl");
    let e = read_mesh(&missing, &MeshOptions::default()).unwrap_err();
    assert!(
        matches!(e, Error::Io { .. }) && message(&e).contains("no_such_mesh.stl"),
        "{e}"
    );

    let empty = tmp("empty.stl");
    std::fs::write(&empty, b"").unwrap();
    assert_refused(
        read_mesh(&empty, &MeshOptions::default()),
        &["empty.stl", "empty"],
    );

    let text = tmp("text.stl");
    std::fs::write(&text, b"this is a shopping list, not a mesh\n").unwrap();
    assert_refused(
        read_mesh(&text, &MeshOptions::default()),
        &["text.stl", "not a readable STL"],
    );

    let obj = tmp("text.obj");
    std::fs::write(&obj, b"this is a shopping list, not a mesh\n").unwrap();
    assert_refused(
        read_mesh(&obj, &MeshOptions::default()),
        &["text.obj", "no triangles"],
    );

    let ply = tmp("mesh.ply");
    std::fs::write(&ply, b"ply\n").unwrap();
    assert_refused(
        read_mesh(&ply, &MeshOptions::default()),
        &["mesh.ply", "unknown mesh format"],
    );

    // One byte over the cap (a sparse file: nothing is written).
    let big = tmp("big.stl");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(MAX_MESH_FILE_BYTES + 1).unwrap();
    drop(f);
    assert_refused(
        read_mesh(&big, &MeshOptions::default()),
        &["big.stl", "64 MiB"],
    );
    std::fs::remove_file(&big).unwrap();

    // Too many triangles (checked before any work on them).
    let tris = vec![[0u32, 1, 2]; MAX_MESH_TRIANGLES + 1];
    assert_refused(
        Mesh::from_triangles(
            vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            tris,
            &MeshOptions::default(),
            &Source::Api,
        ),
        &["1000001 triangles", "1000000"],
    );
}

/// A tetrahedron, outward: vertices and triangles.
fn tetra(offset: [f64; 3]) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let o = offset;
    let v = vec![
        o,
        [o[0] + 1.0, o[1], o[2]],
        [o[0], o[1] + 1.0, o[2]],
        [o[0], o[1], o[2] + 1.0],
    ];
    (v, vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
}

fn from_tris(v: Vec<[f64; 3]>, t: Vec<[u32; 3]>) -> graspwell::Result<(Mesh, Vec<Repair>)> {
    Mesh::from_triangles(
        v,
        t,
        &MeshOptions::default(),
        &Source::File("hand_made.stl".into()),
    )
}

#[test]
fn holes_and_non_manifold_edges_are_refused_with_the_edge_named() {
    let (v, mut t) = tetra([0.0; 3]);
    assert!(from_tris(v.clone(), t.clone()).unwrap().1.is_empty());
    t.pop();
    assert_refused(
        from_tris(v, t),
        &["hand_made.stl", "hole", "belongs to triangle"],
    );

    // Two tetrahedra sharing the edge from (0,0,0) to (0,0,1): four triangles on it.
    let (mut v, mut t) = tetra([0.0; 3]);
    let (v2, t2) = tetra([0.0; 3]);
    // Mirror the second through the plane x = 0 and y = 0 (a half turn about z), so it
    // shares only the z edge; a half turn keeps it outward.
    v.extend(v2.iter().map(|p| [-p[0], -p[1], p[2]]));
    t.extend(t2.iter().map(|tr| tr.map(|i| i + 4)));
    assert_refused(
        from_tris(v, t),
        &[
            "non-manifold edge",
            "(0.000000, 0.000000, 0.000000)",
            "(0.000000, 0.000000, 1.000000)",
            "4 triangles",
        ],
    );
}

#[test]
fn flipped_inside_out_and_degenerate_triangles_are_repaired_and_reported() {
    let good = to_mesh(&bx(), 3, NormalMode::Face).unwrap();
    let v: Vec<[f64; 3]> = good.vertices().iter().map(|p| [p.x, p.y, p.z]).collect();
    let t = good.triangles().to_vec();

    // One triangle flipped.
    let mut one = t.clone();
    one[7].swap(1, 2);
    let (m, r) = from_tris(v.clone(), one).unwrap();
    assert_eq!(
        r,
        vec![Repair::OrientationFixed {
            component: 0,
            flipped: 1,
            first: 7
        }]
    );
    assert_eq!(m.triangles(), good.triangles());
    assert!(r[0].to_string().contains("orientation fixed"));

    // Every triangle flipped: inside out.
    let all: Vec<[u32; 3]> = t.iter().map(|&[a, b, c]| [a, c, b]).collect();
    let (m, r) = from_tris(v.clone(), all).unwrap();
    assert_eq!(
        r,
        vec![Repair::InsideOut {
            component: 0,
            triangles: t.len()
        }]
    );
    assert_eq!(m.triangles(), good.triangles());
    assert!((m.volume() - 0.2 * 0.4 * 0.6).abs() < 1e-12);

    // The first triangle flipped and the rest inside out: the same result.
    let mut most: Vec<[u32; 3]> = t.iter().map(|&[a, b, c]| [a, c, b]).collect();
    most[0] = t[0];
    let (m, r) = from_tris(v.clone(), most).unwrap();
    assert_eq!(
        r,
        vec![Repair::OrientationFixed {
            component: 0,
            flipped: t.len() - 1,
            first: 1
        }]
    );
    assert_eq!(m.triangles(), good.triangles());

    // Degenerate triangles: a repeated vertex, and three equal vertices (duplicated
    // coordinates welded) inserted at 5 and 9.
    let mut v2 = v.clone();
    v2.push(v[0]);
    let mut deg = t.clone();
    deg.insert(5, [0, 0, 3]);
    deg.insert(9, [0, v2.len() as u32 - 1, 0]);
    let (m, r) = from_tris(v2, deg).unwrap();
    assert_eq!(r, vec![Repair::DegenerateRemoved { count: 2, first: 5 }]);
    assert_eq!(m.triangles(), good.triangles());
}

#[test]
fn zero_negative_and_non_finite_sizes_are_refused() {
    assert_refused(
        Shape::cuboid([0.1, 0.0, 0.1]),
        &["box.half_extents[1]", "positive"],
    );
    assert_refused(Shape::cylinder(-0.01, 0.1), &["cylinder.radius"]);
    assert_refused(Shape::cylinder(0.01, f64::NAN), &["cylinder.half_height"]);
    assert_refused(Shape::sphere(f64::INFINITY), &["sphere.radius"]);
    assert_refused(Shape::capsule(0.01, 0.0), &["capsule.half_height"]);
    assert_refused(Shape::beam(0.01, -1.0), &["beam.length"]);
    assert_refused(to_mesh(&bx(), 2, NormalMode::Face), &["resolution"]);
}

#[test]
fn coordinates_outside_the_surface_or_of_another_shape_are_refused() {
    assert_refused(
        surface_frame(
            &bx(),
            &SurfacePoint::Face {
                face: BoxFace::PlusY,
                u: 0.31,
                v: 0.0,
            },
        ),
        &["u = 0.31", "[-0.3, 0.3]"],
    );
    assert_refused(
        surface_frame(
            &bx(),
            &SurfacePoint::Face {
                face: BoxFace::PlusY,
                u: 0.0,
                v: f64::NAN,
            },
        ),
        &["v = NaN"],
    );
    assert_refused(
        surface_frame(
            &cyl(),
            &SurfacePoint::Side {
                angle: 0.0,
                h: 0.11,
            },
        ),
        &["h = 0.11"],
    );
    assert_refused(
        surface_frame(
            &cyl(),
            &SurfacePoint::Cap {
                end: End::Plus,
                r: 0.051,
                phi: 0.0,
            },
        ),
        &["r = 0.051"],
    );
    assert_refused(
        surface_frame(
            &sph(),
            &SurfacePoint::Sphere {
                azimuth: 0.0,
                elevation: 1.6,
            },
        ),
        &["elevation"],
    );
    assert_refused(
        surface_frame(
            &cap(),
            &SurfacePoint::Dome {
                end: End::Plus,
                azimuth: 0.0,
                elevation: -0.1,
            },
        ),
        &["elevation"],
    );
    assert_refused(
        surface_frame(
            &cap(),
            &SurfacePoint::Cap {
                end: End::Plus,
                r: 0.0,
                phi: 0.0,
            },
        ),
        &["cap coordinates", "capsule"],
    );
    assert_refused(
        surface_frame(
            &beam(),
            &SurfacePoint::Side {
                angle: 0.0,
                h: 0.26,
            },
        ),
        &["x = 0.26"],
    );
    assert_refused(
        surface_frame(
            &sph(),
            &SurfacePoint::Face {
                face: BoxFace::PlusX,
                u: 0.0,
                v: 0.0,
            },
        ),
        &["box face", "sphere"],
    );
    let m = Shape::Mesh(Arc::new(to_mesh(&bx(), 3, NormalMode::Face).unwrap()));
    assert_refused(
        surface_frame(
            &m,
            &SurfacePoint::Mesh {
                triangle: 108,
                bary: [1.0, 0.0, 0.0],
            },
        ),
        &["triangle 108", "108"],
    );
    assert_refused(
        surface_frame(
            &m,
            &SurfacePoint::Mesh {
                triangle: 3,
                bary: [1.2, -0.2, 0.0],
            },
        ),
        &["barycentric"],
    );
}

#[test]
fn user_given_points_and_normals_are_checked_against_the_surface() {
    let tol = SurfaceTolerance::default();
    let src = Source::File("scene.toml".into());
    // On an edge of the box, the normal picks the face.
    let p = Point3::new(0.1, 0.2, 0.0);
    let a = on_surface(&bx(), &p, &-Vector3::x(), &tol, &src, "contact[0]").unwrap();
    assert!(
        matches!(
            a,
            SurfacePoint::Face {
                face: BoxFace::PlusX,
                ..
            }
        ),
        "{a:?}"
    );
    let b = on_surface(&bx(), &p, &-Vector3::y(), &tol, &src, "contact[0]").unwrap();
    assert!(
        matches!(
            b,
            SurfacePoint::Face {
                face: BoxFace::PlusY,
                ..
            }
        ),
        "{b:?}"
    );
    // A cylinder rim: side or cap by the normal.
    let rim = Point3::new(0.05, 0.0, 0.1);
    assert!(matches!(
        on_surface(&cyl(), &rim, &-Vector3::z(), &tol, &src, "c").unwrap(),
        SurfacePoint::Cap { end: End::Plus, .. }
    ));
    assert!(matches!(
        on_surface(&cyl(), &rim, &-Vector3::x(), &tol, &src, "c").unwrap(),
        SurfacePoint::Side { .. }
    ));
    // Within the tolerance, with a normal of any length.
    on_surface(
        &sph(),
        &Point3::new(0.0, 0.0, 0.04 + 5e-7),
        &Vector3::new(0.0, 0.0, -3.0),
        &tol,
        &src,
        "c",
    )
    .unwrap();
    // Off the surface, or a wrong normal.
    assert_refused(
        on_surface(
            &sph(),
            &Point3::new(0.0, 0.0, 0.0401),
            &-Vector3::z(),
            &tol,
            &src,
            "contact[2]",
        ),
        &[
            "scene.toml",
            "contact[2]",
            "1.000e-4 m from the sphere's surface",
        ],
    );
    assert_refused(
        on_surface(
            &sph(),
            &Point3::new(0.0, 0.0, 0.04),
            &Vector3::new(0.01, 0.0, -1.0),
            &tol,
            &src,
            "contact[2]",
        ),
        &["contact[2]", "inward normal", "rad from the surface's"],
    );
    assert_refused(
        on_surface(
            &sph(),
            &Point3::new(0.0, 0.0, 0.04),
            &Vector3::zeros(),
            &tol,
            &src,
            "contact[2]",
        ),
        &["non-zero"],
    );
}

#[test]
fn ray_casts_hit_where_closed_forms_say() {
    let (t, sp) = ray_cast(&sph(), &Point3::new(-1.0, 0.0, 0.0), &Vector3::x(), 10.0).unwrap();
    assert!((t - 0.96).abs() < 1e-12);
    let g = surface_geometry(&sph(), &sp).unwrap();
    assert!(close(&g.p_o.coords, &Vector3::new(-0.04, 0.0, 0.0), 1e-12));
    // From above onto the cylinder's top cap.
    let (t, sp) = ray_cast(
        &cyl(),
        &Point3::new(0.01, 0.02, 1.0),
        &(-Vector3::z() * 2.0),
        10.0,
    )
    .unwrap();
    assert!((t - 0.45).abs() < 1e-12, "t = {t}");
    assert!(
        matches!(sp, SurfacePoint::Cap { end: End::Plus, .. }),
        "{sp:?}"
    );
    // Along the beam's y axis onto its side.
    let (t, sp) = ray_cast(&beam(), &Point3::new(0.1, 1.0, 0.0), &-Vector3::y(), 10.0).unwrap();
    assert!((t - 0.99).abs() < 1e-12);
    assert!(
        matches!(sp, SurfacePoint::Side { angle, h } if angle.abs() < 1e-12 && (h - 0.1).abs() < 1e-12),
        "{sp:?}"
    );
    // From inside a box: the exit point.
    let (t, sp) = ray_cast(&bx(), &Point3::origin(), &Vector3::z(), 10.0).unwrap();
    assert!(
        (t - 0.3).abs() < 1e-12
            && matches!(
                sp,
                SurfacePoint::Face {
                    face: BoxFace::PlusZ,
                    ..
                }
            )
    );
    // A miss, and a hit beyond max_t.
    assert!(ray_cast(&sph(), &Point3::new(-1.0, 0.5, 0.0), &Vector3::x(), 10.0).is_none());
    assert!(ray_cast(&sph(), &Point3::new(-1.0, 0.0, 0.0), &Vector3::x(), 0.5).is_none());
    // A mesh: onto the bottle's body from the side, at a vertex line (angle 0).
    let bottle = Shape::Mesh(Arc::new(
        read_mesh(&meshes_dir().join("bottle.stl"), &MeshOptions::default())
            .unwrap()
            .0,
    ));
    let (t, _) = ray_cast(&bottle, &Point3::new(1.0, 0.0, 0.07), &-Vector3::x(), 10.0).unwrap();
    assert!((t - (1.0 - 0.035)).abs() < 1e-7, "t = {t}");
}

// ---------------------------------------------------------------- regions

/// Halton point `i` in bases 2 and 3 (the planner's kind of sequence).
fn halton(i: u64) -> [f64; 2] {
    let radical = |mut i: u64, b: u64| {
        let (mut f, mut r) = (1.0, 0.0);
        while i > 0 {
            f /= b as f64;
            r += f * (i % b) as f64;
            i /= b;
        }
        r
    };
    [radical(i, 2), radical(i, 3)]
}

/// Fraction of `n` samples of `region` on `shape` for which `pred` holds, compared
/// with `p` within 4 binomial standard deviations.
fn check_fraction(
    shape: &Shape,
    region: &Region,
    pred: impl Fn(&SurfacePoint, &SurfaceGeometry) -> bool,
    p: f64,
    what: &str,
) {
    let prep = PreparedRegion::new(shape, region, &Source::Api, "region").unwrap();
    let n = 4000;
    let mut hits = 0;
    for i in 1..=n {
        let sp = prep.sample(shape, halton(i));
        let g = surface_geometry(shape, &sp)
            .unwrap_or_else(|e| panic!("{what}: sample {sp:?} off the surface: {e}"));
        assert_eq!(
            sp,
            prep.sample(shape, halton(i)),
            "{what}: sampling is not deterministic"
        );
        if pred(&sp, &g) {
            hits += 1;
        }
    }
    let f = hits as f64 / n as f64;
    let sigma = (p * (1.0 - p) / n as f64).sqrt();
    assert!(
        (f - p).abs() <= 4.0 * sigma,
        "{what}: fraction {f}, expected {p} (sigma {sigma:.2e})"
    );
}

#[test]
fn region_samples_are_area_uniform() {
    // Box: all of +z (0.2 x 0.4) and half of +x (u = y in [0, 0.2], v = z in [-0.3, 0.3]).
    let region = Region {
        patches: vec![
            Patch::Face {
                face: BoxFace::PlusZ,
                u: [-0.1, 0.1],
                v: [-0.2, 0.2],
            },
            Patch::Face {
                face: BoxFace::PlusX,
                u: [0.0, 0.2],
                v: [-0.3, 0.3],
            },
        ],
    };
    let (a1, a2) = (0.2 * 0.4, 0.2 * 0.6);
    check_fraction(
        &bx(),
        &region,
        |sp, _| {
            matches!(
                sp,
                SurfacePoint::Face {
                    face: BoxFace::PlusX,
                    ..
                }
            )
        },
        a2 / (a1 + a2),
        "box faces",
    );
    check_fraction(
        &bx(),
        &region,
        |_, g| g.p_o.x > 0.05 && g.p_o.z > 0.29,
        0.05 * 0.4 / (a1 + a2),
        "box sub-rectangle",
    );

    // Cylinder: the whole side and the top cap; a sub-disc of the cap.
    let (r, hh) = (0.05, 0.1);
    let region = Region {
        patches: vec![
            Patch::Side {
                angle: [0.0, TAU],
                h: [-hh, hh],
            },
            Patch::Cap {
                end: End::Plus,
                r: [0.0, r],
                phi: [0.0, TAU],
            },
        ],
    };
    let (side, disc) = (TAU * r * 2.0 * hh, PI * r * r);
    check_fraction(
        &cyl(),
        &region,
        |sp, _| matches!(sp, SurfacePoint::Cap { .. }),
        disc / (side + disc),
        "cylinder cap",
    );
    check_fraction(
        &cyl(),
        &region,
        |_, g| g.p_o.z > 0.099_999 && g.p_o.coords.xy().norm() < 0.5 * r,
        0.25 * disc / (side + disc),
        "inner disc",
    );
    check_fraction(
        &cyl(),
        &region,
        |_, g| g.p_o.z < 0.0 && g.p_o.y > 0.0,
        0.25 * side / (side + disc),
        "side quarter",
    );

    // Sphere: a cone of 60 degrees about a tilted axis; the inner cone of 30 degrees.
    let axis = Vector3::new(1.0, -2.0, 0.5).normalize();
    let region = Region {
        patches: vec![Patch::Cone {
            axis: [1.0, -2.0, 0.5],
            half_angle: FRAC_PI_3,
        }],
    };
    let p = (1.0 - FRAC_PI_6.cos()) / (1.0 - FRAC_PI_3.cos());
    check_fraction(
        &sph(),
        &region,
        |_, g| (-g.n_in).angle(&axis) < FRAC_PI_6,
        p,
        "sphere inner cone",
    );

    // Capsule: a dome's band and a side band.
    let region = Region {
        patches: vec![
            Patch::Dome {
                end: End::Minus,
                elevation: [0.0, FRAC_PI_2],
                azimuth: [0.0, TAU],
            },
            Patch::Side {
                angle: [0.0, PI],
                h: [-0.05, 0.05],
            },
        ],
    };
    let (dome, band) = (TAU * 0.02 * 0.02, PI * 0.02 * 0.1);
    // Within the dome, the part above elevation 30 degrees: area 2 pi r^2 (1 - sin 30).
    check_fraction(
        &cap(),
        &region,
        |_, g| g.p_o.z < -0.05 - 0.02 * 0.5,
        0.5 * dome / (dome + band),
        "capsule polar cap",
    );

    // Mesh: a box mesh (grid lines at z = 0) and the region z >= 0: the top face and
    // the upper halves of the four sides.
    let m = Shape::Mesh(Arc::new(to_mesh(&bx(), 4, NormalMode::Face).unwrap()));
    let region = Region {
        patches: vec![Patch::WithinBox {
            min: [-1.0, -1.0, 0.0],
            max: [1.0, 1.0, 1.0],
        }],
    };
    let prep = PreparedRegion::new(&m, &region, &Source::Api, "region").unwrap();
    let top = 0.2 * 0.4;
    let sides = 0.3 * 2.0 * (0.2 + 0.4);
    assert!(
        (prep.area() - (top + sides)).abs() < 1e-12,
        "area {}",
        prep.area()
    );
    assert_eq!(prep.missed_area(), 0.0);
    check_fraction(
        &m,
        &region,
        |_, g| g.p_o.z > 0.3 - 1e-12,
        top / (top + sides),
        "box mesh top",
    );

    // Mesh region crossing triangles: a ball on the bottle; every sample inside it and
    // the area kept plus the area missed within the triangles it meets.
    let bottle = Shape::Mesh(Arc::new(
        read_mesh(&meshes_dir().join("bottle.stl"), &MeshOptions::default())
            .unwrap()
            .0,
    ));
    let c = Vector3::new(0.035, 0.0, 0.08);
    let region = Region {
        patches: vec![Patch::WithinBall {
            centre: [c.x, c.y, c.z],
            radius: 0.02,
        }],
    };
    let prep = PreparedRegion::new(&bottle, &region, &Source::Api, "region").unwrap();
    for i in 1..=500 {
        let g = surface_geometry(&bottle, &prep.sample(&bottle, halton(i))).unwrap();
        assert!((g.p_o.coords - c).norm() <= 0.02 + 1e-15);
    }
    // The body is a 96-gon prism there; the patch is close to a disc of radius 0.02.
    let disc = PI * 0.02 * 0.02;
    assert!(
        prep.area() < disc * 1.001 && prep.area() + prep.missed_area() > 0.97 * disc,
        "area {} missed {}",
        prep.area(),
        prep.missed_area()
    );
}

#[test]
fn empty_or_mismatched_regions_are_refused() {
    let src = Source::File("scene.toml".into());
    let prep = |s: &Shape, p: Patch| {
        PreparedRegion::new(
            s,
            &Region { patches: vec![p] },
            &src,
            "search.contact[0].region",
        )
    };
    assert_refused(
        prep(
            &bx(),
            Patch::Face {
                face: BoxFace::PlusX,
                u: [0.1, 0.1],
                v: [0.0, 0.1],
            },
        ),
        &["scene.toml", "search.contact[0].region[0]", "no surface"],
    );
    assert_refused(
        prep(
            &bx(),
            Patch::Face {
                face: BoxFace::PlusX,
                u: [0.0, 0.3],
                v: [0.0, 0.1],
            },
        ),
        &["u range", "outside"],
    );
    assert_refused(
        prep(
            &bx(),
            Patch::Face {
                face: BoxFace::PlusX,
                u: [0.1, 0.0],
                v: [0.0, 0.1],
            },
        ),
        &["min <= max"],
    );
    assert_refused(
        prep(
            &cyl(),
            Patch::Side {
                angle: [0.0, 7.0],
                h: [0.0, 0.1],
            },
        ),
        &["angle range"],
    );
    assert_refused(
        prep(
            &sph(),
            Patch::Cone {
                axis: [0.0, 0.0, 1.0],
                half_angle: 0.0,
            },
        ),
        &["half angle"],
    );
    assert_refused(
        prep(
            &sph(),
            Patch::Cone {
                axis: [0.0, 0.0, 0.0],
                half_angle: 0.5,
            },
        ),
        &["axis"],
    );
    assert_refused(
        prep(
            &sph(),
            Patch::Side {
                angle: [0.0, 1.0],
                h: [0.0, 0.01],
            },
        ),
        &["does not apply to a sphere"],
    );
    let m = Shape::Mesh(Arc::new(to_mesh(&bx(), 3, NormalMode::Face).unwrap()));
    assert_refused(
        prep(
            &m,
            Patch::WithinBox {
                min: [1.0, 1.0, 1.0],
                max: [2.0, 2.0, 2.0],
            },
        ),
        &["no surface of the mesh"],
    );
    assert_refused(
        prep(
            &m,
            Patch::WithinBall {
                centre: [0.0; 3],
                radius: 0.05,
            },
        ),
        &["no surface of the mesh"],
    );
    assert_refused(
        PreparedRegion::new(&bx(), &Region { patches: vec![] }, &src, "r"),
        &["no patches"],
    );
}

// ---------------------------------------------------------------- collision

fn at(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::translation(x, y, z)
}

#[test]
fn collisions_and_distances_match_hand_made_cases() {
    // A thin box (a link) through a cylinder, then beside it.
    let link = Shape::cuboid([0.3, 0.01, 0.01]).unwrap();
    assert!(intersects(&link, &at(0.0, 0.0, 0.0), &cyl(), &at(0.0, 0.0, 0.0)).unwrap());
    assert_eq!(
        distance(&link, &at(0.0, 0.0, 0.0), &cyl(), &at(0.0, 0.0, 0.0)).unwrap(),
        0.0
    );
    assert!(!intersects(&link, &at(0.0, 0.07, 0.0), &cyl(), &at(0.0, 0.0, 0.0)).unwrap());
    // parry measures a cylinder's distance by GJK: converged to about 1e-10 m.
    let d = distance(&link, &at(0.0, 0.07, 0.0), &cyl(), &at(0.0, 0.0, 0.0)).unwrap();
    assert!((d - 0.01).abs() < 1e-9, "d = {d}");
    // Above the cylinder's cap along its axis: the cylinder's axis is z of O.
    let d = distance(&link, &at(0.0, 0.0, 0.13), &cyl(), &at(0.0, 0.0, 0.0)).unwrap();
    assert!((d - 0.02).abs() < 1e-9, "d = {d}");

    // Two spheres just touching and just apart.
    let (a, b) = (Shape::sphere(0.03).unwrap(), Shape::sphere(0.02).unwrap());
    assert!(intersects(&a, &at(0.0, 0.0, 0.0), &b, &at(0.05, 0.0, 0.0)).unwrap());
    assert!(!intersects(&a, &at(0.0, 0.0, 0.0), &b, &at(0.0, 0.0501, 0.0)).unwrap());
    let d = distance(&a, &at(0.0, 0.0, 0.0), &b, &at(0.0, 0.0501, 0.0)).unwrap();
    assert!((d - 1e-4).abs() < 1e-12, "d = {d}");

    // The beam's axis is x of O: a ball beside it along z; then the beam turned a
    // quarter about z (its axis along y), the ball off its axis by (0.2, 0.03).
    let ball = Shape::sphere(0.005).unwrap();
    let d = distance(&beam(), &at(0.0, 0.0, 0.0), &ball, &at(0.2, 0.0, 0.03)).unwrap();
    assert!((d - 0.015).abs() < 1e-9, "d = {d}");
    let turned = Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), FRAC_PI_2),
    );
    let d = distance(&beam(), &turned, &ball, &at(0.2, 0.0, 0.03)).unwrap();
    let want = 0.2f64.hypot(0.03) - 0.01 - 0.005;
    assert!((d - want).abs() < 1e-9, "d = {d}, expected {want}");

    // A capsule and a box: the capsule's axis is z (GJK again, to about 1e-8 m).
    let d = distance(&cap(), &at(0.0, 0.0, 0.0), &link, &at(0.0, 0.0, 0.2)).unwrap();
    assert!((d - (0.2 - 0.01 - 0.07)).abs() < 1e-8, "d = {d}");

    // The bottle mesh: a link through the neck, one wholly inside the body (a mesh is a
    // surface to parry; containment is tested too), one beside the body.
    let bottle = Shape::Mesh(Arc::new(
        read_mesh(&meshes_dir().join("bottle.stl"), &MeshOptions::default())
            .unwrap()
            .0,
    ));
    assert!(intersects(&link, &at(0.0, 0.0, 0.2), &bottle, &at(0.0, 0.0, 0.0)).unwrap());
    let small = Shape::cuboid([0.01, 0.01, 0.01]).unwrap();
    assert!(intersects(&small, &at(0.0, 0.0, 0.07), &bottle, &at(0.0, 0.0, 0.0)).unwrap());
    assert_eq!(
        distance(&bottle, &at(0.0, 0.0, 0.0), &small, &at(0.0, 0.0, 0.07)).unwrap(),
        0.0
    );
    assert!(!intersects(&ball, &at(0.1, 0.0, 0.07), &bottle, &at(0.0, 0.0, 0.0)).unwrap());
    let d = distance(&ball, &at(0.1, 0.0, 0.07), &bottle, &at(0.0, 0.0, 0.0)).unwrap();
    assert!((d - (0.1 - 0.035 - 0.005)).abs() < 1e-7, "d = {d}");
    // The same with the bottle moved: poses are honoured.
    let d = distance(&ball, &at(1.1, 0.0, 0.07), &bottle, &at(1.0, 0.0, 0.0)).unwrap();
    assert!((d - (0.1 - 0.035 - 0.005)).abs() < 1e-7, "d = {d}");
}

#[test]
fn urdf_geometry_becomes_a_shape() {
    let urdf = meshes_dir().join("hand.urdf");
    let (s, _) = from_urdf_geometry(
        &urdf_rs::Geometry::Box {
            size: urdf_rs::Vec3([0.1, 0.2, 0.3]),
        },
        &urdf,
        "link[0].collision",
        NormalMode::Face,
    )
    .unwrap();
    assert!(matches!(s, Shape::Box { half_extents } if half_extents == [0.05, 0.1, 0.15]));
    let (s, _) = from_urdf_geometry(
        &urdf_rs::Geometry::Cylinder {
            radius: 0.01,
            length: 0.1,
        },
        &urdf,
        "c",
        NormalMode::Face,
    )
    .unwrap();
    assert!(
        matches!(s, Shape::Cylinder { radius, half_height } if radius == 0.01 && half_height == 0.05)
    );
    let (s, _) = from_urdf_geometry(
        &urdf_rs::Geometry::Mesh {
            filename: "box.obj".into(),
            scale: Some(urdf_rs::Vec3([1.0, 1.0, 2.0])),
        },
        &urdf,
        "c",
        NormalMode::Face,
    )
    .unwrap();
    let Shape::Mesh(m) = s else { panic!("a mesh") };
    assert!((m.volume() - 2.0 * 0.1 * 0.06 * 0.04).abs() < 1e-12);
    let e = from_urdf_geometry(
        &urdf_rs::Geometry::Mesh {
            filename: "package://hand/meshes/box.obj".into(),
            scale: None,
        },
        &urdf,
        "link[2].collision",
        NormalMode::Face,
    )
    .unwrap_err();
    assert!(
        message(&e).contains("package://")
            && message(&e).contains("link[2].collision.mesh.filename"),
        "{e}"
    );
    let e = from_urdf_geometry(
        &urdf_rs::Geometry::Sphere { radius: 0.0 },
        &urdf,
        "link[1].collision",
        NormalMode::Face,
    )
    .unwrap_err();
    assert!(
        message(&e).contains("hand.urdf")
            && message(&e).contains("link[1].collision.sphere.radius"),
        "{e}"
    );
    let e = from_urdf_geometry(
        &urdf_rs::Geometry::Mesh {
            filename: "missing.stl".into(),
            scale: None,
        },
        &urdf,
        "c",
        NormalMode::Face,
    )
    .unwrap_err();
    assert!(
        matches!(e, Error::Io { .. }) && message(&e).contains("missing.stl"),
        "{e}"
    );
    let _ = Path::new("");
}
