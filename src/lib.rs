//! graspwell: how hard can a compliant grasp of a flexible object be shaken before it
//! slips or damages the object, and which grasp holds best.
//!
//! The formulation is `MODEL.md` (shared design notes); section numbers in the docs
//! refer to it. Units are SI everywhere: m, N, N m, rad, Pa, J. Frames follow the
//! monogram notation: `x_wo` is the pose X_WO of frame O in frame W, `p_oc` the position
//! of C's origin in O, `r_wc` the rotation R_WC.
//!
//! Layout, in dependency order: [`hand`] (hand models and kinematics) and [`grasp`]
//! (the grasp quantities G, J, C, K, K_O) are the model; [`cli`] renders it for people.

pub mod analysis;
pub mod cli;
pub mod error;
pub mod grasp;
pub mod hand;
pub mod io;
pub mod linalg;
pub mod object;
pub mod study;

pub use error::{Error, Result};
