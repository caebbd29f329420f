//! `graspwell batch`: many independent plans, one result file each, resumable.
//!
//! The jobs come from a JSON Lines file (one object per line: `scenario`, `task`, and
//! optionally `name`, `budget`, `seed`, `top`; paths relative to the jobs file; blank
//! lines and lines starting with `#` are skipped) or from a directory, where each
//! `NAME.task.toml` pairs with the scenario `NAME.toml` beside it. Each job's result
//! goes to `OUT/NAME.json`, in the format of `plan --out`, written atomically through
//! the output module; a job whose result file exists is skipped, so a rerun after an
//! interruption or a failure does only what is missing. A job that fails (bad input in
//! its files) is reported and the batch goes on; nothing is written for it, so the rerun
//! tries it again. Jobs run one after another, each plan on the planner's threads: the
//! result of a job is the result of `plan` on its files, whatever else the batch holds.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use graspwell::error::{Error, Result, Source};

/// Most jobs one batch may hold: far beyond a single machine's day, and each job costs
/// a line of the summary.
pub const MAX_JOBS: usize = 1_000_000;

/// One line of a jobs file, as written.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct JobLine {
    name: Option<String>,
    scenario: PathBuf,
    task: PathBuf,
    budget: Option<usize>,
    seed: Option<u64>,
    top: Option<usize>,
}

/// One job, resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    /// Its name: the stem of its result file `OUT/NAME.json`.
    pub name: String,
    /// The scenario file.
    pub scenario: PathBuf,
    /// The task file.
    pub task: PathBuf,
    /// Candidates (overrides the scenario's search.budget and the command line's).
    pub budget: Option<usize>,
    /// Seed (overrides search.seed and the command line's).
    pub seed: Option<u64>,
    /// Length of the ranked list.
    pub top: Option<usize>,
    /// Where it was given: `jobs.jsonl:3`, or the task file of a directory's pair.
    pub origin: String,
}

/// A name usable as a file stem everywhere: ASCII letters, digits, `.`, `_`, `-`, not
/// starting with `.`, at most 200 bytes.
fn name_problem(name: &str) -> Option<&'static str> {
    if name.is_empty() {
        Some("is empty")
    } else if name.len() > 200 {
        Some("is longer than 200 bytes")
    } else if name.starts_with('.') {
        Some("starts with '.'")
    } else if !name
        .bytes()
        .all(|b| b.is_ascii_alphanumeric() || b"._-".contains(&b))
    {
        Some("may hold only ASCII letters, digits, '.', '_' and '-'")
    } else {
        None
    }
}

/// The jobs of `path`: a JSON Lines file or a directory of scenario/task pairs. Errors
/// name the file, the line (`jobs.jsonl:3`) and what is wrong; names must be unique.
pub fn read_jobs(path: &Path) -> Result<Vec<Job>> {
    let meta = std::fs::metadata(path).map_err(|e| Error::Io {
        file: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let jobs = if meta.is_dir() {
        jobs_of_directory(path)?
    } else {
        jobs_of_lines(path)?
    };
    if jobs.is_empty() {
        return Err(Error::input(
            Source::File(path.to_path_buf()),
            "jobs",
            if meta.is_dir() {
                "no NAME.task.toml with its NAME.toml in this directory"
            } else {
                "no jobs (every line is blank or a comment)"
            },
        ));
    }
    let mut seen: std::collections::HashMap<&str, &str> = std::collections::HashMap::new();
    for j in &jobs {
        if let Some(first) = seen.insert(&j.name, &j.origin) {
            return Err(Error::input(
                Source::File(path.to_path_buf()),
                j.origin.clone(),
                format!(
                    "job name '{}' is also the name of the job at {first}: results would overwrite each other",
                    j.name
                ),
            ));
        }
    }
    Ok(jobs)
}

fn jobs_of_lines(path: &Path) -> Result<Vec<Job>> {
    let text = graspwell::fsio::read_text(path)?;
    let base = path.parent().unwrap_or(Path::new(""));
    let mut jobs = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let origin = format!("{}:{}", path.display(), k + 1);
        let bad = |message: String| {
            Error::input(
                Source::File(path.to_path_buf()),
                format!("line {}", k + 1),
                message,
            )
        };
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        if jobs.len() == MAX_JOBS {
            return Err(bad(format!("more than {MAX_JOBS} jobs")));
        }
        let j: JobLine = serde_json::from_str(t).map_err(|e| bad(format!("{e}")))?;
        let resolve = |p: PathBuf| if p.is_absolute() { p } else { base.join(p) };
        let name = match j.name {
            Some(n) => n,
            None => format!(
                "{}__{}",
                stem(&j.scenario).unwrap_or_default(),
                stem(&j.task).unwrap_or_default()
            ),
        };
        if let Some(m) = name_problem(&name) {
            return Err(bad(format!("job name '{name}' {m}")));
        }
        for (field, v) in [("budget", j.budget), ("top", j.top)] {
            if v == Some(0) {
                return Err(bad(format!("{field} must be at least 1")));
            }
        }
        jobs.push(Job {
            name,
            scenario: resolve(j.scenario),
            task: resolve(j.task),
            budget: j.budget,
            seed: j.seed,
            top: j.top,
            origin,
        });
    }
    Ok(jobs)
}

fn stem(p: &Path) -> Option<String> {
    p.file_stem().map(|s| s.to_string_lossy().into_owned())
}

fn jobs_of_directory(dir: &Path) -> Result<Vec<Job>> {
    let io = |e: std::io::Error| Error::Io {
        file: dir.to_path_buf(),
        message: e.to_string(),
    };
    let mut tasks: Vec<PathBuf> = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let p = entry.map_err(io)?.path();
        if p.to_string_lossy().ends_with(".task.toml") {
            tasks.push(p);
        }
        if tasks.len() > MAX_JOBS {
            return Err(Error::input(
                Source::File(dir.to_path_buf()),
                "jobs",
                format!("more than {MAX_JOBS} task files"),
            ));
        }
    }
    // Directory order is the file system's: sort, so the batch runs the same way
    // everywhere.
    tasks.sort();
    let mut jobs = Vec::with_capacity(tasks.len());
    for task in tasks {
        let file = task
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default();
        let name = file.trim_end_matches(".task.toml").to_string();
        let origin = task.display().to_string();
        if let Some(m) = name_problem(&name) {
            return Err(Error::input(
                Source::File(task.clone()),
                "file name",
                format!("job name '{name}' {m}"),
            ));
        }
        let scenario = dir.join(format!("{name}.toml"));
        if !scenario.is_file() {
            return Err(Error::input(
                Source::File(task.clone()),
                "file name",
                format!("no scenario {} beside this task", scenario.display()),
            ));
        }
        jobs.push(Job {
            name,
            scenario,
            task,
            budget: None,
            seed: None,
            top: None,
            origin,
        });
    }
    Ok(jobs)
}

/// What became of one job.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JobStatus {
    /// Planned now; a feasible grasp was found.
    Done,
    /// Planned now; no feasible grasp (the result file says why).
    NoFeasible,
    /// Its result file was there already.
    Skipped,
    /// Its files were refused or the plan failed; nothing was written.
    Failed,
    /// Not run: the batch was interrupted before it.
    NotRun,
}

/// One line of the batch's report.
#[derive(Debug, Clone, serde::Serialize)]
struct JobReport {
    name: String,
    status: JobStatus,
    /// The result file (for done, no_feasible and skipped jobs).
    #[serde(skip_serializing_if = "Option::is_none")]
    file: Option<PathBuf>,
    /// The best grasp's worst-case margin (done jobs).
    #[serde(skip_serializing_if = "Option::is_none")]
    score: Option<f64>,
    /// Wall time of the plan (s; done and no_feasible jobs).
    #[serde(skip_serializing_if = "Option::is_none")]
    seconds: Option<f64>,
    /// Why it failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<String>,
}

/// Command-line options of `batch`.
pub struct BatchArgs<'a> {
    pub jobs: &'a Path,
    pub out: &'a Path,
    pub budget: Option<usize>,
    pub threads: Option<usize>,
    pub seed: Option<u64>,
    pub top: Option<usize>,
    pub json: bool,
}

/// Run the batch; returns the report for stdout and the exit code: 0 when every job
/// has a result with a feasible grasp, 2 when a job failed (the others still ran),
/// else [`super::EXIT_NO_FEASIBLE`] when a plan found no feasible grasp.
pub fn batch(a: &BatchArgs) -> Result<(String, i32)> {
    super::plan::check_options(a.budget, a.threads, a.top)?;
    let jobs = read_jobs(a.jobs)?;
    let out_dir = a.out;
    if out_dir.exists() && !out_dir.is_dir() {
        return Err(Error::Output {
            option: "--out".into(),
            file: out_dir.to_path_buf(),
            message: "exists and is not a directory".into(),
        });
    }
    std::fs::create_dir_all(out_dir).map_err(|e| Error::Output {
        option: "--out".into(),
        file: out_dir.to_path_buf(),
        message: format!("cannot create the directory: {e}"),
    })?;
    let cancel = Arc::new(AtomicBool::new(false));
    {
        let flag = cancel.clone();
        let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
    }
    let n = jobs.len();
    let mut reports = Vec::with_capacity(n);
    for (k, job) in jobs.iter().enumerate() {
        let file = out_dir.join(format!("{}.json", job.name));
        let mut report = JobReport {
            name: job.name.clone(),
            status: JobStatus::NotRun,
            file: None,
            score: None,
            seconds: None,
            error: None,
        };
        if cancel.load(Ordering::SeqCst) {
            reports.push(report);
            continue;
        }
        if file.exists() {
            report.status = JobStatus::Skipped;
            report.file = Some(file);
            super::output::note(format_args!(
                "[{}/{n}] {}: skipped (result exists)",
                k + 1,
                job.name
            ));
            reports.push(report);
            continue;
        }
        let t0 = Instant::now();
        match run_job(a, job, &file, &cancel) {
            Ok(None) => {
                // Interrupted during its plan: nothing written, the rerun does it.
                super::output::note(format_args!(
                    "[{}/{n}] {}: interrupted, not saved",
                    k + 1,
                    job.name
                ));
                reports.push(report);
            }
            Ok(Some(score)) => {
                report.seconds = Some(t0.elapsed().as_secs_f64());
                report.status = if score.is_some() {
                    JobStatus::Done
                } else {
                    JobStatus::NoFeasible
                };
                report.score = score;
                report.file = Some(file);
                super::output::note(format_args!(
                    "[{}/{n}] {}: {} ({:.1} s)",
                    k + 1,
                    job.name,
                    match score {
                        Some(s) => format!("best margin {s:.4}"),
                        None => "no feasible grasp".into(),
                    },
                    t0.elapsed().as_secs_f64()
                ));
                reports.push(report);
            }
            Err(e @ Error::Environment(_)) => return Err(e),
            Err(e) => {
                super::output::note(format_args!("[{}/{n}] {}: failed: {e}", k + 1, job.name));
                report.status = JobStatus::Failed;
                report.error = Some(e.to_string());
                reports.push(report);
            }
        }
    }
    let code = if reports.iter().any(|r| r.status == JobStatus::Failed) {
        2
    } else if reports.iter().any(|r| r.status == JobStatus::NoFeasible) {
        super::EXIT_NO_FEASIBLE
    } else {
        0
    };
    let text = if a.json {
        super::to_json(&reports)?
    } else {
        summary(&reports)
    };
    Ok((text, code))
}

/// Plan one job and write its result file. `Ok(None)`: interrupted (nothing written);
/// `Ok(Some(score))`: written, with the best score (`None` without a feasible grasp).
fn run_job(
    a: &BatchArgs,
    job: &Job,
    file: &Path,
    cancel: &Arc<AtomicBool>,
) -> Result<Option<Option<f64>>> {
    let sc = graspwell::io::load_scenario(&job.scenario)?;
    let task = graspwell::io::load_task(&job.task)?;
    let sources = [
        sc.path.as_path(),
        &task.path,
        &sc.hand.path,
        &sc.hand.urdf_path,
    ];
    let out = super::output::prepare("--out", file, &sources)?;
    let planner = super::plan::configured(
        &sc,
        &task,
        job.budget.or(a.budget),
        a.threads,
        job.seed.or(a.seed),
        job.top.or(a.top),
    )?;
    let result = planner.cancel_flag(cancel.clone()).run()?;
    if result.interrupted {
        return Ok(None);
    }
    let grasp = graspwell::report::best_grasp(&sc, &task.directions, &result)?;
    let file = graspwell::report::PlanOutFile::ended(&result, grasp.as_ref());
    super::output::check_finite(&file, &super::inputs(&[&sc.path, &task.path]))?;
    out.write(super::to_json(&file)?.as_bytes())?;
    Ok(Some(result.best.as_ref().map(|b| b.score)))
}

fn summary(reports: &[JobReport]) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let count = |st: JobStatus| reports.iter().filter(|r| r.status == st).count();
    let _ = writeln!(
        s,
        "{} jobs: {} done, {} without a feasible grasp, {} skipped (result there), {} failed, {} not run",
        reports.len(),
        count(JobStatus::Done),
        count(JobStatus::NoFeasible),
        count(JobStatus::Skipped),
        count(JobStatus::Failed),
        count(JobStatus::NotRun),
    );
    for r in reports {
        let what = match r.status {
            JobStatus::Done => match r.score {
                Some(v) => format!("done, best margin {v:.4}"),
                None => "done".into(),
            },
            JobStatus::NoFeasible => "no feasible grasp".into(),
            JobStatus::Skipped => "skipped".into(),
            JobStatus::Failed => format!("failed: {}", r.error.as_deref().unwrap_or("")),
            JobStatus::NotRun => "not run (interrupted)".into(),
        };
        let _ = writeln!(s, "  {}: {what}", r.name);
    }
    s
}
