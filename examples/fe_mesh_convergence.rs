//! Mesh convergence of the FE rod (docs/model.md section 11.2, "Mesh"): alpha_max of
//! the Table 1 grasp on the FE rod (examples/paper_table1_fe.toml, E = 15 GPa) against
//! the element count, and, beside it, what the nodes at the contacts buy: the
//! compliance of the same contact points on a uniform mesh without them (loads between
//! nodes, consistent loads), relative to the finest mesh.
//!
//! Run: `cargo run --release --example fe_mesh_convergence` (prints a Markdown table;
//! validation/results.md holds its output).

use std::path::Path;

use graspwell::analysis::{Settings, Workspace, alpha_max, preload};
use graspwell::io::{load_scenario, parse_scenario};
use graspwell::object::fe_rod::{FeRod, RodMaterial, SectionShape, relative_change};
use nalgebra::Vector3;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/paper_table1_fe.toml");
    let text = std::fs::read_to_string(&path)?;
    let base = load_scenario(&path)?;
    let e = 15e9;
    let dirs: Vec<usize> = (0..base.directions.len().min(3)).collect();
    let counts = [2usize, 4, 8, 16, 32, 64, 128, 256, 512];
    let points: Vec<Vector3<f64>> = base.x0_oc.iter().map(|x| x.translation.vector).collect();
    let unrefined = |n: usize| -> Result<_, Box<dyn std::error::Error>> {
        let rod = FeRod::new(
            0.3,
            SectionShape::Circle { d: 0.01 },
            RodMaterial::from_poisson(e, 0.3)?,
            n,
        )?;
        Ok(rod.point_compliance(&points).0)
    };
    // The contacts at x = +-0.1 m are nodes of no uniform mesh of 0.3 m with 2^k
    // elements; 3 * 2^k elements would place them, so 999 is the finest reference.
    let reference = unrefined(999)?;
    let mut rows = Vec::new();
    for &n in &counts {
        let sc = parse_scenario(
            &text.replacen("elements = 16", &format!("elements = {n}"), 1),
            &path.with_file_name("mesh.toml"),
        )?;
        let s = Settings {
            alpha_tolerance: 1e-10,
            step_tolerance: 1e-8,
            ..sc.settings
        };
        let g = sc.grasp(Some(e))?;
        let pre = preload(&g, &sc.squeeze, &sc.q_start, &s)?;
        let mut ws = Workspace::new(&g);
        let mut a = Vec::new();
        for &d in &dirs {
            a.push(alpha_max(&g, &pre, &sc.directions[d].direction, &s, &mut ws)?.alpha_max);
        }
        rows.push((n, a, relative_change(&unrefined(n)?, &reference)));
    }
    let last = rows.last().expect("rows").1.clone();
    print!("| elements |");
    for &d in &dirs {
        print!(
            " alpha_max {} (N) | change vs 512 |",
            base.directions[d].name
        );
    }
    println!(" C_O without contact nodes, change vs 999 elements |");
    print!("| --- |");
    for _ in &dirs {
        print!(" --- | --- |");
    }
    println!(" --- |");
    for (n, a, c) in &rows {
        print!("| {n} |");
        for (v, l) in a.iter().zip(&last) {
            print!(" {v:.10} | {:.1e} |", (v - l).abs() / l);
        }
        println!(" {c:.2e} |");
    }
    Ok(())
}
