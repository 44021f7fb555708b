//! A client for the OpenAI-compatible Chat Completions API on `reqwest`:
//! OpenAI, vLLM, llama.cpp's server and Ollama all speak it.

use std::time::Duration;

use serde::Deserialize;
use serde_json::{json, Value};

use super::chat::{ChatRequest, ChatResponse, Provider, Usage};
use super::config::{ConstraintStyle, EndpointConfig};
use super::LlmError;

/// Longest wait a server's `Retry-After` may impose.
const MAX_RETRY_AFTER: Duration = Duration::from_secs(30);

/// The live provider.
pub struct HttpProvider {
    config: EndpointConfig,
    client: reqwest::blocking::Client,
}

impl std::fmt::Debug for HttpProvider {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HttpProvider")
            .field("config", &self.config)
            .finish()
    }
}

impl HttpProvider {
    /// A client for the endpoint.
    pub fn new(config: EndpointConfig) -> Result<Self, LlmError> {
        let client = reqwest::blocking::Client::builder()
            .timeout(config.timeout)
            .user_agent(concat!("lingo/", env!("CARGO_PKG_VERSION")))
            .build()
            .map_err(|e| LlmError::Config(format!("cannot build the HTTP client: {e}")))?;
        Ok(Self { config, client })
    }

    /// Its settings.
    pub fn config(&self) -> &EndpointConfig {
        &self.config
    }

    fn url(&self) -> String {
        format!("{}/chat/completions", self.config.base_url)
    }

    fn body(&self, request: &ChatRequest) -> Value {
        let mut body = json!({
            "model": request.model,
            "messages": request.messages,
            "temperature": request.params.temperature,
            "max_tokens": request.params.max_tokens,
        });
        if let Some(seed) = request.params.seed {
            body["seed"] = json!(seed);
        }
        if let Some(c) = &request.constraint {
            match self.config.constraint_style {
                ConstraintStyle::LlamaCpp => body["grammar"] = json!(c.gbnf),
                ConstraintStyle::Vllm => body["structured_outputs"] = json!({ "grammar": c.gbnf }),
                ConstraintStyle::Openai => {
                    body["tools"] = json!([{
                        "type": "custom",
                        "custom": {
                            "name": "lingo_program",
                            "description": format!("A lingo program for schema {}", c.schema),
                            "format": { "type": "grammar", "grammar": { "syntax": "lark", "definition": c.lark } }
                        }
                    }]);
                    body["tool_choice"] =
                        json!({ "type": "custom", "custom": { "name": "lingo_program" } });
                }
            }
        }
        body
    }

    fn attempt(&self, body: &Value) -> Result<ChatResponse, Attempt> {
        let url = self.url();
        let mut req = self
            .client
            .post(&url)
            .header(reqwest::header::CONTENT_TYPE, "application/json")
            .body(body.to_string());
        if let Some(key) = &self.config.api_key {
            req = req.bearer_auth(key.expose());
        }
        let resp = req.send().map_err(|e| Attempt::Fatal(self.transport(e)))?;
        let status = resp.status().as_u16();
        let retry_after = resp
            .headers()
            .get(reqwest::header::RETRY_AFTER)
            .and_then(|v| v.to_str().ok())
            .and_then(|v| v.trim().parse::<f64>().ok())
            .and_then(|s| Duration::try_from_secs_f64(s).ok());
        let text = self.read_body(resp).map_err(Attempt::Fatal)?;
        match status {
            200..=299 => parse_response(&text).map_err(Attempt::Fatal),
            401 | 403 => Err(Attempt::Fatal(LlmError::Auth {
                status,
                message: error_message(&text),
            })),
            429 | 500..=599 => Err(Attempt::Retry {
                status,
                message: error_message(&text),
                retry_after,
            }),
            _ => Err(Attempt::Fatal(LlmError::Rejected {
                url: strip_userinfo(&url),
                status,
                message: error_message(&text),
            })),
        }
    }

    /// The body, at most [`MAX_RESPONSE_BYTES`]: a broken or hostile
    /// server streaming gigabytes once made lingo hold 5 GB before failing.
    fn read_body(&self, resp: reqwest::blocking::Response) -> Result<String, LlmError> {
        use std::io::Read;
        let too_large = || LlmError::ResponseTooLarge {
            url: self.public_url(),
            limit: MAX_RESPONSE_BYTES,
        };
        if resp
            .content_length()
            .is_some_and(|n| n > MAX_RESPONSE_BYTES as u64)
        {
            return Err(too_large());
        }
        let mut bytes = Vec::new();
        resp.take(MAX_RESPONSE_BYTES as u64 + 1)
            .read_to_end(&mut bytes)
            .map_err(|e| LlmError::Network {
                url: self.public_url(),
                detail: format!("reading the response: {e}"),
            })?;
        if bytes.len() > MAX_RESPONSE_BYTES {
            return Err(too_large());
        }
        Ok(String::from_utf8_lossy(&bytes).into_owned())
    }

    /// The endpoint URL without any `user:password@`, for messages and
    /// transcripts.
    fn public_url(&self) -> String {
        strip_userinfo(&self.url())
    }

    fn transport(&self, e: reqwest::Error) -> LlmError {
        if e.is_timeout() {
            LlmError::Timeout {
                url: self.public_url(),
                after: self.config.timeout,
            }
        } else {
            // The source chain names the real cause (refused, DNS, TLS).
            let mut detail = e.to_string();
            let mut source = std::error::Error::source(&e);
            while let Some(s) = source {
                detail.push_str(": ");
                detail.push_str(&s.to_string());
                source = s.source();
            }
            LlmError::Network {
                url: self.public_url(),
                detail,
            }
        }
    }
}

enum Attempt {
    Fatal(LlmError),
    Retry {
        status: u16,
        message: String,
        retry_after: Option<Duration>,
    },
}

impl Provider for HttpProvider {
    fn complete(&self, request: &ChatRequest) -> Result<ChatResponse, LlmError> {
        let body = self.body(request);
        let mut backoff = self.config.backoff;
        let mut attempts = 0;
        loop {
            attempts += 1;
            match self.attempt(&body) {
                Ok(r) => return Ok(r),
                Err(Attempt::Fatal(e)) => return Err(e),
                Err(Attempt::Retry {
                    status,
                    message,
                    retry_after,
                }) => {
                    if attempts > self.config.max_retries {
                        return Err(LlmError::RetriesExhausted {
                            url: self.public_url(),
                            status,
                            attempts,
                            message,
                        });
                    }
                    let wait = retry_after.map_or(backoff, |r| r.min(MAX_RETRY_AFTER));
                    std::thread::sleep(wait);
                    backoff = (backoff * 2).min(MAX_RETRY_AFTER);
                }
            }
        }
    }

    fn describe(&self) -> String {
        format!(
            "{} (model {})",
            strip_userinfo(&self.config.base_url),
            self.config.model
        )
    }
}

/// The message of an OpenAI-style `{"error": {"message": ...}}` body, or
/// the body's start.
/// Largest response body read: a chat completion is kilobytes; a few
/// megabytes is far above any real answer.
pub const MAX_RESPONSE_BYTES: usize = 8 << 20;

/// `scheme://user:password@host/...` without `user:password@`: a key
/// written into the URL must not reach a transcript or a message.
///
/// ```
/// use lingo::llm::strip_userinfo;
/// assert_eq!(strip_userinfo("https://me:sk-123@api.example/v1"), "https://api.example/v1");
/// assert_eq!(strip_userinfo("http://127.0.0.1:8080/v1"), "http://127.0.0.1:8080/v1");
/// assert_eq!(strip_userinfo("http://h/v1?q=a@b"), "http://h/v1?q=a@b");
/// ```
pub fn strip_userinfo(url: &str) -> String {
    let Some(scheme_end) = url.find("://").map(|i| i + 3) else {
        return url.to_string();
    };
    let rest = &url[scheme_end..];
    let authority_end = rest.find(['/', '?', '#']).unwrap_or(rest.len());
    match rest[..authority_end].rfind('@') {
        Some(at) => format!("{}{}", &url[..scheme_end], &rest[at + 1..]),
        None => url.to_string(),
    }
}

fn error_message(body: &str) -> String {
    serde_json::from_str::<Value>(body)
        .ok()
        .and_then(|v| {
            let e = v.get("error")?;
            e.get("message")
                .and_then(Value::as_str)
                .map(str::to_string)
                .or_else(|| e.as_str().map(str::to_string))
        })
        .unwrap_or_else(|| snippet(body))
}

fn snippet(body: &str) -> String {
    let end = body.char_indices().nth(200).map_or(body.len(), |(i, _)| i);
    body[..end].to_string()
}

#[derive(Deserialize)]
struct WireResponse {
    #[serde(default)]
    model: Option<String>,
    choices: Option<Vec<WireChoice>>,
    #[serde(default)]
    usage: Option<Usage>,
}

#[derive(Deserialize)]
struct WireChoice {
    message: Option<WireMessage>,
    #[serde(default)]
    finish_reason: Option<String>,
}

#[derive(Deserialize)]
struct WireMessage {
    #[serde(default)]
    content: Option<String>,
    #[serde(default)]
    refusal: Option<String>,
    #[serde(default)]
    tool_calls: Option<Vec<Value>>,
}

/// Parse a 2xx body into a response, or say exactly why it is not one.
pub(crate) fn parse_response(text: &str) -> Result<ChatResponse, LlmError> {
    let wire: WireResponse = serde_json::from_str(text).map_err(|e| LlmError::MalformedBody {
        detail: e.to_string(),
        snippet: snippet(text),
    })?;
    let choice = wire
        .choices
        .and_then(|c| c.into_iter().next())
        .ok_or_else(|| LlmError::EmptyChoice("`choices` is missing or empty".into()))?;
    let finish_reason = choice.finish_reason.unwrap_or_else(|| "unknown".into());
    if finish_reason == "content_filter" {
        return Err(LlmError::ContentFilter(
            "finish reason `content_filter`".into(),
        ));
    }
    let message = choice
        .message
        .ok_or_else(|| LlmError::EmptyChoice("the choice has no `message`".into()))?;
    if let Some(r) = message.refusal.filter(|r| !r.is_empty()) {
        return Err(LlmError::ContentFilter(format!("refusal: {r}")));
    }
    // With a custom-tool grammar the program arrives as the tool's input.
    let tool_input = message.tool_calls.as_ref().and_then(|calls| {
        calls.iter().find_map(|c| {
            c.pointer("/custom/input")
                .or_else(|| c.pointer("/function/arguments"))
                .and_then(Value::as_str)
                .map(str::to_string)
        })
    });
    let content = message
        .content
        .filter(|c| !c.trim().is_empty())
        .or(tool_input)
        .ok_or_else(|| {
            LlmError::EmptyChoice(format!(
                "the message is empty (finish reason `{finish_reason}`)"
            ))
        })?;
    Ok(ChatResponse {
        model: wire.model.unwrap_or_else(|| "unknown".into()),
        content,
        finish_reason,
        usage: wire.usage.unwrap_or_default(),
    })
}
