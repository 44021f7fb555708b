//! The LLM layer's one error type.

use std::path::PathBuf;
use std::time::Duration;

/// Everything that can go wrong between lingo and a language model.
///
/// Each variant says what happened and, where there is one, what to do
/// about it; none of them ever contains the API key.
#[derive(Debug, thiserror::Error)]
pub enum LlmError {
    /// The request is incomplete or contradictory (an unknown env, a
    /// schema of the wrong kind).
    #[error("LLM configuration: {0}")]
    Config(String),
    /// The endpoint's configuration is wrong.
    #[error("LLM configuration: {0}")]
    Endpoint(#[from] super::config::ConfigError),
    /// A config file is wrong.
    #[error("LLM configuration: {path}: {source}")]
    ConfigFile {
        /// The file.
        path: String,
        /// What is wrong.
        source: super::config::ConfigError,
    },
    /// The server could not be reached.
    #[error("cannot reach {url}: {detail}")]
    Network {
        /// Endpoint URL.
        url: String,
        /// What the HTTP stack said.
        detail: String,
    },
    /// No complete response within the configured timeout.
    #[error("no response from {url} within {after:?} (raise `timeout_secs` for slow models)")]
    Timeout {
        /// Endpoint URL.
        url: String,
        /// The timeout that expired.
        after: Duration,
    },
    /// The response body was larger than lingo reads.
    #[error("{url} sent a response of more than {limit} bytes; no chat answer is that large (a broken proxy?)")]
    ResponseTooLarge {
        /// Endpoint URL.
        url: String,
        /// The limit ([`crate::llm::MAX_RESPONSE_BYTES`]).
        limit: usize,
    },
    /// The server refused the credentials (401/403).
    #[error("authentication failed ({status}): {message} (check OPENAI_API_KEY or `api_key_env` in the config)")]
    Auth {
        /// HTTP status.
        status: u16,
        /// The server's error message.
        message: String,
    },
    /// Rate limited or server errors on every attempt.
    #[error("{url} answered {status} on all {attempts} attempts: {message}")]
    RetriesExhausted {
        /// Endpoint URL.
        url: String,
        /// Last HTTP status (429 or 5xx).
        status: u16,
        /// Attempts made.
        attempts: u32,
        /// The server's last error message.
        message: String,
    },
    /// Any other non-success status (bad request, unknown model, ...).
    #[error("{url} rejected the request ({status}): {message}")]
    Rejected {
        /// Endpoint URL.
        url: String,
        /// HTTP status.
        status: u16,
        /// The server's error message.
        message: String,
    },
    /// The body is not a Chat Completions response.
    #[error("malformed response body: {detail}; body starts: {snippet:?}")]
    MalformedBody {
        /// What is wrong with it.
        detail: String,
        /// The first bytes of the body.
        snippet: String,
    },
    /// A response without a usable message.
    #[error("the response has no answer: {0}")]
    EmptyChoice(String),
    /// The provider withheld the answer (finish reason `content_filter` or a refusal).
    #[error("the model's answer was withheld by a content filter or refused: {0}")]
    ContentFilter(String),
    /// The replay provider has no recording for this request.
    #[error("no recorded response matches this request (key {key})\n{hint}")]
    NoRecording {
        /// The request's replay key.
        key: String,
        /// What is recorded, and how to use a live endpoint instead.
        hint: String,
    },
    /// A prompt template failed to render.
    #[error("prompt template `{name}`: {detail}")]
    Template {
        /// Template name.
        name: String,
        /// What went wrong.
        detail: String,
    },
    /// A transcript or cache file could not be read or written.
    #[error("{}: {detail}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        detail: String,
    },
    /// The program still had errors after every repair round.
    #[error("the program still has {errors} error(s) after {rounds} repair round(s); last diagnostics:\n{diagnostics}")]
    RepairFailed {
        /// Rounds used.
        rounds: usize,
        /// Errors in the last answer.
        errors: usize,
        /// The last diagnostics, rendered as sent to the model.
        diagnostics: String,
    },
}

impl LlmError {
    pub(crate) fn file(path: impl Into<PathBuf>, detail: impl std::fmt::Display) -> Self {
        LlmError::File {
            path: path.into(),
            detail: detail.to_string(),
        }
    }
}
