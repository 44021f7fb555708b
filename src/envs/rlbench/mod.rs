//! RLingua's RLBench half on lingo's rapier Panda: tasks with RLBench's
//! semantics built from simple shapes, 6-D pose control (a gripper
//! displacement, an Euler-angle change and an open flag, tracked by the
//! Panda's IK with orientation), and RLingua's three host primitives.
//!
//! The stages, as the Panda's: `primitives` (the host functions and the
//! generic `rlbench-pose` schema), `tasks` (the task table and the
//! per-task schemas, always built), then behind the `panda` feature
//! `scenes` (each task's furniture, randomisation and success check) and
//! `env` (the episode loop, and running a controller in it).

#[cfg(feature = "panda")]
pub mod env;
mod primitives;
#[cfg(feature = "panda")]
mod scenes;
mod tasks;

pub use primitives::{
    buffer_action, normalize_euler, pose_schema, step_towards, with_primitives, wrap_angle,
    ACTION_LIMIT, CLOSE_DISTANCE, EULER_LIMIT_PER_ACTION_LIMIT, OUTPUT_DOC,
};
pub use tasks::{Group, PoseInput, Task, TASKS};
