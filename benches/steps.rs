//! Steps and evaluations per alpha_max on the scenarios of real work (issue 15 items 1
//! and 2; `tests/support/step_sets.rs`): for each set, over a fixed set of 128
//! directions (100 unit forces and 28 moments on Fibonacci spheres), the median and
//! worst number of accepted steps and of state evaluations per alpha_max (and the
//! evaluations' mean, which throughput follows), printed as a
//! table (machine-independent), then the time of one alpha_max (criterion, over the
//! first 16 directions, throughput per alpha_max).
//!
//! Run: `cargo bench --bench steps -- --warm-up-time 1 --measurement-time 3`. The
//! Allegro, LEAP and Franka sets need `../shared/robots` (skipped with a message).

#[path = "../tests/support/step_sets.rs"]
mod step_sets;

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use graspwell::analysis::{Workspace, alpha_max, preload};
use step_sets::{bench_directions, run, sets, step_stats};

fn steps(c: &mut Criterion) {
    let dirs = bench_directions();
    let all = sets();
    println!(
        "\n| set | paths | steps median | steps worst | evaluations median | evaluations mean | evaluations worst | per alpha_max |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    for set in &all {
        let t = Instant::now();
        let r = run(set, &dirs, None);
        let dt = t.elapsed().as_secs_f64() / dirs.len() as f64;
        let (n, sm, sw, em, ew) = step_stats(&r);
        // The mean is what throughput follows (the median hides the tail).
        let integrated: Vec<usize> = r
            .iter()
            .filter(|a| a.evaluations > 1)
            .map(|a| a.evaluations)
            .collect();
        let mean = integrated.iter().sum::<usize>() as f64 / integrated.len().max(1) as f64;
        println!(
            "| {} | {n} | {sm} | {sw} | {em} | {mean:.1} | {ew} | {:.3} ms |",
            set.name,
            dt * 1e3
        );
    }
    println!("(per alpha_max: wall time of the 128 directions over 128, preload included)\n");

    let mut g = c.benchmark_group("steps");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    let sub = &dirs[..16];
    g.throughput(Throughput::Elements(sub.len() as u64));
    for set in &all {
        let sc = &set.scenario;
        let grasp = sc.grasp(set.young_modulus).unwrap();
        let pre = preload(&grasp, &sc.squeeze, &sc.q_start, &sc.settings).unwrap();
        let mut ws = Workspace::new(&grasp);
        g.bench_function(set.name.replace([',', ' '], "_"), |b| {
            b.iter(|| {
                for d in sub {
                    black_box(alpha_max(&grasp, &pre, d, &sc.settings, &mut ws).unwrap());
                }
            })
        });
    }
    g.finish();
}

criterion_group!(benches, steps);
criterion_main!(benches);
