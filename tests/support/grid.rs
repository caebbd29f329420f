//! A refined brute-force maximisation over a box, for checking the cone programme's
//! optimum (tests/optimal_squeeze.rs, tests/optimal_stress.rs, tests/soft_contacts.rs).

/// Refined brute-force search over a box of null-space coordinates: a grid of `pts`
/// points per axis, then around the best point a grid of the same size with a tenth of
/// the spacing, `levels` times. The margin is concave in y (the hypograph is the
/// projection of the programme's convex feasible set), so refinement finds its
/// maximum; the box must contain it in its interior (checked).
pub fn grid_max(
    dim: usize,
    half_width: f64,
    pts: usize,
    levels: usize,
    margin: &mut dyn FnMut(&[f64]) -> f64,
) -> (f64, Vec<f64>) {
    let mut centre = vec![0.0; dim];
    let mut h = 2.0 * half_width / (pts - 1) as f64;
    let mut best = (f64::NEG_INFINITY, centre.clone());
    for level in 0..=levels {
        let half = (pts - 1) / 2;
        let total = pts.pow(dim as u32);
        for idx in 0..total {
            let mut y = vec![0.0; dim];
            let mut r = idx;
            for (k, yk) in y.iter_mut().enumerate() {
                *yk = centre[k] + (r % pts) as f64 * h - half as f64 * h;
                r /= pts;
            }
            let m = margin(&y);
            if m > best.0 {
                best = (m, y);
            }
        }
        if level == 0 {
            for k in 0..dim {
                assert!(
                    best.1[k].abs() < half_width - 1.5 * h,
                    "grid optimum on the box boundary: widen the box"
                );
            }
        }
        centre = best.1.clone();
        h /= 10.0;
    }
    best
}

/// The brute-force search's best margin `best` against the programme's optimum
/// `optimum`: the grid cannot beat the optimum (beyond the solver's 1e-6), and its
/// finest spacing leaves it within 1e-4 of it.
pub fn assert_grid_meets(best: f64, optimum: f64) {
    assert!(
        best <= optimum * (1.0 + 1e-6),
        "grid {best} above the optimum {optimum}"
    );
    assert!(
        (best - optimum).abs() / optimum.abs() <= 1e-4,
        "grid {best} vs optimum {optimum}"
    );
}
