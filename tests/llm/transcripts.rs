//! The bundled transcripts: recorded from the hand-written answers in
//! `transcripts/answers/`, committed, replayable, and snapshotted step by
//! step (every prompt, every repair message).
//!
//! After changing a prompt template or an answer file, regenerate with
//! `LINGO_BLESS=1 cargo test --test llm transcripts` and review the diff.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use lingo::llm::{
    chat_task, generate_controller, generate_reward, ChatSession, ControllerRequest, Prompts,
    Provider, ReplayProvider, RewardRequest, Role, Run, ScriptedProvider, Settings, Transcript,
};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AnswerFile {
    pipeline: String,
    env: Option<String>,
    task: Option<String>,
    feedback: Option<String>,
    template_from: Option<String>,
    robot: Option<String>,
    instruction: Option<String>,
    #[serde(default)]
    coder_only: bool,
    #[serde(default)]
    baseline: bool,
    #[serde(default)]
    answers: Vec<String>,
    #[serde(default)]
    turns: Vec<Turn>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Turn {
    instruction: String,
    answers: Vec<String>,
}

const MODEL: &str = "hand-written by the lingo authors";

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("transcripts")
}

fn answer_files() -> Vec<(String, AnswerFile)> {
    let mut files: Vec<_> = std::fs::read_dir(root().join("answers"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let stem = p.file_stem().unwrap().to_str().unwrap().to_string();
            let text = std::fs::read_to_string(&p).unwrap();
            let f: AnswerFile =
                toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            (stem, f)
        })
        .collect()
}

/// Run the pipeline an answer file describes, as the CLI would.
fn record(stem: &str, f: &AnswerFile, provider: &dyn Provider) -> Transcript {
    let fail = |e: lingo::llm::LlmError| -> ! { panic!("{stem}: {e}") };
    let prompts = Prompts::bundled().unwrap();
    let settings = Settings::default();
    let robot =
        || crate::reward_robot(lingo::envs::Robot::from_name(f.robot.as_deref().unwrap()).unwrap());
    let controller = (f.pipeline == "controller").then(|| {
        let mut req = ControllerRequest::for_env(
            &prompts,
            f.env.as_deref().unwrap(),
            f.task.as_deref(),
            lingo::envs::schema,
        )
        .unwrap();
        req.feedback = f.feedback.clone();
        req.template_env = f.template_from.clone();
        req
    });
    let (pipeline, task) = match f.pipeline.as_str() {
        "controller" => ("controller", controller.as_ref().unwrap().to_json()),
        "reward" => ("reward", reward_request(f).to_json()),
        "chat" => ("chat", chat_task(&robot(), f.coder_only)),
        other => panic!("unknown pipeline {other}"),
    };
    let mut t = Transcript::new(pipeline, task, provider.describe());
    let mut run = Run {
        provider,
        settings: &settings,
        prompts: &prompts,
        transcript: &mut t,
    };
    match f.pipeline.as_str() {
        "controller" => {
            generate_controller(&mut run, controller.as_ref().unwrap()).unwrap_or_else(|e| fail(e));
        }
        "reward" => {
            generate_reward(&mut run, &reward_request(f)).unwrap_or_else(|e| fail(e));
        }
        _ => {
            let mut session =
                ChatSession::new(&mut run, robot(), f.coder_only).unwrap_or_else(|e| fail(e));
            for turn in &f.turns {
                session
                    .turn(&mut run, &turn.instruction)
                    .unwrap_or_else(|e| fail(e));
            }
        }
    }
    t
}

fn reward_request(f: &AnswerFile) -> RewardRequest {
    RewardRequest {
        robot: crate::reward_robot(
            lingo::envs::Robot::from_name(f.robot.as_deref().unwrap()).unwrap(),
        ),
        instruction: f.instruction.clone().unwrap(),
        coder_only: f.coder_only,
        baseline: f.baseline,
    }
}

fn scripted(stem: &str, f: &AnswerFile) -> Transcript {
    let answers: Vec<String> = f
        .answers
        .iter()
        .chain(f.turns.iter().flat_map(|t| &t.answers))
        .cloned()
        .collect();
    let provider = ScriptedProvider::new(MODEL, answers);
    let mut t = record(stem, f, &provider);
    assert_eq!(provider.remaining(), 0, "{stem}: answers left over");
    t.provider = format!("hand-written answers in transcripts/answers/{stem}.toml");
    t
}

#[test]
fn bundled_transcripts_are_fresh_and_listed() {
    let bless = std::env::var_os("LINGO_BLESS").is_some();
    let files = answer_files();
    assert!(
        files.len() >= 5 + 17,
        "every Panda task and every L2R instruction"
    );
    let mut stale = Vec::new();
    for (stem, f) in &files {
        let t = scripted(stem, f);
        for o in &t.outcomes {
            assert!(
                o.ok,
                "{stem}: a bundled run must end in a valid program:\n{:?}",
                o.diagnostics
            );
        }
        let path = root().join(format!("{stem}.json"));
        if bless {
            t.save(&path).unwrap();
        } else if std::fs::read_to_string(&path).ok().as_deref() != Some(t.to_json().as_str()) {
            stale.push(stem.clone());
        }
    }
    let listing = bundled_listing(&files);
    let listing_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/llm/bundled.rs");
    if bless {
        std::fs::write(&listing_path, &listing).unwrap();
    } else if std::fs::read_to_string(&listing_path).unwrap() != listing {
        stale.push("src/llm/bundled.rs".into());
    }
    assert!(
        stale.is_empty(),
        "stale transcripts (regenerate with `LINGO_BLESS=1 cargo test --test llm transcripts`): {stale:?}"
    );
}

fn bundled_listing(files: &[(String, AnswerFile)]) -> String {
    let mut s = String::from(
        "//! The transcripts shipped in `transcripts/`, compiled in so that every\n\
         //! command replays offline from any directory. Generated by\n\
         //! `LINGO_BLESS=1 cargo test --test llm transcripts`; do not edit.\n\n\
         /// `(file name, JSON)` of every bundled transcript.\n\
         #[rustfmt::skip]\n\
         pub const TRANSCRIPTS: &[(&str, &str)] = &[\n",
    );
    for (stem, _) in files {
        s.push_str(&format!(
            "    (\"{stem}.json\", include_str!(\"../../transcripts/{stem}.json\")),\n"
        ));
    }
    s.push_str("];\n");
    s
}

#[test]
fn every_bundled_transcript_replays_to_the_same_programs() {
    let replay = ReplayProvider::bundled();
    assert!(
        replay.conflicts().is_empty(),
        "bundled recordings disagree: {:?}",
        replay.conflicts()
    );
    for (stem, f) in answer_files() {
        let committed = Transcript::load(&root().join(format!("{stem}.json"))).unwrap();
        let replayed = record(&stem, &f, &replay);
        assert_eq!(replayed.outcomes, committed.outcomes, "{stem}");
        assert_eq!(
            replayed.exchanges.len(),
            committed.exchanges.len(),
            "{stem}"
        );
        assert_eq!(replayed.usage, committed.usage, "{stem}");
    }
}

#[test]
fn transcripts_carry_provenance() {
    for (name, text) in lingo::llm::TRANSCRIPTS {
        let t = Transcript::from_json(text).unwrap();
        assert_eq!(t.lingo_version, env!("CARGO_PKG_VERSION"), "{name}");
        assert!(!t.templates.is_empty(), "{name}");
        for tr in &t.templates {
            assert_eq!(
                tr,
                &lingo::llm::template_ref(&tr.name),
                "{name}: template changed since recording"
            );
        }
        let sum: u64 = t
            .exchanges
            .iter()
            .map(|e| e.response.usage.total_tokens)
            .sum();
        assert_eq!(t.usage.total_tokens, sum, "{name}");
        for o in &t.outcomes {
            assert_eq!(
                o.program_sha256,
                lingo::llm::chat::sha256_hex(o.program.as_bytes())
            );
        }
        assert!(t.exchanges.iter().all(|e| e.response.model == MODEL));
    }
}

/// Every prompt and every repair message of every bundled run, in order —
/// what the model was told at each step.
#[test]
fn snapshots_of_every_step() {
    for (stem, f) in answer_files() {
        let t = scripted(&stem, &f);
        let mut out = String::new();
        let mut shown = std::collections::HashSet::new();
        let mut seen = 0;
        for e in &t.exchanges {
            out.push_str(&format!("=== {} (round {}) ===\n", e.stage, e.round));
            // Each exchange resends its conversation; show what is new.
            for m in &e.messages {
                if m.role == Role::Assistant || !shown.insert((m.role, m.content.clone())) {
                    continue;
                }
                out.push_str(&format!("--- {:?} ---\n{}\n", m.role, m.content));
            }
            match &e.check {
                Some(c) if c.ok => out.push_str("--> program checks\n"),
                Some(c) => out.push_str(&format!("--> rejected: {}\n", c.codes.join(", "))),
                None => out.push_str("--> (no program expected)\n"),
            }
            seen += 1;
        }
        assert_eq!(seen, t.exchanges.len());
        insta::assert_snapshot!(format!("steps__{stem}"), out);
    }
}

#[test]
fn api_listings_come_from_the_schema() {
    for (name, text) in lingo::llm::TRANSCRIPTS {
        let t = Transcript::from_json(text).unwrap();
        let schema_name = t.outcomes[0].schema.clone();
        let md = lingo::envs::schema(&schema_name).unwrap().to_markdown();
        let first = &t
            .exchanges
            .iter()
            .find(|e| e.check.is_some())
            .unwrap()
            .messages[0];
        assert!(
            first.content.contains(md.trim()),
            "{name}: the prompt's API listing is not the schema's"
        );
    }
}
