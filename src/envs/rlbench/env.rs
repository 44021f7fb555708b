//! The RLBench-style env: a task's scene on the Panda, 6-D pose actions,
//! RLBench's sparse reward, and running an `rlbench-*` controller in it.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::primitives::{ACTION_LIMIT, EULER_LIMIT_PER_ACTION_LIMIT};
use super::scenes::{self, pose6, Setup};
use super::tasks::Task;
use crate::envs::panda::env::{EnvError, CONTROL_DT};
use crate::envs::panda::ik::{self, IkSettings};
use crate::envs::panda::kinematics::grasp_pose;
use crate::envs::panda::model::PandaModel;
use crate::envs::panda::scene::{Fingers, Scene, Table, SUBSTEPS};
use crate::runtime::{Controller, Inputs};

/// The largest displacement per axis and step the env executes (m):
/// RLingua's default action limit. Larger requests are clipped.
pub const MAX_STEP: f64 = ACTION_LIMIT;
/// The largest Euler-angle change per axis and step (rad).
pub const MAX_TURN: f64 = ACTION_LIMIT * EULER_LIMIT_PER_ACTION_LIMIT;
/// The finger width commanded when the gripper is open (m): the Panda's
/// full opening.
const OPEN_WIDTH: f64 = 0.08;
/// The gripper reads as open above this share of its full opening, as
/// RLBench's observation does (`get_open_amount() > 0.9`).
const OPEN_SHARE: f64 = 0.9;
/// A step lasts until the gripper is within 2 mm and 0.01 rad of the pose
/// asked for and slower than 2 cm/s, and, after an open or close command,
/// until the fingers move less than 0.5 mm in a period: RLBench's pose
/// and discrete gripper actions return once the motion is done. At most
/// ten control periods (0.4 s): a 5 cm move settles in about three, the
/// fingers close in about three.
const SETTLED_POSITION: f64 = 2e-3;
const SETTLED_ANGLE: f64 = 0.01;
const SETTLED_SPEED: f64 = 0.02;
const GRIPPER_SETTLED: f64 = 5e-4;
/// The most control periods one step may last.
pub const MAX_PERIODS: usize = 10;

/// What one step returns.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// The observation after the step ([`RlbenchEnv::observation`]).
    pub observation: Vec<f64>,
    /// RLBench's sparse reward: 1 when solved, else 0.
    pub reward: f64,
    /// Solved (the episode ends).
    pub success: bool,
    /// The step limit was reached unsolved.
    pub truncated: bool,
    /// The task's object left the table (see [`RlbenchEnv::lost`]): the
    /// episode ends unsolved, for good.
    pub lost: bool,
}

/// One RLBench-style task on rapier.
pub struct RlbenchEnv {
    task: Task,
    model: &'static PandaModel,
    scene: Scene,
    setup: Option<Setup>,
    /// The gripper's downward orientation at the start pose, which the
    /// tasks' top-down grasp poses carry.
    down: UnitQuaternion<f64>,
    /// The last gripper command (open or not).
    command_open: bool,
    steps: usize,
    running: bool,
    ik: IkSettings,
    q_target: [f64; 7],
}

impl RlbenchEnv {
    /// An env for `task`; call [`RlbenchEnv::reset`] before stepping.
    ///
    /// ```
    /// use lingo::envs::rlbench::{env::RlbenchEnv, Task};
    /// let mut env = RlbenchEnv::new(Task::PushButton);
    /// let obs = env.reset(0);
    /// assert_eq!(obs.len(), 6 + 1 + 6);
    /// let step = env.step(&[0.0, 0.0, -0.01, 0.0, 0.0, 0.0, 0.0]).unwrap();
    /// assert_eq!(step.reward, 0.0);
    /// ```
    pub fn new(task: Task) -> Self {
        let model = PandaModel::bundled();
        Self {
            task,
            model,
            scene: Self::empty_scene(model),
            setup: None,
            down: ik::down_orientation(model),
            command_open: true,
            steps: 0,
            running: false,
            ik: IkSettings::default(),
            q_target: model.neutral,
        }
    }

    fn empty_scene(model: &'static PandaModel) -> Scene {
        Scene::new(
            &model.neutral,
            Fingers::Moving(OPEN_WIDTH),
            Table {
                length: 1.1,
                centre_x: -0.3,
            },
            &[],
        )
    }

    /// The task.
    pub fn task(&self) -> Task {
        self.task
    }

    /// Steps taken in this episode.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Start an episode; the same seed gives the same episode, bit for bit.
    pub fn reset(&mut self, seed: u64) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        self.scene = Self::empty_scene(self.model);
        self.setup = Some(scenes::build(self.task, &mut self.scene, &mut rng));
        self.command_open = true;
        self.steps = 0;
        self.running = true;
        self.q_target = self.model.neutral;
        self.observation()
    }

    /// The observation, laid out as the task's schema's inputs are named:
    /// `gripper_pose` (6), `gripper_open` (1, 0 or 1), then each of
    /// [`Task::pose_inputs`] (6 each).
    pub fn observation(&self) -> Vec<f64> {
        let grasp = self.gripper();
        let mut o = pose6(grasp.translation.vector, &grasp.rotation).to_vec();
        o.push(f64::from(u8::from(self.gripper_is_open())));
        if let Some(setup) = &self.setup {
            for p in scenes::poses(self.task, &self.scene, setup, &self.down) {
                o.extend(p);
            }
        }
        o
    }

    /// The arm's joint angles (rad), as the physics has them now.
    pub fn joint_angles(&self) -> [f64; 7] {
        self.scene.joint_angles()
    }

    /// Whether the fingers are open (beyond 90% of their opening).
    pub fn gripper_is_open(&self) -> bool {
        self.scene.finger_width() > OPEN_SHARE * OPEN_WIDTH
    }

    fn gripper(&self) -> Isometry3<f64> {
        grasp_pose(self.model, &self.scene.joint_angles())
    }

    /// Track `target` until the gripper is there and still, and the
    /// fingers have stopped when `actuate`, as RLBench's pose and
    /// discrete gripper actions do before they return; for at most
    /// [`MAX_PERIODS`] control periods. False when the physics diverged.
    fn move_to(&mut self, target: &Isometry3<f64>, actuate: bool) -> bool {
        for period in 0..MAX_PERIODS {
            // An IK failure keeps the last targets: the arm holds still.
            let q = self.scene.joint_angles();
            if let Ok(qt) = ik::solve(self.model, &q, target, CONTROL_DT, &self.ik) {
                self.q_target = qt;
            }
            self.scene.set_arm_targets(&self.q_target);
            let width = self.scene.finger_width();
            for _ in 0..SUBSTEPS {
                self.scene.step_physics();
                if !self.scene.is_sane() {
                    return false;
                }
            }
            if let Some(setup) = &self.setup {
                scenes::update(self.task, &mut self.scene, setup);
            }
            let now = self.gripper();
            let (_, speed) = self.scene.grasp_point();
            let arm_there = (now.translation.vector - target.translation.vector).norm()
                < SETTLED_POSITION
                && now.rotation.angle_to(&target.rotation) < SETTLED_ANGLE
                && speed.norm() < SETTLED_SPEED;
            let fingers_still = !actuate
                || (period > 0 && (self.scene.finger_width() - width).abs() < GRIPPER_SETTLED);
            if arm_there && fingers_still {
                break;
            }
        }
        true
    }

    /// Whether the task's object has left the table: fallen off it, or
    /// flung out of the arm's reach. Nothing can solve the task from
    /// there, and an object knocked past the floor's edge would fall for
    /// the rest of the episode: before this check, random exploration
    /// (`examples/rlbench_exploration.rs`) met items 7–9 m away, inputs 30
    /// times the workspace's size for a learner's critics to fit, and the
    /// 3–5 of 200 episodes per task with a free object whose physics
    /// "diverged" were all such falls, caught by the speed bound. With it,
    /// none diverge.
    pub fn lost(&self) -> bool {
        self.setup
            .as_ref()
            .is_some_and(|s| scenes::lost(&self.scene, s, self.model.base))
    }

    /// Whether the task is solved now.
    pub fn solved(&self) -> bool {
        self.setup
            .as_ref()
            .is_some_and(|s| scenes::solved(self.task, &self.scene, s))
    }

    /// Move by `action` = `[dx, dy, dz, droll, dpitch, dyaw, open]`: the
    /// displacement (m) and Euler change (rad) are clipped per axis to
    /// [`MAX_STEP`] and [`MAX_TURN`] and added to the gripper's pose, which
    /// the IK tracks until the gripper is there (or [`MAX_PERIODS`] control
    /// periods have passed); `open` above 0.5 opens the gripper, otherwise
    /// it closes.
    pub fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        if !self.running {
            return Err(EnvError::NotRunning);
        }
        if action.len() != 7 {
            return Err(EnvError::Action(format!(
                "{} components, {} expects 7",
                action.len(),
                self.task.name()
            )));
        }
        if action.iter().any(|a| !a.is_finite()) {
            return Err(EnvError::Action(format!(
                "non-finite component in {action:?}"
            )));
        }
        let now = self.gripper();
        let d = Vector3::from_fn(|k, _| action[k].clamp(-MAX_STEP, MAX_STEP));
        let (r, p, y) = now.rotation.euler_angles();
        let turn = |k: usize| action[k + 3].clamp(-MAX_TURN, MAX_TURN);
        let rotation = UnitQuaternion::from_euler_angles(r + turn(0), p + turn(1), y + turn(2));
        let mut position = now.translation.vector + d;
        position.z = position.z.max(0.0);
        let target = Isometry3::from_parts(position.into(), rotation);
        let open = action[6] > 0.5;
        let actuate = open != self.command_open;
        self.command_open = open;
        self.scene
            .set_finger_target(if open { OPEN_WIDTH } else { 0.0 });
        self.steps += 1;
        // As the Panda env: divergence is caught between substeps and a
        // panic inside rapier never crosses this API.
        let stepped = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            self.move_to(&target, actuate)
        }));
        if !matches!(stepped, Ok(true)) {
            self.running = false;
            return Err(EnvError::Diverged(self.steps));
        }
        let success = self.solved();
        let lost = !success && self.lost();
        let truncated = !success && !lost && self.steps >= self.task.max_steps();
        if success || truncated || lost {
            self.running = false;
        }
        Ok(Step {
            observation: self.observation(),
            reward: f64::from(u8::from(success)),
            success,
            truncated,
            lost,
        })
    }
}

/// The input names and widths of the env's observation, in order.
pub fn layout(task: Task) -> Vec<(&'static str, usize)> {
    let mut fields = vec![("gripper_pose", 6), ("gripper_open", 1)];
    fields.extend(task.pose_inputs().iter().map(|p| (p.name, 6)));
    fields
}

/// Why an episode with a controller stopped early: the controller failed
/// or the env refused its action, as on the panda_gym tasks.
pub use crate::envs::panda::binding::EpisodeError;

/// How an episode ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Episode {
    /// Solved before the step limit.
    pub success: bool,
    /// Steps taken.
    pub steps: usize,
}

/// Run one seeded episode of `env` with an `rlbench-*` controller `c`
/// (its schema's inputs must be the task's).
pub fn run_episode(
    c: &mut Controller,
    env: &mut RlbenchEnv,
    seed: u64,
) -> Result<Episode, EpisodeError> {
    let mut obs = env.reset(seed);
    let mut inputs: Inputs = c.inputs();
    let mut slots = Vec::new();
    let mut at = 0;
    for (name, len) in layout(env.task()) {
        let slot = inputs
            .slot(name, len)
            .map_err(|error| EpisodeError::Controller { step: 0, error })?;
        slots.push((at, slot.start, len));
        at += len;
    }
    let mut out = vec![0.0; c.output_width()];
    loop {
        let step = env.steps();
        let values = inputs.as_mut_slice();
        for &(src, dst, len) in &slots {
            values[dst..dst + len].copy_from_slice(&obs[src..src + len]);
        }
        c.act(&inputs, &mut out)
            .map_err(|error| EpisodeError::Controller { step, error })?;
        let s = env
            .step(&out)
            .map_err(|error| EpisodeError::Env { step, error })?;
        if s.success || s.truncated || s.lost {
            return Ok(Episode {
                success: s.success,
                steps: env.steps(),
            });
        }
        obs = s.observation;
    }
}
