//! The benchmark sets of issue 15 (steps and evaluations per alpha_max), shared by
//! `benches/steps.rs` and `tests/accuracy_tight.rs`: one preloaded grasp per scenario of
//! real work, and a fixed, deterministic set of directions (a Fibonacci sphere of unit
//! forces, N, and one of moments, N m, of [`MOMENT_ARM`] per unit alpha).
//!
//! The public hands (Allegro, LEAP, the Franka hand's soft pads) need `../shared/robots`
//! beside the checkout; without it their sets are skipped, with a message.

// Each user compiles this module and uses only part of it.
#![allow(dead_code)]

use std::path::PathBuf;

use graspwell::analysis::{
    AlphaMax, Direction, Preloaded, Settings, Workspace, alpha_max, preload,
};
use graspwell::io::{Scenario, load_scenario};

#[path = "hand_scenarios.rs"]
mod hand_scenarios;

/// Moment per unit alpha of a moment direction (N m per unit alpha): a force of 1 N at
/// 20 mm, the size of the grasps' contact spans.
pub const MOMENT_ARM: f64 = 0.02;

/// One benchmark set: a scenario and the Young's modulus of its variant (Pa; `None`:
/// the scenario's first).
pub struct StepSet {
    /// Short name for tables.
    pub name: &'static str,
    /// The scenario (its grasp borrows it).
    pub scenario: Scenario,
    /// Young's modulus of the variant used (Pa).
    pub young_modulus: Option<f64>,
}

fn root() -> PathBuf {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    if manifest.ends_with("cli") {
        manifest.parent().expect("cli/ has a parent").to_path_buf()
    } else {
        manifest
    }
}

/// Whether the public hands' URDFs (`../shared/robots`) are present.
pub fn shared_robots() -> bool {
    root().join("../shared/robots").is_dir()
}

fn example(name: &str) -> Scenario {
    let p = root().join("examples").join(name);
    load_scenario(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The benchmark sets, in table order: the paper hand on the paper beam (15 GPa), the
/// FE rod (15 GPa), the bundled 16-joint four-finger hand on a box and on the bottle
/// mesh, and with `../shared/robots`: Allegro and LEAP on a sphere, Allegro and LEAP on
/// the rigid objects of `cli/tests/hands.rs`, the two-finger Franka hand with soft pads.
pub fn sets() -> Vec<StepSet> {
    let mut v = vec![
        StepSet {
            name: "paper hand, beam",
            scenario: example("paper_table1.toml"),
            young_modulus: Some(15.0e9),
        },
        StepSet {
            name: "paper hand, FE rod",
            scenario: example("paper_table1_fe.toml"),
            young_modulus: Some(15.0e9),
        },
        StepSet {
            name: "four-finger, box",
            scenario: example("box_plan.toml"),
            young_modulus: None,
        },
        StepSet {
            name: "four-finger, bottle mesh",
            scenario: example("bottle_plan.toml"),
            young_modulus: None,
        },
    ];
    if !shared_robots() {
        eprintln!(
            "step sets: ../shared/robots is absent: the Allegro, LEAP and Franka sets are skipped"
        );
        return v;
    }
    v.push(StepSet {
        name: "Allegro, sphere",
        scenario: example("allegro_sphere.toml"),
        young_modulus: None,
    });
    v.push(StepSet {
        name: "LEAP, sphere",
        scenario: example("leap_sphere.toml"),
        young_modulus: None,
    });
    for (name, file) in [
        ("Allegro, hands.rs", "allegro_right.toml"),
        ("LEAP, hands.rs", "leap_right.toml"),
    ] {
        let case = hand_scenarios::CASES
            .iter()
            .find(|c| c.file == file)
            .expect("a hand case");
        v.push(StepSet {
            name,
            scenario: hand_scenarios::scenario(case),
            young_modulus: None,
        });
    }
    v.push(StepSet {
        name: "Franka, soft pads",
        scenario: example("franka_soft.toml"),
        young_modulus: None,
    });
    v
}

/// `n` points of a Fibonacci sphere (unit vectors), deterministic.
pub fn fibonacci(n: usize) -> Vec<[f64; 3]> {
    let golden = std::f64::consts::PI * (3.0 - 5.0f64.sqrt());
    (0..n)
        .map(|k| {
            let z = 1.0 - (2.0 * k as f64 + 1.0) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let t = golden * k as f64;
            [r * t.cos(), r * t.sin(), z]
        })
        .collect()
}

/// The fixed directions: `n_force` unit forces, then `n_moment` moments of
/// [`MOMENT_ARM`] (both Fibonacci spheres).
pub fn directions(n_force: usize, n_moment: usize) -> Vec<Direction> {
    let mut d: Vec<Direction> = fibonacci(n_force)
        .into_iter()
        .map(Direction::force)
        .collect();
    d.extend(fibonacci(n_moment).into_iter().map(|m| {
        Direction::wrench([
            0.0,
            0.0,
            0.0,
            MOMENT_ARM * m[0],
            MOMENT_ARM * m[1],
            MOMENT_ARM * m[2],
        ])
    }));
    d
}

/// The benchmark's directions: 100 forces and 28 moments.
pub fn bench_directions() -> Vec<Direction> {
    directions(100, 28)
}

/// alpha_max along every direction of `dirs` on set `set` with `settings` (the
/// scenario's own when `None`), each path from the same preload.
pub fn run(set: &StepSet, dirs: &[Direction], settings: Option<&Settings>) -> Vec<AlphaMax> {
    let sc = &set.scenario;
    let grasp = sc
        .grasp(set.young_modulus)
        .unwrap_or_else(|e| panic!("{}: {e}", set.name));
    let pre: Preloaded = preload(&grasp, &sc.squeeze, &sc.q_start, &sc.settings)
        .unwrap_or_else(|e| panic!("{}: preload: {e}", set.name));
    let s = settings.copied().unwrap_or(sc.settings);
    let mut ws = Workspace::new(&grasp);
    dirs.iter()
        .map(|d| {
            alpha_max(&grasp, &pre, d, &s, &mut ws)
                .unwrap_or_else(|e| panic!("{}: {d:?}: {e}", set.name))
        })
        .collect()
}

/// Median and largest of `v` (0 when empty).
pub fn median_max(v: &mut [usize]) -> (f64, usize) {
    if v.is_empty() {
        return (0.0, 0);
    }
    v.sort_unstable();
    let n = v.len();
    let med = if n % 2 == 1 {
        v[n / 2] as f64
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2]) as f64
    };
    (med, v[n - 1])
}

/// Steps and evaluations per alpha_max over the paths that were integrated (a
/// direction the grasp cannot resist, or a preload already at a limit, is decided on
/// its one evaluation; a path may cross its constraint within its first step, and so
/// count no accepted step):
/// (paths, median steps, worst steps, median evaluations, worst evaluations).
pub fn step_stats(r: &[AlphaMax]) -> (usize, f64, usize, f64, usize) {
    let integrated = |a: &&AlphaMax| a.evaluations > 1;
    let mut s: Vec<usize> = r.iter().filter(integrated).map(|a| a.steps).collect();
    let mut e: Vec<usize> = r.iter().filter(integrated).map(|a| a.evaluations).collect();
    let n = s.len();
    let (sm, sw) = median_max(&mut s);
    let (em, ew) = median_max(&mut e);
    (n, sm, sw, em, ew)
}

/// A third-order Taylor coefficient (relative to the scale, per unit alpha cubed)
/// below which a path counts as linear: its differences are round-off, with no radius
/// to read.
pub const LINEAR: f64 = 1e-12;

/// The radius of convergence, in alpha, of the Taylor series of a path sampled at
/// equal intervals `h` (`grid[i]`: every component at alpha = i h, at least 7
/// samples): with a_n = max over windows and components of |n-th difference| / h^n /
/// n! / `scale`, the geometric mean of a_n / a_(n+1) over n = 3..5, i.e.
/// (a_3 / a_6)^(1/3); infinite when a_3 < [`LINEAR`]. The coefficients are largest on
/// the part of the grid nearest the singularity, so this is roughly its distance from
/// there.
pub fn taylor_radius(grid: &[Vec<f64>], h: f64, scale: f64) -> f64 {
    let a: Vec<f64> = (3..=6usize)
        .map(|n| {
            // Coefficients of the n-th forward difference, (-1)^(n-j) C(n, j).
            let mut coef = vec![1.0f64];
            for _ in 0..n {
                let mut next = vec![0.0; coef.len() + 1];
                for (j, c) in coef.iter().enumerate() {
                    next[j] -= c;
                    next[j + 1] += c;
                }
                coef = next;
            }
            let factorial: f64 = (1..=n).map(|k| k as f64).product();
            let mut m: f64 = 0.0;
            for window in grid.windows(n + 1) {
                for c in 0..window[0].len() {
                    let d: f64 = coef.iter().zip(window).map(|(w, y)| w * y[c]).sum();
                    m = m.max(d.abs());
                }
            }
            m / h.powi(n as i32) / factorial / scale
        })
        .collect();
    if a[0] < LINEAR {
        f64::INFINITY
    } else {
        (a[0] / a[3]).powf(1.0 / 3.0)
    }
}
