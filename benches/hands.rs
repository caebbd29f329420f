//! The public hands of `../shared/robots` (issue 10), on the grasps of `cli/tests/hands.rs`
//! (`tests/support/hand_scenarios.rs`): alpha_max per direction for each hand, by
//! continuation and in linear mode (the time of the 12 directions of its scenario,
//! reported per direction through the throughput), and a 5000-candidate plan on the
//! Allegro and on the Franka hand (gains and squeeze vary; the contacts are fixed).
//! Skipped, with a message, when `../shared/robots` is absent.
//!
//! Run on one core: `taskset -c 0 cargo bench --bench hands`.

#[path = "../tests/support/hand_scenarios.rs"]
mod hand_scenarios;

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use graspwell::analysis::{TaskDirection, alpha_max, alpha_max_linear, preload};
use graspwell::planner::{Planner, workspace};
use hand_scenarios::{CASES, scenario};

fn hands(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    if !root.join("../shared/robots").is_dir() {
        eprintln!("SKIPPED benches/hands.rs: ../shared/robots is absent");
        return;
    }
    let mut g = c.benchmark_group("hands");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    for case in CASES {
        let sc = scenario(case);
        let grasp = sc.grasp(None).unwrap();
        let pre = preload(&grasp, &sc.squeeze, &sc.q_start, &sc.settings).unwrap();
        let mut ws = workspace(&sc).unwrap();
        let name = case.file.trim_end_matches(".toml");
        g.throughput(Throughput::Elements(sc.directions.len() as u64));
        g.bench_function(format!("{name}/alpha_max_continuation"), |b| {
            b.iter(|| {
                for d in &sc.directions {
                    black_box(
                        alpha_max(&grasp, &pre, &d.direction, &sc.settings, &mut ws).unwrap(),
                    );
                }
            })
        });
        g.bench_function(format!("{name}/alpha_max_linear"), |b| {
            b.iter(|| {
                for d in &sc.directions {
                    black_box(
                        alpha_max_linear(&grasp, &pre, &d.direction, &sc.settings, &mut ws)
                            .unwrap(),
                    );
                }
            })
        });
    }
    g.finish();

    // Soft-finger against point contacts (docs/model.md section 11.3) on the Franka
    // hand's grasp, per alpha_max over the directions both resist (the moment about
    // the contact line, 8 and 9, is uncontrollable with point contacts).
    let mut g = c.benchmark_group("soft");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    let case = CASES.iter().find(|c| c.file == "franka_hand.toml").unwrap();
    for (label, sc) in [
        ("point", scenario(case)),
        ("soft", hand_scenarios::franka_soft_scenario()),
    ] {
        let grasp = sc.grasp(None).unwrap();
        let pre = preload(&grasp, &sc.squeeze, &sc.q_start, &sc.settings).unwrap();
        let mut ws = workspace(&sc).unwrap();
        let dirs: Vec<_> = (0..sc.directions.len())
            .filter(|k| *k != 8 && *k != 9)
            .map(|k| sc.directions[k].direction)
            .collect();
        g.throughput(Throughput::Elements(dirs.len() as u64));
        g.bench_function(format!("franka_{label}/alpha_max_continuation"), |b| {
            b.iter(|| {
                for d in &dirs {
                    black_box(alpha_max(&grasp, &pre, d, &sc.settings, &mut ws).unwrap());
                }
            })
        });
        g.bench_function(format!("franka_{label}/alpha_max_linear"), |b| {
            b.iter(|| {
                for d in &dirs {
                    black_box(alpha_max_linear(&grasp, &pre, d, &sc.settings, &mut ws).unwrap());
                }
            })
        });
    }
    g.finish();

    let mut g = c.benchmark_group("hands_plan");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(100))
        .measurement_time(Duration::from_secs(5));
    for file in ["allegro_right.toml", "franka_hand.toml"] {
        let case = CASES.iter().find(|c| c.file == file).unwrap();
        let sc = scenario(case);
        // The force directions: the Franka hand's moment about its contact line is
        // uncontrollable (alpha_max 0 for every candidate).
        let mut task: Vec<TaskDirection> = sc.directions_as_task(1.0);
        task.truncate(6);
        g.throughput(Throughput::Elements(5000));
        g.bench_function(
            format!("{}/plan_5000", file.trim_end_matches(".toml")),
            |b| {
                b.iter(|| {
                    let plan = Planner::from_scenario(&sc, &task)
                        .unwrap()
                        .budget(5000)
                        .seed(1)
                        .run()
                        .unwrap();
                    assert!(plan.best.is_some());
                    black_box(plan)
                })
            },
        );
    }
    g.finish();
}

criterion_group!(benches, hands);
criterion_main!(benches);
