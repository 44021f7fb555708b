//! TD3 and RLingua: reinforcement learning guided by a compiled lingo
//! controller.
//!
//! A pipeline of small parts: [`nn`] (dense networks with hand-written
//! backpropagation on `matrixmultiply`), [`adam`], the [`replay`] memory
//! (with hindsight relabelling), the [`td3`] agent, a [`teacher`] (the
//! controller RLingua learns from), and the [`trainer`] loop that ties
//! them to a [`GoalEnv`]; [`config`] says what a run is. A trainer is one
//! serialisable value, so a [`checkpoint`](Trainer::save) resumes a run
//! exactly.
//!
//! ```
//! use lingo::rl::{config::{Algo, TrainConfig}, point::PointEnv, Trainer};
//! let mut cfg = TrainConfig::for_algo(Algo::Td3);
//! cfg.steps = 200;
//! cfg.eval_every = 100;
//! cfg.eval_episodes = 2;
//! cfg.td3.hidden = vec![16, 16];
//! let mut env = PointEnv::default();
//! let mut trainer = Trainer::new(cfg, &env).unwrap();
//! trainer.run(&mut env, None, &mut |_, _| std::ops::ControlFlow::Continue(())).unwrap();
//! assert_eq!(trainer.history().len(), 3); // at 0, 100 and 200 steps
//! ```

pub mod adam;
mod checkpoint;
pub mod config;
pub mod env;
pub mod experiment;
#[cfg(feature = "mujoco")]
pub mod mujoco;
pub mod nn;
pub mod norm;
pub mod panda;
pub mod point;
pub mod replay;
pub mod rlbench;
pub mod shield;
pub mod td3;
pub mod teacher;
pub mod trainer;

pub use env::{Env, EnvError, GoalEnv, Observation, Step};
pub use trainer::Trainer;

/// Why training could not go on.
#[derive(Debug, thiserror::Error)]
pub enum RlError {
    /// A configuration value is out of range.
    #[error("invalid training configuration: {0}")]
    Config(#[from] config::ConfigError),
    /// The configuration asks for what the env cannot give.
    #[error("invalid training configuration: {0}")]
    Unsupported(String),
    /// RLingua without a controller.
    #[error("`{0}` learns from a controller; give one with --controller FILE")]
    NoController(&'static str),
    /// The run was made for another env.
    #[error("the run was made for {wanted}, not {found}")]
    Mismatch {
        /// The run's env.
        wanted: String,
        /// The env offered.
        found: String,
    },
    /// The networks produced NaN or infinite losses.
    #[error("the learner diverged (non-finite loss) at step {0}; the last checkpoint is intact")]
    Diverged(u64),
    /// Reading or writing a checkpoint failed.
    #[error("checkpoint {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A checkpoint could not be encoded or decoded.
    #[error("checkpoint {path}: {why}")]
    Format {
        /// The file.
        path: String,
        /// What is wrong.
        why: String,
    },
}
