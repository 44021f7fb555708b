//! The L2R quadruped and its reward API: the schema, the MJCF model
//! (`quadruped.xml`), and the reward terms its programs set
//! (`reward.rs`).

#[cfg(feature = "mujoco")]
mod reward;
#[cfg(feature = "mujoco")]
mod robot;

#[cfg(feature = "mujoco")]
pub use robot::Quadruped;

use crate::lang::schema::{function, param, FunctionKind, Schema, ValueType};

/// The four feet, as L2R names them.
pub const FEET: [&str; 4] = ["front_left", "back_left", "front_right", "back_right"];

/// `quadruped-reward`: L2R's Reward Coder API for the quadruped.
pub fn reward_schema() -> Schema {
    let f = ValueType::Float;
    Schema::new("quadruped-reward", crate::lang::schema::ProgramKind::Reward)
        .describe("A 12-DoF quadruped (3 joints per leg), about 0.3 m torso height standing. Reward programs set targets for the torso and feet; a model-predictive controller finds the motion.")
        .entity_set("foot", &FEET)
        .function(
            function(
                "set_torso_targets",
                FunctionKind::Setter,
                vec![
                    param("target_torso_height", f.clone(), "torso height above the ground in metres").optional().range(0.0, 1.0),
                    param("target_torso_pitch", f.clone(), "pitch in radians; positive looks up").optional().range(-3.15, 3.15),
                    param("target_torso_roll", f.clone(), "roll in radians").optional().range(-3.15, 3.15),
                    param("target_torso_location_xy", ValueType::Vec(2), "world xy position in metres").optional(),
                    param("target_torso_velocity_xy", ValueType::Vec(2), "velocity in the torso frame (x forward, y left) in m/s").optional(),
                    param("target_torso_heading", f.clone(), "heading in radians in [0, 2π): 0 east, π/2 north, π west").optional().range(0.0, std::f64::consts::TAU),
                    param("target_turning_speed", f.clone(), "yaw rate in rad/s").optional(),
                ],
                ValueType::Unit,
                "Set torso targets",
            )
            .exactly_one_unset(&["target_torso_location_xy", "target_torso_velocity_xy"])
            .exactly_one_unset(&["target_torso_heading", "target_turning_speed"]),
        )
        .function(function(
            "set_feet_pos_parameters",
            FunctionKind::Setter,
            vec![
                param("foot_name", ValueType::Name("foot".into()), "which foot"),
                param("lift_height", f.clone(), "foot height above the ground in metres; 0 touches the ground").optional(),
                param("extend_forward", f.clone(), "forward offset from the hip in metres").optional(),
                param("move_inward", f.clone(), "inward offset from the hip in metres").optional(),
            ],
            ValueType::Unit,
            "Set a foot's position targets; `()` disables a term",
        ))
        .function(function(
            "set_feet_stepping_parameters",
            FunctionKind::Setter,
            vec![
                param("foot_name", ValueType::Name("foot".into()), "which foot"),
                param("stepping_frequency", f.clone(), "steps per second").range(0.0, 10.0),
                param("air_ratio", f.clone(), "fraction of a cycle in the air").range(0.0, 1.0),
                param("phase_offset", f.clone(), "phase of this foot in the cycle").range(0.0, 1.0),
                param("swing_up_down", f.clone(), "step height in metres"),
                param("swing_forward_back", f.clone(), "step length in metres"),
                param("should_activate", ValueType::Bool, "whether the stepping term is on"),
            ],
            ValueType::Unit,
            "Make a foot step periodically; its target follows max(a sin(2πbt + c), 0)",
        ))
        .function(function("reset_reward", FunctionKind::Reset, vec![], ValueType::Unit, "Restore every reward term to its default"))
        .function(function(
            "execute_plan",
            FunctionKind::Plan,
            vec![param("plan_duration", f, "seconds to run the planner").default(2.0)],
            ValueType::Unit,
            "Run the planner with the current reward for the given time",
        ))
}

/// `quadruped-baseline`: the Code-as-Policies primitives L2R compares
/// against, named as its baseline prompt names them (appendix A.5): the
/// setters choose a motion, `execute_plan` runs it for a while. They are
/// host calls, run where the program makes them by the baseline executor
/// (`lingo::mpc::baseline`): joint targets by the legs' position servos,
/// walking and heading by the planner with a fixed locomotion reward.
pub fn baseline_schema() -> Schema {
    let f = ValueType::Float;
    Schema::new(
        "quadruped-baseline",
        crate::lang::schema::ProgramKind::Reward,
    )
    .describe(
        "A 12-DoF quadruped driven by motion primitives: set joint targets or a walking command, then run it with execute_plan.",
    )
    .entity_set("leg", &FEET)
    .function(function(
        "set_target_joint_angles",
        FunctionKind::Host,
        vec![
            param("leg_name", ValueType::Name("leg".into()), "which leg"),
            param(
                "target_joint_angles",
                ValueType::Vec(3),
                "[abduction, hip, knee] in radians. Abduction > 0 swings the leg outward. Hip 0: upper leg parallel to the torso pointing backward; positive rotates it down (0.5π points straight down). Knee 0: lower leg folded onto the upper leg; only positive; 0.5π perpendicular, π straight. Standing: front legs [0, 1, 1.5], back legs [0, 0.75, 1.5]; sitting on the floor: all legs [0, 0, 0]",
            ),
        ],
        ValueType::Unit,
        "Hold one leg's three joints at the given angles (takes effect at the next execute_plan)",
    ))
    .function(function(
        "walk",
        FunctionKind::Host,
        vec![
            param("forward_speed", f.clone(), "forward speed in m/s"),
            param("sideway_speed", f.clone(), "leftward speed in m/s"),
            param("turning_speed", f.clone(), "yaw rate in rad/s; positive turns right"),
        ],
        ValueType::Unit,
        "Walk with the given velocities (takes effect at the next execute_plan)",
    ))
    .function(function(
        "head_towards",
        FunctionKind::Host,
        vec![param(
            "heading_direction",
            f.clone(),
            "heading in radians: 0 east, 0.5π north, π west, 1.5π south",
        )
        .range(0.0, std::f64::consts::TAU)],
        ValueType::Unit,
        "Turn to face a heading (takes effect at the next execute_plan)",
    ))
    .function(function(
        "execute_plan",
        FunctionKind::Host,
        vec![param("plan_duration", f, "seconds to run the motion").default(10.0)],
        ValueType::Unit,
        "Send the motion set so far to the robot and run it for the given time",
    ))
}
