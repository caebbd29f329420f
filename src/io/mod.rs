//! Reading the files a user writes: scenario files (a grasp to analyse). Hand files are
//! read by [`crate::hand::load_hand`].

pub mod scenario;
pub mod search;
pub mod task;

pub use scenario::{NamedDirection, ObjectSpec, Scenario, Variant, load_scenario, parse_scenario};
pub use search::search_space;
pub use task::{
    Task, Waypoint, check_task, load_task, move_directions, parse_task, straight_accelerations,
    straight_move, waypoint_accelerations, waypoint_move,
};
