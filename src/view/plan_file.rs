//! Reading the grasp a plan chose, from `graspwell plan --out` (or `--json`) output,
//! back into a [`Design`] of the scenario, refusing a plan made for another scenario:
//! another hand (joint names or count), another contact count or other fingers, a
//! placement the scenario's object cannot take.

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use serde::Deserialize;

use super::ShowDirection;
use crate::analysis::Direction;
use crate::error::{Error, Result, Source};
use crate::io::{ObjectSpec, Scenario};
use crate::planner::{Design, Placement};

/// A plan's chosen grasp, checked against a scenario, and the task directions the plan
/// was made for (empty for a plan still running: then the scenario's are used).
#[derive(Debug, Clone)]
pub struct PlanChoice {
    /// The plan file read.
    pub path: PathBuf,
    /// The chosen grasp, as a design of the scenario.
    pub design: Design,
    /// The task's directions, with their required magnitudes.
    pub directions: Vec<ShowDirection>,
}

/// The `--out` file (`result` or, while running, `best_so_far`), or `--json`'s result.
#[derive(Debug, Deserialize)]
struct PlanFile {
    status: Option<String>,
    result: Option<ResultPart>,
    best_so_far: Option<CandidatePart>,
    // `plan --json` prints the result itself.
    best: Option<CandidatePart>,
    directions: Option<Vec<TaskDirectionPart>>,
}

#[derive(Debug, Deserialize)]
struct ResultPart {
    best: Option<CandidatePart>,
    #[serde(default)]
    directions: Vec<TaskDirectionPart>,
}

#[derive(Debug, Deserialize)]
struct TaskDirectionPart {
    name: String,
    wrench: [f64; 6],
    required: f64,
}

#[derive(Debug, Deserialize)]
struct CandidatePart {
    lambda: f64,
    contacts: Vec<ContactPart>,
    gains: Vec<GainPart>,
    /// X_WO, when the plan searched the object's pose.
    object_pose: Option<PosePart>,
}

#[derive(Debug, Deserialize)]
struct PosePart {
    position: [f64; 3],
    /// (w, x, y, z).
    quaternion_wxyz: [f64; 4],
}

#[derive(Debug, Deserialize)]
struct ContactPart {
    finger: String,
    x: Option<f64>,
    side: Option<String>,
    p_oc: [f64; 3],
}

#[derive(Debug, Deserialize)]
struct GainPart {
    joint: String,
    kp: f64,
}

/// Read the plan file `path` and check that it belongs to `sc`. Errors name the plan
/// file and the field, and say what does not match.
pub fn load_plan(path: &Path, sc: &Scenario) -> Result<PlanChoice> {
    let text = crate::fsio::read_text(path)?;
    parse_plan(&text, path, sc)
}

/// [`load_plan`] on the text of a plan file.
pub fn parse_plan(text: &str, path: &Path, sc: &Scenario) -> Result<PlanChoice> {
    let src = || Source::File(path.to_path_buf());
    let bad = |field: &str, msg: String| Error::input(src(), field, msg);
    let file: PlanFile = serde_json::from_str(text).map_err(|e| {
        bad(
            "JSON",
            format!(
                "not a plan file of `graspwell plan --out` or `--json`: {e} (line {}, column {})",
                e.line(),
                e.column()
            ),
        )
    })?;
    let (best, dirs, field) = match (file.result, file.best_so_far, file.best) {
        (Some(r), _, _) => (r.best, r.directions, "result.best"),
        (None, Some(b), _) => (Some(b), Vec::new(), "best_so_far"),
        (None, None, b) => (b, file.directions.unwrap_or_default(), "best"),
    };
    let Some(best) = best else {
        return Err(bad(
            field,
            format!(
                "the plan holds no grasp (status {}): it found no feasible candidate",
                file.status.as_deref().unwrap_or("unknown")
            ),
        ));
    };
    let model = &sc.hand.model;
    let n = sc.fingers.len();
    if best.contacts.len() != n {
        return Err(bad(
            &format!("{field}.contacts"),
            format!(
                "the plan's grasp has {} contacts but {} has {n}: the plan belongs to another scenario",
                best.contacts.len(),
                sc.path.display()
            ),
        ));
    }
    for (i, c) in best.contacts.iter().enumerate() {
        let want = &model.fingers[sc.fingers[i]].name;
        if &c.finger != want {
            return Err(bad(
                &format!("{field}.contacts[{i}].finger"),
                format!(
                    "'{}' in the plan, but contact {i} of {} is made by finger '{want}' (hand '{}'): the plan belongs to another scenario or hand",
                    c.finger,
                    sc.path.display(),
                    model.name
                ),
            ));
        }
    }
    if best.gains.len() != model.nq() {
        return Err(bad(
            &format!("{field}.gains"),
            format!(
                "the plan gives {} joint gains but hand '{}' of {} has {} joint variables: the plan belongs to another hand",
                best.gains.len(),
                model.name,
                sc.path.display(),
                model.nq()
            ),
        ));
    }
    for (j, g) in best.gains.iter().enumerate() {
        if g.joint != model.joints[j].name {
            return Err(bad(
                &format!("{field}.gains[{j}].joint"),
                format!(
                    "'{}' in the plan, but joint variable {j} of hand '{}' is '{}': the plan belongs to another hand",
                    g.joint, model.name, model.joints[j].name
                ),
            ));
        }
    }
    let beam = matches!(sc.object, ObjectSpec::Beam { .. });
    let mut placements = Vec::with_capacity(n);
    for (i, c) in best.contacts.iter().enumerate() {
        let field_i = format!("{field}.contacts[{i}]");
        let p = match (beam, c.x, c.side.as_deref()) {
            (true, Some(x), Some(side)) => {
                let point = crate::shape::beam_point(x, side).ok_or_else(|| {
                    bad(
                        &format!("{field_i}.side"),
                        format!("'{side}' is not one of +y, -y, +z, -z"),
                    )
                })?;
                Placement::Surface { point }
            }
            (true, _, _) => {
                return Err(bad(
                    &field_i,
                    format!(
                        "{} holds a beam, but the plan's contact has no axial position and side: the plan belongs to another object",
                        sc.path.display()
                    ),
                ));
            }
            (false, Some(_), _) | (false, _, Some(_)) => {
                return Err(bad(
                    &field_i,
                    format!(
                        "a beam placement (x, side), but the object of {} is not a beam: the plan belongs to another object",
                        sc.path.display()
                    ),
                ));
            }
            (false, None, None) => {
                // Contacts of other objects stay where the scenario puts them.
                let want = sc.x0_oc[i].translation.vector;
                let got = Vector3::from(c.p_oc);
                if (got - want).norm() > 1e-9 * want.norm().max(1e-3) {
                    return Err(bad(
                        &format!("{field_i}.p_oc"),
                        format!(
                            "({}, {}, {}) m in the plan, but the scenario's contact {i} is at ({}, {}, {}) m: the plan belongs to another scenario",
                            got.x, got.y, got.z, want.x, want.y, want.z
                        ),
                    ));
                }
                Placement::Given
            }
        };
        placements.push(p);
    }
    let design = Design {
        placements,
        kp: best.gains.iter().map(|g| g.kp).collect(),
        lambda: best.lambda,
        x_wo: match &best.object_pose {
            None => sc.x_wo,
            Some(p) => {
                let [w, i, j, k] = p.quaternion_wxyz;
                nalgebra::Isometry3::from_parts(
                    nalgebra::Translation3::new(p.position[0], p.position[1], p.position[2]),
                    nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                        w, i, j, k,
                    )),
                )
            }
        },
    };
    design.check(sc).map_err(|e| match e {
        Error::Input { field, message, .. } => bad(&field, message),
        other => other,
    })?;
    let mut directions = Vec::with_capacity(dirs.len());
    for (j, d) in dirs.iter().enumerate() {
        let direction = Direction::wrench(d.wrench);
        if let Some(m) =
            crate::analysis::validate::direction_problem(&direction, sc.settings.alpha_cap)
        {
            return Err(bad(&format!("result.directions[{j}]"), m));
        }
        if !(d.required.is_finite() && d.required > 0.0) {
            return Err(bad(
                &format!("result.directions[{j}].required"),
                format!("{} must be finite and > 0", d.required),
            ));
        }
        directions.push(ShowDirection {
            name: d.name.clone(),
            direction,
            required: d.required,
        });
    }
    Ok(PlanChoice {
        path: path.to_path_buf(),
        design,
        directions,
    })
}
