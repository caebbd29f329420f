//! The object's mechanics as the file gives them: a matrix object's compliance and a
//! beam's section, length and variants (m, Pa), checked by the library's own
//! constructors so a file obeys the rules a library user does.

use super::*;

/// A matrix object's compliance C_obj (3 per contact), given as the matrix or as a
/// stiffness block per contact, checked by the library's own construction.
pub(super) fn matrix_object(
    o: &ObjectEntry,
    n_contacts: usize,
    x0_oc: &[Isometry3<f64>],
    bad: &Bad,
) -> Result<ObjectSpec> {
    let m = 3 * n_contacts;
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
        let om = ObjectModel::from_contact_stiffness(x0_oc.to_vec(), &blocks)
            .map_err(|e| bad("object.contact_stiffness", e.to_string()))?;
        om.c_obj.expect("matrix object")
    } else {
        return Err(bad(
            "object.compliance",
            "a matrix object needs compliance or contact_stiffness".into(),
        ));
    };
    ObjectModel::matrix(x0_oc.to_vec(), c.clone())
        .map_err(|e| bad("object.compliance", e.to_string()))?;
    Ok(ObjectSpec::Matrix(c))
}

/// A beam object's mechanics and its variants (one per Young modulus or material): its
/// section and length, the FE rod where asked for, and every variant's beam built on
/// the contacts' layout.
pub(super) fn beam_model(
    o: &ObjectEntry,
    x0_oc: &[Isometry3<f64>],
    bad: &Bad,
) -> Result<(ObjectSpec, Vec<Variant>)> {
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
    let variants = beam_variants(o, bad)?;
    let fe = fe_rod_spec(o, d, length, &variants, x0_oc, bad)?;
    if fe.is_none() {
        check_beam_variants(o, &variants, x0_oc, j_z, bad)?;
    }
    Ok((ObjectSpec::Beam { j_z, length, fe }, variants))
}

/// A beam's variants, the given Young moduli (Pa) first, then the named materials;
/// at least one.
pub(super) fn beam_variants(o: &ObjectEntry, bad: &Bad) -> Result<Vec<Variant>> {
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
                let known: Vec<&str> = crate::object::MATERIALS.iter().map(|m| m.0).collect();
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
    Ok(variants)
}

/// The paper's beam model: the layout must be one the beam model covers, and every
/// variant's beam buildable: the same checks the library makes, named by this file's
/// fields.
pub(super) fn check_beam_variants(
    o: &ObjectEntry,
    variants: &[Variant],
    x0_oc: &[Isometry3<f64>],
    j_z: f64,
    bad: &Bad,
) -> Result<()> {
    let n_given = o.young_modulus.as_ref().map_or(0, |e| e.to_vec().len());
    for (k, v) in variants.iter().enumerate() {
        let e = v.young_modulus.unwrap_or(f64::NAN);
        if let Err(err) = ObjectModel::beam(x0_oc.to_vec(), e, j_z) {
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
    Ok(())
}
