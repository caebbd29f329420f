//! A contact type per contact (issue 10 item 3, README "Soft-finger contacts"): a
//! scenario's [[contact]] entry may set `contact = "point" | "soft"` and the torsional
//! data, overriding its finger's hand-file model; and the stability margin (docs/model.md
//! section 5.1 item 4), dimensionless, on the same soft-pad gripper.
//!
//! Independent oracles: the equivalent hand-file setting (the same grasp written the
//! other way must give the same alpha_max, bit for bit, with the same binding
//! constraint, in both modes); for stability, the eigenvalues of the grasp's own
//! stiffness K_O, computed here, and the pads' torsional stiffness in closed form.

mod common;

use graspwell::analysis::{
    ConstraintKind, Grasp, Settings, Workspace, alpha_max, alpha_max_linear, preload,
};
use graspwell::contact::ContactModel;
use graspwell::io::{Scenario, parse_scenario};
use nalgebra::{Matrix6, SymmetricEigen};

#[path = "support/hand_scenarios.rs"]
mod hand_scenarios;

/// The Franka point-contact scenario of the hand tests with `extra` added to each of
/// its [[contact]] entries (after the finger's name), and no squeeze pattern (a soft
/// contact takes 4 values).
fn franka_with(extra: &str, hand: &str) -> Scenario {
    let case = hand_scenarios::CASES
        .iter()
        .find(|c| c.file == "franka_hand.toml")
        .unwrap();
    let text = hand_scenarios::scenario_text(case, case.lambda)
        .replace("hand = \"franka_hand.toml\"", &format!("hand = \"{hand}\""))
        .lines()
        .filter(|l| !l.starts_with("pattern = "))
        .flat_map(|l| {
            let mut v = vec![l.to_string()];
            if l.starts_with("finger = ") {
                v.push(extra.to_string());
            }
            v
        })
        .collect::<Vec<_>>()
        .join("\n");
    parse_scenario(&text, &hand_scenarios::fixtures().join("generated.toml"))
        .unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// (alpha_max, binding) of every direction of `sc`, linear mode then the continuation.
fn results(sc: &Scenario) -> Vec<(u64, ConstraintKind, Option<usize>)> {
    let g = sc.grasp(None).unwrap();
    let pre = preload(&g, &sc.squeeze, &sc.q_start, &sc.settings).unwrap();
    let mut ws = Workspace::new(&g);
    let mut out = Vec::new();
    for linear in [true, false] {
        for d in &sc.directions {
            let r = if linear {
                alpha_max_linear(&g, &pre, &d.direction, &sc.settings, &mut ws)
            } else {
                alpha_max(&g, &pre, &d.direction, &sc.settings, &mut ws)
            }
            .unwrap();
            out.push((r.alpha_max.to_bits(), r.binding.kind, r.binding.contact));
        }
    }
    out
}

#[test]
fn a_per_contact_soft_override_equals_the_soft_hand_file() {
    let Some(_) =
        common::shared_robots_dir("a_per_contact_soft_override_equals_the_soft_hand_file")
    else {
        return;
    };
    let soft_hand = hand_scenarios::franka_soft_scenario();
    let over = franka_with(
        "contact = \"soft\"\ntorsional_compliance = 0.5\nfriction_length = 0.004",
        "franka_hand.toml",
    );
    for sc in [&soft_hand, &over] {
        for &k in &sc.fingers {
            assert_eq!(
                sc.hand.model.fingers[k].contact,
                ContactModel::Soft {
                    torsional_compliance: 0.5,
                    friction_length: 0.004
                }
            );
        }
    }
    let (a, b) = (results(&soft_hand), results(&over));
    assert_eq!(a, b);
    // The soft pads resist every direction: none is uncontrollable.
    assert!(
        a.iter().all(|r| r.1 != ConstraintKind::Uncontrollable),
        "{a:?}"
    );
}

#[test]
fn a_per_contact_point_override_equals_the_point_hand_file() {
    let Some(_) =
        common::shared_robots_dir("a_per_contact_point_override_equals_the_point_hand_file")
    else {
        return;
    };
    // Both with the default squeeze pattern (the pushes projected onto null(G)).
    let point = franka_with("", "franka_hand.toml");
    let over = franka_with("contact = \"point\"", "franka_hand_soft.toml");
    for &k in &over.fingers {
        assert_eq!(over.hand.model.fingers[k].contact, ContactModel::Point);
    }
    let (a, b) = (results(&point), results(&over));
    assert_eq!(a, b);
    // The moment about the contact line is uncontrollable again.
    assert!(
        a.iter().any(|r| r.1 == ConstraintKind::Uncontrollable),
        "{a:?}"
    );
}

#[test]
fn a_per_contact_friction_length_overrides_only_that_value() {
    let Some(_) =
        common::shared_robots_dir("a_per_contact_friction_length_overrides_only_that_value")
    else {
        return;
    };
    // On the soft hand, friction_length alone: the compliance stays the finger's.
    let sc = franka_with("friction_length = 0.002", "franka_hand_soft.toml");
    for &k in &sc.fingers {
        assert_eq!(
            sc.hand.model.fingers[k].contact,
            ContactModel::Soft {
                torsional_compliance: 0.5,
                friction_length: 0.002
            }
        );
    }
}

/// The smallest eigenvalue of D^-1/2 K D^-1/2, D = diag(K), computed here.
fn normalised_min_eigenvalue(k: &Matrix6<f64>) -> f64 {
    let d = Matrix6::from_diagonal(&k.diagonal().map(|v| 1.0 / v.sqrt()));
    SymmetricEigen::new(d * k * d).eigenvalues.min()
}

#[test]
fn stability_is_not_active_on_the_soft_franka_grasp_whose_stiffness_is_far_from_singular() {
    let Some(_) = common::shared_robots_dir(
        "stability_is_not_active_on_the_soft_franka_grasp_whose_stiffness_is_far_from_singular",
    ) else {
        return;
    };
    let sc = hand_scenarios::franka_soft_scenario();
    let g: Grasp = sc.grasp(None).unwrap();
    let pre = preload(&g, &sc.squeeze, &sc.q_start, &sc.settings).unwrap();
    assert_eq!(pre.g_rank, 6);
    let mut ws = Workspace::new(&g);
    let s: Settings = sc.settings;
    for d in &sc.directions {
        let r = alpha_max(&g, &pre, &d.direction, &s, &mut ws).unwrap();
        assert!(
            r.active.iter().all(|b| b.kind != ConstraintKind::Stability),
            "{}: {:?}",
            d.name,
            r.active
        );
        // Independent: the stiffness at the limit state, normalised by its diagonal,
        // is far from singular (the torsional and translational entries differ by five
        // decades, which the old margin read as nearly singular).
        let k = ws.eval.grasp.k_o;
        let lmin = normalised_min_eigenvalue(&k);
        assert!(
            lmin > 1e-2,
            "{}: smallest normalised eigenvalue {lmin}",
            d.name
        );
        let diag = k.diagonal();
        assert!(diag.min() < 1e-3 * diag.max(), "{}: {diag}", d.name);
        // The measure the margin uses is no smaller than that eigenvalue, and at most 1.
        let sigma = ws.eval.stability;
        assert!(
            sigma >= lmin * (1.0 - 1e-12) && sigma <= 1.0 + 1e-12,
            "{}: sigma {sigma}, lmin {lmin}",
            d.name
        );
    }
    // The weakest direction is the twist about the contact line, resisted by the two
    // pads alone (prismatic fingers cannot turn them): 2 / c_r = 4 N m/rad, in the
    // eigenvalues of K_O itself.
    let eig = SymmetricEigen::new(ws.eval.grasp.k_o).eigenvalues;
    let kmin = eig.min();
    assert!((kmin - 2.0 / 0.5).abs() < 1e-6 * 4.0, "{eig}");
}
