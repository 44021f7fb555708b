//! `lingo run`: a controller on a Panda task, episode after episode.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use anyhow::{bail, Context, Result};

use lingo::envs::panda::binding::run_episode;
use lingo::envs::panda::env::{ControlMode, PandaEnv, RewardType};
use lingo::envs::panda::task::{Task, TASKS};
use lingo::envs::rlbench::{self, env::RlbenchEnv};
use lingo::runtime::Controller;

use super::args::Format;

/// What `lingo run` was asked for.
pub struct Args<'a> {
    pub controller: &'a Path,
    pub env: &'a str,
    pub episodes: u64,
    pub seed: u64,
    pub dense: bool,
    pub trace: Option<&'a Path>,
    pub plot: Option<&'a Path>,
    pub format: Format,
}

/// An episode that ended in an error instead of success or the time limit.
#[derive(serde::Serialize)]
struct EpisodeFailure {
    episode: u64,
    seed: u64,
    message: String,
}

pub fn run(a: &Args) -> Result<ExitCode> {
    let Args {
        controller,
        env,
        episodes,
        seed,
        dense,
        trace,
        plot,
        format,
    } = *a;
    const PLOTTED: u64 = 10;
    let mut paths: Vec<super::plot::EpisodePaths> = Vec::new();
    // Episode k uses seed + k: the whole range must fit in a u64.
    if seed.checked_add(episodes).is_none() {
        bail!(
            "--seed {seed} with --episodes {episodes} runs past the largest seed ({}); use a seed of at most {}",
            u64::MAX,
            u64::MAX - episodes
        );
    }
    if let Some(task) = rlbench::Task::parse(env) {
        if trace.is_some() || plot.is_some() || dense {
            bail!("--trace, --plot and --dense are for the panda_gym tasks; {} has a sparse reward only", task.name());
        }
        return run_rlbench(task, a);
    }
    let Some(task) = Task::parse(env) else {
        bail!("unknown env `{env}`; `lingo run --list-envs` lists them");
    };
    let schema = lingo::envs::schema(task.schema_name()).expect("bundled");
    let name = super::source_name(controller);
    let checked = super::checked_program(controller, &schema)?;
    let mut c = Controller::from_program(checked.program, &schema)?;
    let reward = if dense {
        RewardType::Dense
    } else {
        RewardType::Sparse
    };
    let mut e = PandaEnv::new(task, reward, ControlMode::EndEffector);
    let mut trace_file = match trace {
        Some(p) => {
            let mut f = std::io::BufWriter::new(
                std::fs::File::create(p).with_context(|| format!("creating {}", p.display()))?,
            );
            writeln!(
                f,
                "episode,seed,step,reward,success,{}",
                lingo::envs::panda::binding::columns(task).join(",")
            )?;
            Some(f)
        }
        None => None,
    };
    let bar = super::output::bar(episodes, "episodes");
    let (mut successes, mut steps_total, mut return_total) = (0u64, 0u64, 0.0);
    let mut failures: Vec<EpisodeFailure> = Vec::new();
    let at = if task.gripper_free() { 7 } else { 6 };
    for k in 0..episodes {
        let mut ep = super::plot::EpisodePaths::default();
        let record = plot.is_some() && k < PLOTTED;
        let mut trace_error = None;
        let mut n = 0;
        let result = run_episode(&mut c, &mut e, seed + k, |obs, step| {
            if record {
                let o = &obs.observation;
                ep.gripper.push([o[0], o[1], o[2]]);
                for (n, chunk) in o[at..].chunks(12).enumerate() {
                    if ep.objects.len() <= n {
                        ep.objects.push(Vec::new());
                    }
                    ep.objects[n].push([chunk[0], chunk[1], chunk[2]]);
                }
                ep.goals = obs
                    .desired_goal
                    .chunks(3)
                    .map(|g| [g[0], g[1], g[2]])
                    .collect();
            }
            if let (Some(f), Some(r)) = (trace_file.as_mut(), step) {
                let cols: Vec<String> = obs
                    .observation
                    .iter()
                    .chain(&obs.desired_goal)
                    .chain(r.output)
                    .map(|v| format!("{v:.6}"))
                    .collect();
                n += 1;
                if let Err(err) = writeln!(
                    f,
                    "{k},{},{n},{},{},{}",
                    seed + k,
                    r.step.reward,
                    u8::from(r.step.info.is_success),
                    cols.join(",")
                ) {
                    trace_error.get_or_insert(err);
                }
            }
        });
        if let Some(err) = trace_error {
            return Err(err).context("writing the trace");
        }
        match result {
            Ok(episode) => {
                super::output::detail!(
                    "episode {k} (seed {}): {} after {} steps, return {:.2}",
                    seed + k,
                    if episode.success {
                        "success"
                    } else {
                        "no success"
                    },
                    episode.steps,
                    episode.ret
                );
                successes += u64::from(episode.success);
                steps_total += episode.steps as u64;
                return_total += episode.ret;
                ep.success = episode.success;
            }
            Err(err) => {
                steps_total += e.steps() as u64;
                bar.suspend(|| eprintln!("error: episode {k} (seed {}), {err}", seed + k));
                ep.failed = true;
                failures.push(EpisodeFailure {
                    episode: k,
                    seed: seed + k,
                    message: err.to_string(),
                });
            }
        }
        if record {
            paths.push(ep);
        }
        bar.set_message(format!("success {:.2}", successes as f64 / (k + 1) as f64));
        bar.inc(1);
    }
    bar.finish_and_clear();
    if let Some(mut f) = trace_file {
        f.flush().context("writing the trace")?;
    }
    let n = episodes.max(1) as f64;
    let drawn = match plot {
        Some(p) => {
            let title = format!("{} on {}", super::short_name(&name), task.env_name());
            Some(super::plot::draw(p, &title, &paths)?)
        }
        None => None,
    };
    let summary = Summary {
        controller: name,
        env: task.env_name(),
        episodes,
        first_seed: seed,
        success_rate: successes as f64 / n,
        mean_length: steps_total as f64 / n,
        mean_return: return_total / n,
        errors: failures,
        trace: trace.map(|p| p.display().to_string()),
        plot: plot.map(|p| p.display().to_string()),
    };
    report(&summary, format)?;
    if format == Format::Human {
        if let (Some(p), Some(labelled)) = (plot, drawn) {
            super::output::note!(
                "paths of {} episode(s) drawn in {}{}",
                paths.len(),
                p.display(),
                if labelled {
                    ""
                } else {
                    " (no system font found, so without labels)"
                }
            );
        }
    }
    if !summary.errors.is_empty() {
        return Err(super::Rejected(format!(
            "{} of {episodes} episode(s) ended in an error",
            summary.errors.len()
        ))
        .into());
    }
    Ok(ExitCode::SUCCESS)
}

/// Print a run's result.
fn report(summary: &Summary, format: Format) -> Result<()> {
    match format {
        Format::Json => println!("{}", serde_json::to_string_pretty(summary)?),
        Format::Human => println!(
            "{} on {}: success rate {:.3} over {} episodes (seeds {}..{}), mean episode length {:.1}, mean return {:.2}{}",
            summary.controller,
            summary.env,
            summary.success_rate,
            summary.episodes,
            summary.first_seed,
            summary.first_seed + summary.episodes,
            summary.mean_length,
            summary.mean_return,
            match summary.errors.len() {
                0 => String::new(),
                k => format!(", {k} episode(s) ended by an error"),
            }
        ),
    }
    Ok(())
}

/// `lingo run`'s result, as text or JSON.
#[derive(serde::Serialize)]
struct Summary {
    controller: String,
    env: &'static str,
    episodes: u64,
    first_seed: u64,
    success_rate: f64,
    mean_length: f64,
    mean_return: f64,
    errors: Vec<EpisodeFailure>,
    trace: Option<String>,
    plot: Option<String>,
}

/// `lingo run --list-envs`: every env, its schema, step limit and what
/// counts as success.
pub fn list_envs(format: Format) -> Result<ExitCode> {
    #[derive(serde::Serialize)]
    struct Env {
        env: &'static str,
        family: &'static str,
        schema: &'static str,
        max_steps: usize,
        success: String,
    }
    let mut envs: Vec<Env> = TASKS
        .iter()
        .map(|t| Env {
            env: t.env_name(),
            family: "panda_gym",
            schema: t.schema_name(),
            max_steps: t.max_steps(),
            success: format!(
                "the achieved goal within {} m of the desired goal",
                t.threshold()
            ),
        })
        .collect();
    envs.extend(rlbench::TASKS.iter().map(|t| Env {
        env: t.name(),
        family: "rlbench",
        schema: t.schema_name(),
        max_steps: t.max_steps(),
        success: t.success_condition().to_string(),
    }));
    match format {
        Format::Json => println!("{}", serde_json::to_string_pretty(&envs)?),
        Format::Human => {
            for e in &envs {
                println!(
                    "{:<22} {:<10} {:<30} {:>3} steps  solved when {}",
                    e.env, e.family, e.schema, e.max_steps, e.success
                );
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// `lingo run` on an RLBench-style task: success rate and episode length.
fn run_rlbench(task: rlbench::Task, a: &Args) -> Result<ExitCode> {
    let schema = lingo::envs::schema(task.schema_name()).expect("bundled");
    let name = super::source_name(a.controller);
    let checked = super::checked_program(a.controller, &schema)?;
    let mut c = Controller::from_program(checked.program, &schema)?;
    let mut env = RlbenchEnv::new(task);
    let bar = super::output::bar(a.episodes, "episodes");
    let (mut successes, mut steps_total) = (0u64, 0u64);
    let mut failures: Vec<EpisodeFailure> = Vec::new();
    for k in 0..a.episodes {
        let seed = a.seed + k;
        match rlbench::env::run_episode(&mut c, &mut env, seed) {
            Ok(e) => {
                super::output::detail!(
                    "episode {k} (seed {seed}): {} after {} steps",
                    if e.success { "success" } else { "no success" },
                    e.steps
                );
                successes += u64::from(e.success);
                steps_total += e.steps as u64;
            }
            Err(err) => {
                steps_total += env.steps() as u64;
                bar.suspend(|| eprintln!("error: episode {k} (seed {seed}), {err}"));
                failures.push(EpisodeFailure {
                    episode: k,
                    seed,
                    message: err.to_string(),
                });
            }
        }
        bar.set_message(format!("success {:.2}", successes as f64 / (k + 1) as f64));
        bar.inc(1);
    }
    bar.finish_and_clear();
    let n = a.episodes.max(1) as f64;
    let summary = Summary {
        controller: name,
        env: task.name(),
        episodes: a.episodes,
        first_seed: a.seed,
        success_rate: successes as f64 / n,
        mean_length: steps_total as f64 / n,
        // RLBench's reward is 1 on the solving step and 0 otherwise.
        mean_return: successes as f64 / n,
        errors: failures,
        trace: None,
        plot: None,
    };
    report(&summary, a.format)?;
    if !summary.errors.is_empty() {
        return Err(super::Rejected(format!(
            "{} of {} episode(s) ended in an error",
            summary.errors.len(),
            a.episodes
        ))
        .into());
    }
    Ok(ExitCode::SUCCESS)
}
