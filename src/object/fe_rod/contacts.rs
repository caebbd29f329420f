//! An FE rod on a contact layout: its compliances (F4) and frames (F5), docs/model.md section 11.2.

use nalgebra::{DMatrix, DVector, Isometry3, Vector3};

use crate::error::FeRodError;

use super::FeRod;

/// Whether every contact pushes to one side: the inward normals' components across the
/// axis (in O's y-z plane) all lie in an open half-plane (their largest angular gap
/// exceeds pi), or some normal has none. Such contacts cannot squeeze the rod: no
/// combination of pushes (f_z >= 0) cancels across the axis.
fn one_sided(x0_oc: &[Isometry3<f64>]) -> bool {
    let mut angles: Vec<f64> = Vec::with_capacity(x0_oc.len());
    for x in x0_oc {
        let n = x.rotation * Vector3::z();
        if n.y.hypot(n.z) < 1e-9 {
            return true;
        }
        angles.push(n.z.atan2(n.y));
    }
    angles.sort_by(f64::total_cmp);
    let mut gap: f64 = angles[0] + 2.0 * std::f64::consts::PI - angles[angles.len() - 1];
    for w in angles.windows(2) {
        gap = gap.max(w[1] - w[0]);
    }
    gap > std::f64::consts::PI + 1e-9
}

/// An FE rod on a contact layout: the compliances the analysis uses, computed once.
#[derive(Debug, Clone)]
pub struct FeContacts {
    /// The rod.
    pub rod: FeRod,
    /// Displacement of contact point i per unit force at contact j, 3n x 3n, O
    /// components (m/N).
    pub c_o: DMatrix<f64>,
    /// Rotation vector of contact i's section per unit force at contact j, 3n x 3n, O
    /// components (rad/N).
    pub t_o: DMatrix<f64>,
}

impl FeContacts {
    /// The rod `rod` on contacts `x0_oc` (undeformed frames in O, z = inward normal),
    /// its mesh refined with a node at every contact section
    /// ([`FeRod::with_nodes_at`]), so that the compliances are beam theory's.
    /// Errors: fewer than two contacts, a contact off the rod's length or surface, a
    /// normal that is not the surface's inward normal, contacts that all push to one
    /// side, compliances that overflow.
    pub fn new(rod: FeRod, x0_oc: &[Isometry3<f64>]) -> Result<Self, FeRodError> {
        if x0_oc.len() < 2 {
            return Err(FeRodError::ContactCount { got: x0_oc.len() });
        }
        let half = 0.5 * rod.length;
        for (i, x0) in x0_oc.iter().enumerate() {
            let p = x0.translation.vector;
            if !p.iter().all(|v| v.is_finite()) {
                return Err(FeRodError::OffRod {
                    contact: i,
                    x: p.x,
                    half_length: half,
                });
            }
            if p.x.abs() > half * (1.0 + 1e-12) {
                return Err(FeRodError::OffRod {
                    contact: i,
                    x: p.x,
                    half_length: half,
                });
            }
            if let Some(e) = rod.shape.surface_problem(i, x0) {
                return Err(e);
            }
        }
        if one_sided(x0_oc) {
            return Err(FeRodError::OneSided);
        }
        let points: Vec<Vector3<f64>> = x0_oc.iter().map(|x| x.translation.vector).collect();
        let xs: Vec<f64> = points.iter().map(|p| p.x).collect();
        let rod = rod.with_nodes_at(&xs)?;
        let (c_o, t_o) = rod.point_compliance(&points);
        if c_o.iter().chain(t_o.iter()).any(|v| !v.is_finite()) {
            return Err(FeRodError::Overflow);
        }
        Ok(FeContacts { rod, c_o, t_o })
    }

    /// C_obj in the undeformed contact frames: block (i, j) = R0_OCi^T C_O,ij R0_OCj
    /// (m/N).
    pub fn c_obj(&self, x0_oc: &[Isometry3<f64>]) -> DMatrix<f64> {
        let n = x0_oc.len();
        let mut c = DMatrix::zeros(3 * n, 3 * n);
        for i in 0..n {
            let ri = x0_oc[i].rotation.to_rotation_matrix();
            for j in 0..n {
                let rj = x0_oc[j].rotation.to_rotation_matrix();
                let b = ri.matrix().transpose()
                    * self.c_o.fixed_view::<3, 3>(3 * i, 3 * j)
                    * rj.matrix();
                c.view_mut((3 * i, 3 * j), (3, 3)).copy_from(&b);
            }
        }
        (&c + c.transpose()) * 0.5
    }

    /// Deformed contact frames X_OC (into `out`) under contact forces `f_o` (N, in O):
    /// the point moves by sum_j C_O,ij F_j, the frame turns with its section by the
    /// rotation vector sum_j T_ij F_j. No allocation.
    pub fn deformed_frames(
        &self,
        x0_oc: &[Isometry3<f64>],
        f_o: &[Vector3<f64>],
        out: &mut [Isometry3<f64>],
    ) {
        for (i, o) in out.iter_mut().enumerate() {
            let (mut d, mut th) = (Vector3::zeros(), Vector3::zeros());
            for (j, f) in f_o.iter().enumerate() {
                d += self.c_o.fixed_view::<3, 3>(3 * i, 3 * j) * f;
                th += self.t_o.fixed_view::<3, 3>(3 * i, 3 * j) * f;
            }
            let x0 = &x0_oc[i];
            let r = nalgebra::UnitQuaternion::from_scaled_axis(th) * x0.rotation;
            *o = Isometry3::from_parts((x0.translation.vector + d).into(), r);
        }
    }

    /// Change of the contact points (m, in O) for a change `df_o` of the contact forces
    /// (N, in O): linear, so exact.
    pub fn points_jvp(&self, df_o: &[Vector3<f64>], out: &mut [Vector3<f64>]) {
        for (i, o) in out.iter_mut().enumerate() {
            let mut d = Vector3::zeros();
            for (j, f) in df_o.iter().enumerate() {
                d += self.c_o.fixed_view::<3, 3>(3 * i, 3 * j) * f;
            }
            *o = d;
        }
    }

    /// Stored energy 1/2 sum_ij F_i^T C_O,ij F_j (J) for contact forces in O (N).
    pub fn energy_o(&self, f_o: &[Vector3<f64>]) -> f64 {
        let f = DVector::from_iterator(3 * f_o.len(), f_o.iter().flat_map(|v| v.iter().copied()));
        0.5 * f.dot(&(&self.c_o * &f))
    }
}
