//! A candidate's evaluation against a task's directions (placement, preload, then
//! alpha_max direction by direction, pruned once dominated), and the check of a chosen
//! grasp against new directions.

use nalgebra::{DVector, Vector3};

use crate::analysis::{
    ConstraintKind, Grasp, Preloaded, Squeeze, TaskDirection, Workspace, alpha_max,
    alpha_max_linear, label, preload,
};
use crate::error::{Error, Result, Source};
use crate::io::Scenario;
use crate::shape::{Shape, SurfacePoint, beam_side_name};

use super::candidate::{
    Candidate, Check, ContactReport, Design, DirectionResult, Infeasible, JointGain, Outcome,
    Phase, Placement, Reason,
};

/// A grasp placed and preloaded once, to check against any number of directions.
#[derive(Debug, Clone)]
pub struct PreparedGrasp<'s> {
    scenario: &'s Scenario,
    /// The design checked.
    pub design: Design,
    /// Its grasp (contacts placed by inverse kinematics).
    pub grasp: Grasp<'s>,
    /// The preloaded state.
    pub preloaded: Preloaded,
    /// Elastic energy stored in the object by the preload (J).
    pub energy: f64,
}

impl<'s> PreparedGrasp<'s> {
    /// Place and preload `design`. Errors: a design that does not fit the scenario, or
    /// an infeasible grasp (the evaluator's error: unreachable contacts, a singular
    /// finger, a preload above E_max, ...).
    pub fn new(scenario: &'s Scenario, design: &Design) -> Result<Self> {
        design.check(scenario)?;
        prepare(scenario, design).map_err(|(_, e)| e)
    }

    /// alpha_max along every direction from the preloaded state, on `ws` (a workspace
    /// of the scenario: [`workspace`]).
    pub fn check(&self, directions: &[TaskDirection], ws: &mut Workspace) -> Result<Check> {
        validate_directions(directions, self.scenario.settings.alpha_cap, &Source::Api)?;
        let mut results = Vec::with_capacity(directions.len());
        let mut score = f64::INFINITY;
        for d in directions {
            let r = self.direction(d, ws)?;
            score = score.min(r.margin);
            results.push(r);
        }
        Ok(Check {
            score,
            holds: score >= 1.0,
            directions: results,
        })
    }

    fn direction(&self, d: &TaskDirection, ws: &mut Workspace) -> Result<DirectionResult> {
        let sc = self.scenario;
        let r = if sc.linear {
            alpha_max_linear(&self.grasp, &self.preloaded, &d.direction, &sc.settings, ws)?
        } else {
            alpha_max(&self.grasp, &self.preloaded, &d.direction, &sc.settings, ws)?
        };
        Ok(DirectionResult {
            name: d.name.clone(),
            alpha_max: r.alpha_max,
            required: d.required,
            margin: r.alpha_max / d.required,
            binding: r.binding,
            limit: label(&r.binding, self.grasp.hand, &self.grasp.fingers),
        })
    }

    fn candidate(&self, directions: Vec<DirectionResult>) -> Candidate {
        let sc = self.scenario;
        let model = &sc.hand.model;
        let (mut score, mut worst) = (f64::INFINITY, 0);
        for (j, r) in directions.iter().enumerate() {
            if r.margin < score {
                score = r.margin;
                worst = j;
            }
        }
        let contacts = self
            .design
            .placements
            .iter()
            .zip(&self.grasp.object.x0_oc)
            .zip(&sc.fingers)
            .map(|((p, x0), &k)| {
                // A beam's contact is reported in the beam's own chart (x and side), as
                // its [[contact]] gives it.
                let beam = matches!(sc.shape, Some(Shape::Beam { .. }));
                let (x, side, surface) = match p {
                    Placement::Given => (None, None, None),
                    Placement::Surface {
                        point: SurfacePoint::Side { angle, h },
                    } if beam && beam_side_name(*angle).is_some() => {
                        (Some(*h), beam_side_name(*angle), None)
                    }
                    Placement::Surface { point } => (None, None, Some(*point)),
                };
                let t = x0.translation.vector;
                let z = x0.rotation * Vector3::z();
                ContactReport {
                    finger: model.fingers[k].name.clone(),
                    x,
                    side,
                    surface,
                    p_oc: [t.x, t.y, t.z],
                    normal_oc: [z.x, z.y, z.z],
                }
            })
            .collect();
        let gains = model
            .joints
            .iter()
            .enumerate()
            .map(|(j, jv)| JointGain {
                joint: jv.name.clone(),
                kp: self.design.kp[j],
                scale: self.design.kp[j] / sc.kp[j],
            })
            .collect();
        Candidate {
            index: 0,
            phase: Phase::Single,
            score,
            worst,
            lambda: self.design.lambda,
            energy: self.energy,
            contacts,
            gains,
            directions,
            preload_forces: self
                .preloaded
                .forces()
                .chunks(3)
                .map(|c| [c[0], c[1], c[2]])
                .collect(),
            object_pose: None,
            design: self.design.clone(),
        }
    }
}

/// Place and preload a design that fits the scenario; an error with its reason when it
/// is infeasible (including a preload above E_max).
fn prepare<'s>(
    scenario: &'s Scenario,
    design: &Design,
) -> std::result::Result<PreparedGrasp<'s>, (Reason, Error)> {
    let with_reason = |e: Error| (Reason::of(&e), e);
    let grasp = design.grasp(scenario).map_err(with_reason)?;
    let squeeze = Squeeze {
        lambda: design.lambda,
        pattern: scenario.squeeze.pattern.clone(),
    };
    let preloaded =
        preload(&grasp, &squeeze, &scenario.q_start, &scenario.settings).map_err(with_reason)?;
    if let (Some(col), Some(shape)) = (&scenario.collision, &scenario.shape)
        && let Some(link) = col
            .first_hit(
                &scenario.hand.model,
                &preloaded.q_placed,
                &scenario.fingers,
                shape,
                &design.x_wo,
            )
            .map_err(with_reason)?
    {
        let e = Error::Collision { link };
        return Err((Reason::of(&e), e));
    }
    let energy = grasp.object.energy(&DVector::from_vec(preloaded.forces()));
    if energy > grasp.object.e_max {
        let e = Error::PreloadEnergy {
            energy,
            e_max: grasp.object.e_max,
        };
        return Err((Reason::of(&e), e));
    }
    Ok(PreparedGrasp {
        scenario,
        design: design.clone(),
        grasp,
        preloaded,
        energy,
    })
}

/// Evaluate one design: place, preload and alpha_max along every direction; stop as
/// soon as a direction's margin is <= `prune_at` (the outcome is then `Pruned`).
/// Returns the outcome and the number of alpha_max evaluations made.
pub(crate) fn evaluate_design(
    scenario: &Scenario,
    design: &Design,
    directions: &[TaskDirection],
    ws: &mut Workspace,
    prune_at: f64,
) -> (Outcome, usize) {
    let (outcome, n, _) = evaluate_design_traced(scenario, design, directions, ws, prune_at);
    (outcome, n)
}

/// [`evaluate_design`], also returning the margins of the directions evaluated, in
/// order (a failing direction has none): with them, [`reprune`] gives the outcome that
/// any higher `prune_at` would have given, without evaluating again.
pub(crate) fn evaluate_design_traced(
    scenario: &Scenario,
    design: &Design,
    directions: &[TaskDirection],
    ws: &mut Workspace,
    prune_at: f64,
) -> (Outcome, usize, Vec<f64>) {
    let prepared = match prepare(scenario, design) {
        Ok(p) => p,
        Err((reason, e)) => {
            return (
                Outcome::Infeasible(Infeasible {
                    reason,
                    message: e.to_string(),
                }),
                0,
                Vec::new(),
            );
        }
    };
    let mut results = Vec::with_capacity(directions.len());
    let mut bound = f64::INFINITY;
    for (j, d) in directions.iter().enumerate() {
        let r = match prepared.direction(d, ws) {
            Ok(r) => r,
            Err(e) => {
                let margins = results.iter().map(|r: &DirectionResult| r.margin).collect();
                return (Outcome::Infeasible(Infeasible::of(&e)), j + 1, margins);
            }
        };
        if r.alpha_max == 0.0 && r.binding.kind == ConstraintKind::Energy {
            let margins = results.iter().map(|r: &DirectionResult| r.margin).collect();
            return (
                Outcome::Infeasible(Infeasible {
                    reason: Reason::Energy,
                    message: format!(
                        "alpha_max = 0 along '{}': the preloaded object is at E_max = {:.6e} J",
                        d.name, prepared.grasp.object.e_max
                    ),
                }),
                j + 1,
                margins,
            );
        }
        bound = bound.min(r.margin);
        results.push(r);
        if bound <= prune_at && j + 1 < directions.len() {
            let margins = results.iter().map(|r| r.margin).collect();
            return (Outcome::Pruned { bound }, j + 1, margins);
        }
    }
    let margins = results.iter().map(|r| r.margin).collect();
    (
        Outcome::Feasible(prepared.candidate(results)),
        directions.len(),
        margins,
    )
}

/// The outcome (and count of alpha_max evaluations) that [`evaluate_design`] with
/// `prune_at` returns, from a traced evaluation of the same design with any
/// `prune_at` at or below it (`outcome`, `n_alpha`, `margins`), over `n_directions`.
/// Each direction's alpha_max does not depend on the threshold (nor on what the
/// workspace did before), and the lower threshold's run evaluated every direction
/// that the higher one's does: the higher threshold prunes at the first direction
/// where the running minimum margin is at or below it, or else ends as the lower one
/// did.
pub(crate) fn reprune(
    outcome: Outcome,
    n_alpha: usize,
    margins: &[f64],
    n_directions: usize,
    prune_at: f64,
) -> (Outcome, usize) {
    let mut bound = f64::INFINITY;
    for (j, &m) in margins.iter().enumerate() {
        bound = bound.min(m);
        if bound <= prune_at && j + 1 < n_directions {
            return (Outcome::Pruned { bound }, j + 1);
        }
    }
    (outcome, n_alpha)
}

/// A workspace for evaluating the scenario's candidates (every candidate of a scenario
/// has the same numbers of contacts and joints, so one workspace serves them all).
pub fn workspace(scenario: &Scenario) -> Result<Workspace> {
    Ok(Workspace::new(&scenario.grasp(None)?))
}

/// Evaluate one grasp design against `directions` (docs/model.md section 7): feasible when
/// inverse kinematics places every contact within the joint limits and the preload
/// stores at most E_max; then the score is min_j alpha_max(d_j) / s_j.
///
/// Errors: a design that does not fit the scenario, or bad directions. An infeasible
/// grasp is an `Ok(Outcome::Infeasible)`, with its reason.
pub fn evaluate_candidate(
    scenario: &Scenario,
    design: &Design,
    directions: &[TaskDirection],
    ws: &mut Workspace,
) -> Result<Outcome> {
    design.check(scenario)?;
    validate_directions(directions, scenario.settings.alpha_cap, &Source::Api)?;
    Ok(evaluate_design(scenario, design, directions, ws, f64::NEG_INFINITY).0)
}

/// Check a chosen grasp against new directions (a move's disturbances): place and
/// preload it, then alpha_max along each. For many checks of one grasp, build a
/// [`PreparedGrasp`] once and call [`PreparedGrasp::check`].
pub fn check_grasp(
    scenario: &Scenario,
    design: &Design,
    directions: &[TaskDirection],
) -> Result<Check> {
    let prepared = PreparedGrasp::new(scenario, design)?;
    let mut ws = workspace(scenario)?;
    prepared.check(directions, &mut ws)
}

/// Task directions must be a non-empty list of finite, nonzero directions with finite
/// required magnitudes > 0, each within the load range of the ceiling `alpha_cap`
/// ([`crate::analysis::validate::LOAD_MAX`]). Errors name `origin` and the field
/// (`directions[2].required`).
pub fn validate_directions(
    directions: &[TaskDirection],
    alpha_cap: f64,
    origin: &Source,
) -> Result<()> {
    if directions.is_empty() {
        return Err(Error::input(
            origin.clone(),
            "directions",
            "the task has no directions",
        ));
    }
    for (j, d) in directions.iter().enumerate() {
        let w = d.direction.wrench_w;
        if w.iter().any(|v| !v.is_finite()) {
            return Err(Error::input(
                origin.clone(),
                format!("directions[{j}]"),
                format!("'{}' has a non-finite component", d.name),
            ));
        }
        if w.amax() == 0.0 {
            return Err(Error::input(
                origin.clone(),
                format!("directions[{j}]"),
                format!("'{}' is the zero vector", d.name),
            ));
        }
        if let Some(m) = crate::analysis::validate::direction_problem(&d.direction, alpha_cap) {
            return Err(Error::input(
                origin.clone(),
                format!("directions[{j}]"),
                format!("'{}' {m}", d.name),
            ));
        }
        if !(d.required.is_finite() && d.required > 0.0) {
            return Err(Error::input(
                origin.clone(),
                format!("directions[{j}].required"),
                format!("{} must be finite and > 0", d.required),
            ));
        }
    }
    Ok(())
}
