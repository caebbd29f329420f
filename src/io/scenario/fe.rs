//! The finite-element rod (docs/model.md section 11.2) as a scenario gives it: the
//! fields `model`, `elements`, `accuracy`, `inner_diameter`, `poisson_ratio`, `shear`
//! of a beam.

use super::*;

/// The object model of a beam of Young modulus `e` (Pa): the FE rod when `fe` is
/// given, the paper's beam of second moment `j_z` (m^4) otherwise.
pub fn beam_object(
    x0_oc: Vec<Isometry3<f64>>,
    e: f64,
    j_z: f64,
    fe: Option<&RodSpec>,
) -> std::result::Result<ObjectModel, ObjectError> {
    match fe {
        Some(spec) => spec.object(x0_oc, e),
        None => ObjectModel::beam(x0_oc, e, j_z),
    }
}

/// The scenario field an FE rod error blames.
pub(super) fn fe_rod_field(r: &FeRodError) -> String {
    match r {
        FeRodError::Size { field, .. } => match *field {
            "length" => "object.length".into(),
            "inner_diameter" => "object.inner_diameter".into(),
            _ => "object.diameter".into(),
        },
        FeRodError::TubeInner { .. } => "object.inner_diameter".into(),
        FeRodError::Modulus { .. } | FeRodError::Singular | FeRodError::Overflow => {
            "object.young_modulus".into()
        }
        FeRodError::PoissonRatio { .. } => "object.poisson_ratio".into(),
        FeRodError::Elements { .. } => "object.elements".into(),
        FeRodError::AccuracyNotReached { .. } => "object.accuracy".into(),
        FeRodError::AllowableStress { .. } => "object.allowable_stress".into(),
        FeRodError::ContactCount { .. } | FeRodError::OneSided => "contact".into(),
        FeRodError::OffRod { contact, .. }
        | FeRodError::OffSurface { contact, .. }
        | FeRodError::NotInwardNormal { contact } => format!("contact[{contact}]"),
    }
}

/// The object fields that only the FE rod (`model = "fe"`) reads, each with whether the
/// file gives it: one list for the check that refuses them on other objects and the
/// one that refuses them on the paper's beam.
pub(super) fn fe_fields_given(o: &ObjectEntry) -> [(&'static str, bool); 6] {
    [
        ("elements", o.elements.is_some()),
        ("accuracy", o.accuracy.is_some()),
        ("shear", o.shear.is_some()),
        ("inner_diameter", o.inner_diameter.is_some()),
        ("poisson_ratio", o.poisson_ratio.is_some()),
        ("allowable_stress", o.allowable_stress.is_some()),
    ]
}

/// The FE rod of a beam entry, `None` for the paper's model (`model` absent or
/// "paper"; then no FE field may be given). Every variant's rod is built on the
/// layout, so a file is checked by the library's rules.
pub(super) fn fe_rod_spec(
    o: &ObjectEntry,
    diameter: f64,
    length: f64,
    variants: &[Variant],
    x0_oc: &[Isometry3<f64>],
    bad: &dyn Fn(&str, String) -> Error,
) -> Result<Option<RodSpec>> {
    match o.model.as_deref() {
        Some("paper") => {
            for (name, set) in fe_fields_given(o) {
                if set {
                    return Err(bad(
                        &format!("object.{name}"),
                        "applies to model = \"fe\" only (the paper's beam takes diameter or j_z)"
                            .into(),
                    ));
                }
            }
            return Ok(None);
        }
        None | Some("fe") => {}
        Some(m) => {
            return Err(bad(
                "object.model",
                format!("'{m}' is not \"paper\" or \"fe\""),
            ));
        }
    }
    if o.j_z.is_some() {
        let why = if o.model.is_none() {
            "j_z is the paper's beam's (add model = \"paper\"); the FE rod, the default, takes its section from diameter (and inner_diameter)"
        } else {
            "the FE rod takes its section from diameter (and inner_diameter), not j_z"
        };
        return Err(bad("object.j_z", why.into()));
    }
    let shape = match o.inner_diameter {
        None => SectionShape::Circle { d: diameter },
        Some(inner) => SectionShape::Tube {
            outer: diameter,
            inner,
        },
    };
    let (allowable_stress, material_stress) = match &o.allowable_stress {
        None => (None, Vec::new()),
        Some(AllowableEntry::Pa(v)) => (Some(*v), Vec::new()),
        Some(AllowableEntry::Named(m)) if m == "material" => {
            let names = o.material.as_ref().map(|m| m.to_vec()).unwrap_or_default();
            if o.young_modulus.is_some() || names.is_empty() {
                return Err(bad(
                    "object.allowable_stress",
                    "\"material\" takes each named material's allowable stress: give the variants by material, not young_modulus".into(),
                ));
            }
            let pairs = names
                .iter()
                .filter_map(|n| {
                    Some((
                        material_young_modulus(n)?,
                        crate::object::fe_rod::material_allowable_stress(n)?,
                    ))
                })
                .collect();
            (None, pairs)
        }
        Some(AllowableEntry::Named(m)) => {
            return Err(bad(
                "object.allowable_stress",
                format!("'{m}' is not a stress in Pa or \"material\""),
            ));
        }
    };
    let spec = RodSpec {
        length,
        shape,
        poisson_ratio: o.poisson_ratio.unwrap_or(POISSON_DEFAULT),
        elements: ELEMENTS_DEFAULT,
        allowable_stress,
        material_stress,
        shear: o.shear.unwrap_or(false),
    };
    let mut spec = spec;
    spec.elements = match (o.elements, o.accuracy) {
        (Some(_), Some(_)) => {
            return Err(bad(
                "object.accuracy",
                "give elements or accuracy, not both (accuracy picks the element count)".into(),
            ));
        }
        (Some(n), None) => n,
        (None, None) => ELEMENTS_DEFAULT,
        (None, Some(acc)) => {
            if !(acc.is_finite() && (ACCURACY_MIN..1.0).contains(&acc)) {
                return Err(bad(
                    "object.accuracy",
                    format!("{acc} must be in [{ACCURACY_MIN:e}, 1) (a relative change)"),
                ));
            }
            // The count is picked on the stiffest variant's rod and the layout; the
            // criterion is relative, so it does not depend on E (docs/model.md 11.2).
            let e = variants
                .iter()
                .filter_map(|v| v.young_modulus)
                .next()
                .unwrap_or(f64::NAN);
            match spec.elements_for_accuracy(e, x0_oc, acc) {
                Ok(n) => n,
                Err(err @ FeRodError::AccuracyNotReached { .. }) => {
                    return Err(bad("object.accuracy", err.to_string()));
                }
                Err(err) => return Err(bad(&fe_rod_field(&err), err.to_string())),
            }
        }
    };
    for (k, v) in variants.iter().enumerate() {
        let e = v.young_modulus.unwrap_or(f64::NAN);
        if let Err(err) = spec.object(x0_oc.to_vec(), e) {
            let n_given = o.young_modulus.as_ref().map_or(0, |e| e.to_vec().len());
            let field = match &err {
                ObjectError::FeRod(FeRodError::Modulus { .. } | FeRodError::Singular)
                    if k >= n_given =>
                {
                    format!("object.material[{}]", k - n_given)
                }
                ObjectError::FeRod(FeRodError::Modulus { .. } | FeRodError::Singular) => {
                    format!("object.young_modulus[{k}]")
                }
                ObjectError::FeRod(r) => fe_rod_field(r),
                _ => "object".into(),
            };
            return Err(bad(&field, err.to_string()));
        }
    }
    Ok(Some(spec))
}
