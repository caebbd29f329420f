//! `graspwell plan` (the parallel grasp search) and `graspwell optimize-squeeze` (the
//! cone programme of docs/model.md section 6 alone).

use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use graspwell::error::{Error, Result, Source};
use graspwell::planner::{PlanResult, Planner};
use graspwell::report::{GraspReport, PlanOutFile, PlanReport, best_grasp};

/// Command-line options of `plan`.
pub struct PlanArgs<'a> {
    pub scenario: &'a Path,
    pub task: &'a Path,
    pub budget: Option<usize>,
    pub threads: Option<usize>,
    pub seed: Option<u64>,
    pub top: Option<usize>,
    pub out: Option<&'a PathBuf>,
    pub json: bool,
}

/// Run the planner; returns the text for stdout and the exit code: 0 with a grasp,
/// [`super::EXIT_NO_FEASIBLE`] without one.
pub fn plan(a: &PlanArgs) -> Result<(String, i32)> {
    check_options(a.budget, a.threads, a.top)?;
    // Declared before the planner, whose progress callback borrows them.
    let bar = std::io::stderr().is_terminal().then(|| {
        let b = indicatif::ProgressBar::new(0);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} candidates, {elapsed} ({eta} left) {msg}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let sc = graspwell::io::load_scenario(a.scenario)?;
    let task = graspwell::io::load_task(a.task)?;
    // Before the search, so a bad path costs nothing.
    let sources = [
        sc.path.as_path(),
        &task.path,
        &sc.hand.path,
        &sc.hand.urdf_path,
    ];
    let out = a
        .out
        .map(|f| super::output::prepare("--out", f, &sources))
        .transpose()?;
    let input = super::inputs(&[&sc.path, &task.path]);
    let mut planner = configured(&sc, &task, a.budget, a.threads, a.seed, a.top)?;
    // Ctrl-C, SIGTERM (what `timeout` and `kill` send) and SIGHUP (the terminal closed)
    // stop the search after the current batch; the result is the best so far.
    let cancel = Arc::new(AtomicBool::new(false));
    {
        let flag = cancel.clone();
        // Fails only if a handler is already installed (a second plan in one process).
        let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
    }
    let bar_ref = bar.as_ref();
    let out_ref = out.as_ref();
    let input_ref = input.as_str();
    // A snapshot that cannot be written (a disk full meanwhile) must not cost the
    // search: say so once and go on; the final write reports the failure.
    let mut warned = false;
    planner = planner
        .cancel_flag(cancel.clone())
        .on_progress(move |done, total, best| {
            if let Some(b) = bar_ref {
                b.set_length(total as u64);
                b.set_position(done as u64);
                if let Some(c) = best {
                    b.set_message(format!("best margin {:.4}", c.score));
                }
            }
            if let Some(o) = out_ref {
                let file = PlanOutFile::running(done, total, best);
                let written = super::output::check_finite(&file, input_ref)
                    .and_then(|()| super::to_json(&file))
                    .and_then(|t| o.write(t.as_bytes()));
                if let Err(e) = written {
                    if !warned {
                        warned = true;
                        super::output::note(format_args!(
                            "warning: the best so far is not saved: {e}"
                        ));
                    }
                }
            }
        });
    let result = planner.run()?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    // The best grasp, executable: placed and preloaded once more (deterministic, so
    // the planner's own preload).
    let grasp = best_grasp(&sc, &task.directions, &result)?;
    let report = PlanReport::new(&result, grasp.as_ref());
    super::output::check_finite(&report, &input)?;
    let render = || -> Result<String> {
        if a.json {
            super::to_json(&report)
        } else {
            Ok(summary(&sc, &result, grasp.as_ref()))
        }
    };
    if let Some(o) = &out {
        let file = PlanOutFile::ended(&result, grasp.as_ref());
        if let Err(e) = o.write(super::to_json(&file)?.as_bytes()) {
            // The search is done: print its result before reporting that it could not
            // be saved, so it is not lost.
            let text = render()?;
            super::output::write_stdout(&text)?;
            return Err(e);
        }
        super::output::note(format_args!("wrote {}", o.path().display()));
    }
    let code = if result.best.is_some() {
        0
    } else {
        super::EXIT_NO_FEASIBLE
    };
    Ok((render()?, code))
}

/// The command line's overrides of the search, checked (each names its option).
pub(super) fn check_options(
    budget: Option<usize>,
    threads: Option<usize>,
    top: Option<usize>,
) -> Result<()> {
    let cl = |field: &str, msg: String| Error::input(Source::CommandLine, field, msg);
    if budget == Some(0) {
        return Err(cl("--budget", "must be at least 1 candidate".into()));
    }
    if threads == Some(0) {
        return Err(cl("--threads", "must be at least 1".into()));
    }
    if let Some(t) = threads.filter(|&t| t > graspwell::planner::MAX_THREADS) {
        return Err(cl(
            "--threads",
            format!(
                "{t} is more than {} (the result does not depend on the thread count)",
                graspwell::planner::MAX_THREADS
            ),
        ));
    }
    if top == Some(0) {
        return Err(cl("--top", "must be at least 1".into()));
    }
    Ok(())
}

/// The planner of a scenario and task with the command line's overrides (budget,
/// threads, seed, top); the task's directions are checked against the scenario first.
pub(super) fn configured<'s>(
    sc: &'s graspwell::io::Scenario,
    task: &graspwell::io::Task,
    budget: Option<usize>,
    threads: Option<usize>,
    seed: Option<u64>,
    top: Option<usize>,
) -> Result<Planner<'s>> {
    graspwell::io::check_task(sc, task)?;
    let mut planner = Planner::from_scenario(sc, &task.directions)?;
    if let Some(b) = budget {
        planner = planner.budget(b);
    }
    if let Some(t) = threads {
        planner = planner.threads(t);
    }
    if let Some(s) = seed {
        planner = planner.seed(s);
    }
    if let Some(k) = top {
        planner = planner.top(k);
    }
    Ok(planner)
}

/// The summary table of a plan, for people, and its best grasp's executable report.
fn summary(sc: &graspwell::io::Scenario, r: &PlanResult, grasp: Option<&GraspReport>) -> String {
    let mut s = String::new();
    let c = &r.counts;
    let b = &c.by_reason;
    let reasons: Vec<String> = [
        ("unreachable", b.unreachable),
        ("singular", b.singular),
        ("energy", b.energy),
        ("layout", b.layout),
        ("no squeeze", b.no_squeeze),
        ("unstable", b.unstable),
        ("collision", b.collision),
        ("other", b.other),
    ]
    .iter()
    .filter(|(_, k)| *k > 0)
    .map(|(what, k)| format!("{what} {k}"))
    .collect();
    let _ = writeln!(
        s,
        "{}: {} candidates evaluated (seed {}){}: {} feasible, {} pruned (dominated, stopped early), {} infeasible{}; {} alpha_max evaluations",
        sc.path.display(),
        c.evaluated,
        r.seed,
        if r.interrupted { ", interrupted" } else { "" },
        c.feasible,
        c.pruned,
        c.infeasible,
        if reasons.is_empty() {
            String::new()
        } else {
            format!(" ({})", reasons.join(", "))
        },
        c.alpha_max_evaluations
    );
    let Some(best) = &r.best else {
        match &r.no_feasible {
            Some(why) => {
                let _ = writeln!(s, "no feasible grasp found: {}", why.message);
            }
            None => {
                let _ = writeln!(s, "no feasible grasp found");
            }
        }
        return s;
    };
    let _ = writeln!(
        s,
        "best grasp: worst-case margin {:.4} (min over directions of alpha_max / required), squeeze lambda = {:.3} N, stored energy {:.3e} J",
        best.score, best.lambda, best.energy
    );
    if let Some(p) = &best.object_pose {
        let (t, q) = (p.position, p.quaternion_wxyz);
        let _ = writeln!(
            s,
            "object pose X_WO: p_WO = ({:.5}, {:.5}, {:.5}) m, R_WO quaternion (w, x, y, z) = ({:.6}, {:.6}, {:.6}, {:.6})",
            t[0], t[1], t[2], q[0], q[1], q[2], q[3]
        );
    }
    let _ = writeln!(s, "contacts:");
    for ct in &best.contacts {
        match (ct.x, ct.side) {
            (Some(x), Some(side)) => {
                let _ = writeln!(s, "  {:8} x = {x:+.4} m, side {side}", ct.finger);
            }
            _ => {
                let p = ct.p_oc;
                let _ = writeln!(
                    s,
                    "  {:8} p_OC = ({:.4}, {:.4}, {:.4}) m",
                    ct.finger, p[0], p[1], p[2]
                );
            }
        }
    }
    let _ = writeln!(s, "gains (N m/rad):");
    for g in &best.gains {
        let _ = writeln!(s, "  {:12} {:10.3}  (x{:.3})", g.joint, g.kp, g.scale);
    }
    let w = name_width(best.directions.iter().map(|d| d.name.as_str()));
    let _ = writeln!(
        s,
        "{:w$} {:>12} {:>12} {:>12}  binding",
        "direction", "alpha_max", "required", "margin"
    );
    for d in &best.directions {
        let _ = writeln!(
            s,
            "{:w$} {:>12} {:>12} {:>12}  {}",
            d.name,
            cell4(d.alpha_max),
            cell4(d.required),
            cell4(d.margin),
            d.limit
        );
    }
    if let Some(g) = grasp {
        s.push_str(&super::evaluate::grasp_text(g, "the best grasp"));
    }
    s
}

/// Width of a table's name column: its longest name, at least the header's.
fn name_width<'a>(names: impl Iterator<Item = &'a str>) -> usize {
    names
        .map(|n| n.chars().count())
        .fold("direction".len(), usize::max)
}

/// A table entry: four decimals, or four significant digits in exponent form where
/// decimals would hide the value or overflow the column (a task derived from a heavy
/// object's move requires 1e3 N and more).
fn cell4(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e6).contains(&a) {
        format!("{v:.4e}")
    } else {
        format!("{v:.4}")
    }
}

/// `optimize-squeeze`: the cone programme for the scenario's own grasp and a task.
pub fn optimize_squeeze(scenario: &Path, task: &Path, json: bool) -> Result<String> {
    let sc = graspwell::io::load_scenario(scenario)?;
    let task = graspwell::io::load_task(task)?;
    let r = graspwell::study::optimize_squeeze(&sc, &task)?;
    super::output::check_finite(&r, &super::inputs(&[&sc.path, &task.path]))?;
    if json {
        return super::to_json(&graspwell::report::Versioned::new("optimize_squeeze", &r));
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: optimal internal forces (linear mode at the preloaded geometry, docs/model.md section 6): {:?}",
        sc.path.display(),
        r.status
    );
    if !r.status.has_solution() {
        return Ok(s);
    }
    let _ = writeln!(
        s,
        "worst-case margin t = {:.4}, lambda = {:.4} N, object energy {:.3e} J",
        r.margin, r.lambda, r.energy
    );
    let layout = graspwell::contact::ContactLayout::of_fingers(&sc.hand.model, &sc.fingers);
    for i in 0..layout.n() {
        let f = &r.f_int[layout.range(i)];
        let finger = &sc.hand.model.fingers[sc.fingers[i]].name;
        let _ = writeln!(
            s,
            "  f_int at contact {i} ({finger}): ({:.4}, {:.4}, {:.4}) N",
            f[0], f[1], f[2]
        );
    }
    // alpha_linear: the closed-form alpha_max with this squeeze (the programme's own
    // alpha_j only has to exceed t s_j where it does not bind).
    let w = name_width(task.directions.iter().map(|d| d.name.as_str()));
    let _ = writeln!(
        s,
        "{:w$} {:>12} {:>12}  binding",
        "direction", "alpha_max", "required"
    );
    for ((d, a), b) in task.directions.iter().zip(&r.alpha_linear).zip(&r.binding) {
        let what = graspwell::analysis::label(b, &sc.hand.model, &sc.fingers);
        let _ = writeln!(
            s,
            "{:w$} {:>12} {:>12}  {what}",
            d.name,
            cell4(*a),
            cell4(d.required)
        );
    }
    Ok(s)
}
