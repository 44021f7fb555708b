//! Where the model lives: base URL, key, model and client settings, from a
//! TOML file and the environment, as the OpenAI SDKs read them.

use std::fmt;
use std::path::Path;
use std::time::Duration;

use serde::Deserialize;

use super::LlmError;

/// An API key. Its `Debug` and `Display` never show it, so it cannot leak
/// into logs, errors or transcripts by accident.
#[derive(Clone, PartialEq, Eq)]
pub struct ApiKey(String);

impl ApiKey {
    /// Wrap a key.
    pub fn new(key: impl Into<String>) -> Self {
        Self(key.into())
    }
    pub(crate) fn expose(&self) -> &str {
        &self.0
    }
}

impl fmt::Debug for ApiKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("ApiKey(<redacted>)")
    }
}

impl fmt::Display for ApiKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("<redacted>")
    }
}

/// How a grammar travels with a request; servers disagree on the field.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ConstraintStyle {
    /// llama.cpp's server: top-level `grammar` holding GBNF.
    LlamaCpp,
    /// vLLM (0.12 and later): `structured_outputs.grammar` holding GBNF,
    /// which its default xgrammar backend reads.
    Vllm,
    /// OpenAI custom tools with a Lark grammar; the answer arrives as the
    /// tool call's input.
    Openai,
}

/// A live endpoint's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct EndpointConfig {
    /// Base URL up to and including `/v1`, e.g. `https://api.openai.com/v1`.
    pub base_url: String,
    /// Bearer token; local servers often need none.
    pub api_key: Option<ApiKey>,
    /// Model name sent with every request.
    pub model: String,
    /// Whole-request timeout.
    pub timeout: Duration,
    /// Retries after a 429 or 5xx (so `max_retries + 1` attempts).
    pub max_retries: u32,
    /// First backoff; doubled after each retry, capped at 30 s. A server's
    /// `Retry-After` takes precedence.
    pub backoff: Duration,
    /// How `--constrain` sends the grammar.
    pub constraint_style: ConstraintStyle,
}

impl EndpointConfig {
    /// Settings for `base_url` with lingo's defaults: 120 s timeout,
    /// 3 retries from a 1 s backoff, llama.cpp-style grammars.
    pub fn new(base_url: impl Into<String>, model: impl Into<String>) -> Self {
        Self {
            base_url: base_url.into().trim_end_matches('/').to_string(),
            api_key: None,
            model: model.into(),
            timeout: Duration::from_secs(120),
            max_retries: 3,
            backoff: Duration::from_secs(1),
            constraint_style: ConstraintStyle::LlamaCpp,
        }
    }
}

/// The `[llm]` table of a lingo config file. Every field is optional;
/// the environment and command-line flags fill or override them.
///
/// ```toml
/// [llm]
/// base_url = "http://127.0.0.1:8080/v1"   # llama.cpp's llama-server
/// model = "qwen2.5-coder-7b-instruct"
/// api_key_env = "OPENAI_API_KEY"          # the key itself never goes in a file
/// timeout_secs = 120
/// max_retries = 3
/// constraint_style = "llama-cpp"          # or "vllm", "openai"
/// ```
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileConfig {
    /// Base URL.
    pub base_url: Option<String>,
    /// Model.
    pub model: Option<String>,
    /// Name of the environment variable holding the key.
    pub api_key_env: Option<String>,
    /// Timeout in seconds.
    pub timeout_secs: Option<f64>,
    /// Retries.
    pub max_retries: Option<u32>,
    /// First backoff in seconds.
    pub backoff_secs: Option<f64>,
    /// Grammar field style.
    pub constraint_style: Option<ConstraintStyle>,
    /// Sampling temperature.
    pub temperature: Option<f64>,
    /// Most tokens per answer.
    pub max_tokens: Option<u32>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileRoot {
    llm: Option<FileConfig>,
}

/// What is wrong with an endpoint's configuration.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file is not TOML, or has an unknown or mistyped field.
    #[error("{0}")]
    Toml(#[from] toml::de::Error),
    /// The base URL is not HTTP(S).
    #[error("base URL `{0}` must start with http:// or https://")]
    BaseUrlScheme(String),
    /// An endpoint without a model.
    #[error("an endpoint is configured ({0}) but no model: pass --model NAME or set `model` in the config")]
    NoModel(String),
    /// A duration that is negative or not a number.
    #[error("`{0}` must be a non-negative number of seconds")]
    BadSeconds(&'static str),
}

impl FileConfig {
    /// Parse the `[llm]` table of a config file's text.
    pub fn parse(text: &str) -> Result<Self, ConfigError> {
        let root: FileRoot = toml::from_str(text)?;
        Ok(root.llm.unwrap_or_default())
    }

    /// Read a config file.
    pub fn load(path: &Path) -> Result<Self, LlmError> {
        let text = std::fs::read_to_string(path).map_err(|e| LlmError::file(path, e))?;
        Self::parse(&text).map_err(|source| LlmError::ConfigFile {
            path: path.display().to_string(),
            source,
        })
    }

    /// The live endpoint this file and the environment describe, if any.
    ///
    /// `env` looks a variable up (`std::env::var` in the CLI; a map in
    /// tests). `OPENAI_BASE_URL` overrides the file's `base_url`, the key
    /// comes from `OPENAI_API_KEY` or the variable `api_key_env` names, and
    /// `model` (from `--model`) overrides the file's. `None` means nothing
    /// is configured: use the replay provider.
    pub fn endpoint(
        &self,
        env: &dyn Fn(&str) -> Option<String>,
        model: Option<&str>,
    ) -> Result<Option<EndpointConfig>, LlmError> {
        let Some(base_url) = env("OPENAI_BASE_URL")
            .filter(|s| !s.trim().is_empty())
            .or_else(|| self.base_url.clone())
        else {
            return Ok(None);
        };
        if !(base_url.starts_with("http://") || base_url.starts_with("https://")) {
            return Err(ConfigError::BaseUrlScheme(base_url).into());
        }
        let model = model
            .map(str::to_string)
            .or_else(|| self.model.clone())
            .or_else(|| env("OPENAI_MODEL"))
            .ok_or_else(|| ConfigError::NoModel(base_url.clone()))?;
        let key_var = self.api_key_env.as_deref().unwrap_or("OPENAI_API_KEY");
        let mut c = EndpointConfig::new(base_url, model);
        c.api_key = env(key_var).filter(|k| !k.is_empty()).map(ApiKey::new);
        if let Some(t) = self.timeout_secs {
            c.timeout = secs(t, "timeout_secs")?;
        }
        if let Some(r) = self.max_retries {
            c.max_retries = r;
        }
        if let Some(b) = self.backoff_secs {
            c.backoff = secs(b, "backoff_secs")?;
        }
        if let Some(s) = self.constraint_style {
            c.constraint_style = s;
        }
        Ok(Some(c))
    }
}

fn secs(v: f64, what: &'static str) -> Result<Duration, ConfigError> {
    Duration::try_from_secs_f64(v).map_err(|_| ConfigError::BadSeconds(what))
}
