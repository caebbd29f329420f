//! The `[[variant]]` tables: a study's columns as overrides of the scenario's named
//! parameters, checked as the object's own fields are.

use super::*;

/// The columns of `[[variant]]` tables: each overrides the named parameters of the
/// scenario (`young_modulus` or `material` for a beam of the paper's model, `lambda`,
/// `mu_scale`); `base` are the object's own columns, whose first gives the Young
/// modulus a variant does not override. Errors name `variant[k].<field>`.
pub(super) fn variant_overrides(
    entries: &[VariantEntry],
    object: &ObjectSpec,
    base: &[Variant],
    x0_oc: &[Isometry3<f64>],
    kind: &str,
    bad: &dyn Fn(&str, String) -> Error,
) -> Result<Vec<Variant>> {
    let mut out = Vec::with_capacity(entries.len());
    for (k, v) in entries.iter().enumerate() {
        let field = |f: &str| format!("variant[{k}].{f}");
        let mut words = Vec::new();
        let mut e = base[0].young_modulus;
        let named = match (v.young_modulus, &v.material) {
            (Some(_), Some(_)) => {
                return Err(bad(
                    &field("material"),
                    "give young_modulus or material, not both".into(),
                ));
            }
            (Some(y), None) => {
                if let Some(m) = normal_positive_problem(y) {
                    return Err(bad(&field("young_modulus"), format!("{} Pa {m}", show(y))));
                }
                words.push(format!("E = {} GPa", y / 1e9));
                Some((y, "young_modulus"))
            }
            (None, Some(name)) => {
                let y = material_young_modulus(name).ok_or_else(|| {
                    let known: Vec<&str> = crate::object::MATERIALS.iter().map(|m| m.0).collect();
                    bad(
                        &field("material"),
                        format!("unknown material '{name}': known are {known:?}"),
                    )
                })?;
                words.push(format!("{name} (E = {} GPa)", y / 1e9));
                Some((y, "material"))
            }
            (None, None) => None,
        };
        if let Some((y, f)) = named {
            match object {
                ObjectSpec::Beam { j_z, fe: None, .. } => {
                    ObjectModel::beam(x0_oc.to_vec(), y, *j_z)
                        .map_err(|err| bad(&field(f), err.to_string()))?;
                }
                ObjectSpec::Beam { fe: Some(_), .. } => {
                    return Err(bad(
                        &field(f),
                        "the FE rod takes its moduli from object.young_modulus or object.material (one rod per modulus)".into(),
                    ));
                }
                _ => {
                    return Err(bad(
                        &field(f),
                        format!(
                            "a {kind} object has no Young modulus (only a beam's is a parameter)"
                        ),
                    ));
                }
            }
            e = Some(y);
        }
        if let Some(l) = v.lambda {
            if !(l.is_finite() && l > 0.0) {
                return Err(bad(
                    &field("lambda"),
                    format!("{l} N must be finite and > 0"),
                ));
            }
            words.push(format!("lambda = {l} N"));
        }
        if let Some(m) = v.mu_scale {
            if !(m.is_finite() && m >= 0.0) {
                return Err(bad(
                    &field("mu_scale"),
                    format!("{m} must be finite and >= 0"),
                ));
            }
            words.push(format!("mu x {m}"));
        }
        let label = match &v.label {
            Some(l) => l.clone(),
            None if words.is_empty() => base[0].label.clone(),
            None => words.join(", "),
        };
        out.push(Variant {
            label,
            young_modulus: e,
            lambda: v.lambda,
            mu_scale: v.mu_scale,
        });
    }
    Ok(out)
}
