//! What the search keeps between batches: the ranking (with the unit-cube points the
//! refinement starts from), the counts and the first infeasible example of each
//! reason, recorded in candidate order so that the result does not depend on the
//! thread count.

use std::path::PathBuf;

use super::{
    Candidate, Counts, Design, InfeasibleCounts, InfeasibleExample, NoFeasible, Outcome, Phase,
    PlanResult, Reason, Retained, SearchSpace, TaskReport,
};

/// What every result of a run repeats.
pub(super) struct Head {
    pub(super) scenario: PathBuf,
    pub(super) seed: u64,
    pub(super) budget: usize,
    pub(super) space: SearchSpace,
    pub(super) directions: Vec<TaskReport>,
}

/// One candidate to evaluate.
pub(super) struct Job {
    pub(super) design: Design,
    pub(super) prune_at: f64,
    /// Its unit-cube point.
    pub(super) point: Vec<f64>,
}

/// A refinement start.
pub(super) struct Start {
    pub(super) point: Vec<f64>,
    pub(super) score: f64,
    pub(super) h: f64,
    /// The last successful displacement (continuous coordinates), if the last round
    /// improved.
    pub(super) momentum: Option<Vec<f64>>,
}

/// What the search has seen, in candidate order.
pub(super) struct State {
    /// Length of the ranking.
    k: usize,
    prune: bool,
    /// The best candidates so far, best first (ties: smaller index first).
    pub(super) ranked: Vec<Candidate>,
    /// The unit-cube point of each ranked candidate, in the same order: the refinement
    /// starts from them. Points of candidates outside the ranking are dropped, so the
    /// run's memory follows the ranking and the batch, not the budget.
    pub(super) ranked_points: Vec<Vec<f64>>,
    /// Candidates evaluated so far (the next candidate's index).
    evaluated: usize,
    retained: Retained,
    feasible: usize,
    pruned: usize,
    global: usize,
    refine: usize,
    infeasible: [usize; 8],
    examples: [Option<InfeasibleExample>; 8],
    alpha_max_evaluations: usize,
    /// Whether candidates report their object pose (the search chooses it).
    pub(super) report_pose: bool,
}

impl State {
    pub(super) fn new(k: usize, prune: bool) -> Self {
        State {
            k,
            prune,
            // The list never holds more than the budget: do not reserve a `top` of
            // 10^11 (an allocation failure is an abort, not an error).
            ranked: Vec::with_capacity(k.min(1024) + 1),
            ranked_points: Vec::with_capacity(k.min(1024) + 1),
            evaluated: 0,
            retained: Retained::default(),
            feasible: 0,
            pruned: 0,
            global: 0,
            refine: 0,
            infeasible: [0; 8],
            examples: Default::default(),
            alpha_max_evaluations: 0,
            report_pose: false,
        }
    }

    pub(super) fn note_batch(&mut self, n: usize) {
        self.retained.batch = self.retained.batch.max(n);
    }

    pub(super) fn evaluated(&self) -> usize {
        self.evaluated
    }

    /// The score a candidate must beat to enter the ranking (-inf while it is not full
    /// or without pruning).
    pub(super) fn threshold(&self) -> f64 {
        if self.prune && self.ranked.len() >= self.k {
            self.ranked[self.k - 1].score
        } else {
            f64::NEG_INFINITY
        }
    }

    pub(super) fn record(
        &mut self,
        point: Vec<f64>,
        (outcome, n_alpha): (Outcome, usize),
        phase: Phase,
    ) {
        let index = self.evaluated;
        self.evaluated += 1;
        self.alpha_max_evaluations += n_alpha;
        match phase {
            Phase::Refine => self.refine += 1,
            _ => self.global += 1,
        }
        match outcome {
            Outcome::Feasible(mut c) => {
                self.feasible += 1;
                c.index = index;
                c.phase = phase;
                if self.report_pose {
                    c.object_pose = Some(Box::new(crate::pose::Pose::of(&c.design.x_wo)));
                }
                // Sorted by score, descending; an equal score ranks after (larger index).
                let at = self.ranked.partition_point(|t| t.score >= c.score);
                if at < self.k {
                    self.ranked.insert(at, c);
                    self.ranked.truncate(self.k);
                    self.ranked_points.insert(at, point);
                    self.ranked_points.truncate(self.k);
                    self.retained.points = self.retained.points.max(self.ranked_points.len());
                    self.retained.ranked = self.retained.ranked.max(self.ranked.len());
                }
            }
            Outcome::Pruned { .. } => self.pruned += 1,
            Outcome::Infeasible(inf) => {
                let r = Reason::ALL
                    .iter()
                    .position(|&r| r == inf.reason)
                    .unwrap_or(Reason::ALL.len() - 1);
                self.infeasible[r] += 1;
                if self.examples[r].is_none() {
                    self.examples[r] = Some(InfeasibleExample {
                        reason: inf.reason,
                        index,
                        message: inf.message,
                    });
                }
            }
        }
    }

    pub(super) fn result(
        &self,
        head: &Head,
        top: usize,
        interrupted: bool,
        complete: bool,
    ) -> PlanResult {
        PlanResult {
            scenario: head.scenario.clone(),
            seed: head.seed,
            budget: head.budget,
            space: head.space.clone(),
            directions: head.directions.clone(),
            best: self.ranked.first().cloned(),
            top: self.ranked.iter().take(top).cloned().collect(),
            counts: self.counts(),
            infeasible_examples: self.examples.iter().flatten().cloned().collect(),
            interrupted,
            complete,
            no_feasible: None,
            retained: self.retained,
        }
    }

    /// Why a search that ran to its end found nothing feasible: the most frequent
    /// reason (ties: in the order of [`Reason::ALL`]).
    pub(super) fn no_feasible(&self) -> NoFeasible {
        let mut reason = None;
        let mut most = 0;
        for (r, &n) in Reason::ALL.iter().zip(&self.infeasible) {
            if n > most {
                most = n;
                reason = Some(*r);
            }
        }
        let c = self.counts();
        let message = match reason {
            None => format!(
                "{} candidates evaluated, none infeasible: the run stopped before any was evaluated in full",
                c.evaluated
            ),
            Some(r) => format!(
                "all {} candidates evaluated are infeasible, {} of them {} (see infeasible_examples)",
                c.evaluated,
                most,
                r.name()
            ),
        };
        NoFeasible {
            reason: reason.unwrap_or(Reason::Other),
            stopped_early: false,
            fingers: Vec::new(),
            message,
        }
    }

    fn counts(&self) -> Counts {
        let f = |r: Reason| self.infeasible[Reason::ALL.iter().position(|&x| x == r).unwrap()];
        Counts {
            evaluated: self.evaluated(),
            global: self.global,
            refine: self.refine,
            feasible: self.feasible,
            pruned: self.pruned,
            infeasible: self.infeasible.iter().sum(),
            by_reason: InfeasibleCounts {
                unreachable: f(Reason::Unreachable),
                singular: f(Reason::Singular),
                energy: f(Reason::Energy),
                layout: f(Reason::Layout),
                no_squeeze: f(Reason::NoSqueeze),
                unstable: f(Reason::Unstable),
                collision: f(Reason::Collision),
                other: f(Reason::Other),
            },
            alpha_max_evaluations: self.alpha_max_evaluations,
        }
    }
}
