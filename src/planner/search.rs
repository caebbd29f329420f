//! The search itself, [`Planner::run`]: the fixed-placement check, the global sampling
//! and the pattern-search refinement that the planner's module docs describe, kept
//! apart from the builder so that mod.rs reads as the API.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use rayon::prelude::*;

use super::evaluation::{evaluate_design_traced, reprune};
use super::halton::{ScrambledHalton, SplitMix64};
use super::state::{Head, Job, Start, State};
use super::{
    Design, H_MIN, MAX_THREADS, NoFeasible, Outcome, Phase, PlanResult, Planner, Reason,
    START_POOL, STARTS, TaskReport, validate_directions,
};
use crate::analysis::Workspace;
use crate::error::{Error, Result, Source};
use crate::io::Scenario;

impl<'a> Planner<'a> {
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
