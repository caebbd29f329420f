//! The `graspwell` command line: `graspwell hand`, `kinematics`, `evaluate`, `sweep`, `plan`,
//! `batch` and `optimize-squeeze`.
//!
//! The library computes; this module parses arguments (clap), calls it, and renders
//! the results for people (tables) or pipelines (`--json`, full f64 precision). Errors
//! are rendered as `error: <message>` on stderr with the exit code of
//! [`graspwell::Error::exit_code`]: 2 for bad input (clap's usage errors included), 4 for an
//! environment that refused a write (stdout closed or full, a full disk), 1 for an
//! internal failure. Nothing here panics on user input: every value is checked before
//! it reaches the kinematics, which assert their preconditions; every output path is
//! checked before the computation, and every number before it is printed (`output`).

mod batch;
mod evaluate;
mod input;
mod kinematics;
mod output;
mod plan;
mod show;
mod summary;

use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand};

use graspwell::error::{Error, Result};

/// Stability of compliant multi-fingered grasps of flexible objects: hand models and
/// their kinematics, and alpha_max, the largest disturbance a grasp withstands. Units
/// are SI (m, rad, N, N m, Pa, J).
#[derive(Debug, Parser)]
#[command(name = "graspwell", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Validate a hand and print a summary: fingers, pads, joints, limits, gains, and
    /// the joint order of q.
    Hand {
        #[command(flatten)]
        hand: HandArg,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Forward kinematics at a joint vector q: each finger's tip pose X_WT, pad centre
    /// p_W and the 3 x n_q Jacobian of the pad centre in W.
    #[command(after_help = "Examples:\n  \
        graspwell kinematics robots/paper_hand.toml --q f1_j2=0.4,f2_j3=-0.2\n  \
        graspwell kinematics hand.urdf --tips index_tip,thumb_tip@0:0:0.01 --q 0.1,0.2,0.3,0.4 --json")]
    Kinematics {
        #[command(flatten)]
        hand: HandArg,
        /// Joint values (rad or m): comma-separated in the printed joint order
        /// (`0.1,0.2,...`), or `name=value` pairs (joints not named take their
        /// mid-range value). Default: the mid-range configuration.
        #[arg(long = "q", value_name = "Q", allow_hyphen_values = true)]
        q: Option<String>,
        /// Print JSON (full f64 precision) instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// alpha_max for every direction of a scenario (rows) and object variant
    /// (columns, e.g. one per Young modulus), with the binding constraint: the
    /// paper's Table 1.
    #[command(after_help = "Example:\n  graspwell evaluate examples/paper_table1.toml")]
    Evaluate {
        /// Scenario file (.toml).
        scenario: PathBuf,
        /// Print JSON (full f64 precision, the state at each limit) instead of a table.
        #[arg(long)]
        json: bool,
        /// Closed-form linear mode (geometry frozen at the preload) instead of the
        /// continuation.
        #[arg(long)]
        linear: bool,
    },
    /// alpha_max against a parameter for every direction of a scenario, as CSV (stdout
    /// or --csv) and an SVG plot: the paper's Figure 4.
    #[command(
        after_help = "Example:\n  graspwell sweep examples/paper_fig4.toml --param young_modulus --from 1.5e10 --to 5e10 --steps 100 --plot fig4.svg"
    )]
    Sweep {
        /// Scenario file (.toml).
        scenario: PathBuf,
        /// The parameter: young_modulus (Pa), lambda (N, the squeeze) or mu_scale (a
        /// factor on every friction coefficient).
        #[arg(long)]
        param: String,
        /// First value (units of the parameter).
        #[arg(long, allow_hyphen_values = true)]
        from: f64,
        /// Last value.
        #[arg(long, allow_hyphen_values = true)]
        to: f64,
        /// Number of values, evenly spaced from --from to --to (at least 2).
        #[arg(long)]
        steps: usize,
        /// Write the CSV here (atomically) instead of to stdout.
        #[arg(long, value_name = "FILE")]
        csv: Option<PathBuf>,
        /// Write an SVG plot here.
        #[arg(long, value_name = "FILE.svg")]
        plot: Option<PathBuf>,
        /// Closed-form linear mode instead of the continuation.
        #[arg(long)]
        linear: bool,
    },
    // The help texts that name the `[search]` table are attributes, not doc comments:
    // rustdoc would read "[search]" in a doc comment as a link to an item.
    #[command(
        about = "Search contact placement, gains and squeeze for the grasp with the best worst-case margin min_j alpha_max(d_j) / s_j over a task's directions; the search space is the scenario's [search] table",
        after_help = "Example:\n  graspwell plan examples/paper_plan.toml --task examples/paper_task.toml --budget 2000 --out best.json"
    )]
    Plan {
        #[arg(help = "Scenario file (.toml) with a [search] table")]
        scenario: PathBuf,
        /// Task file (.toml): directions with required magnitudes, or a move.
        #[arg(long)]
        task: PathBuf,
        /// Candidates to evaluate (overrides search.budget).
        #[arg(long)]
        budget: Option<usize>,
        /// Worker threads (default: all cores). The result does not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Seed of the quasi-random sampling (overrides search.seed).
        #[arg(long)]
        seed: Option<u64>,
        /// Length of the ranked list of best grasps.
        #[arg(long)]
        top: Option<usize>,
        /// Write the result as JSON here, atomically, refreshed with the best so far
        /// after every batch (an interrupted run still leaves a valid file).
        #[arg(long, value_name = "FILE.json")]
        out: Option<PathBuf>,
        /// Print the result as JSON instead of a summary.
        #[arg(long)]
        json: bool,
    },
    /// Many independent plans, one result file each (`OUT/NAME.json`, the format of
    /// `plan --out`): resumable, a rerun skips every job whose result exists.
    #[command(
        after_help = "JOBS is a JSON Lines file, one job per line:\n  {\"name\": \"beam1\", \"scenario\": \"a.toml\", \"task\": \"t.toml\", \"budget\": 500, \"seed\": 1}\n(paths relative to the jobs file; name, budget, seed and top optional), or a directory\nwhere each NAME.task.toml pairs with NAME.toml.\n\nExample:\n  graspwell batch examples/batch/jobs.jsonl --out results/"
    )]
    Batch {
        /// Jobs: a JSON Lines file, or a directory of NAME.toml + NAME.task.toml pairs.
        jobs: PathBuf,
        /// Directory for the results (created if absent).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Candidates per plan, where a job does not say (overrides search.budget).
        #[arg(long)]
        budget: Option<usize>,
        /// Worker threads of each plan (default: all cores). Results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Seed, where a job does not say (overrides search.seed).
        #[arg(long)]
        seed: Option<u64>,
        /// Length of each plan's ranked list, where a job does not say.
        #[arg(long)]
        top: Option<usize>,
        /// Print the report as JSON instead of a summary.
        #[arg(long)]
        json: bool,
    },
    /// The cone programme alone (docs/model.md section 6): the internal forces that
    /// maximise the worst-case linear margin over a task, for the scenario's grasp.
    OptimizeSqueeze {
        /// Scenario file (.toml).
        scenario: PathBuf,
        /// Task file (.toml).
        #[arg(long)]
        task: PathBuf,
        /// Print JSON instead of a summary.
        #[arg(long)]
        json: bool,
    },
    /// Draw the grasp: a self-contained interactive HTML page (hand links, object,
    /// contact frames, friction cones, forces at the preload and at the limit, the
    /// binding contact, the disturbance), and optionally an SVG or PNG with three
    /// orthographic views.
    #[command(
        after_help = "Examples:\n  graspwell show examples/paper_table1.toml --out grasp.html --svg grasp.svg\n  graspwell show examples/paper_plan.toml --plan best.json --direction 1"
    )]
    Show {
        /// Scenario file (.toml).
        scenario: PathBuf,
        /// A plan's JSON (`graspwell plan --out`): show its best grasp and the task's
        /// directions instead of the scenario's own.
        #[arg(long, value_name = "FILE.json")]
        plan: Option<PathBuf>,
        /// Index of the direction whose limit state is shown (default: the smallest
        /// margin alpha_max / required).
        #[arg(long, value_name = "K")]
        direction: Option<usize>,
        /// Factor on a flexible object's deflection (default: so that it shows as about 20 mm).
        #[arg(long, value_name = "F", allow_hyphen_values = true)]
        exaggerate: Option<f64>,
        /// The HTML page to write (default grasp.html).
        #[arg(long, value_name = "FILE.html")]
        out: Option<PathBuf>,
        /// Also write the three orthographic views as SVG.
        #[arg(long, value_name = "FILE.svg")]
        svg: Option<PathBuf>,
        /// Also write them as PNG (needs rsvg-convert or ImageMagick).
        #[arg(long, value_name = "FILE.png")]
        png: Option<PathBuf>,
    },
}

/// The hand: a hand description file, or a bare URDF with `--tips`.
#[derive(Debug, Args)]
struct HandArg {
    /// Hand description file (.toml), or a bare URDF when --tips is given.
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// For a bare URDF: the fingertips, `LINK[@x:y:z],...`. Each becomes a finger named
    /// after its link, mounted on the URDF root, whose pad centre is the point
    /// (x, y, z) m fixed in LINK (default its origin).
    #[arg(long, value_name = "TIPS", allow_hyphen_values = true)]
    tips: Option<String>,
}

/// Run the command line on the process arguments and exit with its code.
fn main() {
    std::process::exit(run(std::env::args_os()));
}

/// Run the command line on `args` (the first is the program name), printing results
/// to stdout and errors to stderr; returns the exit code.
pub fn run<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version go to stdout with code 0; usage errors to stderr with 2.
            let _ = e.print();
            return e.exit_code();
        }
    };
    match execute(&cli.command) {
        Ok((out, code)) => match output::write_stdout(&out) {
            Ok(()) => code,
            Err(e) => report(&e),
        },
        Err(e) => report(&e),
    }
}

/// Exit code of a `plan` that ends without a feasible grasp: the run itself succeeded
/// (its result is printed and written), but there is no grasp to use, which a script
/// must be able to tell from a grasp found (0) and from bad input (2).
pub const EXIT_NO_FEASIBLE: i32 = 3;

fn report(e: &Error) -> i32 {
    output::note(format_args!("error: {e}"));
    e.exit_code()
}

/// Run one command; returns what goes to stdout and the exit code. Warnings go to
/// stderr as they arise.
fn execute(cmd: &Command) -> Result<(String, i32)> {
    let text = match cmd {
        Command::Hand { hand, json } => {
            let h = input::load(&hand.file, hand.tips.as_deref())?;
            output::check_finite(&summary::report(&h), &inputs(&[&h.file, &h.urdf]))?;
            summary::render(&h, *json)
        }
        Command::Kinematics { hand, q, json } => {
            let h = input::load(&hand.file, hand.tips.as_deref())?;
            let q = input::configuration(&h, q.as_deref())?;
            for w in &q.warnings {
                output::note(format_args!("warning: {w}"));
            }
            output::check_finite(&kinematics::report(&h, &q), &inputs(&[&h.file, &h.urdf]))?;
            kinematics::render(&h, &q, *json)
        }
        Command::Evaluate {
            scenario,
            json,
            linear,
        } => {
            let mut sc = graspwell::io::load_scenario(scenario)?;
            sc.linear |= *linear;
            require_directions(&sc)?;
            let table = graspwell::study::evaluate_table(&sc)?;
            evaluate::render_table(&sc, &table, *json)
        }
        Command::Sweep {
            scenario,
            param,
            from,
            to,
            steps,
            csv,
            plot,
            linear,
        } => {
            let bad = |field: &str, msg: String| {
                Error::input(graspwell::error::Source::CommandLine, field, msg)
            };
            let p = graspwell::study::SweepParam::parse(param).ok_or_else(|| {
                bad(
                    "--param",
                    format!(
                        "unknown parameter '{param}': expected young_modulus, lambda or mu_scale"
                    ),
                )
            })?;
            if !from.is_finite() || !to.is_finite() {
                return Err(bad("--from/--to", "must be finite numbers".into()));
            }
            if *steps < 2 {
                return Err(bad(
                    "--steps",
                    format!("{steps}: a sweep needs at least 2 values"),
                ));
            }
            // Each value is a preload and an alpha_max per direction: the caps bound
            // the run's time and memory (README.md, Limits).
            if *steps > MAX_SWEEP_STEPS {
                return Err(bad(
                    "--steps",
                    format!("{steps} is more than {MAX_SWEEP_STEPS} values"),
                ));
            }
            if from > to {
                return Err(bad(
                    "--from/--to",
                    format!("inverted range: --from {from} > --to {to}"),
                ));
            }
            if *from <= 0.0 {
                return Err(bad("--from", format!("{from}: {} must be > 0", p.name())));
            }
            let mut sc = graspwell::io::load_scenario(scenario)?;
            sc.linear |= *linear;
            require_directions(&sc)?;
            let n_dir = sc.directions.len();
            if steps.saturating_mul(n_dir) > MAX_SWEEP_EVALUATIONS {
                return Err(bad(
                    "--steps",
                    format!(
                        "{steps} values times the {n_dir} directions of {} is more than {MAX_SWEEP_EVALUATIONS} alpha_max evaluations: take at most {} values",
                        sc.path.display(),
                        MAX_SWEEP_EVALUATIONS / n_dir
                    ),
                ));
            }
            if p == graspwell::study::SweepParam::YoungModulus
                && !matches!(sc.object, graspwell::io::ObjectSpec::Beam { .. })
            {
                return Err(bad(
                    "--param",
                    "young_modulus applies to a beam object only".into(),
                ));
            }
            // Before the sweep, so a bad path costs nothing.
            let sources = [sc.path.as_path(), &sc.hand.path, &sc.hand.urdf_path];
            let csv = csv
                .as_ref()
                .map(|f| output::prepare("--csv", f, &sources))
                .transpose()?;
            let plot = plot
                .as_ref()
                .map(|f| output::prepare("--plot", f, &sources))
                .transpose()?;
            if let (Some(a), Some(b)) = (&csv, &plot) {
                output::distinct(a, b)?;
            }
            let values: Vec<f64> = (0..*steps)
                .map(|k| from + (to - from) * k as f64 / (*steps - 1) as f64)
                .collect();
            // Keep the CSV text and, for a plot, the values drawn and where the binding
            // constraint changes; each point's limit states are dropped as soon as its
            // row is written (after the non-finite backstop has seen them).
            let mut text = evaluate::sweep_csv_header(&sc, p);
            let mut alpha = Vec::with_capacity(if plot.is_some() { steps * n_dir } else { 0 });
            let mut bindings = evaluate::BindingChanges::default();
            let mut not_finite = None;
            let input = inputs(&[&sc.path]);
            let mut k = 0;
            graspwell::study::sweep_with(&sc, p, &values, |v, results| {
                if not_finite.is_none() {
                    let point = graspwell::study::SweepPoint {
                        value: v,
                        results: results.to_vec(),
                    };
                    if let Err(e) = output::check_finite(&point, &input) {
                        not_finite = Some(match e {
                            Error::NonFinite {
                                input,
                                field,
                                value,
                            } => Error::NonFinite {
                                input,
                                field: format!("[{k}].{field}"),
                                value,
                            },
                            other => other,
                        });
                    }
                }
                k += 1;
                evaluate::sweep_csv_row(&mut text, &sc, v, results);
                if plot.is_some() {
                    alpha.extend(results.iter().map(|r| r.alpha_max));
                    bindings.push(&sc, results);
                }
            })?;
            if let Some(e) = not_finite {
                return Err(e);
            }
            if let Some(out) = &plot {
                out.write(
                    evaluate::sweep_svg(&sc, p, &values, &alpha, &bindings, out.path())?.as_bytes(),
                )?;
                output::note(format_args!("wrote {}", out.path().display()));
            }
            match &csv {
                Some(out) => {
                    out.write(text.as_bytes())?;
                    output::note(format_args!("wrote {}", out.path().display()));
                    Ok(String::new())
                }
                None => Ok(text),
            }
        }
        Command::Plan {
            scenario,
            task,
            budget,
            threads,
            seed,
            top,
            out,
            json,
        } => {
            return plan::plan(&plan::PlanArgs {
                scenario,
                task,
                budget: *budget,
                threads: *threads,
                seed: *seed,
                top: *top,
                out: out.as_ref(),
                json: *json,
            });
        }
        Command::Batch {
            jobs,
            out,
            budget,
            threads,
            seed,
            top,
            json,
        } => {
            return batch::batch(&batch::BatchArgs {
                jobs,
                out,
                budget: *budget,
                threads: *threads,
                seed: *seed,
                top: *top,
                json: *json,
            });
        }
        Command::OptimizeSqueeze {
            scenario,
            task,
            json,
        } => plan::optimize_squeeze(scenario, task, *json),
        Command::Show {
            scenario,
            plan,
            direction,
            exaggerate,
            out,
            svg,
            png,
        } => show::show(&show::ShowArgs {
            scenario,
            plan: plan.as_ref(),
            direction: *direction,
            exaggerate: *exaggerate,
            out: out.as_ref(),
            svg: svg.as_ref(),
            png: png.as_ref(),
        }),
    }?;
    Ok((text, 0))
}

/// Most values a sweep takes (`--steps`): far more than a plot resolves, and a
/// preload each (README.md, Limits: time and memory at the cap).
pub const MAX_SWEEP_STEPS: usize = 100_000;

/// Most alpha_max evaluations a sweep makes (`--steps` times the scenario's
/// directions): each is a continuation, about 0.1 to 0.5 ms on the paper's grasp.
pub const MAX_SWEEP_EVALUATIONS: usize = 1_000_000;

/// A scenario run by `evaluate` or `sweep` needs at least one direction.
fn require_directions(sc: &graspwell::io::Scenario) -> Result<()> {
    if sc.directions.is_empty() {
        return Err(Error::input(
            graspwell::error::Source::File(sc.path.clone()),
            "direction",
            "no [[direction]] entries: give at least one force or wrench direction",
        ));
    }
    Ok(())
}

/// The input files of a run, for messages: `a.toml, b.toml`.
fn inputs(files: &[&Path]) -> String {
    let mut names: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
    // A bare URDF is both the hand and its URDF.
    names.dedup();
    names.join(", ")
}

/// Serialize a report as pretty JSON followed by a newline.
fn to_json<T: serde::Serialize>(value: &T) -> Result<String> {
    let mut s = serde_json::to_string_pretty(value)
        .map_err(|e| Error::Internal(format!("cannot serialize JSON: {e}")))?;
    s.push('\n');
    Ok(s)
}

/// A number for a table: `inf`/`-inf` spelled out, else `{}` (shortest exact form).
fn num(v: f64) -> String {
    if v == f64::INFINITY {
        "inf".into()
    } else if v == f64::NEG_INFINITY {
        "-inf".into()
    } else {
        format!("{v}")
    }
}

/// A finite value for JSON, `None` (null) for infinite or NaN ("unbounded" / "none").
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clap_definition_is_consistent() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }
}
