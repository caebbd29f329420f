//! The evaluator on the paper case (examples/paper_table1.toml, robots/paper_hand):
//! one step of the continuation (three New_State evaluations: contact frames,
//! forward kinematics, G, J, C, K_O and the geometric tangent), one alpha_max to a
//! 1e-6 relative tolerance, the full Table 1 (2 preloads, 12 alpha_max) and the
//! Figure 4 sweep (100 values of E, each a preload and one alpha_max).
//!
//! Run on one core: `taskset -c 0 cargo bench --bench analysis`.

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use graspwell::analysis::{Stepping, Workspace, alpha_max, integrate_to, preload};
use graspwell::io::load_scenario;
use graspwell::study::{SweepParam, evaluate_table, sweep};

fn analysis(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let sc =
        load_scenario(&root.join("examples/paper_table1.toml")).unwrap_or_else(|e| panic!("{e}"));
    let grasp = sc.grasp(Some(15.0e9)).unwrap_or_else(|e| panic!("{e}"));
    let pre =
        preload(&grasp, &sc.squeeze, &sc.q_start, &sc.settings).unwrap_or_else(|e| panic!("{e}"));
    let mut ws = Workspace::new(&grasp);
    let dir = sc.directions[0].direction;

    let mut g = c.benchmark_group("paper_case");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));

    // 100 fixed steps to 10 N along (-s, 0, -s): throughput is per step.
    const STEPS: usize = 100;
    g.throughput(Throughput::Elements(STEPS as u64));
    g.bench_function("heun_step", |b| {
        b.iter(|| {
            integrate_to(
                &grasp,
                &pre,
                &dir,
                10.0,
                &sc.settings,
                Stepping::Fixed(STEPS),
                &mut ws,
            )
            .unwrap()
        })
    });

    g.throughput(Throughput::Elements(1));
    let mut tight = sc.settings;
    tight.alpha_tolerance = 1e-6;
    for (k, name) in [(0usize, "alpha_max_diagonal"), (3, "alpha_max_axial")] {
        let d = sc.directions[k].direction;
        g.bench_function(name, |b| {
            b.iter(|| black_box(alpha_max(&grasp, &pre, &d, &tight, &mut ws).unwrap()))
        });
    }
    g.bench_function("preload", |b| {
        b.iter(|| black_box(preload(&grasp, &sc.squeeze, &sc.q_start, &sc.settings).unwrap()))
    });
    g.bench_function("table1_12_evaluations", |b| {
        b.iter(|| black_box(evaluate_table(&sc).unwrap()))
    });

    let fig4 =
        load_scenario(&root.join("examples/paper_fig4.toml")).unwrap_or_else(|e| panic!("{e}"));
    let values: Vec<f64> = (0..100)
        .map(|i| 1.5e10 + 3.5e10 * i as f64 / 99.0)
        .collect();
    g.bench_function("fig4_sweep_100_values", |b| {
        b.iter(|| black_box(sweep(&fig4, SweepParam::YoungModulus, &values).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, analysis);
criterion_main!(benches);
