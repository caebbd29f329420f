//! Rolling at the contacts in the evaluation of a state (docs/model.md section 11.4),
//! with the first-order kinematics of src/object/rolling.rs.
//!
//! Without rolling, each contact is one material point of the object (its deformed
//! frame X_OS of section 3 / 11.2 (F5)) and one of the pad (p_TC of section 1.4). With
//! rolling, at every evaluated state and for every contact i:
//!
//! 1. theta_i, the rotation of the pad (its tip link T) relative to the surface's
//!    material frame S since the path's first state (the preloaded state, where rolling
//!    is zero: the preload of section 4.3 keeps material points), from R_WT of forward
//!    kinematics and R_WS = R_WO R_OS ([`crate::object::rolling::relative_rotation`]);
//! 2. the contact frame rolls on the object: X_OC = X_OS X_SC with X_SC from (R1)
//!    ([`crate::object::rolling::rolled_offset`]): the point moves by d in the tangent
//!    plane, the normal turns by phi_obj relative to the object;
//! 3. the pad's contact point follows the normal on the pad's sphere:
//!    p_TC = p_TC,0 + rho (R_TW z_WC - n_T,0), with n_T,0 the normal in T at the
//!    reference, which is (R1)'s d on the pad (its arc is rho times the normal's turn
//!    relative to the pad). The hand Jacobian of section 1.4 is taken at that point:
//!    it is the pad's material point in contact now, and without sliding its velocity
//!    is what compatibility (M6) needs.
//!
//! G, J, C, K and the force components f = R_OC^T F then follow from the rolled
//! frames. The tangent (M7) keeps the contact points' derivative of the object model
//! alone (the rolling part of dG f is not in Gamma): the equilibrium correction of
//! every step (section 2.6) takes up what that leaves, as it does for the changes of J
//! and K. Buffers are allocated once per workspace; nothing here allocates per step.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use super::Grasp;
use crate::hand::HandData;
use crate::object::rolling::{Curvature, relative_rotation, rolled_offset};

/// Per-contact rolling state of one workspace.
#[derive(Debug, Clone)]
pub(crate) struct RollingContacts {
    k_obj: Vec<Curvature>,
    rho: Vec<f64>,
    /// R_ST at the reference state (the pad's orientation in the surface's frame).
    r_st0: Vec<UnitQuaternion<f64>>,
    /// The inward normal in the tip link at the reference state.
    n_t0: Vec<Vector3<f64>>,
    /// X_SC of the last evaluation, for the residual of a corrected state.
    offsets: Vec<Isometry3<f64>>,
    /// The pads' contact points in their tip links at the last evaluation (m).
    pub p_tc: Vec<Vector3<f64>>,
}

impl RollingContacts {
    /// Buffers for `grasp`, `None` when its object does not roll (docs/model.md 11.4).
    pub fn new(grasp: &Grasp) -> Option<Self> {
        let k = grasp.object.rolling()?;
        let n = k.len();
        Some(RollingContacts {
            k_obj: k.to_vec(),
            rho: grasp
                .fingers
                .iter()
                .map(|&f| grasp.hand.fingers[f].pad.radius)
                .collect(),
            r_st0: vec![UnitQuaternion::identity(); n],
            n_t0: vec![Vector3::z(); n],
            offsets: vec![Isometry3::identity(); n],
            p_tc: vec![Vector3::zeros(); n],
        })
    }

    /// Roll the material frames `frames` (X_OS in, X_OC out, in O) at the object pose
    /// `x_wo` and the tip poses of `hand` (forward kinematics done), and set
    /// [`RollingContacts::p_tc`] from the material points `p_tc0` of the preload.
    /// `reference`: this state is the path's first; rolling is measured from it (and
    /// is zero there: frames and points are left as they are).
    pub fn roll(
        &mut self,
        grasp: &Grasp,
        hand: &HandData,
        x_wo: &Isometry3<f64>,
        reference: bool,
        p_tc0: &[Vector3<f64>],
        frames: &mut [Isometry3<f64>],
    ) {
        for (i, x) in frames.iter_mut().enumerate() {
            let r_wt = hand.x_wt[grasp.fingers[i]].rotation;
            let r_ws = x_wo.rotation * x.rotation;
            if reference {
                self.r_st0[i] = r_ws.inverse() * r_wt;
                self.n_t0[i] = r_wt.inverse() * (r_ws * Vector3::z());
                self.offsets[i] = Isometry3::identity();
                self.p_tc[i] = p_tc0[i];
                continue;
            }
            let theta = relative_rotation(&r_ws, &r_wt, &self.r_st0[i]);
            // K_obj is positive semi-definite (checked by ObjectModel::with_rolling) and
            // the pad's I / rho positive definite, so the sum is invertible.
            let off = rolled_offset(&self.k_obj[i], self.rho[i], &theta)
                .unwrap_or_else(Isometry3::identity);
            self.offsets[i] = off;
            *x *= off;
            let n_t = r_wt.inverse() * (x_wo.rotation * x.rotation * Vector3::z());
            self.p_tc[i] = p_tc0[i] + (n_t - self.n_t0[i]) * self.rho[i];
        }
    }

    /// Apply the last evaluation's rolled offsets to material frames `frames` (X_OS in,
    /// X_OC out): the residual of a state that differs from the evaluated one by an
    /// equilibrium correction, whose change of the rolling is of second order.
    pub fn reapply(&self, frames: &mut [Isometry3<f64>]) {
        for (x, off) in frames.iter_mut().zip(&self.offsets) {
            *x *= off;
        }
    }
}
