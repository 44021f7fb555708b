//! `lingo chat`: one instruction per line, each turn's reward checked,
//! repaired and compiled before the next.

use std::io::BufRead;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};

use super::args::{LlmArgs, RobotArg};
use super::generate::{provider, report};
use std::ops::ControlFlow;

use lingo::envs::mujoco::{Data, MujocoRobot};
use lingo::envs::Robot;
use lingo::llm::{ChatSession, Prompts, Run, Transcript};
use lingo::mpc::realtime::run_realtime_from;
use lingo::mpc::PlannerSettings;
use lingo::runtime::{Plan, RewardProgram};
use mujoco_rs::prelude::{MjData, MjModel};

pub fn run(
    robot_arg: RobotArg,
    coder_only: bool,
    transcript_path: Option<PathBuf>,
    // `Some` to simulate each turn, with the directory for its contact
    // sheets when asked for.
    simulate: Option<Option<PathBuf>>,
    profile: lingo::envs::mujoco::RewardProfile,
    llm: &LlmArgs,
) -> Result<ExitCode> {
    let robot = robot_arg.reward_robot();
    // MuJoCo's model only when it is used.
    let model = simulate
        .is_some()
        .then(|| robot_arg.0.simulation().load())
        .transpose()?;
    let mut world = model
        .as_ref()
        .map(|m| World::new(robot_arg.0, profile, m, simulate.clone().flatten()));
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
                if let Some(plans) = execute(&r.program, session.schema()) {
                    if let Some(world) = world.as_mut() {
                        if let Err(e) = world.run(&plans) {
                            failures += 1;
                            eprintln!("error: {}", super::render_error(&e));
                        }
                    }
                }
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

/// Compile the turn's program and show the plans it sets up.
fn execute(program: &str, schema: &lingo::lang::schema::Schema) -> Option<Vec<Plan>> {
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
            Some(spec.plans)
        }
        Err(e) => {
            eprintln!("error: {e}");
            None
        }
    }
}

/// The robot a `--simulate` session moves: one simulation for the whole
/// conversation, so every turn starts where the last one ended.
struct World<'m> {
    robot: &'static dyn MujocoRobot,
    model: &'m MjModel,
    data: Data<'m>,
    settings: PlannerSettings,
    turn: u64,
    sheets: Option<PathBuf>,
}

impl<'m> World<'m> {
    fn new(
        kind: Robot,
        profile: lingo::envs::mujoco::RewardProfile,
        model: &'m MjModel,
        sheets: Option<PathBuf>,
    ) -> Self {
        let robot = kind.simulation_with(profile);
        let mut data = MjData::new(model);
        robot.reset(model, &mut data, 0);
        World {
            robot,
            model,
            data,
            settings: PlannerSettings::for_profile(kind, profile),
            turn: 0,
            sheets,
        }
    }

    /// Run `plans` in real time from the current state, and say how it
    /// went.
    fn run(&mut self, plans: &[Plan]) -> Result<()> {
        // The controls in force hold the pose until the first plan is ready.
        let initial = if self.turn == 0 {
            self.robot.initial_controls(self.model)?
        } else {
            self.data.ctrl().to_vec()
        };
        self.turn += 1;
        super::interrupt::install();
        let (traj, stats) = run_realtime_from(
            self.robot,
            self.model,
            &mut self.data,
            &initial,
            plans,
            None,
            &self.settings,
            self.turn,
            |_| {
                if super::interrupt::requested() {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            },
        )?;
        println!(
            "simulated {:.2} s in real time ({:.1} planning iterations per simulated second){}",
            stats.simulated,
            stats.iterations_per_simulated_second(),
            if stats.stopped { ", interrupted" } else { "" }
        );
        if let Some(row) = traj.rows.last() {
            let shown: Vec<String> = traj
                .metric_names
                .iter()
                .zip(&row.metrics)
                .map(|(n, v)| format!("{n} {v:.3}"))
                .collect();
            println!("now: {}", shown.join(", "));
        }
        if let Some(dir) = &self.sheets {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
            let path = dir.join(format!("turn-{}.png", self.turn));
            // A machine without a renderer still gets the turn's results.
            if let Err(e) = super::mpc::write_video(self.robot, &traj, &path, 8, 25.0) {
                super::output::note!(
                    "no contact sheet for turn {}: {}",
                    self.turn,
                    super::render_error(&e)
                );
            }
        }
        Ok(())
    }
}
