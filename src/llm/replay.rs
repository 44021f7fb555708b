//! Providers that answer without a model: recordings (the offline
//! default), a response cache, and a fixed script for tests.

use std::cell::RefCell;
use std::collections::{HashMap, VecDeque};
use std::path::PathBuf;

use super::chat::{ChatRequest, ChatResponse, Provider};
use super::transcript::{write_atomically, Transcript};
use super::LlmError;

/// Answers requests from recorded transcripts, matching the conversation
/// exactly ([`ChatRequest::replay_key`]).
#[derive(Debug, Default)]
pub struct ReplayProvider {
    answers: HashMap<String, ChatResponse>,
    covers: Vec<String>,
    conflicts: Vec<String>,
}

impl ReplayProvider {
    /// An empty provider.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add every exchange of a transcript.
    pub fn add(&mut self, t: &Transcript) {
        for e in &t.exchanges {
            let req = ChatRequest {
                model: String::new(),
                messages: e.messages.clone(),
                params: e.params.clone(),
                constraint: None,
            };
            let key = req.replay_key();
            match self.answers.get(&key) {
                // Two recordings answer the same conversation differently:
                // the first one wins, so replay stays deterministic.
                Some(r) if r != &e.response => self.conflicts.push(key),
                Some(_) => {}
                None => {
                    self.answers.insert(key, e.response.clone());
                }
            }
        }
        let label = t.task.get("label").and_then(|l| l.as_str());
        let label = label.map_or_else(|| t.task.to_string(), str::to_string);
        self.covers.push(label);
    }

    /// The recorded conversations most like `request`, best first, at
    /// most `n`: each word of a label counts twice when the request's last
    /// message has it (an instruction's own words) and once when any
    /// message does (a robot's part names in its prompt).
    fn closest(&self, request: &ChatRequest, n: usize) -> Vec<String> {
        let words = |t: &str| -> Vec<String> {
            t.split(|c: char| !c.is_alphanumeric())
                .filter(|w| w.len() > 3)
                .map(str::to_lowercase)
                .collect()
        };
        let all: std::collections::HashSet<String> = request
            .messages
            .iter()
            .flat_map(|m| words(&m.content))
            .collect();
        let last: std::collections::HashSet<String> = request
            .messages
            .last()
            .map(|m| words(&m.content).into_iter().collect())
            .unwrap_or_default();
        let mut labels = self.covers.clone();
        labels.sort();
        labels.dedup();
        let mut scored: Vec<(usize, String)> = labels
            .into_iter()
            .map(|l| {
                let score = words(&l)
                    .iter()
                    .map(|w| 2 * usize::from(last.contains(w)) + usize::from(all.contains(w)))
                    .sum();
                (score, l)
            })
            .collect();
        scored.sort_by(|a, b| b.0.cmp(&a.0).then_with(|| a.1.cmp(&b.1)));
        scored.into_iter().take(n).map(|(_, l)| l).collect()
    }

    /// The transcripts bundled with lingo.
    pub fn bundled() -> Self {
        let mut p = Self::new();
        for (name, text) in super::bundled::TRANSCRIPTS {
            match Transcript::from_json(text) {
                Ok(t) => p.add(&t),
                // A bad bundled file is a build defect the tests catch;
                // the rest still replay.
                Err(e) => debug_assert!(false, "bundled transcript {name}: {e}"),
            }
        }
        p
    }

    /// How many distinct requests it can answer.
    pub fn len(&self) -> usize {
        self.answers.len()
    }

    /// Replay keys recorded with different answers (the first is kept).
    pub fn conflicts(&self) -> &[String] {
        &self.conflicts
    }

    /// Whether it answers nothing.
    pub fn is_empty(&self) -> bool {
        self.answers.is_empty()
    }
}

impl Provider for ReplayProvider {
    fn complete(&self, request: &ChatRequest) -> Result<ChatResponse, LlmError> {
        let key = request.replay_key();
        self.answers.get(&key).cloned().ok_or_else(|| {
            let closest = self.closest(request, CLOSEST_SHOWN);
            let recorded = if closest.is_empty() {
                "no conversation is recorded".to_string()
            } else {
                format!(
                    "replay answers only the {} recorded conversations; the closest:\n{}",
                    self.covers.len(),
                    closest
                        .iter()
                        .map(|l| format!("  {}", short(l)))
                        .collect::<Vec<_>>()
                        .join("\n")
                )
            };
            LlmError::NoRecording {
                key: key[..12].to_string(),
                hint: format!(
                    "{recorded}\nto ask a live model set OPENAI_BASE_URL (and OPENAI_API_KEY) or pass --config FILE"
                ),
            }
        })
    }

    fn describe(&self) -> String {
        "replay of recorded transcripts".to_string()
    }
}

/// Recorded conversations named when a request has no recording.
const CLOSEST_SHOWN: usize = 5;

/// A label cut to one short line: the hint names, it does not quote.
fn short(label: &str) -> String {
    let cut: String = label.chars().take(72).collect();
    if cut.len() < label.len() {
        format!("{cut}…")
    } else {
        cut
    }
}

/// Answers from `dir/<cache key>.json` when present; otherwise asks the
/// inner provider and stores its answer there (atomically).
#[derive(Debug)]
pub struct CachedProvider<P> {
    inner: P,
    dir: PathBuf,
}

impl<P: Provider> CachedProvider<P> {
    /// Cache `inner`'s answers in `dir` (created if missing).
    pub fn new(inner: P, dir: impl Into<PathBuf>) -> Result<Self, LlmError> {
        let dir = dir.into();
        std::fs::create_dir_all(&dir).map_err(|e| LlmError::file(&dir, e))?;
        Ok(Self { inner, dir })
    }
}

impl<P: Provider> Provider for CachedProvider<P> {
    fn complete(&self, request: &ChatRequest) -> Result<ChatResponse, LlmError> {
        let path = self.dir.join(format!("{}.json", request.cache_key()));
        if let Ok(text) = std::fs::read_to_string(&path) {
            // A damaged entry is asked again and overwritten.
            if let Ok(r) = serde_json::from_str::<ChatResponse>(&text) {
                return Ok(r);
            }
        }
        let r = self.inner.complete(request)?;
        let json = serde_json::to_vec_pretty(&r).expect("responses serialize");
        write_atomically(&path, &json)?;
        Ok(r)
    }

    fn describe(&self) -> String {
        format!("{} via cache {}", self.inner.describe(), self.dir.display())
    }
}

/// Answers requests in order from a fixed list, whatever they ask — for
/// tests, and for recording the bundled transcripts from hand-written
/// answers.
#[derive(Debug)]
pub struct ScriptedProvider {
    model: String,
    answers: RefCell<VecDeque<String>>,
}

impl ScriptedProvider {
    /// A script of answers, reported as coming from `model`.
    pub fn new(model: &str, answers: impl IntoIterator<Item = String>) -> Self {
        Self {
            model: model.to_string(),
            answers: RefCell::new(answers.into_iter().collect()),
        }
    }

    /// Answers not yet given.
    pub fn remaining(&self) -> usize {
        self.answers.borrow().len()
    }
}

impl Provider for ScriptedProvider {
    fn complete(&self, request: &ChatRequest) -> Result<ChatResponse, LlmError> {
        let content = self
            .answers
            .borrow_mut()
            .pop_front()
            .ok_or_else(|| LlmError::EmptyChoice("the script has no more answers".into()))?;
        // Rough token counts (4 bytes a token) keep usage sums meaningful.
        let prompt: usize = request.messages.iter().map(|m| m.content.len()).sum();
        let usage = super::chat::Usage {
            prompt_tokens: (prompt / 4) as u64,
            completion_tokens: (content.len() / 4) as u64,
            total_tokens: ((prompt + content.len()) / 4) as u64,
        };
        Ok(ChatResponse {
            model: self.model.clone(),
            content,
            finish_reason: "stop".into(),
            usage,
        })
    }

    fn describe(&self) -> String {
        format!("script of answers ({})", self.model)
    }
}
