//! The planner's result as callers and the JSON see it: the ranked candidates, the
//! counts by phase and reason, why nothing was feasible, and what the run held in
//! memory.

use std::path::PathBuf;

use serde::Serialize;

use super::{Candidate, Design, Reason, SearchSpace};
#[cfg(doc)]
use super::{Planner, PreparedGrasp, check_grasp};

/// A task direction as the result reports it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TaskReport {
    /// The direction's name.
    pub name: String,
    /// Direction wrench in W: force (N per unit alpha), moment about O's origin (N m).
    pub wrench: [f64; 6],
    /// Required magnitude s_j.
    pub required: f64,
}

/// Infeasible candidates by reason.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct InfeasibleCounts {
    /// [`Reason::Unreachable`].
    pub unreachable: usize,
    /// [`Reason::Singular`].
    pub singular: usize,
    /// [`Reason::Energy`].
    pub energy: usize,
    /// [`Reason::Layout`].
    pub layout: usize,
    /// [`Reason::NoSqueeze`].
    pub no_squeeze: usize,
    /// [`Reason::Unstable`].
    pub unstable: usize,
    /// [`Reason::Collision`] (the first example's message names the link).
    pub collision: usize,
    /// [`Reason::Other`].
    pub other: usize,
}

/// What the search evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Counts {
    /// Candidates evaluated: global + refine = feasible + pruned + infeasible.
    pub evaluated: usize,
    /// Of these, from the global sampling.
    pub global: usize,
    /// Of these, from the local refinement.
    pub refine: usize,
    /// Feasible and evaluated along every direction.
    pub feasible: usize,
    /// Feasible so far, stopped early as dominated (see the planner's module docs).
    pub pruned: usize,
    /// Infeasible (placement, preload or evaluation failed).
    pub infeasible: usize,
    /// The infeasible ones by reason.
    pub by_reason: InfeasibleCounts,
    /// alpha_max evaluations the candidates needed: each candidate's directions up to
    /// the one at which it was pruned, or all of them. A group of batches evaluated in
    /// one parallel call ([`Planner::batch_group`]) can run some directions past that
    /// point before its batch's own threshold is known; those are not counted, so that
    /// the count, like the result, is the same for any group size and thread count.
    pub alpha_max_evaluations: usize,
}

/// The first infeasible candidate of a reason, for diagnostics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InfeasibleExample {
    /// Its reason.
    pub reason: Reason,
    /// The candidate's index.
    pub index: usize,
    /// The evaluator's message.
    pub message: String,
}

/// The planner's result. Its JSON (serde) is the same, byte for byte, for the same
/// scenario, task, space, budget, seed, top and batch size, whatever the thread count.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanResult {
    /// The scenario file.
    pub scenario: PathBuf,
    /// Seed of the quasi-random sequence.
    pub seed: u64,
    /// Candidates the run was allowed.
    pub budget: usize,
    /// The space searched (budget and seed as run).
    pub space: SearchSpace,
    /// The task's directions.
    pub directions: Vec<TaskReport>,
    /// The best candidate (`None` when none was feasible).
    pub best: Option<Candidate>,
    /// The ranked list, best first (ties: earlier candidate first).
    pub top: Vec<Candidate>,
    /// What the search evaluated.
    pub counts: Counts,
    /// The first infeasible candidate of each reason met.
    pub infeasible_examples: Vec<InfeasibleExample>,
    /// Whether the run was cancelled before spending its budget.
    pub interrupted: bool,
    /// Whether this is the result of a finished run (false for an interrupted run and
    /// for the snapshots of [`Planner::on_snapshot`]).
    pub complete: bool,
    /// Why no grasp is feasible, when `best` is `None` (absent from the JSON otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub no_feasible: Option<NoFeasible>,
    /// What the run kept in memory at most (not serialised): a check that memory
    /// follows the ranking and the batch, not the budget.
    #[serde(skip)]
    pub retained: Retained,
}

/// Why a plan found no feasible grasp.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NoFeasible {
    /// The reason: the one that stopped the search, or the most frequent one.
    pub reason: Reason,
    /// Whether the search stopped after the first candidate because every candidate
    /// must fail the same way (contacts the search does not move cannot be placed).
    pub stopped_early: bool,
    /// The fingers that cannot reach their fixed contacts (when `stopped_early` with
    /// reason `unreachable`), in contact order.
    pub fingers: Vec<String>,
    /// For people: what failed and what to change.
    pub message: String,
}

/// The largest amounts of per-candidate state a run held at once.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Retained {
    /// Unit-cube points kept (those of the ranked candidates: at most max(top, 16)).
    pub points: usize,
    /// Candidates ranked (at most max(top, 16)).
    pub ranked: usize,
    /// Candidates of one parallel call (at most [`Planner::batch_group`] times the batch
    /// size in the global phase, 4 (2 d + 2) in the refinement, d the number of
    /// continuous coordinates).
    pub batch: usize,
}

impl PlanResult {
    /// The best design, to check or execute ([`check_grasp`], [`PreparedGrasp`]).
    pub fn best_design(&self) -> Option<&Design> {
        self.best.as_ref().map(|c| &c.design)
    }
}
