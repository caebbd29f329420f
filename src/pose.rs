//! A pose written for people and pipelines: the position and the rotation of a frame
//! as a unit quaternion and as a matrix (SI: m). One type for every output that states
//! a pose (the executable grasp's X_WO, a planned candidate's object pose), so readers
//! parse one layout.

use nalgebra::Isometry3;
use serde::Serialize;

/// A pose X_AB: position (m) and rotation, as a unit quaternion and as a matrix.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Pose {
    /// p_AB: B's origin in A (m).
    pub position: [f64; 3],
    /// R_AB as a unit quaternion (w, x, y, z), sign chosen so that w >= 0.
    pub quaternion_wxyz: [f64; 4],
    /// R_AB, row-major: `rotation[i][j]` is row i, column j (column j is B's axis j in A).
    pub rotation: [[f64; 3]; 3],
}

impl Pose {
    /// The pose of `x`.
    pub fn of(x: &Isometry3<f64>) -> Self {
        let mut quat = *x.rotation.quaternion();
        if quat.w < 0.0 {
            quat = -quat;
        }
        Pose {
            position: x.translation.vector.into(),
            quaternion_wxyz: [quat.w, quat.i, quat.j, quat.k],
            rotation: {
                let m = x.rotation.to_rotation_matrix().into_inner();
                std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
            },
        }
    }
}
