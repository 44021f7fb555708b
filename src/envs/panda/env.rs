//! A Gymnasium-like goal env over the scene: `reset(seed)`, `step(action)`,
//! `compute_reward` for hindsight relabelling.

use nalgebra::{UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::ik::{self, IkSettings};
use super::model::PandaModel;
use super::scene::{Fingers, Scene, SUBSTEPS};
use super::task::Task;

/// Control period (s): 20 physics steps of 1/500 s.
pub const CONTROL_DT: f64 = 0.04;
/// Displacement of the grasp point per unit action (m).
pub const EE_STEP: f64 = 0.05;
/// Change of finger width per unit action (m).
pub const FINGER_STEP: f64 = 0.2;
/// Change of joint angle per unit action in joint mode (rad).
pub const JOINT_STEP: f64 = 0.05;

/// Sparse (−1 until success, then 0) or dense (−distance) reward.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RewardType {
    /// −(d > threshold).
    Sparse,
    /// −d.
    Dense,
}

/// How actions move the arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControlMode {
    /// `action[:3] × 0.05` m moves the grasp point (panda_gym's default).
    EndEffector,
    /// `action[:7] × 0.05` rad moves the joints.
    Joints,
}

/// A goal-env observation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Observation {
    /// Robot part (grasp point position, velocity, finger width when the
    /// gripper is free) then per object: position, Euler angles, linear
    /// and angular velocity.
    pub observation: Vec<f64>,
    /// The achieved goal: the grasp point (Reach) or object position(s).
    pub achieved_goal: Vec<f64>,
    /// The desired goal.
    pub desired_goal: Vec<f64>,
}

/// Extra information of a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Info {
    /// Achieved within the threshold.
    pub is_success: bool,
}

/// What a step returns.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// The new observation.
    pub obs: Observation,
    /// Reward.
    pub reward: f64,
    /// The task is solved (episodes end on success, as in panda_gym v3).
    pub terminated: bool,
    /// The time limit was reached.
    pub truncated: bool,
    /// Info.
    pub info: Info,
}

/// Why a step failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnvError {
    /// The action has the wrong length or a non-finite component.
    #[error("bad action: {0}")]
    Action(String),
    /// The simulation produced a non-finite state.
    #[error("the physics diverged (non-finite state) at step {0}; reset the env")]
    Diverged(usize),
    /// `step` before `reset`, or after the episode ended.
    #[error("the episode is over or not started; call reset")]
    NotRunning,
    /// A start state for [`PandaEnv::reset_to`] that the task cannot take.
    #[error("bad start state: {0}")]
    Start(String),
}

/// A start state given rather than sampled from a seed: the arm's joints,
/// the finger width, the objects' centres and the goal. Replaying another
/// simulator's recorded actions from the state it started in is how
/// `bench/grasp_fidelity.py` compares the two.
#[derive(Clone, Debug, PartialEq)]
pub struct Start {
    /// Arm joint angles (rad), within their limits.
    pub joints: [f64; 7],
    /// Finger width (m, 0 to 0.08); ignored when the task blocks the fingers.
    pub finger_width: f64,
    /// Each object's centre (m), upright, at rest.
    pub objects: Vec<[f64; 3]>,
    /// The goal, as long as the task's.
    pub desired_goal: Vec<f64>,
}

/// One of the five tasks on rapier.
pub struct PandaEnv {
    task: Task,
    reward_type: RewardType,
    control: ControlMode,
    model: &'static PandaModel,
    scene: Scene,
    goal: Vec<f64>,
    steps: usize,
    running: bool,
    ik: IkSettings,
    /// Joint targets last commanded (joint mode integrates from them).
    q_target: [f64; 7],
}

impl PandaEnv {
    /// An env for `task`; call [`PandaEnv::reset`] before stepping.
    ///
    /// ```
    /// use lingo::envs::panda::{env::*, task::Task};
    /// let mut env = PandaEnv::new(Task::Reach, RewardType::Sparse, ControlMode::EndEffector);
    /// let (obs, _) = env.reset(Some(0));
    /// assert_eq!(obs.observation.len(), 6);
    /// let step = env.step(&[0.0, 0.0, 0.0]).unwrap();
    /// assert!(step.reward <= 0.0);
    /// ```
    pub fn new(task: Task, reward_type: RewardType, control: ControlMode) -> Self {
        let model = PandaModel::bundled();
        let scene = Scene::new(&model.neutral, task.fingers(), task.table(), &[]);
        Self {
            task,
            reward_type,
            control,
            model,
            scene,
            goal: vec![0.0; task.goal_dim()],
            steps: 0,
            running: false,
            ik: IkSettings::default(),
            q_target: model.neutral,
        }
    }

    /// The task.
    pub fn task(&self) -> Task {
        self.task
    }

    /// Length of an action.
    pub fn action_dim(&self) -> usize {
        match (self.control, self.task.gripper_free()) {
            (ControlMode::EndEffector, false) => 3,
            (ControlMode::EndEffector, true) => 4,
            (ControlMode::Joints, false) => 7,
            (ControlMode::Joints, true) => 8,
        }
    }

    /// Length of `observation`.
    pub fn observation_dim(&self) -> usize {
        6 + usize::from(self.task.gripper_free()) + 12 * self.task.num_objects()
    }

    /// Start an episode. The same seed gives the same episode, bit for bit.
    pub fn reset(&mut self, seed: Option<u64>) -> (Observation, Info) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed.unwrap_or(0));
        let (objects, goal) = self.task.sample(&mut rng);
        // A fresh world each episode: nothing carries over from the last.
        self.scene = Scene::new(
            &self.model.neutral,
            self.task.fingers(),
            self.task.table(),
            &objects,
        );
        self.goal = goal;
        self.steps = 0;
        self.running = true;
        self.q_target = self.model.neutral;
        let obs = self.observe();
        let info = Info {
            is_success: self.is_success(&obs.achieved_goal),
        };
        (obs, info)
    }

    /// Start an episode from a given state instead of a seed's.
    ///
    /// ```
    /// use lingo::envs::panda::{env::*, task::Task};
    /// let mut env = PandaEnv::new(Task::Push, RewardType::Sparse, ControlMode::EndEffector);
    /// let (obs, _) = env.reset(Some(3));
    /// let start = Start {
    ///     joints: env.joint_angles(),
    ///     finger_width: 0.0,
    ///     objects: vec![[0.1, 0.05, 0.02]],
    ///     desired_goal: obs.desired_goal.clone(),
    /// };
    /// let (obs, _) = env.reset_to(&start).unwrap();
    /// assert!((obs.observation[6] - 0.1).abs() < 1e-6);
    /// assert!(env.reset_to(&Start { objects: vec![], ..start }).is_err());
    /// ```
    pub fn reset_to(&mut self, start: &Start) -> Result<(Observation, Info), EnvError> {
        let task = self.task;
        let bad = |what: String| Err(EnvError::Start(what));
        if start.objects.len() != task.num_objects() {
            return bad(format!(
                "{} objects, {} has {}",
                start.objects.len(),
                task.env_name(),
                task.num_objects()
            ));
        }
        if start.desired_goal.len() != task.goal_dim() {
            return bad(format!(
                "a goal of {} components, {} expects {}",
                start.desired_goal.len(),
                task.env_name(),
                task.goal_dim()
            ));
        }
        let numbers = start.joints.iter().chain(start.objects.iter().flatten());
        if !numbers
            .chain(&start.desired_goal)
            .chain([&start.finger_width])
            .all(|x| x.is_finite())
        {
            return bad("a non-finite number".into());
        }
        for (i, (q, j)) in start.joints.iter().zip(&self.model.joints).enumerate() {
            if !(j.lower..=j.upper).contains(q) {
                return bad(format!(
                    "joint {} at {q} rad, outside [{}, {}]",
                    i + 1,
                    j.lower,
                    j.upper
                ));
            }
        }
        let travel = 2.0 * self.model.hand.finger_travel;
        if !(0.0..=travel).contains(&start.finger_width) {
            return bad(format!(
                "finger width {} m, outside [0, {travel}]",
                start.finger_width
            ));
        }
        // The task's own objects (shape, mass, friction), moved.
        let (mut objects, _) = task.sample(&mut ChaCha8Rng::seed_from_u64(0));
        for (o, p) in objects.iter_mut().zip(&start.objects) {
            o.position = Vector3::from(*p);
        }
        let fingers = match task.fingers() {
            Fingers::Moving(_) => Fingers::Moving(start.finger_width),
            Fingers::Blocked => Fingers::Blocked,
        };
        self.scene = Scene::new(&start.joints, fingers, task.table(), &objects);
        self.goal = start.desired_goal.clone();
        self.steps = 0;
        self.running = true;
        self.q_target = start.joints;
        let obs = self.observe();
        let info = Info {
            is_success: self.is_success(&obs.achieved_goal),
        };
        Ok((obs, info))
    }

    /// The arm's joint angles (rad), as the physics has them now.
    pub fn joint_angles(&self) -> [f64; 7] {
        self.scene.joint_angles()
    }

    /// Apply one action for one control period.
    pub fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        if !self.running {
            return Err(EnvError::NotRunning);
        }
        if action.len() != self.action_dim() {
            return Err(EnvError::Action(format!(
                "{} components, {} expects {}",
                action.len(),
                self.task.env_name(),
                self.action_dim()
            )));
        }
        if action.iter().any(|a| !a.is_finite()) {
            return Err(EnvError::Action(format!(
                "non-finite component in {action:?}"
            )));
        }
        let a: Vec<f64> = action.iter().map(|v| v.clamp(-1.0, 1.0)).collect();
        let q = self.scene.joint_angles();
        match self.control {
            ControlMode::EndEffector => {
                let (p, _) = self.scene.grasp_point();
                let mut target = p + Vector3::new(a[0], a[1], a[2]) * EE_STEP;
                target.z = target.z.max(0.0);
                // An IK failure keeps the last targets: the arm holds still.
                if let Ok(qt) = ik::solve(
                    self.model,
                    &q,
                    &ik::down_pose(self.model, target),
                    CONTROL_DT,
                    &self.ik,
                ) {
                    self.q_target = qt;
                }
            }
            ControlMode::Joints => {
                for i in 0..7 {
                    let j = &self.model.joints[i];
                    self.q_target[i] = (q[i] + a[i] * JOINT_STEP).clamp(j.lower, j.upper);
                }
            }
        }
        self.scene.set_arm_targets(&self.q_target);
        if self.task.gripper_free() {
            let width = self.scene.finger_width() + a[a.len() - 1] * FINGER_STEP;
            self.scene.set_finger_target(width);
        } else {
            self.scene.set_finger_target(0.0);
        }
        self.steps += 1;
        // A diverging simulation is stopped between substeps; a panic inside
        // rapier (it asserts on bodies far outside the world) is caught so
        // it never crosses this API. Either way the episode is over.
        let scene = &mut self.scene;
        let stepped = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            for _ in 0..SUBSTEPS {
                scene.step_physics();
                if !scene.is_sane() {
                    return false;
                }
            }
            true
        }));
        if !matches!(stepped, Ok(true)) {
            self.running = false;
            return Err(EnvError::Diverged(self.steps));
        }
        let obs = self.observe();
        let success = self.is_success(&obs.achieved_goal);
        let reward = self.compute_reward(&obs.achieved_goal, &obs.desired_goal);
        let truncated = self.steps >= self.task.max_steps();
        if success || truncated {
            self.running = false;
        }
        Ok(Step {
            obs,
            reward,
            terminated: success,
            truncated: truncated && !success,
            info: Info {
                is_success: success,
            },
        })
    }

    /// The reward for an achieved and a desired goal (for relabelling).
    pub fn compute_reward(&self, achieved: &[f64], desired: &[f64]) -> f64 {
        let d = Task::distance(achieved, desired);
        match self.reward_type {
            RewardType::Sparse => -f64::from(u8::from(d > self.task.threshold())),
            RewardType::Dense => -d,
        }
    }

    /// The reward type.
    pub fn reward_type(&self) -> RewardType {
        self.reward_type
    }

    fn is_success(&self, achieved: &[f64]) -> bool {
        Task::distance(achieved, &self.goal) < self.task.threshold()
    }

    /// Steps taken in this episode.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The current observation.
    pub fn observe(&self) -> Observation {
        let (p, v) = self.scene.grasp_point();
        let mut o: Vec<f64> = p.iter().chain(v.iter()).copied().collect();
        if self.task.gripper_free() {
            o.push(self.scene.finger_width());
        }
        let mut achieved = Vec::new();
        for i in 0..self.scene.num_objects() {
            let (pos, rot, lin, ang) = self.scene.object(i);
            let (r, pt, y) = euler(&rot);
            o.extend(pos.iter());
            o.extend([r, pt, y]);
            o.extend(lin.iter());
            o.extend(ang.iter());
            achieved.extend(pos.iter());
        }
        if self.task == Task::Reach {
            achieved = p.as_slice().to_vec();
        }
        Observation {
            observation: o,
            achieved_goal: achieved,
            desired_goal: self.goal.clone(),
        }
    }
}

/// Roll, pitch, yaw, as PyBullet's `getEulerFromQuaternion`.
fn euler(q: &UnitQuaternion<f64>) -> (f64, f64, f64) {
    q.euler_angles()
}
