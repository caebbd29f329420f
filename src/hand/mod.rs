//! Hand models: loading (URDF plus the hand description file), the constant model, and
//! kinematics on a preallocated workspace.

pub mod description;
pub mod kinematics;
pub mod model;
pub mod urdf;
mod urdf_hint;

pub use description::{LoadedHand, load_hand, parse_hand, parse_toml, read_toml};
pub use kinematics::{
    HandData, IkSettings, IkTarget, angular_jacobian, check_configuration,
    for_each_angular_jacobian_column, for_each_point_jacobian_column, forward_kinematics,
    inverse_kinematics, inverse_kinematics_points, point_jacobian,
};
pub use model::{ChainJoint, Finger, HandModel, JointKind, JointVar, Pad};
pub use model::{
    MAX_FINGERS, MAX_JOINT_VALUE, MAX_LENGTH, MAX_MIMIC_DEPTH, MIMIC_MULTIPLIER_RANGE,
};
pub use urdf::{
    FingerSpec, MAX_XML_DEPTH, UrdfTree, build_hand, hand_from_tips, parse_urdf, read_urdf,
    urdf_tree,
};
