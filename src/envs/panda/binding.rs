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
        let (mut observation_width, mut goal_width) = (0, 0);
        for field in layout(task) {
            let dst = inputs.slot(&field.name, field.len)?.start;
            copies.push(Copy {
                from_goal: field.from_goal,
                src: field.at,
                dst,
                len: field.len,
            });
            let end = field.at + field.len;
            if field.from_goal {
                goal_width = goal_width.max(end);
            } else {
                observation_width = observation_width.max(end);
            }
        }
        Ok(PandaBinding {
            task,
            copies,
            inputs_width: inputs.as_slice().len(),
            observation_width,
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

/// One named slice of a task's observation or desired goal: a `panda-*`
/// schema input.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Field {
    /// The input's name, e.g. `object_position`.
    pub name: String,
    /// Whether it is read from the desired goal (else the observation).
    pub from_goal: bool,
    /// Where it starts.
    pub at: usize,
    /// How many values.
    pub len: usize,
}

/// The observation and goal layout of `task`, in order: grasp point
/// position and velocity, finger width (when free), then per object
/// position, orientation, velocity and angular velocity; the targets come
/// from the desired goal.
pub fn layout(task: Task) -> Vec<Field> {
    let mut fields = Vec::new();
    let mut at = 0;
    let push = |fields: &mut Vec<Field>, name: String, from_goal: bool, at: usize, len: usize| {
        fields.push(Field {
            name,
            from_goal,
            at,
            len,
        });
        at + len
    };
    at = push(&mut fields, "gripper_position".into(), false, at, 3);
    at = push(&mut fields, "gripper_speed".into(), false, at, 3);
    if task.gripper_free() {
        at = push(&mut fields, "gripper_finger_distance".into(), false, at, 1);
    }
    let prefixes: &[&str] = match task.num_objects() {
        0 => &[],
        1 => &["object"],
        _ => &["object1", "object2"],
    };
    for p in prefixes {
        for part in ["position", "orientation", "speed", "rotational_speed"] {
            at = push(&mut fields, format!("{p}_{part}"), false, at, 3);
        }
    }
    if task == Task::Stack {
        push(&mut fields, "target1_position".into(), true, 0, 3);
        push(&mut fields, "target2_position".into(), true, 3, 3);
    } else {
        push(&mut fields, "target_position".into(), true, 0, 3);
    }
    fields
}

/// Column names for one step of `task`, as a trace or a table wants them:
/// every observation value by input name and axis (`object_position_x`),
/// every goal value, then the controller's output (`output_dx` … and
/// `output_dfinger` when the fingers are free).
///
/// ```
/// use lingo::envs::panda::{binding::columns, task::Task};
/// let c = columns(Task::Reach);
/// assert_eq!(&c[..3], ["gripper_position_x", "gripper_position_y", "gripper_position_z"]);
/// assert_eq!(c.last().unwrap(), "output_dz");
/// ```
pub fn columns(task: Task) -> Vec<String> {
    let fields = layout(task);
    let named = |f: &Field| -> Vec<String> {
        match f.len {
            1 => vec![f.name.clone()],
            _ => ["x", "y", "z"]
                .iter()
                .take(f.len)
                .map(|axis| format!("{}_{axis}", f.name))
                .collect(),
        }
    };
    let mut out: Vec<String> = fields
        .iter()
        .filter(|f| !f.from_goal)
        .flat_map(named)
        .collect();
    out.extend(fields.iter().filter(|f| f.from_goal).flat_map(named));
    out.extend(["output_dx", "output_dy", "output_dz"].map(String::from));
    if task.gripper_free() {
        out.push("output_dfinger".into());
    }
    out
}

/// What `on_step` sees after each step: the step, the controller's output
/// that chose it, and the env action that output became.
#[derive(Clone, Copy, Debug)]
pub struct StepRecord<'a> {
    /// The step's result.
    pub step: &'a super::env::Step,
    /// What the controller returned (metres).
    pub output: &'a [f64],
    /// The normalised, clipped env action.
    pub action: &'a [f64],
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

/// A normalised env action as a `panda-*` controller's output (metres
/// per step, and the finger change when the fingers are free): the
/// inverse of [`to_action`] within the action's range.
///
/// ```
/// use lingo::envs::panda::{binding::{from_action, to_action}, task::Task};
/// let a = [1.0, -0.5, 0.25, 0.5];
/// assert_eq!(to_action(Task::PickAndPlace, &from_action(Task::PickAndPlace, &a)), a);
/// assert_eq!(from_action(Task::Push, &[1.0, 0.0, 0.0]), vec![0.05, 0.0, 0.0]);
/// ```
pub fn from_action(task: Task, action: &[f64]) -> Vec<f64> {
    let mut out: Vec<f64> = action.iter().take(3).map(|a| a * EE_STEP).collect();
    if task.gripper_free() {
        out.push(action.get(3).copied().unwrap_or(0.0) * FINGER_STEP);
    }
    out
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
    on_step: impl FnMut(&Observation, Option<StepRecord<'_>>),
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
    mut on_step: impl FnMut(&Observation, Option<StepRecord<'_>>),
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
        let action = to_action(task, &out);
        let s = env
            .step(&action)
            .map_err(|error| EpisodeError::Env { step, error })?;
        ret += s.reward;
        on_step(
            &s.obs,
            Some(StepRecord {
                step: &s,
                output: &out,
                action: &action,
            }),
        );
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
