//! Faults of the outputs, end to end on the real binary: where `--out`, `--csv` and
//! `--plot` write (through symlinks, into devices, never over an input, never leaving a
//! temporary file), when a bad path is refused (before the computation), signals that
//! end a plan (SIGTERM, SIGHUP: like Ctrl-C), and a stdout that is full or closed.

// Symlinks, device nodes, FIFOs and signals are Unix's.
#![cfg(unix)]

use std::os::unix::fs::FileTypeExt as _;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_graspwell"));
    c.current_dir(root());
    c
}

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

/// A fresh, empty directory for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "graspwell-faults-output-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The names in `dir`, sorted: a leftover temporary file shows up here.
fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("the binary runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// A short plan of the paper's scenario: `extra` appended.
fn plan<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    plan_of("24", extra)
}

/// A plan of `budget` candidates of the paper's scenario, on one thread.
fn plan_of<'a>(budget: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![
        "plan",
        "examples/paper_plan.toml",
        "--task",
        "examples/paper_task.toml",
        "--budget",
        budget,
        "--threads",
        "1",
    ];
    v.extend_from_slice(extra);
    v
}

fn read_json(p: &Path) -> serde_json::Value {
    let t = std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    serde_json::from_str(&t).unwrap_or_else(|e| panic!("{}: {e}\n{t}", p.display()))
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn out_through_a_symlink_writes_its_target_and_keeps_the_link() {
    let dir = scratch("symlink");
    let link = dir.join("best.json");
    // A dangling link first (the target does not exist yet), then an existing target.
    std::os::unix::fs::symlink("real.json", &link).unwrap();
    for round in 0..2 {
        let o = run(&plan(&["--out", s(&link)]));
        assert!(o.status.success(), "round {round}: {}", text(&o.stderr));
        let meta = std::fs::symlink_metadata(&link).unwrap();
        assert!(
            meta.file_type().is_symlink(),
            "round {round}: the link was replaced"
        );
        assert_eq!(std::fs::read_link(&link).unwrap(), Path::new("real.json"));
        assert_eq!(read_json(&dir.join("real.json"))["status"], "finished");
        assert_eq!(entries(&dir), ["best.json", "real.json"], "round {round}");
    }
    // The same for --csv, through a link into another directory.
    let sub = dir.join("sub");
    std::fs::create_dir(&sub).unwrap();
    let csv_link = dir.join("a.csv");
    std::os::unix::fs::symlink(sub.join("target.csv"), &csv_link).unwrap();
    let o = run(&[
        "sweep",
        "examples/paper_fig4.toml",
        "--param",
        "lambda",
        "--from",
        "20",
        "--to",
        "30",
        "--steps",
        "2",
        "--csv",
        s(&csv_link),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        std::fs::symlink_metadata(&csv_link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    let csv = std::fs::read_to_string(sub.join("target.csv")).unwrap();
    assert!(csv.starts_with("lambda_N,"), "{csv}");
    assert_eq!(csv.lines().count(), 3, "{csv}");
    assert_eq!(entries(&sub), ["target.csv"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn out_dev_null_is_written_not_replaced() {
    let before = std::fs::metadata("/dev/null").unwrap();
    assert!(before.file_type().is_char_device());
    let o = run(&plan(&["--out", "/dev/null"]));
    assert!(o.status.success(), "{}", text(&o.stderr));
    let after = std::fs::symlink_metadata("/dev/null").unwrap();
    assert!(
        after.file_type().is_char_device(),
        "/dev/null is no longer a device"
    );
    assert!(text(&o.stdout).contains("candidates evaluated"));
}

#[test]
fn out_into_a_fifo_writes_into_it() {
    let dir = scratch("fifo");
    let fifo = dir.join("best.json");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    // The reader keeps the last document the planner wrote (snapshots, then the result).
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut docs: Vec<serde_json::Value> = Vec::new();
            // Each open of the planner is one document; one read may see several (the
            // next open came before this read saw the end of the last).
            loop {
                let t = std::fs::read_to_string(&fifo).unwrap();
                for j in serde_json::Deserializer::from_str(&t).into_iter() {
                    docs.push(j.unwrap());
                }
                if docs.last().is_some_and(|j| j["status"] != "running") {
                    return docs;
                }
            }
        })
    };
    let o = run(&plan(&["--out", s(&fifo)]));
    assert!(o.status.success(), "{}", text(&o.stderr));
    let docs = reader.join().unwrap();
    assert_eq!(docs.last().unwrap()["status"], "finished");
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    assert_eq!(entries(&dir), ["best.json"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_output_path_that_is_an_input_is_refused_before_computing() {
    let dir = scratch("input");
    let task = dir.join("task.toml");
    std::fs::copy(root().join("examples/paper_task.toml"), &task).unwrap();
    let original = std::fs::read(&task).unwrap();
    let link = dir.join("link.toml");
    std::os::unix::fs::symlink(&task, &link).unwrap();
    // The task itself, and the task through a symlink: both resolve to the input.
    for out in [&task, &link] {
        let o = run(&[
            "plan",
            "examples/paper_plan.toml",
            "--task",
            s(&task),
            "--budget",
            "200000",
            "--out",
            s(out),
        ]);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains("--out") && err.contains("input"), "{err}");
        assert!(
            o.stdout.is_empty(),
            "a summary was printed: {}",
            text(&o.stdout)
        );
        assert_eq!(
            std::fs::read(&task).unwrap(),
            original,
            "the task file changed"
        );
    }
    // The scenario as --csv of a sweep, and the hand file as --plot.
    let sc = dir.join("fig4.toml");
    let body = std::fs::read_to_string(root().join("examples/paper_fig4.toml")).unwrap();
    let hand = root().join("robots/paper_hand.toml");
    std::fs::write(&sc, body.replace("../robots/paper_hand.toml", s(&hand))).unwrap();
    let hand_before = std::fs::read(&hand).unwrap();
    for (opt, out) in [("--csv", s(&sc)), ("--plot", s(&hand))] {
        let o = run(&[
            "sweep",
            s(&sc),
            "--param",
            "lambda",
            "--from",
            "20",
            "--to",
            "30",
            "--steps",
            "2",
            opt,
            out,
        ]);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{opt}: {err}");
        assert!(err.contains(opt) && err.contains("input"), "{opt}: {err}");
        assert!(o.stdout.is_empty(), "{opt}");
    }
    assert_eq!(std::fs::read(&hand).unwrap(), hand_before);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn two_runs_writing_the_same_path_both_succeed() {
    let dir = scratch("concurrent");
    let out = dir.join("best.json");
    // Every batch ends with a snapshot: the two runs replace the file again and again.
    let args = plan_of("400", &["--out", s(&out)]);
    let spawn = || {
        bin()
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (spawn(), spawn());
    for (name, c) in [("first", a), ("second", b)] {
        let o = c.wait_with_output().unwrap();
        assert!(o.status.success(), "{name}: {}", text(&o.stderr));
        assert!(
            text(&o.stdout).contains("400 candidates evaluated"),
            "{name}"
        );
    }
    let j = read_json(&out);
    assert_eq!(j["status"], "finished");
    assert_eq!(j["result"]["counts"]["evaluated"], 400);
    assert_eq!(
        entries(&dir),
        ["best.json"],
        "a temporary file was left behind"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_directory_as_target_is_refused_and_leaves_nothing_behind() {
    let dir = scratch("directory");
    let target = dir.join("best.json");
    std::fs::create_dir(&target).unwrap();
    let o = run(&plan(&["--out", s(&target)]));
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--out") && err.contains("is a directory"),
        "{err}"
    );
    assert!(o.stdout.is_empty());
    assert_eq!(entries(&dir), ["best.json"]);
    assert!(entries(&target).is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unwritable_directory_is_refused_and_leaves_nothing_behind() {
    use std::os::unix::fs::PermissionsExt as _;
    // /proc takes no new file, even from root.
    let o = run(&plan(&["--out", "/proc/graspwell-best.json"]));
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--out /proc/graspwell-best.json"), "{err}");
    assert!(o.stdout.is_empty());
    // A read-only directory (root writes there anyway: then the check is that the run
    // succeeds and leaves only its result).
    let dir = scratch("readonly");
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o555)).unwrap();
    let writable = std::fs::write(dir.join("probe"), "").is_ok();
    let _ = std::fs::remove_file(dir.join("probe"));
    let o = run(&plan(&["--out", s(&dir.join("best.json"))]));
    if writable {
        assert!(o.status.success(), "{}", text(&o.stderr));
        assert_eq!(entries(&dir), ["best.json"]);
    } else {
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains("--out"), "{err}");
        assert!(entries(&dir).is_empty(), "{:?}", entries(&dir));
    }
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o755)).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_bad_output_path_is_refused_before_the_search() {
    // A budget that would take minutes: the refusal must come before any of it.
    let o = run(&[
        "plan",
        "examples/paper_plan.toml",
        "--task",
        "examples/paper_task.toml",
        "--budget",
        "10000000",
        "--out",
        "no/such/directory/best.json",
    ]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--out no/such/directory/best.json") && err.contains("no directory"),
        "{err}"
    );
    assert!(o.stdout.is_empty(), "{}", text(&o.stdout));
    assert!(
        !err.contains("wrote") && !err.contains("candidates"),
        "{err}"
    );
    for opt in ["--csv", "--plot"] {
        let o = run(&[
            "sweep",
            "examples/paper_fig4.toml",
            "--param",
            "young_modulus",
            "--from",
            "1.5e10",
            "--to",
            "5e10",
            // The most values a sweep takes (minutes of work): refused at once all the same.
            "--steps",
            "100000",
            opt,
            "no/such/directory/fig4",
        ]);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{opt}: {err}");
        assert!(
            err.contains(&format!("{opt} no/such/directory/fig4")),
            "{err}"
        );
        assert!(o.stdout.is_empty(), "{opt}");
    }
}

#[test]
fn csv_and_plot_naming_one_file_are_refused() {
    let dir = scratch("same");
    let f = dir.join("fig4");
    let o = run(&[
        "sweep",
        "examples/paper_fig4.toml",
        "--param",
        "lambda",
        "--from",
        "20",
        "--to",
        "30",
        "--steps",
        "2",
        "--csv",
        s(&f),
        "--plot",
        s(&f),
    ]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--plot") && err.contains("same file as --csv"),
        "{err}"
    );
    assert!(entries(&dir).is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Start a long plan with `--out`, wait for its first best-so-far file, send `signal`,
/// and check that it ends like Ctrl-C: exit 0, "interrupted" in the file, the summary
/// on stdout.
fn signal_ends_a_plan(signal: &str) {
    let dir = scratch(&format!("signal-{signal}"));
    let out = dir.join("best.json");
    let child: Child = bin()
        .args([
            "plan",
            "examples/paper_plan.toml",
            "--task",
            "examples/paper_task.toml",
            "--budget",
            "10000000",
            "--out",
            s(&out),
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The handler is installed before the first batch, whose end writes the file.
    let t0 = Instant::now();
    while !out.exists() && t0.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(out.exists(), "no best-so-far file");
    assert_eq!(read_json(&out)["status"], "running");
    let sent = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let o = child.wait_with_output().unwrap();
    let (stdout, stderr) = (text(&o.stdout), text(&o.stderr));
    assert_eq!(
        o.status.code(),
        Some(0),
        "{signal}: {:?} {stderr}",
        o.status
    );
    let j = read_json(&out);
    assert_eq!(j["status"], "interrupted", "{signal}");
    assert_eq!(j["result"]["interrupted"], true);
    let evaluated = j["result"]["counts"]["evaluated"].as_u64().unwrap();
    assert!(evaluated < 10_000_000);
    assert!(
        stdout.contains(&format!("{evaluated} candidates evaluated"))
            && stdout.contains(", interrupted")
            && stdout.contains("best grasp"),
        "{signal}: {stdout}"
    );
    assert_eq!(entries(&dir), ["best.json"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sigterm_ends_a_plan_like_ctrl_c() {
    signal_ends_a_plan("TERM");
}

#[test]
fn sighup_ends_a_plan_like_ctrl_c() {
    signal_ends_a_plan("HUP");
}

#[test]
fn a_full_stdout_is_an_environment_error() {
    for args in [
        vec!["evaluate", "examples/paper_table1.toml"],
        vec!["hand", "robots/paper_hand.toml", "--json"],
        plan(&[]),
    ] {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let o = bin()
            .args(&args)
            .stdout(full)
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(4), "{args:?}: {err}");
        assert!(
            err.contains("stdout") && err.contains("full") && !err.contains("internal"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn a_closed_stdout_is_an_environment_error() {
    for args in [vec!["evaluate", "examples/paper_table1.toml"], plan(&[])] {
        // A pipe whose only reader (`true`) has exited before graspwell starts: its
        // write meets EPIPE, whatever the timing.
        let mut reader = Command::new("true").stdin(Stdio::piped()).spawn().unwrap();
        let pipe = reader.stdin.take().unwrap();
        assert!(reader.wait().unwrap().success());
        let o = bin()
            .args(&args)
            .stdout(Stdio::from(pipe))
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(4), "{args:?}: {err}");
        assert!(
            err.contains("stdout") && err.contains("closed") && !err.contains("internal"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn a_full_stderr_does_not_turn_into_a_panic() {
    let dir = scratch("stderr");
    let csv = dir.join("a.csv");
    // A note ("wrote ...") and an error message that stderr refuses: the exit code
    // still tells what happened.
    for (args, code) in [
        (
            vec![
                "sweep",
                "examples/paper_fig4.toml",
                "--param",
                "lambda",
                "--from",
                "20",
                "--to",
                "30",
                "--steps",
                "2",
                "--csv",
                s(&csv),
            ],
            0,
        ),
        (vec!["evaluate", "no/such/scenario.toml"], 2),
    ] {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let o = bin().args(&args).stderr(full).output().unwrap();
        assert_eq!(o.status.code(), Some(code), "{args:?}");
    }
    assert!(
        std::fs::read_to_string(&csv)
            .unwrap()
            .starts_with("lambda_N,")
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_output_directory_removed_during_the_run_costs_the_file_not_the_result() {
    let dir = scratch("removed");
    let sub = dir.join("results");
    std::fs::create_dir(&sub).unwrap();
    let out = sub.join("best.json");
    let child = bin()
        .args(plan_of("10000000", &["--out", s(&out)]))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while !out.exists() && t0.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(out.exists(), "no best-so-far file");
    // From here on every write fails (the directory is gone): the search goes on. A
    // snapshot may drop a temporary file in while the directory is being emptied (then
    // removing it fails, not empty): try again.
    let mut removed = std::fs::remove_dir_all(&sub);
    for _ in 0..100 {
        if removed.is_ok() {
            break;
        }
        removed = std::fs::remove_dir_all(&sub);
    }
    removed.unwrap();
    let sent = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let o = child.wait_with_output().unwrap();
    let (stdout, stderr) = (text(&o.stdout), text(&o.stderr));
    assert_eq!(o.status.code(), Some(4), "{stderr}");
    assert!(
        stderr.contains(&format!("error: --out {}: cannot write", out.display())),
        "{stderr}"
    );
    // The result is printed all the same.
    assert!(
        stdout.contains("candidates evaluated") && stdout.contains("best grasp"),
        "{stdout}"
    );
    assert_eq!(entries(&dir), Vec::<String>::new());
    std::fs::remove_dir_all(&dir).unwrap();
}
