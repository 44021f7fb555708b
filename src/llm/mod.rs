//! Talking to language models: the pipelines of the two published systems,
//! made reproducible, offline-testable and safe.
//!
//! - [`chat`]: the Chat Completions data model and the [`Provider`] trait.
//! - [`HttpProvider`]: a live OpenAI-compatible endpoint (OpenAI, vLLM,
//!   llama.cpp's server, Ollama), configured by [`FileConfig`] and the
//!   environment, with timeouts, retries and precise errors.
//! - [`ReplayProvider`] (the offline default, answering from recorded
//!   transcripts), [`CachedProvider`] (`--cache DIR`) and
//!   [`ScriptedProvider`] (tests).
//! - [`Prompts`]: the templates in `prompts/`, with API listings rendered
//!   from schemas.
//! - [`Run`]: one pipeline run — asking, checking, the repair loop — all
//!   recorded in a [`Transcript`].
//! - [`generate_controller`] (RLingua), [`generate_reward`] (L2R's Motion
//!   Descriptor and Reward Coder, its coder-only ablation, the
//!   Code-as-Policies baseline) and [`ChatSession`] (multi-turn L2R).
//!
//! ```
//! use lingo::llm::*;
//! // A hand-written script stands in for the model.
//! let provider = ScriptedProvider::new("script", [
//!     "1. Move toward the target.".to_string(),
//!     "```rhai\nfn controller(gripper_position, target_position) { clip(target_position - gripper_position, -0.05, 0.05) }\n```".to_string(),
//! ]);
//! let prompts = Prompts::bundled().unwrap();
//! let mut transcript = Transcript::new("controller", serde_json::json!({}), provider.describe());
//! let settings = Settings::default();
//! let mut run = Run { provider: &provider, settings: &settings, prompts: &prompts, transcript: &mut transcript };
//! let req = ControllerRequest {
//!     env: "PandaReach".into(),
//!     schema: lingo::envs::schema("panda-reach").unwrap(),
//!     task: "Reach the target.".into(),
//!     feedback: None,
//!     template_env: None,
//!     hints: Vec::new(),
//! };
//! let out = generate_controller(&mut run, &req).unwrap();
//! assert!(out.ok);
//! assert_eq!(transcript.exchanges.len(), 2);
//! ```

mod bundled;
pub mod chat;
mod config;
mod error;
mod http;
mod pipeline;
mod prompts;
mod repair;
mod replay;
mod transcript;

pub use bundled::TRANSCRIPTS;
pub use chat::{ChatRequest, ChatResponse, Constraint, Message, Params, Provider, Role, Usage};
pub use config::{ApiKey, ConfigError, ConstraintStyle, EndpointConfig, FileConfig};
pub use error::LlmError;
pub use http::{strip_userinfo, HttpProvider, MAX_RESPONSE_BYTES};
pub use pipeline::{
    chat_task, generate_controller, generate_reward, ChatSession, ControllerRequest, RewardRequest,
    RewardRobot,
};
pub use prompts::{
    template_ref, CoderExample, ControllerTask, Prompts, Rendered, CONTROLLER_EXAMPLES, TEMPLATES,
};
pub use repair::{Repaired, Run, Settings, DEFAULT_REPAIR_ROUNDS};
pub use replay::{CachedProvider, ReplayProvider, ScriptedProvider};
pub use transcript::{
    write_atomically, CheckSummary, Exchange, Outcome, TemplateRef, Transcript, FORMAT,
};

use crate::lang::grammar;
use crate::lang::schema::Schema;

/// The grammar for `schema` in both dialects, as a request carries it.
pub fn constraint(schema: &Schema) -> Constraint {
    let g = grammar::build(schema);
    Constraint {
        schema: schema.name.clone(),
        lark: grammar::to_lark(&g),
        gbnf: grammar::to_gbnf(&g),
    }
}
