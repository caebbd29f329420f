//! The checks of a scenario file, table by table, that turn it into a [`Scenario`]:
//! every error names the file and the field (`contact[2].x`) that caused it. The driver
//! and the `[object]` table's pose, kind and fields are here, so the order of the
//! checks, which decides the error a file with several faults reports, reads in one place.

use super::*;

/// Parse and validate the scenario `text` of the file `path` (named in errors; its
/// folder is where the hand path is resolved), loading the hand file it names.
///
/// The tables are checked in a fixed order (the hand and the contacts' contact models,
/// the object's pose, kind, shape and fields, the contacts, the object's model and
/// variants, the squeeze, the analysis settings, the directions), which decides which
/// error a file with several faults reports.
pub fn parse_scenario(text: &str, path: &Path) -> Result<Scenario> {
    let file: ScenarioFile = parse_toml(text, path)?;
    let src = Source::from(path);
    let bad = |field: &str, msg: String| Error::input(src.clone(), field.to_string(), msg);
    let mut hand = scenario_hand(&file, path, &src)?;
    let overridden = apply_contact_models(&mut hand, &file.contacts, &bad)?;
    let model = &hand.model;

    let o = &file.object;
    let (x_wo, e_max) = object_pose(o, &bad)?;

    if file.contacts.is_empty() {
        return Err(bad("contact", "no [[contact]] entries".into()));
    }
    let (kind, shape_name) = object_kind_and_shape(o, &bad)?;
    check_object_fields(o, kind, shape_name, &bad)?;
    // The shape of a rigid or matrix object, built before its contacts (which lie on
    // it); a beam object's shape is built with its mechanics below.
    let (shape, mesh_repairs) = match shape_name {
        Some(name) if kind != "beam" => {
            let (sh, rep) = object_shape(name, o, path, &bad)?;
            (Some(sh), rep)
        }
        _ => (None, Vec::new()),
    };
    let Contacts {
        surface_points,
        fingers,
        x0_oc,
        mu,
        kp,
    } = contacts(
        &file.contacts,
        model,
        o,
        kind,
        shape.as_ref(),
        &overridden,
        &bad,
    )?;

    // Object model data and variants.
    let (object, variants) = match kind {
        "rigid" => (
            ObjectSpec::Rigid,
            vec![Variant {
                label: "rigid".into(),
                ..Variant::default()
            }],
        ),
        "matrix" => (
            matrix_object(o, fingers.len(), &x0_oc, &bad)?,
            vec![Variant {
                label: "matrix".into(),
                ..Variant::default()
            }],
        ),
        _ => beam_model(o, &x0_oc, &bad)?,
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

    let s = &file.squeeze;
    let mut settings = Settings::default();
    check_squeeze(s, model, &fingers, &mut settings, &bad)?;
    let a = &file.analysis;
    let rolling = analysis_rolling(a, shape.is_some(), &object, &bad)?;
    let linear = analysis_mode(a, &bad)?;
    analysis_tolerances(a, &x_wo, &x0_oc, &mut settings, &bad)?;
    let q_start = start_configuration(a, model, &src)?;

    let directions = directions(&file.directions, settings.alpha_cap, &bad)?;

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

/// The hand file the scenario names (relative to its folder): one that cannot be read
/// is this file's `hand` field's fault; errors inside a hand file that exists name that
/// file.
fn scenario_hand(file: &ScenarioFile, path: &Path, src: &Source) -> Result<LoadedHand> {
    let hand_path = path.parent().unwrap_or(Path::new(".")).join(&file.hand);
    load_hand(&hand_path).map_err(|e| match e {
        Error::Io { file, message } if file == hand_path => Error::input(
            src.clone(),
            "hand",
            format!("cannot read hand file {}: {message}", file.display()),
        ),
        other => other,
    })
}

/// A contact's own contact model (`contact`, `torsional_compliance`,
/// `friction_length`) overrides its finger's: each finger touches one contact, so
/// the scenario's copy of the finger takes it (an unknown or repeated finger is
/// reported with the contacts later). Returns, per contact, whether it set the kind
/// (`contact = ...`), which the soft-contact check names.
fn apply_contact_models(
    hand: &mut LoadedHand,
    contacts: &[ContactEntry],
    bad: &Bad,
) -> Result<Vec<bool>> {
    let mut overridden = vec![false; contacts.len()];
    for (i, c) in contacts.iter().enumerate() {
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
    Ok(overridden)
}

/// The object's pose X_WO (position in m, URDF roll-pitch-yaw in rad) and its energy
/// limit `e_max` (J; infinite when not given).
fn object_pose(o: &ObjectEntry, bad: &Bad) -> Result<(Isometry3<f64>, f64)> {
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
    Ok((x_wo, e_max))
}

/// The object's mechanics (`kind`) and the name of its surface shape: the shape is
/// independent of the mechanics, except that a beam's shape is the beam.
fn object_kind_and_shape<'a>(o: &'a ObjectEntry, bad: &Bad) -> Result<(&'a str, Option<&'a str>)> {
    let kind = o.kind.as_str();
    if !matches!(kind, "rigid" | "matrix" | "beam") {
        return Err(bad(
            "object.kind",
            format!("unknown kind '{kind}': expected \"rigid\", \"matrix\" or \"beam\""),
        ));
    }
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
    Ok((kind, shape_name))
}

/// A field of another kind of object would be silently ignored: refuse it, as an
/// unknown field is refused (a rigid object given a Young modulus is a mistake).
fn check_object_fields(
    o: &ObjectEntry,
    kind: &str,
    shape_name: Option<&str>,
    bad: &Bad,
) -> Result<()> {
    let mut given = [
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
    ]
    .into_iter()
    .chain(fe_fields_given(o));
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
    if let Some((name, _)) = given.find(|(name, set)| *set && !allowed.contains(name)) {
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
    Ok(())
}
