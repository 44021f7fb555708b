//! The RLBench-style tasks as the learner sees them: [`RlbenchEnv`] as an
//! [`Env`] with normalised actions, and an `rlbench-*` controller's
//! binding for the teacher and the shield.
//!
//! The learner's action is RLingua's normalised copy
//! ([`buffer_action`]): the displacement over the action limit, the Euler
//! change over the Euler limit, each in [−1, 1], and the gripper as +1
//! (open) or −1 (closed). A controller's output is the env's own action
//! (metres, radians, an open flag); the binding converts between the two.
//! There are no goals to relabel: RLBench's tasks are not goal envs.

use super::env::{Env, EnvError, Observation, Step};
use super::shield::ControllerShield;
use super::teacher::{Binding, ControllerTeacher, TeacherError};
use crate::envs::rlbench::env::{layout, RlbenchEnv, MAX_STEP, MAX_TURN};
use crate::envs::rlbench::{buffer_action, Task};
use crate::runtime::{Controller, Inputs, RuntimeError};

/// The env action of a normalised one: the inverse of [`buffer_action`]
/// at the env's limits.
///
/// ```
/// use lingo::rl::rlbench::env_action;
/// use lingo::envs::rlbench::env::{MAX_STEP, MAX_TURN};
/// let a = env_action(&[1.0, -0.5, 0.0, 0.5, 0.0, 0.0, -1.0]);
/// assert_eq!(a, [MAX_STEP, -0.5 * MAX_STEP, 0.0, 0.5 * MAX_TURN, 0.0, 0.0, 0.0]);
/// ```
pub fn env_action(normalised: &[f64]) -> [f64; 7] {
    let mut a = [0.0; 7];
    for k in 0..3 {
        a[k] = normalised[k].clamp(-1.0, 1.0) * MAX_STEP;
        a[k + 3] = normalised[k + 3].clamp(-1.0, 1.0) * MAX_TURN;
    }
    a[6] = if normalised[6] > 0.0 { 1.0 } else { 0.0 };
    a
}

/// An RLBench-style task with normalised actions.
pub struct LearningEnv {
    env: RlbenchEnv,
}

impl LearningEnv {
    /// The learner's view of `task`.
    pub fn new(task: Task) -> Self {
        LearningEnv {
            env: RlbenchEnv::new(task),
        }
    }

    /// The env underneath.
    pub fn inner(&self) -> &RlbenchEnv {
        &self.env
    }
}

fn plain(observation: Vec<f64>) -> Observation {
    Observation {
        observation,
        achieved_goal: Vec::new(),
        desired_goal: Vec::new(),
    }
}

impl Env for LearningEnv {
    fn action_dim(&self) -> usize {
        7
    }

    fn observation_dim(&self) -> usize {
        layout(self.env.task()).iter().map(|(_, w)| w).sum()
    }

    fn reset(&mut self, seed: u64) -> Observation {
        plain(self.env.reset(seed))
    }

    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        if action.len() != 7 || action.iter().any(|a| !a.is_finite()) {
            return Err(EnvError::Action(format!(
                "{action:?}: {} takes 7 finite components",
                self.env.task().name()
            )));
        }
        let s = self.env.step(&env_action(action))?;
        Ok(Step {
            obs: plain(s.observation),
            reward: s.reward,
            terminated: s.success || s.lost,
            truncated: s.truncated,
            success: s.success,
        })
    }

    fn name(&self) -> String {
        self.env.task().name().to_string()
    }

    fn reward_range(&self) -> (f64, f64) {
        (0.0, 1.0)
    }
}

/// Where each of a task's observed inputs goes in a controller's inputs.
#[derive(Clone, Debug)]
pub struct RlbenchBinding {
    /// (offset in the observation, the input's slot).
    slots: Vec<(usize, std::ops::Range<usize>)>,
}

impl RlbenchBinding {
    /// The binding of `task`'s observation to `inputs` (a controller's,
    /// checked against the task's schema or its shield's).
    pub fn new(task: Task, inputs: &Inputs) -> Result<Self, RuntimeError> {
        let mut slots = Vec::new();
        let mut at = 0;
        for (name, width) in layout(task) {
            // A shield's inputs may leave some out.
            match inputs.slot(name, width) {
                Ok(slot) => slots.push((at, slot)),
                Err(RuntimeError::UnknownInput(_)) => {}
                Err(e) => return Err(e),
            }
            at += width;
        }
        Ok(RlbenchBinding { slots })
    }
}

impl Binding for RlbenchBinding {
    fn fill(&self, obs: &Observation, inputs: &mut Inputs) -> Result<(), RuntimeError> {
        let values = inputs.as_mut_slice();
        for (at, slot) in &self.slots {
            values[slot.clone()].copy_from_slice(&obs.observation[*at..*at + slot.len()]);
        }
        Ok(())
    }

    fn action(&self, out: &[f64], action: &mut [f64]) -> Result<(), TeacherError> {
        let out: &[f64; 7] = out.try_into().map_err(|_| TeacherError::Width {
            given: out.len(),
            wanted: 7,
        })?;
        if action.len() != 7 {
            return Err(TeacherError::Width {
                given: 7,
                wanted: action.len(),
            });
        }
        action.copy_from_slice(&buffer_action(out, MAX_STEP));
        Ok(())
    }

    fn proposed(&self, action: &[f64], out: &mut [f64]) -> Result<(), TeacherError> {
        if action.len() != 7 || out.len() < 7 {
            return Err(TeacherError::Width {
                given: action.len(),
                wanted: out.len(),
            });
        }
        out.fill(0.0);
        out[..7].copy_from_slice(&env_action(action));
        Ok(())
    }
}

/// A compiled `rlbench-*` controller as the teacher of `task`.
pub fn teacher(
    task: Task,
    controller: Controller,
) -> Result<ControllerTeacher<RlbenchBinding>, RuntimeError> {
    let binding = RlbenchBinding::new(task, &controller.inputs())?;
    Ok(ControllerTeacher::new(binding, controller))
}

/// A compiled shield for `task` (checked against its schema's
/// [`shield`](crate::lang::schema::Schema::shield)).
pub fn shield(
    task: Task,
    program: Controller,
) -> Result<ControllerShield<RlbenchBinding>, RuntimeError> {
    let binding = RlbenchBinding::new(task, &program.inputs())?;
    ControllerShield::new(binding, program)
}
