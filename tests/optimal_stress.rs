//! The FE rod's stress limit in the cone programme (docs/model.md sections 6 and 11.2),
//! on the paper's Table 1 grasp with the FE rod (examples/paper_table1_fe.toml, wood),
//! against checks the programme does not compute itself:
//!
//! * the optimum against a refined brute-force grid over null(G), each point's margin
//!   computed here: the stress-free closed form (`linear_margin` on the same grasp
//!   without a stress limit) and, per direction, the first alpha at which the rod's own
//!   stress measure (`FeContacts::max_stress`, the continuation's) reaches the allowable
//!   stress along the linear ramp, by bisection here; the responses df_1,j from
//!   `alpha_max_linear`'s limit state;
//! * at the optimum, linear mode's alpha_max (`alpha_max_linear`) on a preload
//!   carrying the optimal squeeze has the stress among its active constraints and the
//!   programme's alpha, and the stress at its limit state is the allowable one;
//! * a very large allowable stress gives the stress-free optimum;
//! * a floor on the squeeze the allowable stress cannot carry is infeasible, naming
//!   the stress (proven here by statics: the supports' pushes bend the rod at O).

use std::path::PathBuf;

use graspwell::analysis::{
    ConstraintKind, Grasp, Infeasibility, Preloaded, Settings, SqueezeOptions, SqueezeStatus,
    TaskDirection, Workspace, alpha_max_linear, linear_margin, optimal_squeeze,
    optimal_squeeze_with, preload,
};
use graspwell::grasp::{grasp_matrix, null_space};
use graspwell::io::{Scenario, parse_scenario};
use graspwell::object::{FeContacts, FeRod, ObjectKind, ObjectModel, RodMaterial, SectionShape};
use nalgebra::{DMatrix, DVector, Vector3};

const E_WOOD: f64 = 15.0e9;
/// Allowable stress (Pa) of the binding cases: above the preload's 10.2 MPa at O, well
/// below what the stress-free optimum puts in the rod (checked).
const ALLOW: f64 = 1.5e7;

fn scenario(allow: Option<f64>) -> Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/paper_table1_fe.toml");
    let mut text = std::fs::read_to_string(&path).unwrap();
    if let Some(s) = allow {
        assert!(text.contains("poisson_ratio = 0.3"));
        text = text.replacen(
            "poisson_ratio = 0.3",
            &format!("poisson_ratio = 0.3\nallowable_stress = {s:e}"),
            1,
        );
    }
    parse_scenario(&text, &path).unwrap()
}

fn settings(sc: &Scenario) -> Settings {
    Settings {
        update_geometry: false,
        alpha_tolerance: 1e-9,
        ..sc.settings
    }
}

/// One diagonal and the axial direction, required 1 and 2.
fn tasks(sc: &Scenario) -> Vec<TaskDirection> {
    [(0usize, 1.0), (3, 2.0)]
        .iter()
        .map(|&(k, s)| TaskDirection {
            name: sc.directions[k].name.clone(),
            direction: sc.directions[k].direction,
            required: s,
        })
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn fe<'a>(g: &'a Grasp) -> &'a FeContacts {
    match &g.object.kind {
        ObjectKind::Fe(fe) => fe,
        _ => panic!("the scenario's object is the FE rod"),
    }
}

fn null_basis(pre: &Preloaded) -> DMatrix<f64> {
    let mut gm = DMatrix::zeros(6, 3 * pre.frames.len());
    grasp_matrix(&pre.frames, &mut gm);
    let (nb, rank) = null_space(&gm, 1e-9).unwrap();
    assert_eq!(rank, pre.g_rank);
    nb
}

/// df_1,j (3n, contact frames at `pre`, N per unit alpha) from linear mode's limit
/// state (the frames stay those of `pre` in linear mode).
fn response(g: &Grasp, pre: &Preloaded, d: &TaskDirection, s: &Settings) -> DVector<f64> {
    let mut ws = Workspace::new(g);
    let r = alpha_max_linear(g, pre, &d.direction, s, &mut ws).unwrap();
    assert!(r.alpha_max > 0.0);
    DVector::from_iterator(
        pre.f_c.len(),
        r.limit
            .f_c
            .iter()
            .flatten()
            .zip(&pre.f_c)
            .map(|(fl, f0)| (fl - f0) / r.alpha_max),
    )
}

/// The largest stress along the ramp f0 + alpha df stays <= `allow` for alpha in
/// [0, a]: the largest such a in [0, cap] (the stress is convex in alpha), by
/// bisection on the rod's own measure at the frames of `pre`.
fn stress_alpha(
    fe: &FeContacts,
    g: &Grasp,
    pre: &Preloaded,
    f0: &DVector<f64>,
    df: &DVector<f64>,
    allow: f64,
    cap: f64,
) -> f64 {
    let sigma = |a: f64| {
        let f = f0 + df * a;
        fe.max_stress(&g.object.x0_oc, &pre.frames, f.as_slice())
            .stress
    };
    if sigma(0.0) > allow {
        return 0.0;
    }
    if sigma(cap) <= allow {
        return f64::INFINITY;
    }
    let (mut lo, mut hi) = (0.0, cap);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if sigma(mid) <= allow {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

#[path = "support/grid.rs"]
mod grid;
use grid::grid_max;

#[test]
fn with_a_binding_stress_limit_the_optimum_matches_a_brute_force_grid() {
    let free_sc = scenario(None);
    let sc = scenario(Some(ALLOW));
    let free = free_sc.grasp(Some(E_WOOD)).unwrap();
    let g = sc.grasp(Some(E_WOOD)).unwrap();
    assert!(fe(&g).round_section());
    grid_check(&sc, &free, &g, ALLOW);
}

/// The same on a square section 10 mm x 10 mm (the round rod's contacts lie on its
/// faces, normals along -+y): the corner's measure |N| / A + |M_y| c_z / I_y +
/// |M_z| c_y / I_z, the programme's eight linear rows per section.
#[test]
fn on_a_square_rod_the_optimum_matches_a_brute_force_grid() {
    let sc = scenario(None);
    let free = sc.grasp(Some(E_WOOD)).unwrap();
    let square = |allow: Option<f64>| {
        let shape = SectionShape::Rectangle {
            width: 0.01,
            height: 0.01,
        };
        let m = RodMaterial::from_poisson(E_WOOD, 0.3).unwrap();
        let mut rod = FeRod::new(0.3, shape, m, 16).unwrap();
        if let Some(a) = allow {
            rod = rod.with_allowable_stress(a).unwrap();
        }
        let mut g = free.clone();
        g.object = ObjectModel::fe(free.object.x0_oc.clone(), rod).unwrap();
        g
    };
    let allow = 9.0e6;
    let (free_sq, g) = (square(None), square(Some(allow)));
    assert!(!fe(&g).round_section());
    grid_check(&sc, &free_sq, &g, allow);
}

/// The programme's optimum on `g` (allowable stress `allow`, binding) against the
/// brute-force grid, `free` being the same grasp without the stress limit.
fn grid_check(sc: &Scenario, free: &Grasp, g: &Grasp, allow: f64) {
    let s = settings(sc);
    let dirs = tasks(sc);
    let rod = fe(g);
    assert_eq!(rod.rod.allowable_stress(), allow);
    let pre = preload(free, &sc.squeeze, &sc.q_start, &s).unwrap();
    let mut ws = Workspace::new(g);
    let opt = optimal_squeeze(g, &pre, &dirs, &s, &mut ws).unwrap();
    assert_eq!(opt.status, SqueezeStatus::Optimal, "{:?}", opt.status);
    let nb = null_basis(&pre);
    assert_eq!(nb.ncols(), 3);
    let df: Vec<DVector<f64>> = dirs.iter().map(|d| response(free, &pre, d, &s)).collect();

    // The stress-free optimum overstresses the rod: the limit binds.
    let mut ws_free = Workspace::new(free);
    let opt_free = optimal_squeeze(free, &pre, &dirs, &s, &mut ws_free).unwrap();
    let f_free = DVector::from_column_slice(&opt_free.f_int);
    let peak_free = (0..dirs.len())
        .map(|j| {
            let f = &f_free + &df[j] * opt_free.alpha[j];
            rod.max_stress(&g.object.x0_oc, &pre.frames, f.as_slice())
                .stress
                .max(
                    rod.max_stress(&g.object.x0_oc, &pre.frames, f_free.as_slice())
                        .stress,
                )
        })
        .fold(0.0, f64::max);
    assert!(
        peak_free > 1.2 * allow && opt_free.margin > 1.05 * opt.margin,
        "stress-free optimum: margin {} (with the limit {}), peak stress {peak_free:.4e} Pa",
        opt_free.margin,
        opt.margin
    );

    let mut evals = 0usize;
    let (best, y_best) = grid_max(3, 150.0, 21, 5, &mut |y| {
        evals += 1;
        let f0 = &nb * DVector::from_column_slice(y);
        let m = linear_margin(free, &pre, f0.as_slice(), &dirs, &s, &mut ws_free).unwrap();
        (0..dirs.len())
            .map(|j| {
                let a = stress_alpha(rod, g, &pre, &f0, &df[j], allow, s.alpha_cap);
                m.alpha[j].min(a) / dirs[j].required
            })
            .fold(f64::INFINITY, f64::min)
    });
    eprintln!(
        "stress {allow:.2e} Pa ({}): programme t = {:.6} (stress-free {:.6}, peak {peak_free:.4e} Pa), grid t = {best:.6} at y = {y_best:.3?} ({evals} evaluations), bindings {:?}",
        if rod.round_section() {
            "round"
        } else {
            "square"
        },
        opt.margin,
        opt_free.margin,
        opt.binding
    );
    grid::assert_grid_meets(best, opt.margin);
    // The optimum respects the limit at alpha = 0 and at each alpha_j (so along the
    // ramps: the stress is convex), on the rod's own measure.
    let f0 = DVector::from_column_slice(&opt.f_int);
    for (dfj, &aj) in df.iter().zip(&opt.alpha) {
        for a in [0.0, aj] {
            let f = &f0 + dfj * a;
            let sigma = rod
                .max_stress(&g.object.x0_oc, &pre.frames, f.as_slice())
                .stress;
            assert!(sigma <= allow * (1.0 + 1e-6), "{sigma} Pa at alpha {a}");
        }
    }
    assert!(
        opt.binding.iter().any(|b| b.kind == ConstraintKind::Stress),
        "{:?}",
        opt.binding
    );
}

/// At the optimum, linear mode's alpha_max along a direction whose closed-form limit
/// is the stress, on a copy of the preload carrying the optimal squeeze. The rod's
/// frames turn with the forces, so a preload with another squeeze has other frames;
/// the rod here is 10^4 times stiffer than wood (E = 1.5e14 Pa: the stress, a matter
/// of statics, does not depend on E), so that the frames of the two preloads agree to
/// ~1e-8 rad and the comparison holds to 1e-6.
#[test]
fn at_the_optimum_linear_mode_finds_the_stress_binding_at_the_programmes_alpha() {
    let sc = scenario(Some(ALLOW));
    let s = settings(&sc);
    let dirs = tasks(&sc);
    let g = sc.grasp(Some(1.5e14)).unwrap();
    let pre = preload(&g, &sc.squeeze, &sc.q_start, &s).unwrap();
    let mut ws = Workspace::new(&g);
    let opt = optimal_squeeze(&g, &pre, &dirs, &s, &mut ws).unwrap();
    assert_eq!(opt.status, SqueezeStatus::Optimal);
    let mut p = pre.clone();
    for i in 0..pre.frames.len() {
        let f = &opt.f_int[3 * i..3 * i + 3];
        p.state.f_o[i] = pre.frames[i].rotation * Vector3::new(f[0], f[1], f[2]);
    }
    let rod = fe(&g);
    let mut checked = 0;
    for (j, d) in dirs.iter().enumerate() {
        if opt.binding[j].kind != ConstraintKind::Stress {
            continue;
        }
        let r = alpha_max_linear(&g, &p, &d.direction, &s, &mut ws).unwrap();
        eprintln!(
            "{}: programme alpha {:.9} (closed form {:.9}), alpha_max_linear {:.9}, active {:?}",
            d.name, opt.alpha[j], opt.alpha_linear[j], r.alpha_max, r.active
        );
        assert!(
            r.active.iter().any(|b| b.kind == ConstraintKind::Stress),
            "{:?}",
            r.active
        );
        let want = if rel(opt.alpha[j], opt.margin * d.required) <= 1e-6 {
            opt.alpha[j]
        } else {
            opt.alpha_linear[j]
        };
        assert!(
            rel(r.alpha_max, want) <= 1e-6,
            "alpha_max_linear {} vs programme {want}",
            r.alpha_max
        );
        // The stress at linear mode's limit state, on the rod's measure, is the
        // allowable one.
        let f: Vec<f64> = r.limit.f_c.iter().flatten().copied().collect();
        let sigma = rod.max_stress(&g.object.x0_oc, &pre.frames, &f).stress;
        assert!(rel(sigma, ALLOW) <= 1e-6, "stress at the limit {sigma} Pa");
        checked += 1;
    }
    assert!(
        checked > 0,
        "no direction is stress-limited: {:?}",
        opt.binding
    );
}

#[test]
fn a_very_large_allowable_stress_gives_the_stress_free_optimum() {
    let free_sc = scenario(None);
    let sc = scenario(Some(1e30));
    let s = settings(&sc);
    let dirs = tasks(&sc);
    let free = free_sc.grasp(Some(E_WOOD)).unwrap();
    let g = sc.grasp(Some(E_WOOD)).unwrap();
    let pre = preload(&free, &free_sc.squeeze, &free_sc.q_start, &s).unwrap();
    let mut ws = Workspace::new(&g);
    let a = optimal_squeeze(&free, &pre, &dirs, &s, &mut ws).unwrap();
    let b = optimal_squeeze(&g, &pre, &dirs, &s, &mut ws).unwrap();
    assert_eq!(a.status, SqueezeStatus::Optimal);
    assert_eq!(b.status, a.status);
    assert!(
        rel(b.margin, a.margin) <= 1e-6,
        "margin {} vs stress-free {}",
        b.margin,
        a.margin
    );
    for (x, y) in b.alpha_linear.iter().zip(&a.alpha_linear) {
        assert!(rel(*x, *y) <= 1e-5, "alpha_linear {x} vs {y}");
    }
    assert!(b.binding.iter().all(|k| k.kind != ConstraintKind::Stress));
}

/// With an allowable stress of 5 MPa and every internal push at least 10 N, no squeeze
/// exists: the two supports at x = +-0.1 m, pushing >= 10 N, need C_1 to push >= 20 N
/// and bend the section at O by >= 1 N m (the pads' tangential forces, mu = 0.5 of
/// the normal, move it by <= 0.005 m x 5 N = 0.025 N m), i.e. >= 9.9 MPa. Without the
/// stress limit the preload itself (10 / 20 / 10 N) satisfies the floor.
#[test]
fn a_squeeze_floor_the_allowable_stress_cannot_carry_is_infeasible() {
    let sc = scenario(Some(5e6));
    let s = settings(&sc);
    let dirs = tasks(&sc);
    let g = sc.grasp(Some(E_WOOD)).unwrap();
    let pre = preload(&g, &sc.squeeze, &sc.q_start, &s).unwrap();
    let mut ws = Workspace::new(&g);
    let floor = SqueezeOptions {
        min_push: 10.0,
        ..SqueezeOptions::default()
    };
    let r = optimal_squeeze_with(&g, &pre, &dirs, &s, &floor, &mut ws).unwrap();
    match &r.status {
        SqueezeStatus::Infeasible(Infeasibility::NoSqueeze { reason }) => {
            assert!(reason.contains("allowable stress"), "reason: {reason}")
        }
        other => panic!("{other:?}"),
    }
    let free_sc = scenario(None);
    let free = free_sc.grasp(Some(E_WOOD)).unwrap();
    let ok = optimal_squeeze_with(&free, &pre, &dirs, &s, &floor, &mut ws).unwrap();
    assert!(ok.status.has_solution(), "{:?}", ok.status);
}
