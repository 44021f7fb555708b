//! What `lingo train`, `eval` and `experiment` train on: a panda_gym task
//! or an RLBench-style one, with the controller teacher and shield of
//! each, behind one [`Env`].

use std::path::Path;

use anyhow::{bail, Result};

use lingo::envs::panda::env::{ControlMode, PandaEnv, RewardType};
use lingo::envs::panda::task::Task as PandaTask;
use lingo::envs::rlbench::Task as RlbenchTask;
use lingo::rl::env::{Env, EnvError, Observation, Step};
use lingo::rl::replay::GoalReward;
use lingo::rl::rlbench::LearningEnv;
use lingo::rl::shield::Shield;
use lingo::rl::teacher::Teacher;
use lingo::runtime::Controller;

/// A task `lingo train` knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrainTask {
    /// One of panda_gym's five.
    Panda(PandaTask),
    /// One of RLingua's RLBench tasks.
    Rlbench(RlbenchTask),
}

impl TrainTask {
    /// The task of an env name (`PandaPush`, `open_drawer`).
    pub fn parse(env: &str) -> Result<Self> {
        if let Some(t) = PandaTask::parse(env) {
            return Ok(TrainTask::Panda(t));
        }
        if let Some(t) = RlbenchTask::parse(env) {
            return Ok(TrainTask::Rlbench(t));
        }
        bail!(
            "unknown env `{env}`; choose PandaReach, PandaPush, PandaSlide, PandaPickAndPlace, PandaStack or an RLBench-style task (`lingo run --list-envs`)"
        )
    }

    /// The env's name, as `--env` takes it and the checkpoint records it.
    pub fn name(self) -> &'static str {
        match self {
            TrainTask::Panda(t) => t.env_name(),
            TrainTask::Rlbench(t) => t.name(),
        }
    }

    /// The env, with panda_gym's sparse or dense reward (RLBench's is
    /// sparse only).
    pub fn make(self, dense: bool) -> Result<TrainEnv> {
        Ok(match self {
            TrainTask::Panda(t) => {
                let reward = if dense {
                    RewardType::Dense
                } else {
                    RewardType::Sparse
                };
                TrainEnv::Panda(PandaEnv::new(t, reward, ControlMode::EndEffector))
            }
            TrainTask::Rlbench(_) if dense => {
                bail!("--dense is panda_gym's reward; the RLBench-style tasks have RLBench's sparse one")
            }
            TrainTask::Rlbench(t) => TrainEnv::Rlbench(LearningEnv::new(t)),
        })
    }

    fn schema(self) -> lingo::lang::schema::Schema {
        let name = match self {
            TrainTask::Panda(t) => t.schema_name(),
            TrainTask::Rlbench(t) => t.schema_name(),
        };
        lingo::envs::schema(name).expect("bundled")
    }

    /// Check and compile a controller for the task as its teacher;
    /// diagnostics go to stderr.
    pub fn teacher(self, path: &Path) -> Result<Box<dyn Teacher>> {
        let schema = self.schema();
        let checked = super::checked_program(path, &schema)?;
        let c = Controller::from_program(checked.program, &schema)?;
        Ok(match self {
            TrainTask::Panda(t) => Box::new(lingo::rl::panda::teacher(t, c)?),
            TrainTask::Rlbench(t) => Box::new(lingo::rl::rlbench::teacher(t, c)?),
        })
    }

    /// Check and compile an exploration shield for the task.
    pub fn shield(self, path: &Path) -> Result<Box<dyn Shield>> {
        let schema = self
            .schema()
            .shield()
            .expect("the controller schemas have vector actions");
        let checked = super::checked_program(path, &schema)?;
        let program = Controller::from_program(checked.program, &schema)?;
        Ok(match self {
            TrainTask::Panda(t) => Box::new(lingo::rl::panda::shield(t, program)?),
            TrainTask::Rlbench(t) => Box::new(lingo::rl::rlbench::shield(t, program)?),
        })
    }
}

/// The env of a [`TrainTask`].
pub enum TrainEnv {
    /// A panda_gym task.
    Panda(PandaEnv),
    /// An RLBench-style task.
    Rlbench(LearningEnv),
}

/// Forward a method to whichever env this is.
macro_rules! either {
    ($self:ident, $e:ident => $body:expr) => {
        match $self {
            TrainEnv::Panda($e) => $body,
            TrainEnv::Rlbench($e) => $body,
        }
    };
}

impl Env for TrainEnv {
    fn action_dim(&self) -> usize {
        either!(self, e => Env::action_dim(e))
    }

    fn observation_dim(&self) -> usize {
        either!(self, e => Env::observation_dim(e))
    }

    fn goal_dim(&self) -> usize {
        either!(self, e => Env::goal_dim(e))
    }

    fn reset(&mut self, seed: u64) -> Observation {
        either!(self, e => Env::reset(e, seed))
    }

    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        either!(self, e => Env::step(e, action))
    }

    fn name(&self) -> String {
        either!(self, e => Env::name(e))
    }

    fn reward_range(&self) -> (f64, f64) {
        either!(self, e => Env::reward_range(e))
    }

    fn goals(&self) -> Option<&dyn GoalReward> {
        either!(self, e => Env::goals(e))
    }
}
