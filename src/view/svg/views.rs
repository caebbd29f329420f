//! The three orthographic views of W (front x-z, side y-z, top x-y): the axes of W
//! that go right and up on the page and the one toward the viewer; and the 2-D convex
//! hull that a convex primitive's projected outline points are drawn as.

use nalgebra::Vector3;

/// A view: which axes of W go right and up, and which comes towards the viewer.
pub(super) struct View {
    pub(super) name: &'static str,
    pub(super) right: Vector3<f64>,
    pub(super) up: Vector3<f64>,
    pub(super) toward: Vector3<f64>,
}

pub(super) fn views() -> [View; 3] {
    [
        View {
            name: "front (x-z), seen from -y",
            right: Vector3::x(),
            up: Vector3::z(),
            toward: -Vector3::y(),
        },
        View {
            name: "side (y-z), seen from +x",
            right: Vector3::y(),
            up: Vector3::z(),
            toward: Vector3::x(),
        },
        View {
            name: "top (x-y), seen from +z",
            right: Vector3::x(),
            up: Vector3::y(),
            toward: Vector3::z(),
        },
    ]
}

/// Convex hull of 2-D points (Andrew's monotone chain), counter-clockwise.
pub(super) fn hull(mut p: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut lower: Vec<(f64, f64)> = Vec::new();
    for &q in &p {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], q) <= 0.0 {
            lower.pop();
        }
        lower.push(q);
    }
    let mut upper: Vec<(f64, f64)> = Vec::new();
    for &q in p.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], q) <= 0.0 {
            upper.pop();
        }
        upper.push(q);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

#[cfg(test)]
mod tests {
    use super::hull;

    #[test]
    fn hull_of_a_square_with_an_inner_point_is_its_corners() {
        let h = hull(vec![
            (0.0, 0.0),
            (1.0, 0.0),
            (1.0, 1.0),
            (0.0, 1.0),
            (0.5, 0.5),
        ]);
        assert_eq!(h.len(), 4);
        assert!(!h.contains(&(0.5, 0.5)));
    }
}
