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
//! 3. a [`Planner`] improves its plan from the current state, rolling out
//!    on the [`planning_model`] (coarser step, simpler contacts) while the
//!    simulation keeps its own: predictive sampling
//!    ([`sampling::PredictiveSampling`], the default) rolls candidate
//!    control splines out in parallel, one `MjData` per worker, evaluating
//!    the reward closure at every rollout step, and keeps the best; the
//!    cross-entropy method ([`cross_entropy::CrossEntropy`], `method =
//!    "cem"`) refits a sampling distribution to the best few; iLQG
//!    ([`ilqg::Ilqg`], `method = "ilqg"`) linearises around its nominal and
//!    returns a feedback policy;
//! 4. the receding-horizon loop ([`run_programs`]) applies the plan for
//!    one control interval to the simulation, records every term's weighted
//!    value, and plans again — deterministically; the real-time loop
//!    ([`run_realtime`]) instead simulates at wall-clock speed while the
//!    planner iterates on another thread, as MuJoCo MPC's agent does.
//!
//! After a run, [`video`] can redraw the recorded trajectory offscreen.

pub mod baseline;
pub mod cross_entropy;
pub mod ilqg;
pub mod planner;
pub mod realtime;
pub mod run;
pub mod sampling;
pub mod spline;
pub mod sweep;
pub mod video;
mod workers;

pub use planner::{
    planner, planning_model, planning_model_for, Cone, Method, Planner, PlannerSettings, Policy,
    PROFILE_OVERLAYS,
};
pub use realtime::run_realtime;
pub use run::{run_programs, RunStats};

pub use crate::envs::mujoco::{Data, MujocoError, Reward, Term, Trajectory};

/// Errors of the MPC layer.
#[derive(Debug, thiserror::Error)]
pub enum MpcError {
    /// The robot could not load, start or build a reward.
    #[error(transparent)]
    Robot(#[from] MujocoError),
    /// The simulation produced non-finite state.
    #[error("the simulation diverged at t = {time:.3} s (non-finite state)")]
    Diverged {
        /// Simulated time.
        time: f64,
    },
    /// Bad planner settings.
    #[error("planner settings: {0}")]
    Settings(#[from] SettingsError),
    /// A rollout worker thread panicked.
    #[error("planner: a rollout worker stopped")]
    WorkerStopped,
    /// iLQG's backward pass failed at every regularisation it tries.
    #[error(
        "planner: iLQG found no positive-definite control Hessian even with strong regularisation"
    )]
    NoDescent,
    /// A reward or baseline program did not compile or failed to run.
    #[error(transparent)]
    Program(#[from] crate::runtime::RuntimeError),
    /// A Code-as-Policies baseline run could not be set up.
    #[error("baseline: {0}")]
    Baseline(String),
    /// Frames could not be rendered or written.
    #[error("video: {0}")]
    Video(#[from] video::VideoError),
}

/// What is wrong with planner settings.
#[derive(Debug, thiserror::Error)]
pub enum SettingsError {
    /// The TOML did not parse, or set a field to the wrong type.
    #[error("{0}")]
    Toml(#[from] toml::de::Error),
    /// The settings did not serialise (a bug: every field is plain data).
    #[error("{0}")]
    Serialize(#[from] toml::ser::Error),
    /// A field is out of its range.
    #[error("{field} must be {rule}")]
    OutOfRange {
        /// The field.
        field: &'static str,
        /// Its range, in words.
        rule: &'static str,
    },
    /// The start has the wrong number of controls.
    #[error("{given} initial controls for {actuators} actuators")]
    InitialControls {
        /// Controls given.
        given: usize,
        /// Actuators in the model.
        actuators: usize,
    },
    /// Sampling needs a control range on every actuator.
    #[error(
        "actuator {actuator} has no control range; give it a ctrlrange \
         (or inheritrange=\"1\"), since the planner samples within it"
    )]
    NoControlRange {
        /// The actuator's name, or `#index`.
        actuator: String,
    },
}
