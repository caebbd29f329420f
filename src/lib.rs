//! graspwell: how hard can a compliant grasp of a flexible object be shaken before it
//! slips or damages the object, and which grasp holds best.
//!
//! The formulation is `MODEL.md` (shared design notes); section numbers in the docs
//! refer to it. Units are SI everywhere: m, N, N m, rad, Pa, J. Frames follow the
//! monogram notation: `x_wo` is the pose X_WO of frame O in frame W, `p_oc` the position
//! of C's origin in O, `r_wc` the rotation R_WC.
//!
//! Layout, in dependency order:
//! - the model: [`hand`] (hand models, kinematics), [`grasp`] (G, J, C, K, K_O),
//!   [`object`] (rigid, matrix and beam objects), [`linalg`] (small in-place kernels);
//! - [`analysis`]: preload and alpha_max (continuation and linear mode);
//! - [`io`] (scenario files) and [`study`] (tables and sweeps over a scenario);
//! - [`cli`]: the command line, rendering for people and pipelines.

// Numerical kernels index several arrays with one index (contact i's rows of J, its
// frame, its force); iterator chains would hide the algebra they implement.
#![allow(clippy::needless_range_loop)]

pub mod analysis;
pub mod cli;
pub mod error;
pub mod grasp;
pub mod hand;
pub mod io;
pub mod linalg;
pub mod object;
pub mod planner;
pub mod shape;
pub mod study;

pub use error::{Error, Result};
