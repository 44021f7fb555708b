//! `lingo generate` and the provider set-up `lingo chat` shares.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};

use super::args::{Generate, LlmArgs};
use lingo::llm::{
    generate_controller, generate_reward, CachedProvider, ControllerRequest, FileConfig,
    HttpProvider, Prompts, Provider, Repaired, ReplayProvider, RewardRequest, Run, Settings,
    Transcript,
};

/// The provider and settings the flags, config file and environment ask for.
pub fn provider(args: &LlmArgs) -> Result<(Box<dyn Provider>, Settings)> {
    let file = match &args.config {
        Some(p) => FileConfig::load(p)?,
        None => FileConfig::default(),
    };
    let env = |k: &str| std::env::var(k).ok();
    let endpoint = file.endpoint(&env, args.model.as_deref())?;
    let mut settings = Settings {
        repair_rounds: args.repair_rounds,
        constrain: args.constrain,
        ..Settings::default()
    };
    if let Some(t) = args.temperature.or(file.temperature) {
        settings.params.temperature = t;
    }
    if let Some(m) = args.max_tokens.or(file.max_tokens) {
        settings.params.max_tokens = m;
    }
    settings.params.seed = args.seed;
    let live: Box<dyn Provider> = match endpoint {
        Some(e) => {
            settings.model = e.model.clone();
            eprintln!("asking {} (model {})", e.base_url, e.model);
            Box::new(HttpProvider::new(e)?)
        }
        None => {
            let mut replay = ReplayProvider::bundled();
            for p in &args.replay {
                replay.add(&Transcript::load(p)?);
            }
            settings.model = args.model.clone().unwrap_or_else(|| "replay".into());
            eprintln!(
                "offline: replaying recorded transcripts ({} answers); set OPENAI_BASE_URL to ask a model",
                replay.len()
            );
            Box::new(replay)
        }
    };
    Ok(match &args.cache {
        Some(dir) => (Box::new(CachedProvider::new(live, dir)?), settings),
        None => (live, settings),
    })
}

/// `Sit down` -> `sit_down`; `PandaPickAndPlace` -> `panda_pick_and_place`.
pub fn file_stem(name: &str) -> String {
    let mut out = String::new();
    let mut prev_lower = false;
    for c in name.chars() {
        if c.is_ascii_uppercase() && prev_lower {
            out.push('_');
        }
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
            prev_lower = c.is_ascii_lowercase() || c.is_ascii_digit();
        } else {
            if !out.ends_with('_') && !out.is_empty() {
                out.push('_');
            }
            prev_lower = false;
        }
    }
    let out: String = out.trim_matches('_').chars().take(60).collect();
    if out.is_empty() {
        "program".into()
    } else {
        out
    }
}

/// `dir/name.rhai` -> `dir/name.transcript.json`.
pub fn transcript_path(program: &Path) -> PathBuf {
    program.with_extension("transcript.json")
}

/// Print what each exchange did, to stderr.
pub fn report(t: &Transcript, from: usize) {
    for e in &t.exchanges[from..] {
        let check = match &e.check {
            None => String::new(),
            Some(c) if c.ok => "  program checks".into(),
            Some(c) => format!("  rejected: {}", c.codes.join(", ")),
        };
        let round = if e.round > 0 {
            format!(" (repair round {})", e.round)
        } else {
            String::new()
        };
        eprintln!(
            "  {}{round}: {} + {} tokens{check}",
            e.stage, e.response.usage.prompt_tokens, e.response.usage.completion_tokens
        );
    }
}

pub fn run(what: Generate) -> Result<ExitCode> {
    let prompts = Prompts::bundled()?;
    let (pipeline, task, out, llm, stem, force) = match &what {
        Generate::Controller {
            env,
            task,
            schema,
            feedback,
            template_from,
            out,
            force,
            llm,
        } => {
            let mut req = match schema {
                None => {
                    ControllerRequest::for_env(&prompts, env, task.as_deref(), lingo::envs::schema)?
                }
                Some(s) => ControllerRequest {
                    env: env.clone(),
                    schema: super::load_schema(s)?,
                    task: task
                        .clone()
                        .context("--task is required with --schema: describe the task")?,
                    feedback: None,
                    template_env: None,
                    hints: Vec::new(),
                },
            };
            req.feedback = feedback.clone();
            req.template_env = template_from.clone();
            let stem = file_stem(env);
            (
                "controller",
                Request::Controller(Box::new(req)),
                out,
                llm,
                stem,
                *force,
            )
        }
        Generate::Reward {
            robot,
            instruction,
            coder_only,
            baseline,
            out,
            force,
            llm,
        } => {
            let req = RewardRequest {
                robot: robot.reward_robot(),
                instruction: instruction.trim().to_string(),
                coder_only: *coder_only,
                baseline: *baseline,
            };
            let stem = file_stem(instruction);
            (
                "reward",
                Request::Reward(Box::new(req)),
                out,
                llm,
                stem,
                *force,
            )
        }
    };
    let out = out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{stem}.rhai")));
    let tpath = transcript_path(&out);
    if !force {
        if let Some(p) = [&out, &tpath].into_iter().find(|p| p.exists()) {
            anyhow::bail!(
                "{} exists; pass --force to replace it, or --out another file",
                p.display()
            );
        }
    }
    let (provider, settings) = provider(llm)?;
    let task_json = match &task {
        Request::Controller(r) => r.to_json(),
        Request::Reward(r) => r.to_json(),
    };
    let mut transcript = Transcript::new(pipeline, task_json, provider.describe());
    let result = {
        let mut run = Run {
            provider: provider.as_ref(),
            settings: &settings,
            prompts: &prompts,
            transcript: &mut transcript,
        };
        match &task {
            Request::Controller(r) => generate_controller(&mut run, r),
            Request::Reward(r) => generate_reward(&mut run, r),
        }
    };
    report(&transcript, 0);
    // The transcript is kept whatever happened: it is the audit trail. A
    // failed run's goes beside, so a good program keeps its own.
    let succeeded = result.as_ref().is_ok_and(|r| r.ok);
    let tpath = if succeeded {
        tpath
    } else {
        out.with_extension("failed.transcript.json")
    };
    transcript.save(&tpath)?;
    super::output::note!(
        "  usage: {} prompt + {} completion tokens; transcript: {}",
        transcript.usage.prompt_tokens,
        transcript.usage.completion_tokens,
        tpath.display()
    );
    let repaired: Repaired = result?;
    finish(repaired, &out)
}

enum Request {
    Controller(Box<ControllerRequest>),
    Reward(Box<RewardRequest>),
}

fn finish(r: Repaired, out: &Path) -> Result<ExitCode> {
    if !r.ok {
        eprintln!("{}", r.diagnostics);
        return Err(super::Rejected(format!(
            "{} error(s) left after {} repair round(s); nothing written to {}",
            r.errors,
            r.rounds,
            out.display()
        ))
        .into());
    }
    lingo::llm::write_atomically(out, r.program.as_bytes())
        .with_context(|| format!("writing {}", out.display()))?;
    println!("{}", out.display());
    Ok(ExitCode::SUCCESS)
}
