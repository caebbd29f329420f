//! Scenario files: a hand, an object, where each finger touches it, the squeeze,
//! analysis settings and the disturbance directions. TOML, SI units (m, N, N m, rad,
//! Pa, J). See the README for every field.
//!
//! ```toml
//! hand = "../robots/paper_hand.toml"     # relative to this file
//!
//! [object]
//! kind = "beam"                          # "rigid", "matrix" or "beam"
//! position = [0.0, 0.0, 0.12]            # p_WO, m
//! rpy = [0.0, 0.0, 0.0]                  # R_WO, rad (URDF roll-pitch-yaw)
//! length = 0.3                           # beam length, m
//! diameter = 0.01                        # solid circle, m (or j_z = ..., m^4)
//! young_modulus = [15e9, 69e9]           # Pa, one column each (or material = ["wood", ...])
//! e_max = 0.05                           # J, optional
//!
//! [[contact]]
//! finger = "f2"
//! x = -0.1                               # beam: axial position in O, m
//! side = "-y"                            # beam: outward normal of the touched surface, in O
//!
//! [squeeze]
//! lambda = 20.0                          # N, the hardest push
//!
//! [[direction]]
//! name = "(-s,0,-s)"
//! force = [-0.7071067811865476, 0.0, -0.7071067811865476]   # N per unit alpha, in W
//! ```

use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;

use crate::analysis::validate::{
    ALPHA_TOLERANCE_MAX, PRELOAD_STEPS_MAX, STEP_TOLERANCE_MAX, STEP_TOLERANCE_MIN,
    direction_problem, gain_problem, normal_positive_problem, pattern_problem, show,
};
use crate::analysis::{Direction, Grasp, Settings, Squeeze};
use crate::error::FeRodError;
use crate::error::{Error, ObjectError, Result, Source};
use crate::fsio::read_text;
use crate::grasp::contact_frame;
use crate::hand::{LoadedHand, load_hand, parse_toml};
use crate::object::fe_rod::{ACCURACY_MIN, ELEMENTS_DEFAULT, POISSON_DEFAULT, RodSpec};
use crate::object::{ObjectModel, SectionShape, circle_second_moment, material_young_modulus};
use crate::shape::{
    BoxFace, End, MeshOptions, NormalMode, Repair, Shape, SurfacePoint, SurfaceTolerance,
    on_surface, project, read_mesh, surface_frame,
};

mod contacts;
mod fe;
mod grasp;
mod mechanics;
mod parse;
mod settings;
mod surface;
mod tables;
mod types;
mod variants;

use contacts::*;
pub use fe::beam_object;
use fe::*;
use mechanics::*;
pub use parse::parse_scenario;
use settings::*;
use surface::*;
use tables::*;
pub use types::{NamedDirection, ObjectSpec, Scenario, Variant};
use variants::*;

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Load and validate a scenario file (and the hand file it names).
pub fn load_scenario(path: &Path) -> Result<Scenario> {
    parse_scenario(&read_text(path)?, path)
}

/// The shapes `object.shape` may name.
pub const SHAPES: [&str; 6] = ["box", "cylinder", "sphere", "capsule", "beam", "mesh"];

/// Most distance (as a fraction of the shape's size, [`Shape::size`]) from which a
/// contact given by a point alone is projected onto the surface: a point farther away
/// is more likely in the wrong frame or unit than meant.
pub const PROJECTION_REACH: f64 = 0.1;

type Bad<'a> = dyn Fn(&str, String) -> Error + 'a;
