//! The grasp planner (docs/model.md section 7): an outer search over contact placement on
//! the object (for a beam: each contact's axial position and side), joint-gain scales
//! and the squeeze intensity lambda, for the grasp with the best worst-case margin
//! min_j alpha_max(d_j) / s_j over a task's directions.
//!
//! ```no_run
//! use std::sync::Arc;
//! use std::sync::atomic::AtomicBool;
//! use graspwell::analysis::{Direction, TaskDirection};
//! use graspwell::io::load_scenario;
//! use graspwell::planner::Planner;
//!
//! # fn main() -> graspwell::Result<()> {
//! let scenario = load_scenario("examples/paper_plan.toml".as_ref())?;
//! let task = vec![TaskDirection {
//!     name: "+x".into(),
//!     direction: Direction::force([1.0, 0.0, 0.0]),
//!     required: 5.0, // N
//! }];
//! let stop = Arc::new(AtomicBool::new(false));
//! let result = Planner::from_scenario(&scenario, &task)? // the [search] table
//!     .budget(500)
//!     .seed(1)
//!     .threads(2)
//!     .on_progress(|done, total, best| {
//!         eprintln!("{done}/{total}: best {:?}", best.map(|c| c.score));
//!     })
//!     .cancel_flag(stop.clone())
//!     .run()?;
//! if let Some(best) = &result.best {
//!     println!("score {} at lambda = {} N", best.score, best.lambda);
//! }
//! # Ok(()) }
//! ```
//!
//! ## Search
//!
//! 1. **Global sampling.** The unit cube of the space's coordinates (one per contact
//!    axial range, one per gain scale, one for lambda, then one per contact with a choice
//!    of sides, split into equal parts) is covered by a scrambled Halton sequence
//!    (random digit permutations seeded by `seed`). Axial positions and lambda map
//!    uniformly, gain scales log-uniformly. A share `1 - refine` of the budget goes here.
//! 2. **Local refinement.** A pattern search from the best few candidates in parallel,
//!    over the continuous coordinates (sides stay those of the start). Each round polls,
//!    for each of 4 starts, +-h along an orthonormal basis: the coordinate axes on even
//!    rounds, a random basis (a Householder reflection seeded by `seed` and the round)
//!    on odd rounds, so that ridges that are not axis-aligned are followed too; after a
//!    successful round it also tries the pattern moves u + m and u + 2 m along the last
//!    displacement m (Hooke and Jeeves), which run along a ridge once a poll has found
//!    its direction. A start moves to its best improving trial (doubling h, up to h0)
//!    or halves h; a start whose h falls below 1e-3 is replaced by the next candidate
//!    of the global phase's ranking (its best max(top, 16)), until the budget is spent
//!    or no start is left. h0 = 0.5 n_global^(-1/d) (about half the spacing of the
//!    global samples, d the number of continuous coordinates), clamped to [0.01, 0.25].
//!    Optima of these grasps typically lie on a crease (where the object's energy takes
//!    over from friction as the binding constraint, alpha_max falls steeply), which an
//!    axis-aligned compass search cannot follow.
//!
//! Candidates are evaluated in parallel with rayon, in batches whose composition does
//! not depend on the thread count (a fixed batch size in the global phase, evaluated
//! in groups of up to [`GROUP_MAX`] batches per parallel call and re-pruned batch by
//! batch when recorded, see [`Planner::batch_group`]; one refinement round per batch);
//! every decision (ranking, moves, pruning
//! thresholds) is taken between batches from results gathered in candidate order, and
//! ties in score are broken by candidate index. So the result for a given seed is the
//! same, bit for bit, whatever the number of threads.
//!
//! **Pruning.** A candidate's margin along any one direction bounds its score from
//! above. The planner ranks the best K = max(top, 16) candidates; once K are ranked, a
//! candidate is evaluated direction by direction only while its running minimum margin
//! stays above the K-th best score known at the start of its batch (in the
//! refinement, also above its start's score). Below that it can neither enter the
//! ranking nor move a start nor become one, and is counted as pruned: pruning changes
//! the counts (a candidate whose evaluation would have failed along a later direction
//! is counted pruned, not infeasible), never the best candidate, the ranked list or the
//! search path. [`Planner::prune`] switches it off.
//!
//! A candidate is feasible when inverse kinematics reaches its contacts within the
//! joint limits, its finger configurations are not singular, the object model covers
//! its layout, the squeeze pattern pushes at every contact, and its preload stores at
//! most E_max in the object. Infeasible candidates are counted by [`Reason`].
//!
//! **Early stop.** When no coordinate moves a contact, every candidate has the same
//! contacts, and their placement (the object model on them, then inverse kinematics
//! from q_start) does not depend on gains or squeeze. The planner checks it once before
//! the search; if it fails, it evaluates the first candidate (for the counts) and
//! stops, with [`PlanResult::no_feasible`] naming the reason and the fingers that
//! cannot reach their contacts. Any run that ends without a feasible candidate says
//! why there too.
//!
//! **Memory.** Per candidate, a run keeps only the ranked ones (max(top, 16), with
//! their unit-cube points, from which the refinement starts) and the current batch:
//! its memory does not grow with the budget ([`PlanResult::retained`]).

mod candidate;
mod collision;
mod evaluation;
mod halton;
mod result;
mod search;
mod space;
mod state;

pub use candidate::{
    Candidate, Check, ContactReport, Design, DirectionResult, Infeasible, JointGain, Outcome,
    Phase, Placement, Reason,
};
pub use collision::HandCollision;
pub use evaluation::{
    PreparedGrasp, check_grasp, evaluate_candidate, validate_directions, workspace,
};
pub use result::{
    Counts, InfeasibleCounts, InfeasibleExample, NoFeasible, PlanResult, Retained, TaskReport,
};
pub use space::{
    ContactRange, DEFAULT_BUDGET, DEFAULT_REFINE, GainMode, Interval, PoseRange, SearchSpace,
};

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use crate::analysis::TaskDirection;
use crate::error::Result;
use crate::io::Scenario;
use space::Resolved;

/// Default length of the ranked list.
pub const DEFAULT_TOP: usize = 10;
/// Default number of candidates per parallel batch in the global phase.
pub const DEFAULT_BATCH: usize = 128;
/// Starts refined at once.
const STARTS: usize = 4;
/// The planner ranks at least this many candidates internally (the refinement's starts
/// come from the global phase's ranking, and pruning must not hide them).
const START_POOL: usize = 16;
/// Default of [`Planner::batch_group`]: most global batches evaluated in one parallel
/// call (the group doubles from one batch up to it).
pub const GROUP_MAX: usize = 8;
/// A start is abandoned once its step (in unit-cube coordinates) is below this.
const H_MIN: f64 = 1e-3;

/// Most worker threads [`Planner::threads`] accepts: each is an operating-system
/// thread with its own stack, and a hundred thousand of them take minutes to start.
pub const MAX_THREADS: usize = 1024;

/// Progress callback: (candidates evaluated, budget, best so far).
type Progress<'a> = Box<dyn FnMut(usize, usize, Option<&Candidate>) + 'a>;
/// Snapshot callback: the result so far.
type Snapshot<'a> = Box<dyn FnMut(&PlanResult) + 'a>;

/// What a planner holds its scenario by: it shares an `Arc` (no copy), takes an owned
/// scenario, or copies a borrowed one once (a scenario is small: its mesh and collision
/// geometry are shared), so that a planner owns what it uses and can live as long as
/// its caller needs (e.g. in a Python object).
pub trait IntoShared {
    /// The shared scenario.
    fn into_shared(self) -> Arc<Scenario>;
}

impl IntoShared for Arc<Scenario> {
    fn into_shared(self) -> Arc<Scenario> {
        self
    }
}

impl IntoShared for &Arc<Scenario> {
    fn into_shared(self) -> Arc<Scenario> {
        Arc::clone(self)
    }
}

impl IntoShared for Scenario {
    fn into_shared(self) -> Arc<Scenario> {
        Arc::new(self)
    }
}

impl IntoShared for &Scenario {
    fn into_shared(self) -> Arc<Scenario> {
        Arc::new(self.clone())
    }
}

/// The planner: a typed problem, built in code (a scenario: hand, object, friction,
/// pose, analysis settings; a task's directions; a search space), which it owns.
/// [`crate::io`] turns files into it ([`crate::io::search_space`]). Configure with the
/// builder methods, then [`Planner::run`]. The lifetime `'a` is the callbacks' only.
pub struct Planner<'a> {
    scenario: Arc<Scenario>,
    directions: Vec<TaskDirection>,
    space: SearchSpace,
    budget: usize,
    seed: u64,
    threads: Option<usize>,
    top: usize,
    batch: usize,
    group: usize,
    prune: bool,
    progress: Option<Progress<'a>>,
    snapshot: Option<Snapshot<'a>>,
    cancel: Option<Arc<AtomicBool>>,
}

impl<'a> Planner<'a> {
    /// A planner over `space` (budget and seed from it, until overridden) for the task
    /// `directions` (wrenches in W, each with its required magnitude s_j).
    pub fn new(
        scenario: impl IntoShared,
        directions: &[TaskDirection],
        space: SearchSpace,
    ) -> Self {
        Planner {
            scenario: scenario.into_shared(),
            directions: directions.to_vec(),
            budget: space.budget,
            seed: space.seed,
            space,
            threads: None,
            top: DEFAULT_TOP,
            batch: DEFAULT_BATCH,
            group: GROUP_MAX,
            prune: true,
            progress: None,
            snapshot: None,
            cancel: None,
        }
    }

    /// A planner over the scenario's `[search]` table, read by
    /// [`crate::io::search_space`].
    pub fn from_scenario(scenario: impl IntoShared, directions: &[TaskDirection]) -> Result<Self> {
        let scenario = scenario.into_shared();
        let space = crate::io::search_space(&scenario)?;
        Ok(Self::new(scenario, directions, space))
    }

    /// The scenario the planner holds.
    pub fn scenario(&self) -> &Arc<Scenario> {
        &self.scenario
    }

    /// Candidates to evaluate in all (> 0). The planner evaluates fewer only when the
    /// space has nothing to vary (one candidate), when every refinement start has
    /// converged and no candidate is left to start from, or when cancelled.
    pub fn budget(mut self, n: usize) -> Self {
        self.budget = n;
        self
    }

    /// Seed of the quasi-random sequence.
    pub fn seed(mut self, s: u64) -> Self {
        self.seed = s;
        self
    }

    /// Run on a rayon thread pool of `t` threads (> 0) of its own; by default, on the
    /// current rayon pool. The result does not depend on it.
    pub fn threads(mut self, t: usize) -> Self {
        self.threads = Some(t);
        self
    }

    /// Length of the ranked list (> 0; default [`DEFAULT_TOP`]).
    pub fn top(mut self, k: usize) -> Self {
        self.top = k;
        self
    }

    /// Candidates per parallel batch in the global phase (> 0; default
    /// [`DEFAULT_BATCH`]). Larger batches balance the threads better; smaller ones
    /// call back and check the cancel flag more often and prune more. Through pruning
    /// it changes the counts, not the candidates found.
    pub fn batch_size(mut self, b: usize) -> Self {
        self.batch = b;
        self
    }

    /// Whether dominated candidates stop early (default true; see the module docs).
    /// Pruning changes neither the best candidate nor the ranked list.
    pub fn prune(mut self, on: bool) -> Self {
        self.prune = on;
        self
    }

    /// Called on the calling thread after each batch with (candidates evaluated so far,
    /// budget, best candidate so far).
    pub fn on_progress(mut self, f: impl FnMut(usize, usize, Option<&Candidate>) + 'a) -> Self {
        self.progress = Some(Box::new(f));
        self
    }

    /// Called on the calling thread after each batch (after the progress callback)
    /// with the result so far, `complete = false`: the same schema as the final result,
    /// e.g. to keep a best-so-far file that survives a killed run. Costs a copy of the
    /// ranking per batch.
    pub fn on_snapshot(mut self, f: impl FnMut(&PlanResult) + 'a) -> Self {
        self.snapshot = Some(Box::new(f));
        self
    }

    /// Stop before the next batch once `flag` is set (e.g. by a Ctrl-C handler); the
    /// result then holds the best so far and `interrupted = true`.
    pub fn cancel_flag(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = Some(flag);
        self
    }

    /// Evaluate up to `g` (> 0) global batches in one parallel call (default
    /// [`GROUP_MAX`]): the threads then wait for the slowest candidate once per group
    /// instead of once per batch. The result does not depend on it (each batch is
    /// re-pruned with its own threshold when recorded); 1 evaluates batch by batch.
    pub fn batch_group(mut self, g: usize) -> Self {
        self.group = g;
        self
    }
}

#[allow(dead_code)]
fn _assert_send_sync() {
    fn s<T: Send + Sync>() {}
    s::<Scenario>();
    s::<Resolved>();
}
