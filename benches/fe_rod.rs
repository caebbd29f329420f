//! The FE rod (docs/model.md section 11.1) against the paper's beam model on the paper
//! case (examples/paper_table1_fe.toml vs examples/paper_table1.toml, 15 GPa): building
//! the object model (assembly, factorisation, compliance at the contacts), the preload
//! and one alpha_max along (-s, 0, -s) to a 1e-6 relative tolerance; and the Figure 4
//! sweep (examples/paper_fig4.toml, `graspwell sweep --param young_modulus --from 1.5e10
//! --to 5e10 --steps 100`, here 20 steps) with the paper's model and with the FE rod
//! (the same file with `model = "fe"`). Issue 11 asks for the FE rod at most 2x the
//! paper model's in each.
//!
//! Run on one core: `taskset -c 0 cargo bench --bench fe_rod`.

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use graspwell::analysis::{Workspace, alpha_max, preload};
use graspwell::io::{load_scenario, parse_scenario};
use graspwell::study::{SweepParam, sweep_with};

fn fe_rod(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut g = c.benchmark_group("fe_rod");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    for (name, file) in [
        ("paper", "examples/paper_table1.toml"),
        ("fe", "examples/paper_table1_fe.toml"),
    ] {
        let sc = load_scenario(&root.join(file)).unwrap_or_else(|e| panic!("{e}"));
        let grasp = sc.grasp(Some(15.0e9)).unwrap_or_else(|e| panic!("{e}"));
        let pre = preload(&grasp, &sc.squeeze, &sc.q_start, &sc.settings)
            .unwrap_or_else(|e| panic!("{e}"));
        let mut ws = Workspace::new(&grasp);
        let d = sc.directions[0].direction;
        let mut tight = sc.settings;
        tight.alpha_tolerance = 1e-6;
        g.bench_function(format!("{name}/object_model"), |b| {
            b.iter(|| black_box(sc.grasp(Some(15.0e9)).unwrap()))
        });
        g.bench_function(format!("{name}/preload"), |b| {
            b.iter(|| black_box(preload(&grasp, &sc.squeeze, &sc.q_start, &sc.settings).unwrap()))
        });
        g.bench_function(format!("{name}/alpha_max_diagonal"), |b| {
            b.iter(|| black_box(alpha_max(&grasp, &pre, &d, &tight, &mut ws).unwrap()))
        });
    }
    let fig4 = root.join("examples/paper_fig4.toml");
    let text = std::fs::read_to_string(&fig4).unwrap_or_else(|e| panic!("{e}"));
    let values: Vec<f64> = (0..20).map(|k| 1.5e10 + 3.5e10 * k as f64 / 19.0).collect();
    for name in ["paper", "fe"] {
        let text = text.replacen("model = \"paper\"", &format!("model = \"{name}\""), 1);
        let sc = parse_scenario(&text, &fig4).unwrap_or_else(|e| panic!("{e}"));
        g.bench_function(format!("{name}/fig4_sweep_20"), |b| {
            b.iter(|| {
                let mut sum = 0.0;
                sweep_with(&sc, SweepParam::YoungModulus, &values, |_, r| {
                    sum += r[0].alpha_max
                })
                .unwrap();
                black_box(sum)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, fe_rod);
criterion_main!(benches);
