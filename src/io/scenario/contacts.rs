//! The `[[contact]]` entries, one after another: where each finger touches the object
//! (its frame X_OC, m), how it slips and what its joints push with, each error naming
//! the contact (`contact[2].x`).

use super::*;
use crate::hand::HandModel;

/// What the `[[contact]]` entries give, in their order.
pub(super) struct Contacts {
    pub(super) surface_points: Vec<SurfacePoint>,
    pub(super) fingers: Vec<usize>,
    pub(super) x0_oc: Vec<Isometry3<f64>>,
    pub(super) mu: Vec<f64>,
    pub(super) kp: Vec<f64>,
}

/// Every contact in turn, all of one contact's checks before the next's: its finger,
/// whether the object takes its contact model, its frame X_OC, its friction
/// coefficient and its finger's gains (the hand's, where a contact does not set them).
pub(super) fn contacts(
    entries: &[ContactEntry],
    model: &HandModel,
    o: &ObjectEntry,
    kind: &str,
    shape: Option<&Shape>,
    overridden: &[bool],
    bad: &Bad,
) -> Result<Contacts> {
    let mut surface_points = Vec::new();
    let mut fingers = Vec::new();
    let mut x0_oc = Vec::new();
    let mut mu = Vec::new();
    let mut kp = model.kp.clone();
    for (i, c) in entries.iter().enumerate() {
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
            beam_contact(c, o, &field, &mut surface_points, bad)?
        } else if let Some(sh) = shape {
            let sp = surface_contact(sh, c, &field, bad)?;
            surface_points.push(sp);
            surface_frame(sh, &sp).map_err(|e| relabel(e, &field("point"), bad))?
        } else {
            point_contact(c, kind, &field, bad)?
        };
        x0_oc.push(frame);
        let m = c.mu.unwrap_or(model.fingers[k].pad.mu);
        if !m.is_finite() || m < 0.0 {
            return Err(bad(&field("mu"), format!("{m} must be finite and >= 0")));
        }
        mu.push(m);
        contact_gains(c, &model.fingers[k], &field, &mut kp, bad)?;
    }
    Ok(Contacts {
        surface_points,
        fingers,
        x0_oc,
        mu,
        kp,
    })
}

/// A beam contact's frame X_OC, from its axial position `x` (m, on the beam) and its
/// side or angle, on the surface at the beam's radius; its surface point is pushed to
/// `surface_points`.
pub(super) fn beam_contact(
    c: &ContactEntry,
    o: &ObjectEntry,
    field: &dyn Fn(&str) -> String,
    surface_points: &mut Vec<SurfacePoint>,
    bad: &Bad,
) -> Result<Isometry3<f64>> {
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
            "a beam contact is given by x and side (or x and angle), not point/normal".into(),
        ));
    }
    let x = c.x.ok_or_else(|| {
        bad(
            &field("x"),
            "missing: the axial position on the beam (m)".into(),
        )
    })?;
    let (out, angle) = beam_contact_direction(c, field, bad)?;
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
    Ok(contact_frame(
        Point3::from(Vector3::new(x, 0.0, 0.0) + out * radius),
        &-out,
        &Vector3::x(),
    ))
}

/// The frame X_OC of a contact on an object without a shape: given by its point (m)
/// and inward normal in O, the only coordinates such an object has.
pub(super) fn point_contact(
    c: &ContactEntry,
    kind: &str,
    field: &dyn Fn(&str) -> String,
    bad: &Bad,
) -> Result<Isometry3<f64>> {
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
    Ok(contact_frame(Point3::from(p), &nv, &hint))
}

/// A contact's own proportional gains `kp` (N m/rad, N/m for prismatic joints), one per
/// own joint variable of its finger, written over the hand's in `kp`.
pub(super) fn contact_gains(
    c: &ContactEntry,
    finger: &crate::hand::Finger,
    field: &dyn Fn(&str) -> String,
    kp: &mut [f64],
    bad: &Bad,
) -> Result<()> {
    if let Some(g) = &c.kp {
        let own = &finger.own_vars;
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
    Ok(())
}
