//! The L2R dexterous manipulator (arm and hand) and its reward API: the
//! schema, the MJCF scene (`manipulator.xml`) and the reward terms its
//! programs set (`reward.rs`).

#[cfg(feature = "mujoco")]
mod reward;
#[cfg(feature = "mujoco")]
mod robot;

#[cfg(feature = "mujoco")]
pub use robot::Manipulator;

use crate::lang::schema::{function, param, FunctionKind, ProgramKind, Schema, ValueType};

/// The scene's objects and sites, as L2R names them.
pub const OBJECTS: [&str; 9] = [
    "palm",
    "apple",
    "banana",
    "box",
    "bowl",
    "drawer_handle",
    "faucet_handle",
    "drawer_center",
    "rest_position",
];

/// The articulated joints.
pub const JOINTS: [&str; 2] = ["drawer", "faucet"];

/// `manipulator-reward`: L2R's Reward Coder API for the manipulator.
pub fn reward_schema() -> Schema {
    let obj = || ValueType::Name("object".into());
    Schema::new("manipulator-reward", ProgramKind::Reward)
        .describe("A 7-DoF Franka-like arm with a five-fingered hand over a table with an apple, a banana, a box, a bowl, a drawer and a faucet. Reward programs set terms; a model-predictive controller finds the motion.")
        .entity_set("object", &OBJECTS)
        .entity_set("joint", &JOINTS)
        .function(function(
            "set_l2_distance_reward",
            FunctionKind::Setter,
            vec![param("name_obj_A", obj(), "first object"), param("name_obj_B", obj(), "second object")],
            ValueType::Unit,
            "Reward bringing two objects close together",
        ))
        .function(function(
            "set_obj_orientation_reward",
            FunctionKind::Setter,
            vec![param("name_obj", obj(), "the object"), param("x_axis_rotation_radians", ValueType::Float, "target rotation about the world x axis in radians")],
            ValueType::Unit,
            "Reward an object orientation",
        ))
        .function(function(
            "set_joint_fraction_reward",
            FunctionKind::Setter,
            vec![
                param("name_joint", ValueType::Name("joint".into()), "the joint"),
                param("fraction", ValueType::Float, "0 closed, 1 fully open").range(0.0, 1.0),
            ],
            ValueType::Unit,
            "Reward a joint opening fraction",
        ))
        .function(function(
            "set_obj_z_position_reward",
            FunctionKind::Setter,
            vec![param("name_obj", obj(), "the object"), param("z_height", ValueType::Float, "target height above the floor in metres")],
            ValueType::Unit,
            "Reward an object height",
        ))
        .function(function(
            "set_sim2real_regularization_reward",
            FunctionKind::Setter,
            vec![],
            ValueType::Unit,
            "Penalise motion that would not carry over to the real robot: end-effector speed above 0.3 m/s, joint speed above 0.7 rad/s, object speed, the palm off its object when close, the hand open near it or closed far from it. lingo's reward layer has these terms in every plan; the paper's (`--profile l2r`) only in plans that call this",
        ))
        .function(function("reset_reward", FunctionKind::Reset, vec![], ValueType::Unit, "Restore every reward term to its default"))
        .function(function(
            "execute_plan",
            FunctionKind::Plan,
            vec![param("duration", ValueType::Float, "seconds to run the planner").default(2.0)],
            ValueType::Unit,
            "Run the planner with the current reward for the given time",
        ))
}

/// `manipulator-baseline`: the Code-as-Policies primitives L2R compares
/// against, named as its baseline prompt names them (appendix A.5): an
/// imperative program whose motions block until done and whose queries
/// read the scene as it is at that moment. They are host calls, run where
/// the program makes them by the baseline executor (`lingo::mpc::baseline`):
/// the palm is moved by inverse kinematics on the arm's position servos,
/// the hand by its finger servos.
pub fn baseline_schema() -> Schema {
    let obj = || ValueType::Name("object".into());
    Schema::new("manipulator-baseline", ProgramKind::Reward)
        .describe("A 7-DoF arm with a five-fingered hand driven by motion primitives, each run to completion before the next; queries return the scene's current state.")
        .entity_set("object", &OBJECTS)
        .entity_set("joint", &JOINTS)
        .function(function(
            "end_effector_to",
            FunctionKind::Host,
            vec![param("position_obj", ValueType::Vec(3), "palm centre target [x, y, z] in metres, world frame")],
            ValueType::Unit,
            "Move the palm centre to a position; returns when it is there (or after 4 s)",
        ))
        .function(function("end_effector_open", FunctionKind::Host, vec![], ValueType::Unit, "Open the hand"))
        .function(function("end_effector_close", FunctionKind::Host, vec![], ValueType::Unit, "Close the hand"))
        .function(function(
            "get_object_position",
            FunctionKind::Host,
            vec![param("obj_name", obj(), "the object")],
            ValueType::Vec(3),
            "The object's current position [x, y, z] in metres",
        ))
        .function(function(
            "get_normalized_joint_position",
            FunctionKind::Host,
            vec![param("joint_name", ValueType::Name("joint".into()), "the joint")],
            ValueType::Float,
            "The joint's current opening, 0 closed to 1 open",
        ))
        .function(function(
            "reset",
            FunctionKind::Host,
            vec![],
            ValueType::Unit,
            "Open the hand and move the palm back to its rest position",
        ))
}
