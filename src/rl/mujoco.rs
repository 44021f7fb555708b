//! A MuJoCo robot with a compiled lingo reward as an [`Env`]: the
//! observation is the state (joint positions, then velocities), the
//! action moves each actuator's control around the start pose within its
//! range, and the reward is the program's first plan evaluated after each
//! control interval (≤ 0, as L2R's rewards are).
//!
//! It is the seam between the two halves of the project: the rewards L2R
//! plans with can be learned from too.

use mujoco_rs::prelude::{MjData, MjModel};

use super::env::{Env, EnvError, Observation, Step};
use crate::envs::mujoco::{MujocoError, MujocoRobot, Reward};
use crate::runtime::Plan;

/// Control intervals per episode unless set.
pub const DEFAULT_EPISODE_STEPS: usize = 100;
/// Simulated time per action (s): the MPC loop's control interval.
pub const CONTROL_INTERVAL: f64 = 0.02;

/// A MuJoCo robot under a reward plan.
pub struct MujocoEnv<'m> {
    robot: &'static dyn MujocoRobot,
    model: &'m MjModel,
    data: MjData<&'m MjModel>,
    reward: Reward,
    initial: Vec<f64>,
    ranges: Vec<[f64; 2]>,
    ctrl: Vec<f64>,
    frame_skip: usize,
    episode_steps: usize,
    steps: Option<usize>,
}

impl<'m> MujocoEnv<'m> {
    /// `robot` on its loaded `model`, rewarded by `plan` (a reward
    /// program's plan, e.g. the first of
    /// [`RewardProgram::run`](crate::runtime::RewardProgram::run)).
    pub fn new(
        robot: &'static dyn MujocoRobot,
        model: &'m MjModel,
        plan: &Plan,
    ) -> Result<Self, MujocoError> {
        let reward = robot.reward(model, plan)?;
        let initial = robot.initial_controls(model)?;
        let frame_skip = (CONTROL_INTERVAL / model.opt().timestep).round().max(1.0) as usize;
        Ok(MujocoEnv {
            robot,
            model,
            data: MjData::new(model),
            reward,
            ranges: model.actuator_ctrlrange().to_vec(),
            ctrl: initial.clone(),
            initial,
            frame_skip,
            episode_steps: DEFAULT_EPISODE_STEPS,
            steps: None,
        })
    }

    /// Episodes of `steps` control intervals.
    pub fn with_episode_steps(mut self, steps: usize) -> Self {
        self.episode_steps = steps.max(1);
        self
    }

    fn observe(&self) -> Observation {
        let mut observation = self.data.qpos().to_vec();
        observation.extend_from_slice(self.data.qvel());
        Observation {
            observation,
            ..Observation::default()
        }
    }
}

impl Env for MujocoEnv<'_> {
    fn action_dim(&self) -> usize {
        self.initial.len()
    }

    fn observation_dim(&self) -> usize {
        let f = self.model.ffi();
        (f.nq + f.nv) as usize
    }

    fn reset(&mut self, seed: u64) -> Observation {
        self.robot.reset(self.model, &mut self.data, seed);
        self.steps = Some(0);
        self.observe()
    }

    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        let Some(done) = self.steps.filter(|&n| n < self.episode_steps) else {
            return Err(EnvError::NotRunning);
        };
        if action.len() != self.initial.len() || action.iter().any(|a| !a.is_finite()) {
            return Err(EnvError::Action(format!(
                "expected {} finite values, got {action:?}",
                self.initial.len()
            )));
        }
        // Half of each control's range per unit action, around the start
        // pose: a = 0 holds the pose, ±1 reaches across half the range.
        for (k, a) in action.iter().enumerate() {
            let [lo, hi] = self.ranges[k];
            let half = 0.5 * (hi - lo);
            self.ctrl[k] = (self.initial[k] + a.clamp(-1.0, 1.0) * half).clamp(lo, hi);
        }
        self.data.ctrl_mut().copy_from_slice(&self.ctrl);
        for _ in 0..self.frame_skip {
            self.data.step();
        }
        let reward = self.reward.eval(&self.data);
        if !reward.is_finite() || !self.data.qpos().iter().all(|q| q.is_finite()) {
            self.steps = None;
            return Err(EnvError::Diverged(done));
        }
        let done = done + 1;
        self.steps = Some(done);
        Ok(Step {
            obs: self.observe(),
            reward,
            terminated: false,
            truncated: done >= self.episode_steps,
            success: false,
        })
    }

    fn name(&self) -> String {
        format!("{}-reward", self.robot.name())
    }

    fn reward_range(&self) -> (f64, f64) {
        (f64::NEG_INFINITY, 0.0)
    }
}
