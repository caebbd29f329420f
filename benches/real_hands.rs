//! Speed on real hands (issue 15): for the paper hand (examples/paper_plan.toml), the
//! bundled 16-joint four-finger hand on a box (examples/box_plan.toml) and on the bottle
//! mesh (examples/bottle_plan.toml), the Allegro hand on a sphere
//! (examples/allegro_sphere.toml), the two-finger soft gripper
//! (examples/franka_soft.toml) and the FE rod (examples/paper_table1_fe.toml):
//!
//! - `<case>/state_evaluation`: one state evaluation at the preloaded state (load in O,
//!   contact frames, forward kinematics, G, J, C, K_O and its factorisation);
//! - `<case>/preload`: placement IK and preload of one candidate (the scenario's grasp);
//! - `<case>/alpha_max_{1,2}_threads`: alpha_max along every task direction from one
//!   planner batch of preloaded candidates of the search space ([`DEFAULT_BATCH`],
//!   128) on a pool of 1 or 2 threads, one workspace per thread and each candidate's
//!   directions on one thread (as the planner does); throughput in alpha_max per
//!   second;
//! - `<case>/plan_5000_{1,2}_threads`: a full 5000-candidate plan on 1 thread (paper
//!   hand only, for the planner's own 2-thread speed-up) and on 2 threads.
//!
//! The soft gripper and the FE rod have no `[search]` table: their plans vary the gain
//! scale in [0.5, 2] and lambda in [0.5, 1.5] times the scenario's squeeze.
//!
//! `scaling/state_evaluation_{n}c_{k}j`: one state evaluation (forward kinematics and
//! G, J, C, K_O) on synthetic hands generated here as URDFs, n fingers of k/n revolute
//! joints each, one contact per finger (2 to 5 contacts, 6 to 20 joints).
//!
//! Cases that need `../shared/robots` (Allegro, Franka) are skipped with a message
//! when it is absent. Short runs: `cargo bench --bench real_hands -- --warm-up-time 1
//! --measurement-time 3`.

use std::hint::black_box;
use std::path::Path;
use std::sync::Mutex;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use graspwell::analysis::{TaskDirection, Workspace, alpha_max, evaluate_preloaded, preload};
use graspwell::error::Source;
use graspwell::grasp::{GraspData, compute_grasp, contact_frame};
use graspwell::hand::{FingerSpec, HandData, Pad, build_hand, forward_kinematics};
use graspwell::io::{Scenario, load_scenario, load_task};
use graspwell::planner::{DEFAULT_BATCH, Interval, Planner, PreparedGrasp, SearchSpace, workspace};
use nalgebra::{Isometry3, Point3, Vector3};
use rayon::prelude::*;

struct Case {
    name: &'static str,
    scenario: &'static str,
    /// Task file, or `None`: the scenario's own directions.
    task: Option<&'static str>,
    needs_robots: bool,
}

const CASES: &[Case] = &[
    Case {
        name: "paper",
        scenario: "examples/paper_plan.toml",
        task: Some("examples/paper_task.toml"),
        needs_robots: false,
    },
    Case {
        name: "box16",
        scenario: "examples/box_plan.toml",
        task: Some("examples/shape_task.toml"),
        needs_robots: false,
    },
    Case {
        name: "bottle16",
        scenario: "examples/bottle_plan.toml",
        task: Some("examples/shape_task.toml"),
        needs_robots: false,
    },
    Case {
        name: "allegro",
        scenario: "examples/allegro_sphere.toml",
        task: Some("examples/shape_task.toml"),
        needs_robots: true,
    },
    Case {
        name: "franka_soft",
        scenario: "examples/franka_soft.toml",
        task: None,
        needs_robots: true,
    },
    Case {
        name: "fe_rod",
        scenario: "examples/paper_table1_fe.toml",
        task: None,
        needs_robots: false,
    },
];

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn task(sc: &Scenario, case: &Case) -> Vec<TaskDirection> {
    match case.task {
        Some(t) => load_task(&root().join(t)).unwrap().directions,
        None => sc.directions_as_task(1.0),
    }
}

/// The scenario's `[search]` space, or gains and squeeze around the scenario's.
fn space(sc: &Scenario) -> SearchSpace {
    SearchSpace::from_scenario(sc).unwrap_or_else(|_| {
        let mut s = SearchSpace::fixed(sc);
        s.gain_scale = Interval::new(0.5, 2.0);
        s.lambda = Interval::new(0.5 * sc.squeeze.lambda, 1.5 * sc.squeeze.lambda);
        s.seed = 1;
        s
    })
}

fn sweep(
    grasps: &[PreparedGrasp],
    dirs: &[TaskDirection],
    settings: &graspwell::analysis::Settings,
    pool: &rayon::ThreadPool,
    wss: &[Mutex<Workspace>],
) -> usize {
    pool.install(|| {
        grasps
            .par_iter()
            .map(|p| {
                let i = rayon::current_thread_index().unwrap_or(0) % wss.len();
                let mut ws = wss[i].lock().unwrap();
                dirs.iter()
                    .filter(|d| {
                        alpha_max(&p.grasp, &p.preloaded, &d.direction, settings, &mut ws).is_ok()
                    })
                    .count()
            })
            .sum()
    })
}

fn real_hands(c: &mut Criterion) {
    let robots = root().join("../shared/robots").is_dir();
    let mut g = c.benchmark_group("real_hands");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    for case in CASES {
        if case.needs_robots && !robots {
            eprintln!(
                "SKIPPED real_hands/{}: ../shared/robots is absent",
                case.name
            );
            continue;
        }
        let sc = load_scenario(&root().join(case.scenario)).unwrap();
        let dirs = task(&sc, case);
        let grasp = sc.grasp(None).unwrap();
        let pre = preload(&grasp, &sc.squeeze, &sc.q_start, &sc.settings).unwrap();
        let mut ws = workspace(&sc).unwrap();
        let d = dirs[0].direction;
        g.throughput(Throughput::Elements(1));
        g.bench_function(format!("{}/state_evaluation", case.name), |b| {
            b.iter(|| black_box(evaluate_preloaded(&grasp, &pre, &d, 0.5, &mut ws).unwrap()))
        });
        g.bench_function(format!("{}/preload", case.name), |b| {
            b.iter(|| black_box(preload(&grasp, &sc.squeeze, &sc.q_start, &sc.settings).unwrap()))
        });

        let sp = space(&sc);
        // A sweep as long as one of the planner's batches: with only a few candidates per
        // thread, the last one's six directions run alone and the 2-thread figure measures
        // that tail rather than alpha_max.
        let grasps: Vec<PreparedGrasp> = sp
            .global_designs(&sc, 1, 4 * DEFAULT_BATCH)
            .unwrap()
            .iter()
            .filter_map(|d| PreparedGrasp::new(&sc, d).ok())
            .take(DEFAULT_BATCH)
            .collect();
        if grasps.len() < DEFAULT_BATCH {
            eprintln!(
                "real_hands/{}: {} preloaded candidates of {} designs",
                case.name,
                grasps.len(),
                4 * DEFAULT_BATCH
            );
        }
        let per_sweep = sweep_count(&grasps, &dirs, &sc);
        for threads in [1usize, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let wss: Vec<Mutex<Workspace>> = (0..threads)
                .map(|_| Mutex::new(workspace(&sc).unwrap()))
                .collect();
            g.throughput(Throughput::Elements(per_sweep as u64));
            g.bench_function(format!("{}/alpha_max_{threads}_threads", case.name), |b| {
                b.iter(|| black_box(sweep(&grasps, &dirs, &sc.settings, &pool, &wss)))
            });
        }
        g.throughput(Throughput::Elements(5000));
        let mut sp5000 = sp.clone();
        sp5000.budget = 5000;
        let threads: &[usize] = if case.name == "paper" { &[1, 2] } else { &[2] };
        for &t in threads {
            g.bench_function(format!("{}/plan_5000_{t}_threads", case.name), |b| {
                b.iter(|| {
                    let plan = Planner::new(&sc, &dirs, sp5000.clone())
                        .threads(t)
                        .run()
                        .unwrap();
                    black_box(plan)
                })
            });
        }
    }
    g.finish();
    scaling(c);
}

/// alpha_max evaluations of one sweep (the successful ones), counted once.
fn sweep_count(grasps: &[PreparedGrasp], dirs: &[TaskDirection], sc: &Scenario) -> usize {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let wss = vec![Mutex::new(workspace(sc).unwrap())];
    sweep(grasps, dirs, &sc.settings, &pool, &wss)
}

/// A URDF of `n` fingers of `k` revolute joints each on a palm, links 30 mm long,
/// axes alternating about z and y.
fn synthetic_urdf(n: usize, k: usize) -> String {
    let mut s = String::from("<robot name=\"synthetic\"><link name=\"palm\"/>");
    for f in 0..n {
        let yaw = 2.0 * std::f64::consts::PI * f as f64 / n as f64;
        for j in 0..k {
            let parent = if j == 0 {
                "palm".to_string()
            } else {
                format!("f{f}l{}", j - 1)
            };
            let (xyz, rpy) = if j == 0 {
                (
                    format!("{} {} 0", 0.04 * yaw.cos(), 0.04 * yaw.sin()),
                    format!("0 0 {yaw}"),
                )
            } else {
                ("0.03 0 0".to_string(), "0 0 0".to_string())
            };
            let axis = if j % 2 == 0 { "0 0 1" } else { "0 1 0" };
            s += &format!(
                "<link name=\"f{f}l{j}\"/><joint name=\"f{f}j{j}\" type=\"revolute\">\
                 <parent link=\"{parent}\"/><child link=\"f{f}l{j}\"/>\
                 <origin xyz=\"{xyz}\" rpy=\"{rpy}\"/><axis xyz=\"{axis}\"/>\
                 <limit lower=\"-2\" upper=\"2\" effort=\"1\" velocity=\"1\"/></joint>"
            );
        }
    }
    s + "</robot>"
}

fn scaling(c: &mut Criterion) {
    let mut g = c.benchmark_group("scaling");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    g.throughput(Throughput::Elements(1));
    let mut shapes = Vec::new();
    for n in 2..=5 {
        for total in [6usize, 12, 20] {
            let k = total.div_ceil(n);
            shapes.push((n, k));
        }
    }
    shapes.dedup();
    for (n, k) in shapes {
        let robot = urdf_rs::read_from_string(&synthetic_urdf(n, k)).unwrap();
        let specs: Vec<FingerSpec> = (0..n)
            .map(|f| FingerSpec {
                name: format!("f{f}"),
                base_link: "palm".into(),
                tip_link: format!("f{f}l{}", k - 1),
                pad: Pad {
                    p_tpad: [0.03, 0.0, 0.0],
                    radius: 0.005,
                    c_normal: 1e-4,
                    c_tangential: 2e-4,
                    mu: 0.8,
                },
            })
            .collect();
        let model = build_hand("synthetic", &robot, &Source::Api, &specs, &|i| {
            format!("finger[{i}]")
        })
        .unwrap();
        let nq = model.nq();
        let q: Vec<f64> = (0..nq).map(|i| 0.3 + 0.05 * i as f64).collect();
        let mut data = HandData::new(&model);
        forward_kinematics(&model, &mut data, &q);
        let fingers: Vec<usize> = (0..n).collect();
        // Contacts at the pad centres, normals towards the palm's axis.
        let frames: Vec<Isometry3<f64>> = fingers
            .iter()
            .map(|&f| {
                let p = data.p_wpad[f];
                let z = -Vector3::new(p.x, p.y, 0.0).normalize();
                contact_frame(Point3::from(p.coords), &z, &Vector3::z())
            })
            .collect();
        let p_tc = vec![Vector3::new(0.03, 0.0, 0.0); n];
        let kp = vec![2.0; nq];
        let mut gd = GraspData::new(&model, n);
        gd.want_k = false;
        let x_wo = Isometry3::identity();
        g.bench_function(format!("state_evaluation_{n}c_{nq}j"), |b| {
            b.iter(|| {
                forward_kinematics(&model, &mut data, &q);
                compute_grasp(
                    &model, &data, &x_wo, &fingers, &frames, &p_tc, &kp, None, &mut gd,
                )
                .unwrap();
                black_box(gd.k_o)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, real_hands);
criterion_main!(benches);
