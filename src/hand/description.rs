//! The hand description file: a small TOML sidecar next to a URDF that names the URDF
//! and, per finger, what URDF cannot say (pad geometry and compliance, servo gains,
//! friction). Units are SI.
//!
//! ```toml
//! name = "paper_hand"
//! urdf = "paper_hand.urdf"             # relative to this file
//!
//! [[finger]]
//! name = "f1"
//! base = "palm"                        # link the finger is mounted on
//! tip = "f1_distal"                    # link the pad is fixed in
//! tip_offset = [0.0, 0.0, 0.03]        # pad centre in the tip link, m
//! pad_radius = 0.008                   # m
//! pad_compliance = { normal = 2.0e-5, tangential = 1.0e-5 }   # m/N
//! kp = [3.0, 3.0, 3.0]                 # N m/rad (N/m for prismatic), one per joint of the finger
//! mu = 0.8
//! structural_compliance = 1.0e-6      # m/N, optional (default 0: rigid links)
//! contact = "soft"                     # optional: "point" (default) or "soft"
//! torsional_compliance = 0.5           # rad/(N m), soft contacts only
//! friction_length = 0.004              # m, soft contacts only
//! ```
//!
//! A soft-finger contact (docs/model.md section 11.3) also transmits a moment about
//! its normal, limited by sqrt(f_x^2 + f_y^2 + (m_n / e)^2) <= mu f_z with
//! e = `friction_length`; its pad twists by `torsional_compliance` per N m.
//!
//! `kp` has one gain per movable, non-mimic joint of the finger's chain, base to tip. A
//! mimic joint follows its source and has no gain of its own.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::model::{HandModel, JointKind, MAX_FINGERS, MAX_LENGTH, Pad};
use super::urdf::{FingerSpec, build_hand, read_urdf};
use crate::error::{Error, Result, Source};
use crate::fsio::read_text;

/// Largest pad compliance accepted, m/N: a pad that gives 1 m per N holds nothing
/// (real pads: 1e-6 to 1e-3 m/N).
pub const MAX_PAD_COMPLIANCE: f64 = 1.0;

/// Largest friction coefficient accepted: rubber on rubber reaches 2 to 3.
pub const MAX_MU: f64 = 100.0;

/// Largest servo gain accepted, N m/rad or N/m: real finger servos have 1 to 1e4;
/// the bound keeps the stiffness sums of the grasp finite.
pub const MAX_GAIN: f64 = 1e9;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct HandFile {
    name: String,
    urdf: PathBuf,
    #[serde(rename = "finger")]
    fingers: Vec<FingerEntry>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct FingerEntry {
    name: String,
    base: String,
    tip: String,
    tip_offset: [f64; 3],
    pad_radius: f64,
    pad_compliance: PadCompliance,
    kp: Vec<f64>,
    mu: f64,
    #[serde(default)]
    structural_compliance: f64,
    #[serde(default)]
    contact: Option<String>,
    #[serde(default)]
    torsional_compliance: Option<f64>,
    #[serde(default)]
    friction_length: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct PadCompliance {
    normal: f64,
    tangential: f64,
}

/// A loaded hand: the model, and where it came from.
#[derive(Debug, Clone)]
pub struct LoadedHand {
    /// The hand model built from the file and its URDF.
    pub model: HandModel,
    /// The hand description file.
    pub path: PathBuf,
    /// The URDF it names.
    pub urdf_path: PathBuf,
}

/// Read a TOML file into `T`, with errors naming the file, the line and the field.
pub fn read_toml<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T> {
    parse_toml(&read_text(path)?, path)
}

/// Parse the TOML `text` of the file `path` into `T`, with errors naming the file, the
/// line and the field.
pub fn parse_toml<T: serde::de::DeserializeOwned>(text: &str, path: &Path) -> Result<T> {
    toml::from_str(text).map_err(|e| {
        let at = e
            .span()
            .map(|s| toml_location(text, s.start))
            .unwrap_or_else(|| "TOML".to_string());
        Error::input(path, at, e.message().trim().to_string())
    })
}

/// Where byte `start` of a TOML text is, for people: the line number, the table it is
/// in (`finger[1]` for the second `[[finger]]`) and the line itself, since the parser's
/// message alone often does not name the key ("invalid type: string, expected f64").
fn toml_location(text: &str, start: usize) -> String {
    let before = text.get(..start.min(text.len())).unwrap_or(text);
    let line_no = before.matches('\n').count() + 1;
    let mut table: Option<String> = None;
    let mut seen: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    for l in text.lines().take(line_no) {
        let l = l.split('#').next().unwrap_or("").trim();
        let header = |open: &str, close: &str| {
            l.strip_prefix(open)
                .and_then(|r| r.strip_suffix(close))
                .map(str::trim)
                .filter(|n| !n.is_empty() && !n.contains(['[', ']', ',', '=']))
                .map(str::to_string)
        };
        if let Some(name) = header("[[", "]]") {
            let n = seen.entry(name.clone()).or_insert(0);
            table = Some(format!("{name}[{n}]"));
            *n += 1;
        } else if let Some(name) = header("[", "]") {
            table = Some(name);
        }
    }
    let line = excerpt(text, start.min(text.len()));
    match table {
        Some(t) => format!("line {line_no} (in {t}): `{line}`"),
        None => format!("line {line_no}: `{line}`"),
    }
}

/// Widest excerpt of a line quoted in an error, in bytes on each side of the error: a
/// 16 MiB file on one line must not become a 16 MiB message.
const EXCERPT_HALF_WIDTH: usize = 60;

/// The line of `text` around byte `at`, trimmed, cut to [`EXCERPT_HALF_WIDTH`] bytes
/// on each side of `at` (at character boundaries) with "..." where it was cut.
fn excerpt(text: &str, mut at: usize) -> String {
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let begin = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let end = text[at..].find('\n').map_or(text.len(), |i| at + i);
    let mut lo = at.saturating_sub(EXCERPT_HALF_WIDTH).max(begin);
    while !text.is_char_boundary(lo) {
        lo -= 1;
    }
    let mut hi = (at + EXCERPT_HALF_WIDTH).min(end);
    while !text.is_char_boundary(hi) {
        hi += 1;
    }
    let mut s = text[lo..hi].trim().to_string();
    if lo > begin {
        s.insert_str(0, "...");
    }
    if hi < end {
        s.push_str("...");
    }
    s
}

/// Load a hand description file and the URDF it names, validating every value.
pub fn load_hand(path: &Path) -> Result<LoadedHand> {
    parse_hand(&read_text(path)?, path)
}

/// Parse the hand description `text` of the file `path` (named in errors; its folder
/// is where the URDF path is resolved) and load the URDF it names, validating every
/// value.
pub fn parse_hand(text: &str, path: &Path) -> Result<LoadedHand> {
    let file: HandFile = parse_toml(text, path)?;
    let src = Source::from(path);
    let bad = |field: String, msg: String| Error::input(src.clone(), field, msg);
    if file.name.trim().is_empty() {
        return Err(bad("name".into(), "is empty: give the hand a name".into()));
    }
    if file.fingers.is_empty() {
        return Err(bad(
            "finger".into(),
            "the hand has no [[finger]] entries".into(),
        ));
    }
    if file.fingers.len() > MAX_FINGERS {
        return Err(bad(
            "finger".into(),
            format!(
                "{} [[finger]] entries: a hand may have at most {MAX_FINGERS}",
                file.fingers.len()
            ),
        ));
    }
    let mut specs = Vec::with_capacity(file.fingers.len());
    let mut contacts = Vec::with_capacity(file.fingers.len());
    for (i, f) in file.fingers.iter().enumerate() {
        let ff = format!("finger[{i}]");
        // Scenarios and the planner name fingers: an empty or repeated name could not
        // be told apart there. Checked here, so the error names this file, not the URDF.
        if f.name.trim().is_empty() {
            return Err(bad(
                format!("{ff}.name"),
                "is empty: give the finger a name".into(),
            ));
        }
        if let Some(prev) = file.fingers[..i].iter().position(|p| p.name == f.name) {
            return Err(bad(
                format!("{ff}.name"),
                format!(
                    "finger name '{}' is used twice (also by finger[{prev}])",
                    f.name
                ),
            ));
        }
        for (name, v) in [
            ("tip_offset[0]", f.tip_offset[0]),
            ("tip_offset[1]", f.tip_offset[1]),
            ("tip_offset[2]", f.tip_offset[2]),
        ] {
            if !v.is_finite() {
                return Err(bad(
                    format!("{ff}.{name}"),
                    format!("{v} is not a finite length (m)"),
                ));
            }
            if v.abs() > MAX_LENGTH {
                return Err(bad(
                    format!("{ff}.{name}"),
                    format!(
                        "{v:e} m is beyond {MAX_LENGTH:e} m in magnitude; a pad centre is near its tip link (unit error?)"
                    ),
                ));
            }
        }
        // Upper bounds far above any real hand, so that sums and products of these
        // in the grasp quantities stay finite.
        for (name, v, unit, max) in [
            ("pad_radius", f.pad_radius, "m", MAX_LENGTH),
            (
                "pad_compliance.normal",
                f.pad_compliance.normal,
                "m/N",
                MAX_PAD_COMPLIANCE,
            ),
            (
                "pad_compliance.tangential",
                f.pad_compliance.tangential,
                "m/N",
                MAX_PAD_COMPLIANCE,
            ),
            ("mu", f.mu, "(dimensionless)", MAX_MU),
            (
                "structural_compliance",
                f.structural_compliance,
                "m/N",
                MAX_PAD_COMPLIANCE,
            ),
        ] {
            if !v.is_finite() || v < 0.0 {
                return Err(bad(
                    format!("{ff}.{name}"),
                    format!("{v} must be finite and >= 0 {unit}"),
                ));
            }
            if v > max {
                return Err(bad(
                    format!("{ff}.{name}"),
                    format!("{v:e} {unit} is above the largest accepted, {max:e} {unit}"),
                ));
            }
        }
        contacts.push(contact_model(f, &ff).map_err(|(field, m)| bad(field, m))?);
        specs.push(FingerSpec {
            name: f.name.clone(),
            base_link: f.base.clone(),
            tip_link: f.tip.clone(),
            pad: Pad {
                p_tpad: f.tip_offset,
                radius: f.pad_radius,
                c_normal: f.pad_compliance.normal,
                c_tangential: f.pad_compliance.tangential,
                mu: f.mu,
            },
        });
    }
    let urdf_path = path.parent().unwrap_or(Path::new(".")).join(&file.urdf);
    let robot = read_urdf(&urdf_path).map_err(|e| match e {
        // Name the field that points at the missing file, not just the file.
        Error::Io { file, message } => Error::input(
            src.clone(),
            "urdf",
            format!("cannot read URDF {}: {message}", file.display()),
        ),
        e => e,
    })?;
    let mut model = build_hand(
        &file.name,
        &robot,
        &Source::from(urdf_path.as_path()),
        &specs,
        &|i| format!("finger[{i}]"),
    )
    .map_err(|e| match e {
        // A finger's base or tip that the URDF does not have is this file's field
        // (the URDF is named in the message); errors of the URDF's own joints and
        // links stay the URDF's.
        Error::Input { field, message, .. } if field.starts_with("finger[") => Error::input(
            src.clone(),
            field,
            format!("{message} (URDF {})", urdf_path.display()),
        ),
        e => e,
    })?;
    for ((f, entry), contact) in model.fingers.iter_mut().zip(&file.fingers).zip(contacts) {
        f.structural_compliance = entry.structural_compliance;
        f.contact = contact;
    }
    // Gains: one per owned variable, in chain order.
    let mut owner: Vec<Option<usize>> = vec![None; model.nq()];
    for (i, (f, entry)) in model.fingers.iter().zip(&file.fingers).enumerate() {
        let ff = format!("finger[{i}].kp");
        if entry.kp.len() != f.own_vars.len() {
            // The first names only: a hostile chain can have 100,000 joints.
            let mut names: Vec<&str> = f
                .own_vars
                .iter()
                .take(10)
                .map(|&v| model.joints[v].name.as_str())
                .collect();
            if f.own_vars.len() > 10 {
                names.push("...");
            }
            return Err(bad(
                ff,
                format!(
                    "expected {} gains (one per movable non-mimic joint: {:?}), got {}",
                    f.own_vars.len(),
                    names,
                    entry.kp.len()
                ),
            ));
        }
        for (j, (&v, &kp)) in f.own_vars.iter().zip(&entry.kp).enumerate() {
            let unit = match model.joints[v].kind {
                JointKind::Revolute => "N m/rad",
                JointKind::Prismatic => "N/m",
            };
            let kind = match model.joints[v].kind {
                JointKind::Revolute => "revolute",
                JointKind::Prismatic => "prismatic",
            };
            // The analysis's own rule for gains first, so that a gain it would refuse (a
            // subnormal one, whose compliance 1/k_p is infinite) is refused here, naming
            // this file and field; then the load-time bound that keeps sums finite.
            let problem = crate::analysis::validate::gain_problem(kp)
                .map(str::to_string)
                .or_else(|| {
                    (kp > MAX_GAIN).then(|| format!("must be at most {MAX_GAIN:e} {unit}"))
                });
            if let Some(m) = problem {
                return Err(bad(
                    format!("{ff}[{j}]"),
                    format!(
                        "gain {} {unit} of {kind} joint '{}' {m}",
                        crate::analysis::validate::show(kp),
                        model.joints[v].name
                    ),
                ));
            }
            if let Some(prev) = owner[v] {
                return Err(bad(
                    ff,
                    format!(
                        "joint '{}' is on the chains of fingers '{}' and '{}'; give each joint to one finger",
                        model.joints[v].name, file.fingers[prev].name, entry.name
                    ),
                ));
            }
            owner[v] = Some(i);
            model.kp[v] = kp;
        }
    }
    if let Some(v) = owner.iter().position(|o| o.is_none()) {
        return Err(bad(
            "finger".into(),
            format!(
                "joint '{}' drives a finger (through a mimic joint) but lies on no finger's chain, so it has no gain",
                model.joints[v].name
            ),
        ));
    }
    Ok(LoadedHand {
        model,
        path: path.to_path_buf(),
        urdf_path,
    })
}

/// Largest torsional compliance accepted, rad/(N m): a pad that twists a radian per
/// 1 mN m holds no moment (real pads: 1e-2 to 10 rad/(N m)).
const MAX_TORSIONAL_COMPLIANCE: f64 = 1.0e3;

/// Largest torsional friction length accepted, m: of the order of a pad's contact
/// patch (millimetres); 0.1 m is a unit error.
const MAX_FRICTION_LENGTH: f64 = 0.1;

/// The contact model of a finger entry (`ff` is its field prefix, `finger[i]`), or the
/// field and what is wrong with it.
fn contact_model(
    f: &FingerEntry,
    ff: &str,
) -> std::result::Result<crate::contact::ContactModel, (String, String)> {
    use crate::contact::ContactModel;
    match f.contact.as_deref() {
        None | Some("point") => {
            for (name, v) in [
                ("torsional_compliance", f.torsional_compliance),
                ("friction_length", f.friction_length),
            ] {
                if v.is_some() {
                    return Err((
                        format!("{ff}.{name}"),
                        "is only meaningful for a soft-finger contact: add contact = \"soft\" or remove it".into(),
                    ));
                }
            }
            Ok(ContactModel::Point)
        }
        Some("soft") => {
            let c_r = f.torsional_compliance.ok_or_else(|| {
                (
                    format!("{ff}.torsional_compliance"),
                    "is missing: a soft-finger contact needs the pad's torsional compliance (rad/(N m))".to_string(),
                )
            })?;
            let e = f.friction_length.ok_or_else(|| {
                (
                    format!("{ff}.friction_length"),
                    "is missing: a soft-finger contact needs its torsional friction length e (m), about 2/3 of the contact patch's radius".to_string(),
                )
            })?;
            soft_model(c_r, e, ff)
        }
        Some(other) => Err((
            format!("{ff}.contact"),
            format!("unknown contact model '{other}': expected \"point\" or \"soft\""),
        )),
    }
}

/// A soft-finger contact model with torsional compliance `c_r` (rad/(N m)) and friction
/// length `e` (m), checked; `ff` is the field prefix of both (a hand file's
/// `finger[i]`, a scenario's `contact[i]`).
fn soft_model(
    c_r: f64,
    e: f64,
    ff: &str,
) -> std::result::Result<crate::contact::ContactModel, (String, String)> {
    if !c_r.is_finite() || c_r < 0.0 {
        return Err((
            format!("{ff}.torsional_compliance"),
            format!("{c_r} must be finite and >= 0 rad/(N m)"),
        ));
    }
    if c_r > MAX_TORSIONAL_COMPLIANCE {
        return Err((
            format!("{ff}.torsional_compliance"),
            format!(
                "{c_r:e} rad/(N m) is above the largest accepted, {MAX_TORSIONAL_COMPLIANCE:e} rad/(N m)"
            ),
        ));
    }
    if !(e.is_finite() && e > 0.0) {
        return Err((
            format!("{ff}.friction_length"),
            format!(
                "{e} must be a finite length > 0 (m); a contact without torsional friction is contact = \"point\""
            ),
        ));
    }
    if e > MAX_FRICTION_LENGTH {
        return Err((
            format!("{ff}.friction_length"),
            format!(
                "{e:e} m is above the largest accepted, {MAX_FRICTION_LENGTH:e} m (a pad's contact patch is millimetres; unit error?)"
            ),
        ));
    }
    Ok(crate::contact::ContactModel::Soft {
        torsional_compliance: c_r,
        friction_length: e,
    })
}

/// The contact model of a scenario's contact entry that overrides its finger's
/// (README "Soft-finger contacts"): `kind` ("point" or "soft"), `c_r` (rad/(N m)) and
/// `e` (m) as given in the entry, each falling back on the finger's hand-file value
/// when the entry leaves it out. `None` when the entry gives none of them (the
/// finger's model stands); the field (prefix `ff`, `contact[i]`) and what is wrong
/// otherwise: an unknown type, torsional data on a point contact, a soft contact whose
/// torsional data neither the entry nor the finger gives, a value out of range.
pub fn contact_override(
    finger: &crate::hand::Finger,
    kind: Option<&str>,
    c_r: Option<f64>,
    e: Option<f64>,
    ff: &str,
) -> std::result::Result<Option<crate::contact::ContactModel>, (String, String)> {
    use crate::contact::ContactModel;
    if kind.is_none() && c_r.is_none() && e.is_none() {
        return Ok(None);
    }
    let soft = match kind {
        None => finger.contact.is_soft(),
        Some("point") => false,
        Some("soft") => true,
        Some(other) => {
            return Err((
                format!("{ff}.contact"),
                format!("unknown contact model '{other}': expected \"point\" or \"soft\""),
            ));
        }
    };
    if !soft {
        for (name, v) in [("torsional_compliance", c_r), ("friction_length", e)] {
            if v.is_some() {
                return Err((
                    format!("{ff}.{name}"),
                    format!(
                        "is only meaningful for a soft-finger contact, and finger '{}' makes this one a point contact: add contact = \"soft\" to this contact or remove it",
                        finger.name
                    ),
                ));
            }
        }
        return Ok(Some(ContactModel::Point));
    }
    let own = match finger.contact {
        ContactModel::Soft {
            torsional_compliance,
            friction_length,
        } => (Some(torsional_compliance), Some(friction_length)),
        ContactModel::Point => (None, None),
    };
    let c_r = c_r.or(own.0).ok_or_else(|| {
        (
            format!("{ff}.torsional_compliance"),
            format!(
                "is missing: a soft-finger contact needs the pad's torsional compliance (rad/(N m)), and finger '{}' gives none in its hand file (it has a point contact there)",
                finger.name
            ),
        )
    })?;
    let e = e.or(own.1).ok_or_else(|| {
        (
            format!("{ff}.friction_length"),
            format!(
                "is missing: a soft-finger contact needs its torsional friction length e (m), about 2/3 of the contact patch's radius, and finger '{}' gives none in its hand file (it has a point contact there)",
                finger.name
            ),
        )
    })?;
    soft_model(c_r, e, ff).map(Some)
}
