//! The training loop: behaviour policy, buffers, updates, evaluation, and
//! the whole state as one serialisable value (so a checkpoint resumes a
//! run exactly).

use std::collections::VecDeque;
use std::ops::ControlFlow;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::config::{Algo, Mixing, TrainConfig};
use super::env::{input_of, observation_of, Env, Observation};
use super::norm::RunningNorm;
use super::replay::{Batch, GoalReward, ReplayBuffer};
use super::shield::Shield;
use super::td3::{Imitation, Td3, UpdateStats};
use super::teacher::{Teacher, TeacherError};
use super::RlError;
use crate::rng::gaussian;

mod warm_start;

/// Evaluation episodes use seeds from here on, apart from any training
/// episode's, and the same ones at every evaluation.
pub const EVAL_SEED_BASE: u64 = 1 << 40;

/// Episodes the recent training success rate is taken over.
const RECENT: usize = 100;

/// Counts that tell what the run went through.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Counters {
    /// Steps whose action came from the controller.
    pub controller_steps: u64,
    /// Steps where the controller failed and the actor acted instead.
    pub controller_errors: u64,
    /// Episodes cut short because the env failed (diverged physics).
    pub env_failures: u64,
    /// Gradient updates.
    pub updates: u64,
    /// Exploration actions an exploration shield changed.
    #[serde(default)]
    pub shield_interventions: u64,
    /// Steps where the shield failed and the proposed action was applied.
    #[serde(default)]
    pub shield_errors: u64,
}

/// One evaluation, with what training looked like at that point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvalPoint {
    /// Environment steps so far.
    pub step: u64,
    /// Success rate of the deterministic actor.
    pub success: f64,
    /// Its mean return.
    pub mean_return: f64,
    /// Its mean episode length.
    pub mean_length: f64,
    /// Success rate of the last training episodes.
    pub train_success: f64,
    /// p_LLM now.
    pub p_llm: f64,
    /// Means since the previous evaluation (NaN when no update ran).
    pub critic_loss: f64,
    /// Mean −Q (actor loss) since the previous evaluation.
    pub actor_loss: f64,
    /// Mean imitation loss since the previous evaluation.
    pub imitation_loss: f64,
    /// Mean Q1 on training batches since the previous evaluation.
    pub mean_q: f64,
    /// Transitions in R_RL.
    pub rl_transitions: usize,
    /// Transitions in R_LLM.
    pub llm_transitions: usize,
    /// Counters at this point.
    pub counters: Counters,
}

/// An evaluation's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EvalResult {
    /// Fraction of episodes solved.
    pub success: f64,
    /// Mean return.
    pub mean_return: f64,
    /// Mean length.
    pub mean_length: f64,
}

/// What the loop tells its caller.
#[derive(Debug)]
pub enum Event<'a> {
    /// An episode ended.
    Episode,
    /// An evaluation ran.
    Eval(&'a EvalPoint),
    /// A checkpoint is due (the caller saves it).
    Checkpoint,
}

/// How [`Trainer::run`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stopped {
    /// All steps done.
    Finished,
    /// The caller asked to stop (at an episode boundary).
    Interrupted,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
struct Window {
    updates: u64,
    actor_updates: u64,
    imitation_updates: u64,
    critic_loss: f64,
    actor_loss: f64,
    imitation_loss: f64,
    mean_q: f64,
}

/// Scratch buffers (not part of the state).
#[derive(Clone, Debug, Default)]
struct Scratch {
    batch: Batch,
    imitation: Batch,
    x: Vec<f32>,
    nx: Vec<f32>,
    xn: Vec<f32>,
    action: Vec<f64>,
    action32: Vec<f32>,
    label: Vec<f64>,
    label32: Vec<f32>,
    /// A residual policy's base action for the current state.
    base: Vec<f64>,
    /// An observation rebuilt from a batch row, for the base's controller.
    row_obs: Observation,
    /// The controller's transitions of the running episode, held until
    /// its end with `imitate_successes`.
    held: Held,
}

/// Transitions held back until their episode's outcome is known.
#[derive(Clone, Debug, Default)]
struct Held {
    obs: Vec<f32>,
    act: Vec<f32>,
    next_obs: Vec<f32>,
    rew: Vec<f32>,
    done: Vec<bool>,
}

impl Held {
    fn push(&mut self, obs: &[f32], act: &[f32], rew: f32, next_obs: &[f32], done: bool) {
        self.obs.extend_from_slice(obs);
        self.act.extend_from_slice(act);
        self.next_obs.extend_from_slice(next_obs);
        self.rew.push(rew);
        self.done.push(done);
    }

    /// Move everything held into `buffer`, in order.
    fn release_into(&mut self, buffer: &mut ReplayBuffer) {
        let n = self.rew.len();
        if let (Some(od), Some(ad)) = (self.obs.len().checked_div(n), self.act.len().checked_div(n))
        {
            for i in 0..n {
                buffer.push(
                    &self.obs[i * od..(i + 1) * od],
                    &self.act[i * ad..(i + 1) * ad],
                    self.rew[i],
                    &self.next_obs[i * od..(i + 1) * od],
                    self.done[i],
                );
            }
        }
        self.obs.clear();
        self.act.clear();
        self.next_obs.clear();
        self.rew.clear();
        self.done.clear();
    }
}

/// How an episode is played.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Rollout {
    /// Training: the behaviour policy acts, updates run.
    Train,
    /// The warm start's demonstrations: the controller acts throughout,
    /// no update runs.
    Demonstrate,
    /// The warm start's DAgger rounds: the actor acts (with exploration
    /// noise), the controller labels each state, no update runs.
    Dagger,
}

/// A training run's whole state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Trainer {
    cfg: TrainConfig,
    env_name: String,
    agent: Td3,
    rl: ReplayBuffer,
    llm: ReplayBuffer,
    /// States the actor visited during the warm start's DAgger rounds,
    /// each with the controller's action for it: imitation targets only
    /// (the transitions themselves went to R_RL).
    labels: ReplayBuffer,
    norm: Option<RunningNorm>,
    rng: ChaCha8Rng,
    p_llm: f64,
    env_steps: u64,
    episodes: u64,
    warm_started: bool,
    next_eval: u64,
    next_checkpoint: u64,
    counters: Counters,
    recent: VecDeque<bool>,
    window: Window,
    last: UpdateStats,
    history: Vec<EvalPoint>,
    last_controller_error: Option<String>,
    #[serde(skip)]
    scratch: Scratch,
}

/// The seed of training episode `k` of a run seeded `seed`.
fn episode_seed(seed: u64, k: u64) -> u64 {
    // splitmix64 of both: distinct runs never share episodes.
    let mut z = seed
        .wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add(k)
        .wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (z ^ (z >> 31)) % EVAL_SEED_BASE
}

impl Trainer {
    /// A fresh run of `cfg` on `env`.
    pub fn new<E: Env>(cfg: TrainConfig, env: &E) -> Result<Trainer, RlError> {
        cfg.validate()?;
        if cfg.her && env.goals().is_none() {
            return Err(RlError::Unsupported(format!(
                "HER relabels goals, and {} has none; turn it off",
                env.name()
            )));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
        let (od, ad, gd) = (env.input_dim(), env.action_dim(), env.goal_dim());
        let mut agent = Td3::new(cfg.td3.clone(), od, ad, &mut rng);
        agent.normalize_q = cfg.algo == Algo::RlinguaPlus && cfg.rlingua.normalize_q;
        if cfg.rlingua.residual_on(cfg.algo) {
            agent.zero_actor_output();
            agent.output_scale = cfg.rlingua.residual_scale;
        }
        if cfg.algo == Algo::RlinguaPlus && cfg.rlingua.clip_q {
            let (lo, hi) = env.reward_range();
            let horizon = 1.0 / (1.0 - f64::from(cfg.td3.gamma));
            // A return is one step's reward (the episode may terminate) up
            // to the reward forever; 0 stays 0 whatever γ (0·∞ is NaN).
            let forever = |r: f64| if r == 0.0 { 0.0 } else { r * horizon };
            agent.q_bounds = [lo.min(forever(lo)) as f32, hi.max(forever(hi)) as f32];
        }
        Ok(Trainer {
            env_name: env.name(),
            agent,
            rl: ReplayBuffer::new(cfg.buffer_size, od, ad, gd),
            llm: ReplayBuffer::new(cfg.buffer_size, od, ad, gd),
            labels: ReplayBuffer::new(cfg.buffer_size, od, ad, gd),
            norm: cfg.normalize_obs.then(|| RunningNorm::new(od)),
            rng,
            p_llm: if cfg.algo.guided() {
                cfg.rlingua.p_llm
            } else {
                0.0
            },
            env_steps: 0,
            episodes: 0,
            warm_started: false,
            next_eval: 0,
            next_checkpoint: cfg.checkpoint_every,
            counters: Counters::default(),
            recent: VecDeque::new(),
            window: Window::default(),
            last: UpdateStats::default(),
            history: Vec::new(),
            last_controller_error: None,
            scratch: Scratch::default(),
            cfg,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &TrainConfig {
        &self.cfg
    }

    /// Change the step budget (to extend a resumed run).
    pub fn set_steps(&mut self, steps: u64) {
        self.cfg.steps = steps;
    }

    /// The env the run was made for.
    pub fn env_name(&self) -> &str {
        &self.env_name
    }

    /// Environment steps taken.
    pub fn env_steps(&self) -> u64 {
        self.env_steps
    }

    /// Current p_LLM.
    pub fn p_llm(&self) -> f64 {
        self.p_llm
    }

    /// Success rate of the last (up to 100) training episodes.
    pub fn recent_success(&self) -> f64 {
        if self.recent.is_empty() {
            return 0.0;
        }
        self.recent.iter().filter(|s| **s).count() as f64 / self.recent.len() as f64
    }

    /// What the last update measured.
    pub fn last_update(&self) -> UpdateStats {
        self.last
    }

    /// The counters.
    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// The last controller error, if any.
    pub fn last_controller_error(&self) -> Option<&str> {
        self.last_controller_error.as_deref()
    }

    /// Every evaluation so far.
    pub fn history(&self) -> &[EvalPoint] {
        &self.history
    }

    /// States labelled by the controller in the warm start's DAgger rounds.
    pub fn labelled_states(&self) -> usize {
        self.labels.len()
    }

    /// The agent.
    pub fn agent(&self) -> &Td3 {
        &self.agent
    }

    /// Train until the step budget is spent or `on` breaks. Evaluations
    /// (at the start, every `eval_every` steps and at the end) and
    /// checkpoints happen at episode boundaries once their step mark is
    /// passed; `on` is told of each.
    pub fn run<'t, E: Env>(
        &mut self,
        env: &mut E,
        teacher: Option<&mut (dyn Teacher + 't)>,
        on: &mut dyn FnMut(&Trainer, Event) -> ControlFlow<()>,
    ) -> Result<Stopped, RlError> {
        self.run_shielded(env, teacher, None, on)
    }

    /// [`Trainer::run`], with an exploration shield applied to every
    /// action the actor takes in training (not to the controller's, and
    /// not in evaluations); [`Counters::shield_interventions`] counts the
    /// actions it changed. Transitions are stored with the action applied.
    pub fn run_shielded<'t, 's, E: Env>(
        &mut self,
        env: &mut E,
        mut teacher: Option<&mut (dyn Teacher + 't)>,
        mut shield: Option<&mut (dyn Shield + 's)>,
        on: &mut dyn FnMut(&Trainer, Event) -> ControlFlow<()>,
    ) -> Result<Stopped, RlError> {
        if env.name() != self.env_name || env.input_dim() != self.agent.obs_dim() {
            return Err(RlError::Mismatch {
                wanted: self.env_name.clone(),
                found: env.name(),
            });
        }
        if self.cfg.algo.guided() && teacher.is_none() {
            return Err(RlError::NoController(self.cfg.algo.name()));
        }
        if !self.warm_started {
            self.warm_start(env, teacher.as_deref_mut())?;
            self.warm_started = true;
        }
        loop {
            let done = self.env_steps >= self.cfg.steps;
            let evaluated = self
                .history
                .last()
                .is_some_and(|p| p.step == self.env_steps);
            if self.env_steps >= self.next_eval || (done && !evaluated) {
                let point = self.eval_point(env, teacher.as_deref_mut());
                self.history.push(point);
                self.next_eval = (self.env_steps / self.cfg.eval_every + 1) * self.cfg.eval_every;
                if on(self, Event::Eval(self.history.last().expect("pushed"))).is_break() {
                    return Ok(Stopped::Interrupted);
                }
            }
            if self.cfg.checkpoint_every > 0 && self.env_steps >= self.next_checkpoint {
                self.next_checkpoint =
                    (self.env_steps / self.cfg.checkpoint_every + 1) * self.cfg.checkpoint_every;
                if on(self, Event::Checkpoint).is_break() {
                    return Ok(Stopped::Interrupted);
                }
            }
            if done {
                return Ok(Stopped::Finished);
            }
            self.episode(
                env,
                teacher.as_deref_mut(),
                shield.as_deref_mut(),
                Rollout::Train,
            )?;
            if on(self, Event::Episode).is_break() {
                return Ok(Stopped::Interrupted);
            }
        }
    }

    /// One episode, played as `mode` says: at each step, who acts
    /// ([`Self::who_acts`], [`Self::act`]), where the transition goes
    /// ([`Self::store`]) and whether the networks update
    /// ([`Self::update`]); then the episode's outcome ([`Self::finish`]).
    fn episode<'t, 's, E: Env>(
        &mut self,
        env: &mut E,
        mut teacher: Option<&mut (dyn Teacher + 't)>,
        mut shield: Option<&mut (dyn Shield + 's)>,
        mode: Rollout,
    ) -> Result<(), RlError> {
        let seed = episode_seed(self.cfg.seed, self.episodes);
        self.episodes += 1;
        let ad = env.action_dim();
        let mut s = std::mem::take(&mut self.scratch);
        s.action.resize(ad, 0.0);
        s.action32.resize(ad, 0.0);
        s.label.resize(ad, 0.0);
        s.label32.resize(ad, 0.0);
        s.base.resize(ad, 0.0);
        let mut obs = env.reset(seed);
        input_of(&obs, &mut s.x);
        let mut use_teacher = false;
        let mut success = false;
        for t in 0.. {
            use_teacher = self.who_acts(mode, t, use_teacher);
            if let Some(n) = &mut self.norm {
                n.update(&s.x);
            }
            let from_teacher = self.act(&obs, &mut s, teacher.as_deref_mut(), mode, use_teacher);
            if let (false, Some(shield)) = (from_teacher, shield.as_deref_mut()) {
                match shield.apply(&obs, &mut s.action) {
                    Ok(changed) => self.counters.shield_interventions += u64::from(changed),
                    Err(e) => {
                        self.counters.shield_errors += 1;
                        self.last_controller_error =
                            Some(format!("step {}: shield: {e}", self.env_steps));
                    }
                }
            }
            let step = match env.step(&s.action) {
                Ok(step) => step,
                Err(_) => {
                    // Physics that blows up ends the episode; its last
                    // transition is not stored.
                    self.counters.env_failures += 1;
                    break;
                }
            };
            input_of(&step.obs, &mut s.nx);
            self.store(&mut s, from_teacher, step.reward, step.terminated);
            self.env_steps += 1;
            self.update(env, &mut s, teacher.as_deref_mut(), mode)?;
            if step.terminated || step.truncated {
                success = step.success;
                break;
            }
            obs = step.obs;
            std::mem::swap(&mut s.x, &mut s.nx);
        }
        self.finish(&mut s, success);
        self.scratch = s;
        Ok(())
    }

    /// Whether the controller acts at step `t` (it did at `t − 1` if
    /// `previous`): always when demonstrating, never in DAgger, and in
    /// training with probability p_LLM per step, episode or segment.
    fn who_acts(&mut self, mode: Rollout, t: usize, previous: bool) -> bool {
        if !self.cfg.algo.guided() || mode == Rollout::Dagger {
            return previous;
        }
        mode == Rollout::Demonstrate
            || match self.cfg.rlingua.mixing {
                Mixing::Step => self.rng.random::<f64>() < self.p_llm,
                Mixing::Episode if t == 0 => self.rng.random::<f64>() < self.p_llm,
                Mixing::Segment(k) if t % k == 0 => self.rng.random::<f64>() < self.p_llm,
                _ => previous,
            }
    }

    /// The step's action into `s.action`: the controller's if it is to act
    /// and can, else the actor's (on the controller's base when residual);
    /// in DAgger the controller also labels the state. True when the
    /// controller acted.
    fn act(
        &mut self,
        obs: &Observation,
        s: &mut Scratch,
        mut teacher: Option<&mut (dyn Teacher + '_)>,
        mode: Rollout,
        use_teacher: bool,
    ) -> bool {
        let mut from_teacher = false;
        if let (true, Some(teacher)) = (use_teacher, teacher.as_deref_mut()) {
            match teacher.act(obs, &mut s.action) {
                Ok(()) => {
                    from_teacher = true;
                    self.counters.controller_steps += 1;
                }
                Err(e) => self.controller_failed(&e),
            }
        }
        if self.cfg.algo.guided() && mode == Rollout::Train {
            self.p_llm *= self.cfg.rlingua.anneal;
        }
        if !from_teacher {
            s.base.fill(0.0);
            // When the controller was asked to act and failed, asking
            // again for a base would fail the same way (and count twice).
            let residual = self.cfg.rlingua.residual_on(self.cfg.algo);
            if let (true, false, Some(teacher)) = (residual, use_teacher, teacher.as_deref_mut()) {
                if let Err(e) = teacher.act(obs, &mut s.base) {
                    // No base this step: the actor's correction alone.
                    s.base.fill(0.0);
                    self.controller_failed(&e);
                }
            }
            self.actor_action(s);
        }
        if let (Rollout::Dagger, Some(teacher)) = (mode, teacher) {
            // The controller only labels the state; the actor plays.
            match teacher.act(obs, &mut s.label) {
                Ok(()) => {
                    for (l, a) in s.label32.iter_mut().zip(&s.label) {
                        *l = *a as f32;
                    }
                    self.labels.push(&s.x, &s.label32, 0.0, &s.x, false);
                }
                Err(e) => self.controller_failed(&e),
            }
        }
        from_teacher
    }

    /// File the transition `s.x → s.nx` under `s.action`: the
    /// controller's go to R_LLM (or are held until the episode's outcome
    /// with `imitate_successes`), the actor's to R_RL.
    fn store(&mut self, s: &mut Scratch, from_teacher: bool, reward: f64, terminated: bool) {
        for (d, a) in s.action32.iter_mut().zip(&s.action) {
            *d = *a as f32;
        }
        let reward = reward as f32;
        let hold = self.cfg.algo == Algo::RlinguaPlus && self.cfg.rlingua.imitate_successes;
        if from_teacher && hold {
            s.held.push(&s.x, &s.action32, reward, &s.nx, terminated);
        } else if from_teacher {
            self.llm.push(&s.x, &s.action32, reward, &s.nx, terminated);
        } else {
            self.rl.push(&s.x, &s.action32, reward, &s.nx, terminated);
        }
    }

    /// In training, once `learning_starts` steps are collected: the
    /// configured gradient steps.
    fn update<E: Env>(
        &mut self,
        env: &E,
        s: &mut Scratch,
        mut teacher: Option<&mut (dyn Teacher + '_)>,
        mode: Rollout,
    ) -> Result<(), RlError> {
        if mode == Rollout::Train && self.env_steps > self.cfg.learning_starts {
            for _ in 0..self.cfg.gradient_steps {
                self.train_step(env, s, teacher.as_deref_mut())?;
            }
        }
        Ok(())
    }

    /// The episode's end: held transitions go where its outcome says, the
    /// buffers close the episode, and the success is remembered.
    fn finish(&mut self, s: &mut Scratch, success: bool) {
        // Only whole controller episodes are held (the mixing is per
        // episode), so each buffer still gets an episode in order.
        s.held
            .release_into(if success { &mut self.llm } else { &mut self.rl });
        self.rl.end_episode();
        self.llm.end_episode();
        self.labels.end_episode();
        self.recent.push_back(success);
        if self.recent.len() > RECENT {
            self.recent.pop_front();
        }
    }

    /// Count a step where the controller gave no action, and keep why.
    fn controller_failed(&mut self, e: &TeacherError) {
        self.counters.controller_errors += 1;
        self.last_controller_error = Some(format!("step {}: {e}", self.env_steps));
    }

    /// The actor's action (uniform random before learning starts), with
    /// Gaussian exploration noise, into `s.action`; a residual policy adds
    /// `s.base` (zero otherwise).
    fn actor_action(&mut self, s: &mut Scratch) {
        if self.env_steps < self.cfg.learning_starts {
            for a in &mut s.action {
                *a = self.rng.random_range(-1.0..1.0);
            }
            return;
        }
        s.xn.clone_from(&s.x);
        if let Some(n) = &self.norm {
            n.apply(&mut s.xn);
        }
        self.agent.act(&s.xn, &mut s.action32);
        let sigma = f64::from(self.cfg.exploration_noise);
        for ((a, &p), &b) in s.action.iter_mut().zip(&s.action32).zip(&s.base) {
            *a = (b + f64::from(p) + sigma * gaussian(&mut self.rng)).clamp(-1.0, 1.0);
        }
    }

    /// A residual policy's base actions (the controller's) for every row
    /// of `batch`'s inputs, and with `next` of its next inputs (before
    /// normalisation). A row the controller fails on gets a zero base.
    /// The rows are the stored `f32` inputs, so at a threshold's very edge
    /// a controller's branch can differ from the one the episode took.
    fn fill_base(
        &self,
        teacher: Option<&mut (dyn Teacher + '_)>,
        batch: &mut Batch,
        row_obs: &mut Observation,
        next: bool,
    ) {
        let Some(teacher) = teacher.filter(|_| self.cfg.rlingua.residual_on(self.cfg.algo)) else {
            return;
        };
        let (od, ad, gd) = (
            self.agent.obs_dim(),
            self.agent.act_dim(),
            self.rl.goal_dim(),
        );
        let mut action = vec![0.0; ad];
        let mut base_of = |inputs: &[f32], out: &mut Vec<f32>| {
            out.clear();
            for x in inputs.chunks_exact(od) {
                observation_of(x, gd, row_obs);
                if teacher.act(row_obs, &mut action).is_err() {
                    action.fill(0.0);
                }
                out.extend(action.iter().map(|&a| a as f32));
            }
        };
        base_of(&batch.obs, &mut batch.base);
        if next {
            base_of(&batch.next_obs, &mut batch.next_base);
        }
    }

    fn train_step<E: Env>(
        &mut self,
        env: &E,
        s: &mut Scratch,
        mut teacher: Option<&mut (dyn Teacher + '_)>,
    ) -> Result<(), RlError> {
        let b = self.cfg.td3.batch_size;
        let plus = self.cfg.algo == Algo::RlinguaPlus;
        if !self.critic_batch(env.goals(), b, &mut s.batch) {
            return Ok(());
        }
        self.fill_base(teacher.as_deref_mut(), &mut s.batch, &mut s.row_obs, true);
        let actor_learns = self
            .cfg
            .rlingua
            .actor_learns_at(self.cfg.algo, self.env_steps);
        let imitate = actor_learns
            && self.cfg.algo.guided()
            && self.llm.len() + self.labels.len() + self.anchored_rows() > 0
            && self.cfg.rlingua.imitation > 0.0;
        if imitate {
            s.imitation.clear();
            let labelled = self.imitation_batch(b, &mut s.imitation);
            // The imitation term needs no next actions.
            self.fill_base(teacher, &mut s.imitation, &mut s.row_obs, false);
            // The actor's own rows are labelled by the controller: their
            // target is the base, i.e. no correction.
            let ad = self.agent.act_dim();
            let (act, base) = (&mut s.imitation.act, &s.imitation.base);
            if base.len() == act.len() {
                act[labelled * ad..].copy_from_slice(&base[labelled * ad..]);
            }
        }
        let r = &self.cfg.rlingua;
        let batch = &mut s.batch;
        if let Some(n) = &self.norm {
            n.apply(&mut batch.obs);
            n.apply(&mut batch.next_obs);
            if imitate {
                n.apply(&mut s.imitation.obs);
            }
        }
        let imitation = imitate.then_some(Imitation {
            batch: &s.imitation,
            weight: if plus {
                r.imitation_weight(self.p_llm)
            } else {
                r.imitation
            },
            q_filter: plus && r.q_filter_at(self.env_steps),
        });
        let stats = if actor_learns {
            self.agent.update(batch, imitation, &mut self.rng)
        } else {
            self.agent.critic_step(batch, &mut self.rng)
        };
        if !stats.critic_loss.is_finite() || stats.actor_loss.is_some_and(|l| !l.is_finite()) {
            return Err(RlError::Diverged(self.env_steps));
        }
        self.counters.updates += 1;
        let w = &mut self.window;
        w.updates += 1;
        w.critic_loss += f64::from(stats.critic_loss);
        w.mean_q += f64::from(stats.mean_q);
        if let Some(l) = stats.actor_loss {
            w.actor_updates += 1;
            w.actor_loss += f64::from(l);
        }
        if let Some(l) = stats.imitation_loss {
            w.imitation_updates += 1;
            w.imitation_loss += f64::from(l);
        }
        self.last = stats;
        Ok(())
    }

    /// A critic batch of `n` rows into `out`: from R_RL, and with
    /// RLingua-plus's `llm_for_critics` from R_LLM too in proportion to
    /// the buffers' sizes, relabelled by HER when it is on. False when
    /// there is nothing to sample yet.
    fn critic_batch(&mut self, goals: Option<&dyn GoalReward>, n: usize, out: &mut Batch) -> bool {
        let plus = self.cfg.algo == Algo::RlinguaPlus;
        let her = goals
            .filter(|_| self.cfg.her)
            .map(|g| (g, 1.0 - 1.0 / (1.0 + self.cfg.her_goals as f64)));
        let (n_rl, n_llm) = (self.rl.len(), self.llm.len());
        let from_llm = match (plus && self.cfg.rlingua.llm_for_critics, n_rl, n_llm) {
            (_, 0, 0) | (false, 0, _) => return false,
            (true, 0, _) => n,
            (true, _, _) => (n as f64 * n_llm as f64 / (n_rl + n_llm) as f64).round() as usize,
            (false, _, _) => 0,
        };
        out.clear();
        if n > from_llm {
            self.rl.sample_into(n - from_llm, &mut self.rng, her, out);
        }
        if from_llm > 0 {
            self.llm.sample_into(from_llm, &mut self.rng, her, out);
        }
        true
    }

    /// R_RL's rows the imitation term covers: all of them for an anchored
    /// residual policy ([`RlinguaConfig::residual_anchor`](crate::rl::config::RlinguaConfig::residual_anchor)), else none.
    fn anchored_rows(&self) -> usize {
        let r = &self.cfg.rlingua;
        if r.residual_on(self.cfg.algo) && r.residual_anchor {
            self.rl.len()
        } else {
            0
        }
    }

    /// An imitation batch of about `n` rows appended to `out`: the
    /// controller's own transitions (R_LLM), the DAgger labels and, for an
    /// anchored residual policy, R_RL's states last, in proportion to
    /// their sizes. No relabelling: the controller's action answers the
    /// real goal. Returns how many rows carry their own labels (the ones
    /// before R_RL's, whose actions the caller replaces).
    fn imitation_batch(&mut self, n: usize, out: &mut Batch) -> usize {
        let sizes = [self.llm.len(), self.labels.len(), self.anchored_rows()];
        let total = sizes.iter().sum::<usize>().max(1) as f64;
        let share = |k: usize| (n as f64 * sizes[k] as f64 / total).round() as usize;
        let (from_labels, from_rl) = (share(1), share(2));
        let from_llm = n.saturating_sub(from_labels + from_rl);
        if from_llm > 0 && sizes[0] > 0 {
            self.llm.sample_into(from_llm, &mut self.rng, None, out);
        }
        if from_labels > 0 {
            self.labels
                .sample_into(from_labels, &mut self.rng, None, out);
        }
        let labelled = out.n;
        if from_rl > 0 {
            self.rl.sample_into(from_rl, &mut self.rng, None, out);
        }
        labelled
    }

    fn eval_point<E: Env>(
        &mut self,
        env: &mut E,
        teacher: Option<&mut (dyn Teacher + '_)>,
    ) -> EvalPoint {
        let e = self.evaluate(env, self.cfg.eval_episodes, teacher);
        let w = std::mem::take(&mut self.window);
        let mean = |sum: f64, n: u64| if n == 0 { f64::NAN } else { sum / n as f64 };
        EvalPoint {
            step: self.env_steps,
            success: e.success,
            mean_return: e.mean_return,
            mean_length: e.mean_length,
            train_success: self.recent_success(),
            p_llm: self.p_llm,
            critic_loss: mean(w.critic_loss, w.updates),
            actor_loss: mean(w.actor_loss, w.actor_updates),
            imitation_loss: mean(w.imitation_loss, w.imitation_updates),
            mean_q: mean(w.mean_q, w.updates),
            rl_transitions: self.rl.len(),
            llm_transitions: self.llm.len(),
            counters: self.counters,
        }
    }

    /// The deterministic policy on `episodes` fixed evaluation episodes:
    /// the actor, or for a residual policy the controller (`teacher`) plus
    /// the actor. Touches nothing the training uses.
    pub fn evaluate<E: Env>(
        &mut self,
        env: &mut E,
        episodes: usize,
        teacher: Option<&mut (dyn Teacher + '_)>,
    ) -> EvalResult {
        self.evaluate_from(env, episodes, EVAL_SEED_BASE, teacher)
    }

    /// [`evaluate`](Self::evaluate) on the episodes seeded `first_seed`,
    /// `first_seed + 1`, … instead of the fixed evaluation seeds.
    pub fn evaluate_from<E: Env>(
        &mut self,
        env: &mut E,
        episodes: usize,
        first_seed: u64,
        mut teacher: Option<&mut (dyn Teacher + '_)>,
    ) -> EvalResult {
        let mut s = std::mem::take(&mut self.scratch);
        s.action.resize(env.action_dim(), 0.0);
        s.action32.resize(env.action_dim(), 0.0);
        let residual = self.cfg.rlingua.residual_on(self.cfg.algo);
        let agent = &mut self.agent;
        let norm = &self.norm;
        let mut policy = |obs: &Observation, action: &mut [f64]| -> Result<(), TeacherError> {
            action.fill(0.0);
            if residual {
                let teacher = teacher.as_deref_mut().ok_or_else(|| {
                    TeacherError::Other("a residual policy needs its controller".into())
                })?;
                teacher.act(obs, action)?;
            }
            input_of(obs, &mut s.x);
            if let Some(n) = norm {
                n.apply(&mut s.x);
            }
            agent.act(&s.x, &mut s.action32);
            for (a, &p) in action.iter_mut().zip(&s.action32) {
                *a = (*a + f64::from(p)).clamp(-1.0, 1.0);
            }
            Ok(())
        };
        let result = evaluate_from_seed(env, episodes, first_seed, &mut policy);
        self.scratch = s;
        result
    }
}

/// Run `policy` on the fixed evaluation episodes. A policy failure ends
/// its episode unsolved.
pub fn evaluate_with<E: Env>(env: &mut E, episodes: usize, policy: &mut dyn Teacher) -> EvalResult {
    evaluate_from_seed(env, episodes, EVAL_SEED_BASE, policy)
}

/// [`evaluate_with`] on the episodes seeded `first_seed`, `first_seed + 1`,
/// … (wrapping past `u64::MAX`).
pub fn evaluate_from_seed<E: Env>(
    env: &mut E,
    episodes: usize,
    first_seed: u64,
    policy: &mut dyn Teacher,
) -> EvalResult {
    let (mut successes, mut ret, mut len) = (0usize, 0.0, 0usize);
    let mut action = vec![0.0; env.action_dim()];
    for k in 0..episodes {
        let mut obs = env.reset(first_seed.wrapping_add(k as u64));
        loop {
            if policy.act(&obs, &mut action).is_err() {
                break;
            }
            let Ok(step) = env.step(&action) else { break };
            ret += step.reward;
            len += 1;
            if step.terminated || step.truncated {
                successes += usize::from(step.success);
                break;
            }
            obs = step.obs;
        }
    }
    let n = episodes.max(1) as f64;
    EvalResult {
        success: successes as f64 / n,
        mean_return: ret / n,
        mean_length: len as f64 / n,
    }
}
