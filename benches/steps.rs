//! Steps and evaluations per alpha_max on the scenarios of real work (issue 15 items 1
//! and 2; `tests/support/step_sets.rs`): for each set, over a fixed set of 128
//! directions (100 unit forces and 28 moments on Fibonacci spheres), the median and
//! worst number of accepted steps and of state evaluations per alpha_max (and the
//! evaluations' mean, which throughput follows), printed as a
//! table (machine-independent), then the time of one alpha_max (criterion, over the
//! first 16 directions, throughput per alpha_max).
//!
//! A second table says how far each set's paths are from linear, the cause of their
//! steps (README "Steps on real hands"): on every eighth direction, the contact forces
//! are integrated to 12 equal fractions of alpha_max at step tolerance 1e-10, and
//! their Taylor coefficients give the series' radius of convergence in alpha
//! ([`step_sets::taylor_radius`]), printed relative to alpha_max; then the path is
//! followed on to 4 alpha_max ignoring the constraints, to find where it folds
//! (det M = 0: the continuation stalls there, docs/model.md 5.1).
//!
//! A third table checks the default settings' accuracy where the planner works: the
//! first [`AUDIT_DESIGNS`] global designs (seed 1) of six example plans, each
//! preloaded and followed along its task's directions at the default settings and at
//! step tolerance 1e-10, bracket 1e-10 (the reference), as [`candidate_audit`] says.
//!
//! Run: `cargo bench --bench steps -- --warm-up-time 1 --measurement-time 3`. The
//! Allegro, LEAP and Franka sets need `../shared/robots` (skipped with a message).

#[path = "../tests/support/step_sets.rs"]
mod step_sets;

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use graspwell::Error;
use graspwell::analysis::{
    Direction, Grasp, Preloaded, Settings, Stepping, Workspace, alpha_max, integrate_to, preload,
};
use step_sets::{bench_directions, run, sets, step_stats, taylor_radius};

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
    radius_table(&all, &dirs);
    candidate_audit();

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

/// Grid intervals over [0, alpha_max] for the Taylor coefficients: wide enough that
/// the integration error (tolerance 1e-10) stays below the 6th differences used
/// (with 16 the real hands' radii move by less than 10 %).
const GRID: usize = 12;

/// The radius of convergence of the contact forces' Taylor series in alpha along
/// `dir`, relative to alpha_max (infinite for a path linear to round-off), and where
/// the path folds within 4 alpha_max (relative; `None` if it does not). `None` for a
/// direction with alpha_max = 0.
fn radius_and_fold(
    set: &step_sets::StepSet,
    grasp: &Grasp,
    pre: &Preloaded,
    dir: &Direction,
    ws: &mut Workspace,
) -> Option<(f64, Option<f64>)> {
    let settings = &set.scenario.settings;
    let am = alpha_max(grasp, pre, dir, settings, ws).unwrap().alpha_max;
    if am <= 0.0 {
        return None;
    }
    let f_scale = pre.state.f_o.iter().map(|f| f.norm()).fold(0.0, f64::max);
    let tight = Settings {
        step_tolerance: 1e-10,
        ..*settings
    };
    let grid: Vec<Vec<f64>> = (0..=GRID)
        .map(|i| {
            let alpha = am * i as f64 / GRID as f64;
            let (st, _) =
                integrate_to(grasp, pre, dir, alpha, &tight, Stepping::Adaptive, ws).unwrap();
            st.f_o.iter().flat_map(|f| [f.x, f.y, f.z]).collect()
        })
        .collect();
    let rho = taylor_radius(&grid, am / GRID as f64, f_scale);
    let fold = match integrate_to(grasp, pre, dir, 4.0 * am, settings, Stepping::Adaptive, ws) {
        Err(Error::Stalled { alpha, .. }) => Some(alpha / am),
        Ok(_) => None,
        Err(e) => panic!("{}: {e}", set.name),
    };
    Some((rho / am, fold))
}

fn radius_table(all: &[step_sets::StepSet], dirs: &[Direction]) {
    println!(
        "| set | paths | linear | rho / alpha_max: q10 | median | q90 | folds within 4 alpha_max (at / alpha_max) |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- |");
    for set in all {
        let sc = &set.scenario;
        let grasp = sc.grasp(set.young_modulus).unwrap();
        let pre = preload(&grasp, &sc.squeeze, &sc.q_start, &sc.settings).unwrap();
        let mut ws = Workspace::new(&grasp);
        let r: Vec<(f64, Option<f64>)> = dirs
            .iter()
            .step_by(8)
            .filter_map(|d| radius_and_fold(set, &grasp, &pre, d, &mut ws))
            .collect();
        let mut rho: Vec<f64> = r.iter().map(|x| x.0).filter(|x| x.is_finite()).collect();
        rho.sort_by(f64::total_cmp);
        let linear = r.len() - rho.len();
        let q = |p: usize| match rho.len() {
            0 => "-".to_string(),
            n => format!("{:.2}", rho[n * p / 10]),
        };
        let folds: Vec<String> = r
            .iter()
            .filter_map(|x| x.1.map(|f| format!("{f:.2}")))
            .collect();
        println!(
            "| {} | {} | {linear} | {} | {} | {} | {} {} |",
            set.name,
            r.len(),
            q(1),
            q(5),
            q(9),
            folds.len(),
            if folds.is_empty() {
                String::new()
            } else {
                format!("({})", folds.join(", "))
            }
        );
    }
    println!("(rho: the contact forces' Taylor radius in alpha, every eighth direction)\n");
}

criterion_group!(benches, steps);
criterion_main!(benches);

/// Designs per plan of the candidate audit.
const AUDIT_DESIGNS: usize = 300;

/// The default settings against a tight reference (step tolerance 1e-10, bracket 1e-10)
/// on the planner's own candidates: the first [`AUDIT_DESIGNS`] global designs (seed 1)
/// of six example plans that preload, along each direction of their task. Printed per
/// plan: the paths compared (both runs above 1e-9, N or N m), their worst relative
/// error and how many exceed 5e-7 (with the binding constraint of the worst), the paths
/// where one run gives 0 and the other more than 1e-9, and those where either run
/// stalls. The benchmark sets' directions are fixed and few; this says how the same
/// settings fare over the grasps a plan meets.
fn candidate_audit() {
    use graspwell::io::{load_scenario, load_task};
    use graspwell::planner::{PreparedGrasp, SearchSpace};
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    println!(
        "| plan (examples/) | paths | worst error (binding) | over 5e-7 | zero against non-zero | stalled |"
    );
    println!("| --- | --- | --- | --- | --- | --- |");
    for (plan, task, shared) in [
        ("paper_plan.toml", "paper_task.toml", false),
        ("box_plan.toml", "shape_task.toml", false),
        ("bottle_plan.toml", "shape_task.toml", false),
        ("allegro_sphere.toml", "shape_task.toml", true),
        ("allegro_box.toml", "shape_task.toml", true),
        ("allegro_pen_mesh.toml", "shape_task.toml", true),
    ] {
        if shared && !step_sets::shared_robots() {
            println!("| {plan} | skipped: ../shared/robots is absent | | | | |");
            continue;
        }
        let sc = load_scenario(&root.join(plan)).unwrap_or_else(|e| panic!("{e}"));
        let task = load_task(&root.join(task)).unwrap_or_else(|e| panic!("{e}"));
        let designs = SearchSpace::from_scenario(&sc)
            .and_then(|sp| sp.global_designs(&sc, 1, AUDIT_DESIGNS))
            .unwrap_or_else(|e| panic!("{e}"));
        let tight = Settings {
            step_tolerance: 1e-10,
            alpha_tolerance: 1e-10,
            ..sc.settings
        };
        let (mut paths, mut over, mut zero, mut stalled) = (0, 0, 0, 0);
        let (mut worst, mut worst_kind) = (0.0f64, String::new());
        for d in &designs {
            let Ok(p) = PreparedGrasp::new(&sc, d) else {
                continue;
            };
            let mut ws = Workspace::new(&p.grasp);
            for td in &task.directions {
                let mut at =
                    |s: &Settings| alpha_max(&p.grasp, &p.preloaded, &td.direction, s, &mut ws);
                let (Ok(a), Ok(b)) = (at(&sc.settings), at(&tight)) else {
                    stalled += 1;
                    continue;
                };
                let (x, y) = (a.alpha_max, b.alpha_max);
                if x <= 1e-9 || y <= 1e-9 {
                    zero += usize::from(x.max(y) > 1e-9);
                    continue;
                }
                paths += 1;
                let e = ((x - y) / y).abs();
                over += usize::from(e > 5e-7);
                if e > worst {
                    (worst, worst_kind) = (e, format!("{:?}", b.binding.kind));
                }
            }
        }
        println!("| {plan} | {paths} | {worst:.1e} ({worst_kind}) | {over} | {zero} | {stalled} |");
    }
    println!(
        "(the first {AUDIT_DESIGNS} global designs of each plan, seed 1, along their task's directions)\n"
    );
}
