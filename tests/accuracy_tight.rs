//! The accuracy of alpha_max at the default settings against a tight reference, on
//! every benchmark set of `benches/steps.rs` (issue 15 item 2): the reference is the
//! same continuation at step tolerance 1e-8 and bracket 1e-10 (`Settings`), and the
//! worst relative error of the default result over a fixed subset of the benchmark's
//! directions must be <= 5e-7.
//!
//! That the reference is itself converged is checked, not assumed: at step tolerance
//! 1e-10 (the tightest allowed, same bracket) the results differ from the reference by
//! far less than the 5e-7 asserted, and the error against that 1e-10 run falls as the
//! tolerance shrinks (1e-6 -> 1e-7, the default -> 1e-9), on a smaller subset.
//!
//! The Allegro, LEAP and Franka sets need `../shared/robots` (skipped with a message).

#[path = "support/step_sets.rs"]
mod step_sets;

use graspwell::analysis::{AlphaMax, Direction, Settings};
use step_sets::{StepSet, bench_directions, run, sets, taylor_radius};

/// Relative difference of two alpha_max (0 when both are 0: an uncontrollable
/// direction or a preload at a limit).
fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

fn tight(set: &StepSet, step_tolerance: f64) -> Settings {
    Settings {
        step_tolerance,
        alpha_tolerance: 1e-10,
        ..set.scenario.settings
    }
}

/// Every `k`-th direction of the benchmark (forces and moments alike).
fn subset(k: usize) -> Vec<Direction> {
    bench_directions().into_iter().step_by(k).collect()
}

/// The worst relative difference of `a` to `b`, and at which direction.
fn worst(a: &[AlphaMax], b: &[AlphaMax]) -> (f64, usize) {
    a.iter()
        .zip(b)
        .enumerate()
        .map(|(k, (x, y))| (rel(x.alpha_max, y.alpha_max), k))
        .fold((0.0, 0), |m, e| if e.0 > m.0 { e } else { m })
}

#[test]
fn default_settings_are_within_5e_minus_7_of_a_tight_reference_on_every_set() {
    let dirs = subset(4);
    let mut bad = Vec::new();
    for set in sets() {
        let d = run(&set, &dirs, None);
        let r = run(&set, &dirs, Some(&tight(&set, 1e-8)));
        let (w, k) = worst(&d, &r);
        let (steps_d, steps_r): (usize, usize) = (
            d.iter().map(|a| a.steps).sum(),
            r.iter().map(|a| a.steps).sum(),
        );
        println!(
            "{}: {} directions, worst relative error {w:.3e} (direction {k}: {} vs reference {}), steps {steps_d} vs reference {steps_r}",
            set.name,
            dirs.len(),
            d[k].alpha_max,
            r[k].alpha_max
        );
        if w.is_nan() || w > 5e-7 {
            bad.push(format!(
                "{}: worst relative error {w:.3e} > 5e-7 at direction {:?} ({} vs {})",
                set.name, dirs[k], d[k].alpha_max, r[k].alpha_max
            ));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn the_tight_reference_is_converged() {
    let dirs = subset(16);
    let mut bad = Vec::new();
    for set in sets() {
        let r = run(&set, &dirs, Some(&tight(&set, 1e-8)));
        let r10 = run(&set, &dirs, Some(&tight(&set, 1e-10)));
        let e_ref = worst(&r10, &r).0;
        // The convergence below is judged against the tightest run, not the reference:
        // the reference's own error (e_ref, up to 1e-8) would otherwise hide whether
        // the default and 1e-9 improve on it.
        let e7 = worst(&run(&set, &dirs, Some(&tight(&set, 1e-7))), &r10).0;
        let e6 = worst(&run(&set, &dirs, Some(&tight(&set, 1e-6))), &r10).0;
        let e9 = worst(&run(&set, &dirs, Some(&tight(&set, 1e-9))), &r10).0;
        println!(
            "{}: error against step tolerance 1e-10 at 1e-6 {e6:.3e}, 1e-7 {e7:.3e}, 1e-9 {e9:.3e}; the reference (1e-8) {e_ref:.3e}",
            set.name
        );
        // The reference is a hundred times looser than 1e-10: if the two are within
        // 5e-8, the reference's own error is far below the 5e-7 asserted above.
        if e_ref.is_nan() || e_ref > 5e-8 {
            bad.push(format!(
                "{}: step tolerance 1e-10 differs from 1e-8 by {e_ref:.3e} > 5e-8",
                set.name
            ));
        }
        // The error falls as the tolerance shrinks from ten times the default (up to
        // the 1e-10 bracket and round-off, hence the floor). Looser than that it need
        // not: at 1e-5 the steps are long enough that a path may take a different
        // sequence of them (measured: 6.8e-7 at 1e-5 against 1.8e-6 at 1e-6 on one
        // Allegro direction).
        let floor = 1e-9;
        if e6.is_nan() || e7 > e6.max(floor) || e9 > e7.max(floor) {
            bad.push(format!(
                "{}: the error does not fall with the tolerance: {e6:.3e}, {e7:.3e}, {e9:.3e}",
                set.name
            ));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// The radius estimate of `benches/steps.rs`' second table (README "Steps on real
/// hands"), on closed forms sampled like a path there (12 intervals over [0, 1]): a
/// pole 1 / (r - alpha), a fold's square-root branch point (r - alpha)^(1/2), and a
/// complex pole at distance r, 60 degrees off the real axis. Each reads within 0.8
/// below and 1.4 above the singularity's distance r from the start (the coefficients
/// are largest on the grid's far end, nearer the singularity; a branch point's
/// coefficient ratios approach rho from above), and a line reads as linear.
#[test]
fn the_taylor_radius_estimate_finds_closed_form_singularities() {
    let sample = |f: &dyn Fn(f64) -> f64| -> Vec<Vec<f64>> {
        (0..=12).map(|i| vec![f(i as f64 / 12.0), 0.5]).collect()
    };
    for r in [1.5, 2.0, 3.0, 5.0] {
        let pole = sample(&|x| 1.0 / (r - x));
        let branch = sample(&|x| (r - x).sqrt());
        let (re, im) = (0.5 * r, 0.75f64.sqrt() * r);
        let complex = sample(&|x| (re - x) / ((re - x).powi(2) + im * im));
        for (name, g) in [
            ("pole", pole),
            ("branch point", branch),
            ("complex pole", complex),
        ] {
            let rho = taylor_radius(&g, 1.0 / 12.0, 1.0);
            assert!(
                rho > r - 0.8 && rho < r + 1.4,
                "{name} at {r}: radius read {rho}"
            );
        }
    }
    let line = sample(&|x| 2.0 + 3.0 * x);
    assert_eq!(taylor_radius(&line, 1.0 / 12.0, 1.0), f64::INFINITY);
}

/// Two planner candidates whose friction crossing falls at 0.88 of a step taken at
/// 0.74 to 0.83 of its error budget, where the step's dense output is not accurate
/// enough (found by the candidate audit of `cargo bench --bench steps`): design 13 of
/// examples/bottle_plan.toml along -z and design 60 of examples/allegro_sphere.toml
/// along +y (the first global designs of each, seed 1; directions of
/// examples/shape_task.toml). alpha_max at the default settings was 8.4e-7 and 7.4e-7
/// from the tight reference; such a step is now retaken to just past the crossing
/// (docs/model.md 5.2). Checked: within 5e-7 of the reference, at step tolerance 1e-10
/// and bracket 1e-10, as the benchmark sets are.
#[test]
fn a_crossing_late_in_a_step_at_its_error_budget_is_within_5e_minus_7() {
    use graspwell::analysis::{Workspace, alpha_max};
    use graspwell::io::{load_scenario, load_task};
    use graspwell::planner::{PreparedGrasp, SearchSpace};
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    for (plan, k, name, shared) in [
        ("bottle_plan.toml", 13, "-z", false),
        ("allegro_sphere.toml", 60, "+y", true),
    ] {
        if shared && !step_sets::shared_robots() {
            eprintln!("{plan}: skipped, ../shared/robots is absent");
            continue;
        }
        let sc = load_scenario(&root.join(plan)).unwrap_or_else(|e| panic!("{e}"));
        let task = load_task(&root.join("shape_task.toml")).unwrap_or_else(|e| panic!("{e}"));
        let designs = SearchSpace::from_scenario(&sc)
            .and_then(|sp| sp.global_designs(&sc, 1, k + 1))
            .unwrap_or_else(|e| panic!("{e}"));
        let p = PreparedGrasp::new(&sc, &designs[k]).unwrap_or_else(|e| panic!("{e}"));
        let d = &task
            .directions
            .iter()
            .find(|t| t.name == name)
            .unwrap()
            .direction;
        let mut ws = Workspace::new(&p.grasp);
        let reference = Settings {
            step_tolerance: 1e-10,
            alpha_tolerance: 1e-10,
            ..sc.settings
        };
        let b = alpha_max(&p.grasp, &p.preloaded, d, &reference, &mut ws).unwrap();
        let a = alpha_max(&p.grasp, &p.preloaded, d, &sc.settings, &mut ws).unwrap();
        let e = rel(a.alpha_max, b.alpha_max);
        println!(
            "{plan} design {k} {name}: {} vs {} ({e:.2e})",
            a.alpha_max, b.alpha_max
        );
        assert!(
            b.alpha_max > 1.0 && e <= 5e-7,
            "{plan} design {k} {name}: {e:e}"
        );
    }
}
