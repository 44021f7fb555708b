//! # lingo
//!
//! Robot controllers and rewards written by large language models (or
//! people) in **lingo**, a typed, sandboxed subset of Rhai: checked against
//! the interface of the robot they drive, compiled into native closures,
//! and run at every step of a simulation.
//!
//! The crate is a stack of layers, each using only those below it
//! (`tests/architecture.rs` keeps the rule):
//!
//! - [`lang`] — extraction, parsing, the type checker, diagnostics, the IR
//!   and the closure compiler. Knows only schemas.
//! - [`runtime`] — what a host embeds: compile against a schema, bind
//!   inputs, call each step; the reference interpreter.
//! - [`envs`] — robots: their schemas (always built), the Panda tasks on
//!   rapier (feature `panda`) and the MuJoCo robots with their cost terms
//!   and tasks (feature `mujoco`).
//! - `mpc` (feature `mpc`) — planners over the MuJoCo robots (predictive
//!   sampling, iLQG), their settings, the receding-horizon loop and video
//!   (Language to Rewards).
//! - `rl` (feature `rl`) — TD3 and RLingua: reinforcement learning guided
//!   by a compiled lingo controller, on any env that implements its
//!   traits.
//! - `llm` (feature `llm`) — prompts, a Chat Completions client, recorded
//!   transcripts and the repair loop that feeds diagnostics back to the
//!   model.
//!
//! With `default-features = false` only `lang`, `runtime` and the schemas
//! are built, on rhai, serde, toml and a diagnostics renderer.
//!
//! ```
//! use lingo::runtime::Controller;
//! let schema = lingo::envs::schema("panda-reach").unwrap();
//! let mut c = Controller::compile(
//!     "fn controller(gripper_position, target_position) {
//!          clip(target_position - gripper_position, -0.05, 0.05)
//!      }", &schema).unwrap();
//! let mut inputs = c.inputs();
//! inputs.set("gripper_position", &[0.0, 0.0, 0.1]).unwrap();
//! inputs.set("target_position", &[0.1, 0.0, 0.1]).unwrap();
//! let mut action = [0.0; 3];
//! c.act(&inputs, &mut action).unwrap();
//! assert_eq!(action, [0.05, 0.0, 0.0]);
//! ```
#![deny(missing_docs)]

pub mod envs;
pub mod lang;
#[cfg(feature = "llm")]
pub mod llm;
#[cfg(feature = "mpc")]
pub mod mpc;
#[cfg(feature = "rl")]
pub mod rl;
#[cfg(any(feature = "mpc", feature = "rl"))]
mod rng;
pub mod runtime;
