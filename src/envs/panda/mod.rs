//! The Franka Panda tasks of panda_gym on rapier, and their controller
//! schemas.
//!
//! A pipeline of small stages, as rapier's own: the robot [`model`] (a data
//! file written from Franka's published parameters), analytic
//! [`kinematics`], differential inverse kinematics as a QP ([`ik`]), the
//! rapier [`scene`] (with a broad phase sized for it), the five
//! [`task`]s, and the Gymnasium-like [`env`](mod@env) that ties them
//! together. [`binding`] maps env observations to a
//! `panda-*` schema's inputs and a controller's output back to an action.

pub mod binding;
mod broad_phase;
pub mod env;
pub mod ik;
pub mod kinematics;
pub mod model;
pub mod scene;
mod schema;
pub mod task;

pub use schema::{pick_and_place_schema, push_schema, reach_schema, slide_schema, stack_schema};
