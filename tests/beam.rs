//! The Euler-Bernoulli beam object model (docs/model.md section 3) against independent
//! textbook results, finite differences and symmetry, never against the paper's printed
//! eq. 19 (which has sign errors).
//!
//! Sign convention verified here: the module's deflection v(x) is along the deflection
//! axis e_d (the supports' inward normal) and a load is a force component along e_d. A
//! positive load between the supports deflects the span towards +e_d (v > 0 there), so
//! the textbook formulas below, written for "deflection in the direction of the load",
//! apply with v and P both signed along e_d. Axial positions are measured from the left
//! support: u = x - x_2, span L = x_3 - x_2. The slope v'(x) = dv/dx is positive when v
//! grows with x. A frame rotation by atan v' about e_a = e_x x e_d turns e_x into the
//! deflected tangent (e_x + v' e_d) / sqrt(1 + v'^2).
//!
//! Textbook formulas (Roark / Gere, simply supported span, E J constant):
//!
//! * Point load P at u = a, b = L - a:
//!   u <= a: v = P b u (L^2 - b^2 - u^2) / (6 E J L), v' = P b (L^2 - b^2 - 3 u^2) / (6 E J L)
//!   u >= a: with w = L - u, v = P a w (L^2 - a^2 - w^2) / (6 E J L),
//!   v' = -P a (L^2 - a^2 - 3 w^2) / (6 E J L).
//!   Under the load v(a) = P a^2 b^2 / (3 E J L); end slopes theta_left = P b (L^2 - b^2)
//!   / (6 E J L), theta_right = -P a (L^2 - a^2) / (6 E J L); central load: v(L/2) = P L^3
//!   / (48 E J); for a > b the maximum is at u_m = sqrt((L^2 - b^2) / 3) with v_max = P b
//!   (L^2 - b^2)^(3/2) / (9 sqrt 3 E J L). Outside the span, with no load there, the
//!   moment is zero and the beam is straight (continuing the end slope).
//! * Overhang: load P at the tip of an overhang of length c beyond the right support
//!   (u = L + c). The span carries only the end moment P c: v = -P c u (L^2 - u^2) / (6 E J
//!   L), v' = -P c (L^2 - 3 u^2) / (6 E J L) (the span deflects against P, by at most P c
//!   L^2 / (9 sqrt 3 E J) at u = L / sqrt 3). On the overhang, s = u - L in [0, c], the
//!   support rotation P c L / (3 E J) plus the cantilever deflection P s^2 (3 c - s) / (6 E
//!   J) give v = P s (2 c L + 3 c s - s^2) / (6 E J), v' = P (2 c L + 6 c s - 3 s^2) / (6 E
//!   J); at the tip v = P c^2 (L + c) / (3 E J), v' = P c (2 L + 3 c) / (6 E J). A load
//!   left of the left support is the mirror image (u -> L - u, v' -> -v').

use std::f64::consts::PI;

use graspwell::grasp::contact_frame;
use graspwell::object::beam::{Beam, classify_layout, deflection};
use graspwell::object::{ObjectKind, ObjectModel, circle_second_moment, material_young_modulus};
use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Point3, Rotation3, Unit, Vector3};

// ---------------------------------------------------------------------------------
// Textbook oracles (see the module doc for the formulas).
// ---------------------------------------------------------------------------------

/// Simply supported span `l`, point load `p` at `a` from the left support; (v, v') at
/// `u` (from the left support), including the straight continuation outside the span.
fn ss_point(ej: f64, l: f64, a: f64, p: f64, u: f64) -> (f64, f64) {
    let b = l - a;
    let left = |u: f64| {
        (
            p * b * u * (l * l - b * b - u * u) / (6.0 * ej * l),
            p * b * (l * l - b * b - 3.0 * u * u) / (6.0 * ej * l),
        )
    };
    let right = |u: f64| {
        let w = l - u;
        (
            p * a * w * (l * l - a * a - w * w) / (6.0 * ej * l),
            -p * a * (l * l - a * a - 3.0 * w * w) / (6.0 * ej * l),
        )
    };
    if u < 0.0 {
        let t0 = left(0.0).1;
        (t0 * u, t0)
    } else if u <= a {
        left(u)
    } else if u <= l {
        right(u)
    } else {
        let tl = right(l).1;
        (tl * (u - l), tl)
    }
}

/// Span `l`, load `p` at the tip of an overhang of length `c` beyond the right support;
/// (v, v') at `u`, including straight continuations left of the span and beyond the tip.
fn overhang_right(ej: f64, l: f64, c: f64, p: f64, u: f64) -> (f64, f64) {
    let span = |u: f64| {
        (
            -p * c * u * (l * l - u * u) / (6.0 * ej * l),
            -p * c * (l * l - 3.0 * u * u) / (6.0 * ej * l),
        )
    };
    let over = |s: f64| {
        (
            p * s * (2.0 * c * l + 3.0 * c * s - s * s) / (6.0 * ej),
            p * (2.0 * c * l + 6.0 * c * s - 3.0 * s * s) / (6.0 * ej),
        )
    };
    if u < 0.0 {
        let t0 = span(0.0).1;
        (t0 * u, t0)
    } else if u <= l {
        span(u)
    } else if u <= l + c {
        over(u - l)
    } else {
        let (vt, tt) = over(c);
        (vt + tt * (u - l - c), tt)
    }
}

/// Load `p` at distance `c` left of the left support: the mirror image of
/// [`overhang_right`].
fn overhang_left(ej: f64, l: f64, c: f64, p: f64, u: f64) -> (f64, f64) {
    let (v, t) = overhang_right(ej, l, c, p, l - u);
    (v, -t)
}

/// Textbook (v, v') at `x` for a load `p` at `s` on supports x2 < x3, any s.
fn textbook(ej: f64, x2: f64, x3: f64, s: f64, p: f64, x: f64) -> (f64, f64) {
    let l = x3 - x2;
    let u = x - x2;
    if s < x2 {
        overhang_left(ej, l, x2 - s, p, u)
    } else if s > x3 {
        overhang_right(ej, l, s - x3, p, u)
    } else {
        ss_point(ej, l, s - x2, p, u)
    }
}

fn assert_rel(got: f64, want: f64, tol: f64, what: &str) {
    let err = (got - want).abs();
    assert!(
        err <= tol * want.abs(),
        "{what}: got {got:.16e}, want {want:.16e}, relative error {:.3e} > {tol:.0e}",
        err / want.abs()
    );
}

/// |got - want| <= tol * scale, for values that may be (near) zero.
fn assert_abs(got: f64, want: f64, tol: f64, scale: f64, what: &str) {
    let err = (got - want).abs();
    assert!(
        err <= tol * scale,
        "{what}: got {got:.16e}, want {want:.16e}, error {err:.3e} > {tol:.0e} x scale {scale:.3e}"
    );
}

// ---------------------------------------------------------------------------------
// Layout helpers.
// ---------------------------------------------------------------------------------

/// Paper case: solid circular section of diameter 1 cm.
const D: f64 = 0.01;
const E_WOOD: f64 = 15.0e9;
const E_ALU: f64 = 69.0e9;

/// A unit deflection axis perpendicular to the beam axis (O's x), tilted so that no
/// component is trivially zero.
fn e_d_tilted() -> Vector3<f64> {
    Vector3::new(0.0, 0.3f64.cos(), 0.3f64.sin())
}

/// Support frame: on the -e_d side of the beam at axial position x, pushing along +e_d.
fn support(x: f64, e_d: &Vector3<f64>) -> Isometry3<f64> {
    let p = Vector3::x() * x - e_d * (D / 2.0);
    contact_frame(Point3::from(p), e_d, &Vector3::x())
}

/// Load frame: on the +e_d side at axial position x, pushing along -e_d.
fn load(x: f64, e_d: &Vector3<f64>) -> Isometry3<f64> {
    let p = Vector3::x() * x + e_d * (D / 2.0);
    contact_frame(Point3::from(p), &(-e_d), &Vector3::x())
}

/// Frames in the order load, left support, right support.
fn layout(x1: f64, x2: f64, x3: f64, e_d: &Vector3<f64>) -> Vec<Isometry3<f64>> {
    vec![load(x1, e_d), support(x2, e_d), support(x3, e_d)]
}

fn z_axis(x: &Isometry3<f64>) -> Vector3<f64> {
    x.rotation * Vector3::z()
}

/// All six orderings of three items.
const PERMS: [[usize; 3]; 6] = [
    [0, 1, 2],
    [0, 2, 1],
    [1, 0, 2],
    [1, 2, 0],
    [2, 0, 1],
    [2, 1, 0],
];

// ---------------------------------------------------------------------------------
// 1. deflection() against the textbook simply supported beam.
// ---------------------------------------------------------------------------------

/// (x2, L, a, P) cases: off-centre loads both ways, positive and negative P, supports
/// not at the origin.
const CASES: [(f64, f64, f64, f64); 5] = [
    (-0.1, 0.2, 0.1, 10.0),
    (-0.1, 0.2, 0.05, -25.0),
    (0.02, 0.25, 0.03, 7.5),
    (-0.35, 0.3, 0.17, 123.4),
    (0.0, 1.0, 0.8, -3.0),
];

#[test]
fn deflection_under_load_and_end_slopes_match_textbook() {
    for e in [E_WOOD, E_ALU, 200e9] {
        let ej = e * circle_second_moment(D);
        for (x2, l, a, p) in CASES {
            let (x3, b) = (x2 + l, l - a);
            let loads = [(x2 + a, p)];
            let v_under = p * a * a * b * b / (3.0 * ej * l);
            let (v, _) = deflection(ej, x2, x3, &loads, x2 + a);
            assert_rel(v, v_under, 1e-12, &format!("v(a) for {x2} {l} {a} {p}"));
            // The span deflects towards the load: the sign convention.
            assert_eq!(v.signum(), p.signum());

            let th_left = p * b * (l * l - b * b) / (6.0 * ej * l);
            let th_right = -p * a * (l * l - a * a) / (6.0 * ej * l);
            let (v2, t2) = deflection(ej, x2, x3, &loads, x2);
            let (v3, t3) = deflection(ej, x2, x3, &loads, x3);
            assert_rel(t2, th_left, 1e-12, "theta_left");
            assert_rel(t3, th_right, 1e-12, "theta_right");
            // Measured from the chord through the supports.
            assert_abs(v2, 0.0, 1e-12, v_under.abs(), "v(x2)");
            assert_abs(v3, 0.0, 1e-12, v_under.abs(), "v(x3)");

            // Maximum deflection on the longer side: u_m = sqrt((L^2 - s^2)/3) from
            // the support farther from the load, s the shorter distance.
            let (long, short) = if a >= b { (a, b) } else { (b, a) };
            let um = ((l * l - short * short) / 3.0).sqrt();
            assert!(um <= long);
            let x_m = if a >= b { x2 + um } else { x3 - um };
            let v_max =
                p * short * (l * l - short * short).powf(1.5) / (9.0 * 3f64.sqrt() * ej * l);
            let (vm, tm) = deflection(ej, x2, x3, &loads, x_m);
            assert_rel(vm, v_max, 1e-12, "v_max");
            assert_abs(tm, 0.0, 1e-12, th_left.abs(), "slope at the maximum");
            for k in 0..=200 {
                let x = x2 + l * k as f64 / 200.0;
                let (vk, _) = deflection(ej, x2, x3, &loads, x);
                assert!(vk.abs() <= v_max.abs() * (1.0 + 1e-12), "|v({x})| > v_max");
            }
        }
    }
}

#[test]
fn central_load_gives_pl3_over_48ej() {
    let ej = E_ALU * circle_second_moment(D);
    for (x2, l, p) in [(-0.1, 0.2, 20.0), (0.3, 0.5, -4.0), (-2.0, 1.5, 100.0)] {
        let x3 = x2 + l;
        let xm = x2 + l / 2.0;
        let loads = [(xm, p)];
        let (v, t) = deflection(ej, x2, x3, &loads, xm);
        assert_rel(v, p * l.powi(3) / (48.0 * ej), 1e-12, "P L^3 / 48 E J");
        // Symmetry: zero slope at the centre, end slopes P L^2 / (16 E J), opposite.
        let th = p * l * l / (16.0 * ej);
        assert_abs(t, 0.0, 1e-12, th.abs(), "slope at the centre");
        assert_rel(
            deflection(ej, x2, x3, &loads, x2).1,
            th,
            1e-12,
            "left end slope",
        );
        assert_rel(
            deflection(ej, x2, x3, &loads, x3).1,
            -th,
            1e-12,
            "right end slope",
        );
        for k in 1..50 {
            let d = l / 2.0 * k as f64 / 50.0;
            let (vl, tl) = deflection(ej, x2, x3, &loads, xm - d);
            let (vr, tr) = deflection(ej, x2, x3, &loads, xm + d);
            assert_rel(vl, vr, 1e-12, "mirror symmetry of v");
            assert_rel(tl, -tr, 1e-12, "mirror antisymmetry of v'");
            assert!(vl.abs() < v.abs(), "the centre is the maximum");
        }
    }
}

#[test]
fn deflection_line_matches_textbook_piecewise_formula() {
    let ej = E_WOOD * circle_second_moment(D);
    for (x2, l, a, p) in CASES {
        let x3 = x2 + l;
        let loads = [(x2 + a, p)];
        let scale_v = (p * l.powi(3) / (48.0 * ej)).abs();
        let scale_t = (p * l * l / (16.0 * ej)).abs();
        // Interior points (away from zeros of v and v'): pure relative error.
        for k in 1..100 {
            let x = x2 + l * k as f64 / 100.0;
            let (v, t) = deflection(ej, x2, x3, &loads, x);
            let (vt, tt) = textbook(ej, x2, x3, x2 + a, p, x);
            assert_rel(v, vt, 1e-12, &format!("v({x}) case {x2} {l} {a} {p}"));
            // v' crosses zero at the maximum: relative to the slope scale there.
            assert_abs(t, tt, 1e-12, tt.abs().max(scale_t), &format!("v'({x})"));
        }
        // Outside the span, no load there: straight, continuing the end slopes.
        for x in [x2 - 0.3 * l, x2 - 0.01, x3 + 0.01, x3 + 0.5 * l] {
            let (v, t) = deflection(ej, x2, x3, &loads, x);
            let (vt, tt) = textbook(ej, x2, x3, x2 + a, p, x);
            assert_abs(
                v,
                vt,
                1e-12,
                vt.abs().max(scale_v),
                &format!("v({x}) outside"),
            );
            assert_rel(t, tt, 1e-12, &format!("v'({x}) outside"));
        }
    }
}

#[test]
fn overhanging_loads_match_textbook_overhang() {
    let ej = E_WOOD * circle_second_moment(D);
    for (x2, l, c, p) in [
        (-0.1, 0.2, 0.1, 10.0),
        (0.02, 0.2, 0.02, -30.0),
        (-0.5, 0.6, 0.25, 4.0),
    ] {
        let x3 = x2 + l;
        // Right overhang: tip at x3 + c.
        let loads = [(x3 + c, p)];
        let tip = p * c * c * (l + c) / (3.0 * ej);
        let (v, t) = deflection(ej, x2, x3, &loads, x3 + c);
        assert_rel(v, tip, 1e-12, "overhang tip P c^2 (L + c) / (3 E J)");
        assert_rel(
            t,
            p * c * (2.0 * l + 3.0 * c) / (6.0 * ej),
            1e-12,
            "tip slope",
        );
        // The span bends against the load, most at u = L / sqrt 3.
        let (vm, tm) = deflection(ej, x2, x3, &loads, x2 + l / 3f64.sqrt());
        let vmax = -p * c * l * l / (9.0 * 3f64.sqrt() * ej);
        assert_rel(vm, vmax, 1e-12, "span max under an overhang load");
        assert_abs(
            tm,
            0.0,
            1e-12,
            (p * c * l / ej).abs(),
            "slope at the span max",
        );
        assert_rel(
            deflection(ej, x2, x3, &loads, x2).1,
            -p * c * l / (6.0 * ej),
            1e-12,
            "slope A",
        );
        assert_rel(
            deflection(ej, x2, x3, &loads, x3).1,
            p * c * l / (3.0 * ej),
            1e-12,
            "slope B",
        );
        // Whole line, span and overhang.
        for k in 1..120 {
            let x = x2 + (l + c) * k as f64 / 120.0;
            if (x - x3).abs() < 1e-12 {
                continue;
            }
            let (v, t) = deflection(ej, x2, x3, &loads, x);
            let (vt, tt) = textbook(ej, x2, x3, x3 + c, p, x);
            assert_rel(v, vt, 1e-12, &format!("right overhang v({x})"));
            assert_abs(t, tt, 1e-12, tt.abs().max((p * c * l / ej).abs()), "v'");
        }

        // Left overhang: the mirror image, tip at x2 - c.
        let loads = [(x2 - c, p)];
        let (v, t) = deflection(ej, x2, x3, &loads, x2 - c);
        assert_rel(v, tip, 1e-12, "left overhang tip");
        assert_rel(
            t,
            -p * c * (2.0 * l + 3.0 * c) / (6.0 * ej),
            1e-12,
            "left tip slope",
        );
        let (vm, _) = deflection(ej, x2, x3, &loads, x3 - l / 3f64.sqrt());
        assert_rel(vm, vmax, 1e-12, "span max under a left overhang load");
        for k in 1..120 {
            let x = x2 - c + (l + c) * k as f64 / 120.0;
            if (x - x2).abs() < 1e-12 {
                continue;
            }
            let (v, t) = deflection(ej, x2, x3, &loads, x);
            let (vt, tt) = textbook(ej, x2, x3, x2 - c, p, x);
            assert_rel(v, vt, 1e-12, &format!("left overhang v({x})"));
            assert_abs(t, tt, 1e-12, tt.abs().max((p * c * l / ej).abs()), "v'");
        }
    }
}

#[test]
fn two_loads_superpose() {
    let ej = E_ALU * circle_second_moment(D);
    let (x2, x3) = (-0.1, 0.15);
    // In-span + in-span, in-span + right overhang, left overhang + in-span.
    for pair in [
        [(0.0, 12.0), (0.1, -5.0)],
        [(-0.03, -20.0), (0.22, 6.0)],
        [(-0.16, 3.0), (0.04, 9.0)],
    ] {
        let scale = pair
            .iter()
            .map(|&(s, p)| textbook(ej, x2, x3, s, p, s).0.abs())
            .fold(0.0, f64::max);
        let scale_t = pair
            .iter()
            .map(|&(_, p)| (p * (x3 - x2).powi(2) / ej).abs())
            .fold(0.0, f64::max);
        for k in 0..=100 {
            let x = -0.2 + 0.45 * k as f64 / 100.0;
            let (v, t) = deflection(ej, x2, x3, &pair, x);
            let (va, ta) = deflection(ej, x2, x3, &pair[..1], x);
            let (vb, tb) = deflection(ej, x2, x3, &pair[1..], x);
            assert_abs(v, va + vb, 1e-12, scale, &format!("superposed v({x})"));
            assert_abs(t, ta + tb, 1e-12, scale_t, &format!("superposed v'({x})"));
            // And the sum of the textbook single-load lines.
            let (v0, t0) = textbook(ej, x2, x3, pair[0].0, pair[0].1, x);
            let (v1, t1) = textbook(ej, x2, x3, pair[1].0, pair[1].1, x);
            assert_abs(v, v0 + v1, 1e-12, scale, &format!("textbook sum v({x})"));
            assert_abs(t, t0 + t1, 1e-12, scale_t, &format!("textbook sum v'({x})"));
        }
    }
}

// ---------------------------------------------------------------------------------
// 2. Slope against central differences of the deflection.
// ---------------------------------------------------------------------------------

#[test]
fn slope_matches_central_differences() {
    let ej = E_WOOD * circle_second_moment(D);
    let (x2, x3) = (-0.1, 0.1);
    for loads in [
        vec![(0.0, -20.0)],
        vec![(-0.05, 50.0)],
        vec![(0.03, -7.0), (0.0, 2.0)],
        vec![(0.17, 5.0)],
        vec![(-0.14, -5.0), (0.06, 11.0)],
    ] {
        let h = 1e-5;
        let mut checked = 0;
        for k in 0..=60 {
            let x = -0.16 + 0.34 * k as f64 / 60.0;
            let (_, t) = deflection(ej, x2, x3, &loads, x);
            let fd = (deflection(ej, x2, x3, &loads, x + h).0
                - deflection(ej, x2, x3, &loads, x - h).0)
                / (2.0 * h);
            // Skip the few points where the slope passes through zero.
            if t.abs() < 1e-3 * (20.0 * 0.04 / ej) {
                continue;
            }
            assert_rel(
                fd,
                t,
                1e-6,
                &format!("central difference at {x}, loads {loads:?}"),
            );
            checked += 1;
        }
        assert!(checked > 50, "only {checked} points checked");
    }
}

// ---------------------------------------------------------------------------------
// 3. Beam::new compliances (eq. 22) against the textbook load deflection.
// ---------------------------------------------------------------------------------

#[test]
fn circle_second_moment_of_1cm_rod() {
    let j = circle_second_moment(D);
    assert_rel(j, PI * D.powi(4) / 64.0, 1e-15, "pi d^4 / 64");
    assert_rel(j, 4.9087e-10, 1e-4, "J_z of the paper's 1 cm rod");
    // pi (2 d)^4 / 64 = 16 J(d).
    assert_rel(
        circle_second_moment(2.0 * D),
        16.0 * j,
        1e-15,
        "d^4 scaling",
    );
}

#[test]
fn compliances_are_half_the_load_deflection_per_reaction() {
    let j = circle_second_moment(D);
    // Paper case (supports at -0.1, +0.1, load at 0), and off-centre loads so that
    // k_2 and k_3 differ.
    for (x1, x2, x3) in [(0.0, -0.1, 0.1), (-0.05, -0.1, 0.1), (0.08, -0.1, 0.12)] {
        for e in [E_WOOD, E_ALU] {
            let ej = e * j;
            let (a, l) = (x1 - x2, x3 - x2);
            let b = l - a;
            let frames = layout(x1, x2, x3, &e_d_tilted());
            let beam = Beam::new(e, j, &frames).unwrap();
            assert_eq!(beam.young_modulus, e);
            assert_eq!(beam.j_z, j);
            let k = beam.k_inv;
            // eq. 22 (with b + c = L - a).
            assert_rel(k[0], a * a * b * b / (6.0 * l * ej), 1e-12, "k_1^-1 eq. 22");
            assert_rel(k[1], a * a * b / (6.0 * ej), 1e-12, "k_2^-1 eq. 22");
            assert_rel(k[2], a * b * b / (6.0 * ej), 1e-12, "k_3^-1 eq. 22");

            // Independent: a unit load f_1 at a, reactions f_2 = f_1 b / L at x_2 and
            // f_3 = f_1 a / L at x_3 (statics), textbook v(a) = f_1 a^2 b^2 / (3 E J L);
            // each contact moves v(a) / 2 relative to O's centre.
            let f1 = 1.0;
            let (f2, f3) = (f1 * b / l, f1 * a / l);
            let va = f1 * a * a * b * b / (3.0 * ej * l);
            assert_rel(k[0], va / 2.0 / f1, 1e-12, "k_1^-1 = v(a) / 2 / f_1");
            assert_rel(k[1], va / 2.0 / f2, 1e-12, "k_2^-1 = v(a) / 2 / f_2");
            assert_rel(k[2], va / 2.0 / f3, 1e-12, "k_3^-1 = v(a) / 2 / f_3");
            // The same v(a) from the module's own deflection line.
            let (v_mod, _) = deflection(ej, x2, x3, &[(x1, -f1)], x1);
            assert_rel(-v_mod, 2.0 * k[0] * f1, 1e-12, "deflection() vs k_1");
            // Load and supports approach each other by v(a) in total.
            assert_rel(
                k[0] * f1 + 0.5 * (k[1] * f2 + k[2] * f3),
                va,
                1e-12,
                "approach",
            );
        }
    }
    // The paper's numbers, wood: a = b = 0.1 m, L = 0.2 m.
    let beam = Beam::new(E_WOOD, j, &layout(0.0, -0.1, 0.1, &Vector3::y())).unwrap();
    let ej = E_WOOD * j;
    assert_rel(beam.k_inv[0], 1e-4 / (1.2 * ej), 1e-12, "paper k_1^-1");
    assert_rel(beam.k_inv[1], 1e-3 / (6.0 * ej), 1e-12, "paper k_2^-1");
    assert_rel(beam.k_inv[1], beam.k_inv[2], 1e-15, "symmetric supports");
    // 1.1318e-5 m/N and 2.2636e-5 m/N to 4 digits.
    assert_rel(beam.k_inv[0], 1.1318e-5, 1e-4, "paper k_1^-1 value");
    assert_rel(beam.k_inv[1], 2.2636e-5, 1e-4, "paper k_2^-1 value");
}

// ---------------------------------------------------------------------------------
// 4. classify_layout / ObjectModel::beam.
// ---------------------------------------------------------------------------------

fn expect_err<T: std::fmt::Debug, E: std::fmt::Display + std::fmt::Debug>(
    r: Result<T, E>,
    needle: &str,
    what: &str,
) {
    match r {
        Ok(v) => panic!("{what}: expected an error mentioning {needle:?}, got Ok({v:?})"),
        Err(e) => assert!(
            e.to_string().contains(needle),
            "{what}: error {e:?} does not mention {needle:?}"
        ),
    }
}

#[test]
fn layout_errors() {
    let e_d = e_d_tilted();
    let j = circle_second_moment(D);
    let good = layout(0.0, -0.1, 0.1, &e_d);
    assert!(classify_layout(&good).is_ok());

    // Not three contacts.
    for n in [0, 1, 2] {
        expect_err(
            classify_layout(&good[..n]),
            "exactly three",
            &format!("{n} contacts"),
        );
    }
    let mut four = good.clone();
    four.push(support(0.05, &e_d));
    expect_err(classify_layout(&four), "exactly three", "four contacts");
    expect_err(
        ObjectModel::beam(four, E_WOOD, j),
        "exactly three",
        "beam, four contacts",
    );

    // Not two-against-one: all three on one side.
    let same_side = vec![support(0.0, &e_d), support(-0.1, &e_d), support(0.1, &e_d)];
    expect_err(
        classify_layout(&same_side),
        "two contacts on one side",
        "same side",
    );
    // Normals not (anti)parallel: one support pushes from another direction, still
    // perpendicular to the axis.
    let other = Rotation3::from_axis_angle(&Vector3::x_axis(), 0.5) * e_d;
    let skew = vec![load(0.0, &e_d), support(-0.1, &e_d), support(0.1, &other)];
    expect_err(
        classify_layout(&skew),
        "two contacts on one side",
        "skewed normal",
    );
    expect_err(
        ObjectModel::beam(skew, E_WOOD, j),
        "two contacts on one side",
        "beam skew",
    );

    // Load not between the supports: outside, and at a support.
    for x1 in [0.15, -0.2, 0.1, -0.1] {
        let out = layout(x1, -0.1, 0.1, &e_d);
        expect_err(classify_layout(&out), "between", &format!("load at {x1}"));
    }
    expect_err(
        ObjectModel::beam(layout(0.3, -0.1, 0.1, &e_d), E_WOOD, j),
        "between",
        "beam, load outside",
    );

    // A normal with a component along the beam axis.
    let tilted = (e_d + Vector3::x() * 0.05).normalize();
    for i in 0..3 {
        let mut f = good.clone();
        let n = if i == 0 { -tilted } else { tilted };
        f[i] = contact_frame(Point3::from(f[i].translation.vector), &n, &Vector3::x());
        expect_err(
            classify_layout(&f),
            "not perpendicular",
            &format!("tilted normal {i}"),
        );
    }

    // Bad stiffness data.
    expect_err(
        ObjectModel::beam(good.clone(), 0.0, j),
        "Young modulus",
        "E = 0",
    );
    expect_err(
        ObjectModel::beam(good.clone(), -1e9, j),
        "Young modulus",
        "E < 0",
    );
    expect_err(
        ObjectModel::beam(good.clone(), f64::NAN, j),
        "Young modulus",
        "E NaN",
    );
    expect_err(
        ObjectModel::beam(good.clone(), E_WOOD, 0.0),
        "second moment",
        "J = 0",
    );
    expect_err(
        ObjectModel::beam(good, E_WOOD, f64::INFINITY),
        "second moment",
        "J inf",
    );
}

#[test]
fn roles_are_assigned_in_any_order() {
    let j = circle_second_moment(D);
    let (x1, x2, x3) = (0.03, -0.1, 0.12);
    let (a, l) = (x1 - x2, x3 - x2);
    let ej = E_ALU * j;
    let k_want = [
        a * a * (l - a) * (l - a) / (6.0 * l * ej),
        a * a * (l - a) / (6.0 * ej),
        a * (l - a) * (l - a) / (6.0 * ej),
    ];
    for e_d in [Vector3::y(), -Vector3::z(), e_d_tilted()] {
        let base = layout(x1, x2, x3, &e_d); // 0 = load, 1 = left, 2 = right support
        for perm in PERMS {
            // frames[i] = base[perm[i]]: find where each role went.
            let frames: Vec<_> = perm.iter().map(|&k| base[k]).collect();
            let pos = |role: usize| perm.iter().position(|&k| k == role).unwrap();
            let ly = classify_layout(&frames).unwrap();
            assert_eq!(ly.load, pos(0), "load index, perm {perm:?}");
            assert_eq!(ly.supports, [pos(1), pos(2)], "supports, perm {perm:?}");
            assert_eq!(ly.x, [x1, x2, x3], "positions, perm {perm:?}");
            assert!(
                (ly.e_d.into_inner() - e_d).norm() < 1e-15,
                "e_d, perm {perm:?}"
            );

            let model = ObjectModel::beam(frames.clone(), E_ALU, j).unwrap();
            assert_eq!(model.n_contacts(), 3);
            assert!(!model.is_rigid());
            assert_eq!(model.e_max, f64::INFINITY);
            let ObjectKind::Beam(beam) = &model.kind else {
                panic!("not a beam model")
            };
            let c = model.c_obj.as_ref().unwrap();
            assert_eq!(c.shape(), (9, 9));
            for (role, &k_role) in k_want.iter().enumerate() {
                let i = pos(role);
                assert_rel(beam.k_inv[i], k_role, 1e-12, "k_inv by role");
                // Normal compliance in the z slot of contact i's block.
                assert_rel(c[(3 * i + 2, 3 * i + 2)], k_role, 1e-12, "C_obj normal");
            }
            // Zero tangential compliance and no coupling (eq. 24, 25).
            for r in 0..9 {
                for s in 0..9 {
                    if r != s || r % 3 != 2 {
                        assert_eq!(c[(r, s)], 0.0, "C_obj({r}, {s})");
                    }
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------
// 5. deformed_frames.
// ---------------------------------------------------------------------------------

/// Checks the deformed frames `out` for contact forces `f_o` (in O) and an external
/// force component `w_d` along e_d at O's origin, against the textbook slope line,
/// solving the fixed point (normal components in the deformed frames) independently.
/// `roles` maps role (0 load, 1 left, 2 right support) to contact index.
#[allow(clippy::too_many_arguments)]
fn check_deformed(
    beam: &Beam,
    x0: &[Isometry3<f64>],
    f_o: &[Vector3<f64>],
    w_d: f64,
    xs: [f64; 3],
    roles: [usize; 3],
    ej: f64,
    out: &[Isometry3<f64>],
) {
    let [x1, x2, x3] = xs;
    let e_d = beam.layout.e_d.into_inner();
    let e_a = Vector3::x().cross(&e_d).normalize();
    // Textbook slope at x under the load -f1z at x1 (along e_d) and w_d at 0.
    let slope = |f1z: f64, x: f64| {
        textbook(ej, x2, x3, x1, -f1z, x).1 + textbook(ej, x2, x3, 0.0, w_d, x).1
    };
    // Independent fixed point: f1z = f_1 . z_1(theta_1), theta_1 = atan v'(x1; f1z).
    let il = roles[0];
    let z0l = z_axis(&x0[il]);
    let mut f1z = z0l.dot(&f_o[il]);
    for _ in 0..100 {
        let th = slope(f1z, x1).atan();
        let z = Rotation3::from_axis_angle(&Unit::new_normalize(e_a), th) * z0l;
        f1z = z.dot(&f_o[il]);
    }
    let theta_scale = [x1, x2, x3]
        .iter()
        .map(|&x| slope(f1z, x).atan().abs())
        .fold(0.0, f64::max);
    for (role, &i) in roles.iter().enumerate() {
        let x = xs[role];
        let vp = slope(f1z, x);
        let theta = vp.atan();
        let r0 = x0[i].rotation.to_rotation_matrix();
        let r = out[i].rotation.to_rotation_matrix();
        let m = r.matrix();
        // Orthonormal and right-handed.
        assert!(
            (m.transpose() * m - Matrix3::identity()).norm() < 1e-14,
            "orthonormal"
        );
        assert!((m.determinant() - 1.0).abs() < 1e-14, "det = 1");
        // Rotation about e_a by atan v': the frame's x (the beam axis, from the x hint)
        // follows the deflected tangent (e_x + v' e_d)/sqrt(1 + v'^2); the frame's y
        // (along -/+ e_a) is unchanged.
        let x_axis = r * Vector3::x();
        let x0_axis = r0 * Vector3::x();
        assert!((x0_axis - Vector3::x()).norm() < 1e-15);
        let angle = x_axis.dot(&e_d).atan2(x_axis.dot(&Vector3::x()));
        assert_abs(
            angle,
            theta,
            1e-12,
            theta.abs().max(theta_scale),
            &format!("rotation of role {role} (contact {i}): atan v'({x})"),
        );
        assert_abs(
            x_axis.dot(&e_a),
            0.0,
            1e-15,
            1.0,
            "x stays in the (e_x, e_d) plane",
        );
        let tangent = (Vector3::x() + e_d * vp).normalize();
        assert!((x_axis - tangent).norm() <= 1e-12 * theta_scale.max(1e-300) + 1e-15);
        assert!(
            (r * Vector3::y() - r0 * Vector3::y()).norm() < 1e-15,
            "y unchanged"
        );
        let r_want = Rotation3::from_axis_angle(&Unit::new_normalize(e_a), theta) * r0;
        assert!((r.matrix() - r_want.matrix()).norm() <= 1e-12 * theta_scale + 1e-15);

        // Origin moves along the undeformed inward normal by k^-1 f_iz, f_iz the force
        // along the deformed normal.
        let z0 = z_axis(&x0[i]);
        let fz = (r_want * Vector3::z()).dot(&f_o[i]);
        let d = out[i].translation.vector - x0[i].translation.vector;
        let want = beam.k_inv[i] * fz;
        assert_abs(
            d.dot(&z0),
            want,
            1e-12,
            want.abs(),
            &format!("normal motion of {i}"),
        );
        assert_abs(
            d.cross(&z0).norm(),
            0.0,
            1e-12,
            want.abs(),
            "motion along z0 only",
        );
    }
}

fn pushes(frames: &[Isometry3<f64>], roles: [usize; 3], f: [f64; 3]) -> Vec<Vector3<f64>> {
    let mut f_o = vec![Vector3::zeros(); 3];
    for (role, &i) in roles.iter().enumerate() {
        f_o[i] = z_axis(&frames[i]) * f[role];
    }
    f_o
}

#[test]
fn symmetric_layout_rotates_mirror_symmetrically() {
    let j = circle_second_moment(D);
    for (e, e_d) in [(E_WOOD, Vector3::y()), (E_ALU, e_d_tilted())] {
        let ej = e * j;
        let frames = layout(0.0, -0.1, 0.1, &e_d);
        let model = ObjectModel::beam(frames.clone(), e, j).unwrap();
        let ObjectKind::Beam(beam) = &model.kind else {
            panic!()
        };
        let f1 = 20.0;
        let f_o = pushes(&frames, [0, 1, 2], [f1, f1 / 2.0, f1 / 2.0]);
        let mut out = frames.clone();
        model.contact_frames(&f_o, &Vector3::zeros(), &mut out);
        check_deformed(
            beam,
            &frames,
            &f_o,
            0.0,
            [0.0, -0.1, 0.1],
            [0, 1, 2],
            ej,
            &out,
        );

        let th: Vec<f64> = out
            .iter()
            .map(|x| {
                let xa = x.rotation * Vector3::x();
                xa.dot(&e_d).atan2(xa.x)
            })
            .collect();
        // Textbook central load -f1 (along e_d): end slopes -/+ f1 L^2 / (16 E J).
        let t_end = f1 * 0.04 / (16.0 * ej);
        assert_rel(th[1], -t_end.atan(), 1e-12, "left support rotation");
        assert_rel(th[2], t_end.atan(), 1e-12, "right support rotation");
        assert_rel(th[1], -th[2], 1e-12, "equal and opposite");
        assert_abs(th[0], 0.0, 1e-12, t_end, "no rotation at the central load");
        // All three contacts move by v(a)/2 along their normals: the load by k_1 f_1.
        let va = f1 * 0.01 * 0.01 / (3.0 * ej * 0.2);
        for (i, x) in out.iter().enumerate() {
            let d = (x.translation.vector - frames[i].translation.vector).dot(&z_axis(&frames[i]));
            let cos = if i == 0 { 1.0 } else { t_end.atan().cos() };
            assert_rel(
                d,
                va / 2.0 * cos,
                1e-12,
                &format!("contact {i} moves v(a)/2"),
            );
        }

        // Zero force: the undeformed frames.
        let mut out0 = frames.clone();
        for o in out0.iter_mut() {
            *o = Isometry3::identity();
        }
        model.contact_frames(&[Vector3::zeros(); 3], &Vector3::zeros(), &mut out0);
        for i in 0..3 {
            assert!(
                (out0[i].to_homogeneous() - frames[i].to_homogeneous()).norm() < 1e-15,
                "zero force must leave frame {i} undeformed"
            );
        }
    }
}

#[test]
fn asymmetric_layout_frames_follow_textbook_slopes() {
    let j = circle_second_moment(D);
    // Off-centre load (frame rotation at the load is non-zero, so the normal force
    // component depends on the frame it defines: the fixed point matters), contacts in
    // a shuffled order, wood and aluminium, up to a heavy 50 N push.
    for (e, f1) in [(E_WOOD, 50.0), (E_WOOD, 5.0), (E_ALU, 50.0)] {
        let ej = e * j;
        let (x1, x2, x3) = (-0.05, -0.1, 0.1);
        let (a, l) = (x1 - x2, x3 - x2);
        let base = layout(x1, x2, x3, &e_d_tilted());
        let perm = [2, 0, 1];
        let frames: Vec<_> = perm.iter().map(|&k| base[k]).collect();
        let roles = [1, 2, 0]; // load at index 1, left support at 2, right at 0
        let beam = Beam::new(e, j, &frames).unwrap();
        assert_eq!(beam.layout.load, 1);
        let f_o = pushes(&frames, roles, [f1, f1 * (l - a) / l, f1 * a / l]);
        let mut out = frames.clone();
        beam.deformed_frames(&frames, &f_o, &Vector3::zeros(), &mut out);
        check_deformed(&beam, &frames, &f_o, 0.0, [x1, x2, x3], roles, ej, &out);
    }
}

#[test]
fn external_force_loads_the_beam_at_the_origin() {
    let j = circle_second_moment(D);
    let ej = E_WOOD * j;
    let e_d = e_d_tilted();
    // Origin inside the span but not at the load, and origin on a left overhang.
    for (x1, x2, x3) in [(0.03, -0.08, 0.12), (0.1, 0.02, 0.22)] {
        let frames = layout(x1, x2, x3, &e_d);
        let model = ObjectModel::beam(frames.clone(), E_WOOD, j).unwrap();
        let ObjectKind::Beam(beam) = &model.kind else {
            panic!()
        };
        let (f1, w_d) = (8.0, 3.0);
        // Only w's component along e_d loads the beam: add components along e_x and
        // e_a, which must not matter.
        let w = e_d * w_d + Vector3::x() * 2.0 + Vector3::x().cross(&e_d) * 5.0;
        // Support forces from statics of f1 and w (they do not enter the slopes).
        let (l, a) = (x3 - x2, x1 - x2);
        let r3 = (f1 * a - w_d * (0.0 - x2)) / l;
        let r2 = f1 - w_d - r3;
        let f_o = pushes(&frames, [0, 1, 2], [f1, r2, r3]);
        let mut out = frames.clone();
        model.contact_frames(&f_o, &w, &mut out);
        check_deformed(beam, &frames, &f_o, w_d, [x1, x2, x3], [0, 1, 2], ej, &out);

        // slope_angles against superposed textbook lines directly.
        let th = beam.slope_angles(f1, w_d);
        let sl = |x: f64| textbook(ej, x2, x3, x1, -f1, x).1 + textbook(ej, x2, x3, 0.0, w_d, x).1;
        let scale = [x1, x2, x3]
            .map(|x| sl(x).atan().abs())
            .into_iter()
            .fold(0.0, f64::max);
        for (i, x) in [x1, x2, x3].into_iter().enumerate() {
            assert_abs(
                th[i],
                sl(x).atan(),
                1e-12,
                scale,
                &format!("slope_angles[{i}]"),
            );
        }
    }
}

// ---------------------------------------------------------------------------------
// 6. Energy, from_contact_stiffness, matrix.
// ---------------------------------------------------------------------------------

#[test]
fn beam_energy_is_the_work_of_the_normal_forces() {
    let j = circle_second_moment(D);
    let e_d = e_d_tilted();
    for (x1, x2, x3) in [(0.0, -0.1, 0.1), (0.06, -0.1, 0.14)] {
        for e in [E_WOOD, E_ALU] {
            let ej = e * j;
            let (a, l) = (x1 - x2, x3 - x2);
            let b = l - a;
            let model = ObjectModel::beam(layout(x1, x2, x3, &e_d), e, j).unwrap();
            let k = [
                a * a * b * b / (6.0 * l * ej),
                a * a * b / (6.0 * ej),
                a * b * b / (6.0 * ej),
            ];
            // Arbitrary normal forces plus tangential components (zero compliance).
            let fz: [f64; 3] = [7.0, 2.5, 4.0];
            let f = DVector::from_vec(vec![1.0, -2.0, fz[0], 3.0, 0.5, fz[1], -4.0, 9.0, fz[2]]);
            let by_hand =
                0.5 * (k[0] * fz[0].powi(2) + k[1] * fz[1].powi(2) + k[2] * fz[2].powi(2));
            assert_rel(model.energy(&f), by_hand, 1e-12, "1/2 sum k_i^-1 f_iz^2");

            // With the statics reactions, the model's energy is the textbook strain
            // energy of the simply supported beam, U = P^2 a^2 b^2 / (6 E J L) = P v(a)/2.
            let p = 12.0;
            let f = DVector::from_vec(vec![0.0, 0.0, p, 0.0, 0.0, p * b / l, 0.0, 0.0, p * a / l]);
            let u = p * p * a * a * b * b / (6.0 * ej * l);
            assert_rel(model.energy(&f), u, 1e-12, "textbook strain energy");
        }
    }
    // Rigid: no energy.
    let rigid = ObjectModel::rigid(layout(0.0, -0.1, 0.1, &e_d));
    assert!(rigid.is_rigid());
    assert_eq!(rigid.energy(&DVector::from_element(9, 3.0)), 0.0);
}

fn frames_n(n: usize) -> Vec<Isometry3<f64>> {
    (0..n)
        .map(|i| {
            let ang = 2.0 * PI * i as f64 / n as f64;
            let z = -Vector3::new(ang.cos(), ang.sin(), 0.0);
            contact_frame(Point3::from(-z * 0.05), &z, &Vector3::z())
        })
        .collect()
}

#[test]
fn from_contact_stiffness_inverts_blocks_and_keeps_rigid_directions() {
    let inf = f64::INFINITY;
    let k = [
        // 2 x 2 coupled compliant block, rigid normal.
        Matrix3::new(400.0, 100.0, 0.0, 100.0, 200.0, 0.0, 0.0, 0.0, inf),
        // Diagonal.
        Matrix3::from_diagonal(&Vector3::new(1e3, 2e3, 4e3)),
        // Fully rigid.
        Matrix3::from_diagonal(&Vector3::from_element(inf)),
    ];
    let model = ObjectModel::from_contact_stiffness(frames_n(3), &k).unwrap();
    let c = model.c_obj.as_ref().unwrap();
    let mut want = DMatrix::zeros(9, 9);
    // [[400, 100], [100, 200]]^-1 = [[200, -100], [-100, 400]] / (400 * 200 - 100^2).
    let det = 400.0 * 200.0 - 100.0 * 100.0;
    want[(0, 0)] = 200.0 / det;
    want[(0, 1)] = -100.0 / det;
    want[(1, 0)] = -100.0 / det;
    want[(1, 1)] = 400.0 / det;
    want[(3, 3)] = 1e-3;
    want[(4, 4)] = 5e-4;
    want[(5, 5)] = 2.5e-4;
    for r in 0..9 {
        for s in 0..9 {
            assert_abs(
                c[(r, s)],
                want[(r, s)],
                1e-12,
                1e-3,
                &format!("C({r}, {s})"),
            );
        }
    }
    // A full SPD block: C_i K_i = I.
    let kf = Matrix3::new(5e3, 1e3, -5e2, 1e3, 4e3, 2e2, -5e2, 2e2, 3e3);
    let m = ObjectModel::from_contact_stiffness(frames_n(1), &[kf]).unwrap();
    let ci = m
        .c_obj
        .as_ref()
        .unwrap()
        .fixed_view::<3, 3>(0, 0)
        .into_owned();
    assert!((ci * kf - Matrix3::identity()).norm() < 1e-12, "C K = I");
    // Energy with a rigid direction: 1/2 f^T C f over the compliant part only.
    let f = DVector::from_vec(vec![2.0, 1.0, 1e6, 0.0, 0.0, 4.0, 7.0, 7.0, 7.0]);
    let e = 0.5 * (200.0 * 4.0 - 2.0 * 100.0 * 2.0 + 400.0 * 1.0) / det + 0.5 * 2.5e-4 * 16.0;
    assert_rel(model.energy(&f), e, 1e-12, "energy with rigid directions");

    // Errors.
    expect_err(
        ObjectModel::from_contact_stiffness(frames_n(3), &k[..2]),
        "one stiffness per contact",
        "wrong count",
    );
    let coupled = Matrix3::new(400.0, 100.0, 5.0, 100.0, 200.0, 0.0, 5.0, 0.0, inf);
    expect_err(
        ObjectModel::from_contact_stiffness(frames_n(1), &[coupled]),
        "zero coupling",
        "coupling to a rigid direction",
    );
    let indefinite = Matrix3::from_diagonal(&Vector3::new(1e3, -1e3, 1e3));
    expect_err(
        ObjectModel::from_contact_stiffness(frames_n(1), &[indefinite]),
        "positive definite",
        "indefinite stiffness",
    );
    let mut nan = Matrix3::from_diagonal(&Vector3::new(1e3, 1e3, 1e3));
    nan[(0, 0)] = f64::NAN;
    assert!(
        ObjectModel::from_contact_stiffness(frames_n(1), &[nan]).is_err(),
        "NaN"
    );
}

#[test]
fn matrix_model_validates_its_compliance() {
    // A valid singular PSD compliance: rank one, c = u u^T.
    let u = DVector::from_vec(vec![1e-3, 0.0, 2e-3, 0.0, -1e-3, 5e-4]);
    let c = &u * u.transpose();
    let m = ObjectModel::matrix(frames_n(2), c.clone()).unwrap();
    assert!(!m.is_rigid());
    let f = DVector::from_vec(vec![3.0, 1.0, -2.0, 4.0, 6.0, 8.0]);
    // 1/2 (u . f)^2 by hand: u . f = 3e-3 - 4e-3 - 6e-3 + 4e-3 = -3e-3.
    assert_rel(m.energy(&f), 0.5 * 9e-6, 1e-12, "rank-one energy");
    // Zero compliance is valid (PSD).
    assert!(ObjectModel::matrix(frames_n(2), DMatrix::zeros(6, 6)).is_ok());
    // Hand-computed quadratic form on one contact: C = 1e-6 [[2,1,0],[1,3,0],[0,0,4]],
    // f = (1, 2, 3): f^T C f = 1e-6 (2 + 2*2 + 12 + 36) = 54e-6.
    let c1 = DMatrix::from_row_slice(3, 3, &[2.0, 1.0, 0.0, 1.0, 3.0, 0.0, 0.0, 0.0, 4.0]) * 1e-6;
    let m1 = ObjectModel::matrix(frames_n(1), c1).unwrap();
    assert_rel(
        m1.energy(&DVector::from_vec(vec![1.0, 2.0, 3.0])),
        27e-6,
        1e-12,
        "energy",
    );

    // Wrong size.
    expect_err(
        ObjectModel::matrix(frames_n(3), c.clone()),
        "must be 9 x 9",
        "6x6 for 3",
    );
    expect_err(
        ObjectModel::matrix(frames_n(2), DMatrix::zeros(6, 5)),
        "must be 6 x 6",
        "non-square",
    );
    // Not symmetric.
    let mut ns = DMatrix::<f64>::identity(6, 6) * 1e-4;
    ns[(0, 1)] = 1e-5;
    expect_err(
        ObjectModel::matrix(frames_n(2), ns),
        "not symmetric",
        "non-symmetric",
    );
    // Indefinite: symmetric with a negative eigenvalue (eigenvalues 1e-4 +/- 2e-4).
    let mut ind = DMatrix::<f64>::identity(6, 6) * 1e-4;
    ind[(0, 1)] = 2e-4;
    ind[(1, 0)] = 2e-4;
    expect_err(
        ObjectModel::matrix(frames_n(2), ind),
        "positive semi-definite",
        "indefinite",
    );
    let neg = DMatrix::from_diagonal(&DVector::from_vec(vec![
        1e-4, 1e-4, -1e-6, 1e-4, 1e-4, 1e-4,
    ]));
    expect_err(
        ObjectModel::matrix(frames_n(2), neg),
        "positive semi-definite",
        "negative diag",
    );
    // Non-finite.
    let mut nf = DMatrix::<f64>::identity(6, 6) * 1e-4;
    nf[(2, 2)] = f64::INFINITY;
    expect_err(
        ObjectModel::matrix(frames_n(2), nf),
        "non-finite",
        "infinite entry",
    );
}

// ---------------------------------------------------------------------------------
// 7. Materials.
// ---------------------------------------------------------------------------------

#[test]
fn material_young_moduli() {
    assert_eq!(material_young_modulus("wood"), Some(15e9));
    assert_eq!(material_young_modulus("aluminium"), Some(69e9));
    assert_eq!(material_young_modulus("aluminum"), Some(69e9));
    assert_eq!(material_young_modulus("steel"), Some(200e9));
    for unknown in ["", "rubber", "Wood", "steel ", "aluminium2"] {
        assert_eq!(material_young_modulus(unknown), None, "{unknown:?}");
    }
}
