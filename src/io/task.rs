//! Task files: the disturbances a pick-and-place move will cause, as the directions the
//! planner scores a grasp on (docs/model.md sections 6 and 7). TOML, SI units (m, s, kg, N,
//! N m). Every field is described below.
//!
//! **Frame.** A task is expressed in the hand's frame W (the palm, the URDF root), like
//! a scenario's directions. For a hand that moves with the arm without rotating, W is a
//! translating frame: the accelerations of the hand are those of the object it holds,
//! and the object feels, in W, gravity plus the inertial (d'Alembert) force of the
//! move. A hand that turns during the move would need g and a rotated into W at each
//! instant (and would add rotational inertia): not modelled.
//!
//! A task gives either explicit directions:
//!
//! ```toml
//! [[direction]]
//! name = "lift"                      # optional label
//! force = [0.0, 0.0, -1.0]           # N per unit alpha, in W (or wrench = [fx, fy, fz, mx, my, mz])
//! required = 4.9                     # s_j (units of alpha), optional, default 1
//! ```
//!
//! or a move, from which the directions are derived:
//!
//! ```toml
//! [move]
//! mass = 0.5                         # kg
//! gravity = true                     # include g (default true)
//! g = [0.0, 0.0, -9.81]              # m/s^2 in W (default (0, 0, -9.81))
//! straight = { direction = [1.0, 0.0, 0.0], peak_acceleration = 3.0 }
//! # or: waypoints = [ { t = 0.0, p = [0, 0, 0] }, { t = 0.5, p = [0.1, 0, 0.05] }, ... ]
//! ```
//!
//! **Derived loads.** At an acceleration a of the object (in W) the load on it, in the
//! hand's frame, is the d'Alembert force w = m (g - a), applied at O's origin (taken as
//! the object's centre of mass, so there is no moment). Each distinct nonzero load
//! becomes a [`TaskDirection`] with the unit force direction w / |w| and required
//! magnitude s_j = |w| (N). A straight move with peak acceleration A along the unit
//! vector u gives a = +A u (speeding up), a = -A u (braking) and a = 0 (cruise).
//! Waypoints give the acceleration at every interior waypoint by the second divided
//! difference of the positions,
//!
//! ```text
//! a_k = 2 [ (p_k+1 - p_k) / (t_k+1 - t_k) - (p_k - p_k-1) / (t_k - t_k-1) ] / (t_k+1 - t_k-1),
//! ```
//!
//! which is exact for a quadratic p(t) (constant acceleration) and second-order accurate
//! on uniform times, plus a = 0 at the ends (the object at rest before and after).
//! Zero loads (gravity off and a = 0) are skipped; loads whose unit directions are
//! closer than [`DEDUP_TOLERANCE`] are merged into one, keeping the larger magnitude.
//!
//! Explicit directions are used as given (not normalised), as in scenario files: alpha
//! is then in N for a unit force direction, and `required` is in units of alpha.

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use serde::Deserialize;

use crate::analysis::{Direction, TaskDirection};
use crate::error::{Error, Result, Source};
use crate::fsio::read_text;
use crate::hand::parse_toml;

/// Standard gravity in W when a move does not give `g` (W's z axis up), m/s^2.
pub const STANDARD_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// Two derived directions whose unit vectors differ by less than this (Euclidean norm)
/// are one direction.
pub const DEDUP_TOLERANCE: f64 = 1e-9;

/// Most `[[direction]]` entries a task file may give. Every direction costs an
/// alpha_max per candidate of a plan and a block of rows in the cone programme of
/// `optimize-squeeze`; README.md "Limits" gives the time and memory at this cap.
pub const MAX_DIRECTIONS: usize = 10_000;

/// Most waypoints a move may give (each interior one becomes a direction, unless it
/// merges with another): the same bound as [`MAX_DIRECTIONS`].
pub const MAX_WAYPOINTS: usize = MAX_DIRECTIONS;

/// A loaded, validated task: the directions a grasp must withstand.
#[derive(Debug, Clone)]
pub struct Task {
    /// The task file.
    pub path: PathBuf,
    /// At least one direction, wrenches in W, each with its required magnitude s_j > 0.
    pub directions: Vec<TaskDirection>,
}

/// A waypoint of a move: the object's position in W at a time.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Waypoint {
    /// Time, s.
    pub t: f64,
    /// Position of the object in W, m.
    pub p: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskFile {
    #[serde(rename = "direction", default)]
    directions: Vec<DirectionEntry>,
    #[serde(rename = "move")]
    movement: Option<MoveEntry>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DirectionEntry {
    name: Option<String>,
    force: Option<[f64; 3]>,
    wrench: Option<[f64; 6]>,
    required: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MoveEntry {
    mass: f64,
    gravity: Option<bool>,
    g: Option<[f64; 3]>,
    straight: Option<StraightEntry>,
    waypoints: Option<Vec<Waypoint>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StraightEntry {
    direction: [f64; 3],
    peak_acceleration: f64,
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn fmt3(v: &[f64; 3]) -> String {
    // No "-0.000" in a name: a braked zero component is still zero.
    let c = |x: f64| {
        let t = format!("{x:.3}");
        if t == "-0.000" {
            "0.000".to_string()
        } else {
            t
        }
    };
    format!("({}, {}, {})", c(v[0]), c(v[1]), c(v[2]))
}

/// Load and validate a task file.
pub fn load_task(path: &Path) -> Result<Task> {
    parse_task(&read_text(path)?, path)
}

/// Parse and validate the task `text` of the file `path` (named in errors).
pub fn parse_task(text: &str, path: &Path) -> Result<Task> {
    let file: TaskFile = parse_toml(text, path)?;
    let src = Source::from(path);
    let bad = |field: &str, msg: String| Error::input(src.clone(), field.to_string(), msg);

    let directions = match (&file.movement, file.directions.is_empty()) {
        (None, true) => {
            return Err(bad(
                "direction",
                "the task is empty: give [[direction]] entries or a [move]".into(),
            ));
        }
        (Some(_), false) => {
            return Err(bad(
                "move",
                "give either [[direction]] entries or a [move], not both".into(),
            ));
        }
        (None, false) => explicit_directions(&file.directions, &bad)?,
        (Some(m), true) => {
            let g = match (m.gravity.unwrap_or(true), m.g) {
                (true, g) => g.unwrap_or(STANDARD_GRAVITY),
                (false, None) => [0.0; 3],
                (false, Some(_)) => {
                    return Err(bad(
                        "move.g",
                        "given with gravity = false: remove g or set gravity = true".into(),
                    ));
                }
            };
            match (&m.straight, &m.waypoints) {
                (Some(s), None) => {
                    check_straight(m.mass, g, s.direction, s.peak_acceleration, "move.", &bad)?;
                    let acc = straight_accelerations(s.direction, s.peak_acceleration);
                    check_loads(m.mass, g, &acc, &bad)?;
                    straight_directions(m.mass, g, s.direction, s.peak_acceleration)
                }
                (None, Some(w)) => {
                    check_waypoints(m.mass, g, w, "move.", &bad)?;
                    check_loads(m.mass, g, &waypoint_accelerations(w), &bad)?;
                    waypoint_directions(m.mass, g, w)
                }
                (None, None) => {
                    return Err(bad(
                        "move",
                        "give straight = { direction, peak_acceleration } or waypoints = [...]"
                            .into(),
                    ));
                }
                (Some(_), Some(_)) => {
                    return Err(bad(
                        "move.waypoints",
                        "give either straight or waypoints, not both".into(),
                    ));
                }
            }
        }
    };
    if directions.is_empty() {
        return Err(bad(
            "move",
            "the move causes no load (gravity off and no acceleration): no direction to hold"
                .into(),
        ));
    }
    Ok(Task {
        path: path.to_path_buf(),
        directions,
    })
}

fn explicit_directions(
    entries: &[DirectionEntry],
    bad: &impl Fn(&str, String) -> Error,
) -> Result<Vec<TaskDirection>> {
    if entries.len() > MAX_DIRECTIONS {
        return Err(bad(
            "direction",
            format!(
                "{} [[direction]] entries, more than {MAX_DIRECTIONS}: each costs an alpha_max per candidate of a plan (see README.md, Limits)",
                entries.len()
            ),
        ));
    }
    let mut out = Vec::with_capacity(entries.len());
    for (i, d) in entries.iter().enumerate() {
        let field = |f: &str| format!("direction[{i}].{f}");
        let (direction, key) = match (d.force, d.wrench) {
            (Some(f), None) => (Direction::force(f), "force"),
            (None, Some(w)) => (Direction::wrench(w), "wrench"),
            _ => {
                return Err(bad(
                    &format!("direction[{i}]"),
                    "give exactly one of force (3 values, N) or wrench (6 values, N and N m)"
                        .into(),
                ));
            }
        };
        let w = direction.wrench_w;
        if w.iter().any(|v| !v.is_finite()) {
            return Err(bad(&field(key), "has a non-finite component".into()));
        }
        if w.amax() == 0.0 {
            return Err(bad(
                &field(key),
                "is the zero vector: a direction needs a nonzero component".into(),
            ));
        }
        let required = d.required.unwrap_or(1.0);
        // At least 1e-12: a margin alpha_max / required of a subnormal required (1e-320)
        // overflows to infinity; alpha_max is bounded (by alpha_cap), so 1e-12 keeps it finite.
        if !(required.is_finite() && required >= 1e-12) {
            return Err(bad(
                &field("required"),
                format!(
                    "{required:e} must be finite and > 0, at least 1e-12 (units of alpha: N for a unit force)"
                ),
            ));
        }
        let name = d.name.clone().unwrap_or_else(|| {
            let v: Vec<String> = w
                .iter()
                .take(if key == "force" { 3 } else { 6 })
                .map(|x| format!("{x:.3}"))
                .collect();
            format!("({})", v.join(", "))
        });
        out.push(TaskDirection {
            name,
            direction,
            required,
        });
    }
    Ok(out)
}

fn check_common(
    mass: f64,
    g: [f64; 3],
    prefix: &str,
    bad: &impl Fn(&str, String) -> Error,
) -> Result<()> {
    if !(mass.is_finite() && mass > 0.0) {
        return Err(bad(
            &format!("{prefix}mass"),
            format!("{mass} kg must be finite and > 0"),
        ));
    }
    if !finite(&g) {
        return Err(bad(
            &format!("{prefix}g"),
            format!("{g:?} m/s^2 must be finite"),
        ));
    }
    Ok(())
}

fn check_straight(
    mass: f64,
    g: [f64; 3],
    direction: [f64; 3],
    peak: f64,
    prefix: &str,
    bad: &impl Fn(&str, String) -> Error,
) -> Result<()> {
    check_common(mass, g, prefix, bad)?;
    let field = |f: &str| format!("{prefix}straight.{f}");
    if !finite(&direction) {
        return Err(bad(
            &field("direction"),
            "has a non-finite component".into(),
        ));
    }
    if Vector3::from(direction).amax() == 0.0 {
        return Err(bad(
            &field("direction"),
            "is the zero vector: the move needs a direction".into(),
        ));
    }
    if !(peak.is_finite() && peak >= 0.0) {
        return Err(bad(
            &field("peak_acceleration"),
            format!("{peak} m/s^2 must be finite and >= 0 (braking is derived from it)"),
        ));
    }
    Ok(())
}

fn check_waypoints(
    mass: f64,
    g: [f64; 3],
    waypoints: &[Waypoint],
    prefix: &str,
    bad: &impl Fn(&str, String) -> Error,
) -> Result<()> {
    check_common(mass, g, prefix, bad)?;
    let field = format!("{prefix}waypoints");
    if waypoints.len() > MAX_WAYPOINTS {
        return Err(bad(
            &field,
            format!(
                "{} waypoints, more than {MAX_WAYPOINTS}: each becomes a direction, which costs an alpha_max per candidate of a plan (see README.md, Limits)",
                waypoints.len()
            ),
        ));
    }
    if waypoints.len() < 3 {
        return Err(bad(
            &field,
            format!(
                "{} waypoints: at least 3 are needed to derive an acceleration",
                waypoints.len()
            ),
        ));
    }
    for (k, w) in waypoints.iter().enumerate() {
        if !w.t.is_finite() {
            return Err(bad(
                &format!("{field}[{k}].t"),
                format!("{} s is not finite", w.t),
            ));
        }
        if !finite(&w.p) {
            return Err(bad(&format!("{field}[{k}].p"), "must be finite (m)".into()));
        }
        if k > 0 && w.t <= waypoints[k - 1].t {
            return Err(bad(
                &format!("{field}[{k}].t"),
                format!(
                    "times must increase strictly: t = {} s after t = {} s",
                    w.t,
                    waypoints[k - 1].t
                ),
            ));
        }
    }
    Ok(())
}

/// The loads m (g - a) of a move must be numbers a grasp can be scored on: finite and
/// at most [`crate::analysis::validate::LOAD_MAX`] (a huge mass, acceleration or a
/// waypoint time step of nanoseconds overflow), and not so small that their magnitude
/// underflows to zero (which would read as "no load").
fn check_loads(
    mass: f64,
    g: [f64; 3],
    accelerations: &[[f64; 3]],
    bad: &impl Fn(&str, String) -> Error,
) -> Result<()> {
    let max = crate::analysis::validate::LOAD_MAX;
    for a in accelerations {
        let w = mass * (Vector3::from(g) - Vector3::from(*a));
        let s = crate::analysis::validate::scaled_norm(w.as_slice());
        if s.is_nan() || s > max {
            return Err(bad(
                "move",
                format!(
                    "the load m (g - a) at a = {} m/s^2 is {s:e} N, beyond {max:e} N: check mass, g and the accelerations",
                    fmt3(a)
                ),
            ));
        }
        if s != 0.0 && w.norm() == 0.0 {
            return Err(bad(
                "move.mass",
                format!("{mass:e} kg: the load m (g - a) is too small to be represented"),
            ));
        }
    }
    Ok(())
}

/// The loads m (g - a) of named accelerations, as unit force directions with required
/// magnitudes; zero loads skipped, near-equal directions merged (larger magnitude kept).
///
/// A load merges into the first kept direction (in order) within [`DEDUP_TOLERANCE`]
/// of it. Kept directions are filed in a grid of cells of that size, so that only the
/// 27 cells around a new direction are searched: linear in the number of loads, where
/// comparing each with every kept one was quadratic (10^4 waypoints took seconds).
fn named_loads(mass: f64, g: [f64; 3], accelerations: &[(String, [f64; 3])]) -> Vec<TaskDirection> {
    let g = Vector3::from(g);
    let mut out: Vec<(Vector3<f64>, TaskDirection)> = Vec::new();
    let mut grid: std::collections::HashMap<[i64; 3], Vec<usize>> =
        std::collections::HashMap::new();
    // Unit vectors have components in [-1, 1]: cell indices within +-10^9 fit an i64.
    let cell = |u: &Vector3<f64>| u.map(|c| (c / DEDUP_TOLERANCE).floor() as i64);
    for (name, a) in accelerations {
        let w = mass * (g - Vector3::from(*a));
        let s = w.norm();
        if !(s.is_finite() && s > 0.0) {
            continue;
        }
        let u = w / s;
        let candidate = TaskDirection {
            name: name.clone(),
            direction: Direction::force([u.x, u.y, u.z]),
            required: s,
        };
        // Two vectors closer than the tolerance differ by less than one cell in every
        // component, so a match lies in a neighbouring cell; the first kept one wins.
        let c = cell(&u);
        let mut first: Option<usize> = None;
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let key = [c.x + dx, c.y + dy, c.z + dz];
                    for &k in grid.get(&key).into_iter().flatten() {
                        if (out[k].0 - u).norm() < DEDUP_TOLERANCE && first.is_none_or(|f| k < f) {
                            first = Some(k);
                        }
                    }
                }
            }
        }
        match first {
            Some(k) => {
                if s > out[k].1.required {
                    out[k].1 = candidate;
                }
            }
            None => {
                grid.entry([c.x, c.y, c.z]).or_default().push(out.len());
                out.push((u, candidate));
            }
        }
    }
    out.into_iter().map(|(_, d)| d).collect()
}

/// The task directions of an object of `mass` (kg) at the given accelerations (m/s^2,
/// in W) under gravity `g` (m/s^2 in W; zero for no gravity): the d'Alembert loads
/// w = m (g - a), each as the unit force direction w / |w| with required magnitude
/// |w| (N), named by its acceleration. Zero loads are skipped, and loads whose unit
/// directions are closer than [`DEDUP_TOLERANCE`] are merged, keeping the larger
/// magnitude. Pure: no validation (the inputs are expected finite, `mass` > 0).
pub fn move_directions(mass: f64, g: [f64; 3], accelerations: &[[f64; 3]]) -> Vec<TaskDirection> {
    let named: Vec<(String, [f64; 3])> = accelerations
        .iter()
        .map(|a| (format!("a = {} m/s^2", fmt3(a)), *a))
        .collect();
    named_loads(mass, g, &named)
}

/// The accelerations of a straight move with peak acceleration `peak` (m/s^2) along
/// `direction` (normalised here): +peak u (speeding up), -peak u (braking), 0 (cruise).
/// Pure: `direction` is expected finite and nonzero.
pub fn straight_accelerations(direction: [f64; 3], peak: f64) -> [[f64; 3]; 3] {
    // Normalised without squaring the raw components (which overflow for 1e200s and
    // underflow for 1e-200s).
    let d = Vector3::from(direction);
    let d = d / d.amax();
    let u = d.normalize() * peak;
    [[u.x, u.y, u.z], [-u.x, -u.y, -u.z], [0.0; 3]]
}

/// The accelerations of a move through `waypoints` (times strictly increasing, at
/// least 3): the second divided difference at each interior waypoint, then 0 for the
/// object at rest at the start and at the end (see the module docs). Pure: the
/// waypoints are expected valid (see [`waypoint_move`] for a checked version).
pub fn waypoint_accelerations(waypoints: &[Waypoint]) -> Vec<[f64; 3]> {
    let mut out = Vec::with_capacity(waypoints.len());
    out.push([0.0; 3]);
    for k in 1..waypoints.len().saturating_sub(1) {
        let (a, b, c) = (waypoints[k - 1], waypoints[k], waypoints[k + 1]);
        let v0 = (Vector3::from(b.p) - Vector3::from(a.p)) / (b.t - a.t);
        let v1 = (Vector3::from(c.p) - Vector3::from(b.p)) / (c.t - b.t);
        let acc = 2.0 * (v1 - v0) / (c.t - a.t);
        out.push([acc.x, acc.y, acc.z]);
    }
    out.push([0.0; 3]);
    out
}

fn straight_directions(
    mass: f64,
    g: [f64; 3],
    direction: [f64; 3],
    peak: f64,
) -> Vec<TaskDirection> {
    let [up, down, cruise] = straight_accelerations(direction, peak);
    named_loads(
        mass,
        g,
        &[
            (format!("speed up, a = {} m/s^2", fmt3(&up)), up),
            (format!("brake, a = {} m/s^2", fmt3(&down)), down),
            ("cruise, a = 0".to_string(), cruise),
        ],
    )
}

fn waypoint_directions(mass: f64, g: [f64; 3], waypoints: &[Waypoint]) -> Vec<TaskDirection> {
    let acc = waypoint_accelerations(waypoints);
    let n = acc.len();
    let named: Vec<(String, [f64; 3])> = acc
        .into_iter()
        .enumerate()
        .map(|(k, a)| {
            let name = if k == 0 || k + 1 == n {
                "at rest, a = 0".to_string()
            } else {
                format!(
                    "waypoint {k} (t = {} s), a = {} m/s^2",
                    waypoints[k].t,
                    fmt3(&a)
                )
            };
            (name, a)
        })
        .collect();
    named_loads(mass, g, &named)
}

fn api_bad(field: &str, msg: String) -> Error {
    Error::input(Source::Api, field.to_string(), msg)
}

/// The task directions of a straight move of an object of `mass` (kg) under gravity
/// `g` (m/s^2 in W; zero for none), with peak acceleration `peak_acceleration` (m/s^2,
/// at least 0) along `direction` (in W, normalised here): the loads of speeding up,
/// braking and cruising (see the module docs). Errors name the bad argument (`mass`, `g`,
/// `straight.direction`, `straight.peak_acceleration`) or a move without load.
pub fn straight_move(
    mass: f64,
    g: [f64; 3],
    direction: [f64; 3],
    peak_acceleration: f64,
) -> Result<Vec<TaskDirection>> {
    check_straight(mass, g, direction, peak_acceleration, "", &api_bad)?;
    nonempty(straight_directions(mass, g, direction, peak_acceleration))
}

/// The task directions of a move of an object of `mass` (kg) under gravity `g` (m/s^2
/// in W; zero for none) through `waypoints` (at least 3, times strictly increasing):
/// the loads at each interior waypoint's acceleration and at rest at the ends (see the
/// module docs). Errors name the bad argument (`mass`, `g`, `waypoints[k].t`, ...) or a
/// move without load.
pub fn waypoint_move(mass: f64, g: [f64; 3], waypoints: &[Waypoint]) -> Result<Vec<TaskDirection>> {
    check_waypoints(mass, g, waypoints, "", &api_bad)?;
    nonempty(waypoint_directions(mass, g, waypoints))
}

fn nonempty(d: Vec<TaskDirection>) -> Result<Vec<TaskDirection>> {
    if d.is_empty() {
        Err(api_bad(
            "move",
            "the move causes no load (no gravity and no acceleration)".into(),
        ))
    } else {
        Ok(d)
    }
}

/// The task's directions against the scenario's ceiling alpha_cap (the task file alone
/// cannot know it): errors name the task file and the direction.
pub fn check_task(sc: &crate::io::Scenario, task: &Task) -> Result<()> {
    for (j, d) in task.directions.iter().enumerate() {
        if let Some(m) =
            crate::analysis::validate::direction_problem(&d.direction, sc.settings.alpha_cap)
        {
            return Err(Error::input(
                Source::File(task.path.clone()),
                format!("direction[{j}] ('{}')", d.name),
                format!("{m} (analysis.alpha_cap of {})", sc.path.display()),
            ));
        }
    }
    Ok(())
}
