//! Linear mode (`alpha_max_linear`) and the cone programme's closed form for a fixed
//! internal force (`linear_margin`) take their crossings from one closed form
//! (docs/model.md section 2.8), but each builds the linear path its own way: linear
//! mode from the continuation's evaluation (the energy by its per-contact bilinear
//! form, the stress by the rod's own measure at the frozen frames, margins checked at
//! alpha = 0), the programme from its linearised grasp (the energy through C_obj as a
//! matrix, the stress through the section maps, a solver's start tolerance). With the
//! preload's own forces as the fixed internal force, both are the same linear path,
//! so they must give the same alpha_max and the same binding constraint, direction
//! by direction, whichever family binds: checked here on the six public hands and
//! the Franka hand with soft pads (friction, contact, effort), the same hands with
//! their joint limits narrowed about the preload and their efforts lowered (joint
//! limits, efforts), the paper's grasp with an energy limit (energy), and the FE rod
//! with an allowable stress (stress).

use std::path::PathBuf;

use graspwell::analysis::{
    AlphaMax, ConstraintKind, Grasp, LinearMargin, Preloaded, Settings, TaskDirection, Workspace,
    alpha_max_linear, linear_margin, preload,
};
use graspwell::hand::HandModel;
use graspwell::io::{Scenario, parse_scenario};

#[path = "support/hand_scenarios.rs"]
mod hand_scenarios;

fn example(name: &str, edit: impl Fn(String) -> String) -> Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    let text = edit(std::fs::read_to_string(&path).unwrap());
    parse_scenario(&text, &path).unwrap()
}

/// Linear mode and the closed form along every direction of `sc` on grasp `g`;
/// checks they agree and returns the bindings' kinds.
fn compare(
    label: &str,
    sc: &Scenario,
    g: &Grasp,
    pre: &Preloaded,
    settings: &Settings,
) -> Vec<ConstraintKind> {
    let mut ws = Workspace::new(g);
    let tasks: Vec<TaskDirection> = sc.directions_as_task(1.0);
    let closed: LinearMargin = linear_margin(g, pre, &pre.f_c, &tasks, settings, &mut ws).unwrap();
    let mut kinds = Vec::new();
    let mut ties = Vec::new();
    for (j, d) in sc.directions.iter().enumerate() {
        let lin: AlphaMax = alpha_max_linear(g, pre, &d.direction, settings, &mut ws).unwrap();
        let (a, b) = (closed.alpha[j], closed.binding[j]);
        let what = format!(
            "{label} {}: linear mode {} ({:?}), closed form {a} ({b:?})",
            d.name, lin.alpha_max, lin.binding
        );
        assert!(
            (a - lin.alpha_max).abs() <= 1e-9 * lin.alpha_max.abs(),
            "{what}"
        );
        // The same binding, up to ties: linear mode takes the lowest kind among the
        // crossings within alpha_tolerance (relative) of alpha_max, the closed form
        // among those within 1e-9, so where two crossings are that close (a contact
        // letting go exactly where its cone closes) the names may differ; the
        // closed form's is then among linear mode's active constraints.
        if b != lin.binding {
            assert!(lin.active.contains(&b), "{what}, active {:?}", lin.active);
            ties.push(what);
        }
        kinds.push(b.kind);
    }
    for t in &ties {
        eprintln!("tie: {t}");
    }
    kinds
}

/// Grasp and preload of `sc`, the hand optionally replaced.
fn setup<'h>(sc: &'h Scenario, hand: Option<&'h HandModel>) -> (Grasp<'h>, Preloaded) {
    let g = sc.grasp(None).unwrap();
    let pre = preload(&g, &sc.squeeze, &sc.q_start, &sc.settings).unwrap();
    let mut g = g.clone();
    if let Some(h) = hand {
        g.hand = h;
    }
    (g, pre)
}

#[test]
fn linear_mode_and_the_programmes_closed_form_agree_on_every_family() {
    let mut seen: Vec<ConstraintKind> = Vec::new();
    let mut scenarios: Vec<(String, Scenario)> = hand_scenarios::CASES
        .iter()
        .map(|c| (c.file.to_string(), hand_scenarios::scenario(c)))
        .collect();
    scenarios.push(("franka soft".into(), hand_scenarios::franka_soft_scenario()));
    for (label, sc) in &scenarios {
        // As built.
        let (g, pre) = setup(sc, None);
        seen.extend(compare(label, sc, &g, &pre, &sc.settings));
        // Joint limits narrowed to 2e-3 (rad or m) about the preload (even joint
        // variables), efforts lowered to 1.05 times the preload's torques (odd ones):
        // the joints and their motors bind.
        let tau = tau_pre(&g, &pre, &sc.settings);
        let mut hand = sc.hand.model.clone();
        for (k, jv) in hand.joints.iter_mut().enumerate() {
            let q = pre.state.q[k];
            if k % 2 == 0 {
                jv.lower = q - 2e-3;
                jv.upper = q + 2e-3;
            } else if tau[k].abs() > 1e-6 {
                jv.effort = 1.05 * tau[k].abs();
            }
        }
        let (g, pre) = setup(sc, Some(&hand));
        seen.extend(compare(
            &format!("{label} narrowed"),
            sc,
            &g,
            &pre,
            &sc.settings,
        ));
    }
    // The paper's grasp with an energy limit just above the preload's energy.
    let sc = example("paper_table1.toml", |t| t);
    let (mut g, pre) = setup(&sc, None);
    let f = nalgebra::DVector::from_column_slice(&pre.f_c);
    let e0 = g.object.energy(&f);
    assert!(e0 > 0.0);
    for factor in [1.001, 1.05] {
        g.object.e_max = factor * e0;
        seen.extend(compare(
            &format!("paper E_max {factor}"),
            &sc,
            &g,
            &pre,
            &sc.settings,
        ));
    }
    // The FE rod with an allowable stress of 10.5 MPa, just above the preload's 10.2
    // MPa (tests/optimal_stress.rs).
    let sc = example("paper_table1_fe.toml", |t| {
        assert!(t.contains("poisson_ratio = 0.3"));
        t.replacen(
            "poisson_ratio = 0.3",
            "poisson_ratio = 0.3\nallowable_stress = 1.05e7",
            1,
        )
    });
    let (g, pre) = setup(&sc, None);
    let settings = Settings {
        update_geometry: false,
        ..sc.settings
    };
    let kinds = compare("FE rod", &sc, &g, &pre, &settings);
    eprintln!("FE rod: {kinds:?}");
    seen.extend(kinds);
    let mut count = std::collections::BTreeMap::new();
    for k in &seen {
        *count.entry(*k).or_insert(0) += 1;
    }
    eprintln!("bindings: {count:?}");
    for kind in [
        ConstraintKind::Contact,
        ConstraintKind::Friction,
        ConstraintKind::Energy,
        ConstraintKind::Stress,
        ConstraintKind::JointLimit,
        ConstraintKind::Effort,
    ] {
        assert!(count.contains_key(&kind), "{kind:?} never binds: {count:?}");
    }
}

/// The preload's joint torques tau = J^T f (N m or N): linear mode's limit state with
/// the ceiling alpha_cap at 1e-12 (units of alpha), where the load adds 1e-12 tau_1.
fn tau_pre(g: &Grasp, pre: &Preloaded, settings: &Settings) -> Vec<f64> {
    let mut ws = Workspace::new(g);
    let tiny = Settings {
        alpha_cap: 1e-12,
        ..*settings
    };
    let d = graspwell::analysis::Direction {
        wrench_w: nalgebra::Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };
    alpha_max_linear(g, pre, &d, &tiny, &mut ws)
        .unwrap()
        .limit
        .torques
}
