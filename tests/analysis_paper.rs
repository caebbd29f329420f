//! Issue 3 on the paper's case study (`examples/paper_table1.toml`: the 10 mm beam held
//! by `robots/paper_hand`, squeezed 20 / 10 / 10 N, E = 15 and 69 GPa, the six
//! directions of eq. 26). Every test checks the analysis against something it does not
//! compute itself:
//!
//! * linear mode (closed form) against the continuation with geometry updates off;
//! * the rigid-object result and the 1/E asymptotics of a stiff beam;
//! * the equilibrium residual recomputed here from the returned state;
//! * the continuation's own convergence (step tolerance, observed order of the integrator);
//! * the exact mirror symmetry of hand and grasp (robots/README.md);
//! * the energy quadratic solved here with the textbook compliances of eq. 22;
//! * mu monotonicity (the quasi-static path does not depend on mu);
//! * bad scenario files, which must fail naming the file and the field.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use graspwell::Error;
use graspwell::analysis::{
    AlphaMax, ConstraintKind, Direction, Grasp, Preloaded, Settings, State, Stepping, Workspace,
    alpha_max, alpha_max_linear, integrate_to, preload,
};
use graspwell::io::{Scenario, load_scenario};
use graspwell::object::ObjectModel;
use graspwell::study::evaluate_table;
use nalgebra::Vector3;

// ---------------------------------------------------------------------------------
// Helpers.
// ---------------------------------------------------------------------------------

fn crate_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn paper_path() -> PathBuf {
    crate_root().join("examples/paper_table1.toml")
}

fn paper() -> Scenario {
    load_scenario(&paper_path()).expect("the Table 1 scenario loads")
}

/// The Young moduli of the scenario's columns (Pa): 15 and 69 GPa.
fn moduli(sc: &Scenario) -> Vec<f64> {
    let e: Vec<f64> = sc
        .variants
        .iter()
        .map(|v| v.young_modulus.expect("beam variant"))
        .collect();
    assert_eq!(e, vec![15.0e9, 69.0e9], "the scenario's two columns");
    e
}

/// The grasp at Young modulus `e` and its preload.
fn preloaded<'s>(sc: &'s Scenario, e: f64, settings: &Settings) -> (Grasp<'s>, Preloaded) {
    let g = sc.grasp(Some(e)).expect("grasp");
    let pre = preload(&g, &sc.squeeze, &sc.q_start, settings).expect("preload");
    (g, pre)
}

/// The same contacts, hand, gains and friction on a rigid object.
fn rigid_preloaded<'s>(sc: &'s Scenario, settings: &Settings) -> (Grasp<'s>, Preloaded) {
    let mut g = sc.grasp(None).expect("grasp");
    g.object = ObjectModel::rigid(sc.x0_oc.clone());
    let pre = preload(&g, &sc.squeeze, &sc.q_start, settings).expect("preload");
    (g, pre)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn direction(sc: &Scenario, name: &str) -> Direction {
    sc.directions
        .iter()
        .find(|d| d.name == name)
        .unwrap_or_else(|| panic!("direction {name} in the scenario"))
        .direction
}

/// The contact index of a finger by name.
fn contact_of(sc: &Scenario, finger: &str) -> usize {
    (0..sc.fingers.len())
        .find(|&c| sc.hand.model.fingers[sc.fingers[c]].name == finger)
        .unwrap_or_else(|| panic!("finger {finger} has a contact"))
}

/// Mirror image in the plane x = 0 (of W, which is O's: R_WO = I, p_WO on the plane): a
/// force (f_x, f_y, f_z) maps to (-f_x, f_y, f_z), a moment (a pseudo-vector) to
/// (m_x, -m_y, -m_z).
fn mirror(d: &Direction) -> Direction {
    let w = d.wrench_w;
    Direction::wrench([-w[0], w[1], w[2], w[3], -w[4], -w[5]])
}

/// Largest force norm in a list of contact forces (N).
fn max_norm(f: &[Vector3<f64>]) -> f64 {
    f.iter().map(|v| v.norm()).fold(0.0, f64::max)
}

/// The equilibrium residual |G f + w_ext,O| / |w_ext,O| of a state, computed here from
/// scratch: the load in O from the state's pose (world-fixed load), the contact points
/// from the object model at the state's forces, and the wrench of the contact forces
/// (F_i; p_OCi x F_i) summed by hand.
fn residual_rel(g: &Grasp, dir: &Direction, s: &State) -> f64 {
    let r_ow = s.x_wo.rotation.inverse();
    let d = dir.wrench_w;
    let wf = r_ow * Vector3::new(d[0], d[1], d[2]) * s.alpha;
    let wm = r_ow * Vector3::new(d[3], d[4], d[5]) * s.alpha;
    let mut frames = g.object.x0_oc.clone();
    g.object.contact_frames(&s.f_o, &wf, &mut frames);
    let (mut rf, mut rm) = (wf, wm);
    for (x, f) in frames.iter().zip(&s.f_o) {
        rf += f;
        rm += x.translation.vector.cross(f);
    }
    (rf.norm_squared() + rm.norm_squared()).sqrt() / (wf.norm_squared() + wm.norm_squared()).sqrt()
}

// ---------------------------------------------------------------------------------
// 1. Linear mode against the continuation with geometry updates off.
// ---------------------------------------------------------------------------------

/// With G, J, K frozen the path is exactly f_0 + alpha df_1, so the continuation's only
/// error is the final bracket (width <= alpha_tolerance * alpha, alpha_max its feasible
/// end): it must sit within the tolerance below the closed form, with the same binding
/// constraint. Checked at the scenario's tolerance (1e-6) and at 1e-10, so that a loose
/// tolerance cannot hide a discrepancy.
#[test]
fn linear_mode_equals_the_continuation_without_geometry_updates() {
    let sc = paper();
    for e in moduli(&sc) {
        let (g, pre) = preloaded(&sc, e, &sc.settings);
        let mut ws = Workspace::new(&g);
        for tol in [sc.settings.alpha_tolerance, 1e-10] {
            let s = Settings {
                alpha_tolerance: tol,
                ..sc.settings
            };
            let frozen = Settings {
                update_geometry: false,
                ..s
            };
            for d in &sc.directions {
                let lin = alpha_max_linear(&g, &pre, &d.direction, &s, &mut ws).unwrap();
                let cont = alpha_max(&g, &pre, &d.direction, &frozen, &mut ws).unwrap();
                let (a_l, a_c) = (lin.alpha_max, cont.alpha_max);
                println!(
                    "E {e:e}, {}, alpha_tolerance {tol:e}: linear {a_l}, frozen continuation {a_c} (rel {:.2e})",
                    d.name,
                    rel(a_c, a_l)
                );
                assert!(a_l > 0.0 && lin.binding.kind != ConstraintKind::Cap);
                assert!(
                    (a_l - a_c).abs() <= tol * a_l + 1e-12 * a_l,
                    "E {e:e}, {}: linear {a_l} vs frozen continuation {a_c}: rel {:.3e} > tolerance {tol:e}",
                    d.name,
                    rel(a_c, a_l)
                );
                // The feasible end of the bracket never lies beyond the true crossing.
                assert!(a_c <= a_l * (1.0 + 1e-12), "E {e:e}, {}", d.name);
                assert_eq!(lin.binding, cont.binding, "E {e:e}, {}", d.name);
                // The limit states are the same point of the same straight path.
                for (fl, fc) in lin.limit.f_c.iter().zip(&cont.limit.f_c) {
                    for k in 0..3 {
                        assert!(
                            (fl[k] - fc[k]).abs() <= 1e-9 + 10.0 * tol * 20.0,
                            "E {e:e}, {}: forces {fl:?} vs {fc:?}",
                            d.name
                        );
                    }
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------
// 2. Rigid limit.
// ---------------------------------------------------------------------------------

/// A beam of modulus E differs from the rigid object by terms of order 1/E (the object
/// compliance C_obj ~ 1/E in C, the contact displacements and the frame rotations ~ 1/E),
/// so (alpha(E) - alpha_rigid) E tends to a constant. From 1e13 to 1e15 Pa the relative
/// difference is 1e-4 .. 1e-6; to see 5 % of it at 1e15 Pa, numerical errors must stay
/// well below 1e-8 relative. Hence alpha_tolerance 1e-10 (the bracket) and step_tolerance
/// 1e-8 (the integrator's error, far below 1e-9 relative on alpha_max at that setting,
/// tests/accuracy_tight.rs); the default
/// 1e-6 bracket would swamp the effect.
///
/// (-s, 0, -s) is a direction with a clearly nonzero difference (-7 % at 15 GPa; the axial
/// directions differ by only 0.2 %).
#[test]
fn alpha_max_tends_to_the_rigid_result_as_one_over_e() {
    let sc = paper();
    let s = Settings {
        alpha_tolerance: 1e-10,
        step_tolerance: 1e-8,
        ..sc.settings
    };
    let dir = direction(&sc, "(-s, 0, -s)");
    let (rg, rpre) = rigid_preloaded(&sc, &s);
    let mut rws = Workspace::new(&rg);
    let rigid_c = alpha_max(&rg, &rpre, &dir, &s, &mut rws).unwrap().alpha_max;
    let rigid_l = alpha_max_linear(&rg, &rpre, &dir, &s, &mut rws)
        .unwrap()
        .alpha_max;
    let es = [1e13, 1e14, 1e15];
    let mut consts = Vec::new();
    for &e in &es {
        let (g, pre) = preloaded(&sc, e, &s);
        let mut ws = Workspace::new(&g);
        let a_c = alpha_max(&g, &pre, &dir, &s, &mut ws).unwrap().alpha_max;
        let a_l = alpha_max_linear(&g, &pre, &dir, &s, &mut ws)
            .unwrap()
            .alpha_max;
        let (rc, rl) = ((a_c - rigid_c) / rigid_c, (a_l - rigid_l) / rigid_l);
        // Clearly resolved: far above the 1e-10 numerical level.
        assert!(
            rc.abs() > 1e-7 && rl.abs() > 1e-7,
            "E {e:e}: the difference to the rigid object ({rc:.3e}, linear {rl:.3e}) is not resolved"
        );
        if e == 1e15 {
            assert!(
                rc.abs() < 1e-5 && rl.abs() < 1e-5,
                "E 1e15: relative difference to rigid {rc:.3e} (linear {rl:.3e}) >= 1e-5"
            );
        }
        println!(
            "E {e:e}: relative difference to rigid {rc:.4e} (linear {rl:.4e}), times E {:.5e} (linear {:.5e}) N Pa",
            (a_c - rigid_c) * e,
            (a_l - rigid_l) * e
        );
        consts.push(((a_c - rigid_c) * e, (a_l - rigid_l) * e));
    }
    for (k, name) in [(0usize, "continuation"), (1, "linear")] {
        let c: Vec<f64> = consts
            .iter()
            .map(|p| if k == 0 { p.0 } else { p.1 })
            .collect();
        let (lo, hi) = (
            c.iter().copied().fold(f64::INFINITY, f64::min),
            c.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        );
        assert!(
            lo * hi > 0.0 && (hi - lo).abs() <= 0.05 * lo.abs().min(hi.abs()),
            "{name}: (alpha(E) - alpha_rigid) E = {c:?} over E = {es:?} is not constant within 5 %"
        );
    }
}

// ---------------------------------------------------------------------------------
// 3. Equilibrium along the path.
// ---------------------------------------------------------------------------------

/// The residual r = G f + w_ext,O is fed back at every step, so it stays at round-off:
/// below 1e-9 of the load along every path of the case study, as reported by
/// `integrate_to` (adaptive) and by alpha_max's limit state (the largest residual along
/// its path, including the state at the limit it reports), and as recomputed here from the
/// state `integrate_to` returns. Every violation is collected before failing, so that one
/// bad path does not hide the others.
#[test]
fn equilibrium_residual_stays_below_1e_minus_9_of_the_load() {
    let sc = paper();
    let mut bad = Vec::new();
    for e in moduli(&sc) {
        let (g, pre) = preloaded(&sc, e, &sc.settings);
        let mut ws = Workspace::new(&g);
        for d in &sc.directions {
            let r = alpha_max(&g, &pre, &d.direction, &sc.settings, &mut ws).unwrap();
            let (state, max_rel) = integrate_to(
                &g,
                &pre,
                &d.direction,
                r.alpha_max,
                &sc.settings,
                Stepping::Adaptive,
                &mut ws,
            )
            .unwrap();
            assert_eq!(state.alpha, r.alpha_max);
            let mine = residual_rel(&g, &d.direction, &state);
            for (what, v) in [
                ("integrate_to's largest residual", max_rel),
                ("residual recomputed at integrate_to's end state", mine),
                (
                    "alpha_max's limit.max_residual_rel",
                    r.limit.max_residual_rel,
                ),
            ] {
                // Written so that a NaN counts as a violation.
                if v.is_nan() || v > 1e-9 {
                    bad.push(format!(
                        "E {e:e}, {} (alpha_max {}, step tolerance {:e}): {what} {v:.3e} > 1e-9 \
                         (absolute {:.3e} N)",
                        d.name,
                        r.alpha_max,
                        sc.settings.step_tolerance,
                        v * r.alpha_max * d.direction.wrench_w.norm()
                    ));
                }
            }
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

// ---------------------------------------------------------------------------------
// 4. Convergence.
// ---------------------------------------------------------------------------------

/// Tightening the step tolerance from the default to the tightest allowed (1e-10)
/// changes alpha_max by < 1e-6 relative. The bracket is set to 1e-10 so that what is
/// measured is the integration error, not the location tolerance (which at its default
/// 1e-6 would alone move alpha_max by up to 1e-6).
#[test]
fn alpha_max_converges_as_the_step_tolerance_tightens() {
    let sc = paper();
    let default_step = Settings::default().step_tolerance;
    assert_eq!(sc.settings.step_tolerance, default_step);
    let coarse = Settings {
        alpha_tolerance: 1e-10,
        ..sc.settings
    };
    let fine = Settings {
        step_tolerance: 1e-10,
        ..coarse
    };
    for e in moduli(&sc) {
        let (mut paths, mut other_steps) = (0, 0);
        let (g, pre) = preloaded(&sc, e, &sc.settings);
        let mut ws = Workspace::new(&g);
        for d in &sc.directions {
            let a = alpha_max(&g, &pre, &d.direction, &coarse, &mut ws).unwrap();
            let b = alpha_max(&g, &pre, &d.direction, &fine, &mut ws).unwrap();
            println!(
                "E {e:e}, {}: alpha_max {} ({} steps, {} evaluations) -> {} ({} steps, {} evaluations): {:.2e}",
                d.name,
                a.alpha_max,
                a.steps,
                a.evaluations,
                b.alpha_max,
                b.steps,
                b.evaluations,
                rel(a.alpha_max, b.alpha_max)
            );
            assert!(
                rel(a.alpha_max, b.alpha_max) < 1e-6,
                "E {e:e}, {}: step tolerance {default_step:e} -> {:e} moves alpha_max {} -> {} ({:.3e})",
                d.name,
                fine.step_tolerance,
                a.alpha_max,
                b.alpha_max,
                rel(a.alpha_max, b.alpha_max)
            );
            assert_eq!(a.binding, b.binding, "E {e:e}, {}", d.name);
            paths += 1;
            other_steps += usize::from(b.steps != a.steps || b.evaluations != a.evaluations);
        }
        // The comparison means something: the tighter tolerance took other steps on
        // some paths of each modulus. (Not on all: where the path is nearly straight,
        // both take the one step to just past the crossing that the probe predicts,
        // its error estimate below 1e-10; that the estimate can be trusted there is
        // the fifth-order test below, and tests/accuracy_tight.rs.)
        println!("E {e:e}: {other_steps} of {paths} paths took other steps at 1e-10");
        assert!(other_steps >= 2, "E {e:e}: {other_steps} of {paths}");
    }
}

/// The integrator (the Dormand-Prince 5(4) pair, docs/model.md section 2.6) is fifth
/// order: with fixed steps n = 1, 2, 4 to the same alpha (0.9 alpha_max, inside the
/// feasible part of the path), the difference of successive final contact forces
/// shrinks by 32 (observed order log2 of the ratio in [4.5, 5.5]) on every path curved
/// enough to resolve above round-off (at least the two diagonal directions that turn
/// the object most, at every modulus; all four at 15 GPa). Kutta's
/// third-order method would give 3, Heun's 2. The paper's paths are so nearly straight
/// that one step already lands within 4e-11 N of two, so only the coarsest pair is
/// measured.
#[test]
fn the_integrator_is_fifth_order() {
    let sc = paper();
    let mut total = 0;
    let ns = [1usize, 2, 4];
    for e in moduli(&sc) {
        let (g, pre) = preloaded(&sc, e, &sc.settings);
        let mut ws = Workspace::new(&g);
        let mut measured = 0;
        for d in &sc.directions {
            let target = 0.9
                * alpha_max(&g, &pre, &d.direction, &sc.settings, &mut ws)
                    .unwrap()
                    .alpha_max;
            let finals: Vec<Vec<Vector3<f64>>> = ns
                .iter()
                .map(|&n| {
                    let (s, _) = integrate_to(
                        &g,
                        &pre,
                        &d.direction,
                        target,
                        &sc.settings,
                        Stepping::Fixed(n),
                        &mut ws,
                    )
                    .unwrap();
                    assert_eq!(s.alpha, target);
                    s.f_o
                })
                .collect();
            let diffs: Vec<f64> = finals
                .windows(2)
                .map(|w| {
                    w[0].iter()
                        .zip(&w[1])
                        .map(|(a, b)| (a - b).norm_squared())
                        .sum::<f64>()
                        .sqrt()
                })
                .collect();
            // Above round-off (~1e-14 N on 20 N) by ten times, so the ratio is
            // meaningful. The axial directions' paths are straight to round-off at one
            // step: those are counted, not measured.
            if diffs[1] <= 5e-15 * max_norm(&pre.state.f_o) {
                println!("E {e:e}, {}: differences {diffs:?} at round-off", d.name);
                continue;
            }
            measured += 1;
            let orders: Vec<f64> = diffs.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
            println!(
                "E {e:e}, {}: differences {} N, observed orders {orders:.4?}",
                d.name,
                diffs
                    .iter()
                    .map(|x| format!("{x:.3e}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            for &order in &orders {
                assert!(
                    (4.5..=5.5).contains(&order),
                    "E {e:e}, {}: observed order {order:.3} (differences {diffs:?})",
                    d.name
                );
            }
        }
        // The diagonal directions of eq. 26 that turn the object most at least.
        assert!(
            measured >= 2,
            "E {e:e}: only {measured} of {} directions resolved above round-off",
            sc.directions.len()
        );
        total += measured;
    }
    assert!(total >= 6, "only {total} paths resolved above round-off");
}

// ---------------------------------------------------------------------------------
// 5. Mirror symmetry.
// ---------------------------------------------------------------------------------

/// Hand and grasp are exactly mirror-symmetric in the plane x = 0 (robots/README.md: f3
/// is f2's mirror image, f1 lies in the plane), so a direction and its mirror image give
/// the same alpha_max, and the binding contacts are mirror images (f2 <-> f3, f1 <-> f1)
/// with mirrored forces (normal forces and tangential magnitudes equal).
#[test]
fn mirrored_directions_give_equal_alpha_max_and_mirrored_binding_contacts() {
    let sc = paper();
    // The premise: the object frame is on the mirror plane and the contacts are mirror
    // images of each other.
    assert_eq!(sc.x_wo.translation.vector.x, 0.0);
    assert_eq!(sc.x_wo.rotation.angle(), 0.0);
    let n = sc.fingers.len();
    let mirror_contact: Vec<usize> = (0..n)
        .map(|c| {
            let p = sc.x0_oc[c].translation.vector;
            (0..n)
                .find(|&k| {
                    let q = sc.x0_oc[k].translation.vector;
                    (q - Vector3::new(-p.x, p.y, p.z)).norm() < 1e-15
                })
                .expect("every contact has a mirror image")
        })
        .collect();
    let (c1, c2, c3) = (
        contact_of(&sc, "f1"),
        contact_of(&sc, "f2"),
        contact_of(&sc, "f3"),
    );
    assert_eq!(
        (mirror_contact[c1], mirror_contact[c2], mirror_contact[c3]),
        (c1, c3, c2)
    );
    // The three mirrored pairs of Table 1.
    let pairs = [
        ("(-s, 0, -s)", "(s, 0, -s)"),
        ("(s, 0, s)", "(-s, 0, s)"),
        ("(-1, 0, 0)", "(1, 0, 0)"),
    ];
    for (a, b) in pairs {
        let m = mirror(&direction(&sc, a));
        assert!(
            (m.wrench_w - direction(&sc, b).wrench_w).norm() < 1e-15,
            "{b} is the mirror image of {a}"
        );
    }
    let tol = sc.settings.alpha_tolerance;
    for e in moduli(&sc) {
        let (g, pre) = preloaded(&sc, e, &sc.settings);
        let mut ws = Workspace::new(&g);
        let f_scale = max_norm(&pre.state.f_o);
        for (a, b) in pairs {
            let (da, db) = (direction(&sc, a), direction(&sc, b));
            type Eval = fn(
                &Grasp,
                &Preloaded,
                &Direction,
                &Settings,
                &mut Workspace,
            ) -> graspwell::Result<AlphaMax>;
            for (mode, eval) in [
                ("continuation", alpha_max as Eval),
                ("linear", alpha_max_linear as Eval),
            ] {
                let ra = eval(&g, &pre, &da, &sc.settings, &mut ws).unwrap();
                let rb = eval(&g, &pre, &db, &sc.settings, &mut ws).unwrap();
                let what = format!("E {e:e}, {mode}, {a} vs {b}");
                println!(
                    "{what}: {} vs {} ({:.2e}), binding {:?} vs {:?}",
                    ra.alpha_max,
                    rb.alpha_max,
                    rel(ra.alpha_max, rb.alpha_max),
                    ra.binding,
                    rb.binding
                );
                assert!(
                    rel(ra.alpha_max, rb.alpha_max) <= 3.0 * tol,
                    "{what}: alpha_max {} vs {} ({:.3e})",
                    ra.alpha_max,
                    rb.alpha_max,
                    rel(ra.alpha_max, rb.alpha_max)
                );
                assert_eq!(ra.binding.kind, rb.binding.kind, "{what}");
                let (ca, cb) = (ra.binding.contact, rb.binding.contact);
                assert!(ca.is_some(), "{what}: binding {:?}", ra.binding);
                assert_eq!(
                    ca.map(|c| mirror_contact[c]),
                    cb,
                    "{what}: binding contacts"
                );
                // Mirrored limit states: contact c at a is contact mirror(c) at b. The two
                // alphas differ by up to the tolerance, so the forces by about as much.
                for (c, &mc) in mirror_contact.iter().enumerate() {
                    let (fa, fb) = (ra.limit.f_c[c], rb.limit.f_c[mc]);
                    let (ta, tb) = (fa[0].hypot(fa[1]), fb[0].hypot(fb[1]));
                    assert!(
                        (fa[2] - fb[2]).abs() <= 1e-4 * f_scale
                            && (ta - tb).abs() <= 1e-4 * f_scale,
                        "{what}: contact {c} {fa:?} vs mirror {fb:?}"
                    );
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------
// 6. Energy.
// ---------------------------------------------------------------------------------

/// Axial positions of the contacts (m): x_1 = 0 (C_1, f1, the load), x_2 = -0.1 and
/// x_3 = +0.1 (supports, f2 and f3), and the beam diameter 0.01 m, as written in
/// examples/paper_table1.toml.
const X: [(&str, f64); 3] = [("f1", 0.0), ("f2", -0.1), ("f3", 0.1)];
const DIAMETER: f64 = 0.01;

/// The beam's local compliances along the contact normals, per contact index (m/N),
/// written out from eq. 22 (docs/model.md section 3) with a = x_1 - x_2, L = x_3 - x_2 and
/// J_z = pi d^4 / 64:
///   k_1^-1 = a^2 (L-a)^2 / (6 L E J_z),  k_2^-1 = a^2 (L-a) / (6 E J_z),
///   k_3^-1 = a (L-a)^2 / (6 E J_z).
/// The tangential compliance is zero (eq. 24), so only the normal forces store energy.
fn beam_compliances(sc: &Scenario, e: f64) -> Vec<f64> {
    for (finger, x) in X {
        let c = contact_of(sc, finger);
        assert_eq!(sc.x0_oc[c].translation.vector.x, x, "{finger}'s contact");
    }
    let (x1, x2, x3) = (X[0].1, X[1].1, X[2].1);
    let (a, l) = (x1 - x2, x3 - x2);
    let ej = e * PI * DIAMETER.powi(4) / 64.0;
    let mut k = vec![0.0; 3];
    k[contact_of(sc, "f1")] = a * a * (l - a) * (l - a) / (6.0 * l * ej);
    k[contact_of(sc, "f2")] = a * a * (l - a) / (6.0 * ej);
    k[contact_of(sc, "f3")] = a * (l - a) * (l - a) / (6.0 * ej);
    k
}

/// 1/2 sum_i k_i^-1 f_iz^2 (J).
fn energy(k: &[f64], fz: &[f64]) -> f64 {
    0.5 * k.iter().zip(fz).map(|(k, f)| k * f * f).sum::<f64>()
}

/// Normal components of forces given as vectors in O, in the preloaded contact frames
/// (the frames linear mode keeps).
fn normal_components(pre: &Preloaded, f_o: &[Vector3<f64>]) -> Vec<f64> {
    pre.frames
        .iter()
        .zip(f_o)
        .map(|(x, f)| (x.rotation * Vector3::z()).dot(f))
        .collect()
}

/// In linear mode with only the energy limit active (mu = 1000: no slip; alpha_cap far
/// away), alpha_max is the positive root of 1/2 f(alpha)^T C_obj f(alpha) = E_max,
/// solved here: f(alpha) = f_0 + alpha df_1 with f_0 the preload and df_1 from the path
/// with geometry updates off at alpha = 1 (checked to be a straight line with alpha = 2),
/// C_obj from eq. 22 written out above. E_max = 2 E_0 is reached along (-s, 0, -s) well
/// before the joint effort limits (about 250 N).
#[test]
fn energy_limit_in_linear_mode_is_the_root_of_the_quadratic() {
    let sc = paper();
    let dir = direction(&sc, "(-s, 0, -s)");
    for e in moduli(&sc) {
        let s = Settings {
            alpha_cap: 1e6,
            ..sc.settings
        };
        let frozen = Settings {
            update_geometry: false,
            ..s
        };
        let (mut g, pre) = preloaded(&sc, e, &s);
        g.mu = vec![1000.0; g.n_contacts()];
        let mut ws = Workspace::new(&g);
        let k = beam_compliances(&sc, e);
        let f0 = normal_components(&pre, &pre.state.f_o);
        let at = |alpha: f64, ws: &mut Workspace| {
            let (st, _) =
                integrate_to(&g, &pre, &dir, alpha, &frozen, Stepping::Fixed(1), ws).unwrap();
            normal_components(&pre, &st.f_o)
        };
        let f1 = at(1.0, &mut ws);
        let f2 = at(2.0, &mut ws);
        let df: Vec<f64> = f1.iter().zip(&f0).map(|(a, b)| a - b).collect();
        for i in 0..3 {
            assert!(
                (f2[i] - f0[i] - 2.0 * df[i]).abs() <= 1e-12 * max_norm(&pre.state.f_o),
                "E {e:e}: the frozen path is not straight at contact {i}"
            );
        }
        let e0 = energy(&k, &f0);
        let e_max = 2.0 * e0;
        // E(alpha) = E_0 + B alpha + A alpha^2.
        let qa = 0.5 * k.iter().zip(&df).map(|(k, d)| k * d * d).sum::<f64>();
        let qb = k
            .iter()
            .zip(&f0)
            .zip(&df)
            .map(|((k, f), d)| k * f * d)
            .sum::<f64>();
        let qc = e0 - e_max;
        assert!(qa > 0.0);
        let root = (-qb + (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
        assert!(root > 0.0);

        g.object.e_max = e_max;
        let lin = alpha_max_linear(&g, &pre, &dir, &s, &mut ws).unwrap();
        println!(
            "E {e:e}: E_0 {e0:.6e} J, E_max {e_max:.6e} J, root {root}, linear alpha_max {} ({:.2e}), binding {:?}",
            lin.alpha_max,
            rel(lin.alpha_max, root),
            lin.binding
        );
        assert_eq!(lin.binding.kind, ConstraintKind::Energy, "E {e:e}");
        assert!(
            rel(lin.alpha_max, root) <= 1e-9,
            "E {e:e}: linear alpha_max {} vs root of the energy quadratic {root} ({:.3e})",
            lin.alpha_max,
            rel(lin.alpha_max, root)
        );
        assert!(
            rel(lin.limit.energy, e_max) <= 1e-9,
            "E {e:e}: energy at the limit {} vs E_max {e_max}",
            lin.limit.energy
        );
        // The continuation without geometry updates finds the same crossing.
        let cont = alpha_max(&g, &pre, &dir, &frozen, &mut ws).unwrap();
        assert_eq!(cont.binding.kind, ConstraintKind::Energy, "E {e:e}");
        assert!(
            rel(cont.alpha_max, root) <= s.alpha_tolerance,
            "E {e:e}: frozen continuation {} vs root {root}",
            cont.alpha_max
        );
    }
}

/// A preload storing more than E_max gives alpha_max = 0 for the energy, in both modes;
/// one storing just less does not. The preload energy 1/2 sum k_i^-1 f_iz^2 is computed
/// here (eq. 22 compliances, the preload's normal forces), so the threshold pins the
/// library's energy to this one within 1e-6.
#[test]
fn a_preload_above_e_max_gives_zero_with_the_energy_reason() {
    let sc = paper();
    for e in moduli(&sc) {
        let (mut g, pre) = preloaded(&sc, e, &sc.settings);
        let k = beam_compliances(&sc, e);
        let fz: Vec<f64> = (0..3).map(|i| pre.f_c[3 * i + 2]).collect();
        let e0 = energy(&k, &fz);
        let mut ws = Workspace::new(&g);
        for d in &sc.directions {
            g.object.e_max = e0 * (1.0 - 1e-6);
            let c = alpha_max(&g, &pre, &d.direction, &sc.settings, &mut ws).unwrap();
            let l = alpha_max_linear(&g, &pre, &d.direction, &sc.settings, &mut ws).unwrap();
            for (mode, r) in [("continuation", &c), ("linear", &l)] {
                assert_eq!(r.alpha_max, 0.0, "E {e:e}, {}, {mode}", d.name);
                assert_eq!(
                    r.binding.kind,
                    ConstraintKind::Energy,
                    "E {e:e}, {}, {mode}",
                    d.name
                );
            }
            g.object.e_max = e0 * (1.0 + 1e-6);
            let c = alpha_max(&g, &pre, &d.direction, &sc.settings, &mut ws).unwrap();
            let l = alpha_max_linear(&g, &pre, &d.direction, &sc.settings, &mut ws).unwrap();
            assert!(
                c.alpha_max > 0.0 && l.alpha_max > 0.0,
                "E {e:e}, {}: E_max just above the preload energy {e0:.6e} J gives {} / {}",
                d.name,
                c.alpha_max,
                l.alpha_max
            );
        }
    }
}

// ---------------------------------------------------------------------------------
// 7. mu monotonicity.
// ---------------------------------------------------------------------------------

/// The quasi-static path does not depend on mu (the friction cones only constrain it), and
/// a larger mu only widens every cone, so alpha_max never decreases as mu grows. Where
/// friction binds at the smaller mu it strictly increases, and at the limit the binding
/// contact is on its cone, |f_t| = mu f_z.
#[test]
fn alpha_max_never_decreases_when_mu_grows() {
    let sc = paper();
    let scales = [0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 8.0];
    let names = ["(-s, 0, -s)", "(s, 0, s)", "(1, 0, 0)"];
    let s = Settings {
        alpha_cap: 1e5,
        ..sc.settings
    };
    let tol = s.alpha_tolerance;
    type Eval = fn(
        &Grasp,
        &Preloaded,
        &Direction,
        &Settings,
        &mut Workspace,
    ) -> graspwell::Result<AlphaMax>;
    for e in moduli(&sc) {
        for (mode, eval) in [
            ("continuation", alpha_max as Eval),
            ("linear", alpha_max_linear as Eval),
        ] {
            let mut results: Vec<Vec<AlphaMax>> = vec![Vec::new(); names.len()];
            for &m in &scales {
                let mut g = sc.grasp(Some(e)).unwrap();
                g.mu = sc.mu.iter().map(|mu| mu * m).collect();
                let pre = preload(&g, &sc.squeeze, &sc.q_start, &s).unwrap();
                let f_scale = max_norm(&pre.state.f_o);
                let mut ws = Workspace::new(&g);
                for (k, name) in names.iter().enumerate() {
                    let r = eval(&g, &pre, &direction(&sc, name), &s, &mut ws).unwrap();
                    if r.binding.kind == ConstraintKind::Friction {
                        let c = r.binding.contact.unwrap();
                        let f = r.limit.f_c[c];
                        let slack = g.mu[c] * f[2] - f[0].hypot(f[1]);
                        assert!(
                            (-1e-9..=1e-4 * f_scale).contains(&slack),
                            "E {e:e}, {mode}, {name}, mu x{m}: binding contact {c} is {slack:.3e} N inside its cone"
                        );
                    }
                    results[k].push(r);
                }
            }
            for (k, name) in names.iter().enumerate() {
                let a: Vec<f64> = results[k].iter().map(|r| r.alpha_max).collect();
                for j in 1..a.len() {
                    let what = format!(
                        "E {e:e}, {mode}, {name}: mu x{} -> x{}: alpha_max {:?}",
                        scales[j - 1],
                        scales[j],
                        a
                    );
                    assert!(a[j] >= a[j - 1] * (1.0 - 2.0 * tol), "{what}");
                    if results[k][j - 1].binding.kind == ConstraintKind::Friction {
                        assert!(a[j] > a[j - 1] * (1.0 + 10.0 * tol), "{what}");
                    }
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------
// 8. Bad input.
// ---------------------------------------------------------------------------------

/// Write a copy of the Table 1 scenario with `edits` (each `from` must occur exactly
/// once) to a temporary file `name`.toml; the hand path is made absolute.
fn variant_file(name: &str, edits: &[(&str, &str)]) -> PathBuf {
    let mut text = std::fs::read_to_string(paper_path()).unwrap();
    let hand = crate_root().join("robots/paper_hand.toml");
    let mut all = vec![(
        "hand = \"../robots/paper_hand.toml\"".to_string(),
        format!("hand = '{}'", hand.display()),
    )];
    all.extend(edits.iter().map(|(a, b)| (a.to_string(), b.to_string())));
    for (from, to) in &all {
        assert_eq!(
            text.matches(from.as_str()).count(),
            1,
            "'{from}' occurs once in the scenario"
        );
        text = text.replace(from.as_str(), to);
    }
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("analysis_paper");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// The error must be bad input (exit code 2) and its message must name the file and
/// one of `fields`.
fn assert_names_file_and_field(err: &Error, path: &Path, fields: &[&str]) {
    let msg = err.to_string();
    assert_eq!(err.exit_code(), 2, "bad input: {msg}");
    assert!(
        msg.contains(&path.display().to_string()),
        "the message does not name the file {}: {msg}",
        path.display()
    );
    assert!(
        fields.iter().any(|f| msg.contains(f)),
        "the message does not name the field (one of {fields:?}): {msg}"
    );
}

/// `load_scenario` rejects the edited file naming the file and `field` (also as the
/// error's field).
fn rejected_at_load(name: &str, edits: &[(&str, &str)], field: &str) {
    let path = variant_file(name, edits);
    let err = load_scenario(&path).expect_err(&format!("{name}: must be rejected"));
    assert_names_file_and_field(&err, &path, &[field]);
    match &err {
        Error::Input { field: f, .. } => assert_eq!(f, field, "{name}"),
        other => panic!("{name}: expected an input error, got {other:?}"),
    }
}

const AXIAL_FORCE: &str = "force = [1.0, 0.0, 0.0]";
const MODULI: &str = "young_modulus = [15.0e9, 69.0e9]";
const DIAMETER_LINE: &str = "diameter = 0.01 ";

#[test]
fn a_zero_or_non_finite_direction_is_rejected() {
    for (name, force) in [
        ("dir_zero", "force = [0.0, 0.0, 0.0]"),
        ("dir_nan", "force = [nan, 0.0, 0.0]"),
        ("dir_inf", "force = [1.0, inf, 0.0]"),
    ] {
        // (1, 0, 0) is the fourth direction of the file.
        rejected_at_load(name, &[(AXIAL_FORCE, force)], "direction[3]");
    }
}

#[test]
fn a_young_modulus_that_is_not_positive_is_rejected() {
    rejected_at_load(
        "e_zero",
        &[(MODULI, "young_modulus = [0.0, 69.0e9]")],
        "object.young_modulus[0]",
    );
    rejected_at_load(
        "e_negative",
        &[(MODULI, "young_modulus = [15.0e9, -69.0e9]")],
        "object.young_modulus[1]",
    );
}

#[test]
fn a_diameter_that_is_not_positive_is_rejected() {
    rejected_at_load(
        "d_zero",
        &[(DIAMETER_LINE, "diameter = 0.0 ")],
        "object.diameter",
    );
    rejected_at_load(
        "d_negative",
        &[(DIAMETER_LINE, "diameter = -0.01 ")],
        "object.diameter",
    );
}

#[test]
fn a_contact_off_the_beam_is_rejected() {
    // The beam is 0.3 m long: |x| <= 0.15 m.
    rejected_at_load(
        "x_off_beam",
        &[("finger = \"f3\"\nx = 0.1", "finger = \"f3\"\nx = 0.2")],
        "contact[2].x",
    );
    rejected_at_load(
        "x_just_past_the_end",
        &[("finger = \"f2\"\nx = -0.1", "finger = \"f2\"\nx = -0.1501")],
        "contact[1].x",
    );
}

#[test]
fn an_unknown_material_is_rejected() {
    rejected_at_load(
        "material",
        &[(MODULI, "material = [\"wood\", \"unobtainium\"]")],
        "object.material[1]",
    );
}

#[test]
fn an_energy_limit_that_is_not_positive_is_rejected() {
    for (name, v) in [("e_max_zero", "0.0"), ("e_max_negative", "-1.0")] {
        rejected_at_load(
            name,
            &[(DIAMETER_LINE, &format!("e_max = {v}\n{DIAMETER_LINE}"))],
            "object.e_max",
        );
    }
}

#[test]
fn a_squeeze_pattern_with_no_push_is_rejected() {
    for (name, p) in [
        (
            "pattern_pulls",
            "[0.0, 0.0, -1.0, 0.0, 0.0, -0.5, 0.0, 0.0, -0.5]",
        ),
        (
            "pattern_zero",
            "[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
        ),
    ] {
        rejected_at_load(
            name,
            &[("lambda = 20.0 ", &format!("pattern = {p}\nlambda = 20.0 "))],
            "squeeze.pattern",
        );
    }
}

/// An unreachable contact is only found when the fingers are placed, so the error comes
/// from evaluating the scenario (the library's entry point for a scenario file); it must
/// still name the file and the field to fix (the contact, or the object's position).
#[test]
fn an_unreachable_contact_is_rejected_naming_file_and_field() {
    // The beam 1 m above the palm: the fingers are about 0.115 m long.
    let path = variant_file(
        "unreachable",
        &[("position = [0.0, 0.0, 0.09]", "position = [0.0, 0.0, 1.0]")],
    );
    let sc = load_scenario(&path).expect("the file itself is well formed");
    let err = evaluate_table(&sc).expect_err("the contacts are out of reach");
    assert!(err.to_string().contains("unreachable"), "{err}");
    assert_names_file_and_field(&err, &path, &["contact[", "object.position"]);
}

/// A singular finger configuration, constructed exactly: a beam of diameter 2 mm at
/// p_WO = (0, 0, 0.015) with the supports at x = -+0.08. Every pad centre, p_WC - rho z_WC,
/// then lies on its finger's abduction (j1) axis: f1's pad centre (0, 0.009, 0.015) on
/// f1_j1's axis (the line x = 0, z = 0.015 along y, through (0, 0.065, 0.015)), f2's and
/// f3's (-+0.08, -0.009, 0.015) on f2_j1's and f3_j1's (x = -+0.08, z = 0.015). j1 then
/// does not move the pad centre at all: the pad Jacobian has a zero column and rank 2,
/// whatever the IK's tolerance, and the targets are reachable (flexion of 1 to 2 rad).
#[test]
fn a_singular_finger_configuration_is_rejected_naming_file_and_field() {
    let path = variant_file(
        "singular",
        &[
            (
                "position = [0.0, 0.0, 0.09]",
                "position = [0.0, 0.0, 0.015]",
            ),
            (DIAMETER_LINE, "diameter = 0.002 "),
            ("finger = \"f2\"\nx = -0.1", "finger = \"f2\"\nx = -0.08"),
            ("finger = \"f3\"\nx = 0.1", "finger = \"f3\"\nx = 0.08"),
        ],
    );
    let sc = load_scenario(&path).expect("the file itself is well formed");
    let err = evaluate_table(&sc).expect_err("the fingers are singular");
    assert!(err.to_string().contains("singular"), "{err}");
    assert_names_file_and_field(&err, &path, &["contact[", "object.position"]);
}
