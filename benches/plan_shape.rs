//! The planner on shaped objects (issue 9): a full plan of 5000 candidates for the
//! bundled four-finger hand (16 joints) against the six directions of
//! examples/shape_task.toml, on 2 threads, for the box (examples/box_plan.toml: four
//! face regions) and the bottle mesh (examples/bottle_plan.toml: 4,992 triangles, four
//! ball regions), as `graspwell plan` runs it.
//!
//! Target (issue 9): a 5000-candidate plan in under 5 s on 2 threads. Run on an idle
//! machine: `cargo bench --bench plan_shape`.
//!
//! `guards`: what one candidate's feasibility checks cost against the alpha_max
//! evaluations they guard, on the scenario's own design: placement (inverse kinematics
//! of every pad onto its contact), the preload and the collision query together
//! (`PreparedGrasp::new`), the collision query alone at the placed configuration, and
//! alpha_max along the task's six directions. On the bundled four-finger box (no
//! collision geometry) and, with `../shared/robots` beside the checkout, the Allegro
//! hand's sphere (`examples/allegro_sphere.toml`: 16 joints, URDF collision geometry);
//! skipped with a message when absent.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use graspwell::analysis::TaskDirection;
use graspwell::io::{Scenario, load_scenario, load_task};
use graspwell::planner::{Design, Planner, PreparedGrasp, workspace};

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

fn guards(c: &mut Criterion) {
    let mut g = c.benchmark_group("guards");
    let mut cases = vec!["box_plan.toml"];
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    if root.join("../shared/robots/allegro_right.urdf").is_file() {
        cases.push("allegro_sphere.toml");
    } else {
        eprintln!("guards: ../shared/robots is absent, the Allegro case is skipped");
    }
    for name in cases {
        let (sc, dirs) = load(name);
        let design = Design::from_scenario(&sc);
        g.bench_function(format!("{name}/place_preload_collide"), |b| {
            b.iter(|| PreparedGrasp::new(&sc, &design).unwrap())
        });
        let prepared = PreparedGrasp::new(&sc, &design).unwrap();
        if let (Some(col), Some(shape)) = (&sc.collision, &sc.shape) {
            g.bench_function(format!("{name}/collision_query"), |b| {
                b.iter(|| {
                    col.first_hit(
                        &sc.hand.model,
                        &prepared.preloaded.q_placed,
                        &sc.fingers,
                        shape,
                        &design.x_wo,
                    )
                    .unwrap()
                })
            });
        }
        let mut ws = workspace(&sc).unwrap();
        g.bench_function(format!("{name}/alpha_max_6_directions"), |b| {
            b.iter(|| prepared.check(&dirs, &mut ws).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, plans, guards);
criterion_main!(benches);
