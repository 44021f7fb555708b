//! What the learner needs of an env: a goal env (Gymnasium's
//! `GoalEnv`, as panda_gym's tasks are), implemented by the Panda tasks
//! and by [`PointEnv`](super::point::PointEnv).

use super::replay::GoalReward;
use crate::envs::panda::env::{EnvError, Observation, PandaEnv, RewardType, Step};
use crate::envs::panda::task::Task;

/// A goal-conditioned episodic env with actions in [−1, 1].
pub trait GoalEnv: GoalReward {
    /// Action width.
    fn action_dim(&self) -> usize;
    /// Width of `observation` (without the goals).
    fn observation_dim(&self) -> usize;
    /// Width of the achieved and of the desired goal.
    fn goal_dim(&self) -> usize;
    /// Start a seeded episode.
    fn reset(&mut self, seed: u64) -> Observation;
    /// Apply one action.
    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError>;
    /// A name for logs (`PandaPickAndPlace`).
    fn name(&self) -> String;
    /// The least and the greatest reward a step can give (bounds of the
    /// return, for clipping the critics' targets).
    fn reward_range(&self) -> (f64, f64);

    /// Width of the network input.
    fn input_dim(&self) -> usize {
        self.observation_dim() + 2 * self.goal_dim()
    }
}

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

impl GoalReward for PandaEnv {
    fn reward(&self, achieved: &[f64], desired: &[f64]) -> f64 {
        self.compute_reward(achieved, desired)
    }

    fn success(&self, achieved: &[f64], desired: &[f64]) -> bool {
        Task::distance(achieved, desired) < self.task().threshold()
    }
}

impl GoalEnv for PandaEnv {
    fn action_dim(&self) -> usize {
        PandaEnv::action_dim(self)
    }

    fn observation_dim(&self) -> usize {
        PandaEnv::observation_dim(self)
    }

    fn goal_dim(&self) -> usize {
        self.task().goal_dim()
    }

    fn reset(&mut self, seed: u64) -> Observation {
        PandaEnv::reset(self, Some(seed)).0
    }

    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        PandaEnv::step(self, action)
    }

    fn name(&self) -> String {
        self.task().env_name().to_string()
    }

    fn reward_range(&self) -> (f64, f64) {
        match self.reward_type() {
            RewardType::Sparse => (-1.0, 0.0),
            // −distance: unbounded below in principle (an object off the
            // table), never above 0.
            RewardType::Dense => (f64::NEG_INFINITY, 0.0),
        }
    }
}
