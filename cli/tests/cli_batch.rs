//! `graspwell batch`: every job's result file is, byte for byte, what `plan --out`
//! writes for the same files and options (the batch adds nothing to a plan); a rerun
//! skips jobs whose result exists and does the missing ones; a failing job is reported
//! and the others still run; a malformed jobs file names its line.

#[path = "../../tests/common/mod.rs"]
mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

use common::crate_root;

fn scratch(name: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "graspwell-cli-batch-{}-{name}-{}",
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

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn example(name: &str) -> String {
    crate_root()
        .join("examples")
        .join(name)
        .to_str()
        .unwrap()
        .to_string()
}

/// A jobs file of two paper plans (absolute paths, so that `plan` run on the same
/// paths writes the same `scenario` field).
fn two_jobs(dir: &Path) -> PathBuf {
    let (sc, t1, t2) = (
        example("paper_plan.toml"),
        example("paper_task.toml"),
        example("pick_and_place_task.toml"),
    );
    let jobs = dir.join("jobs.jsonl");
    std::fs::write(
        &jobs,
        format!(
            "# two jobs\n\n{{\"name\": \"a\", \"scenario\": \"{sc}\", \"task\": \"{t1}\", \"budget\": 60, \"seed\": 3}}\n{{\"name\": \"b\", \"scenario\": \"{sc}\", \"task\": \"{t2}\", \"budget\": 40}}\n"
        ),
    )
    .unwrap();
    jobs
}

#[test]
fn each_result_is_what_plan_out_writes_for_the_same_job() {
    let dir = scratch("same");
    let jobs = two_jobs(&dir);
    let out = dir.join("results");
    let o = run(&[
        "batch",
        jobs.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--seed",
        "7",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let s = text(&o.stdout);
    assert!(s.starts_with("2 jobs: 2 done"), "{s}");
    // Job a gives its own seed (3), job b takes the command line's (7).
    for (name, task, budget, seed) in [
        ("a", "paper_task.toml", "60", "3"),
        ("b", "pick_and_place_task.toml", "40", "7"),
    ] {
        let single = dir.join(format!("plan_{name}.json"));
        let p = run(&[
            "plan",
            &example("paper_plan.toml"),
            "--task",
            &example(task),
            "--budget",
            budget,
            "--seed",
            seed,
            "--out",
            single.to_str().unwrap(),
        ]);
        assert_eq!(p.status.code(), Some(0), "{}", text(&p.stderr));
        let batch = std::fs::read(out.join(format!("{name}.json"))).unwrap();
        assert_eq!(
            text(&batch),
            text(&std::fs::read(&single).unwrap()),
            "job {name}"
        );
    }
}

#[test]
fn a_rerun_skips_what_exists_and_does_what_is_missing() {
    let dir = scratch("resume");
    let jobs = two_jobs(&dir);
    let out = dir.join("results");
    let args = [
        "batch",
        jobs.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ];
    let first = run(&args);
    assert_eq!(first.status.code(), Some(0), "{}", text(&first.stderr));
    let a = std::fs::read(out.join("a.json")).unwrap();
    let b = std::fs::read(out.join("b.json")).unwrap();
    // Mark b's file: a skipped job must leave it exactly as it is.
    std::fs::write(out.join("b.json"), b"kept").unwrap();
    std::fs::remove_file(out.join("a.json")).unwrap();
    let second = run(&args);
    assert_eq!(second.status.code(), Some(0), "{}", text(&second.stderr));
    let report: serde_json::Value = serde_json::from_slice(&second.stdout).unwrap();
    assert_eq!(report[0]["name"], "a");
    assert_eq!(report[0]["status"], "done");
    assert_eq!(report[1]["status"], "skipped");
    assert_eq!(
        std::fs::read(out.join("a.json")).unwrap(),
        a,
        "redone the same"
    );
    assert_eq!(std::fs::read(out.join("b.json")).unwrap(), b"kept");
    assert_ne!(b, b"kept");
    // Nothing but the results in the directory (no temporary file left).
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["a.json", "b.json"]);
}

#[test]
fn a_failing_job_is_reported_and_the_others_still_run() {
    let dir = scratch("fail");
    let sc = example("paper_plan.toml");
    let t = example("paper_task.toml");
    let jobs = dir.join("jobs.jsonl");
    std::fs::write(
        &jobs,
        format!(
            "{{\"name\": \"missing\", \"scenario\": \"no_such.toml\", \"task\": \"{t}\"}}\n{{\"name\": \"ok\", \"scenario\": \"{sc}\", \"task\": \"{t}\", \"budget\": 30}}\n"
        ),
    )
    .unwrap();
    let out = dir.join("results");
    let o = run(&[
        "batch",
        jobs.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let (s, err) = (text(&o.stdout), text(&o.stderr));
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(s.contains("1 done") && s.contains("1 failed"), "{s}");
    // The failure names the job and the file that is missing (relative to the jobs file).
    let missing = dir.join("no_such.toml");
    assert!(
        s.contains("missing: failed") && s.contains(missing.to_str().unwrap()),
        "{s}"
    );
    assert!(out.join("ok.json").is_file());
    assert!(!out.join("missing.json").exists());
}

#[test]
fn a_malformed_jobs_file_names_the_line() {
    let dir = scratch("malformed");
    let t = example("paper_task.toml");
    let cases: [(&str, &str, &[&str]); 5] = [
        (
            "syntax",
            "# comment\n{\"scenario\": \"a.toml\", \"task\": \"t.toml\"}\n{\"scenario\": \"a.toml\",\n",
            &["line 3", "EOF"],
        ),
        (
            "unknown field",
            "{\"scenario\": \"a.toml\", \"task\": \"t.toml\", \"budgte\": 3}\n",
            &["line 1", "unknown field `budgte`"],
        ),
        (
            "bad name",
            "{\"name\": \"a/x\", \"scenario\": \"a.toml\", \"task\": \"t.toml\"}\n",
            &["line 1", "job name 'a/x'", "ASCII letters"],
        ),
        (
            "zero budget",
            "{\"scenario\": \"a.toml\", \"task\": \"t.toml\", \"budget\": 0}\n",
            &["line 1", "budget must be at least 1"],
        ),
        (
            "duplicate name",
            "{\"name\": \"j\", \"scenario\": \"a.toml\", \"task\": \"t.toml\"}\n\n{\"name\": \"j\", \"scenario\": \"b.toml\", \"task\": \"t.toml\"}\n",
            &["jobs.jsonl:3", "job name 'j'", "jobs.jsonl:1"],
        ),
    ];
    for (what, body, expect) in cases {
        let jobs = dir.join("jobs.jsonl");
        std::fs::write(&jobs, body.replace("t.toml", &t)).unwrap();
        let out = dir.join("results");
        let o = run(&[
            "batch",
            jobs.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{what}: {err}");
        assert!(err.contains(jobs.to_str().unwrap()), "{what}: {err}");
        for e in expect {
            assert!(err.contains(e), "{what}: expected '{e}' in {err}");
        }
        // Refused before anything is planned or created.
        assert!(!out.exists(), "{what}");
    }
}

#[test]
fn a_directory_of_pairs_runs_in_name_order() {
    let dir = scratch("directory");
    let jobs = dir.join("jobs");
    std::fs::create_dir_all(&jobs).unwrap();
    let plan = std::fs::read_to_string(crate_root().join("examples/paper_plan.toml")).unwrap();
    // The scenario names its hand relative to itself: point it back at robots/.
    let hand = crate_root().join("robots/paper_hand.toml");
    let plan = plan.replace("../robots/paper_hand.toml", hand.to_str().unwrap());
    let task = std::fs::read_to_string(crate_root().join("examples/paper_task.toml")).unwrap();
    for name in ["z2", "a1"] {
        std::fs::write(
            jobs.join(format!("{name}.toml")),
            plan.replace("budget = ", "budget = 30 # was "),
        )
        .unwrap();
        std::fs::write(jobs.join(format!("{name}.task.toml")), &task).unwrap();
    }
    // A task without its scenario is refused, naming it.
    std::fs::write(jobs.join("lonely.task.toml"), &task).unwrap();
    let out = dir.join("results");
    let o = run(&[
        "batch",
        jobs.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("lonely.task.toml") && err.contains("lonely.toml"),
        "{err}"
    );
    std::fs::remove_file(jobs.join("lonely.task.toml")).unwrap();
    let o = run(&[
        "batch",
        jobs.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(report[0]["name"], "a1");
    assert_eq!(report[1]["name"], "z2");
    // Both are the same plan: the same result, each in its own file.
    let a = std::fs::read_to_string(out.join("a1.json")).unwrap();
    let z = std::fs::read_to_string(out.join("z2.json")).unwrap();
    assert_eq!(a.replace("a1.toml", "z2.toml"), z);
}
