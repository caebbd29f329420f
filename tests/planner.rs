//! The planner (docs/model.md section 7, issue 4): search space input, candidate evaluation
//! against the study path, the search against an exhaustive grid, determinism across
//! thread counts and seeds, infeasible candidates by reason, cancellation, and checking
//! a chosen grasp against new directions.
//!
//! The scenario is examples/paper_plan.toml (the Table 1 grasp with E_max = 0.01 J and a
//! [search] table); budgets are small so that the file runs in seconds on 2 cores.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use graspwell::analysis::{Direction, TaskDirection};
use graspwell::error::{Error, Source};
use graspwell::io::{Scenario, load_scenario};
use graspwell::planner::{
    ContactRange, Design, GainMode, Interval, Outcome, Placement, Planner, Reason, SearchSpace,
    check_grasp, evaluate_candidate, workspace,
};
use graspwell::shape::beam_side_angle;
use graspwell::study::evaluate_table;

/// A contact on a beam by its axial position (m, in O) and named side: the beam's chart.
fn beam(x: f64, side: &str) -> Placement {
    Placement::Surface {
        point: graspwell::shape::beam_point(x, side).unwrap(),
    }
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn plan_scenario() -> Scenario {
    load_scenario(&root().join("examples/paper_plan.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// The six directions of the paper's eq. 26 (unit forces in W), required magnitude 1 N.
fn eq26() -> Vec<TaskDirection> {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    [
        ("(-s, 0, -s)", [-s, 0.0, -s]),
        ("(s, 0, s)", [s, 0.0, s]),
        ("(-1, 0, 0)", [-1.0, 0.0, 0.0]),
        ("(1, 0, 0)", [1.0, 0.0, 0.0]),
        ("(-s, 0, s)", [-s, 0.0, s]),
        ("(s, 0, -s)", [s, 0.0, -s]),
    ]
    .iter()
    .map(|(n, f)| TaskDirection {
        name: n.to_string(),
        direction: Direction::force(*f),
        required: 1.0,
    })
    .collect()
}

fn json<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_string(v).unwrap()
}

fn feasible(o: Outcome) -> graspwell::planner::Candidate {
    match o {
        Outcome::Feasible(c) => c,
        other => panic!("expected a feasible candidate, got {other:?}"),
    }
}

/// A scenario file in a fresh temporary directory: `base` (a file under the crate root,
/// its hand path made absolute) with `extra` appended.
fn scenario_file(name: &str, base: &str, extra: &str) -> PathBuf {
    scenario_file_with(name, base, extra, ("", ""))
}

/// [`scenario_file`] with the text `replace.0` replaced by `replace.1` first.
fn scenario_file_with(name: &str, base: &str, extra: &str, replace: (&str, &str)) -> PathBuf {
    let mut text = std::fs::read_to_string(root().join(base)).unwrap();
    if !replace.0.is_empty() {
        assert!(text.contains(replace.0));
        text = text.replace(replace.0, replace.1);
    }
    let hand = root().join("robots/paper_hand.toml");
    let text: String = text
        .lines()
        .map(|l| {
            if l.starts_with("hand = ") {
                format!("hand = {:?}", hand.display().to_string())
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let dir = std::env::temp_dir().join(format!("graspwell-planner-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, format!("{text}\n{extra}\n")).unwrap();
    path
}

#[test]
fn the_scenarios_own_design_reproduces_the_study() {
    // The design of the Table 1 scenario rebuilds its contact frames bit for bit and
    // evaluate_candidate gives the Table 1 column of the first Young modulus exactly.
    let sc = load_scenario(&root().join("examples/paper_table1.toml")).unwrap();
    let design = Design::from_scenario(&sc);
    assert_eq!(design.contact_frames(&sc).unwrap(), sc.x0_oc);
    assert_eq!(design.placements[1], beam(-0.1, "-y"));
    let directions: Vec<TaskDirection> = sc.directions_as_task(2.0);
    let mut ws = workspace(&sc).unwrap();
    let c = feasible(evaluate_candidate(&sc, &design, &directions, &mut ws).unwrap());
    let table = evaluate_table(&sc).unwrap();
    let mut worst = f64::INFINITY;
    for (r, d) in c.directions.iter().enumerate() {
        assert_eq!(d.alpha_max, table.cells[r][0].alpha_max, "{}", d.name);
        assert_eq!(d.binding, table.cells[r][0].binding);
        assert_eq!(d.margin, d.alpha_max / 2.0);
        worst = worst.min(d.margin);
    }
    assert_eq!(c.score, worst);
    assert_eq!(c.preload_forces, table.preload_forces[0]);
    // The preload's energy is 1/2 sum_i k_i^-1 f_iz^2 with eq. 22's compliances
    // (a = 0.1 m, L = 0.2 m, E = 15 GPa, J_z = pi d^4 / 64, d = 10 mm).
    let ej = 15.0e9 * std::f64::consts::PI * 0.01f64.powi(4) / 64.0;
    let (a, l) = (0.1, 0.2);
    let k_inv = [
        a * a * (l - a) * (l - a) / (6.0 * l * ej),
        a * a * (l - a) / (6.0 * ej),
        a * (l - a) * (l - a) / (6.0 * ej),
    ];
    let e: f64 = (0..3)
        .map(|i| 0.5 * k_inv[i] * c.preload_forces[i][2].powi(2))
        .sum();
    assert!((c.energy - e).abs() <= 1e-12 * e, "{} vs {e}", c.energy);
    assert_eq!(c.lambda, 20.0);
    // A reused workspace gives the same result as a fresh one.
    let again = feasible(evaluate_candidate(&sc, &design, &directions, &mut ws).unwrap());
    assert_eq!(json(&again), json(&c));
}

/// The small space of the grid test: lambda in [5, 40] N and f3's x in [0.06, 0.14] m,
/// everything else as in the scenario (E_max = 0.01 J bounds lambda at wide spans).
fn small_space(sc: &Scenario) -> SearchSpace {
    SearchSpace {
        lambda: Interval::new(5.0, 40.0),
        contacts: vec![ContactRange {
            finger: "f3".into(),
            x: Some(Interval::new(0.06, 0.14)),
            sides: None,
            region: None,
        }],
        refine: 0.5,
        ..SearchSpace::fixed(sc)
    }
}

#[test]
fn planner_finds_the_grid_optimum() {
    // With E_max = 0.01 J the optimum is at the hardest squeeze, x3 just short of where
    // the energy limit takes over.
    grid_versus_planner(&plan_scenario(), 600);
}

#[test]
fn planner_finds_the_grid_optimum_on_the_energy_limit() {
    // With E_max = 0.003 J the energy limit bounds the squeeze: the optimum lies on the
    // crease where, along (1, 0, 0), the object's energy takes over from friction as
    // the binding constraint (alpha_max drops steeply past it), a curve across the
    // (lambda, x3) square ending at x3 = 0.06 m.
    let path = scenario_file_with(
        "tight_energy",
        "examples/paper_plan.toml",
        "",
        ("e_max = 0.01 ", "e_max = 0.003 "),
    );
    let sc = load_scenario(&path).unwrap();
    let (grid, best) = grid_versus_planner(&sc, 600);
    // The energy limit, not the range, bounds lambda at both optima.
    assert!(
        grid.1 < 39.0 && best.lambda < 39.0,
        "{grid:?}, {}",
        best.lambda
    );
}

/// The planner's best on `small_space` (budget `budget`) against an exhaustive 31 x 31
/// grid over the same square, for the directions (1, 0, 0) and (-s, 0, s): within 1 %.
/// Returns (grid best score, lambda, x3) and the planner's best.
///
/// Both optima lie on a crease (where the object's energy takes over from friction
/// along (1, 0, 0), alpha_max falls steeply) that meets a bound of the square; 600
/// candidates (fewer than the grid's 961) find them within 1 % for each of the 30
/// seeds tried while writing this test (within 0.7 % of the grid, often above it).
fn grid_versus_planner(
    sc: &Scenario,
    budget: usize,
) -> ((f64, f64, f64), graspwell::planner::Candidate) {
    let dirs: Vec<TaskDirection> = eq26().into_iter().skip(3).take(2).collect();
    // Exhaustive grid with evaluate_candidate (independent of the search), in two
    // threads.
    const N: usize = 31;
    let points: Vec<(f64, f64)> = (0..N * N)
        .map(|k| {
            let (i, j) = (k / N, k % N);
            (
                5.0 + 35.0 * i as f64 / (N - 1) as f64,
                0.06 + 0.08 * j as f64 / (N - 1) as f64,
            )
        })
        .collect();
    let grid_best = std::thread::scope(|s| {
        let handles: Vec<_> = points
            .chunks(points.len().div_ceil(2))
            .map(|chunk| {
                let dirs = &dirs;
                s.spawn(move || {
                    let mut ws = workspace(sc).unwrap();
                    let mut best = (f64::NEG_INFINITY, 0.0, 0.0);
                    for &(lambda, x) in chunk {
                        let mut d = Design::from_scenario(sc);
                        d.lambda = lambda;
                        d.placements[2] = beam(x, "-y");
                        if let Outcome::Feasible(c) =
                            evaluate_candidate(sc, &d, dirs, &mut ws).unwrap()
                            && c.score > best.0
                        {
                            best = (c.score, lambda, x);
                        }
                    }
                    best
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).fold(
            (f64::NEG_INFINITY, 0.0, 0.0),
            |a, b| if b.0 > a.0 { b } else { a },
        )
    });
    let result = Planner::new(sc, &dirs, small_space(sc))
        .budget(budget)
        .seed(3)
        .threads(2)
        .run()
        .unwrap();
    let best = result.best.as_ref().expect("a feasible candidate");
    eprintln!(
        "grid best {:.6} at lambda {:.3} N, x3 {:.4} m; planner {:.6} at lambda {:.3}, x3 {:?} ({:?}, index {})",
        grid_best.0,
        grid_best.1,
        grid_best.2,
        best.score,
        best.lambda,
        best.contacts[2].x,
        best.phase,
        best.index
    );
    assert!(grid_best.0 > 0.0);
    assert!(
        best.score >= 0.99 * grid_best.0,
        "planner {} vs grid {}",
        best.score,
        grid_best.0
    );
    // The reported best is a real evaluation of its design.
    let mut ws = workspace(sc).unwrap();
    let again = feasible(evaluate_candidate(sc, &best.design, &dirs, &mut ws).unwrap());
    assert_eq!(again.score, best.score);
    assert_eq!(again.directions, best.directions);
    assert_eq!(result.counts.evaluated, budget);
    assert!(result.counts.refine > 0 && result.counts.global > 0);
    (grid_best, best.clone())
}

#[test]
fn same_result_whatever_the_thread_count() {
    let sc = plan_scenario();
    let dirs = eq26();
    let run = |threads: usize, seed: u64| {
        Planner::from_scenario(&sc, &dirs)
            .unwrap()
            .budget(160)
            .seed(seed)
            .batch_size(32)
            .top(5)
            .threads(threads)
            .run()
            .unwrap()
    };
    let one = run(1, 1);
    let two = run(2, 1);
    assert_eq!(json(&one), json(&two));
    assert_eq!(one.counts.evaluated, 160);
    assert!(one.counts.feasible > 0 && one.counts.refine > 0);
    assert_eq!(one.top.len(), 5);
    assert_eq!(one.best.as_ref(), one.top.first());
    for w in one.top.windows(2) {
        assert!(w[0].score > w[1].score || (w[0].score == w[1].score && w[0].index < w[1].index));
    }
    // Another seed: another sample set, another result.
    let space = SearchSpace::from_scenario(&sc).unwrap();
    let a = space.global_designs(&sc, 1, 32).unwrap();
    let b = space.global_designs(&sc, 2, 32).unwrap();
    assert_eq!(a, space.global_designs(&sc, 1, 32).unwrap());
    assert!(a.iter().zip(&b).all(|(x, y)| x != y));
    let other = run(2, 2);
    assert_ne!(json(&other.best), json(&one.best));
}

#[test]
fn pruning_changes_neither_the_best_nor_the_ranking() {
    let sc = plan_scenario();
    let dirs = eq26();
    let run = |prune: bool, batch: usize| {
        Planner::from_scenario(&sc, &dirs)
            .unwrap()
            .budget(120)
            .seed(5)
            .batch_size(batch)
            .prune(prune)
            .threads(2)
            .run()
            .unwrap()
    };
    let full = run(false, 40);
    let pruned = run(true, 40);
    let small_batches = run(true, 8);
    assert_eq!(full.counts.pruned, 0);
    assert!(pruned.counts.pruned > 0);
    assert!(pruned.counts.alpha_max_evaluations < full.counts.alpha_max_evaluations);
    for r in [&pruned, &small_batches] {
        assert_eq!(json(&r.top), json(&full.top));
        assert_eq!(r.counts.evaluated, full.counts.evaluated);
        assert_eq!(
            r.counts.feasible + r.counts.pruned,
            full.counts.feasible,
            "every pruned candidate is feasible"
        );
    }
}

/// Global batches evaluated in groups (one parallel call, each batch's candidates with
/// the threshold of the group's start, re-pruned exactly when recorded) give the plan
/// of one batch at a time, byte for byte, counts included, on 1 and 2 threads; and
/// the screening (pruning) changes neither the best candidate nor the ranked list.
#[test]
fn grouped_batches_and_screening_change_no_result() {
    let sc = plan_scenario();
    let dirs = eq26();
    let run = |prune: bool, group: usize, threads: usize| {
        Planner::from_scenario(&sc, &dirs)
            .unwrap()
            .budget(400)
            .seed(3)
            .batch_size(16)
            .batch_group(group)
            .prune(prune)
            .threads(threads)
            .run()
            .unwrap()
    };
    let reference = run(true, 1, 1);
    assert!(reference.counts.pruned > 0, "the screening must act here");
    let unscreened = run(false, 1, 1);
    for threads in [1, 2] {
        for group in [1, 3, 8] {
            let r = run(true, group, threads);
            assert_eq!(
                json(&r),
                json(&reference),
                "group {group}, {threads} threads"
            );
        }
        let u = run(false, 8, threads);
        assert_eq!(
            json(&u),
            json(&unscreened),
            "{threads} threads, no screening"
        );
        assert_eq!(json(&u.best), json(&reference.best));
        assert_eq!(json(&u.top), json(&reference.top));
    }
}

#[test]
fn infeasible_candidates_are_counted_by_reason() {
    // f1 over [-0.06, 0.06] m reaches only the middle (|x| > ~0.04 m is out of reach);
    // f2 on the -y or the +z side: on +z the layout is no longer two-against-one.
    let sc = plan_scenario();
    let dirs = eq26();
    let space = SearchSpace {
        lambda: Interval::new(5.0, 40.0),
        contacts: vec![
            ContactRange {
                finger: "f1".into(),
                x: Some(Interval::new(-0.06, 0.06)),
                sides: None,
                region: None,
            },
            ContactRange {
                finger: "f2".into(),
                x: None,
                sides: Some(vec![
                    beam_side_angle("-y").unwrap(),
                    beam_side_angle("+z").unwrap(),
                ]),
                region: None,
            },
        ],
        refine: 0.0,
        ..SearchSpace::fixed(&sc)
    };
    const N: usize = 64;
    let result = Planner::new(&sc, &dirs, space.clone())
        .budget(N)
        .prune(false)
        .threads(2)
        .run()
        .unwrap();
    // The same candidates evaluated one by one.
    let mut ws = workspace(&sc).unwrap();
    let mut by_reason = std::collections::BTreeMap::new();
    let mut feasible = 0;
    for d in space.global_designs(&sc, 0, N).unwrap() {
        match evaluate_candidate(&sc, &d, &dirs, &mut ws).unwrap() {
            Outcome::Feasible(_) => feasible += 1,
            Outcome::Infeasible(i) => *by_reason.entry(i.reason).or_insert(0usize) += 1,
            Outcome::Pruned { .. } => unreachable!("evaluate_candidate does not prune"),
        }
    }
    let c = result.counts;
    let get = |r: Reason| by_reason.get(&r).copied().unwrap_or(0);
    eprintln!("{c:?}");
    assert!(get(Reason::Unreachable) > 0 && get(Reason::Layout) > 0 && feasible > 0);
    assert_eq!(c.feasible, feasible);
    assert_eq!(c.by_reason.unreachable, get(Reason::Unreachable));
    assert_eq!(c.by_reason.layout, get(Reason::Layout));
    assert_eq!(c.by_reason.energy, get(Reason::Energy));
    assert_eq!(c.infeasible, by_reason.values().sum::<usize>());
    assert_eq!(c.feasible + c.infeasible, N);
    let example = |r: Reason| {
        result
            .infeasible_examples
            .iter()
            .find(|e| e.reason == r)
            .unwrap()
            .message
            .clone()
    };
    assert!(example(Reason::Unreachable).contains("'f1'"));
    assert!(example(Reason::Layout).contains("two contacts on one side"));
}

#[test]
fn energy_limit_makes_candidates_infeasible() {
    // Wide spans at the hardest squeeze store more than E_max = 0.01 J.
    let sc = plan_scenario();
    let dirs = eq26();
    let mut d = Design::from_scenario(&sc);
    d.lambda = 40.0;
    d.placements[1] = beam(-0.14, "-y");
    d.placements[2] = beam(0.14, "-y");
    let mut ws = workspace(&sc).unwrap();
    match evaluate_candidate(&sc, &d, &dirs, &mut ws).unwrap() {
        Outcome::Infeasible(i) => {
            assert_eq!(i.reason, Reason::Energy);
            assert!(i.message.contains("E_max"), "{}", i.message);
        }
        other => panic!("{other:?}"),
    }
    d.lambda = 10.0;
    let c = feasible(evaluate_candidate(&sc, &d, &dirs, &mut ws).unwrap());
    assert!(c.energy <= sc.e_max);
}

#[test]
fn cancelling_returns_the_best_so_far() {
    let sc = plan_scenario();
    let dirs = eq26();
    let flag = Arc::new(AtomicBool::new(false));
    let mut calls = Vec::new();
    let mut snapshots = Vec::new();
    let result = {
        let f = flag.clone();
        Planner::from_scenario(&sc, &dirs)
            .unwrap()
            .budget(1000)
            .batch_size(16)
            .threads(2)
            .cancel_flag(flag.clone())
            .on_progress(|done, total, best| {
                calls.push((done, total, best.map(|c| c.score)));
                f.store(true, Ordering::SeqCst);
            })
            .on_snapshot(|r| snapshots.push(r.clone()))
            .run()
            .unwrap()
    };
    assert!(result.interrupted && !result.complete);
    // The snapshot after the batch is the result, but for the flags.
    assert_eq!(snapshots.len(), 1);
    let mut snap = snapshots[0].clone();
    assert!(!snap.interrupted && !snap.complete);
    snap.interrupted = true;
    assert_eq!(json(&snap), json(&result));
    assert_eq!(
        calls,
        vec![(16, 1000, result.best.as_ref().map(|c| c.score))]
    );
    assert_eq!(result.counts.evaluated, 16);
    let best = result
        .best
        .as_ref()
        .expect("a feasible candidate in the first batch");
    let mut ws = workspace(&sc).unwrap();
    let again = feasible(evaluate_candidate(&sc, &best.design, &dirs, &mut ws).unwrap());
    assert_eq!(again.score, best.score);
    assert!(best.index < 16);
    // A run that is not cancelled is not interrupted.
    flag.store(false, Ordering::SeqCst);
    let whole = Planner::from_scenario(&sc, &dirs)
        .unwrap()
        .budget(16)
        .cancel_flag(flag)
        .run()
        .unwrap();
    assert!(!whole.interrupted && whole.complete);
}

#[test]
fn a_chosen_grasp_is_checked_against_new_directions() {
    let sc = plan_scenario();
    let dirs = eq26();
    let result = Planner::from_scenario(&sc, &dirs)
        .unwrap()
        .budget(48)
        .threads(2)
        .run()
        .unwrap();
    let best = result.best.unwrap();
    // The task's own directions: the same alpha_max as the plan's.
    let check = check_grasp(&sc, &best.design, &dirs).unwrap();
    assert_eq!(check.directions, best.directions);
    assert_eq!(check.score, best.score);
    assert!(check.holds);
    // A move that needs more than the grasp gives along one direction.
    let mut harder = dirs[..2].to_vec();
    harder[1].required = 2.0 * best.directions[1].alpha_max;
    let prepared = graspwell::planner::PreparedGrasp::new(&sc, &best.design).unwrap();
    let mut ws = workspace(&sc).unwrap();
    let c = prepared.check(&harder, &mut ws).unwrap();
    assert!(!c.holds);
    assert_eq!(c.score, 0.5);
    assert_eq!(c.directions[0].alpha_max, best.directions[0].alpha_max);
    assert_eq!(prepared.energy, best.energy);
}

/// The error is bad input naming `file` and `field`.
fn assert_input(e: Error, file: &Path, field: &str) {
    match &e {
        Error::Input {
            origin,
            field: f,
            message,
        } => {
            assert_eq!(origin, &Source::File(file.to_path_buf()), "{e}");
            assert_eq!(f, field, "{e}");
            assert!(!message.is_empty());
            let shown = e.to_string();
            assert!(shown.contains(&file.display().to_string()) && shown.contains(field));
            assert_eq!(e.exit_code(), 2);
        }
        other => panic!("expected an input error for {field}, got {other}"),
    }
}

#[test]
fn bad_search_input_names_the_file_and_field() {
    let table = "examples/paper_table1.toml";
    let cases: &[(&str, &str, &str, &str)] = &[
        ("budget0", table, "[search]\nbudget = 0", "search.budget"),
        (
            "budget_neg",
            table,
            "[search]\nbudget = -3",
            "search.budget",
        ),
        ("seed_neg", table, "[search]\nseed = -1", "search.seed"),
        (
            "lambda_inv",
            table,
            "[search]\nlambda = [40.0, 5.0]",
            "search.lambda",
        ),
        (
            "lambda_zero",
            table,
            "[search]\nlambda = [0.0, 5.0]",
            "search.lambda",
        ),
        (
            "lambda_nan",
            table,
            "[search]\nlambda = [5.0, nan]",
            "search.lambda",
        ),
        (
            "lambda_one",
            table,
            "[search]\nlambda = [5.0]",
            "search.lambda",
        ),
        (
            "gain_inv",
            table,
            "[search]\ngain_scale = [2.0, 0.5]",
            "search.gain_scale",
        ),
        (
            "gain_inf",
            table,
            "[search]\ngain_scale = [0.5, inf]",
            "search.gain_scale",
        ),
        (
            "gains_mode",
            table,
            "[search]\ngains = \"per_hand\"",
            "search.gains",
        ),
        (
            "refine_one",
            table,
            "[search]\nrefine = 1.0",
            "search.refine",
        ),
        (
            "refine_neg",
            table,
            "[search]\nrefine = -0.1",
            "search.refine",
        ),
        ("unknown", table, "[search]\nbudjet = 10", "search.budjet"),
        (
            "x_off",
            table,
            "[search]\n[[search.contact]]\nfinger = \"f2\"\nx = [-0.2, -0.06]",
            "search.contact[0].x",
        ),
        (
            "x_inv",
            table,
            "[search]\n[[search.contact]]\nfinger = \"f2\"\nx = [-0.06, -0.14]",
            "search.contact[0].x",
        ),
        (
            "x_nan",
            table,
            "[search]\n[[search.contact]]\nfinger = \"f2\"\nx = [nan, -0.06]",
            "search.contact[0].x",
        ),
        (
            "finger_unknown",
            table,
            "[search]\n[[search.contact]]\nfinger = \"f9\"\nx = [-0.14, -0.06]",
            "search.contact[0].finger",
        ),
        (
            "finger_twice",
            table,
            "[search]\n[[search.contact]]\nfinger = \"f2\"\n[[search.contact]]\nfinger = \"f3\"\n[[search.contact]]\nfinger = \"f2\"",
            "search.contact[2].finger",
        ),
        (
            "finger_missing",
            table,
            "[search]\n[[search.contact]]\nx = [-0.14, -0.06]",
            "search.contact[0].finger",
        ),
        (
            "side_bad",
            table,
            "[search]\n[[search.contact]]\nfinger = \"f2\"\nsides = [\"-y\", \"y\"]",
            "search.contact[0].sides[1]",
        ),
        (
            "side_twice",
            table,
            "[search]\n[[search.contact]]\nfinger = \"f2\"\nsides = [\"-y\", \"-y\"]",
            "search.contact[0].sides[1]",
        ),
        (
            "side_empty",
            table,
            "[search]\n[[search.contact]]\nfinger = \"f2\"\nsides = []",
            "search.contact[0].sides",
        ),
        (
            "contact_unknown",
            table,
            "[search]\n[[search.contact]]\nfinger = \"f2\"\ny = [0.0, 1.0]",
            "search.contact[0].y",
        ),
        (
            "rigid_x",
            "tests/fixtures/cli_evaluate/rigid_rod.toml",
            "[search]\n[[search.contact]]\nfinger = \"f2\"\nx = [-0.14, -0.06]",
            "search.contact[0].x",
        ),
        (
            "rigid_sides",
            "tests/fixtures/cli_evaluate/rigid_rod.toml",
            "[search]\n[[search.contact]]\nfinger = \"f2\"\nsides = [\"-y\"]",
            "search.contact[0].sides",
        ),
        ("no_search", table, "", "search"),
    ];
    for &(name, base, extra, field) in cases {
        let path = scenario_file(name, base, extra);
        let sc = load_scenario(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        let e = SearchSpace::from_scenario(&sc)
            .err()
            .unwrap_or_else(|| panic!("{name}: accepted"));
        if name.starts_with("rigid") {
            assert!(e.to_string().contains("not on a rigid object"), "{e}");
        }
        assert_input(e, &path, field);
    }
    // The same table, well formed, is accepted, and on a rigid object lambda and gains
    // may still be searched.
    let ok = scenario_file(
        "ok",
        table,
        "[search]\nbudget = 7\nseed = 3\nlambda = [5, 40]\ngain_scale = [0.5, 2.0]\ngains = \"per_joint\"\nrefine = 0.0\n[[search.contact]]\nfinger = \"f2\"\nx = [-0.14, -0.06]\nsides = [\"-y\"]",
    );
    let sc = load_scenario(&ok).unwrap();
    let space = SearchSpace::from_scenario(&sc).unwrap();
    assert_eq!((space.budget, space.seed), (7, 3));
    assert_eq!(space.gains, GainMode::PerJoint);
    assert_eq!(space.lambda, Interval::new(5.0, 40.0));
    // One x, nine joint gains, lambda.
    assert_eq!(space.dim(&sc).unwrap(), 11);
    let rigid = scenario_file(
        "rigid_ok",
        "tests/fixtures/cli_evaluate/rigid_rod.toml",
        "[search]\nlambda = [5, 40]\n[[search.contact]]\nfinger = \"f2\"",
    );
    let sc = load_scenario(&rigid).unwrap();
    let space = SearchSpace::from_scenario(&sc).unwrap();
    assert_eq!(space.dim(&sc).unwrap(), 1);
}

#[test]
fn bad_api_input_is_an_input_error() {
    let sc = plan_scenario();
    let dirs = eq26();
    let field = |r: graspwell::Result<graspwell::planner::PlanResult>| match r {
        Err(Error::Input {
            origin: Source::Api,
            field,
            ..
        }) => field,
        other => panic!("{other:?}"),
    };
    let p = || Planner::from_scenario(&sc, &dirs).unwrap();
    assert_eq!(field(p().budget(0).run()), "budget");
    assert_eq!(field(p().threads(0).run()), "threads");
    assert_eq!(field(p().top(0).run()), "top");
    assert_eq!(
        field(Planner::from_scenario(&sc, &[]).unwrap().run()),
        "directions"
    );
    let mut zero = eq26();
    zero[2].direction = Direction::force([0.0; 3]);
    assert_eq!(
        field(Planner::from_scenario(&sc, &zero).unwrap().run()),
        "directions[2]"
    );
    let mut weak = eq26();
    weak[4].required = 0.0;
    assert_eq!(
        field(Planner::from_scenario(&sc, &weak).unwrap().run()),
        "directions[4].required"
    );
    weak[4].required = f64::NAN;
    assert_eq!(
        field(Planner::from_scenario(&sc, &weak).unwrap().run()),
        "directions[4].required"
    );
    // A design off the beam.
    let mut d = Design::from_scenario(&sc);
    d.placements[0] = beam(0.2, "+y");
    let mut ws = workspace(&sc).unwrap();
    match evaluate_candidate(&sc, &d, &dirs, &mut ws) {
        Err(Error::Input { field, .. }) => assert_eq!(field, "design.placements[0].x"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_variant_is_a_set_of_named_overrides_equal_to_the_scenario_written_with_them() {
    // Columns of [[variant]] tables against scenarios written with the same values
    // (independent files): the same table, bit for bit.
    let with = scenario_file(
        "variants.toml",
        "examples/paper_table1.toml",
        "\n[[variant]]\nyoung_modulus = 69.0e9\nlambda = 12.0\n\n[[variant]]\nlabel = \"as given\"\n",
    );
    let sc = load_scenario(&with).unwrap();
    assert_eq!(sc.variants.len(), 2);
    assert_eq!(sc.variants[1].label, "as given");
    let t = evaluate_table(&sc).unwrap();
    let alu12 = scenario_file_with(
        "alu12.toml",
        "examples/paper_table1.toml",
        "",
        ("young_modulus = [15.0e9, 69.0e9]", "young_modulus = 69.0e9"),
    );
    let text = std::fs::read_to_string(&alu12)
        .unwrap()
        .replace("lambda = 20.0", "lambda = 12.0");
    std::fs::write(&alu12, text).unwrap();
    let t_alu12 = evaluate_table(&load_scenario(&alu12).unwrap()).unwrap();
    let t_given =
        evaluate_table(&load_scenario(&root().join("examples/paper_table1.toml")).unwrap())
            .unwrap();
    for r in 0..t.cells.len() {
        assert_eq!(
            t.cells[r][0].alpha_max, t_alu12.cells[r][0].alpha_max,
            "row {r}"
        );
        assert_eq!(
            t.cells[r][1].alpha_max, t_given.cells[r][0].alpha_max,
            "row {r}"
        );
    }
    // A bad override is refused, naming the file and the variant's field.
    let bad = scenario_file(
        "variant-bad.toml",
        "examples/paper_table1.toml",
        "\n[[variant]]\nlambda = 5.0\n\n[[variant]]\nmu_scale = -1.0\n",
    );
    match load_scenario(&bad) {
        Err(Error::Input { field, origin, .. }) => {
            assert_eq!(field, "variant[1].mu_scale");
            assert_eq!(origin, Source::File(bad.clone()));
        }
        other => panic!("{other:?}"),
    }
}
