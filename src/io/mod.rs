//! Reading the files a user writes: scenario files (a grasp to analyse). Hand files are
//! read by [`crate::hand::load_hand`].

pub mod scenario;

pub use scenario::{NamedDirection, ObjectSpec, Scenario, Variant, load_scenario};
