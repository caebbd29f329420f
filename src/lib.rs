//! graspwell: how hard can a compliant grasp of a flexible object be shaken before it
//! slips or damages the object, and which grasp holds best.
//!
//! alpha_max(d) is the largest disturbance alpha d (a wrench in the world frame W,
//! ramped quasi-statically from a squeezed grasp) that the grasp withstands before a
//! contact leaves its friction cone or lets go, the object stores more elastic energy
//! than it bears, the grasp turns unstable, or a joint reaches a limit. The planner
//! searches contact placement, servo gains and squeeze for the grasp whose worst-case
//! margin min_j alpha_max(d_j) / s_j over a task's directions is largest.
//!
//! The formulation as implemented is `docs/model.md` in the repository; "section N" and
//! "eq. N" in these docs refer to it (equation numbers are the paper's). Units are SI
//! everywhere: m, N, N m, rad, Pa, J. Frames follow the monogram notation: `x_wo` is
//! the pose X_WO of frame O in frame W, `p_oc` the position of C's origin in O, `r_wc`
//! the rotation R_WC.
//!
//! # Modules, in dependency order
//!
//! - [`error`]: the typed errors ([`Error`]) that name the file or argument, the field
//!   and what is wrong, and their exit codes;
//! - [`linalg`]: small in-place dense kernels (Cholesky solves) for the inner loop;
//! - [`hand`]: hand models from a URDF and a hand description file, forward
//!   kinematics, point Jacobians and inverse kinematics on a preallocated `HandData`;
//! - [`object`]: object models (rigid, compliance matrix, the paper's Euler-Bernoulli
//!   beam): the compliance C_obj at the contacts and the deformed contact frames;
//! - [`grasp`]: the grasp quantities: contact frames, G and null(G), J in contact
//!   frames, C = C_obj + C_tip + J C_q J^T, K = C^-1 and K_O = G K G^T;
//! - [`analysis`]: placement and preload, alpha_max by continuation and in linear mode
//!   (closed form), the cone programme of the optimal squeeze, and the checks of what
//!   a library user hands them ([`analysis::validate`]);
//! - [`io`]: scenario files (a grasp to analyse, with an optional `[search]` table) and
//!   task files (the directions a move causes, with their required magnitudes);
//! - [`study`]: tables and sweeps over a scenario (the paper's Table 1 and Figure 4);
//! - [`planner`]: the grasp planner (scrambled Halton sampling, then a pattern-search
//!   refinement; parallel and deterministic whatever the thread count), and
//!   [`planner::PreparedGrasp`] to check a chosen grasp against new directions;
//! - [`report`]: what a controller needs to execute a grasp ([`report::GraspReport`]:
//!   q at contact, q_ref, torques, contact points, normals and forces in O and W, X_WO,
//!   alpha_max per direction) and the versioned envelope of every JSON report;
//! - [`view`]: the scene of a grasp as plain data (links, object, contacts, cones,
//!   forces, direction), drawn as an offline HTML page (three.js) and a three-view SVG;
//!
//! The command line (`graspwell`, rendering for people and pipelines) is a crate of its
//! own (`graspwell-cli`, in `cli/`) built on this one; the library depends on none of
//! the command line's crates (argument parsing, progress bars, signals, plots).
//!
//! # Example: plan a grasp, then check it
//!
//! Plan the paper's beam grasp (`examples/paper_plan.toml`: hand, beam, friction and
//! the `[search]` ranges) against the six directions of `examples/paper_task.toml`
//! with a small budget, then place and preload the chosen grasp once more and compute
//! alpha_max along one direction with the analysis alone:
//!
//! ```
//! use std::path::Path;
//! use graspwell::analysis::alpha_max;
//! use graspwell::io::{load_scenario, load_task};
//! use graspwell::planner::{Placement, Planner, PreparedGrasp, workspace};
//! use graspwell::shape::SurfacePoint;
//!
//! # fn main() -> graspwell::Result<()> {
//! let root = Path::new(env!("CARGO_MANIFEST_DIR"));
//! let scenario = load_scenario(&root.join("examples/paper_plan.toml"))?;
//! let task = load_task(&root.join("examples/paper_task.toml"))?;
//!
//! // A small budget and a fixed seed: the same result on any number of threads.
//! let plan = Planner::from_scenario(&scenario, &task.directions)?
//!     .budget(64)
//!     .seed(1)
//!     .run()?;
//! let best = plan.best.as_ref().expect("a feasible grasp among 64 candidates");
//!
//! // The choice lies within the scenario's [search] ranges: lambda in [5, 40] N, the
//! // supports f2 and f3 under the beam in x [-0.14, -0.06] and [0.06, 0.14] m.
//! assert!((5.0..=40.0).contains(&best.lambda));
//! let Placement::Surface { point: SurfacePoint::Side { h: x, .. } } = best.design.placements[1]
//! else {
//!     unreachable!("a beam's contacts are Side points: h the axial position")
//! };
//! assert!((-0.14..=-0.06).contains(&x));
//!
//! // Check it: place and preload the chosen design, then alpha_max along the first
//! // direction, (-s, 0, -s), a unit force in W (so alpha_max is in N).
//! let grasp = PreparedGrasp::new(&scenario, &best.design)?;
//! let mut ws = workspace(&scenario)?;
//! let d = &task.directions[0];
//! let r = alpha_max(&grasp.grasp, &grasp.preloaded, &d.direction, &scenario.settings, &mut ws)?;
//!
//! // The grasp holds a positive load, the planner's own evaluation of that direction
//! // is this one (the search is deterministic), its margin is alpha_max / s_j, and the
//! // candidate's score is the smallest margin over the task.
//! let planned = &best.directions[0];
//! assert!(r.alpha_max > 0.0);
//! assert_eq!(planned.alpha_max, r.alpha_max);
//! assert_eq!(planned.margin, r.alpha_max / d.required);
//! let worst = best.directions.iter().map(|x| x.margin).fold(f64::INFINITY, f64::min);
//! assert_eq!(best.score, worst);
//! assert!(best.score <= planned.margin);
//! # Ok(()) }
//! ```
//!
//! `examples/pick_and_place.rs` is the same loop for a pipeline: plan once, then check
//! each move's d'Alembert loads against the chosen grasp before executing it.

// Numerical kernels index several arrays with one index (contact i's rows of J, its
// frame, its force); iterator chains would hide the algebra they implement.
#![warn(missing_docs)]
#![allow(clippy::needless_range_loop)]

pub mod analysis;
pub mod contact;
pub mod error;
pub mod fsio;
pub mod grasp;
pub mod hand;
pub mod io;
pub mod linalg;
pub mod object;
pub mod planner;
pub mod pose;
pub mod report;
pub mod shape;
pub mod study;
pub mod view;

pub use error::{Error, Result};
