//! The planner on the paper case (examples/paper_plan.toml: the Table 1 grasp, wood,
//! E_max = 0.01 J, and its [search] table) with the six directions of eq. 26:
//!
//! - `alpha_max_throughput/{1,2}_threads`: alpha_max along the six directions from 32
//!   preloaded candidates of the search space (the first feasible global designs of
//!   seed 1), spread over a rayon pool of 1 or 2 threads with one workspace per thread
//!   made once (as the planner does);
//!   throughput in alpha_max evaluations per second. The 2-thread speed-up is printed
//!   at the end.
//! - `plan/5000_candidates_{2,1}_threads`: a full plan, 5000 candidates (the
//!   scenario's 40 % refinement), pruning on, as `graspwell plan` runs it.
//!
//! Targets (issue 4): >= 20,000 alpha_max/s on 2 cores, speed-up >= 1.8, full plan
//! <= 5 s on 2 cores. Run on an otherwise idle machine: `cargo bench --bench planner`.
//! The summary after the criterion groups gives, in three rounds of alternating blocks
//! of 41 sweeps on 1 and on 2 threads, the best and the median of each block: on a
//! shared machine the best filters out the host's noise, the median shows how much
//! there was.

use std::hint::black_box;
use std::path::Path;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use graspwell::analysis::{TaskDirection, Workspace};
use graspwell::io::{Scenario, load_scenario, load_task};
use graspwell::planner::{Planner, PreparedGrasp, SearchSpace, workspace};
use rayon::prelude::*;

/// The six directions of eq. 26: the bundled task `examples/paper_task.toml`.
fn eq26() -> Vec<TaskDirection> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    load_task(&root.join("examples/paper_task.toml"))
        .unwrap_or_else(|e| panic!("{e}"))
        .directions
}

fn scenario() -> Scenario {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    load_scenario(&root.join("examples/paper_plan.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// The first 32 feasible global designs of seed 1, placed and preloaded.
fn prepared(sc: &Scenario) -> Vec<PreparedGrasp<'_>> {
    let space = SearchSpace::from_scenario(sc).unwrap();
    space
        .global_designs(sc, 1, 200)
        .unwrap()
        .iter()
        .filter_map(|d| PreparedGrasp::new(sc, d).ok())
        .take(32)
        .collect()
}

/// alpha_max along every direction of every prepared grasp, on `pool`, each thread on
/// its own workspace of `wss` (made once, as a long-running pipeline would); returns
/// the number of evaluations.
fn sweep(
    grasps: &[PreparedGrasp],
    dirs: &[TaskDirection],
    pool: &rayon::ThreadPool,
    wss: &[Mutex<Workspace>],
) -> usize {
    pool.install(|| {
        grasps
            .par_iter()
            .map(|g| {
                let i = rayon::current_thread_index().unwrap_or(0);
                let mut ws = wss[i].try_lock().expect("one job at a time per thread");
                black_box(g.check(dirs, &mut ws).unwrap()).directions.len()
            })
            .sum()
    })
}

/// One workspace per thread of a `t`-thread pool.
fn workspaces(sc: &Scenario, t: usize) -> Vec<Mutex<Workspace>> {
    (0..t).map(|_| Mutex::new(workspace(sc).unwrap())).collect()
}

fn pool(t: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(t)
        .build()
        .unwrap()
}

fn planner(c: &mut Criterion) {
    let sc = scenario();
    let dirs = eq26();
    let grasps = prepared(&sc);
    assert_eq!(grasps.len(), 32);
    let n_alpha = (grasps.len() * dirs.len()) as u64;

    let mut g = c.benchmark_group("alpha_max_throughput");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3))
        .throughput(Throughput::Elements(n_alpha));
    for t in [1usize, 2] {
        let (p, wss) = (pool(t), workspaces(&sc, t));
        g.bench_function(format!("{t}_threads"), |b| {
            b.iter(|| sweep(&grasps, &dirs, &p, &wss))
        });
    }
    g.finish();

    let mut g = c.benchmark_group("plan");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(1))
        .measurement_time(Duration::from_secs(20));
    for t in [2usize, 1] {
        g.bench_function(format!("5000_candidates_{t}_threads"), |b| {
            b.iter(|| {
                let r = Planner::from_scenario(&sc, &dirs)
                    .unwrap()
                    .budget(5000)
                    .seed(1)
                    .threads(t)
                    .run()
                    .unwrap();
                black_box(r.best.map(|c| c.score))
            })
        });
    }
    g.finish();

    // The 2-thread speed-up of the throughput sweep: blocks of 41 back-to-back sweeps
    // (after one unmeasured sweep, so that the pool's threads are awake, as they are
    // through a plan's batches), 1 and 2 threads alternating three times so that both
    // see the same spells of host noise. Per block the best (what the code does on
    // quiet cores) and the median (what this machine gave).
    const REPS: usize = 41;
    let (p1, w1) = (pool(1), workspaces(&sc, 1));
    let (p2, w2) = (pool(2), workspaces(&sc, 2));
    let block = |p: &rayon::ThreadPool, w: &[Mutex<Workspace>]| {
        sweep(&grasps, &dirs, p, w);
        let mut ts: Vec<f64> = (0..REPS)
            .map(|_| {
                let t0 = Instant::now();
                sweep(&grasps, &dirs, p, w);
                t0.elapsed().as_secs_f64()
            })
            .collect();
        ts.sort_by(f64::total_cmp);
        (ts[0], ts[REPS / 2])
    };
    let rate = |t: f64| n_alpha as f64 / t;
    for round in 1..=3 {
        let (b1, m1) = block(&p1, &w1);
        let (b2, m2) = block(&p2, &w2);
        eprintln!(
            "alpha_max throughput, round {round} (best / median of {REPS}): 1 thread {:.0} / {:.0} per s, 2 threads {:.0} / {:.0} per s, speed-up {:.2} / {:.2}",
            rate(b1),
            rate(m1),
            rate(b2),
            rate(m2),
            b1 / b2,
            m1 / m2
        );
    }
    let r = Planner::from_scenario(&sc, &dirs)
        .unwrap()
        .budget(5000)
        .seed(1)
        .threads(2)
        .run()
        .unwrap();
    eprintln!(
        "plan of 5000 candidates: {} feasible, {} pruned, {} infeasible, {} alpha_max evaluations; best score {:?}",
        r.counts.feasible,
        r.counts.pruned,
        r.counts.infeasible,
        r.counts.alpha_max_evaluations,
        r.best.map(|c| c.score)
    );
}

criterion_group!(benches, planner);
criterion_main!(benches);
