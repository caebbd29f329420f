//! The first crossing of a constraint on a linear path (docs/model.md section 2.8): the
//! one quadratic-root routine of linear mode and of the cone programme's closed form,
//! and the bisection for a convex excess (the FE rod's stress).

/// What a constraint's excess p(alpha) is allowed at alpha = 0 before the constraint
/// counts as violated there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum AtStart {
    /// The caller has already checked the margin at alpha = 0 (linear mode): any
    /// p(0) > 0 is round-off of a constraint that holds, and counts as on the bound.
    Checked,
    /// p(0) up to this value (the excess's own units) counts as on the bound; above it
    /// the constraint is violated at 0 and the crossing is 0 (the cone programme's
    /// optimum lies on its bounds to within the solver's tolerance).
    Within(f64),
}

/// The largest a >= 0 such that the excess p(x) = qa x^2 + qb x + qc <= 0 on [0, a]
/// (infinite if p stays <= 0): the first crossing of a constraint whose excess is
/// quadratic (or linear) in alpha along a linear path. `start` says how p(0) > 0 is
/// read. Coefficients are scaled by their largest first, and the pair of roots taken
/// in the cancellation-free form.
pub(crate) fn first_crossing(qa: f64, qb: f64, qc: f64, start: AtStart) -> f64 {
    if let AtStart::Within(tol) = start
        && qc > tol
    {
        return 0.0;
    }
    let qc = qc.min(0.0);
    let scale = qa.abs().max(qb.abs()).max(qc.abs());
    if scale == 0.0 {
        return f64::INFINITY;
    }
    let (a, b, c) = (qa / scale, qb / scale, qc / scale);
    if c == 0.0 {
        // p(x) = x (a x + b): on the bound at 0.
        return if b > 0.0 || (b == 0.0 && a > 0.0) {
            0.0
        } else if a > 0.0 {
            -b / a
        } else {
            f64::INFINITY
        };
    }
    if a == 0.0 {
        return if b > 0.0 { -c / b } else { f64::INFINITY };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return f64::INFINITY;
    }
    let qq = -0.5 * (b + b.signum() * disc.sqrt());
    let r2 = if qq != 0.0 { c / qq } else { f64::INFINITY };
    [qq / a, r2]
        .into_iter()
        .filter(|r| *r > 0.0)
        .fold(f64::INFINITY, f64::min)
}

/// The first crossing of a two-sided linear bound lo <= v0 + alpha v1 <= hi (either
/// side may be infinite), `start` as in [`first_crossing`] (in the units of v).
pub(crate) fn interval_crossing(v0: f64, v1: f64, lo: f64, hi: f64, start: AtStart) -> f64 {
    let up = if hi.is_finite() {
        first_crossing(0.0, v1, v0 - hi, start)
    } else {
        f64::INFINITY
    };
    let down = if lo.is_finite() {
        first_crossing(0.0, -v1, lo - v0, start)
    } else {
        f64::INFINITY
    };
    up.min(down)
}

/// The root in (0, cap] of a convex `g` with g(0) < 0 (infinite if g(cap) <= 0), by
/// bisection to the last bit.
pub(crate) fn convex_root(g: &mut dyn FnMut(f64) -> f64, cap: f64) -> f64 {
    if g(cap) <= 0.0 {
        return f64::INFINITY;
    }
    let (mut lo, mut hi) = (0.0, cap);
    for _ in 0..2000 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if g(mid) <= 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::{AtStart, first_crossing, interval_crossing};

    const AT0: AtStart = AtStart::Within(0.0);

    #[test]
    fn crossings_of_simple_quadratics() {
        // (x - 2)(x + 1) = x^2 - x - 2: negative at 0, first positive root 2.
        assert!((first_crossing(1.0, -1.0, -2.0, AT0) - 2.0).abs() < 1e-15);
        // -(x - 1)(x - 3) = -x^2 + 4x - 3: first root 1.
        assert!((first_crossing(-1.0, 4.0, -3.0, AT0) - 1.0).abs() < 1e-15);
        // Linear 2x - 4.
        assert!((first_crossing(0.0, 2.0, -4.0, AT0) - 2.0).abs() < 1e-15);
        // Never reaches zero.
        assert!(first_crossing(-1.0, 0.0, -1.0, AT0).is_infinite());
        // Violated at 0.
        assert_eq!(first_crossing(1.0, 0.0, 1.0, AT0), 0.0);
        // ... unless the caller has checked it holds: then on the bound, and the
        // excess x^2 + 1 - 1 = x^2 leaves it at once.
        assert_eq!(first_crossing(1.0, 0.0, 1.0, AtStart::Checked), 0.0);
        // On the bound at 0 and leaving it: 0; entering it: the other root.
        assert_eq!(first_crossing(1.0, 1.0, 0.0, AT0), 0.0);
        assert!((first_crossing(1.0, -3.0, 0.0, AT0) - 3.0).abs() < 1e-15);
        // Within the tolerance counts as on the bound.
        assert!((first_crossing(1.0, -3.0, 1e-9, AtStart::Within(1e-8)) - 3.0).abs() < 1e-15);
    }

    #[test]
    fn crossings_of_an_interval() {
        // 0.5 + 0.25 x in [0, 1]: the upper bound at x = 2.
        assert!((interval_crossing(0.5, 0.25, 0.0, 1.0, AT0) - 2.0).abs() < 1e-15);
        // Moving down: the lower bound at x = 2.
        assert!((interval_crossing(0.5, -0.25, 0.0, 1.0, AT0) - 2.0).abs() < 1e-15);
        // One-sided and moving away: never.
        assert!(interval_crossing(0.5, 1.0, 0.0, f64::INFINITY, AT0).is_infinite());
    }
}
