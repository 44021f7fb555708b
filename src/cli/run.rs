//! `lingo run`: a controller on a Panda task, episode after episode.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};

use lingo::envs::panda::binding::run_episode;
use lingo::envs::panda::env::{ControlMode, PandaEnv, RewardType};
use lingo::envs::panda::task::Task;
use lingo::runtime::Controller;

pub fn run(
    controller: &Path,
    env: &str,
    episodes: u64,
    seed: u64,
    dense: bool,
    trace: Option<&Path>,
    plot: Option<&Path>,
) -> Result<ExitCode> {
    const PLOTTED: u64 = 10;
    let mut paths: Vec<super::plot::EpisodePaths> = Vec::new();
    let Some(task) = Task::parse(env) else {
        bail!("unknown env `{env}`; choose PandaReach, PandaPush, PandaSlide, PandaPickAndPlace or PandaStack");
    };
    // Episode k uses seed + k: the whole range must fit in a u64.
    if seed.checked_add(episodes).is_none() {
        bail!(
            "--seed {seed} with --episodes {episodes} runs past the largest seed ({}); use a seed of at most {}",
            u64::MAX,
            u64::MAX - episodes
        );
    }
    let schema = lingo::envs::schema(task.schema_name()).expect("bundled");
    let name = controller.display().to_string();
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
                "episode,step,reward,success,observation...,desired_goal..."
            )?;
            Some(f)
        }
        None => None,
    };
    let bar = ProgressBar::new(episodes);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} episodes, {msg} [{elapsed}]")
            .expect("a valid template"),
    );
    let (mut successes, mut steps_total, mut return_total, mut errors) = (0u64, 0u64, 0.0, 0u64);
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
            if let (Some(f), Some(s)) = (trace_file.as_mut(), step) {
                let cols: Vec<String> = obs
                    .observation
                    .iter()
                    .chain(&obs.desired_goal)
                    .map(|v| format!("{v:.6}"))
                    .collect();
                n += 1;
                if let Err(err) = writeln!(
                    f,
                    "{k},{n},{},{},{}",
                    s.reward,
                    u8::from(s.info.is_success),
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
                successes += u64::from(episode.success);
                steps_total += episode.steps as u64;
                return_total += episode.ret;
                ep.success = episode.success;
            }
            Err(err) => {
                errors += 1;
                steps_total += e.steps() as u64;
                bar.suspend(|| eprintln!("episode {k}, {err}"));
            }
        }
        if record {
            paths.push(ep);
        }
        bar.set_message(format!("success {:.2}", successes as f64 / (k + 1) as f64));
        bar.inc(1);
    }
    bar.finish_and_clear();
    let n = episodes.max(1) as f64;
    println!(
        "{} on {}: success rate {:.3} over {episodes} episodes (seeds {seed}..{}), mean episode length {:.1}, mean return {:.2}{}",
        name,
        task.env_name(),
        successes as f64 / n,
        seed + episodes,
        steps_total as f64 / n,
        return_total / n,
        if errors > 0 { format!(", {errors} episode(s) ended by an error") } else { String::new() }
    );
    if let Some(p) = plot {
        let labelled = super::plot::draw(p, &format!("{name} on {}", task.env_name()), &paths)?;
        println!(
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
    Ok(ExitCode::SUCCESS)
}
