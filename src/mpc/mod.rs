//! Model-predictive control over MuJoCo, MuJoCo MPC style: a task is its
//! reward terms (named, weighted residuals), and planners are
//! interchangeable behind [`Planner`].
//!
//! The stages, in the order [`run::run_programs`] drives them:
//!
//! 1. a reward program runs once and yields a
//!    [`RewardSpec`](crate::runtime::RewardSpec) — its setter calls per
//!    `execute_plan`;
//! 2. the robot turns one plan into a [`Reward`]: its default terms, with
//!    the calls applied on top, each a closure over the simulation state;
//! 3. a [`Planner`] improves its plan from the current state: predictive
//!    sampling ([`sampling::PredictiveSampling`], the default) rolls
//!    candidate control splines out in parallel, one `MjData` per worker,
//!    evaluating the reward closure at every rollout step, and keeps the
//!    best; iLQG ([`ilqg::Ilqg`], `method = "ilqg"`) linearises around its
//!    nominal and returns a feedback policy;
//! 4. the receding-horizon loop applies the plan for one control
//!    interval to the real simulation, records every term's weighted value,
//!    and plans again.
//!
//! After a run, [`video`] can redraw the recorded trajectory offscreen.

pub mod ilqg;
pub mod planner;
pub mod reward;
pub mod robot;
pub mod run;
pub mod sampling;
pub mod spline;
pub mod tasks;
pub mod video;
mod workers;

pub use planner::{Method, Planner, PlannerSettings};
pub use reward::{Reward, Term};
pub use robot::{CameraView, MpcRobot, RobotKind};

use mujoco_rs::prelude::{MjData, MjModel};

/// The simulation state a reward term reads.
pub type Data<'m> = MjData<&'m MjModel>;

/// Errors of the MPC layer.
#[derive(Debug, thiserror::Error)]
pub enum MpcError {
    /// The bundled model did not load.
    #[error("the {robot} model did not load: {message}")]
    Model {
        /// Which robot.
        robot: &'static str,
        /// MuJoCo's message.
        message: String,
    },
    /// A name the reward refers to is not in the model.
    #[error("the {robot} model has no {kind} named `{name}`")]
    UnknownName {
        /// Which robot.
        robot: &'static str,
        /// body, site, joint...
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// A setter call the robot cannot turn into terms.
    #[error("{function}: {message}")]
    BadCall {
        /// The setter.
        function: String,
        /// What is wrong.
        message: String,
    },
    /// The simulation produced non-finite state.
    #[error("the simulation diverged at t = {time:.3} s (non-finite state)")]
    Diverged {
        /// Simulated time.
        time: f64,
    },
    /// Bad planner settings.
    #[error("planner settings: {0}")]
    Settings(String),
    /// The planner could not produce a plan.
    #[error("planner: {0}")]
    Planner(String),
    /// Frames could not be rendered or written.
    #[error("video: {0}")]
    Video(String),
}
