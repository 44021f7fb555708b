//! `lingo chat`: one instruction per line, each turn's reward checked,
//! repaired and compiled before the next.

use std::io::BufRead;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;

use super::args::{LlmArgs, RobotArg};
use super::generate::{provider, report};
use lingo::llm::{ChatSession, Prompts, Run, Transcript};
use lingo::runtime::RewardProgram;

pub fn run(
    robot: RobotArg,
    coder_only: bool,
    transcript_path: Option<PathBuf>,
    llm: &LlmArgs,
) -> Result<ExitCode> {
    let robot = robot.reward_robot();
    let prompts = Prompts::bundled()?;
    let (provider, settings) = provider(llm)?;
    let path = transcript_path
        .unwrap_or_else(|| PathBuf::from(format!("chat_{}.transcript.json", robot.key)));
    let mut transcript = Transcript::new(
        "chat",
        lingo::llm::chat_task(&robot, coder_only),
        provider.describe(),
    );
    let mut session = {
        let mut run = Run {
            provider: provider.as_ref(),
            settings: &settings,
            prompts: &prompts,
            transcript: &mut transcript,
        };
        ChatSession::new(&mut run, robot.clone(), coder_only)?
    };
    eprintln!(
        "lingo chat with the {}: one instruction per line; /quit to end. Transcript: {}",
        robot.key,
        path.display()
    );
    let mut failures = 0;
    let mut turns = 0;
    for line in std::io::stdin().lock().lines() {
        let line = line?;
        let instruction = line.trim();
        if instruction.is_empty() {
            continue;
        }
        if matches!(instruction, "/quit" | "/exit") {
            break;
        }
        turns += 1;
        println!("## turn {turns}: {instruction}");
        let before = transcript.exchanges.len();
        let result = {
            let mut run = Run {
                provider: provider.as_ref(),
                settings: &settings,
                prompts: &prompts,
                transcript: &mut transcript,
            };
            session.turn(&mut run, instruction)
        };
        report(&transcript, before);
        transcript.save(&path)?;
        match result {
            // Failures are diagnostics: stderr, as in every subcommand.
            Err(e) => {
                failures += 1;
                eprintln!("error: {}", super::render_error(&anyhow::Error::from(e)));
                eprintln!("(the session continues; the failed turn is forgotten)");
            }
            Ok(r) if !r.ok => {
                failures += 1;
                eprintln!("{}", r.diagnostics);
                eprintln!(
                    "error: the program still has {} error(s) after {} repair round(s)",
                    r.errors, r.rounds
                );
            }
            Ok(r) => {
                println!("```rhai\n{}\n```", r.program.trim_end());
                execute(&r.program, session.schema());
            }
        }
    }
    transcript.save(&path)?;
    eprintln!(
        "{turns} turn(s), {failures} failed; {} prompt + {} completion tokens",
        transcript.usage.prompt_tokens, transcript.usage.completion_tokens
    );
    Ok(if failures == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// Compile the turn's program and show the plan it sets up. The MuJoCo
/// planner that would execute it is not part of this build.
fn execute(program: &str, schema: &lingo::lang::schema::Schema) {
    match RewardProgram::compile(program, schema).and_then(|p| p.run()) {
        Ok(spec) => {
            for (i, plan) in spec.plans.iter().enumerate() {
                let terms: Vec<&str> = plan.terms.iter().map(|t| t.function.as_str()).collect();
                println!(
                    "plan {}: {:.1} s with {}",
                    i + 1,
                    plan.duration,
                    if terms.is_empty() {
                        "the default terms".to_string()
                    } else {
                        terms.join(", ")
                    }
                );
            }
            println!("(compiled; no MPC planner in this build, so the plan is not executed)");
        }
        Err(e) => eprintln!("error: {e}"),
    }
}
