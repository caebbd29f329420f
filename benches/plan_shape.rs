//! The planner on shaped objects (issue 9): a full plan of 5000 candidates for the
//! bundled four-finger hand (16 joints) against the six directions of
//! examples/shape_task.toml, on 2 threads, for the box (examples/box_plan.toml: four
//! face regions) and the bottle mesh (examples/bottle_plan.toml: 4,992 triangles, four
//! ball regions), as `graspwell plan` runs it.
//!
//! Target (issue 9): a 5000-candidate plan in under 5 s on 2 threads. Run on an idle
//! machine: `cargo bench --bench plan_shape`.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use graspwell::analysis::TaskDirection;
use graspwell::io::{Scenario, load_scenario, load_task};
use graspwell::planner::Planner;

fn load(name: &str) -> (Scenario, Vec<TaskDirection>) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let sc = load_scenario(&root.join("examples").join(name)).unwrap_or_else(|e| panic!("{e}"));
    let task = load_task(&root.join("examples/shape_task.toml")).unwrap_or_else(|e| panic!("{e}"));
    (sc, task.directions)
}

fn plans(c: &mut Criterion) {
    let mut g = c.benchmark_group("plan_shape");
    g.sample_size(10);
    for name in ["box_plan.toml", "bottle_plan.toml"] {
        let (sc, dirs) = load(name);
        g.bench_function(format!("{name}/5000_candidates_2_threads"), |b| {
            b.iter(|| {
                Planner::from_scenario(&sc, &dirs)
                    .unwrap()
                    .budget(5000)
                    .threads(2)
                    .run()
                    .unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, plans);
criterion_main!(benches);
