//! Reading a scenario's `[search]` table (TOML, SI units) into the planner's typed
//! search space ([`SearchSpace`], docs/model.md section 7). The planner itself reads no
//! file: this module turns the table into the space, then checks it against the
//! scenario ([`SearchSpace::check`]), every error naming the scenario file and the field
//! (`search.lambda`, `search.contact[1].x`, ...).
//!
//! ```toml
//! [search]
//! budget = 5000               # candidates evaluated in all (> 0)
//! seed = 1                    # integer >= 0
//! lambda = [5.0, 40.0]        # squeeze range, N (0 < min <= max); default: the scenario's
//! gain_scale = [0.5, 2.0]     # factor on the scenario's gains (0 < min <= max); default [1, 1]
//! gains = "per_finger"        # or "per_joint": one scale per finger in contact, or per joint
//! refine = 0.2                # fraction of the budget for local refinement (0 <= refine < 1)
//! [[search.contact]]          # per contact of the scenario, by finger name
//! finger = "f2"
//! x = [-0.14, -0.06]          # beam: axial interval in O, m (|x| <= length / 2)
//! sides = ["-y"]              # beam: allowed sides ("+y", "-y", "+z", "-z": outward normal in O)
//! ```
//!
//! Contacts not listed, and listed contacts without `x` or `sides`, keep the scenario's
//! placement. A range whose ends are equal fixes that parameter. Every field is
//! optional: `budget` defaults to 1000, `seed` to 0, `lambda` to the scenario's squeeze,
//! `gain_scale` to [1, 1] (the scenario's gains), `gains` to "per_finger", `refine` to
//! 0.2. Unknown fields are errors.

use crate::error::{Error, Result, Source};
use crate::io::Scenario;
use crate::planner::{ContactRange, GainMode, Interval, PoseRange, SearchSpace};
use crate::shape::{BoxFace, End, Patch, Region, Shape, beam_side_angle};

/// The search space of `scenario`'s `[search]` table, checked against the scenario;
/// errors name the scenario file and the field (`search.lambda`,
/// `search.contact[1].x`, ...).
pub fn search_space(scenario: &Scenario) -> Result<SearchSpace> {
    let src = Source::File(scenario.path.clone());
    let table = scenario.search.as_ref().ok_or_else(|| {
        Error::input(
            src.clone(),
            "search",
            "the scenario has no [search] table: the planner needs the ranges to search",
        )
    })?;
    let space = parse(scenario, table, &src)?;
    space.check(scenario, &src)?;
    Ok(space)
}

fn parse(scenario: &Scenario, table: &toml::Value, src: &Source) -> Result<SearchSpace> {
    let bad = |field: &str, msg: String| Error::input(src.clone(), field.to_string(), msg);
    let t = table
        .as_table()
        .ok_or_else(|| bad("search", "must be a table ([search])".into()))?;
    let mut space = SearchSpace::fixed(scenario);
    for (key, v) in t {
        let field = format!("search.{key}");
        match key.as_str() {
            "budget" => {
                let b = v
                    .as_integer()
                    .ok_or_else(|| bad(&field, format!("{v} is not an integer")))?;
                if b <= 0 {
                    return Err(bad(
                        &field,
                        format!("{b} must be at least 1 (candidates evaluated in all)"),
                    ));
                }
                space.budget = b as usize;
            }
            "seed" => {
                let s = v
                    .as_integer()
                    .ok_or_else(|| bad(&field, format!("{v} is not an integer")))?;
                if s < 0 {
                    return Err(bad(&field, format!("{s} must be >= 0")));
                }
                space.seed = s as u64;
            }
            "lambda" => space.lambda = interval(v).map_err(|m| bad(&field, m))?,
            "gain_scale" => space.gain_scale = interval(v).map_err(|m| bad(&field, m))?,
            "gains" => {
                space.gains = match v.as_str() {
                    Some("per_finger") => GainMode::PerFinger,
                    Some("per_joint") => GainMode::PerJoint,
                    _ => {
                        return Err(bad(
                            &field,
                            format!("{v} is not \"per_finger\" or \"per_joint\""),
                        ));
                    }
                }
            }
            "refine" => {
                let r = number(v).map_err(|m| bad(&field, m))?;
                space.refine = r;
            }
            "object_pose" => space.object_pose = Some(object_pose(scenario, v, src)?),
            "contact" => {
                let list = v.as_array().ok_or_else(|| {
                    bad(
                        &field,
                        "must be an array of tables ([[search.contact]])".into(),
                    )
                })?;
                for (r, c) in list.iter().enumerate() {
                    space
                        .contacts
                        .push(contact(c, r, src, scenario.shape.as_ref())?);
                }
            }
            other => {
                return Err(bad(
                    &field,
                    format!(
                        "unknown field '{other}': expected budget, seed, lambda, gain_scale, gains, refine, contact or object_pose"
                    ),
                ));
            }
        }
    }
    Ok(space)
}

fn contact(v: &toml::Value, r: usize, src: &Source, shape: Option<&Shape>) -> Result<ContactRange> {
    let bad = |f: &str, msg: String| {
        let field = if f.is_empty() {
            format!("search.contact[{r}]")
        } else {
            format!("search.contact[{r}].{f}")
        };
        Error::input(src.clone(), field, msg)
    };
    let t = v
        .as_table()
        .ok_or_else(|| bad("", "must be a table ([[search.contact]])".into()))?;
    let mut finger = None;
    let mut out = ContactRange {
        finger: String::new(),
        x: None,
        sides: None,
        region: None,
    };
    for (key, v) in t {
        match key.as_str() {
            "finger" => {
                finger = Some(
                    v.as_str()
                        .ok_or_else(|| bad("finger", format!("{v} is not a string")))?
                        .to_string(),
                )
            }
            "x" => out.x = Some(interval(v).map_err(|m| bad("x", m))?),
            "sides" => {
                let list = v.as_array().ok_or_else(|| {
                    bad(
                        "sides",
                        "must be an array of \"+y\", \"-y\", \"+z\", \"-z\"".into(),
                    )
                })?;
                let mut s = Vec::with_capacity(list.len());
                for (a, e) in list.iter().enumerate() {
                    let side = e.as_str().and_then(beam_side_angle).ok_or_else(|| {
                        bad(
                            &format!("sides[{a}]"),
                            format!("{e} is not one of \"+y\", \"-y\", \"+z\", \"-z\""),
                        )
                    })?;
                    s.push(side);
                }
                out.sides = Some(s);
            }
            "region" => {
                let list = v.as_array().ok_or_else(|| {
                    bad(
                        "region",
                        "must be an array of patches ([[search.contact.region]])".into(),
                    )
                })?;
                let mut patches = Vec::with_capacity(list.len());
                for (a, e) in list.iter().enumerate() {
                    let f = format!("region[{a}]");
                    patches.push(patch(shape, e).map_err(|m| bad(&f, m))?);
                }
                out.region = Some(Region { patches });
            }
            other => {
                return Err(bad(
                    other,
                    format!("unknown field '{other}': expected finger, x, sides or region"),
                ));
            }
        }
    }
    out.finger = finger.ok_or_else(|| bad("finger", "missing: the finger's name".into()))?;
    Ok(out)
}

/// `[search.object_pose]`: ranges `x`, `y`, `z` of p_WO (m, in W) and `rx`, `ry`, `rz`
/// of the rotation vector (rad, along W's axes, about the scenario's orientation);
/// coordinates not given keep the scenario's pose. Emptiness and bounds are checked
/// with the space ([`SearchSpace::check`]).
fn object_pose(scenario: &Scenario, v: &toml::Value, src: &Source) -> Result<PoseRange> {
    let bad = |f: &str, msg: String| {
        let field = if f.is_empty() {
            "search.object_pose".to_string()
        } else {
            format!("search.object_pose.{f}")
        };
        Error::input(src.clone(), field, msg)
    };
    let t = v
        .as_table()
        .ok_or_else(|| bad("", "must be a table ([search.object_pose])".into()))?;
    if t.is_empty() {
        return Err(bad(
            "",
            "gives no range: give x, y, z (m) or rx, ry, rz (rad), or leave the table out".into(),
        ));
    }
    let mut pose = PoseRange::fixed(scenario);
    for (key, v) in t {
        let slot = match key.as_str() {
            "x" => &mut pose.position[0],
            "y" => &mut pose.position[1],
            "z" => &mut pose.position[2],
            "rx" => &mut pose.rotation[0],
            "ry" => &mut pose.rotation[1],
            "rz" => &mut pose.rotation[2],
            other => {
                return Err(bad(
                    other,
                    format!(
                        "unknown field '{other}': expected x, y, z (p_WO, m) or rx, ry, rz (rotation vector, rad)"
                    ),
                ));
            }
        };
        *slot = interval(v).map_err(|m| bad(key, m))?;
    }
    Ok(pose)
}

/// A number (TOML float or integer).
fn number(v: &toml::Value) -> std::result::Result<f64, String> {
    match v {
        toml::Value::Float(f) => Ok(*f),
        toml::Value::Integer(i) => Ok(*i as f64),
        other => Err(format!("{other} is not a number")),
    }
}

/// `[min, max]`, two numbers (checked for order and finiteness by `resolve`).
fn interval(v: &toml::Value) -> std::result::Result<Interval, String> {
    let a = v
        .as_array()
        .filter(|a| a.len() == 2)
        .ok_or_else(|| format!("{v} is not a range [min, max] of two numbers"))?;
    Ok(Interval::new(number(&a[0])?, number(&a[1])?))
}

/// Three numbers `[x, y, z]`.
fn triple(v: &toml::Value) -> std::result::Result<[f64; 3], String> {
    let a = v
        .as_array()
        .filter(|a| a.len() == 3)
        .ok_or_else(|| format!("{v} is not three numbers [x, y, z]"))?;
    Ok([number(&a[0])?, number(&a[1])?, number(&a[2])?])
}

/// One patch of a `region` (a table), checked for its keys; ranges a patch leaves out
/// span the whole face, side, cap or dome of `shape`. Ranges are checked against the
/// surface when the region is prepared ([`PreparedRegion::new`]).
fn patch(shape: Option<&Shape>, v: &toml::Value) -> std::result::Result<Patch, String> {
    use std::f64::consts::{FRAC_PI_2, PI};
    let shape = shape.ok_or(
        "the object has no shape (object.shape): its contacts stay where [[contact]] puts them",
    )?;
    let t = v
        .as_table()
        .ok_or_else(|| format!("{v} is not a table (a patch of the surface)"))?;
    let kind = ["face", "angle", "h", "cap", "dome", "axis", "min", "centre"]
        .into_iter()
        .find(|k| t.contains_key(*k))
        .ok_or("a patch gives face (box), angle and h (side), cap, dome, axis and half_angle (sphere), min and max or centre and radius (mesh)")?;
    let allowed: &[&str] = match kind {
        "face" => &["face", "u", "v"],
        "angle" | "h" => &["angle", "h"],
        "cap" => &["cap", "r", "phi"],
        "dome" => &["dome", "elevation", "azimuth"],
        "axis" => &["axis", "half_angle"],
        "min" => &["min", "max"],
        _ => &["centre", "radius"],
    };
    if let Some(k) = t.keys().find(|k| !allowed.contains(&k.as_str())) {
        return Err(format!(
            "'{k}' does not go with '{kind}' in one patch (that patch takes {})",
            allowed.join(", ")
        ));
    }
    let range = |key: &str, default: [f64; 2]| -> std::result::Result<[f64; 2], String> {
        match t.get(key) {
            None => Ok(default),
            Some(v) => {
                let iv = interval(v).map_err(|m| format!("{key}: {m}"))?;
                Ok([iv.min, iv.max])
            }
        }
    };
    let end = |key: &str, axis: &str| -> std::result::Result<End, String> {
        let s = t[key].as_str().unwrap_or("");
        match s.strip_prefix(['+', '-']) {
            Some(a) if a == axis => Ok(if s.starts_with('+') {
                End::Plus
            } else {
                End::Minus
            }),
            _ => Err(format!(
                "{key}: {} is not \"+{axis}\" or \"-{axis}\"",
                t[key]
            )),
        }
    };
    let full = [-PI, PI];
    let mismatch = || format!("a '{kind}' patch does not apply to a {}", shape.kind());
    Ok(match kind {
        "face" => {
            let Shape::Box { half_extents: he } = shape else {
                return Err(mismatch());
            };
            let name = t["face"].as_str().unwrap_or("");
            let face = BoxFace::parse(name).ok_or_else(|| {
                format!(
                    "face: {} is not one of \"+x\", \"-x\", \"+y\", \"-y\", \"+z\", \"-z\"",
                    t["face"]
                )
            })?;
            let (a, b) = face.uv_axes();
            Patch::Face {
                face,
                u: range("u", [-he[a], he[a]])?,
                v: range("v", [-he[b], he[b]])?,
            }
        }
        "angle" | "h" => {
            let hh = match shape {
                Shape::Cylinder { half_height, .. } | Shape::Capsule { half_height, .. } => {
                    *half_height
                }
                Shape::Beam { length, .. } => 0.5 * length,
                _ => return Err(mismatch()),
            };
            Patch::Side {
                angle: range("angle", full)?,
                h: range("h", [-hh, hh])?,
            }
        }
        "cap" => {
            let (radius, axis) = match shape {
                Shape::Cylinder { radius, .. } => (*radius, "z"),
                Shape::Beam { radius, .. } => (*radius, "x"),
                _ => return Err(mismatch()),
            };
            Patch::Cap {
                end: end("cap", axis)?,
                r: range("r", [0.0, radius])?,
                phi: range("phi", full)?,
            }
        }
        "dome" => {
            if !matches!(shape, Shape::Capsule { .. }) {
                return Err(mismatch());
            }
            Patch::Dome {
                end: end("dome", "z")?,
                elevation: range("elevation", [0.0, FRAC_PI_2])?,
                azimuth: range("azimuth", full)?,
            }
        }
        "axis" => {
            if !matches!(shape, Shape::Sphere { .. }) {
                return Err(mismatch());
            }
            let half_angle = match t.get("half_angle") {
                None => PI,
                Some(v) => number(v).map_err(|m| format!("half_angle: {m}"))?,
            };
            Patch::Cone {
                axis: triple(&t["axis"]).map_err(|m| format!("axis: {m}"))?,
                half_angle,
            }
        }
        "min" => {
            if !matches!(shape, Shape::Mesh(_)) {
                return Err(mismatch());
            }
            let max = t
                .get("max")
                .ok_or("max: missing (the box's upper corner in O, m)")?;
            Patch::WithinBox {
                min: triple(&t["min"]).map_err(|m| format!("min: {m}"))?,
                max: triple(max).map_err(|m| format!("max: {m}"))?,
            }
        }
        _ => {
            if !matches!(shape, Shape::Mesh(_)) {
                return Err(mismatch());
            }
            let radius = t
                .get("radius")
                .ok_or("radius: missing (the ball's radius, m)")?;
            Patch::WithinBall {
                centre: triple(&t["centre"]).map_err(|m| format!("centre: {m}"))?,
                radius: number(radius).map_err(|m| format!("radius: {m}"))?,
            }
        }
    })
}
