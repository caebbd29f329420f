//! The cone programme of docs/model.md section 6 (`optimal_squeeze`) against checks it does
//! not compute itself:
//!
//! * with the internal force fixed to the preload's own, the programme's alpha along
//!   each direction equals the closed-form linear alpha_max of `alpha_max_linear` (a
//!   separate code path) on the paper case, both moduli;
//! * the two-finger block of tests/analysis_block.rs, whose null(G) is 1-dimensional:
//!   the optimum against a brute-force grid over the squeeze, each grid point evaluated
//!   by `alpha_max_linear` on a preload with that squeeze; and against the hand
//!   calculation 2 mu f_z,max (effort-limited normal forces);
//! * the paper case restricted to two directions (null(G) 3-dimensional): the optimum
//!   against a refined brute-force grid over the null-space coordinates, each point
//!   evaluated in closed form (`linear_margin`, no solver);
//! * infeasible cases (a squeeze floor the energy limit cannot store, proven here from
//!   C_obj; a tangential load on frictionless contacts; an uncontrollable moment), the
//!   ceiling and a truly unbounded margin;
//! * with the energy limit active, the energy 1/2 f^T C_obj f computed here from C_obj
//!   along every direction's ramp, with the response taken from `alpha_max_linear`.

use std::path::PathBuf;

use graspwell::Error;
use graspwell::analysis::{
    ConstraintKind, Direction, Grasp, Infeasibility, Preloaded, Settings, Squeeze, SqueezeOptions,
    SqueezeStatus, TaskDirection, Workspace, alpha_max_linear, linear_margin, optimal_squeeze,
    optimal_squeeze_with, preload,
};
use graspwell::error::Source;
use graspwell::grasp::{contact_frame, grasp_matrix, null_space};
use graspwell::hand::{FingerSpec, HandModel, Pad, build_hand};
use graspwell::io::{Scenario, load_scenario};
use graspwell::object::ObjectModel;
use nalgebra::{DMatrix, DVector, Isometry3, Point3, Vector3};

// ---------------------------------------------------------------------------------
// The paper case.
// ---------------------------------------------------------------------------------

fn paper() -> Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/paper_table1.toml");
    load_scenario(&path).expect("the Table 1 scenario loads")
}

fn moduli(sc: &Scenario) -> Vec<f64> {
    let e: Vec<f64> = sc
        .variants
        .iter()
        .map(|v| v.young_modulus.expect("beam variant"))
        .collect();
    assert_eq!(e, vec![15.0e9, 69.0e9], "the scenario's two columns");
    e
}

fn tasks(sc: &Scenario) -> Vec<TaskDirection> {
    assert_eq!(sc.directions.len(), 6, "the six directions of eq. 26");
    sc.directions
        .iter()
        .map(|d| TaskDirection {
            name: d.name.clone(),
            direction: d.direction,
            required: 1.0,
        })
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Elastic energy 1/2 f^T C f (J), summed here entry by entry.
fn energy(c: &DMatrix<f64>, f: &[f64]) -> f64 {
    let mut e = 0.0;
    for r in 0..f.len() {
        for s in 0..f.len() {
            e += f[r] * c[(r, s)] * f[s];
        }
    }
    0.5 * e
}

/// The linear response per unit alpha along `dir` (3n, contact frames at `pre`), from
/// `alpha_max_linear`'s own limit state: (f_limit - f_pre) / alpha_max.
fn response(
    g: &Grasp,
    pre: &Preloaded,
    dir: &Direction,
    settings: &Settings,
    ws: &mut Workspace,
) -> Vec<f64> {
    let r = alpha_max_linear(g, pre, dir, settings, ws).unwrap();
    assert!(r.alpha_max > 0.0);
    r.limit
        .f_c
        .iter()
        .flatten()
        .zip(&pre.f_c)
        .map(|(fl, f0)| (fl - f0) / r.alpha_max)
        .collect()
}

#[path = "support/grid.rs"]
mod grid;
use grid::grid_max;

#[test]
fn with_the_preload_fixed_the_programme_gives_the_closed_form_alpha_max() {
    let sc = paper();
    let settings = Settings {
        update_geometry: false,
        ..sc.settings
    };
    let dirs = tasks(&sc);
    for e in moduli(&sc) {
        let g = sc.grasp(Some(e)).unwrap();
        let pre = preload(&g, &sc.squeeze, &sc.q_start, &settings).unwrap();
        let mut ws = Workspace::new(&g);
        let fixed = SqueezeOptions {
            fixed_internal: Some(pre.f_c.clone()),
            ..SqueezeOptions::default()
        };
        let mut closed = Vec::new();
        for d in &dirs {
            let oracle = alpha_max_linear(&g, &pre, &d.direction, &settings, &mut ws).unwrap();
            assert_eq!(
                oracle.binding.kind,
                ConstraintKind::Friction,
                "E = {e:.2e}, {}: the paper case is friction-limited",
                d.name
            );
            let r = optimal_squeeze_with(
                &g,
                &pre,
                std::slice::from_ref(d),
                &settings,
                &fixed,
                &mut ws,
            )
            .unwrap();
            assert_eq!(r.status, SqueezeStatus::Optimal, "E = {e:.2e}, {}", d.name);
            let alpha = r.margin * d.required;
            eprintln!(
                "E = {e:.2e} {:>12}: programme {alpha:.9} closed form {:.9} ({} iterations)",
                d.name, oracle.alpha_max, r.solver.iterations
            );
            assert!(
                rel(alpha, oracle.alpha_max) <= 1e-6,
                "E = {e:.2e}, {}: programme alpha {alpha} vs closed form {} ({:.2e})",
                d.name,
                oracle.alpha_max,
                rel(alpha, oracle.alpha_max)
            );
            assert!(rel(r.alpha[0], oracle.alpha_max) <= 1e-6);
            // The fixed-force closed form of the module agrees with linear.rs.
            assert!(rel(r.alpha_linear[0], oracle.alpha_max) <= 1e-9);
            assert_eq!(r.binding[0].kind, ConstraintKind::Friction);
            closed.push(oracle.alpha_max);
        }
        // All six at once: the margin is the worst of them (s_j = 1).
        let r = optimal_squeeze_with(&g, &pre, &dirs, &settings, &fixed, &mut ws).unwrap();
        let worst = closed.iter().copied().fold(f64::INFINITY, f64::min);
        assert_eq!(r.status, SqueezeStatus::Optimal);
        assert!(
            rel(r.margin, worst) <= 1e-6,
            "E = {e:.2e}: margin {} vs worst closed form {worst}",
            r.margin
        );
        let m = linear_margin(&g, &pre, &pre.f_c, &dirs, &settings, &mut ws).unwrap();
        for (a, c) in m.alpha.iter().zip(&closed) {
            assert!(
                rel(*a, *c) <= 1e-9,
                "linear_margin {a} vs alpha_max_linear {c}"
            );
        }
    }
}

/// Null-space basis of G at the preloaded state, computed here from the frames.
fn test_null_basis(pre: &Preloaded) -> DMatrix<f64> {
    let n = pre.frames.len();
    let mut gm = DMatrix::zeros(6, 3 * n);
    grasp_matrix(&pre.frames, &mut gm);
    let (nb, rank) = null_space(&gm, 1e-9).unwrap();
    assert_eq!(rank, pre.g_rank);
    nb
}

#[test]
fn on_the_paper_case_with_two_directions_the_optimum_matches_a_brute_force_grid() {
    let sc = paper();
    let settings = Settings {
        update_geometry: false,
        ..sc.settings
    };
    let all = tasks(&sc);
    // One diagonal and the axial direction, with different required magnitudes.
    let dirs = vec![
        TaskDirection {
            required: 1.0,
            ..all[0].clone()
        },
        TaskDirection {
            required: 2.0,
            ..all[3].clone()
        },
    ];
    let g = sc.grasp(Some(15.0e9)).unwrap();
    let pre = preload(&g, &sc.squeeze, &sc.q_start, &settings).unwrap();
    let mut ws = Workspace::new(&g);
    let nb = test_null_basis(&pre);
    assert_eq!(
        nb.ncols(),
        3,
        "three contacts on a beam: null(G) is 3-dimensional"
    );
    let opt = optimal_squeeze(&g, &pre, &dirs, &settings, &mut ws).unwrap();
    assert_eq!(opt.status, SqueezeStatus::Optimal);
    // The efforts (5 N m) bound every force well inside |y| < 150 N.
    let mut evals = 0usize;
    let (best, y_best) = grid_max(3, 150.0, 21, 5, &mut |y| {
        evals += 1;
        let f = &nb * DVector::from_column_slice(y);
        linear_margin(&g, &pre, f.as_slice(), &dirs, &settings, &mut ws)
            .unwrap()
            .margin
    });
    eprintln!(
        "paper, 2 directions: programme t = {:.6} (lambda {:.3} N, {} iterations, {:.3} ms), grid t = {best:.6} at y = {y_best:.3?} ({evals} evaluations)",
        opt.margin,
        opt.lambda,
        opt.solver.iterations,
        1e3 * opt.solver.solve_time
    );
    // The grid cannot beat the optimum, and its finest spacing (1.5e-4 N) leaves it
    // within 1e-4 of it.
    grid::assert_grid_meets(best, opt.margin);
    // The optimal squeeze itself, evaluated in closed form, has the programme's margin.
    let at_opt = linear_margin(&g, &pre, &opt.f_int, &dirs, &settings, &mut ws).unwrap();
    assert!(
        rel(at_opt.margin, opt.margin) <= 1e-5,
        "closed form at the optimum {} vs {}",
        at_opt.margin,
        opt.margin
    );
    // And it beats the paper's default squeeze.
    let default = linear_margin(&g, &pre, &pre.f_c, &dirs, &settings, &mut ws).unwrap();
    assert!(opt.margin > default.margin);
}

#[test]
fn the_optimum_with_an_active_energy_limit_respects_it() {
    let sc = paper();
    let settings = Settings {
        update_geometry: false,
        ..sc.settings
    };
    let dirs = tasks(&sc);
    let mut g = sc.grasp(Some(15.0e9)).unwrap();
    let pre = preload(&g, &sc.squeeze, &sc.q_start, &settings).unwrap();
    let mut ws = Workspace::new(&g);
    let c = g.object.c_obj.clone().expect("a beam has a compliance");
    let df: Vec<Vec<f64>> = dirs
        .iter()
        .map(|d| response(&g, &pre, &d.direction, &settings, &mut ws))
        .collect();
    let worst_energy = |f_int: &[f64], alpha: &[f64]| {
        let mut e = energy(&c, f_int);
        for (dfj, aj) in df.iter().zip(alpha) {
            let f: Vec<f64> = f_int.iter().zip(dfj).map(|(a, b)| a + aj * b).collect();
            e = e.max(energy(&c, &f));
        }
        e
    };

    // Without a limit (the scenario sets none).
    assert!(g.object.e_max.is_infinite());
    let free = optimal_squeeze(&g, &pre, &dirs, &settings, &mut ws).unwrap();
    assert_eq!(free.status, SqueezeStatus::Optimal);
    let e_free = worst_energy(&free.f_int, &free.alpha_linear);

    // A limit at 40 % of what the unlimited optimum stores.
    g.object.e_max = 0.4 * e_free;
    let lim = optimal_squeeze(&g, &pre, &dirs, &settings, &mut ws).unwrap();
    assert_eq!(lim.status, SqueezeStatus::Optimal);
    eprintln!(
        "energy: free t = {:.6} storing {e_free:.4e} J; E_max = {:.4e} J gives t = {:.6}, lambda {:.3} N",
        free.margin, g.object.e_max, lim.margin, lim.lambda
    );
    assert!(lim.margin < free.margin * (1.0 - 1e-3), "the limit binds");
    // At the programme's own alpha_j and at the largest alpha_j of its squeeze, every
    // ramp stays within E_max (to the solver's tolerance), and somewhere reaches it.
    let e_prog = worst_energy(&lim.f_int, &lim.alpha);
    let e_lin = worst_energy(&lim.f_int, &lim.alpha_linear);
    let e_max = g.object.e_max;
    assert!(e_prog <= e_max * (1.0 + 1e-6), "{e_prog} > E_max {e_max}");
    assert!(e_lin <= e_max * (1.0 + 1e-6), "{e_lin} > E_max {e_max}");
    assert!(
        e_prog >= e_max * (1.0 - 1e-4),
        "{e_prog} well below E_max {e_max}"
    );
    assert!(lim.energy <= e_max * (1.0 + 1e-6));
    assert!(
        lim.binding.iter().any(|b| b.kind == ConstraintKind::Energy),
        "{:?}",
        lim.binding
    );
    // The energy computed here at alpha = 0 is the one reported.
    assert!(rel(lim.energy, energy(&c, &lim.f_int)) <= 1e-12);
}

#[test]
fn a_squeeze_floor_the_energy_limit_cannot_store_is_infeasible() {
    let sc = paper();
    let settings = Settings {
        update_geometry: false,
        ..sc.settings
    };
    let dirs = tasks(&sc);
    let mut g = sc.grasp(Some(15.0e9)).unwrap();
    let pre = preload(&g, &sc.squeeze, &sc.q_start, &settings).unwrap();
    let mut ws = Workspace::new(&g);
    let c = g.object.c_obj.clone().unwrap();
    // The beam's compliance is diagonal, along the normals (docs/model.md section 3): any
    // squeeze with f_z,i >= p at every contact stores at least 1/2 p^2 sum_i c_ii.
    let p = 5.0;
    let e_least: f64 = (0..3)
        .map(|i| 0.5 * p * p * c[(3 * i + 2, 3 * i + 2)])
        .sum();
    for r in 0..9 {
        for s in 0..9 {
            if r != s || r % 3 != 2 {
                assert_eq!(c[(r, s)], 0.0, "beam compliance only on the normals");
            }
        }
    }
    let floor = SqueezeOptions {
        min_push: p,
        ..SqueezeOptions::default()
    };
    g.object.e_max = 0.5 * e_least;
    let r = optimal_squeeze_with(&g, &pre, &dirs, &settings, &floor, &mut ws).unwrap();
    eprintln!(
        "floor {p} N, E_max {:.3e} J: {:?}",
        g.object.e_max, r.status
    );
    match &r.status {
        SqueezeStatus::Infeasible(Infeasibility::NoSqueeze { reason }) => {
            assert!(reason.contains("energy"), "reason: {reason}")
        }
        s => panic!("expected infeasible, got {s:?}"),
    }
    assert!(!r.status.has_solution());
    assert_eq!(r.margin, 0.0);
    assert!(r.f_int.iter().all(|v| *v == 0.0));
    // The preload's pattern scaled to a smallest push of p is a squeeze that fits a
    // limit of twice its energy: then the programme must find a solution.
    let zmin = (0..3)
        .map(|i| pre.f_c[3 * i + 2])
        .fold(f64::INFINITY, f64::min);
    let scaled: Vec<f64> = pre.f_c.iter().map(|v| v * p / zmin).collect();
    g.object.e_max = 2.0 * energy(&c, &scaled);
    let r = optimal_squeeze_with(&g, &pre, &dirs, &settings, &floor, &mut ws).unwrap();
    assert_eq!(r.status, SqueezeStatus::Optimal);
    for i in 0..3 {
        assert!(
            r.f_int[3 * i + 2] >= p * (1.0 - 1e-6),
            "floor at contact {i}"
        );
    }
}

#[test]
fn a_fixed_squeeze_beyond_the_effort_limits_is_infeasible() {
    let sc = paper();
    let settings = Settings {
        update_geometry: false,
        ..sc.settings
    };
    let dirs = tasks(&sc);
    let g = sc.grasp(Some(15.0e9)).unwrap();
    let pre = preload(&g, &sc.squeeze, &sc.q_start, &settings).unwrap();
    let mut ws = Workspace::new(&g);
    // Ten times the preload (200 N at C_1). Its torques J^T f, from alpha_max_linear's
    // limit state with a vanishing ceiling (the state at alpha = 0), scale with the
    // force and exceed the URDF effort (5 N m) somewhere.
    let at_zero = Settings {
        alpha_cap: 1e-12,
        ..settings
    };
    let r0 = alpha_max_linear(&g, &pre, &dirs[0].direction, &at_zero, &mut ws).unwrap();
    let worst = r0
        .limit
        .torques
        .iter()
        .zip(&g.hand.joints)
        .map(|(t, j)| 10.0 * t.abs() / j.effort)
        .fold(0.0f64, f64::max);
    assert!(worst > 1.0, "10 x the preload within the efforts ({worst})");
    let big: Vec<f64> = pre.f_c.iter().map(|v| 10.0 * v).collect();
    let fixed = SqueezeOptions {
        fixed_internal: Some(big.clone()),
        ..SqueezeOptions::default()
    };
    let r = optimal_squeeze_with(&g, &pre, &dirs, &settings, &fixed, &mut ws).unwrap();
    match &r.status {
        SqueezeStatus::Infeasible(Infeasibility::NoSqueeze { reason }) => {
            assert!(reason.contains("effort"), "reason: {reason}")
        }
        s => panic!("expected infeasible, got {s:?}"),
    }
    // The closed form agrees: alpha = 0 along every direction, limited by an effort.
    let m = linear_margin(&g, &pre, &big, &dirs, &settings, &mut ws).unwrap();
    assert_eq!(m.margin, 0.0);
    assert!(m.binding.iter().all(|b| b.kind == ConstraintKind::Effort));
}

// ---------------------------------------------------------------------------------
// The two-finger block (as in tests/analysis_block.rs).
// ---------------------------------------------------------------------------------

fn block_urdf(effort: &str) -> String {
    format!(
        r#"<robot name="block_gripper">
  <link name="palm"/>
  <link name="left_tip"/>
  <link name="right_tip"/>
  <joint name="left" type="prismatic">
    <parent link="palm"/><child link="left_tip"/>
    <origin xyz="-0.05 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" {effort} velocity="1"/>
  </joint>
  <joint name="right" type="prismatic">
    <parent link="palm"/><child link="right_tip"/>
    <origin xyz="0.05 0 0"/><axis xyz="-1 0 0"/>
    <limit lower="-0.1" upper="0.1" {effort} velocity="1"/>
  </joint>
</robot>"#
    )
}

const HALF_WIDTH: f64 = 0.02;
const MU: f64 = 0.5;
const EFFORT: f64 = 1000.0;

/// The block gripper; `effort` false leaves the URDF without effort limits.
fn block_hand(effort: bool) -> HandModel {
    let text = block_urdf(if effort { r#"effort="1000""# } else { "" });
    let robot = urdf_rs::read_from_string(&text).expect("test URDF parses");
    let pad = |c_t: f64| Pad {
        p_tpad: [0.0; 3],
        radius: 0.005,
        c_normal: 1.0e-5,
        c_tangential: c_t,
        mu: MU,
    };
    let specs = [
        FingerSpec {
            name: "left".into(),
            base_link: "palm".into(),
            tip_link: "left_tip".into(),
            pad: pad(1.0e-5),
        },
        FingerSpec {
            name: "right".into(),
            base_link: "palm".into(),
            tip_link: "right_tip".into(),
            pad: pad(4.0e-5),
        },
    ];
    let mut h = build_hand("block_gripper", &robot, &Source::Api, &specs, &|i| {
        format!("finger[{i}]")
    })
    .unwrap();
    h.kp = vec![2000.0, 2000.0];
    h
}

fn block_grasp(h: &HandModel, mu: f64) -> Grasp<'_> {
    let up = Vector3::z();
    let frames = vec![
        contact_frame(Point3::new(-HALF_WIDTH, 0.0, 0.0), &Vector3::x(), &up),
        contact_frame(Point3::new(HALF_WIDTH, 0.0, 0.0), &-Vector3::x(), &up),
    ];
    Grasp {
        hand: h,
        object: ObjectModel::rigid(frames),
        fingers: vec![0, 1],
        x_wo: Isometry3::identity(),
        kp: h.kp.clone(),
        mu: vec![mu, mu],
    }
}

fn block_preload(g: &Grasp) -> Preloaded {
    preload(
        g,
        &Squeeze {
            lambda: 10.0,
            pattern: None,
        },
        &g.hand.mid_configuration(),
        &Settings::default(),
    )
    .unwrap()
}

fn task(name: &str, f: [f64; 3], required: f64) -> TaskDirection {
    TaskDirection {
        name: name.into(),
        direction: Direction::force(f),
        required,
    }
}

#[test]
fn on_the_block_the_optimum_is_twice_mu_times_the_largest_push() {
    // A tangential load at the block centre splits equally between the contacts and
    // leaves the normal forces alone (tests/analysis_block.rs): each contact slips at
    // mu f_z, and the prismatic joints carry only the normal force, f_z <= effort. So
    // the best squeeze is f_z = effort at both contacts and alpha = 2 mu effort.
    let h = block_hand(true);
    let g = block_grasp(&h, MU);
    let pre = block_preload(&g);
    let mut ws = Workspace::new(&g);
    let settings = Settings::default();
    let dirs = [task("up", [0.0, 0.0, 1.0], 1.0)];
    let r = optimal_squeeze(&g, &pre, &dirs, &settings, &mut ws).unwrap();
    let expected = 2.0 * MU * EFFORT;
    assert_eq!(r.status, SqueezeStatus::Optimal);
    assert!(
        rel(r.margin, expected) <= 1e-6,
        "margin {} vs {expected}",
        r.margin
    );
    assert!(rel(r.lambda, EFFORT) <= 1e-6, "lambda {}", r.lambda);
    for i in 0..2 {
        assert!(rel(r.f_int[3 * i + 2], EFFORT) <= 1e-6);
    }
}

#[test]
fn on_the_block_the_optimum_matches_a_brute_force_grid_over_the_squeeze() {
    let h = block_hand(true);
    let g = block_grasp(&h, MU);
    let pre = block_preload(&g);
    let mut ws = Workspace::new(&g);
    let settings = Settings::default();
    // A tangential load, a load into the left finger and one pulling the block out of
    // the grip sideways, with different required magnitudes.
    let dirs = vec![
        task("up", [0.0, 0.0, 1.0], 1.0),
        task("push left", [-0.6, 0.0, 0.8], 1.5),
        task("sideways", [0.3, 1.0, 0.0], 0.5),
    ];
    let opt = optimal_squeeze(&g, &pre, &dirs, &settings, &mut ws).unwrap();
    assert_eq!(opt.status, SqueezeStatus::Optimal);
    let nb = test_null_basis(&pre);
    assert_eq!(
        nb.ncols(),
        1,
        "two point contacts: null(G) is 1-dimensional"
    );
    // Oracle: alpha_max_linear on a copy of the preload carrying the squeeze f = N y
    // (the block is rigid, so the contact frames do not depend on the forces).
    let mut evals = 0usize;
    let (best, y_best) = grid_max(1, 3000.0, 2001, 3, &mut |y| {
        evals += 1;
        let f = &nb * y[0];
        let mut p = pre.clone();
        for i in 0..2 {
            p.state.f_o[i] =
                p.frames[i].rotation * Vector3::new(f[3 * i], f[3 * i + 1], f[3 * i + 2]);
        }
        dirs.iter()
            .map(|d| {
                alpha_max_linear(&g, &p, &d.direction, &settings, &mut ws)
                    .unwrap()
                    .alpha_max
                    / d.required
            })
            .fold(f64::INFINITY, f64::min)
    });
    eprintln!(
        "block: programme t = {:.6} (f_int {:.3?}), grid t = {best:.6} at y = {:.4} ({evals} evaluations)",
        opt.margin, opt.f_int, y_best[0]
    );
    grid::assert_grid_meets(best, opt.margin);
}

#[test]
fn a_tangential_load_on_frictionless_contacts_has_no_margin() {
    let h = block_hand(true);
    // The preload needs friction to accept its pattern's round-off tangential part;
    // the programme then runs on frictionless contacts.
    let mut g = block_grasp(&h, MU);
    let pre = block_preload(&g);
    g.mu = vec![0.0, 0.0];
    let mut ws = Workspace::new(&g);
    let settings = Settings::default();
    let dirs = [
        task("squeeze axis", [1.0, 0.0, 0.0], 1.0),
        task("up", [0.0, 0.0, 1.0], 1.0),
    ];
    let r = optimal_squeeze(&g, &pre, &dirs, &settings, &mut ws).unwrap();
    eprintln!("mu = 0: {:?}, t = {:.3e}", r.status, r.margin);
    match &r.status {
        SqueezeStatus::Infeasible(Infeasibility::NoMargin {
            directions,
            jointly,
        }) => {
            assert!(!jointly);
            assert_eq!(directions.len(), 1, "{directions:?}");
            assert_eq!(directions[0].index, 1);
            assert_eq!(directions[0].name, "up");
        }
        s => panic!("expected no margin, got {s:?}"),
    }
    assert!(r.margin.is_finite() && r.margin >= 0.0 && r.margin <= 1e-6);
    assert!(r.f_int.iter().all(|v| v.is_finite()));
    // The along-axis direction alone is resisted (by the normal forces).
    let r = optimal_squeeze(&g, &pre, &dirs[..1], &settings, &mut ws).unwrap();
    assert!(r.status.has_solution());
    assert!(r.margin > 1.0);
}

#[test]
fn a_moment_about_the_contact_line_is_reported_uncontrollable() {
    let h = block_hand(true);
    let g = block_grasp(&h, MU);
    let pre = block_preload(&g);
    let mut ws = Workspace::new(&g);
    let dirs = [
        task("up", [0.0, 0.0, 1.0], 1.0),
        TaskDirection {
            name: "spin".into(),
            direction: Direction::wrench([0.0, 0.0, 0.0, 1.0, 0.0, 0.0]),
            required: 1.0,
        },
    ];
    let r = optimal_squeeze(&g, &pre, &dirs, &Settings::default(), &mut ws).unwrap();
    match &r.status {
        SqueezeStatus::Infeasible(Infeasibility::Uncontrollable { directions }) => {
            assert_eq!(directions.len(), 1);
            assert_eq!(directions[0].name, "spin");
        }
        s => panic!("expected uncontrollable, got {s:?}"),
    }
    assert_eq!(r.margin, 0.0);
}

#[test]
fn the_ceiling_and_an_unbounded_margin_are_told_apart() {
    let dirs = [task("up", [0.0, 0.0, 1.0], 1.0)];
    // With effort limits the margin is 2 mu effort = 1000 N: a ceiling of 400 N is
    // reached, but the margin is bounded.
    let h = block_hand(true);
    let g = block_grasp(&h, MU);
    let pre = block_preload(&g);
    let mut ws = Workspace::new(&g);
    let low = Settings {
        alpha_cap: 400.0,
        ..Settings::default()
    };
    let r = optimal_squeeze(&g, &pre, &dirs, &low, &mut ws).unwrap();
    assert_eq!(r.status, SqueezeStatus::Capped);
    assert!(rel(r.margin, 400.0) <= 1e-5, "margin {}", r.margin);
    // The least squeeze that reaches it: alpha = 2 mu f_z, so f_z = 400 N at each.
    assert!(rel(r.lambda, 400.0) <= 1e-4, "lambda {}", r.lambda);

    // Without effort limits a rigid block can be squeezed without limit: unbounded.
    let h = block_hand(false);
    assert!(h.joints.iter().all(|j| j.effort.is_infinite()));
    let g = block_grasp(&h, MU);
    let pre = block_preload(&g);
    let mut ws = Workspace::new(&g);
    let settings = Settings::default();
    let r = optimal_squeeze(&g, &pre, &dirs, &settings, &mut ws).unwrap();
    assert_eq!(r.status, SqueezeStatus::Unbounded);
    assert!(rel(r.margin, settings.alpha_cap) <= 1e-5);
    assert!(r.f_int.iter().all(|v| v.is_finite()));
    assert!(
        rel(r.lambda, settings.alpha_cap) <= 1e-4,
        "lambda {}",
        r.lambda
    );
}

#[test]
fn bad_input_is_an_error_naming_the_field() {
    let h = block_hand(true);
    let g = block_grasp(&h, MU);
    let pre = block_preload(&g);
    let mut ws = Workspace::new(&g);
    let s = Settings::default();
    let field = |e: Error| match e {
        Error::Input { field, .. } => field,
        other => panic!("expected an input error, got {other}"),
    };
    let e = optimal_squeeze(&g, &pre, &[], &s, &mut ws).unwrap_err();
    assert_eq!(field(e), "directions");
    let e = optimal_squeeze(&g, &pre, &[task("x", [1.0, 0.0, 0.0], 0.0)], &s, &mut ws).unwrap_err();
    assert_eq!(field(e), "directions[0].required");
    let e = optimal_squeeze(&g, &pre, &[task("x", [0.0; 3], 1.0)], &s, &mut ws).unwrap_err();
    assert_eq!(field(e), "directions[0].direction");
    let wrong = SqueezeOptions {
        fixed_internal: Some(vec![0.0; 5]),
        ..SqueezeOptions::default()
    };
    let dirs = [task("x", [1.0, 0.0, 0.0], 1.0)];
    let e = optimal_squeeze_with(&g, &pre, &dirs, &s, &wrong, &mut ws).unwrap_err();
    assert_eq!(field(e), "fixed_internal");
    let e = linear_margin(&g, &pre, &[1.0; 4], &dirs, &s, &mut ws).unwrap_err();
    assert_eq!(field(e), "fixed_internal");
    let inverted = SqueezeOptions {
        min_push: 2.0,
        max_push: Some(1.0),
        ..SqueezeOptions::default()
    };
    let e = optimal_squeeze_with(&g, &pre, &dirs, &s, &inverted, &mut ws).unwrap_err();
    assert_eq!(field(e), "max_push");
}
