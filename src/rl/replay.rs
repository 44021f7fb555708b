//! A ring-buffer replay memory with optional hindsight relabelling (HER,
//! "future" strategy).
//!
//! Network inputs are stored raw (not normalised) in the goal-env layout
//! `[achieved_goal, desired_goal, observation]` (the order
//! stable-baselines3's `MultiInputPolicy` concatenates them in), so
//! relabelling only overwrites the desired-goal slice.

use rand::Rng;
use serde::{Deserialize, Serialize};

/// A sampled minibatch, row-major.
#[derive(Clone, Debug, Default)]
pub struct Batch {
    /// Rows.
    pub n: usize,
    /// `n × obs_dim` inputs.
    pub obs: Vec<f32>,
    /// `n × act_dim` actions.
    pub act: Vec<f32>,
    /// `n` rewards.
    pub rew: Vec<f32>,
    /// `n × obs_dim` next inputs.
    pub next_obs: Vec<f32>,
    /// `n` flags: 1 when the episode terminated (no bootstrap), else 0.
    pub done: Vec<f32>,
    /// `n × act_dim` base actions for `obs` and for `next_obs`, which a
    /// residual policy adds its output to (the controller's actions);
    /// empty when the policy is the actor alone.
    pub base: Vec<f32>,
    /// As `base`, for `next_obs`.
    pub next_base: Vec<f32>,
}

/// How relabelled goals get their reward: the env's reward and success
/// check for an achieved and a desired goal.
pub trait GoalReward {
    /// The reward of reaching `achieved` when `desired` was asked.
    fn reward(&self, achieved: &[f64], desired: &[f64]) -> f64;
    /// Whether `achieved` solves `desired` (an episode would terminate).
    fn success(&self, achieved: &[f64], desired: &[f64]) -> bool;
}

/// Replay memory.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReplayBuffer {
    capacity: usize,
    obs_dim: usize,
    act_dim: usize,
    goal_dim: usize,
    obs: Vec<f32>,
    next_obs: Vec<f32>,
    act: Vec<f32>,
    rew: Vec<f32>,
    done: Vec<f32>,
    /// Absolute index one past the last transition of each slot's
    /// episode; `u64::MAX` while the episode runs.
    ep_end: Vec<u64>,
    /// Transitions ever pushed.
    total: u64,
    /// Absolute index of the running episode's first transition.
    ep_start: u64,
}

impl ReplayBuffer {
    /// An empty buffer of `capacity` transitions. `goal_dim` is the width
    /// of the achieved and desired goals at the front of each input (0 when
    /// the env has no goals).
    pub fn new(capacity: usize, obs_dim: usize, act_dim: usize, goal_dim: usize) -> Self {
        assert!(capacity > 0, "a replay buffer needs room");
        assert!(2 * goal_dim <= obs_dim, "goals are part of the input");
        ReplayBuffer {
            capacity,
            obs_dim,
            act_dim,
            goal_dim,
            obs: Vec::new(),
            next_obs: Vec::new(),
            act: Vec::new(),
            rew: Vec::new(),
            done: Vec::new(),
            ep_end: Vec::new(),
            total: 0,
            ep_start: 0,
        }
    }

    /// Width of the goals in each input (0 without goals).
    pub fn goal_dim(&self) -> usize {
        self.goal_dim
    }

    /// Stored transitions.
    pub fn len(&self) -> usize {
        self.rew.len()
    }

    /// Nothing stored yet.
    pub fn is_empty(&self) -> bool {
        self.rew.is_empty()
    }

    /// Append a transition of the running episode (overwriting the oldest
    /// when full).
    pub fn push(&mut self, obs: &[f32], act: &[f32], rew: f32, next_obs: &[f32], done: bool) {
        assert_eq!(obs.len(), self.obs_dim, "observation width");
        assert_eq!(next_obs.len(), self.obs_dim, "observation width");
        assert_eq!(act.len(), self.act_dim, "action width");
        let slot = (self.total % self.capacity as u64) as usize;
        let done = f32::from(u8::from(done));
        if slot == self.rew.len() {
            self.obs.extend_from_slice(obs);
            self.next_obs.extend_from_slice(next_obs);
            self.act.extend_from_slice(act);
            self.rew.push(rew);
            self.done.push(done);
            self.ep_end.push(u64::MAX);
        } else {
            let (o, a) = (slot * self.obs_dim, slot * self.act_dim);
            self.obs[o..o + self.obs_dim].copy_from_slice(obs);
            self.next_obs[o..o + self.obs_dim].copy_from_slice(next_obs);
            self.act[a..a + self.act_dim].copy_from_slice(act);
            self.rew[slot] = rew;
            self.done[slot] = done;
            self.ep_end[slot] = u64::MAX;
        }
        self.total += 1;
    }

    /// Close the running episode (HER draws future goals only from it).
    pub fn end_episode(&mut self) {
        let first = self
            .ep_start
            .max(self.total.saturating_sub(self.capacity as u64));
        for abs in first..self.total {
            let slot = (abs % self.capacity as u64) as usize;
            self.ep_end[slot] = self.total;
        }
        self.ep_start = self.total;
    }

    /// The absolute index of the transition in `slot`.
    fn absolute(&self, slot: usize) -> u64 {
        let cap = self.capacity as u64;
        if self.total <= cap {
            return slot as u64;
        }
        let head = self.total % cap;
        if (slot as u64) < head {
            self.total - head + slot as u64
        } else {
            self.total - head - cap + slot as u64
        }
    }

    /// Sample `n` transitions uniformly (with replacement) into `out`
    /// (appending). With `her`, a fraction `her.1` of them get the desired
    /// goal replaced by a goal achieved later in the same episode, and the
    /// reward and termination recomputed.
    pub fn sample_into(
        &self,
        n: usize,
        rng: &mut impl Rng,
        her: Option<(&dyn GoalReward, f64)>,
        out: &mut Batch,
    ) {
        assert!(!self.is_empty(), "sampling an empty replay buffer");
        let (od, ad, gd) = (self.obs_dim, self.act_dim, self.goal_dim);
        let mut achieved = vec![0.0; gd];
        let mut desired = vec![0.0; gd];
        for _ in 0..n {
            let i = rng.random_range(0..self.len());
            let start = out.obs.len();
            out.obs.extend_from_slice(&self.obs[i * od..(i + 1) * od]);
            out.next_obs
                .extend_from_slice(&self.next_obs[i * od..(i + 1) * od]);
            out.act.extend_from_slice(&self.act[i * ad..(i + 1) * ad]);
            let (mut rew, mut done) = (self.rew[i], self.done[i]);
            if let Some((goals, ratio)) = her.filter(|_| gd > 0) {
                if rng.random::<f64>() < ratio {
                    let abs = self.absolute(i);
                    let end = self.ep_end[i].min(self.total);
                    let future = rng.random_range(abs..end.max(abs + 1));
                    let f = (future % self.capacity as u64) as usize;
                    // The goal achieved after the future step.
                    let goal = &self.next_obs[f * od..f * od + gd];
                    out.obs[start + gd..start + 2 * gd].copy_from_slice(goal);
                    out.next_obs[start + gd..start + 2 * gd].copy_from_slice(goal);
                    for (a, &v) in achieved.iter_mut().zip(&out.next_obs[start..start + gd]) {
                        *a = f64::from(v);
                    }
                    for (d, &v) in desired.iter_mut().zip(goal) {
                        *d = f64::from(v);
                    }
                    rew = goals.reward(&achieved, &desired) as f32;
                    done = f32::from(u8::from(goals.success(&achieved, &desired)));
                }
            }
            out.rew.push(rew);
            out.done.push(done);
        }
        out.n += n;
    }
}

impl Batch {
    /// Empty the batch, keeping its allocations.
    pub fn clear(&mut self) {
        self.n = 0;
        self.obs.clear();
        self.act.clear();
        self.rew.clear();
        self.next_obs.clear();
        self.done.clear();
        self.base.clear();
        self.next_base.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    struct Within(f64);
    impl GoalReward for Within {
        fn reward(&self, a: &[f64], d: &[f64]) -> f64 {
            -f64::from(u8::from(!self.success(a, d)))
        }
        fn success(&self, a: &[f64], d: &[f64]) -> bool {
            (a[0] - d[0]).abs() < self.0
        }
    }

    /// Inputs `[achieved, desired, x]`, one episode moving achieved 0 → 4.
    fn episode(buf: &mut ReplayBuffer) {
        for t in 0..4 {
            let (a, b) = (t as f32, t as f32 + 1.0);
            buf.push(&[a, 10.0, a], &[0.5], -1.0, &[b, 10.0, b], false);
        }
        buf.end_episode();
    }

    #[test]
    fn her_goals_come_from_the_same_episode_and_rewards_are_recomputed() {
        let mut buf = ReplayBuffer::new(100, 3, 1, 1);
        episode(&mut buf);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut batch = Batch::default();
        buf.sample_into(200, &mut rng, Some((&Within(0.5), 1.0)), &mut batch);
        for r in 0..batch.n {
            let (a, g, na) = (
                batch.obs[3 * r],
                batch.obs[3 * r + 1],
                batch.next_obs[3 * r],
            );
            assert!(g > a && g <= 4.0, "future goal {g} after {a}");
            assert_eq!(batch.next_obs[3 * r + 1], g);
            let hit = (na - g).abs() < 0.5;
            assert_eq!(batch.rew[r], if hit { 0.0 } else { -1.0 });
            assert_eq!(batch.done[r], f32::from(u8::from(hit)));
        }
        // Without HER the stored goal stays.
        batch.clear();
        buf.sample_into(50, &mut rng, None, &mut batch);
        assert!(batch.obs.chunks(3).all(|o| o[1] == 10.0));
    }

    #[test]
    fn a_full_buffer_overwrites_the_oldest_and_keeps_episodes_straight() {
        let mut buf = ReplayBuffer::new(6, 3, 1, 1);
        for _ in 0..3 {
            episode(&mut buf);
        }
        assert_eq!(buf.len(), 6);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let mut batch = Batch::default();
        buf.sample_into(300, &mut rng, Some((&Within(0.5), 1.0)), &mut batch);
        for r in 0..batch.n {
            let (a, g) = (batch.obs[3 * r], batch.obs[3 * r + 1]);
            assert!(g > a && g <= 4.0, "future goal {g} after {a}");
        }
    }
}
