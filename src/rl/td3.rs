//! TD3 (Fujimoto et al. 2018): twin critics, target policy smoothing,
//! delayed actor updates and Polyak-averaged targets, with the actor loss
//! open to RLingua's imitation term.

use rand::Rng;
use serde::{Deserialize, Serialize};

use super::adam::Adam;
use super::nn::{Mlp, Output, Tape};
use super::replay::Batch;
use crate::rng::gaussian;

/// TD3's hyperparameters; the defaults are stable-baselines3's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Td3Config {
    /// Hidden layer sizes of the actor and of each critic.
    pub hidden: Vec<usize>,
    /// Adam's learning rate for all networks.
    pub learning_rate: f32,
    /// Discount.
    pub gamma: f32,
    /// Polyak coefficient of the target networks.
    pub tau: f32,
    /// Critic updates per actor (and target) update.
    pub policy_delay: u64,
    /// Standard deviation of the target policy smoothing noise.
    pub target_noise: f32,
    /// Clip of the target policy smoothing noise.
    pub noise_clip: f32,
    /// Minibatch size.
    pub batch_size: usize,
}

impl Default for Td3Config {
    fn default() -> Self {
        Td3Config {
            hidden: vec![400, 300],
            learning_rate: 1e-3,
            gamma: 0.99,
            tau: 0.005,
            policy_delay: 2,
            target_noise: 0.2,
            noise_clip: 0.5,
            batch_size: 256,
        }
    }
}

/// The actor's extra loss term: RLingua's pull toward the controller.
#[derive(Clone, Copy, Debug)]
pub struct Imitation<'a> {
    /// Inputs (normalised as the critic batch is) and the controller's
    /// actions.
    pub batch: &'a Batch,
    /// λ_IM.
    pub weight: f32,
    /// Imitate only where Q1 rates the controller's action above the
    /// actor's.
    pub q_filter: bool,
}

/// What one update measured.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct UpdateStats {
    /// Sum of both critics' mean squared TD errors.
    pub critic_loss: f32,
    /// Mean Q1 on the batch.
    pub mean_q: f32,
    /// −Q term of the actor loss (when the actor was updated).
    pub actor_loss: Option<f32>,
    /// Mean squared distance to the controller's actions (when imitating).
    pub imitation_loss: Option<f32>,
}

/// One critic, its target and its optimiser.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Critic {
    net: Mlp,
    target: Mlp,
    opt: Adam,
    #[serde(skip)]
    work: Work,
}

/// Reusable buffers (not part of the state).
#[derive(Clone, Debug, Default)]
struct Work {
    tape: Tape,
    tape2: Tape,
    grads: Vec<f32>,
    dy: Vec<f32>,
    dx: Vec<f32>,
    x: Vec<f32>,
    y: Vec<f32>,
    /// Per action component of a residual policy: whether base + output
    /// was clipped to [−1, 1] (no gradient flows through it then).
    clipped: Vec<bool>,
}

/// A TD3 agent.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Td3 {
    cfg: Td3Config,
    obs_dim: usize,
    act_dim: usize,
    actor: Mlp,
    actor_target: Mlp,
    actor_opt: Adam,
    critics: [Critic; 2],
    updates: u64,
    /// Whether the actor loss divides −Q by the batch's mean |Q| (as
    /// TD3+BC does), so the imitation weight keeps its meaning whatever
    /// the scale of the returns.
    pub normalize_q: bool,
    /// Bounds the critics' targets are clipped to: the least and the
    /// greatest return (unbounded by default). With HER's sparse rewards
    /// a target outside `[−1/(1−γ), 0]` is an extrapolation error, and
    /// clipping stops it from feeding on itself (Andrychowicz et al.
    /// 2017 clip the same way).
    pub q_bounds: [f32; 2],
    /// The actor's outputs are scaled by this, so they lie in ±`scale`:
    /// a residual policy's bound on its correction (1 otherwise).
    pub output_scale: f32,
    #[serde(skip)]
    work: Work,
    #[serde(skip)]
    halves: [Work; 2],
}

/// Rows of `a` (width `da`) and `b` (width `db`) side by side.
fn concat_rows(a: &[f32], da: usize, b: &[f32], db: usize, out: &mut Vec<f32>) {
    out.clear();
    for (ra, rb) in a.chunks_exact(da).zip(b.chunks_exact(db)) {
        out.extend_from_slice(ra);
        out.extend_from_slice(rb);
    }
}

impl Td3 {
    /// Fresh networks for `obs_dim` inputs and `act_dim` actions in [−1, 1].
    pub fn new(cfg: Td3Config, obs_dim: usize, act_dim: usize, rng: &mut impl Rng) -> Td3 {
        let sizes = |i: usize, o: usize| {
            let mut s = vec![i];
            s.extend(&cfg.hidden);
            s.push(o);
            s
        };
        let actor = Mlp::new(&sizes(obs_dim, act_dim), Output::Tanh, rng);
        let mut critic = || {
            let net = Mlp::new(&sizes(obs_dim + act_dim, 1), Output::Linear, rng);
            Critic {
                target: net.clone(),
                opt: Adam::new(net.params().len(), cfg.learning_rate),
                net,
                work: Work::default(),
            }
        };
        let critics = [critic(), critic()];
        Td3 {
            actor_target: actor.clone(),
            actor_opt: Adam::new(actor.params().len(), cfg.learning_rate),
            actor,
            critics,
            cfg,
            obs_dim,
            act_dim,
            updates: 0,
            normalize_q: false,
            q_bounds: [f32::NEG_INFINITY, f32::INFINITY],
            output_scale: 1.0,
            work: Work::default(),
            halves: Default::default(),
        }
    }

    /// The hyperparameters.
    pub fn config(&self) -> &Td3Config {
        &self.cfg
    }

    /// Input width.
    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    /// Action width.
    pub fn act_dim(&self) -> usize {
        self.act_dim
    }

    /// Gradient updates done.
    pub fn updates(&self) -> u64 {
        self.updates
    }

    /// The actor network.
    pub fn actor(&self) -> &Mlp {
        &self.actor
    }

    /// Make the actor output exactly 0 (and its target): a residual
    /// policy then starts as its base.
    pub fn zero_actor_output(&mut self) {
        self.actor.zero_output_layer();
        self.actor_target = self.actor.clone();
    }

    /// The deterministic action for one (normalised) input: the actor's
    /// output times `output_scale`, to which a residual policy adds its
    /// base.
    pub fn act(&mut self, obs: &[f32], out: &mut [f32]) {
        let y = self.actor.forward(obs, 1, &mut self.work.tape);
        for (o, &v) in out.iter_mut().zip(y) {
            *o = self.output_scale * v;
        }
    }

    /// Q1 of one input and action (for diagnostics).
    pub fn q1(&mut self, obs: &[f32], act: &[f32]) -> f32 {
        let w = &mut self.work;
        concat_rows(obs, self.obs_dim, act, self.act_dim, &mut w.x);
        self.critics[0].net.forward(&w.x, 1, &mut w.tape)[0]
    }

    /// One TD3 update on `batch` (inputs already normalised): both critics
    /// toward the smoothed clipped double-Q target, and every
    /// `policy_delay`-th call the actor (−Q1, plus the imitation term when
    /// given) and all targets.
    pub fn update(
        &mut self,
        batch: &Batch,
        imitation: Option<Imitation>,
        rng: &mut impl Rng,
    ) -> UpdateStats {
        self.updates += 1;
        let mut stats = self.train_critics(batch, rng);
        if self.updates % self.cfg.policy_delay == 0 {
            let (actor_loss, imitation_loss) = self.train_actor(batch, imitation);
            stats.actor_loss = Some(actor_loss);
            stats.imitation_loss = imitation_loss;
            let tau = self.cfg.tau;
            for c in &mut self.critics {
                c.net.polyak_into(&mut c.target, tau);
            }
            self.actor.polyak_into(&mut self.actor_target, tau);
        }
        stats
    }

    /// The critics' half of an update (and their targets' averaging),
    /// leaving the actor alone: a warm-up that makes Q meaningful before
    /// the actor follows it.
    pub fn critic_step(&mut self, batch: &Batch, rng: &mut impl Rng) -> UpdateStats {
        let stats = self.train_critics(batch, rng);
        let tau = self.cfg.tau;
        for c in &mut self.critics {
            c.net.polyak_into(&mut c.target, tau);
        }
        stats
    }

    fn train_critics(&mut self, batch: &Batch, rng: &mut impl Rng) -> UpdateStats {
        let n = batch.n;
        let (od, ad) = (self.obs_dim, self.act_dim);
        let cfg = &self.cfg;

        // Target: r + γ(1 − done) min_i Q'_i(s', clip(b(s') + π'(s') + ε)),
        // b the base of a residual policy (else 0).
        let w = &mut self.work;
        let next_a = self.actor_target.forward(&batch.next_obs, n, &mut w.tape);
        w.y.clear();
        for (k, &a) in next_a.iter().enumerate() {
            let eps =
                (gaussian(rng) as f32 * cfg.target_noise).clamp(-cfg.noise_clip, cfg.noise_clip);
            let base = batch.next_base.get(k).copied().unwrap_or(0.0);
            w.y.push((base + self.output_scale * a + eps).clamp(-1.0, 1.0));
        }
        concat_rows(&batch.next_obs, od, &w.y, ad, &mut w.x);
        let next_x = &w.x;
        let [c0, c1] = &mut self.critics;
        let (q0, q1) = rayon::join(
            || c0.target.forward(next_x, n, &mut c0.work.tape).to_vec(),
            || c1.target.forward(next_x, n, &mut c1.work.tape).to_vec(),
        );
        let target: Vec<f32> = (0..n)
            .map(|i| {
                let t = batch.rew[i] + cfg.gamma * (1.0 - batch.done[i]) * q0[i].min(q1[i]);
                t.clamp(self.q_bounds[0], self.q_bounds[1])
            })
            .collect();

        // Critics, in parallel: they share nothing but the batch.
        concat_rows(&batch.obs, od, &batch.act, ad, &mut w.x);
        let x = &w.x;
        let (l0, l1) = rayon::join(|| c0.train(x, n, &target), || c1.train(x, n, &target));
        UpdateStats {
            critic_loss: l0.0 + l1.0,
            mean_q: l0.1,
            ..UpdateStats::default()
        }
    }

    fn train_actor(&mut self, batch: &Batch, imitation: Option<Imitation>) -> (f32, Option<f32>) {
        let n = batch.n;
        let (od, ad) = (self.obs_dim, self.act_dim);
        // −Q1(s, π(s)), backpropagated through the critic into the actor,
        // in two fixed halves of the batch on two threads (the sums are
        // taken in a fixed order, so the result does not depend on the
        // thread count).
        let (actor, critic) = (&self.actor, &self.critics[0].net);
        let scale_out = self.output_scale;
        let cut = n / 2;
        let [h0, h1] = &mut self.halves;
        let forward = |w: &mut Work, lo: usize, hi: usize| {
            let obs = &batch.obs[lo * od..hi * od];
            let mut a = actor.forward(obs, hi - lo, &mut w.tape).to_vec();
            a.iter_mut().for_each(|v| *v *= scale_out);
            w.clipped.clear();
            if let Some(base) = batch.base.get(lo * ad..hi * ad) {
                for (a, b) in a.iter_mut().zip(base) {
                    let total = b + *a;
                    w.clipped.push(total.abs() > 1.0);
                    *a = total.clamp(-1.0, 1.0);
                }
            }
            concat_rows(obs, od, &a, ad, &mut w.x);
            let q = critic.forward(&w.x, hi - lo, &mut w.tape2);
            (
                q.iter().sum::<f32>(),
                q.iter().map(|v| v.abs()).sum::<f32>(),
            )
        };
        let (q0, q1) = rayon::join(|| forward(h0, 0, cut), || forward(h1, cut, n));
        let mean_q = (q0.0 + q1.0) / n as f32;
        // The floor of 1 (a reward unit) matters: an untrained critic's
        // |Q| is near 0, and dividing by it multiplies the −Q gradient by
        // 10–100, which wipes out a behaviour-cloned actor in a few updates.
        let scale = if self.normalize_q {
            1.0 / ((q0.1 + q1.1) / n as f32).max(1.0)
        } else {
            1.0
        };
        let n_params = actor.params().len();
        let backward = |w: &mut Work, rows: usize| {
            w.dy.clear();
            w.dy.resize(rows, -scale / n as f32);
            critic.backward(&mut w.tape2, &w.dy, None, Some(&mut w.dx));
            w.y.clear();
            for r in w.dx.chunks_exact(od + ad) {
                w.y.extend_from_slice(&r[od..]);
            }
            for (g, &c) in w.y.iter_mut().zip(&w.clipped) {
                if c {
                    *g = 0.0;
                }
            }
            w.y.iter_mut().for_each(|g| *g *= scale_out);
            w.grads.clear();
            w.grads.resize(n_params, 0.0);
            actor.backward(&mut w.tape, &w.y, Some(&mut w.grads), None);
        };
        rayon::join(|| backward(h0, cut), || backward(h1, n - cut));
        let w = &mut self.work;
        w.grads.clear();
        w.grads
            .extend(h0.grads.iter().zip(&h1.grads).map(|(a, b)| a + b));
        let actor_loss = -mean_q * scale;

        // λ_IM · mean ‖π(s) − a_LLM‖² on the controller's transitions.
        let imitation_loss = imitation
            .filter(|im| im.batch.n > 0)
            .map(|im| self.imitation_grads(im.batch, im.weight, im.q_filter));
        self.actor_opt
            .step(self.actor.params_mut(), &self.work.grads);
        (actor_loss, imitation_loss)
    }

    /// Add `weight ·` ∂(mean ‖π(s) − a‖²) to the actor gradient buffer
    /// (‖b(s) + π(s) − a‖² for a residual policy with base `b`);
    /// returns the loss (unweighted). With `filter`, only rows where the
    /// critic rates the controller's action above the actor's count (the
    /// Q-filter of Nair et al. 2018), so the actor may outgrow its teacher.
    fn imitation_grads(&mut self, batch: &Batch, weight: f32, filter: bool) -> f32 {
        let n = batch.n;
        let (od, ad) = (self.obs_dim, self.act_dim);
        let w = &mut self.work;
        let scale_out = self.output_scale;
        let mut pi = self.actor.forward(&batch.obs, n, &mut w.tape).to_vec();
        pi.iter_mut().for_each(|v| *v *= scale_out);
        let keep: Vec<bool> = if filter {
            let critic = &self.critics[0].net;
            concat_rows(&batch.obs, od, &batch.act, ad, &mut w.x);
            let q_demo = critic.forward(&w.x, n, &mut w.tape2).to_vec();
            let mut total = pi.clone();
            for (t, b) in total.iter_mut().zip(&batch.base) {
                *t = (*t + b).clamp(-1.0, 1.0);
            }
            concat_rows(&batch.obs, od, &total, ad, &mut w.x);
            let q_pi = critic.forward(&w.x, n, &mut w.tape2);
            q_demo.iter().zip(q_pi).map(|(d, p)| d > p).collect()
        } else {
            vec![true; n]
        };
        let mut loss = 0.0;
        w.dy.clear();
        for (row, (p, a)) in pi
            .chunks_exact(ad)
            .zip(batch.act.chunks_exact(ad))
            .enumerate()
        {
            let base = batch.base.get(row * ad..(row + 1) * ad);
            for (k, (p, a)) in p.iter().zip(a).enumerate() {
                let b = base.map_or(0.0, |b| b[k]);
                let e = if keep[row] { b + p - a } else { 0.0 };
                loss += e * e;
                w.dy.push(2.0 * weight * e * scale_out / n as f32);
            }
        }
        self.actor
            .backward(&mut w.tape, &w.dy, Some(&mut w.grads), None);
        loss / n as f32
    }

    /// Behaviour cloning: one actor step on mean ‖π(s) − a‖² alone; the
    /// loss.
    pub fn clone_step(&mut self, batch: &Batch) -> f32 {
        self.work.grads.clear();
        self.work.grads.resize(self.actor.params().len(), 0.0);
        let loss = self.imitation_grads(batch, 1.0, false);
        self.actor_opt
            .step(self.actor.params_mut(), &self.work.grads);
        self.actor_target = self.actor.clone();
        loss
    }
}

impl Critic {
    /// One Adam step on the mean squared error to `target`; the loss and
    /// the mean Q.
    fn train(&mut self, x: &[f32], n: usize, target: &[f32]) -> (f32, f32) {
        let w = &mut self.work;
        let q = self.net.forward(x, n, &mut w.tape);
        let mut loss = 0.0;
        let mut sum_q = 0.0;
        w.dy.clear();
        for (q, t) in q.iter().zip(target) {
            let e = q - t;
            loss += e * e;
            sum_q += q;
            w.dy.push(2.0 * e / n as f32);
        }
        w.grads.clear();
        w.grads.resize(self.net.params().len(), 0.0);
        self.net
            .backward(&mut w.tape, &w.dy, Some(&mut w.grads), None);
        self.opt.step(self.net.params_mut(), &w.grads);
        (loss / n as f32, sum_q / n as f32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// One-step episodes that all end with reward −5: the critics' fixed
    /// point is −5, unless the targets are clipped.
    fn terminal_batch(n: usize) -> Batch {
        Batch {
            n,
            obs: vec![0.5; n * 2],
            act: vec![0.0; n],
            rew: vec![-5.0; n],
            next_obs: vec![0.5; n * 2],
            done: vec![1.0; n],
            ..Batch::default()
        }
    }

    fn trained_q(bounds: Option<[f32; 2]>) -> f32 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let cfg = Td3Config {
            hidden: vec![16],
            batch_size: 32,
            ..Td3Config::default()
        };
        let mut agent = Td3::new(cfg, 2, 1, &mut rng);
        if let Some(b) = bounds {
            agent.q_bounds = b;
        }
        let batch = terminal_batch(32);
        for _ in 0..1500 {
            agent.critic_step(&batch, &mut rng);
        }
        agent.q1(&[0.5, 0.5], &[0.0])
    }

    /// The action an actor with outputs scaled by `scale` settles on
    /// after cloning the constant action `target`.
    fn cloned_action(scale: f32, target: f32) -> f32 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let cfg = Td3Config {
            hidden: vec![16],
            ..Td3Config::default()
        };
        let mut agent = Td3::new(cfg, 2, 1, &mut rng);
        agent.output_scale = scale;
        let mut batch = terminal_batch(32);
        batch.act.fill(target);
        for _ in 0..2000 {
            agent.clone_step(&batch);
        }
        let mut a = [0.0];
        agent.act(&[0.5, 0.5], &mut a);
        a[0]
    }

    #[test]
    fn a_scaled_actor_stays_inside_its_bound() {
        // Inside the bound the scaled output is what is learned…
        assert!((cloned_action(0.2, 0.1) - 0.1).abs() < 0.01);
        assert!((cloned_action(1.0, 0.5) - 0.5).abs() < 0.01);
        // …and a target outside it is approached, never passed.
        let a = cloned_action(0.2, 0.5);
        assert!(a > 0.19 && a <= 0.2, "{a}");
    }

    #[test]
    fn clipped_targets_keep_the_critics_inside_the_bounds() {
        let free = trained_q(None);
        let clipped = trained_q(Some([-1.0, 0.0]));
        assert!((free + 5.0).abs() < 0.5, "unclipped Q {free}");
        assert!((clipped + 1.0).abs() < 0.2, "clipped Q {clipped}");
    }
}
