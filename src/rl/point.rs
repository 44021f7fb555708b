//! A one-dimensional point that must reach a goal: the smallest goal env,
//! for tests and examples. Its optimal policy is known (full speed toward
//! the goal), so a learner's return can be compared to the best possible.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::env::{Env, EnvError, GoalEnv, Observation, Step};
use super::replay::GoalReward;

/// Steps per episode.
pub const POINT_STEPS: usize = 20;
/// Distance moved per unit action.
pub const POINT_SPEED: f64 = 0.1;
/// Success distance.
pub const POINT_THRESHOLD: f64 = 0.05;

/// A point on [−1, 1] and a goal on [−1, 1]; dense reward −|x − g|, no
/// early termination.
///
/// ```
/// use lingo::rl::{point::PointEnv, Env};
/// let mut env = PointEnv::default();
/// let obs = env.reset(0);
/// let toward = (obs.desired_goal[0] - obs.observation[0]).signum();
/// let step = env.step(&[toward]).unwrap();
/// assert!(step.reward <= 0.0);
/// ```
#[derive(Clone, Debug, Default)]
pub struct PointEnv {
    x: f64,
    goal: f64,
    steps: usize,
}

impl PointEnv {
    fn observe(&self) -> Observation {
        Observation {
            observation: vec![self.x],
            achieved_goal: vec![self.x],
            desired_goal: vec![self.goal],
        }
    }

    /// The return of the optimal policy from a seeded start.
    pub fn optimal_return(seed: u64) -> f64 {
        let mut env = PointEnv::default();
        let mut obs = env.reset(seed);
        let mut ret = 0.0;
        for _ in 0..POINT_STEPS {
            let d = obs.desired_goal[0] - obs.observation[0];
            let s = env
                .step(&[(d / POINT_SPEED).clamp(-1.0, 1.0)])
                .expect("valid");
            ret += s.reward;
            obs = s.obs;
        }
        ret
    }
}

impl GoalReward for PointEnv {
    fn reward(&self, achieved: &[f64], desired: &[f64]) -> f64 {
        -(achieved[0] - desired[0]).abs()
    }

    fn success(&self, achieved: &[f64], desired: &[f64]) -> bool {
        (achieved[0] - desired[0]).abs() < POINT_THRESHOLD
    }
}

impl Env for PointEnv {
    fn action_dim(&self) -> usize {
        1
    }

    fn observation_dim(&self) -> usize {
        1
    }

    fn goal_dim(&self) -> usize {
        1
    }

    fn reset(&mut self, seed: u64) -> Observation {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        self.x = rng.random_range(-1.0..1.0);
        self.goal = rng.random_range(-1.0..1.0);
        self.steps = 0;
        self.observe()
    }

    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        if self.steps >= POINT_STEPS {
            return Err(EnvError::NotRunning);
        }
        match action {
            [a] if a.is_finite() => {
                self.x = (self.x + a.clamp(-1.0, 1.0) * POINT_SPEED).clamp(-1.0, 1.0)
            }
            _ => {
                return Err(EnvError::Action(format!(
                    "expected one finite value, got {action:?}"
                )))
            }
        }
        self.steps += 1;
        let obs = self.observe();
        let reward = self.reward(&obs.achieved_goal, &obs.desired_goal);
        let success = self.success(&obs.achieved_goal, &obs.desired_goal);
        Ok(Step {
            obs,
            reward,
            terminated: false,
            truncated: self.steps >= POINT_STEPS,
            success,
        })
    }

    fn name(&self) -> String {
        "Point".into()
    }

    fn reward_range(&self) -> (f64, f64) {
        // Point and goal both lie in [−1, 1].
        (-2.0, 0.0)
    }

    fn goals(&self) -> Option<&dyn GoalReward> {
        Some(self)
    }
}

impl GoalEnv for PointEnv {}
