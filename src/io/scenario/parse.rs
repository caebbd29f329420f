//! The checks of a scenario file, table by table, that turn it into a [`Scenario`]:
//! every error names the file and the field (`contact[2].x`) that caused it.

use super::*;

/// Parse and validate the scenario `text` of the file `path` (named in errors; its
/// folder is where the hand path is resolved), loading the hand file it names.
pub fn parse_scenario(text: &str, path: &Path) -> Result<Scenario> {
    let file: ScenarioFile = parse_toml(text, path)?;
    let src = Source::from(path);
    let bad = |field: &str, msg: String| Error::input(src.clone(), field.to_string(), msg);
    let hand_path = path.parent().unwrap_or(Path::new(".")).join(&file.hand);
    // A hand file that cannot be read is this file's `hand` field's fault; errors inside
    // a hand file that exists name that file.
    let mut hand = load_hand(&hand_path).map_err(|e| match e {
        Error::Io { file, message } if file == hand_path => Error::input(
            src.clone(),
            "hand",
            format!("cannot read hand file {}: {message}", file.display()),
        ),
        other => other,
    })?;
    // A contact's own contact model (`contact`, `torsional_compliance`,
    // `friction_length`) overrides its finger's: each finger touches one contact, so
    // the scenario's copy of the finger takes it (an unknown or repeated finger is
    // reported with the contacts below).
    let mut overridden = vec![false; file.contacts.len()];
    for (i, c) in file.contacts.iter().enumerate() {
        let Some(k) = hand.model.finger_index(&c.finger) else {
            continue;
        };
        if let Some(m) = crate::hand::description::contact_override(
            &hand.model.fingers[k],
            c.contact.as_deref(),
            c.torsional_compliance,
            c.friction_length,
            &format!("contact[{i}]"),
        )
        .map_err(|(f, m)| bad(&f, m))?
        {
            hand.model.fingers[k].contact = m;
            overridden[i] = c.contact.is_some();
        }
    }
    let model = &hand.model;

    // Object pose.
    let o = &file.object;
    if !finite(&o.position) {
        return Err(bad("object.position", "must be finite (m)".into()));
    }
    if !finite(&o.rpy) {
        return Err(bad("object.rpy", "must be finite (rad)".into()));
    }
    let x_wo = Isometry3::from_parts(
        Translation3::new(o.position[0], o.position[1], o.position[2]),
        UnitQuaternion::from_euler_angles(o.rpy[0], o.rpy[1], o.rpy[2]),
    );
    let e_max = match o.e_max {
        None => f64::INFINITY,
        Some(e) if e.is_finite() && e > 0.0 => e,
        Some(e) => return Err(bad("object.e_max", format!("{e} J must be finite and > 0"))),
    };

    // Contacts.
    if file.contacts.is_empty() {
        return Err(bad("contact", "no [[contact]] entries".into()));
    }
    let kind = o.kind.as_str();
    if !matches!(kind, "rigid" | "matrix" | "beam") {
        return Err(bad(
            "object.kind",
            format!("unknown kind '{kind}': expected \"rigid\", \"matrix\" or \"beam\""),
        ));
    }
    // The shape (surface geometry) is independent of the mechanics (`kind`); a beam's
    // shape is the beam.
    let shape_name = match (kind, o.shape.as_deref()) {
        ("beam", None | Some("beam")) => Some("beam"),
        ("beam", Some(other)) => {
            return Err(bad(
                "object.shape",
                format!(
                    "'{other}': a beam object's shape is \"beam\" (its mechanics are the beam model); use kind = \"rigid\" or \"matrix\" for a {other}"
                ),
            ));
        }
        (_, None) => None,
        (_, Some(name)) if SHAPES.contains(&name) => Some(name),
        (_, Some(name)) => {
            return Err(bad(
                "object.shape",
                format!("unknown shape '{name}': expected one of {SHAPES:?}"),
            ));
        }
    };
    // A field of another kind of object would be silently ignored: refuse it, as an
    // unknown field is refused (a rigid object given a Young modulus is a mistake).
    let given = [
        ("length", o.length.is_some()),
        ("diameter", o.diameter.is_some()),
        ("size", o.size.is_some()),
        ("radius", o.radius.is_some()),
        ("height", o.height.is_some()),
        ("file", o.file.is_some()),
        ("scale", o.scale.is_some()),
        ("normals", o.normals.is_some()),
        ("j_z", o.j_z.is_some()),
        ("young_modulus", o.young_modulus.is_some()),
        ("material", o.material.is_some()),
        ("compliance", o.compliance.is_some()),
        ("contact_stiffness", o.contact_stiffness.is_some()),
        ("model", o.model.is_some()),
        ("elements", o.elements.is_some()),
        ("accuracy", o.accuracy.is_some()),
        ("shear", o.shear.is_some()),
        ("inner_diameter", o.inner_diameter.is_some()),
        ("poisson_ratio", o.poisson_ratio.is_some()),
        ("allowable_stress", o.allowable_stress.is_some()),
    ];
    let shape_fields: &[&str] = match shape_name {
        Some("box") => &["size"],
        Some("cylinder") | Some("capsule") => &["radius", "height"],
        Some("sphere") => &["radius"],
        Some("beam") => &["length", "diameter"],
        Some("mesh") => &["file", "scale", "normals"],
        _ => &[],
    };
    let model_fields: &[&str] = match kind {
        "beam" => &[
            "j_z",
            "young_modulus",
            "material",
            "model",
            "elements",
            "accuracy",
            "shear",
            "inner_diameter",
            "poisson_ratio",
            "allowable_stress",
        ],
        "matrix" => &["compliance", "contact_stiffness"],
        _ => &[],
    };
    let allowed: Vec<&str> = shape_fields.iter().chain(model_fields).copied().collect();
    if let Some((name, _)) = given
        .iter()
        .find(|(name, set)| *set && !allowed.contains(name))
    {
        let what = match shape_name {
            Some(sh) if kind != "beam" => format!("a {kind} object of shape \"{sh}\""),
            _ => format!("a {kind} object"),
        };
        return Err(bad(
            &format!("object.{name}"),
            format!(
                "does not apply to {what} (it takes {})",
                if allowed.is_empty() {
                    "no shape or stiffness fields".to_string()
                } else {
                    allowed.join(", ")
                }
            ),
        ));
    }
    // The shape of a rigid or matrix object, built before its contacts (which lie on
    // it); a beam object's shape is built with its mechanics below.
    let (shape, mesh_repairs) = match shape_name {
        Some(name) if kind != "beam" => {
            let (sh, rep) = object_shape(name, o, path, &bad)?;
            (Some(sh), rep)
        }
        _ => (None, Vec::new()),
    };
    let mut surface_points = Vec::new();
    let mut fingers = Vec::new();
    let mut x0_oc = Vec::new();
    let mut mu = Vec::new();
    let mut kp = model.kp.clone();
    for (i, c) in file.contacts.iter().enumerate() {
        let field = |f: &str| format!("contact[{i}].{f}");
        let k = model.finger_index(&c.finger).ok_or_else(|| {
            let names: Vec<&str> = model.fingers.iter().map(|f| f.name.as_str()).collect();
            bad(
                &field("finger"),
                format!("unknown finger '{}': the hand has {names:?}", c.finger),
            )
        })?;
        if fingers.contains(&k) {
            return Err(bad(
                &field("finger"),
                format!("finger '{}' is given two contacts", c.finger),
            ));
        }
        fingers.push(k);
        // Soft-finger contacts need an object whose frames do not turn with the
        // forces (docs/model.md section 11.3): the beam and the FE rod refuse them.
        if kind == "beam" && model.fingers[k].contact.is_soft() {
            let (name, whence) = if overridden[i] {
                ("contact", "contact = \"soft\" in this contact")
            } else {
                ("finger", "contact = \"soft\" in its hand file")
            };
            return Err(bad(
                &field(name),
                format!(
                    "finger '{}' has a soft-finger contact ({whence}), which the beam models (the paper's and the FE rod) do not support: use contact = \"point\" for it, or a rigid or matrix object",
                    c.finger
                ),
            ));
        }
        let frame = if kind == "beam" {
            if let Some(name) = coordinate_fields(c)
                .into_iter()
                .find(|n| !["x", "side", "angle", "point", "normal"].contains(n))
            {
                return Err(bad(
                    &field(name),
                    "a beam contact is given by x and side (or x and angle)".into(),
                ));
            }
            if c.point.is_some() || c.normal.is_some() {
                return Err(bad(
                    &field("point"),
                    "a beam contact is given by x and side (or x and angle), not point/normal"
                        .into(),
                ));
            }
            let x = c.x.ok_or_else(|| {
                bad(
                    &field("x"),
                    "missing: the axial position on the beam (m)".into(),
                )
            })?;
            let (out, angle) = beam_contact_direction(c, &field, &bad)?;
            let length = o.length.unwrap_or(f64::NAN);
            if !x.is_finite() {
                return Err(bad(&field("x"), format!("{x} is not finite")));
            }
            if length.is_finite() && x.abs() > 0.5 * length {
                return Err(bad(
                    &field("x"),
                    format!(
                        "x = {x} m is off the beam, whose length is {length} m (|x| <= {})",
                        0.5 * length
                    ),
                ));
            }
            let radius = 0.5 * o.diameter.unwrap_or(0.0);
            surface_points.push(SurfacePoint::Side { angle, h: x });
            contact_frame(
                Point3::from(Vector3::new(x, 0.0, 0.0) + out * radius),
                &-out,
                &Vector3::x(),
            )
        } else if let Some(sh) = &shape {
            let sp = surface_contact(sh, c, &field, &bad)?;
            surface_points.push(sp);
            surface_frame(sh, &sp).map_err(|e| relabel(e, &field("point"), &bad))?
        } else {
            if let Some(name) = coordinate_fields(c)
                .into_iter()
                .find(|n| !["x", "side", "point", "normal"].contains(n))
            {
                return Err(bad(
                    &field(name),
                    format!(
                        "surface coordinates need the object's shape (object.shape); without one a {kind} object's contact takes point and normal"
                    ),
                ));
            }
            if c.x.is_some() || c.side.is_some() {
                return Err(bad(
                    &field("x"),
                    format!(
                        "x/side describe beam contacts; a {kind} object's contact takes point and normal"
                    ),
                ));
            }
            let p = c
                .point
                .ok_or_else(|| bad(&field("point"), "missing: contact point in O (m)".into()))?;
            let n = c
                .normal
                .ok_or_else(|| bad(&field("normal"), "missing: inward unit normal in O".into()))?;
            if !finite(&p) {
                return Err(bad(&field("point"), "must be finite (m)".into()));
            }
            // Scaled by its largest component first, so that a normal of 1e200s does
            // not overflow to an infinite norm (and a zero frame).
            let nv = Vector3::from(n);
            let nv = nv / nv.amax().max(f64::MIN_POSITIVE);
            if !finite(&n) || nv.norm() < 1e-12 {
                return Err(bad(
                    &field("normal"),
                    "must be a finite, nonzero vector".into(),
                ));
            }
            let hint = if nv.normalize().x.abs() < 0.9 {
                Vector3::x()
            } else {
                Vector3::y()
            };
            contact_frame(Point3::from(p), &nv, &hint)
        };
        x0_oc.push(frame);
        let m = c.mu.unwrap_or(model.fingers[k].pad.mu);
        if !m.is_finite() || m < 0.0 {
            return Err(bad(&field("mu"), format!("{m} must be finite and >= 0")));
        }
        mu.push(m);
        if let Some(g) = &c.kp {
            let own = &model.fingers[k].own_vars;
            if g.len() != own.len() {
                return Err(bad(
                    &field("kp"),
                    format!("expected {} gains (N m/rad), got {}", own.len(), g.len()),
                ));
            }
            for (j, (&v, &gain)) in own.iter().zip(g).enumerate() {
                if let Some(m) = gain_problem(gain) {
                    return Err(bad(
                        &format!("{}[{j}]", field("kp")),
                        format!("{} N m/rad (N/m for prismatic) {m}", show(gain)),
                    ));
                }
                kp[v] = gain;
            }
        }
    }

    // Object model data and variants.
    let (object, variants) = match kind {
        "rigid" => (
            ObjectSpec::Rigid,
            vec![Variant {
                label: "rigid".into(),
                ..Variant::default()
            }],
        ),
        "matrix" => {
            let m = 3 * fingers.len();
            let c = if let Some(rows) = &o.compliance {
                if rows.len() != m || rows.iter().any(|r| r.len() != m) {
                    return Err(bad(
                        "object.compliance",
                        format!("must be {m} x {m} (3 per contact)"),
                    ));
                }
                DMatrix::from_fn(m, m, |r, s| rows[r][s])
            } else if let Some(ks) = &o.contact_stiffness {
                let blocks: Vec<Matrix3<f64>> = ks
                    .iter()
                    .map(|b| Matrix3::from_fn(|r, s| b[r][s]))
                    .collect();
                let om = ObjectModel::from_contact_stiffness(x0_oc.clone(), &blocks)
                    .map_err(|e| bad("object.contact_stiffness", e.to_string()))?;
                om.c_obj.expect("matrix object")
            } else {
                return Err(bad(
                    "object.compliance",
                    "a matrix object needs compliance or contact_stiffness".into(),
                ));
            };
            ObjectModel::matrix(x0_oc.clone(), c.clone())
                .map_err(|e| bad("object.compliance", e.to_string()))?;
            (
                ObjectSpec::Matrix(c),
                vec![Variant {
                    label: "matrix".into(),
                    ..Variant::default()
                }],
            )
        }
        _ => {
            // The diameter places the contacts on the surface; j_z, when given, sets the
            // bending stiffness (a section that is not a solid circle).
            let d = o.diameter.ok_or_else(|| {
                bad(
                    "object.diameter",
                    "a beam needs its diameter (m), also when j_z is given".into(),
                )
            })?;
            if !(d.is_finite() && d > 0.0) {
                return Err(bad(
                    "object.diameter",
                    format!("{d} m must be finite and > 0"),
                ));
            }
            let j_z = match o.j_z {
                None => circle_second_moment(d),
                Some(j) => match normal_positive_problem(j) {
                    None => j,
                    Some(m) => return Err(bad("object.j_z", format!("{} m^4 {m}", show(j)))),
                },
            };
            let length = o
                .length
                .ok_or_else(|| bad("object.length", "a beam needs its length (m)".into()))?;
            if !(length.is_finite() && length > 0.0) {
                return Err(bad(
                    "object.length",
                    format!("{length} m must be finite and > 0"),
                ));
            }
            let mut variants = Vec::new();
            if let Some(e) = &o.young_modulus {
                for (k, e) in e.to_vec().into_iter().enumerate() {
                    if let Some(m) = normal_positive_problem(e) {
                        return Err(bad(
                            &format!("object.young_modulus[{k}]"),
                            format!("{} Pa {m}", show(e)),
                        ));
                    }
                    variants.push(Variant {
                        label: format!("E = {} GPa", e / 1e9),
                        young_modulus: Some(e),
                        ..Variant::default()
                    });
                }
            }
            if let Some(ms) = &o.material {
                for (k, name) in ms.to_vec().into_iter().enumerate() {
                    let e = material_young_modulus(&name).ok_or_else(|| {
                        let known: Vec<&str> =
                            crate::object::MATERIALS.iter().map(|m| m.0).collect();
                        bad(
                            &format!("object.material[{k}]"),
                            format!("unknown material '{name}': known are {known:?}"),
                        )
                    })?;
                    variants.push(Variant {
                        label: format!("{name} (E = {} GPa)", e / 1e9),
                        young_modulus: Some(e),
                        ..Variant::default()
                    });
                }
            }
            if variants.is_empty() {
                return Err(bad(
                    "object.young_modulus",
                    "a beam needs young_modulus (Pa) or material".into(),
                ));
            }
            let fe = fe_rod_spec(o, d, length, &variants, &x0_oc, &bad)?;
            // The layout must be one the beam model covers, and every variant's beam
            // buildable: the same checks the library makes, named by this file's fields.
            let n_given = o.young_modulus.as_ref().map_or(0, |e| e.to_vec().len());
            for (k, v) in variants.iter().enumerate().filter(|_| fe.is_none()) {
                let e = v.young_modulus.unwrap_or(f64::NAN);
                if let Err(err) = ObjectModel::beam(x0_oc.clone(), e, j_z) {
                    let variant = if k < n_given {
                        format!("object.young_modulus[{k}]")
                    } else {
                        format!("object.material[{}]", k - n_given)
                    };
                    let section = if o.j_z.is_some() {
                        "object.j_z"
                    } else {
                        "object.diameter"
                    };
                    let field = match &err {
                        ObjectError::Layout(_) => "contact".to_string(),
                        ObjectError::SecondMoment { .. } => section.to_string(),
                        ObjectError::BendingStiffness { .. } => {
                            format!("{variant} (with {section})")
                        }
                        _ => variant,
                    };
                    return Err(bad(&field, err.to_string()));
                }
            }
            (ObjectSpec::Beam { j_z, length, fe }, variants)
        }
    };
    let variants = if file.variants.is_empty() {
        variants
    } else {
        variant_overrides(&file.variants, &object, &variants, &x0_oc, kind, &bad)?
    };
    let shape = match shape {
        Some(sh) => Some(sh),
        // The beam's diameter and length were checked above.
        None if kind == "beam" => Some(
            Shape::beam(
                0.5 * o.diameter.unwrap_or(f64::NAN),
                o.length.unwrap_or(f64::NAN),
            )
            .map_err(|e| relabel(e, "object.diameter", &bad))?,
        ),
        None => None,
    };

    // Squeeze and settings.
    let s = &file.squeeze;
    if !(s.lambda.is_finite() && s.lambda > 0.0) {
        return Err(bad(
            "squeeze.lambda",
            format!("{} N must be finite and > 0", s.lambda),
        ));
    }
    // The same rule as the library's check of a squeeze.
    if let Some(p) = &s.pattern
        && let Some(m) = pattern_problem(
            p,
            &crate::contact::ContactLayout::of_fingers(model, &fingers),
        )
    {
        return Err(bad("squeeze.pattern", m));
    }
    let mut settings = Settings::default();
    if let Some(n) = s.steps {
        if !(1..=PRELOAD_STEPS_MAX).contains(&n) {
            return Err(bad(
                "squeeze.steps",
                format!("{n} must lie in [1, {PRELOAD_STEPS_MAX}] (preload increments)"),
            ));
        }
        settings.preload_steps = n;
    }
    let a = &file.analysis;
    // Rolling needs the surface's curvature at each contact, and is not the paper's
    // model (docs/model.md 11.4).
    let rolling = a.rolling.unwrap_or(false);
    if rolling {
        if shape.is_none() {
            return Err(bad(
                "analysis.rolling",
                "rolling at the contacts needs the object's surface: give the object a shape (object.shape), or a beam".into(),
            ));
        }
        if matches!(object, ObjectSpec::Beam { fe: None, .. }) {
            return Err(bad(
                "analysis.rolling",
                "the paper's beam model (object.model = \"paper\") keeps each contact at one material point, as the paper does: rolling applies to the FE rod (object.model = \"fe\") and to objects with a shape".into(),
            ));
        }
    }
    let linear = match a.mode.as_deref() {
        None | Some("continuation") => false,
        Some("linear") => true,
        Some(m) => {
            return Err(bad(
                "analysis.mode",
                format!("'{m}' is not \"continuation\" or \"linear\""),
            ));
        }
    };
    // Ranges: crate::analysis::validate says why (a tolerance below round-off makes
    // the path endless, one near 1 is no control).
    for (name, v, slot, lo, hi) in [
        (
            "analysis.alpha_cap",
            a.alpha_cap,
            &mut settings.alpha_cap,
            f64::MIN_POSITIVE,
            f64::MAX,
        ),
        (
            "analysis.alpha_tolerance",
            a.alpha_tolerance,
            &mut settings.alpha_tolerance,
            f64::MIN_POSITIVE,
            ALPHA_TOLERANCE_MAX,
        ),
        (
            "analysis.step_tolerance",
            a.step_tolerance,
            &mut settings.step_tolerance,
            STEP_TOLERANCE_MIN,
            STEP_TOLERANCE_MAX,
        ),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(name, format!("{v} must be finite and > 0")));
            }
            if !(lo..=hi).contains(&v) {
                return Err(bad(name, format!("{v} must lie in [{lo:e}, {hi:e}]")));
            }
            *slot = v;
        }
    }
    // Physical tolerances (m): the floor is the round-off at this grasp's scale.
    let scale = crate::analysis::grasp_scale(&x_wo, &x0_oc);
    for (name, v, slot) in [
        (
            "analysis.ik_tolerance",
            a.ik_tolerance,
            &mut settings.ik_tolerance,
        ),
        (
            "analysis.track_tolerance",
            a.track_tolerance,
            &mut settings.track_tolerance,
        ),
    ] {
        if let Some(v) = v {
            if let Some(m) = crate::analysis::tolerance_problem(v, scale) {
                return Err(bad(name, m));
            }
            *slot = Some(v);
        }
    }
    let q_start = match &a.q_start {
        None => model.mid_configuration(),
        Some(q) => {
            crate::hand::check_configuration(model, q, true, src.clone(), "analysis.q_start")?;
            q.clone()
        }
    };

    // Directions.
    let mut directions = Vec::new();
    for (i, d) in file.directions.iter().enumerate() {
        let field = format!("direction[{i}]");
        let direction = match (d.force, d.wrench) {
            (Some(f), None) => Direction::force(f),
            (None, Some(w)) => Direction::wrench(w),
            _ => {
                return Err(bad(
                    &field,
                    "give exactly one of force (3 values, N) or wrench (6 values, N and N m)"
                        .into(),
                ));
            }
        };
        let w = direction.wrench_w;
        if let Some(m) = direction_problem(&direction, settings.alpha_cap) {
            return Err(bad(&field, m));
        }
        let name = d.name.clone().unwrap_or_else(|| {
            let v: Vec<String> = w
                .iter()
                .take(if d.force.is_some() { 3 } else { 6 })
                .map(|x| format!("{x:.3}"))
                .collect();
            format!("({})", v.join(", "))
        });
        directions.push(NamedDirection { name, direction });
    }

    let collision = match &shape {
        Some(_) => Some(std::sync::Arc::new(
            crate::planner::HandCollision::from_urdf(&hand.model, &hand.urdf_path)?,
        )),
        None => None,
    };

    Ok(Scenario {
        path: path.to_path_buf(),
        hand,
        object,
        x_wo,
        e_max,
        variants,
        fingers,
        x0_oc,
        shape,
        surface_points,
        mesh_repairs,
        collision,
        mu,
        kp,
        squeeze: Squeeze {
            lambda: s.lambda,
            pattern: s.pattern.clone(),
        },
        settings,
        linear,
        rolling,
        q_start,
        directions,
        search: file.search,
    })
}
