//! Between an env and a `panda-*` controller: observations become the
//! schema's named inputs; the controller's output (metres) becomes the
//! env's normalised, clipped action.

use super::env::{Observation, EE_STEP, FINGER_STEP};
use super::task::Task;
use crate::runtime::{Inputs, RuntimeError};

/// A `panda-*` controller's inputs bound to a task's observation layout:
/// the names are looked up once, so a step only copies slices.
///
/// The layout is the env's: grasp point position and velocity, finger
/// width (when free), then per object position, orientation, velocity and
/// angular velocity; targets come from the desired goal.
#[derive(Clone, Debug)]
pub struct PandaBinding {
    task: Task,
    copies: Vec<Copy>,
    inputs_width: usize,
    observation_width: usize,
    goal_width: usize,
}

/// One input's values: `len` values from `src` in the observation (or
/// the desired goal) to `dst` in the inputs.
#[derive(Clone, Copy, Debug)]
struct Copy {
    from_goal: bool,
    src: usize,
    dst: usize,
    len: usize,
}

impl PandaBinding {
    /// Bind `task`'s observation to the inputs of a controller (its
    /// schema must be the task's).
    pub fn new(task: Task, inputs: &Inputs) -> Result<Self, RuntimeError> {
        let mut copies = Vec::new();
        let mut bind = |name: &str, from_goal: bool, src: usize, len: usize| {
            let dst = inputs.slot(name, len)?.start;
            copies.push(Copy {
                from_goal,
                src,
                dst,
                len,
            });
            Ok::<_, RuntimeError>(src + len)
        };
        bind("gripper_position", false, 0, 3)?;
        let mut at = bind("gripper_speed", false, 3, 3)?;
        if task.gripper_free() {
            at = bind("gripper_finger_distance", false, at, 1)?;
        }
        let prefixes: &[&str] = match task.num_objects() {
            0 => &[],
            1 => &["object"],
            _ => &["object1", "object2"],
        };
        for p in prefixes {
            for part in ["position", "orientation", "speed", "rotational_speed"] {
                at = bind(&format!("{p}_{part}"), false, at, 3)?;
            }
        }
        let goal_width = if task == Task::Stack {
            bind("target1_position", true, 0, 3)?;
            bind("target2_position", true, 3, 3)?
        } else {
            bind("target_position", true, 0, 3)?
        };
        Ok(PandaBinding {
            task,
            copies,
            inputs_width: inputs.as_slice().len(),
            observation_width: at,
            goal_width,
        })
    }

    /// The task.
    pub fn task(&self) -> Task {
        self.task
    }

    /// Fill the inputs from an observation and its desired goal.
    pub fn fill(
        &self,
        observation: &[f64],
        desired_goal: &[f64],
        inputs: &mut Inputs,
    ) -> Result<(), RuntimeError> {
        let widths = [
            ("observation", self.observation_width, observation.len()),
            ("desired goal", self.goal_width, desired_goal.len()),
            ("inputs", self.inputs_width, inputs.as_slice().len()),
        ];
        if let Some((name, expected, got)) = widths.into_iter().find(|(_, e, g)| e != g) {
            return Err(RuntimeError::WrongWidth {
                name: format!("the {} {name}", self.task.env_name()),
                expected,
                got,
            });
        }
        let values = inputs.as_mut_slice();
        for c in &self.copies {
            let from = if c.from_goal {
                desired_goal
            } else {
                observation
            };
            values[c.dst..c.dst + c.len].copy_from_slice(&from[c.src..c.src + c.len]);
        }
        Ok(())
    }

    /// The env action of a controller output (see [`to_action`]).
    pub fn action(&self, out: &[f64]) -> Vec<f64> {
        to_action(self.task, out)
    }
}

/// The env action for a controller output: displacement / 0.05 m and, as
/// panda_gym maps a finger-distance change, change / 0.2 m; clipped to
/// [−1, 1].
///
/// ```
/// use lingo::envs::panda::{binding::to_action, task::Task};
/// assert_eq!(to_action(Task::PickAndPlace, &[0.05, -0.1, 0.025, 0.1]), vec![1.0, -1.0, 0.5, 0.5]);
/// assert_eq!(to_action(Task::Push, &[0.0, 0.0, 0.0]).len(), 3);
/// ```
pub fn to_action(task: Task, out: &[f64]) -> Vec<f64> {
    let mut a: Vec<f64> = out
        .iter()
        .take(3)
        .map(|v| (v / EE_STEP).clamp(-1.0, 1.0))
        .collect();
    if task.gripper_free() {
        let f = out.get(3).copied().unwrap_or(0.0);
        a.push((f / FINGER_STEP).clamp(-1.0, 1.0));
    }
    a
}

/// How an episode driven by a controller ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Episode {
    /// Solved before the time limit.
    pub success: bool,
    /// Steps taken.
    pub steps: usize,
    /// Sum of rewards.
    pub ret: f64,
}

/// Why an episode stopped early.
#[derive(Debug, thiserror::Error)]
pub enum EpisodeError {
    /// The controller failed (non-finite output, operation limit, ...).
    #[error("step {step}: controller error: {error}")]
    Controller {
        /// Steps completed before the failure.
        step: usize,
        /// The runtime's error.
        error: RuntimeError,
    },
    /// The env refused the action or the physics diverged.
    #[error("step {step}: {error}")]
    Env {
        /// Steps completed before the failure.
        step: usize,
        /// The env's error.
        error: super::env::EnvError,
    },
}

/// Run one seeded episode of `env` with controller `c`. `on_step` sees the
/// first observation (with no step) and then every step's result.
pub fn run_episode(
    c: &mut crate::runtime::Controller,
    env: &mut super::env::PandaEnv,
    seed: u64,
    on_step: impl FnMut(&Observation, Option<&super::env::Step>),
) -> Result<Episode, EpisodeError> {
    let (obs, _) = env.reset(Some(seed));
    run_from(c, env, obs, on_step)
}

/// Run the episode `env` has just been reset into (by a seed or to a
/// [`Start`](super::env::Start)), from its first observation `obs`.
pub fn run_from(
    c: &mut crate::runtime::Controller,
    env: &mut super::env::PandaEnv,
    mut obs: Observation,
    mut on_step: impl FnMut(&Observation, Option<&super::env::Step>),
) -> Result<Episode, EpisodeError> {
    let task = env.task();
    let mut inputs = c.inputs();
    let binding = PandaBinding::new(task, &inputs)
        .map_err(|error| EpisodeError::Controller { step: 0, error })?;
    let mut out = vec![0.0; c.output_width()];
    on_step(&obs, None);
    let mut ret = 0.0;
    loop {
        let step = env.steps();
        binding
            .fill(&obs.observation, &obs.desired_goal, &mut inputs)
            .and_then(|_| c.act(&inputs, &mut out))
            .map_err(|error| EpisodeError::Controller { step, error })?;
        let s = env
            .step(&to_action(task, &out))
            .map_err(|error| EpisodeError::Env { step, error })?;
        ret += s.reward;
        on_step(&s.obs, Some(&s));
        if s.terminated || s.truncated {
            return Ok(Episode {
                success: s.info.is_success,
                steps: env.steps(),
                ret,
            });
        }
        obs = s.obs;
    }
}
