//! RLingua-plus's warm start, before the first evaluation: demonstrations,
//! behaviour cloning, DAgger rounds, then the critics alone.

use super::{Rollout, Trainer};
use crate::rl::config::Algo;
use crate::rl::env::Env;
use crate::rl::teacher::Teacher;
use crate::rl::RlError;

impl Trainer {
    /// Run the warm start the configuration asks for (nothing unless
    /// RLingua-plus with warm-start episodes).
    ///
    /// 1. The controller plays `warm_start_episodes` episodes into R_LLM.
    /// 2. The actor is cloned on them (`warm_start_updates` updates).
    /// 3. Each of `dagger_rounds` rounds: the clone plays a quarter as many
    ///    episodes into R_RL, the controller labels every state it visits,
    ///    and the actor is cloned again, a quarter as many updates, on the
    ///    demonstrations and all labels so far.
    /// 4. The critics alone (`warm_start_critic_updates`), so the actor's
    ///    first −Q gradients come from a critic that has seen returns.
    pub(super) fn warm_start<'t, E: Env>(
        &mut self,
        env: &mut E,
        mut teacher: Option<&mut (dyn Teacher + 't)>,
    ) -> Result<(), RlError> {
        let r = self.cfg.rlingua.clone();
        if self.cfg.algo != Algo::RlinguaPlus || r.warm_start_episodes == 0 {
            return Ok(());
        }
        for _ in 0..r.warm_start_episodes {
            self.episode(env, teacher.as_deref_mut(), None, Rollout::Demonstrate)?;
        }
        if self.llm.is_empty() {
            return Ok(());
        }
        // A residual policy starts as the controller: nothing to clone.
        if !r.residual_on(self.cfg.algo) {
            self.clone_actor(r.warm_start_updates)?;
            for _ in 0..r.dagger_rounds {
                for _ in 0..r.warm_start_episodes.div_ceil(4) {
                    self.episode(env, teacher.as_deref_mut(), None, Rollout::Dagger)?;
                }
                self.clone_actor(r.warm_start_updates.div_ceil(4))?;
            }
        }
        self.train_critics_alone(env, teacher, r.warm_start_critic_updates)
    }

    /// `updates` behaviour-cloning steps on the imitation data.
    fn clone_actor(&mut self, updates: usize) -> Result<(), RlError> {
        let b = self.cfg.td3.batch_size;
        let mut im = std::mem::take(&mut self.scratch.imitation);
        let mut result = Ok(());
        for _ in 0..updates {
            im.clear();
            self.imitation_batch(b, &mut im);
            if let Some(n) = &self.norm {
                n.apply(&mut im.obs);
            }
            if !self.agent.clone_step(&im).is_finite() {
                result = Err(RlError::Diverged(self.env_steps));
                break;
            }
        }
        self.scratch.imitation = im;
        result
    }

    /// `updates` critic-only steps on the critics' usual batches.
    fn train_critics_alone<E: Env>(
        &mut self,
        env: &E,
        mut teacher: Option<&mut (dyn Teacher + '_)>,
        updates: usize,
    ) -> Result<(), RlError> {
        let b = self.cfg.td3.batch_size;
        let mut batch = std::mem::take(&mut self.scratch.batch);
        let mut row_obs = std::mem::take(&mut self.scratch.row_obs);
        let mut result = Ok(());
        for _ in 0..updates {
            if !self.critic_batch(env.goals(), b, &mut batch) {
                break;
            }
            self.fill_base(teacher.as_deref_mut(), &mut batch, &mut row_obs, true);
            if let Some(n) = &self.norm {
                n.apply(&mut batch.obs);
                n.apply(&mut batch.next_obs);
            }
            let stats = self.agent.critic_step(&batch, &mut self.rng);
            if !stats.critic_loss.is_finite() {
                result = Err(RlError::Diverged(self.env_steps));
                break;
            }
        }
        self.scratch.batch = batch;
        self.scratch.row_obs = row_obs;
        result
    }
}
