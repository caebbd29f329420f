//! `graspwell plan` and `graspwell optimize-squeeze` end to end: the real binary on the
//! bundled paper scenario and task.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_graspwell"))
}

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("graspwell-cli-plan-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> Output {
    bin()
        .current_dir(root())
        .args(args)
        .output()
        .expect("the binary runs")
}

fn plan_args<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![
        "plan",
        "examples/paper_plan.toml",
        "--task",
        "examples/paper_task.toml",
    ];
    v.extend_from_slice(extra);
    v
}

fn read_json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn threads_one_and_two_give_identical_json() {
    let a = run(&plan_args(&[
        "--budget",
        "300",
        "--seed",
        "7",
        "--threads",
        "1",
        "--json",
    ]));
    let b = run(&plan_args(&[
        "--budget",
        "300",
        "--seed",
        "7",
        "--threads",
        "2",
        "--json",
    ]));
    assert!(
        a.status.success() && b.status.success(),
        "{}",
        String::from_utf8_lossy(&a.stderr)
    );
    assert!(!a.stdout.is_empty());
    let j: serde_json::Value = serde_json::from_slice(&a.stdout).unwrap();
    assert_eq!(j["format"], "graspwell.plan");
    assert_eq!(j["version"], graspwell::report::FORMAT_VERSION);
    assert!(
        j["grasp"]["joints"]
            .as_array()
            .is_some_and(|a| !a.is_empty())
    );
    assert!(
        j["best"]["score"].as_f64().unwrap() > 0.0,
        "the result's keys at the top"
    );
    assert_eq!(
        a.stdout, b.stdout,
        "the result must not depend on the thread count"
    );
    let c = run(&plan_args(&[
        "--budget",
        "300",
        "--seed",
        "8",
        "--threads",
        "2",
        "--json",
    ]));
    assert_ne!(a.stdout, c.stdout, "another seed samples other candidates");
}

#[test]
fn a_finished_run_file_parses_and_matches_the_summary() {
    let dir = tmp_dir("finished");
    let out = dir.join("best.json");
    let o = run(&plan_args(&[
        "--budget",
        "200",
        "--out",
        out.to_str().unwrap(),
    ]));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    let j = read_json(&out);
    assert_eq!(j["status"], "finished");
    assert_eq!(j["format"], "graspwell.plan_out");
    assert_eq!(j["version"], graspwell::report::FORMAT_VERSION);
    // The best grasp, executable: the library's report of the planned design, as the
    // library computes it for the same plan.
    let sc = graspwell::io::load_scenario(&root().join("examples/paper_plan.toml")).unwrap();
    let task = graspwell::io::load_task(&root().join("examples/paper_task.toml")).unwrap();
    let plan = graspwell::planner::Planner::from_scenario(&sc, &task.directions)
        .unwrap()
        .budget(200)
        .run()
        .unwrap();
    let lib = graspwell::report::best_grasp(&sc, &task.directions, &plan)
        .unwrap()
        .unwrap();
    let lib_json: serde_json::Value =
        serde_json::from_str(&serde_json::to_string(&lib).unwrap()).unwrap();
    assert_eq!(j["grasp"], lib_json, "the file's grasp is the library's");
    for (k, d) in lib.directions.iter().enumerate() {
        assert_eq!(
            d.alpha_max,
            plan.best.as_ref().unwrap().directions[k].alpha_max
        );
    }
    // The summary ends with it: a row per joint, q_ref among its columns.
    let block = text
        .split_once("executable grasp (the best grasp")
        .unwrap_or_else(|| panic!("no executable grasp in\n{text}"))
        .1;
    for jt in &lib.joints {
        let row = block
            .lines()
            .find(|l| l.split_whitespace().next() == Some(jt.name.as_str()))
            .unwrap_or_else(|| panic!("no row for joint {} in\n{text}", jt.name));
        assert!(row.contains(&format!("{:.6}", jt.q_ref)), "{row}");
    }
    let best = &j["result"]["best"];
    let score = best["score"].as_f64().unwrap();
    assert!(score > 0.0);
    // The summary prints the same margin, lambda and per-direction values.
    assert!(
        text.contains(&format!("worst-case margin {score:.4}")),
        "{text}"
    );
    assert!(
        text.contains(&format!(
            "lambda = {:.3} N",
            best["lambda"].as_f64().unwrap()
        )),
        "{text}"
    );
    // A table row: the direction's name, then its alpha_max (these are of order 10 N,
    // printed with four decimals).
    for d in best["directions"].as_array().unwrap() {
        let name = d["name"].as_str().unwrap();
        let want = format!("{:.4}", d["alpha_max"].as_f64().unwrap());
        let row = text.lines().any(|l| {
            l.starts_with(name) && l[name.len()..].split_whitespace().next() == Some(&want)
        });
        assert!(row, "no row `{name} {want} ...` in\n{text}");
    }
    let evaluated = j["result"]["counts"]["evaluated"].as_u64().unwrap();
    assert!(
        text.contains(&format!("{evaluated} candidates evaluated")),
        "{text}"
    );
}

#[test]
fn an_interrupted_run_leaves_a_readable_result() {
    let dir = tmp_dir("interrupted");
    let out = dir.join("best.json");
    let child = bin()
        .current_dir(root())
        .args(plan_args(&[
            "--budget",
            "200000",
            "--out",
            out.to_str().unwrap(),
        ]))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the first best-so-far file, then interrupt as Ctrl-C would.
    let t0 = Instant::now();
    while !out.exists() && t0.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(out.exists(), "no best-so-far file within 60 s");
    let running = read_json(&out);
    assert_eq!(running["status"], "running", "{running}");
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j = read_json(&out);
    assert_eq!(j["status"], "interrupted");
    assert_eq!(j["result"]["interrupted"], true);
    let evaluated = j["result"]["counts"]["evaluated"].as_u64().unwrap();
    assert!(evaluated < 200000, "the run stopped early ({evaluated})");
    assert!(j["result"]["best"]["score"].as_f64().unwrap() > 0.0);
}

#[test]
fn optimize_squeeze_runs_on_the_paper_case() {
    let o = run(&[
        "optimize-squeeze",
        "examples/paper_table1.toml",
        "--task",
        "examples/paper_task.toml",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["status"], "optimal");
    assert_eq!(j["format"], "graspwell.optimize_squeeze");
    assert_eq!(j["version"], graspwell::report::FORMAT_VERSION);
    assert!(j["margin"].as_f64().unwrap() > 0.0);
}

#[test]
fn bad_input_exits_2_naming_the_field() {
    for (args, field) in [
        (plan_args(&["--budget", "0"]), "--budget"),
        (plan_args(&["--threads", "0"]), "--threads"),
        (plan_args(&["--top", "0"]), "--top"),
        (
            vec![
                "plan",
                "examples/paper_plan.toml",
                "--task",
                "no/such/task.toml",
            ],
            "task.toml",
        ),
        (
            vec![
                "plan",
                "examples/paper_plan.toml",
                "--task",
                "examples/paper_plan.toml",
            ],
            "paper_plan.toml",
        ),
    ] {
        let o = run(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(field), "{args:?}: `{field}` not in {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}
