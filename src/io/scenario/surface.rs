//! The object's shape and the contacts on its surface, as a scenario gives them
//! (docs/model.md section 11.1): sizes, mesh files, beam sides and angles, surface
//! coordinates, points projected onto the surface.

use super::*;

/// An error of the shape layer (named for the API) re-labelled with this file's field.
pub(super) fn relabel(e: Error, field: &str, bad: &Bad) -> Error {
    match e {
        Error::Input { message, .. } => bad(field, message),
        other => other,
    }
}

pub(super) fn positive_length(v: Option<f64>, field: &str, what: &str, bad: &Bad) -> Result<f64> {
    match v {
        None => Err(bad(field, format!("missing: {what} (m)"))),
        Some(v) if v.is_finite() && v > 0.0 => Ok(v),
        Some(v) => Err(bad(field, format!("{v} m must be finite and > 0"))),
    }
}

/// The shape `name` of the `[object]` table, sizes checked (m); a mesh is read from
/// `file` (relative to the scenario at `path`) and validated.
pub(super) fn object_shape(
    name: &str,
    o: &ObjectEntry,
    path: &Path,
    bad: &Bad,
) -> Result<(Shape, Vec<Repair>)> {
    let shape = match name {
        "box" => {
            let s = o.size.ok_or_else(|| {
                bad(
                    "object.size",
                    "missing: the box's edge lengths [x, y, z] (m)".into(),
                )
            })?;
            for (k, v) in s.iter().enumerate() {
                positive_length(Some(*v), &format!("object.size[{k}]"), "edge length", bad)?;
            }
            Shape::cuboid([0.5 * s[0], 0.5 * s[1], 0.5 * s[2]])
        }
        "cylinder" => {
            let r = positive_length(o.radius, "object.radius", "the cylinder's radius", bad)?;
            let h = positive_length(
                o.height,
                "object.height",
                "the cylinder's height along z of O",
                bad,
            )?;
            Shape::cylinder(r, 0.5 * h)
        }
        "capsule" => {
            let r = positive_length(o.radius, "object.radius", "the capsule's radius", bad)?;
            let h = positive_length(
                o.height,
                "object.height",
                "the length of the capsule's cylindrical part along z of O",
                bad,
            )?;
            Shape::capsule(r, 0.5 * h)
        }
        "sphere" => Shape::sphere(positive_length(
            o.radius,
            "object.radius",
            "the sphere's radius",
            bad,
        )?),
        "beam" => {
            let d = positive_length(o.diameter, "object.diameter", "the beam's diameter", bad)?;
            let l = positive_length(
                o.length,
                "object.length",
                "the beam's length along x of O",
                bad,
            )?;
            Shape::beam(0.5 * d, l)
        }
        _ => {
            let file = o.file.as_ref().ok_or_else(|| {
                bad(
                    "object.file",
                    "missing: the mesh file (STL or OBJ), relative to this scenario".into(),
                )
            })?;
            let scale = match o.scale {
                None => [1.0; 3],
                Some(Scale::One(s)) => [s; 3],
                Some(Scale::PerAxis(s)) => s,
            };
            if scale.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
                return Err(bad(
                    "object.scale",
                    format!(
                        "{scale:?} must be finite and > 0 (from file units to m, e.g. 0.001 for mm)"
                    ),
                ));
            }
            let normals = match o.normals.as_deref() {
                None | Some("smooth") => NormalMode::default(),
                Some("face") => NormalMode::Face,
                Some(other) => {
                    return Err(bad(
                        "object.normals",
                        format!("'{other}' is not \"smooth\" or \"face\""),
                    ));
                }
            };
            let mesh_path = path.parent().unwrap_or(Path::new(".")).join(file);
            let (mesh, repairs) =
                read_mesh(&mesh_path, &MeshOptions { scale, normals }).map_err(|e| {
                    let message = match e {
                        Error::Io { message, .. } | Error::Input { message, .. } => message,
                        other => other.to_string(),
                    };
                    bad(
                        "object.file",
                        format!("mesh {}: {message}", mesh_path.display()),
                    )
                })?;
            return Ok((Shape::Mesh(std::sync::Arc::new(mesh)), repairs));
        }
    };
    Ok((shape.map_err(|e| relabel(e, "object", bad))?, Vec::new()))
}

/// Names of the surface-coordinate fields a contact gives.
pub(super) fn coordinate_fields(c: &ContactEntry) -> Vec<&'static str> {
    [
        ("x", c.x.is_some()),
        ("side", c.side.is_some()),
        ("point", c.point.is_some()),
        ("normal", c.normal.is_some()),
        ("face", c.face.is_some()),
        ("uv", c.uv.is_some()),
        ("angle", c.angle.is_some()),
        ("h", c.h.is_some()),
        ("cap", c.cap.is_some()),
        ("r", c.r.is_some()),
        ("phi", c.phi.is_some()),
        ("dome", c.dome.is_some()),
        ("azimuth", c.azimuth.is_some()),
        ("elevation", c.elevation.is_some()),
    ]
    .into_iter()
    .filter(|(_, set)| *set)
    .map(|(n, _)| n)
    .collect()
}

/// Where around a beam's section contact `c` touches: the outward normal of the
/// surface there (in O, unit, across the axis) and its angle (rad), from `side` (one
/// of "+y", "-y", "+z", "-z", exact axes) or `angle` (rad, about O's x axis from +y
/// towards +z: outward normal (0, cos angle, sin angle), so "+y" is 0 and "+z" pi/2;
/// docs/model.md section 11.2, "Contacts"). Exactly one of the two.
pub(super) fn beam_contact_direction(
    c: &ContactEntry,
    field: &dyn Fn(&str) -> String,
    bad: &Bad,
) -> Result<(Vector3<f64>, f64)> {
    match (c.side.as_deref(), c.angle) {
        (Some(_), Some(_)) => Err(bad(
            &field("angle"),
            "give side or angle, not both (angle places the contact anywhere around the section)"
                .into(),
        )),
        (None, None) => Err(bad(
            &field("side"),
            "missing: one of \"+y\", \"-y\", \"+z\", \"-z\" (or angle, rad)".into(),
        )),
        (None, Some(a)) => {
            if !a.is_finite() {
                return Err(bad(&field("angle"), format!("{a} rad is not finite")));
            }
            Ok((Vector3::new(0.0, a.cos(), a.sin()), a))
        }
        (Some(side), None) => {
            let Some(angle) = crate::shape::beam_side_angle(side) else {
                return Err(bad(
                    &field("side"),
                    format!("'{side}' is not one of \"+y\", \"-y\", \"+z\", \"-z\""),
                ));
            };
            // A named side's normal is an exact axis (cos pi and sin pi are not).
            let out = match side {
                "+y" => Vector3::y(),
                "-y" => -Vector3::y(),
                "+z" => Vector3::z(),
                _ => -Vector3::z(),
            };
            Ok((out, angle))
        }
    }
}

pub(super) fn parse_end(v: &str, axis: &str) -> Option<End> {
    match v.strip_prefix(['+', '-']) {
        Some(a) if a == axis => Some(if v.starts_with('+') {
            End::Plus
        } else {
            End::Minus
        }),
        _ => None,
    }
}

/// The surface point of a contact on `shape`: by point and inward normal (checked to
/// lie on the surface within [`SurfaceTolerance::default`]), by a point alone
/// (projected onto the closest surface point), or by the shape's surface coordinates.
pub(super) fn surface_contact(
    shape: &Shape,
    c: &ContactEntry,
    field: &dyn Fn(&str) -> String,
    bad: &Bad,
) -> Result<SurfacePoint> {
    let given = coordinate_fields(c);
    // The coordinate sets each shape takes, and which fields each set is.
    let sets: &[&[&str]] = match shape {
        Shape::Box { .. } => &[&["face", "uv"]],
        Shape::Cylinder { .. } => &[&["angle", "h"], &["cap", "r", "phi"]],
        Shape::Sphere { .. } => &[&["azimuth", "elevation"]],
        Shape::Capsule { .. } => &[&["angle", "h"], &["dome", "azimuth", "elevation"]],
        Shape::Beam { .. } => &[&["x", "side"], &["angle", "h"], &["cap", "r", "phi"]],
        Shape::Mesh(_) => &[],
    };
    let describe = || {
        let mut forms: Vec<String> = sets.iter().map(|s| s.join(" + ")).collect();
        forms.push("point + normal".into());
        forms.push("point".into());
        forms.join(", or ")
    };
    let set: &[&str] = if given.contains(&"point") {
        &["point", "normal"]
    } else {
        sets.iter()
            .copied()
            .find(|s| given.iter().any(|g| s.contains(g)))
            .ok_or_else(|| {
                bad(
                    &field("point"),
                    format!(
                        "missing: a contact on a {} takes {}",
                        shape.kind(),
                        describe()
                    ),
                )
            })?
    };
    if let Some(extra) = given.iter().find(|g| !set.contains(g)) {
        return Err(bad(
            &field(extra),
            format!(
                "does not go with {} on a {} (a contact takes {})",
                set.join(" + "),
                shape.kind(),
                describe()
            ),
        ));
    }
    let need = |name: &str, v: Option<f64>, unit: &str| {
        let v = v.ok_or_else(|| {
            bad(
                &field(name),
                format!("missing ({unit}), with {}", set.join(" + ")),
            )
        })?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(bad(&field(name), format!("{v} {unit} is not finite")))
        }
    };
    let sp = if set[0] == "point" {
        let p = c.point.expect("point given");
        if !finite(&p) {
            return Err(bad(&field("point"), "must be finite (m)".into()));
        }
        let p = Point3::from(p);
        match c.normal {
            Some(n) => {
                if !finite(&n) {
                    return Err(bad(&field("normal"), "must be finite".into()));
                }
                let nv = Vector3::from(n);
                let nv = nv / nv.amax().max(f64::MIN_POSITIVE);
                on_surface(
                    shape,
                    &p,
                    &nv,
                    &SurfaceTolerance::default(),
                    &Source::Api,
                    "",
                )
                .map_err(|e| relabel(e, &field("point"), bad))?
            }
            None => {
                let pr = project(shape, &p);
                let reach = PROJECTION_REACH * shape.size();
                if pr.distance > reach {
                    return Err(bad(
                        &field("point"),
                        format!(
                            "({:.6}, {:.6}, {:.6}) m is {:.3e} m from the {}'s surface, farther than {reach:.3e} m (a tenth of its size): is it in O, in m?",
                            p.x,
                            p.y,
                            p.z,
                            pr.distance,
                            shape.kind()
                        ),
                    ));
                }
                pr.point
            }
        }
    } else {
        match set[0] {
            "face" => {
                let name = c.face.as_deref().expect("face given");
                let face = BoxFace::parse(name).ok_or_else(|| {
                    bad(
                        &field("face"),
                        format!(
                            "'{name}' is not one of \"+x\", \"-x\", \"+y\", \"-y\", \"+z\", \"-z\""
                        ),
                    )
                })?;
                let uv = c.uv.ok_or_else(|| {
                    bad(
                        &field("uv"),
                        "missing: the point's (u, v) on the face (m, centred)".into(),
                    )
                })?;
                if !finite(&uv) {
                    return Err(bad(&field("uv"), "must be finite (m)".into()));
                }
                SurfacePoint::Face {
                    face,
                    u: uv[0],
                    v: uv[1],
                }
            }
            "angle" => SurfacePoint::Side {
                angle: need("angle", c.angle, "rad")?,
                h: need("h", c.h, "m")?,
            },
            "cap" => {
                let axis = if matches!(shape, Shape::Beam { .. }) {
                    "x"
                } else {
                    "z"
                };
                let name = c.cap.as_deref().expect("cap given");
                let end = parse_end(name, axis).ok_or_else(|| {
                    bad(
                        &field("cap"),
                        format!("'{name}' is not \"+{axis}\" or \"-{axis}\""),
                    )
                })?;
                SurfacePoint::Cap {
                    end,
                    r: need("r", c.r, "m")?,
                    phi: need("phi", c.phi, "rad")?,
                }
            }
            "dome" => {
                let name = c.dome.as_deref().expect("dome given");
                let end = parse_end(name, "z").ok_or_else(|| {
                    bad(&field("dome"), format!("'{name}' is not \"+z\" or \"-z\""))
                })?;
                SurfacePoint::Dome {
                    end,
                    azimuth: need("azimuth", c.azimuth, "rad")?,
                    elevation: need("elevation", c.elevation, "rad")?,
                }
            }
            "azimuth" => SurfacePoint::Sphere {
                azimuth: need("azimuth", c.azimuth, "rad")?,
                elevation: need("elevation", c.elevation, "rad")?,
            },
            _ => {
                // A rigid or matrix beam-shaped object by x and side.
                let x = need("x", c.x, "m")?;
                let side = c.side.as_deref().ok_or_else(|| {
                    bad(
                        &field("side"),
                        "missing: one of \"+y\", \"-y\", \"+z\", \"-z\"".into(),
                    )
                })?;
                let Some(angle) = crate::shape::beam_side_angle(side) else {
                    return Err(bad(
                        &field("side"),
                        format!("'{side}' is not one of \"+y\", \"-y\", \"+z\", \"-z\""),
                    ));
                };
                SurfacePoint::Side { angle, h: x }
            }
        }
    };
    crate::shape::check_point(shape, &sp).map_err(|e| relabel(e, &field(set[0]), bad))?;
    Ok(sp)
}
