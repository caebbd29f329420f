//! The object as drawn: its shape and, for a flexible one, its deflected axis at the
//! limit state, computed by the object model itself so the picture shows what it solves (m).

use nalgebra::{Isometry3, Vector3};

use super::{BeamShape, ObjectView, Pose, ShowDirection, TriMesh, nice_floor};
use crate::analysis::{AlphaMax, Grasp};
use crate::io::{ObjectSpec, Scenario};
use crate::object::ObjectKind;

/// Segments around a curved primitive drawn as the object (the box's faces are split as
/// finely): smooth enough on a page, a few thousand triangles.
const OBJECT_RESOLUTION: usize = 48;

/// A shape in words for the legend (m).
fn shape_words(shape: &crate::shape::Shape) -> String {
    use crate::shape::Shape;
    match shape {
        Shape::Box { half_extents: h } => {
            format!("box {} x {} x {} m", 2.0 * h[0], 2.0 * h[1], 2.0 * h[2])
        }
        Shape::Cylinder {
            radius,
            half_height,
        } => format!(
            "cylinder, radius {radius} m, height {} m",
            2.0 * half_height
        ),
        Shape::Sphere { radius } => format!("sphere, radius {radius} m"),
        Shape::Capsule {
            radius,
            half_height,
        } => format!(
            "capsule, radius {radius} m, segment {} m",
            2.0 * half_height
        ),
        Shape::Beam { radius, length } => {
            format!("beam, length {length} m, diameter {} m", 2.0 * radius)
        }
        Shape::Mesh(m) => format!("mesh of {} triangles", m.triangles().len()),
    }
}

/// The object: a beam's cylinder and its deflected axis at the limit, another shape's
/// triangulation, or a note that only the contacts are known.
pub(super) fn object_view(
    sc: &Scenario,
    grasp: &Grasp,
    x_wo: &Isometry3<f64>,
    x_wo_limit: Option<&Isometry3<f64>>,
    limit: Option<(&ShowDirection, &AlphaMax)>,
    exaggeration: Option<f64>,
) -> ObjectView {
    let mut v = ObjectView {
        kind: match grasp.object.kind {
            ObjectKind::Rigid => "rigid",
            ObjectKind::Matrix => "matrix",
            ObjectKind::Beam(_) => "beam",
            // The FE rod (docs/model.md section 11.2) is not drawn yet: contacts only.
            ObjectKind::Fe(_) => "fe_rod",
        },
        x_wo: Pose::of(x_wo),
        x_wo_limit: x_wo_limit.map(Pose::of),
        cylinder: None,
        mesh: None,
        deformed_axis: Vec::new(),
        exaggeration: 1.0,
        max_deflection: 0.0,
        note: "the object is given by its contact points only: its shape is not drawn".into(),
    };
    let ObjectSpec::Beam { length, .. } = &sc.object else {
        // Any other object with a shape: its triangulation in O (a primitive's inscribed
        // mesh, or the mesh itself), undeformed (rigid and matrix objects have no
        // deflection field to draw).
        if let Some(shape) = &sc.shape {
            match crate::shape::to_mesh(shape, OBJECT_RESOLUTION, crate::shape::NormalMode::Face) {
                Ok(m) => {
                    v.mesh = Some(TriMesh {
                        vertices: m.vertices().iter().map(|p| [p.x, p.y, p.z]).collect(),
                        triangles: m.triangles().to_vec(),
                    });
                    v.note = format!("{}, as given (not deformed)", shape_words(shape));
                }
                Err(e) => v.note = format!("the object's shape is not drawn: {e}"),
            }
        }
        return v;
    };
    let radius = match &sc.shape {
        Some(crate::shape::Shape::Beam { radius, .. }) => *radius,
        _ => {
            let p = grasp.object.x0_oc[0].translation.vector;
            p.y.hypot(p.z)
        }
    };
    v.cylinder = Some(BeamShape {
        length: *length,
        radius,
    });
    v.note = format!("beam, length {} m, diameter {} m", length, 2.0 * radius);
    let beam = match &grasp.object.kind {
        ObjectKind::Beam(beam) => beam,
        ObjectKind::Fe(fe) => {
            v.note = format!(
                "FE rod, length {} m, diameter {} m; deflection relative to its section at O",
                length,
                2.0 * radius
            );
            fe_axis(&mut v, fe, grasp, limit, x_wo_limit, exaggeration, *length);
            return v;
        }
        _ => return v,
    };
    let (Some((d, r)), Some(xl)) = (limit, x_wo_limit) else {
        return v;
    };
    // The beam model's own deflection line at the limit: the load contact's push and
    // the external force along e_d at O's origin; the supports' reactions follow from
    // statics inside `deflection`.
    let lay = &beam.layout;
    let f1z = r.limit.f_c[lay.load][2];
    let wf = d.direction.wrench_w;
    let w_o = xl.rotation.inverse() * Vector3::new(wf[0], wf[1], wf[2]) * r.alpha_max;
    let w_d = w_o.dot(&lay.e_d);
    let ej = beam.young_modulus * beam.j_z;
    const SAMPLES: usize = 61;
    let xs: Vec<f64> = (0..SAMPLES)
        .map(|k| -0.5 * length + length * k as f64 / (SAMPLES - 1) as f64)
        .collect();
    let defl: Vec<f64> = xs
        .iter()
        .map(|&x| {
            crate::object::beam::deflection(
                ej,
                lay.x[1],
                lay.x[2],
                &[(lay.x[0], -f1z), (0.0, w_d)],
                x,
            )
            .0
        })
        .collect();
    let vmax = defl.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    if !vmax.is_finite() {
        return v;
    }
    let factor = exaggeration_factor(exaggeration, vmax);
    v.exaggeration = factor;
    v.max_deflection = vmax;
    v.deformed_axis = xs
        .iter()
        .zip(&defl)
        .map(|(&x, &dv)| {
            let p = xl
                * nalgebra::Point3::from(Vector3::x() * x + lay.e_d.into_inner() * (dv * factor));
            [p.x, p.y, p.z]
        })
        .collect();
    v
}

/// The FE rod's axis at the limit state (docs/model.md section 11.2): the rod's own
/// nodal displacements under the limit's contact forces (finger on object, turned into
/// O by the undeformed contact frames, as C_obj is built), held at O's section, so the
/// deflection is relative to that section; in W through the limit pose, the deflection
/// multiplied by the stated factor.
fn fe_axis(
    v: &mut ObjectView,
    fe: &crate::object::fe_rod::FeContacts,
    grasp: &Grasp,
    limit: Option<(&ShowDirection, &AlphaMax)>,
    x_wo_limit: Option<&Isometry3<f64>>,
    exaggeration: Option<f64>,
    length: f64,
) {
    let (Some((_, r)), Some(xl)) = (limit, x_wo_limit) else {
        return;
    };
    let loads: Vec<crate::object::fe_rod::PointLoad> = grasp
        .object
        .x0_oc
        .iter()
        .zip(&r.limit.f_c)
        .map(|(x, f)| crate::object::fe_rod::PointLoad {
            point: x.translation.vector,
            force: x.rotation * Vector3::from(*f),
        })
        .collect();
    let u = fe.rod.nodal_displacements(&loads);
    const SAMPLES: usize = 61;
    let axis: Vec<(f64, Vector3<f64>)> = (0..SAMPLES)
        .map(|k| {
            let x = -0.5 * length + length * k as f64 / (SAMPLES - 1) as f64;
            (x, fe.rod.axis_motion(&u, x).fixed_rows::<3>(0).into_owned())
        })
        .collect();
    // Deflection: the transverse part (the axial one is drawn too, but is not bending).
    let vmax = axis.iter().fold(0.0f64, |m, (_, d)| m.max(d.y.hypot(d.z)));
    if !vmax.is_finite() {
        return;
    }
    let factor = exaggeration_factor(exaggeration, vmax);
    v.exaggeration = factor;
    v.max_deflection = vmax;
    v.deformed_axis = axis
        .iter()
        .map(|(x, d)| {
            let p = xl * nalgebra::Point3::from(Vector3::x() * *x + d * factor);
            [p.x, p.y, p.z]
        })
        .collect();
}

/// The drawing's exaggeration of a deflection whose largest size is `vmax` (m): the one
/// given, or the largest 1, 2 or 5 times a power of ten (at least 1) that draws `vmax`
/// at most 20 mm long.
fn exaggeration_factor(given: Option<f64>, vmax: f64) -> f64 {
    given.unwrap_or_else(|| {
        if vmax > 0.0 {
            nice_floor(0.02 / vmax).max(1.0)
        } else {
            1.0
        }
    })
}
