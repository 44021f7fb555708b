//! What the learner needs of an env, in its own types: [`Env`], an
//! episodic env with actions in [−1, 1], and [`GoalEnv`] on top for
//! hindsight relabelling (Gymnasium's `GoalEnv`, as panda_gym's tasks
//! are). The Panda tasks ([`super::panda`]), a MuJoCo robot with a lingo
//! reward ([`super::mujoco`]) and [`PointEnv`](super::point::PointEnv)
//! implement them.

use super::replay::GoalReward;

/// What an env shows the learner. A goal env splits off the achieved and
/// the desired goal; a plain env leaves both empty.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Observation {
    /// The state part.
    pub observation: Vec<f64>,
    /// The achieved goal (empty without goals).
    pub achieved_goal: Vec<f64>,
    /// The desired goal (empty without goals).
    pub desired_goal: Vec<f64>,
}

/// What a step returns.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// The new observation.
    pub obs: Observation,
    /// Reward.
    pub reward: f64,
    /// The episode ended in the task's terms (solved, or failed for good).
    pub terminated: bool,
    /// The time limit was reached.
    pub truncated: bool,
    /// The task counts as solved in this state.
    pub success: bool,
}

/// Why a step failed. A failed step ends the episode; the learner counts
/// it and starts the next.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnvError {
    /// The action has the wrong length or a non-finite component.
    #[error("bad action: {0}")]
    Action(String),
    /// The simulation produced a non-finite state.
    #[error("the simulation diverged (non-finite state) at step {0}; reset the env")]
    Diverged(usize),
    /// `step` before `reset`, or after the episode ended.
    #[error("the episode is over or not started; call reset")]
    NotRunning,
    /// The env's own failure (e.g. a reward program's runtime error).
    #[error("{0}")]
    Env(String),
}

/// An episodic env with actions in [−1, 1].
pub trait Env {
    /// Action width.
    fn action_dim(&self) -> usize;
    /// Width of [`Observation::observation`].
    fn observation_dim(&self) -> usize;
    /// Width of the achieved and of the desired goal (0 without goals).
    fn goal_dim(&self) -> usize {
        0
    }
    /// Start a seeded episode.
    fn reset(&mut self, seed: u64) -> Observation;
    /// Apply one action.
    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError>;
    /// A name for logs and checkpoints (`PandaPickAndPlace`).
    fn name(&self) -> String;
    /// The least and the greatest reward a step can give (bounds of the
    /// return, for clipping the critics' targets).
    fn reward_range(&self) -> (f64, f64);
    /// The goal reward, for hindsight relabelling: `Some` exactly for a
    /// [`GoalEnv`].
    fn goals(&self) -> Option<&dyn GoalReward> {
        None
    }

    /// Width of the network input.
    fn input_dim(&self) -> usize {
        self.observation_dim() + 2 * self.goal_dim()
    }
}

/// A goal-conditioned env: its reward is a function of the achieved and
/// the desired goal, so transitions can be relabelled with other goals
/// (HER). Implementors return `Some(self)` from [`Env::goals`].
pub trait GoalEnv: Env + GoalReward {}

/// The network input of an observation: `[achieved, desired, observation]`.
pub fn input_of(obs: &Observation, out: &mut Vec<f32>) {
    out.clear();
    for v in obs
        .achieved_goal
        .iter()
        .chain(&obs.desired_goal)
        .chain(&obs.observation)
    {
        out.push(*v as f32);
    }
}

/// The observation a network input came from (the inverse of
/// [`input_of`]), into `out`.
pub fn observation_of(x: &[f32], goal_dim: usize, out: &mut Observation) {
    let widen = |v: &[f32], out: &mut Vec<f64>| {
        out.clear();
        out.extend(v.iter().map(|&v| f64::from(v)));
    };
    widen(&x[..goal_dim], &mut out.achieved_goal);
    widen(&x[goal_dim..2 * goal_dim], &mut out.desired_goal);
    widen(&x[2 * goal_dim..], &mut out.observation);
}
