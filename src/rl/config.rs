//! What a training run is: the algorithm, its switches and its schedule.

use serde::{Deserialize, Serialize};

use super::td3::Td3Config;

/// The learning algorithm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Algo {
    /// TD3 alone.
    Td3,
    /// RLingua exactly as the paper: the controller acts per step with a
    /// decaying probability, two buffers, critics on R_RL, actor loss −Q
    /// plus λ_IM times the squared error to the controller's actions.
    Rlingua,
    /// RLingua with this project's changes, each switchable
    /// ([`RlinguaConfig`]).
    RlinguaPlus,
}

impl Algo {
    /// The name used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Algo::Td3 => "td3",
            Algo::Rlingua => "rlingua",
            Algo::RlinguaPlus => "rlingua-plus",
        }
    }

    /// Whether the algorithm uses a controller.
    pub fn guided(self) -> bool {
        self != Algo::Td3
    }
}

/// When the behaviour policy picks between controller and actor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mixing {
    /// Every step (the paper).
    Step,
    /// Once per episode, so the controller's demonstrations are whole.
    Episode,
    /// Every this many steps.
    Segment(usize),
}

/// RLingua's parameters and this project's extensions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RlinguaConfig {
    /// Initial probability of taking the controller's action.
    pub p_llm: f64,
    /// `p_llm` is multiplied by this after every environment step.
    pub anneal: f64,
    /// λ_IM, the weight of the imitation term.
    pub imitation: f32,
    /// When the controller is chosen.
    pub mixing: Mixing,
    /// Train the critics on R_LLM as well as R_RL (sampled in proportion
    /// to their sizes).
    pub llm_for_critics: bool,
    /// Divide the −Q term by the batch's mean |Q| (TD3+BC's normalisation).
    pub normalize_q: bool,
    /// Imitate only where the critic rates the controller's action above
    /// the actor's (Nair et al. 2018's Q-filter).
    pub q_filter: bool,
    /// Behaviour-cloning warm start: controller episodes rolled out before
    /// learning (counted as environment steps), 0 for none.
    pub warm_start_episodes: usize,
    /// Actor updates on those rollouts.
    pub warm_start_updates: usize,
    /// DAgger rounds after the warm start's cloning (Ross et al. 2011):
    /// the clone plays, the controller labels the states it visits, the
    /// clone is trained again on all labels. A clone trained only on the
    /// controller's own states drifts off them and does worse than the
    /// controller; labels on the states it drifts to correct that. A lingo
    /// controller can label any state: the checker admits no state kept
    /// between calls, so its action is a function of the observation.
    #[serde(default)]
    pub dagger_rounds: usize,
    /// Then critic-only updates, before the actor follows Q.
    pub warm_start_critic_updates: usize,
    /// Clip the critics' targets to the returns the env's rewards allow.
    #[serde(default)]
    pub clip_q: bool,
    /// Scale λ_IM with p_LLM (λ_IM · p_LLM / p_LLM at the start), so the
    /// controller's pull fades as its share of the behaviour does.
    #[serde(default)]
    pub imitation_decay: bool,
    /// Turn the Q-filter on at this environment step (with `q_filter`;
    /// 0: from the start), once the critics have something to say.
    #[serde(default)]
    pub q_filter_from: u64,
    /// Imitate only the controller's episodes that reach the goal (with
    /// [`Mixing::Episode`]); the ones that fail go to R_RL, where they
    /// still train the critics. An imperfect controller's failures are
    /// systematic (on Push: circling between two branches, or pushing the
    /// cube off the table), and imitating them teaches them.
    #[serde(default)]
    pub imitate_successes: bool,
    /// Residual policy learning (Silver et al. 2018; Johannink et al.
    /// 2019): the policy is the controller's action plus the actor's
    /// correction, clipped to [−1, 1]. The actor's output layer starts at
    /// zero, so the policy starts as the controller and the actor learns
    /// only what to change; the warm start's cloning and DAgger rounds are
    /// skipped (there is nothing to clone). The imitation term becomes
    /// ‖controller + actor − a_LLM‖², a pull toward no correction on the
    /// controller's states. The policy needs the controller at every
    /// step, in evaluation too.
    #[serde(default)]
    pub residual: bool,
    /// A residual policy's correction is bounded to ±this in every action
    /// component (the actor's tanh output is scaled by it). A small bound
    /// keeps the policy near the controller while the critics are still
    /// wrong about which corrections help (Yuan et al. 2024, "Policy
    /// Decorator", bound their residuals the same way); 1 leaves only the
    /// action clip.
    #[serde(default = "unit_scale")]
    pub residual_scale: f32,
    /// A residual policy's imitation term also covers the actor's own
    /// states (R_RL), labelled by the controller: there the pull is toward
    /// no correction, ‖actor‖². Without it the pull holds only on the
    /// controller's states, and off them a correction the critics barely
    /// grade drifts freely. On push_button (seed 2, 10k steps) such a
    /// drift held the gripper's pitch 0.015 rad off, the controller's
    /// alignment check never passed, and 2 of 10 evaluation episodes
    /// stalled above the button; the anchored run (same seed) solves them
    /// all. The labels cost one controller call per imitation row.
    #[serde(default)]
    pub residual_anchor: bool,
    /// The actor is not updated before this environment step; until then
    /// only the critics learn, from the behaviour policy's own noisy
    /// actions (Silver et al. 2018's burn-in). The warm start's critic
    /// updates see only the controller's exact actions, so they say little
    /// about how Q changes with the action, which is all the actor's −Q
    /// gradient uses. 0: from the start.
    #[serde(default)]
    pub actor_from: u64,
}

impl RlinguaConfig {
    /// The paper's panda_gym values.
    pub fn paper() -> Self {
        RlinguaConfig {
            p_llm: 0.25,
            anneal: 0.99995,
            imitation: 1.0,
            mixing: Mixing::Step,
            llm_for_critics: false,
            normalize_q: false,
            q_filter: false,
            warm_start_episodes: 0,
            warm_start_updates: 0,
            dagger_rounds: 0,
            warm_start_critic_updates: 0,
            clip_q: false,
            imitation_decay: false,
            q_filter_from: 0,
            imitate_successes: false,
            residual: false,
            residual_scale: 1.0,
            residual_anchor: false,
            actor_from: 0,
        }
    }

    /// λ_IM when p_LLM has decayed to `p_llm`: constant, or with
    /// `imitation_decay` scaled by p_LLM's share of its start.
    pub fn imitation_weight(&self, p_llm: f64) -> f32 {
        if self.imitation_decay && self.p_llm > 0.0 {
            self.imitation * (p_llm / self.p_llm) as f32
        } else {
            self.imitation
        }
    }

    /// Whether the policy is residual on the controller (RLingua-plus
    /// only).
    pub fn residual_on(&self, algo: Algo) -> bool {
        algo == Algo::RlinguaPlus && self.residual
    }

    /// Whether the actor is updated at environment step `step`
    /// (RLingua-plus's burn-in holds it back until `actor_from`).
    pub fn actor_learns_at(&self, algo: Algo, step: u64) -> bool {
        algo != Algo::RlinguaPlus || step >= self.actor_from
    }

    /// Whether the Q-filter applies at environment step `step`.
    pub fn q_filter_at(&self, step: u64) -> bool {
        self.q_filter && step >= self.q_filter_from
    }

    /// RLingua-plus: the extensions that helped on PandaPush and
    /// PandaPickAndPlace (BENCHMARKS.md has the ablations).
    ///
    /// - A strong imitation term (λ_IM 10 against a −Q term normalised to
    ///   about 1): near the cloned policy the imitation gradient is small,
    ///   so with λ_IM 1 the untrained critic's gradients pulled the actor
    ///   off its demonstrations and success halved within 5k steps.
    /// - A long warm start (200 controller episodes, 20,000 cloning
    ///   updates): with 50 episodes and 5,000 updates the cloned actor
    ///   reached about half the controller's success, with these nearly
    ///   all of it on Push.
    /// - Two DAgger rounds after the cloning (50 episodes each, played by
    ///   the clone and labelled by the controller), then 10,000
    ///   critic-only updates, before the actor follows −Q. A fresh critic
    ///   rates every action near 0, above any return the sparse rewards
    ///   allow, so its gradient led the clone off its demonstrations (on
    ///   PickAndPlace success fell from 0.43 to 0.28 within 5k steps);
    ///   and a critic that has seen only the controller's actions says
    ///   little about the actor's. With both, every seed of PickAndPlace
    ///   is at or above the controller from 20k steps on.
    /// - No Q-filter by default: filtering by an untrained critic drops
    ///   about half the imitation rows at random early on, which cost
    ///   0.2 of success by 10k steps.
    pub fn plus() -> Self {
        RlinguaConfig {
            imitation: 10.0,
            mixing: Mixing::Episode,
            llm_for_critics: true,
            normalize_q: true,
            q_filter: false,
            warm_start_episodes: 200,
            warm_start_updates: 20_000,
            dagger_rounds: 2,
            warm_start_critic_updates: 10_000,
            ..Self::paper()
        }
    }
}

fn one() -> usize {
    1
}

/// A whole training run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainConfig {
    /// The algorithm.
    pub algo: Algo,
    /// TD3's hyperparameters.
    pub td3: Td3Config,
    /// RLingua's (ignored by TD3).
    pub rlingua: RlinguaConfig,
    /// Environment steps to train for.
    pub steps: u64,
    /// Seed of everything random in the run.
    pub seed: u64,
    /// Steps of uniformly random actions before learning starts.
    pub learning_starts: u64,
    /// Gradient updates per environment step after that
    /// (stable-baselines3's `gradient_steps`; its default is 1).
    #[serde(default = "one")]
    pub gradient_steps: usize,
    /// Standard deviation of the Gaussian exploration noise.
    pub exploration_noise: f32,
    /// Replay buffer capacity (each buffer).
    pub buffer_size: usize,
    /// Hindsight relabelling, "future" strategy.
    pub her: bool,
    /// Relabelled goals per real one (4: 80% of a batch relabelled).
    pub her_goals: usize,
    /// Normalise network inputs with running statistics.
    pub normalize_obs: bool,
    /// Evaluate every this many steps (and at the start).
    pub eval_every: u64,
    /// Deterministic episodes per evaluation.
    pub eval_episodes: usize,
    /// Checkpoint every this many steps (and at the end); 0 for only at
    /// the end.
    pub checkpoint_every: u64,
}

impl TrainConfig {
    /// Defaults for `algo`: stable-baselines3's TD3 values but for the
    /// discount; the paper's panda_gym values for RLingua (γ 0.975, p_LLM
    /// 0.25, λ 0.99995, λ_IM 1); RLingua-plus adds HER and the extensions.
    ///
    /// TD3 discounts by RLingua's 0.975 rather than stable-baselines3's
    /// 0.99: the paper compares the two at the same γ, and with a sparse
    /// reward of −1 per step γ sets the Q scale (−40 against −100 at
    /// worst), so a baseline at another γ differs in more than the
    /// controller.
    pub fn for_algo(algo: Algo) -> Self {
        let mut cfg = TrainConfig {
            algo,
            td3: Td3Config::default(),
            rlingua: RlinguaConfig::paper(),
            steps: 100_000,
            seed: 0,
            learning_starts: 100,
            gradient_steps: 1,
            exploration_noise: 0.1,
            buffer_size: 1_000_000,
            her: false,
            her_goals: 4,
            normalize_obs: false,
            eval_every: 5_000,
            eval_episodes: 50,
            checkpoint_every: 10_000,
        };
        cfg.td3.gamma = 0.975;
        match algo {
            Algo::Td3 | Algo::Rlingua => {}
            Algo::RlinguaPlus => {
                cfg.rlingua = RlinguaConfig::plus();
                cfg.her = true;
            }
        }
        cfg
    }

    /// Defaults for `algo` on the env named `env`: [`Self::for_algo`]
    /// with the env's row of [`ENV_DEFAULTS`] on top.
    ///
    /// ```
    /// use lingo::rl::config::{Algo, TrainConfig};
    /// let slide = TrainConfig::for_env(Algo::RlinguaPlus, "PandaSlide").unwrap();
    /// assert_eq!(slide.rlingua.dagger_rounds, 0);
    /// let push = TrainConfig::for_env(Algo::RlinguaPlus, "PandaPush").unwrap();
    /// assert_eq!(push.rlingua.dagger_rounds, 2);
    /// ```
    ///
    /// The RLBench-style tasks take RLingua's RLBench values for every
    /// algorithm ([`RLBENCH_DEFAULTS`]), and RLingua-plus is a bounded
    /// residual policy there ([`RLBENCH_PLUS_DEFAULTS`]):
    ///
    /// ```
    /// use lingo::rl::config::{Algo, TrainConfig};
    /// let td3 = TrainConfig::for_env(Algo::Td3, "open_drawer").unwrap();
    /// assert_eq!(td3.td3.gamma, 0.96);
    /// let plus = TrainConfig::for_env(Algo::RlinguaPlus, "open_drawer").unwrap();
    /// assert!(plus.rlingua.residual_on(Algo::RlinguaPlus));
    /// assert_eq!(plus.rlingua.residual_scale, 0.1);
    /// assert!(plus.rlingua.residual_anchor);
    /// ```
    pub fn for_env(algo: Algo, env: &str) -> Result<Self, ConfigError> {
        let mut cfg = Self::for_algo(algo);
        if crate::envs::rlbench::Task::parse(env).is_some() {
            cfg = cfg.with_toml(RLBENCH_DEFAULTS)?;
            if algo == Algo::RlinguaPlus {
                cfg = cfg.with_toml(RLBENCH_PLUS_DEFAULTS)?;
            }
        }
        match ENV_DEFAULTS.iter().find(|(name, _)| *name == env) {
            Some((_, toml)) => cfg.with_toml(toml),
            None => Ok(cfg),
        }
    }

    /// These settings with the fields a TOML document sets replaced (any
    /// subset, tables merged: `rlingua.dagger_rounds = 0` keeps the other
    /// RLingua fields), then validated.
    ///
    /// ```
    /// use lingo::rl::config::{Algo, TrainConfig};
    /// let cfg = TrainConfig::for_algo(Algo::Td3).with_toml("steps = 500\n[td3]\ngamma = 0.9").unwrap();
    /// assert_eq!((cfg.steps, cfg.td3.gamma), (500, 0.9));
    /// assert!(TrainConfig::for_algo(Algo::Td3).with_toml("stepz = 5").is_err());
    /// ```
    pub fn with_toml(&self, text: &str) -> Result<Self, ConfigError> {
        // Every key must name a setting: a misspelt one would otherwise be
        // dropped without a word.
        fn merge(into: &mut toml::Table, over: toml::Table, at: &str) -> Result<(), ConfigError> {
            for (k, v) in over {
                let path = if at.is_empty() {
                    k.clone()
                } else {
                    format!("{at}.{k}")
                };
                match (into.get_mut(&k), v) {
                    (None, _) => return Err(ConfigError::UnknownSetting(path)),
                    (Some(toml::Value::Table(a)), toml::Value::Table(b)) => merge(a, b, &path)?,
                    (Some(slot), v) => *slot = v,
                }
            }
            Ok(())
        }
        let over: toml::Table = toml::from_str(text)?;
        let mut table = toml::Table::try_from(self)?;
        merge(&mut table, over, "")?;
        let cfg: Self = table.try_into()?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// Check the values make a run.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let r = &self.rlingua;
        let range = |bad: bool, setting, rule| (bad, ConfigError::OutOfRange { setting, rule });
        let conflict = |bad: bool, why| (bad, ConfigError::Conflict(why));
        let problems = [
            range(self.td3.batch_size == 0, "batch size", "positive"),
            range(
                self.td3.hidden.contains(&0),
                "every hidden layer",
                "at least one unit",
            ),
            range(self.td3.policy_delay == 0, "policy delay", "at least 1"),
            range(!(0.0..=1.0).contains(&self.td3.gamma), "gamma", "in [0, 1]"),
            range(!(0.0..=1.0).contains(&self.td3.tau), "tau", "in [0, 1]"),
            range(!(0.0..=1.0).contains(&r.p_llm), "p_llm", "in [0, 1]"),
            range(
                !(0.0..=1.0).contains(&r.anneal),
                "the anneal factor",
                "in [0, 1]",
            ),
            range(
                !r.imitation.is_finite() || r.imitation < 0.0,
                "the imitation weight",
                "finite and ≥ 0",
            ),
            range(
                matches!(r.mixing, Mixing::Segment(0)),
                "a segment",
                "at least one step",
            ),
            conflict(
                r.imitate_successes && r.mixing != Mixing::Episode,
                "imitating successes only needs the controller chosen per episode (--mix episode)",
            ),
            conflict(
                r.residual && self.algo != Algo::RlinguaPlus,
                "a residual policy (--residual) is an rlingua-plus switch",
            ),
            range(
                !(r.residual_scale > 0.0 && r.residual_scale <= 1.0),
                "the residual scale",
                "in (0, 1]",
            ),
            conflict(
                r.residual_scale != 1.0 && !r.residual,
                "a residual scale needs a residual policy (--residual true)",
            ),
            conflict(
                r.residual_anchor && !r.residual,
                "anchoring a residual needs a residual policy (--residual true)",
            ),
            range(self.eval_every == 0, "eval-every", "positive"),
            range(self.gradient_steps == 0, "gradient steps", "at least 1"),
            range(self.buffer_size == 0, "the buffer size", "positive"),
            range(
                !self.exploration_noise.is_finite() || self.exploration_noise < 0.0,
                "exploration noise",
                "finite and ≥ 0",
            ),
        ];
        match problems.into_iter().find(|(bad, _)| *bad) {
            Some((_, e)) => Err(e),
            None => Ok(()),
        }
    }
}

/// Library policy per env, as TOML over [`TrainConfig::for_algo`]: each
/// row says why.
pub const ENV_DEFAULTS: &[(&str, &str)] = &[
    // On Slide the warm start's DAgger rounds cost most of the clone's
    // success (0.00-0.03 at 10k-15k steps against 0.43-0.60 without them,
    // BENCHMARKS.md), so they are off there unless asked for.
    ("PandaSlide", "[rlingua]\ndagger_rounds = 0"),
];

/// RLingua's values for its RLBench tasks (γ 0.96, p_LLM 0.25, anneal
/// 0.999999 per step, λ_IM 1), over what [`TrainConfig::for_algo`] sets:
/// γ for TD3 as for RLingua, as the paper compares them; p_LLM and λ_IM
/// are the panda_gym values already (RLingua-plus keeps its own λ_IM).
/// No hindsight relabelling: RLBench's tasks have no goals to relabel.
pub const RLBENCH_DEFAULTS: &str = "her = false\n[td3]\ngamma = 0.96\n[rlingua]\nanneal = 0.999999";

/// RLingua-plus on the RLBench-style tasks: a residual policy on the
/// controller, its correction bounded to ±0.1 of the action range (5 mm
/// and 0.02 rad a step), the actor held back until step 2,000, and the
/// correction anchored at zero on the actor's own states
/// ([`RlinguaConfig::residual_anchor`]).
///
/// Why, measured at 10k steps, 3 seeds each (BENCHMARKS.md, "RLBench-style
/// tasks: TD3, RLingua and RLingua-plus"): the behaviour-cloning warm start
/// of the panda_gym tasks starts at 0.07–0.73 where the controller solves
/// 1.00 (a 64-unit clone of nested phases loses their edges), while a
/// residual policy starts as the controller. With sparse 0/1 rewards the
/// critics rate few alternatives in 10k steps, and a correction of ±0.3
/// (1.5 cm a step) followed their noise: slide_block_to_target fell to
/// 0.2 in one seed and meat_off_grill to 0.7; ±0.1 held both at 0.9–1.0
/// but let push_button fall to 0.8 in one seed of three: off the
/// controller's states nothing held the correction, and it drifted where
/// the critics barely grade it. With the anchor, all 15 runs (5 tasks, 3
/// seeds) stay at 1.0 at every evaluation.
pub const RLBENCH_PLUS_DEFAULTS: &str =
    "[rlingua]\nresidual = true\nresidual_scale = 0.1\nactor_from = 2000\nresidual_anchor = true";

/// Why a training configuration cannot make a run.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// A value is out of its range.
    #[error("{setting} must be {rule}")]
    OutOfRange {
        /// The setting.
        setting: &'static str,
        /// Its range, in words.
        rule: &'static str,
    },
    /// Two settings contradict each other.
    #[error("{0}")]
    Conflict(&'static str),
    /// A TOML overlay names no setting.
    #[error("no setting `{0}`")]
    UnknownSetting(String),
    /// A TOML overlay did not parse or set a wrong type.
    #[error("{0}")]
    Toml(#[from] toml::de::Error),
    /// The configuration did not serialise (a bug: it is plain data).
    #[error("{0}")]
    Serialize(#[from] toml::ser::Error),
}

fn unit_scale() -> f32 {
    1.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_imitation_weight_fades_with_p_llm_only_when_asked() {
        let mut r = RlinguaConfig::plus();
        assert_eq!(r.imitation_weight(0.025), 10.0);
        r.imitation_decay = true;
        assert!((r.imitation_weight(0.25) - 10.0).abs() < 1e-6);
        assert!((r.imitation_weight(0.025) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn the_q_filter_starts_at_its_step() {
        let mut r = RlinguaConfig::plus();
        assert!(!r.q_filter_at(50_000));
        r.q_filter = true;
        assert!(r.q_filter_at(0));
        r.q_filter_from = 10_000;
        assert!(!r.q_filter_at(9_999) && r.q_filter_at(10_000));
    }

    #[test]
    fn a_residual_scale_and_anchor_need_a_residual_policy() {
        let scaled = |r: &mut RlinguaConfig| r.residual_scale = 0.3;
        let anchored = |r: &mut RlinguaConfig| r.residual_anchor = true;
        for set in [scaled as fn(&mut RlinguaConfig), anchored] {
            let mut cfg = TrainConfig::for_algo(Algo::RlinguaPlus);
            set(&mut cfg.rlingua);
            let err = cfg.validate().unwrap_err().to_string();
            assert!(err.contains("--residual"), "{err}");
            cfg.rlingua.residual = true;
            assert!(cfg.validate().is_ok());
        }
        let mut cfg = TrainConfig::for_algo(Algo::RlinguaPlus);
        cfg.rlingua.residual = true;
        cfg.rlingua.residual_scale = 0.0;
        assert!(cfg.validate().unwrap_err().to_string().contains("(0, 1]"));
    }

    #[test]
    fn the_burn_in_holds_only_rlingua_plus_actors_back() {
        let mut r = RlinguaConfig::plus();
        assert!(r.actor_learns_at(Algo::RlinguaPlus, 0));
        r.actor_from = 20_000;
        assert!(!r.actor_learns_at(Algo::RlinguaPlus, 19_999));
        assert!(r.actor_learns_at(Algo::RlinguaPlus, 20_000));
        assert!(r.actor_learns_at(Algo::Rlingua, 0));
    }

    #[test]
    fn td3_discounts_as_rlingua_does_on_every_env() {
        for env in ["PandaPickAndPlace", "PandaPush", "open_drawer"] {
            let gammas: Vec<f32> = [Algo::Td3, Algo::Rlingua, Algo::RlinguaPlus]
                .iter()
                .map(|&a| TrainConfig::for_env(a, env).unwrap().td3.gamma)
                .collect();
            assert!(gammas.iter().all(|&g| g == gammas[0]), "{env}: {gammas:?}");
        }
    }
}
