//! Bounded resources and early stops (issue 12, item 7): the caps on task directions,
//! waypoints and sweep sizes are refused naming the file and the field; a plan keeps
//! per-candidate state for its ranking only, whatever its budget; a plan whose fixed
//! contacts are out of reach stops after its first candidate, names the finger and
//! exits 3, as does any plan that ends without a feasible grasp.

#[path = "../../tests/common/mod.rs"]
mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

use graspwell::Error;
use graspwell::error::Source;
use graspwell::io::task::{DEDUP_TOLERANCE, MAX_DIRECTIONS, MAX_WAYPOINTS};
use graspwell::io::{Waypoint, load_scenario, load_task, move_directions, waypoint_move};
use graspwell::planner::{Planner, Reason, SearchSpace};

use common::crate_root;

/// A fresh temporary directory for one test.
fn scratch(name: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "graspwell-faults-resources-{}-{name}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::SeqCst)
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_graspwell"))
        .current_dir(crate_root())
        .args(args)
        .output()
        .expect("the binary runs")
}

/// `examples/<base>` with its hand path made absolute, `edits` applied (each `old`
/// must occur), written to `dir/name`.
fn scenario_variant(dir: &Path, name: &str, base: &str, edits: &[(&str, &str)]) -> PathBuf {
    let mut text = std::fs::read_to_string(crate_root().join("examples").join(base)).unwrap();
    let hand = crate_root().join("robots/paper_hand.toml");
    text = text.replace(
        "hand = \"../robots/paper_hand.toml\"",
        &format!("hand = {:?}", hand.display().to_string()),
    );
    for (old, new) in edits {
        assert!(text.contains(old), "{old:?} is not in {base}");
        text = text.replacen(old, new, 1);
    }
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The paper's plan with f2's contact fixed at x = -0.15 m, beyond its reach (the
/// scenario's comment: f2 reaches |x| = 0.14 m, not 0.15 m), and no contact searched:
/// only gains and squeeze vary.
fn unreachable_plan(dir: &Path) -> PathBuf {
    let fixed = scenario_variant(
        dir,
        "unreachable_plan.toml",
        "paper_plan.toml",
        &[(
            "finger = \"f2\"\nx = -0.1\n",
            "finger = \"f2\"\nx = -0.15\n",
        )],
    );
    let mut s = std::fs::read_to_string(&fixed).unwrap();
    s.truncate(s.find("[[search.contact]]").unwrap());
    std::fs::write(&fixed, s).unwrap();
    fixed
}

fn assert_input(e: &Error, file: &Path, field: &str, words: &[&str]) {
    match e {
        Error::Input {
            origin,
            field: f,
            message,
        } => {
            assert_eq!(origin, &Source::File(file.to_path_buf()), "{e}");
            assert_eq!(f, field, "{e}");
            for w in words {
                assert!(message.contains(w), "`{w}` not in {e}");
            }
        }
        other => panic!("expected an input error naming {field}, got {other:?}"),
    }
}

// ---------------------------------------------------------------- task caps

fn directions_file(dir: &Path, n: usize) -> PathBuf {
    let mut s = String::with_capacity(40 * n);
    for k in 0..n {
        let th = k as f64 * 0.001;
        s.push_str(&format!(
            "[[direction]]\nforce = [{:?}, 0.0, {:?}]\n",
            th.cos(),
            th.sin()
        ));
    }
    let p = dir.join(format!("directions_{n}.toml"));
    std::fs::write(&p, s).unwrap();
    p
}

fn waypoints_file(dir: &Path, n: usize) -> PathBuf {
    let mut s = String::from("[move]\nmass = 0.2\nwaypoints = [\n");
    for k in 0..n {
        let t = k as f64 * 1e-3;
        s.push_str(&format!(
            "  {{ t = {t:?}, p = [{:?}, 0.0, {:?}] }},\n",
            0.1 * t + 0.01 * (3.0 * t).sin(),
            0.01 * (2.0 * t).sin()
        ));
    }
    s.push_str("]\n");
    let p = dir.join(format!("waypoints_{n}.toml"));
    std::fs::write(&p, s).unwrap();
    p
}

#[test]
fn a_task_at_the_direction_cap_loads_and_one_more_is_refused() {
    let dir = scratch("directions");
    let at = directions_file(&dir, MAX_DIRECTIONS);
    assert_eq!(load_task(&at).unwrap().directions.len(), MAX_DIRECTIONS);
    let over = directions_file(&dir, MAX_DIRECTIONS + 1);
    let e = load_task(&over).unwrap_err();
    assert_input(&e, &over, "direction", &["10001", "more than 10000"]);
    // The command line renders it, with exit code 2 (before any computation).
    let o = run(&[
        "optimize-squeeze",
        "examples/paper_table1.toml",
        "--task",
        over.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains(over.to_str().unwrap()) && err.contains("direction: 10001"),
        "{err}"
    );
}

#[test]
fn a_move_at_the_waypoint_cap_loads_and_one_more_is_refused() {
    let dir = scratch("waypoints");
    let at = waypoints_file(&dir, MAX_WAYPOINTS);
    let task = load_task(&at).unwrap();
    assert!(!task.directions.is_empty() && task.directions.len() <= MAX_WAYPOINTS);
    let over = waypoints_file(&dir, MAX_WAYPOINTS + 1);
    let e = load_task(&over).unwrap_err();
    assert_input(
        &e,
        &over,
        "move.waypoints",
        &["10001 waypoints", "more than 10000"],
    );
    // The library call names its argument.
    let w: Vec<Waypoint> = (0..=MAX_WAYPOINTS)
        .map(|k| Waypoint {
            t: k as f64,
            p: [0.0; 3],
        })
        .collect();
    match waypoint_move(0.2, [0.0, 0.0, -9.81], &w).unwrap_err() {
        Error::Input { origin, field, .. } => {
            assert_eq!((origin, field.as_str()), (Source::Api, "waypoints"));
        }
        other => panic!("{other:?}"),
    }
}

/// The merging of near-equal derived directions, against the rule written out plainly:
/// each load, in order, merges into the first kept direction closer than the tolerance
/// (keeping the larger magnitude), else is kept. The loads cluster around a few
/// directions with offsets of 0.3 to 3 times the tolerance, several of them across
/// the library's grid cells, so both outcomes of the rule occur.
#[test]
fn merged_directions_follow_the_pairwise_rule() {
    let (mass, g) = (0.3, [0.0, 0.0, -9.81]);
    let mut rng = common::Rng::new(12);
    let mut acc: Vec<[f64; 3]> = Vec::new();
    for _ in 0..40 {
        let base = rng.vec3(20.0);
        for _ in 0..6 {
            // An offset in the load m (g - a) of a given size relative to |load|.
            let w = mass * (nalgebra::Vector3::from(g) - base);
            let rel = rng.range(0.3, 3.0) * DEDUP_TOLERANCE;
            let d = rng.unit3() * rel * w.norm() / mass;
            acc.push([base.x + d.x, base.y + d.y, base.z + d.z]);
        }
        acc.push([base.x, base.y, base.z]);
    }
    let got = move_directions(mass, g, &acc);
    // The plain rule.
    let mut kept: Vec<(nalgebra::Vector3<f64>, usize, f64)> = Vec::new();
    for (i, a) in acc.iter().enumerate() {
        let w = mass * (nalgebra::Vector3::from(g) - nalgebra::Vector3::from(*a));
        let s = w.norm();
        let u = w / s;
        match kept
            .iter_mut()
            .find(|(v, _, _)| (*v - u).norm() < DEDUP_TOLERANCE)
        {
            Some(k) => {
                if s > k.2 {
                    (k.1, k.2) = (i, s);
                }
            }
            None => kept.push((u, i, s)),
        }
    }
    assert!(move_directions(mass, g, &[]).is_empty());
    assert!(
        kept.len() > 40 && kept.len() < acc.len(),
        "both merges and keeps occur: {} of {}",
        kept.len(),
        acc.len()
    );
    assert_eq!(got.len(), kept.len());
    for (d, (_, i, s)) in got.iter().zip(&kept) {
        let alone = move_directions(mass, g, &acc[*i..=*i]);
        assert_eq!(d.name, alone[0].name);
        assert_eq!(d.required, *s);
        assert_eq!(d.direction.wrench_w, alone[0].direction.wrench_w);
    }
}

// ---------------------------------------------------------------- sweep caps

#[test]
fn sweeps_beyond_the_caps_are_refused_before_computing() {
    let o = run(&[
        "sweep",
        "examples/paper_fig4.toml",
        "--param",
        "lambda",
        "--from",
        "10",
        "--to",
        "30",
        "--steps",
        "100001",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("command line: --steps: 100001 is more than 100000"),
        "{err}"
    );
    // Eleven directions at 100,000 values are 1.1 million alpha_max: refused, naming
    // the scenario and the most values it may take.
    let dir = scratch("sweep");
    let extra: String = (0..5)
        .map(|k| format!("\n[[direction]]\nforce = [0.0, {}.0, -1.0]\n", k + 1))
        .collect();
    let mut text =
        std::fs::read_to_string(scenario_variant(&dir, "t1.toml", "paper_table1.toml", &[]))
            .unwrap();
    text.push_str(&extra);
    let p = dir.join("eleven.toml");
    std::fs::write(&p, text).unwrap();
    assert_eq!(load_scenario(&p).unwrap().directions.len(), 11);
    let o = run(&[
        "sweep",
        p.to_str().unwrap(),
        "--param",
        "lambda",
        "--from",
        "10",
        "--to",
        "30",
        "--steps",
        "100000",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--steps") && err.contains(p.to_str().unwrap()),
        "{err}"
    );
    assert!(
        err.contains("more than 1000000 alpha_max evaluations")
            && err.contains("at most 90909 values"),
        "{err}"
    );
}

// ---------------------------------------------------------------- planner state

/// What a plan keeps per candidate is bounded by its ranking and its batch: with the
/// budget ten times larger the retained points, ranked candidates and batch stay
/// within the same bounds (linear mode, so that 3000 candidates are quick).
#[test]
fn a_plans_retained_state_does_not_grow_with_the_budget() {
    let dir = scratch("retained");
    let p = scenario_variant(
        &dir,
        "linear_plan.toml",
        "paper_plan.toml",
        &[("mode = \"continuation\"", "mode = \"linear\"")],
    );
    let sc = load_scenario(&p).unwrap();
    let task = load_task(&crate_root().join("examples/paper_task.toml")).unwrap();
    // Continuous coordinates: x of f1, f2, f3, three gain scales, lambda.
    let d = SearchSpace::from_scenario(&sc).unwrap().dim(&sc).unwrap();
    assert_eq!(d, 7);
    let top = 5;
    let pool = 16; // the planner ranks max(top, 16)
    let batch = 64;
    for budget in [300, 3000] {
        let r = Planner::from_scenario(&sc, &task.directions)
            .unwrap()
            .budget(budget)
            .top(top)
            .batch_size(batch)
            .threads(1)
            .run()
            .unwrap();
        assert_eq!(r.counts.evaluated, budget);
        assert!(r.counts.feasible >= pool, "{:?}", r.counts);
        // Full once enough feasible candidates were seen, and never beyond.
        assert_eq!(r.retained.points, pool, "budget {budget}");
        assert_eq!(r.retained.ranked, pool, "budget {budget}");
        assert!(
            // Global batches are evaluated in groups of up to GROUP_MAX per parallel call.
            r.retained.batch <= (batch * graspwell::planner::GROUP_MAX).max(4 * (2 * d + 2)),
            "budget {budget}: batch {}",
            r.retained.batch
        );
        assert_eq!(r.top.len(), top);
    }
}

// ---------------------------------------------------------------- no feasible grasp

#[test]
fn a_plan_whose_fixed_contact_is_out_of_reach_stops_at_once_and_exits_3() {
    let dir = scratch("unreachable");
    let p = unreachable_plan(&dir);
    let out = dir.join("result.json");
    let o = run(&[
        "plan",
        p.to_str().unwrap(),
        "--task",
        "examples/paper_task.toml",
        "--budget",
        "1000",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // Evaluated once, not the budget over: every candidate has the same placement.
    assert_eq!(j["counts"]["evaluated"], 1, "{}", j["counts"]);
    assert_eq!(j["counts"]["by_reason"]["unreachable"], 1);
    assert_eq!(j["counts"]["alpha_max_evaluations"], 0);
    assert!(j["best"].is_null());
    let why = &j["no_feasible"];
    assert_eq!(why["reason"], "unreachable", "{why}");
    assert_eq!(why["stopped_early"], true);
    assert_eq!(why["fingers"], serde_json::json!(["f2"]));
    assert!(why["message"].as_str().unwrap().contains("'f2'"), "{why}");
    assert_eq!(j["infeasible_examples"][0]["reason"], "unreachable");
    // The file says the same, finished.
    let f: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(f["status"], "finished");
    // `plan --json` is the result with its format and version in front
    // (docs/output.md).
    let mut result = j.clone();
    let fields = result.as_object_mut().unwrap();
    assert_eq!(fields.remove("format").unwrap(), "graspwell.plan");
    assert_eq!(fields.remove("version").unwrap(), 1);
    assert_eq!(f["result"], result);
    // The summary names the finger.
    let o = run(&[
        "plan",
        p.to_str().unwrap(),
        "--task",
        "examples/paper_task.toml",
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(3));
    assert!(
        text.contains("1 candidates evaluated") && text.contains("no feasible grasp found: "),
        "{text}"
    );
    assert!(
        text.contains("finger 'f2' cannot reach its contact"),
        "{text}"
    );
    // The library gives the same stop, whatever the thread count.
    let sc = load_scenario(&p).unwrap();
    let task = load_task(&crate_root().join("examples/paper_task.toml")).unwrap();
    let r1 = Planner::from_scenario(&sc, &task.directions)
        .unwrap()
        .threads(1)
        .run()
        .unwrap();
    let r2 = Planner::from_scenario(&sc, &task.directions)
        .unwrap()
        .threads(2)
        .run()
        .unwrap();
    assert_eq!(r1, r2);
    let why = r1.no_feasible.unwrap();
    assert_eq!((why.reason, why.stopped_early), (Reason::Unreachable, true));
    assert_eq!(r1.counts.evaluated, 1);
}

/// A search that moves the contacts cannot stop early (another placement may be
/// reachable); when none of its candidates is feasible, it still exits 3 and says why.
#[test]
fn a_searched_plan_without_a_feasible_grasp_exits_3_with_the_reason() {
    let dir = scratch("searched");
    // f2's range lies wholly beyond its reach.
    let p = scenario_variant(
        &dir,
        "far.toml",
        "paper_plan.toml",
        &[("x = [-0.14, -0.06]", "x = [-0.15, -0.148]")],
    );
    let o = run(&[
        "plan",
        p.to_str().unwrap(),
        "--task",
        "examples/paper_task.toml",
        "--budget",
        "40",
        "--json",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(j["best"].is_null());
    let n = j["counts"]["evaluated"].as_u64().unwrap();
    assert!(n > 1, "the placement varies, so the search goes on: {n}");
    assert_eq!(j["counts"]["by_reason"]["unreachable"], n);
    let why = &j["no_feasible"];
    assert_eq!(why["reason"], "unreachable", "{why}");
    assert_eq!(why["stopped_early"], false);
    assert!(
        why["message"]
            .as_str()
            .unwrap()
            .contains(&format!("all {n} candidates evaluated are infeasible")),
        "{why}"
    );
}

/// A plan that finds a grasp keeps exit code 0 and has no `no_feasible` field.
#[test]
fn a_feasible_plan_exits_0_without_a_no_feasible_field() {
    let o = run(&[
        "plan",
        "examples/paper_plan.toml",
        "--task",
        "examples/paper_task.toml",
        "--budget",
        "40",
        "--json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(j["best"].is_object());
    assert!(j.get("no_feasible").is_none(), "{j}");
}
