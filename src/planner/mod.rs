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
mod halton;
mod space;

pub use candidate::{
    Candidate, Check, ContactReport, Design, DirectionResult, Infeasible, JointGain, Outcome,
    Phase, Placement, PreparedGrasp, Reason, check_grasp, evaluate_candidate, validate_directions,
    workspace,
};
pub use collision::HandCollision;
pub use space::{
    ContactRange, DEFAULT_BUDGET, DEFAULT_REFINE, GainMode, Interval, PoseRange, SearchSpace,
};

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use rayon::prelude::*;
use serde::Serialize;

use crate::analysis::{TaskDirection, Workspace};
use crate::error::{Error, Result, Source};
use crate::io::Scenario;
use candidate::{evaluate_design_traced, reprune};
use halton::{ScrambledHalton, SplitMix64};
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

    /// Run the search. Errors: bad directions, a space that does not fit the scenario
    /// (fields named as in `[search]`), budget, threads, top or batch size 0 (named as
    /// the builder methods).
    pub fn run(mut self) -> Result<PlanResult> {
        let scenario = Arc::clone(&self.scenario);
        let sc: &Scenario = &scenario;
        validate_directions(&self.directions, sc.settings.alpha_cap, &Source::Api)?;
        for (name, v) in [
            ("budget", self.budget),
            ("top", self.top),
            ("batch_size", self.batch),
            ("batch_group", self.group),
        ] {
            if v == 0 {
                return Err(Error::input(Source::Api, name, "must be at least 1"));
            }
        }
        if self.threads == Some(0) {
            return Err(Error::input(Source::Api, "threads", "must be at least 1"));
        }
        if let Some(t) = self.threads.filter(|&t| t > MAX_THREADS) {
            return Err(Error::input(
                Source::Api,
                "threads",
                format!("{t} is more than {MAX_THREADS} (each is an operating-system thread)"),
            ));
        }
        let mut space = self.space.clone();
        space.budget = self.budget;
        space.seed = self.seed;
        let resolved = space.resolve(sc, &Source::Api)?;
        let head = Head {
            scenario: sc.path.clone(),
            seed: self.seed,
            budget: self.budget,
            space: space.clone(),
            directions: self
                .directions
                .iter()
                .map(|d| TaskReport {
                    name: d.name.clone(),
                    wrench: d.direction.wrench_w.into(),
                    required: d.required,
                })
                .collect(),
        };
        let pool = match self.threads {
            None => None,
            Some(t) => Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(t)
                    .build()
                    .map_err(|e| Error::Internal(format!("cannot start {t} threads: {e}")))?,
            ),
        };
        let base = sc.grasp(None)?;
        let dirs = &self.directions;
        // One workspace per worker thread for the whole run: made per rayon split
        // instead, they cost a tenth of the 2-thread throughput. A workspace carries no
        // state from one evaluation to the next, so which thread takes which job does
        // not change any result.
        let n_workers = pool
            .as_ref()
            .map_or_else(rayon::current_num_threads, |p| p.current_num_threads());
        let workspaces: Vec<Mutex<Workspace>> = (0..n_workers.max(1))
            .map(|_| Mutex::new(Workspace::new(&base)))
            .collect();
        // Evaluate a batch in parallel; results (with the margins of the directions
        // evaluated, for `reprune`) in job order.
        let evaluate_batch = |jobs: &[Job]| -> Vec<(Outcome, usize, Vec<f64>)> {
            let work = || {
                jobs.par_iter()
                    .map(|job| {
                        let i = rayon::current_thread_index().unwrap_or(0) % workspaces.len();
                        match workspaces[i].try_lock() {
                            Ok(mut ws) => {
                                evaluate_design_traced(sc, &job.design, dirs, &mut ws, job.prune_at)
                            }
                            // Taken by this very thread (a nested parallel call inside
                            // the evaluation stole this job) or poisoned: never wait,
                            // use a fresh workspace.
                            Err(_) => {
                                let mut ws = Workspace::new(&base);
                                evaluate_design_traced(sc, &job.design, dirs, &mut ws, job.prune_at)
                            }
                        }
                    })
                    .collect()
            };
            match &pool {
                Some(p) => p.install(work),
                None => work(),
            }
        };

        let dim = resolved.dim();
        let d_cont = resolved.continuous.len();
        let budget = self.budget;
        let (n_global, n_refine) = if dim == 0 {
            (1, 0)
        } else if d_cont == 0 {
            (budget, 0)
        } else {
            let r = ((budget as f64) * space.refine).round() as usize;
            let r = r.min(budget - 1);
            (budget - r, r)
        };
        let mut st = State::new(self.top.max(START_POOL), self.prune);
        st.report_pose = resolved.pose.is_some();
        let halton = ScrambledHalton::new(dim, self.seed);
        let cancelled =
            |c: &Option<Arc<AtomicBool>>| c.as_ref().is_some_and(|f| f.load(Ordering::SeqCst));
        let mut interrupted = false;

        // 0. Contacts that the search does not move are placed (inverse kinematics from
        // q_start) the same way for every candidate, whatever its gains and squeeze: if
        // that placement fails, every candidate fails with it, so evaluate the first one
        // (for its counts) and stop instead of repeating it for the whole budget.
        let mut stop = None;
        if !resolved.placement_varies() {
            if let Some(failure) = fixed_placement_failure(sc, &resolved.base) {
                let mut u = vec![0.0; dim];
                halton.point(0, &mut u);
                let job = Job {
                    design: resolved.design(sc, &u),
                    prune_at: f64::NEG_INFINITY,
                    point: u,
                };
                st.note_batch(1);
                let out = evaluate_batch(std::slice::from_ref(&job));
                for (o, n, _) in out {
                    st.record(job.point.clone(), (o, n), Phase::Global);
                }
                stop = Some(failure);
            }
        }

        // 1. Global sampling. Batches are evaluated in groups of up to GROUP_MAX in one
        // parallel call, so that the threads wait for the slowest candidate once per
        // group rather than once per batch (a candidate's cost varies by orders of
        // magnitude: an unreachable placement costs nothing, a feasible one its
        // alpha_max). The group's candidates are evaluated with the pruning threshold
        // known at its start, which is at or below their own batch's (the K-th best
        // score only rises); each batch is then recorded in order with its own
        // threshold, re-pruned from the directions evaluated (`reprune`, exact), so
        // the record, and so the result, is that of one batch at a time. The group's
        // size does not depend on the thread count.
        let mut next = if stop.is_some() { n_global } else { 0 };
        let mut group = 1.min(self.group);
        'global: while next < n_global {
            if cancelled(&self.cancel) {
                interrupted = true;
                break;
            }
            let lag_at = st.threshold();
            let mut ends = Vec::with_capacity(group);
            let mut end = next;
            for _ in 0..group {
                if end >= n_global {
                    break;
                }
                end = (end + self.batch).min(n_global);
                ends.push(end);
            }
            group = (2 * group).min(self.group);
            let jobs: Vec<Job> = (next..end)
                .map(|i| {
                    let mut u = vec![0.0; dim];
                    halton.point(i as u64, &mut u);
                    Job {
                        design: resolved.design(sc, &u),
                        prune_at: lag_at,
                        point: u,
                    }
                })
                .collect();
            st.note_batch(jobs.len());
            let out = evaluate_batch(&jobs);
            let mut results = jobs.into_iter().zip(out);
            for (b, &batch_end) in ends.iter().enumerate() {
                if b > 0 && cancelled(&self.cancel) {
                    // As if stopped between batches: the rest of the group is dropped.
                    interrupted = true;
                    break 'global;
                }
                let prune_at = st.threshold();
                for _ in next..batch_end {
                    let Some((job, (o, n, margins))) = results.next() else {
                        break;
                    };
                    let o = reprune(o, n, &margins, dirs.len(), prune_at);
                    st.record(job.point, o, Phase::Global);
                }
                if let Some(f) = &mut self.progress {
                    f(st.evaluated(), budget, st.ranked.first());
                }
                if let Some(f) = &mut self.snapshot {
                    f(&st.result(&head, self.top, false, false));
                }
                next = batch_end;
            }
        }

        // 2. Local refinement: compass search from the best global candidates (the
        // ranking at the end of the global phase, best first).
        let h0 = (0.5 * (n_global as f64).powf(-1.0 / d_cont.max(1) as f64)).clamp(0.01, 0.25);
        let mut queue: std::collections::VecDeque<(Vec<f64>, f64)> = st
            .ranked
            .iter()
            .zip(&st.ranked_points)
            .map(|(c, u)| (u.clone(), c.score))
            .collect();
        let mut starts: Vec<Start> = Vec::new();
        let mut round: u64 = 0;
        let stop_at = st.evaluated() + n_refine;
        while stop.is_none() && !interrupted && n_refine > 0 && st.evaluated() < stop_at {
            if cancelled(&self.cancel) {
                interrupted = true;
                break;
            }
            starts.retain(|s| s.h >= H_MIN);
            while starts.len() < STARTS {
                match queue.pop_front() {
                    Some((point, score)) => starts.push(Start {
                        point,
                        score,
                        h: h0,
                        momentum: None,
                    }),
                    None => break,
                }
            }
            if starts.is_empty() {
                break;
            }
            let threshold = st.threshold();
            let mut jobs = Vec::new();
            let mut owner = Vec::new();
            round += 1;
            let mut rng = SplitMix64::new(self.seed ^ round.wrapping_mul(0xA076_1D64_78BD_642F));
            for (s_idx, s) in starts.iter().enumerate() {
                // Poll directions: the coordinate axes on even rounds, a random
                // orthonormal basis (a Householder reflection of them) on odd rounds, so
                // that ridges not aligned with the axes are followed too; after a
                // success, also the pattern moves u + m and u + 2 m along the last
                // displacement m (Hooke and Jeeves), which follow a ridge once a poll
                // has found its direction.
                let v = (round % 2 == 1).then(|| random_unit(&mut rng, d_cont));
                let mut trials: Vec<Vec<f64>> = Vec::with_capacity(2 * d_cont + 2);
                for k in 0..d_cont {
                    for sign in [1.0, -1.0] {
                        let mut u = s.point.clone();
                        for (c, uc) in u[..d_cont].iter_mut().enumerate() {
                            let e = match &v {
                                None => (c == k) as u8 as f64,
                                Some(v) => (c == k) as u8 as f64 - 2.0 * v[c] * v[k],
                            };
                            *uc = (*uc + sign * s.h * e).clamp(0.0, 1.0);
                        }
                        trials.push(u);
                    }
                }
                if let Some(m) = &s.momentum {
                    for f in [1.0, 2.0] {
                        let mut u = s.point.clone();
                        for (uc, mc) in u.iter_mut().zip(m) {
                            *uc = (*uc + f * mc).clamp(0.0, 1.0);
                        }
                        trials.push(u);
                    }
                }
                for u in trials {
                    if u == s.point {
                        continue;
                    }
                    jobs.push(Job {
                        design: resolved.design(sc, &u),
                        prune_at: threshold.min(s.score),
                        point: u,
                    });
                    owner.push(s_idx);
                }
            }
            jobs.truncate(stop_at - st.evaluated());
            if jobs.is_empty() {
                break;
            }
            st.note_batch(jobs.len());
            let out = evaluate_batch(&jobs);
            let mut best_move: Vec<Option<(f64, Vec<f64>)>> = vec![None; starts.len()];
            for ((job, (o, n, _)), &s_idx) in jobs.into_iter().zip(out).zip(&owner) {
                let o = (o, n);
                let score = match &o.0 {
                    Outcome::Feasible(c) => Some(c.score),
                    _ => None,
                };
                if let Some(score) = score {
                    let beats = match &best_move[s_idx] {
                        Some((b, _)) => score > *b,
                        None => score > starts[s_idx].score,
                    };
                    if beats {
                        best_move[s_idx] = Some((score, job.point.clone()));
                    }
                }
                st.record(job.point, o, Phase::Refine);
            }
            for (s, m) in starts.iter_mut().zip(best_move) {
                match m {
                    Some((score, point)) => {
                        s.momentum = Some((0..d_cont).map(|c| point[c] - s.point[c]).collect());
                        s.score = score;
                        s.point = point;
                        s.h = (2.0 * s.h).min(h0);
                    }
                    None => {
                        s.h *= 0.5;
                        s.momentum = None;
                    }
                }
            }
            if let Some(f) = &mut self.progress {
                f(st.evaluated(), budget, st.ranked.first());
            }
            if let Some(f) = &mut self.snapshot {
                f(&st.result(&head, self.top, false, false));
            }
        }

        let mut result = st.result(&head, self.top, interrupted, !interrupted);
        if result.best.is_none() {
            result.no_feasible = Some(stop.unwrap_or_else(|| st.no_feasible()));
        }
        Ok(result)
    }
}

/// Why the placement of contacts that no candidate moves fails, if it does: the object
/// model does not cover their layout, or inverse kinematics from q_start cannot reach
/// them. Both are computed exactly as every candidate's evaluation computes them first
/// (`Design::grasp`, then the placement of the preload), on inputs that gains and
/// squeeze do not change, so every candidate would fail the same way.
fn fixed_placement_failure(sc: &Scenario, design: &Design) -> Option<NoFeasible> {
    let grasp = match design.grasp(sc) {
        Ok(g) => g,
        Err(e) => {
            return Some(NoFeasible {
                reason: Reason::of(&e),
                stopped_early: true,
                fingers: Vec::new(),
                message: format!(
                    "the object model refuses the contacts the search does not move ({e}); every candidate has these contacts: move them, or give them a search range"
                ),
            });
        }
    };
    let hand = grasp.hand;
    let x0 = &grasp.object.x0_oc;
    // The placement tolerance of the preload (a bad one fails every candidate alike,
    // so their own evaluation reports it).
    let ik = sc
        .settings
        .placement_ik(crate::analysis::grasp_scale(&grasp.x_wo, x0))
        .ok()?;
    let place = |fingers: &[usize], x_oc: &[nalgebra::Isometry3<f64>]| {
        let mut data = crate::hand::HandData::new(hand);
        let mut q = sc.q_start.clone();
        crate::grasp::place_fingers(hand, &mut data, &grasp.x_wo, fingers, x_oc, &mut q, &ik)
    };
    let e = place(&grasp.fingers, x0).err()?;
    // Placement names every contact it misses (ContactsUnreachable) or the one finger
    // of a single target (Unreachable); anything else is not a miss of the targets: let
    // the candidates' own evaluation report it.
    let fingers: Vec<String> = match &e {
        Error::ContactsUnreachable { misses } => {
            let mut f: Vec<String> = Vec::with_capacity(misses.len());
            for m in misses {
                if !f.contains(&m.finger) {
                    f.push(m.finger.clone());
                }
            }
            f
        }
        Error::Unreachable { finger, .. } => vec![finger.clone()],
        _ => return None,
    };
    let names = fingers
        .iter()
        .map(|f| format!("'{f}'"))
        .collect::<Vec<_>>()
        .join(", ");
    Some(NoFeasible {
        reason: Reason::of(&e),
        stopped_early: true,
        message: format!(
            "the contacts the search does not move cannot be placed: finger{} {names} cannot reach {} contact within the joint limits ({e}); every candidate has these contacts, whatever its gains and squeeze: move the object or the contacts, or give them a search range",
            if fingers.len() == 1 { "" } else { "s" },
            if fingers.len() == 1 { "its" } else { "their" },
        ),
        fingers,
    })
}

/// A random unit vector in `d` dimensions (normalised Gaussian components, Box-Muller).
fn random_unit(rng: &mut SplitMix64, d: usize) -> Vec<f64> {
    loop {
        let mut v: Vec<f64> = (0..d)
            .map(|_| {
                let u1 = ((rng.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
                let u2 = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
                (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
            })
            .collect();
        let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if n > 1e-6 {
            v.iter_mut().for_each(|x| *x /= n);
            return v;
        }
    }
}

/// What every result of a run repeats.
struct Head {
    scenario: PathBuf,
    seed: u64,
    budget: usize,
    space: SearchSpace,
    directions: Vec<TaskReport>,
}

/// One candidate to evaluate.
struct Job {
    design: Design,
    prune_at: f64,
    /// Its unit-cube point.
    point: Vec<f64>,
}

/// A refinement start.
struct Start {
    point: Vec<f64>,
    score: f64,
    h: f64,
    /// The last successful displacement (continuous coordinates), if the last round
    /// improved.
    momentum: Option<Vec<f64>>,
}

/// What the search has seen, in candidate order.
struct State {
    /// Length of the ranking.
    k: usize,
    prune: bool,
    /// The best candidates so far, best first (ties: smaller index first).
    ranked: Vec<Candidate>,
    /// The unit-cube point of each ranked candidate, in the same order: the refinement
    /// starts from them. Points of candidates outside the ranking are dropped, so the
    /// run's memory follows the ranking and the batch, not the budget.
    ranked_points: Vec<Vec<f64>>,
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
    report_pose: bool,
}

impl State {
    fn new(k: usize, prune: bool) -> Self {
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

    fn note_batch(&mut self, n: usize) {
        self.retained.batch = self.retained.batch.max(n);
    }

    fn evaluated(&self) -> usize {
        self.evaluated
    }

    /// The score a candidate must beat to enter the ranking (-inf while it is not full
    /// or without pruning).
    fn threshold(&self) -> f64 {
        if self.prune && self.ranked.len() >= self.k {
            self.ranked[self.k - 1].score
        } else {
            f64::NEG_INFINITY
        }
    }

    fn record(&mut self, point: Vec<f64>, (outcome, n_alpha): (Outcome, usize), phase: Phase) {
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

    fn result(&self, head: &Head, top: usize, interrupted: bool, complete: bool) -> PlanResult {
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
    fn no_feasible(&self) -> NoFeasible {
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
    /// Feasible so far, stopped early as dominated (see the module docs).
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

#[allow(dead_code)]
fn _assert_send_sync() {
    fn s<T: Send + Sync>() {}
    s::<Scenario>();
    s::<Resolved>();
}
