//! A pick-and-place loop on the library API: plan a grasp once, then, before each move,
//! check the move's disturbances against the chosen grasp and execute the move only if
//! the grasp holds (here, slowing a move down until it does).
//!
//! ```text
//! cargo run --release --example pick_and_place [BUDGET]
//! ```
//!
//! The scenario is examples/paper_plan.toml (the paper's beam grasp and its search
//! space); the planning task is examples/paper_task.toml (the six directions of the
//! paper's eq. 26, required 1 N each: the grasp with the largest worst-case alpha_max
//! in the x-z plane). Each move is a straight carry of the beam with a 1 kg payload
//! clamped at its middle (1 kg in all, at O's origin) with a peak acceleration; its directions are the d'Alembert loads m (g - a) of speeding up,
//! braking and cruising (graspwell::io::straight_move), each with its magnitude as the
//! required s_j. Units: SI; directions in W (the palm frame, z up).

use std::path::Path;
use std::time::Instant;

use graspwell::io::{load_scenario, load_task, straight_move};
use graspwell::planner::{Planner, PreparedGrasp, workspace};

/// A move: a name, a unit direction in W and a peak acceleration (m/s^2).
struct Move {
    name: &'static str,
    direction: [f64; 3],
    peak: f64,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let budget: usize = match std::env::args().nth(1) {
        Some(s) => s.parse()?,
        None => 2000,
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenario = load_scenario(&root.join("examples/paper_plan.toml"))?;
    let task = load_task(&root.join("examples/paper_task.toml"))?;

    // 1. Plan once.
    let t0 = Instant::now();
    let plan = Planner::from_scenario(&scenario, &task.directions)?
        .budget(budget)
        .seed(1)
        .run()?;
    let Some(best) = &plan.best else {
        return Err(format!(
            "no feasible grasp among {} candidates: {:?}",
            plan.counts.evaluated, plan.counts.by_reason
        )
        .into());
    };
    println!(
        "planned in {:.2} s: {} candidates ({} feasible, {} pruned, {} infeasible)",
        t0.elapsed().as_secs_f64(),
        plan.counts.evaluated,
        plan.counts.feasible,
        plan.counts.pruned,
        plan.counts.infeasible
    );
    println!(
        "grasp: lambda = {:.2} N, stored energy {:.2e} J, worst-case alpha_max {:.2} N",
        best.lambda, best.energy, best.score
    );
    for c in &best.contacts {
        println!(
            "  {} at x = {:+.4} m on the {} side",
            c.finger,
            c.x.unwrap_or(f64::NAN),
            c.side.unwrap_or("given")
        );
    }
    let gains: Vec<String> = best.gains.iter().map(|g| format!("{:.0}", g.kp)).collect();
    println!("  gains (N m/rad): {}", gains.join(" "));

    // 2. Place and preload the chosen grasp once; check each move before executing it.
    let grasp = PreparedGrasp::new(&scenario, &best.design)?;
    let mut ws = workspace(&scenario)?;
    let mass = 1.0; // kg
    let g = [0.0, 0.0, -9.81]; // m/s^2 in W
    let moves = [
        Move {
            name: "lift",
            direction: [0.0, 0.0, 1.0],
            peak: 5.0,
        },
        Move {
            name: "carry along the beam",
            direction: [1.0, 0.0, 0.0],
            peak: 20.0,
        },
        Move {
            name: "swing sideways",
            direction: [0.0, 1.0, 0.0],
            peak: 60.0,
        },
        Move {
            name: "lower",
            direction: [0.0, 0.0, -1.0],
            peak: 5.0,
        },
    ];
    for m in &moves {
        let mut peak = m.peak;
        loop {
            let directions = straight_move(mass, g, m.direction, peak)?;
            let check = grasp.check(&directions, &mut ws)?;
            let worst = check
                .directions
                .iter()
                .min_by(|a, b| a.margin.total_cmp(&b.margin))
                .expect("a move has directions");
            if check.holds {
                println!(
                    "{:<22} peak {:>6.1} m/s^2: holds (margin {:.2}, worst '{}': alpha_max {:.2} N for {:.2} N, {}) -> execute",
                    m.name,
                    peak,
                    check.score,
                    worst.name,
                    worst.alpha_max,
                    worst.required,
                    worst.limit
                );
                break;
            }
            println!(
                "{:<22} peak {:>6.1} m/s^2: would fail (margin {:.2}: '{}' needs {:.2} N, the grasp gives {:.2} N, {}) -> slow down",
                m.name, peak, check.score, worst.name, worst.required, worst.alpha_max, worst.limit
            );
            peak *= 0.5;
            if peak < 0.1 {
                println!("{:<22} cannot be made safe: skipped", m.name);
                break;
            }
        }
    }
    Ok(())
}
