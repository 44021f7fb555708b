//! The Franka Panda tasks of panda_gym on rapier, and their controller
//! schemas.
//!
//! A pipeline of small stages, as rapier's own: the robot `model` (a data
//! file written from Franka's published parameters), analytic
//! `kinematics`, differential inverse kinematics as a QP (`ik`), the
//! rapier `scene` (with a broad phase sized for it), the five `task`s,
//! and the Gymnasium-like `env` that ties them together. `binding` maps
//! env observations to a `panda-*` schema's inputs and a controller's
//! output back to an action.

//!
//! The schemas are data and always built; the simulation needs the
//! `panda` feature (rapier and clarabel).

#[cfg(feature = "panda")]
pub mod binding;
#[cfg(feature = "panda")]
mod broad_phase;
#[cfg(feature = "panda")]
pub mod env;
#[cfg(feature = "panda")]
pub mod ik;
#[cfg(feature = "panda")]
pub mod kinematics;
#[cfg(feature = "panda")]
pub mod model;
#[cfg(feature = "panda")]
pub mod scene;
mod schema;
#[cfg(feature = "panda")]
pub mod task;

pub use schema::{pick_and_place_schema, push_schema, reach_schema, slide_schema, stack_schema};
