//! The Panda tasks as the learner sees them: [`PandaEnv`] as a
//! [`GoalEnv`], and a lingo controller's binding to a task for the
//! teacher.

use super::env::{Env, EnvError, GoalEnv, Observation, Step};
use super::replay::GoalReward;
use super::teacher::{Binding, ControllerTeacher, TeacherError};
use crate::envs::panda::binding::PandaBinding;
use crate::envs::panda::env::{self as panda, PandaEnv, RewardType};
use crate::envs::panda::task::Task;
use crate::runtime::{Controller, Inputs, RuntimeError};

fn observation(o: panda::Observation) -> Observation {
    Observation {
        observation: o.observation,
        achieved_goal: o.achieved_goal,
        desired_goal: o.desired_goal,
    }
}

impl From<panda::EnvError> for EnvError {
    fn from(e: panda::EnvError) -> Self {
        match e {
            panda::EnvError::Action(why) => EnvError::Action(why),
            panda::EnvError::Diverged(step) => EnvError::Diverged(step),
            panda::EnvError::NotRunning => EnvError::NotRunning,
            e @ panda::EnvError::Start(_) => EnvError::Env(e.to_string()),
        }
    }
}

impl GoalReward for PandaEnv {
    fn reward(&self, achieved: &[f64], desired: &[f64]) -> f64 {
        self.compute_reward(achieved, desired)
    }

    fn success(&self, achieved: &[f64], desired: &[f64]) -> bool {
        Task::distance(achieved, desired) < self.task().threshold()
    }
}

impl Env for PandaEnv {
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
        observation(PandaEnv::reset(self, Some(seed)).0)
    }

    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        let s = PandaEnv::step(self, action)?;
        Ok(Step {
            obs: observation(s.obs),
            reward: s.reward,
            terminated: s.terminated,
            truncated: s.truncated,
            success: s.info.is_success,
        })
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

    fn goals(&self) -> Option<&dyn GoalReward> {
        Some(self)
    }
}

impl GoalEnv for PandaEnv {}

impl Binding for PandaBinding {
    fn fill(&self, obs: &Observation, inputs: &mut Inputs) -> Result<(), RuntimeError> {
        PandaBinding::fill(self, &obs.observation, &obs.desired_goal, inputs)
    }

    fn action(&self, out: &[f64], action: &mut [f64]) -> Result<(), TeacherError> {
        let a = PandaBinding::action(self, out);
        if a.len() != action.len() {
            return Err(TeacherError::Width {
                given: a.len(),
                wanted: action.len(),
            });
        }
        action.copy_from_slice(&a);
        Ok(())
    }

    fn proposed(&self, action: &[f64], out: &mut [f64]) -> Result<(), TeacherError> {
        let o = crate::envs::panda::binding::from_action(self.task(), action);
        if o.len() > out.len() {
            return Err(TeacherError::Width {
                given: o.len(),
                wanted: out.len(),
            });
        }
        out.fill(0.0);
        out[..o.len()].copy_from_slice(&o);
        Ok(())
    }
}

/// A compiled shield (`fn shield(...)` against the task's schema's
/// [`shield`](crate::lang::schema::Schema::shield)) for `task`.
pub fn shield(
    task: Task,
    program: Controller,
) -> Result<super::shield::ControllerShield<PandaBinding>, RuntimeError> {
    let binding = PandaBinding::new(task, &program.inputs())?;
    super::shield::ControllerShield::new(binding, program)
}

/// A compiled `panda-*` controller as the teacher of `task`.
pub fn teacher(
    task: Task,
    controller: Controller,
) -> Result<ControllerTeacher<PandaBinding>, RuntimeError> {
    let binding = PandaBinding::new(task, &controller.inputs())?;
    Ok(ControllerTeacher::new(binding, controller))
}
