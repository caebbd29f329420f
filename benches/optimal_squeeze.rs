//! The cone programme of docs/model.md section 6 on the paper case
//! (examples/paper_table1.toml, E = 15 GPa): the optimal squeeze against the six
//! directions of eq. 26 (target: <= 2 ms), the same with the preload's squeeze fixed,
//! and the closed-form linear margin of a fixed squeeze for comparison.
//!
//! Run on one core: `taskset -c 0 cargo bench --bench optimal_squeeze`.

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use graspwell::analysis::{
    SqueezeOptions, SqueezeStatus, TaskDirection, Workspace, linear_margin, optimal_squeeze,
    optimal_squeeze_with, preload,
};
use graspwell::io::load_scenario;

fn optimal(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let sc =
        load_scenario(&root.join("examples/paper_table1.toml")).unwrap_or_else(|e| panic!("{e}"));
    let grasp = sc.grasp(Some(15.0e9)).unwrap_or_else(|e| panic!("{e}"));
    let pre =
        preload(&grasp, &sc.squeeze, &sc.q_start, &sc.settings).unwrap_or_else(|e| panic!("{e}"));
    let mut ws = Workspace::new(&grasp);
    let dirs: Vec<TaskDirection> = sc.directions_as_task(1.0);
    assert_eq!(dirs.len(), 6);
    let r = optimal_squeeze(&grasp, &pre, &dirs, &sc.settings, &mut ws).unwrap();
    assert_eq!(r.status, SqueezeStatus::Optimal);
    eprintln!(
        "optimal squeeze, 6 directions: t = {:.4}, lambda = {:.3} N, {} iterations",
        r.margin, r.lambda, r.solver.iterations
    );
    let fixed = SqueezeOptions {
        fixed_internal: Some(pre.f_c.clone()),
        ..SqueezeOptions::default()
    };

    let mut g = c.benchmark_group("optimal_squeeze");
    g.sample_size(50)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    g.bench_function("paper_6_directions", |b| {
        b.iter(|| black_box(optimal_squeeze(&grasp, &pre, &dirs, &sc.settings, &mut ws).unwrap()))
    });
    g.bench_function("paper_6_directions_fixed_squeeze", |b| {
        b.iter(|| {
            black_box(
                optimal_squeeze_with(&grasp, &pre, &dirs, &sc.settings, &fixed, &mut ws).unwrap(),
            )
        })
    });
    g.bench_function("linear_margin_6_directions", |b| {
        b.iter(|| {
            black_box(linear_margin(&grasp, &pre, &pre.f_c, &dirs, &sc.settings, &mut ws).unwrap())
        })
    });
    g.finish();
}

criterion_group!(benches, optimal);
criterion_main!(benches);
