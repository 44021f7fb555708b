//! `lingo mpc`: reward programs on a MuJoCo robot under model-predictive
//! control (predictive sampling or iLQG), with a trajectory, plots and an
//! optional success check.

use std::path::Path;
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use std::ops::ControlFlow;

use lingo::envs::mujoco::{tasks, MujocoRobot, Trajectory};
use lingo::envs::Robot;
use lingo::mpc::{run_programs, run_realtime, PlannerSettings};
use lingo::runtime::{Plan, RewardProgram};

use super::args::Format;
use super::plot::{draw_time_series, Panel, XAxis};

pub struct Args<'a> {
    pub robot: Option<Robot>,
    pub rewards: &'a [std::path::PathBuf],
    pub baseline: Option<&'a Path>,
    pub profile: lingo::envs::mujoco::RewardProfile,
    pub seconds: Option<f64>,
    pub seed: u64,
    pub task: Option<&'a str>,
    pub planner: Option<&'a Path>,
    pub out: &'a Path,
    pub video: Option<&'a Path>,
    pub frames: usize,
    pub fps: f64,
    pub format: Format,
    pub realtime: bool,
}

/// The task named on the command line, with a "did you mean" for a typo.
pub(crate) fn find_task(name: &str) -> Result<&'static tasks::Task> {
    if let Some(t) = tasks::task(name) {
        return Ok(t);
    }
    let close = tasks::all()
        .map(|t| (strsim::damerau_levenshtein(name, t.name), t.name))
        .filter(|(d, n)| *d <= (n.len() / 3).max(2))
        .min();
    match close {
        Some((_, n)) => bail!(
            "unknown task `{name}`; did you mean `{n}`? (`lingo mpc --list-tasks` names them all)"
        ),
        None => bail!("unknown task `{name}`; `lingo mpc --list-tasks` names them"),
    }
}

pub fn list_tasks() -> Result<ExitCode> {
    for t in tasks::all() {
        let mut planner = if t.planner.is_empty() {
            String::new()
        } else {
            format!(" (planner: {})", t.planner.replace('\n', ", "))
        };
        if let Some(after) = t.after {
            planner.push_str(&format!(" (after: {after})"));
        }
        println!(
            "{:24} {:12} {}{planner}",
            t.name,
            t.robot.name(),
            t.instruction
        );
    }
    Ok(ExitCode::SUCCESS)
}

pub fn run(a: &Args) -> Result<ExitCode> {
    let task = a.task.map(find_task).transpose()?;
    let robot_kind = match (a.robot, task) {
        (Some(r), Some(t)) if t.robot != r => {
            bail!(
                "task `{}` is a {} task, not a {} one",
                t.name,
                t.robot.name(),
                r.name()
            )
        }
        (Some(r), _) => r,
        (None, Some(t)) => t.robot,
        (None, None) => bail!("give --robot, or --task (which implies its robot)"),
    };
    let robot = robot_kind.simulation_with(a.profile);
    if let Some(path) = a.video {
        is_mp4(path, a.fps)?;
    }
    let schema = match a.baseline {
        Some(_) => robot_kind.baseline_schema(),
        None => robot.schema(),
    };
    // The programs: the files given, else the task's own.
    let mut sources: Vec<(String, String)> = Vec::new();
    if let Some(path) = a.baseline {
        sources.push((super::source_name(path), super::read_text(path)?));
    }
    for path in a.rewards {
        sources.push((super::source_name(path), super::read_text(path)?));
    }
    if sources.is_empty() {
        let Some(t) = task else {
            bail!("give --reward FILE, or --task NAME to run the task's bundled program");
        };
        let (path, text) = t.bundled(a.profile);
        super::output::note!("reward: the task's bundled program, {path}");
        sources.push((path, text.to_string()));
    }
    let mut plans: Vec<Plan> = Vec::new();
    // A follow-up task plays its previous turn first.
    if let Some(t) = task.filter(|t| t.after.is_some()) {
        if a.baseline.is_some() {
            bail!(
                "{} follows {}, a reward program's turn, which a baseline run cannot play first",
                t.name,
                t.after.unwrap_or_default()
            );
        }
        super::output::note!(
            "previous turn: the bundled program of {}, before the program under test",
            t.after.unwrap_or_default()
        );
        plans.extend(t.previous_plans(a.profile)?);
    }
    let mut baseline = None;
    for (name, text) in &sources {
        let checked = super::checked_source(name, text, &schema)?;
        if a.baseline.is_some() {
            // Run where it is called, so nothing to collect beforehand.
            baseline = Some(checked.source.clone());
            continue;
        }
        let spec = RewardProgram::from_program(checked.program, &schema)?.run()?;
        if spec.plans.is_empty() {
            return Err(super::Rejected(format!(
                "{name} never calls execute_plan, so there is nothing to run"
            ))
            .into());
        }
        plans.extend(spec.plans);
    }
    if let Some(overlay) = PlannerSettings::profile_overlay(robot_kind, a.profile) {
        super::output::note!(
            "planner: the {} layer's settings ({})",
            a.profile.name(),
            overlay.replace('\n', ", ")
        );
    }
    let mut settings = match task {
        Some(t) => {
            if !t.planner.is_empty() {
                super::output::note!(
                    "planner: the task's settings ({})",
                    t.planner.replace('\n', ", ")
                );
            }
            PlannerSettings::for_task_with(t, a.profile)?
        }
        None => PlannerSettings::for_profile(robot_kind, a.profile),
    };
    if let Some(p) = a.planner {
        let text =
            std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
        settings = settings
            .with_toml(&text)
            .with_context(|| format!("in {}", p.display()))?;
    }
    let total = match (a.seconds, task, &baseline) {
        (Some(s), _, _) => s,
        (None, Some(t), Some(_)) => lingo::mpc::baseline::episode_seconds(t)?,
        _ => plans.iter().map(|p| p.duration).sum(),
    };
    // Tenths of a simulated second: the bar's ETA is wall time per
    // simulated time, which is what a person waiting wants.
    let bar = super::output::bar((total * 10.0).round() as u64, "× 0.1 s simulated");
    super::interrupt::install();
    let progress = |t: f64| {
        bar.set_position((t * 10.0) as u64);
        if super::interrupt::requested() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    };
    let (traj, stats) = if let (Some(program), Some(t)) = (&baseline, task) {
        let run = lingo::mpc::baseline::run_baseline(t, program, total, &settings, a.seed)?;
        if let Some(why) = &run.stopped {
            super::output::note!("the baseline program stopped early: {why}");
        }
        (run.trajectory, run.stats)
    } else if a.realtime {
        run_realtime(robot, &plans, a.seconds, &settings, a.seed, progress)?
    } else {
        run_programs(robot, &plans, a.seconds, &settings, a.seed, progress)?
    };
    bar.finish_and_clear();
    if stats.stopped {
        super::output::note!(
            "interrupted at {:.2} s simulated; writing what was simulated so far",
            stats.simulated
        );
    }

    std::fs::create_dir_all(a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let csv = a.out.join("trajectory.csv");
    std::fs::write(&csv, traj.to_csv()).with_context(|| format!("writing {}", csv.display()))?;
    let png = a.out.join("plot.png");
    let times = traj.times();
    let series = |names: &[&str]| -> Vec<(String, Vec<(f64, f64)>)> {
        names
            .iter()
            .filter_map(|n| {
                traj.metric(n)
                    .ok()
                    .map(|v| (n.to_string(), times.iter().copied().zip(v).collect()))
            })
            .collect()
    };
    let mut panels: Vec<Panel> = robot
        .plot_panels()
        .into_iter()
        .map(|(title, names)| Panel {
            title: title.into(),
            series: series(&names),
        })
        .collect();
    let term_series = traj
        .term_names
        .iter()
        .enumerate()
        .map(|(i, n)| {
            (
                n.clone(),
                traj.rows
                    .iter()
                    .filter_map(|r| r.terms[i].map(|v| (r.time, v)))
                    .collect(),
            )
        })
        .collect();
    panels.push(Panel {
        title: "weighted reward terms".into(),
        series: term_series,
    });
    let title = match task {
        Some(t) => format!("lingo mpc: {} on the {}", t.name, robot.name()),
        None => format!(
            "lingo mpc: {} on the {}",
            sources
                .iter()
                .map(|(n, _)| super::short_name(n))
                .collect::<Vec<_>>()
                .join(", "),
            robot.name()
        ),
    };
    let x = XAxis {
        desc: "time (s)",
        integer: false,
    };
    draw_time_series(&png, &title, &x, &panels)?;

    let verdict = match task {
        // An interrupted run is not judged: it did not run its course.
        Some(t) if !stats.stopped => Some((t, t.check(&traj)?)),
        _ => None,
    };
    let wall = stats.wall.as_secs_f64().max(1e-9);
    let final_metrics: Vec<(String, f64)> = traj
        .rows
        .last()
        .map(|r| {
            traj.metric_names
                .iter()
                .cloned()
                .zip(r.metrics.iter().copied())
                .collect()
        })
        .unwrap_or_default();
    match a.format {
        Format::Json => {
            let value = serde_json::json!({
                "robot": robot.name(),
                "profile": robot.profile().name(),
                "programs": sources.iter().map(|(n, _)| n).collect::<Vec<_>>(),
                "seed": a.seed,
                "simulated_s": stats.simulated,
                "wall_s": stats.wall.as_secs_f64(),
                "real_time_factor": stats.real_time_factor(),
                "iterations": stats.iterations,
                "iterations_per_simulated_s": stats.iterations_per_simulated_second(),
                "realtime": a.realtime,
                "max_lag_s": stats.max_lag,
                "rollout_steps_per_s": stats.rollout_steps as f64 / wall,
                "interrupted": stats.stopped,
                "final": final_metrics.iter().map(|(n, v)| (n.clone(), serde_json::json!(v))).collect::<serde_json::Map<String, serde_json::Value>>(),
                "trajectory": csv.display().to_string(),
                "plot": png.display().to_string(),
                "task": verdict.as_ref().map(|(t, v)| serde_json::json!({
                    "name": t.name, "measured": v.measured, "success": v.success,
                })),
            });
            println!("{}", serde_json::to_string_pretty(&value)?);
        }
        Format::Human => {
            println!(
                "{} s simulated in {:.1} s (real-time factor {:.2}), {} planning iterations ({:.1}/s), {:.0} rollout steps/s",
                stats.simulated.round_to(2),
                stats.wall.as_secs_f64(),
                stats.real_time_factor(),
                stats.iterations,
                stats.iterations as f64 / wall,
                stats.rollout_steps as f64 / wall,
            );
            if let Some(lag) = stats.max_lag {
                println!(
                    "real time: {:.1} planning iterations per simulated second; the simulation lagged the clock by at most {:.3} s",
                    stats.iterations_per_simulated_second(),
                    lag
                );
            }
            if !final_metrics.is_empty() {
                let shown: Vec<String> = final_metrics
                    .iter()
                    .map(|(n, v)| format!("{n} {v:.3}"))
                    .collect();
                println!("final: {}", shown.join(", "));
            }
            if let Some((t, v)) = &verdict {
                println!("task {}: {}", t.name, v.measured);
                println!("success: {}", if v.success { "yes" } else { "no" });
            }
        }
    }
    super::output::note!("wrote {} and {}", csv.display(), png.display());
    if let Some(path) = a.video {
        write_video(robot, &traj, path, a.frames, a.fps)?;
    }
    if stats.stopped {
        return Ok(ExitCode::from(super::interrupt::EXIT));
    }
    if let Some((t, v)) = verdict {
        if !v.success {
            return Err(super::Rejected(format!("task {}: the check failed", t.name)).into());
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Whether `--video` asks for an MP4 (or a contact sheet); checked before
/// the run, so a typo does not cost the planning time.
fn is_mp4(path: &Path, fps: f64) -> Result<bool> {
    if !(fps.is_finite() && fps > 0.0) {
        bail!("--fps must be positive");
    }
    match path.extension().and_then(|e| e.to_str()) {
        Some("png") => Ok(false),
        Some("mp4") => Ok(true),
        _ => bail!(
            "--video {}: give a .png (contact sheet) or .mp4 path",
            path.display()
        ),
    }
}

/// `--video`: a contact sheet (.png) or an MP4. The run's results are
/// already written, so a machine without a renderer loses nothing else.
pub(crate) fn write_video(
    robot: &dyn MujocoRobot,
    traj: &Trajectory,
    path: &Path,
    frames: usize,
    fps: f64,
) -> Result<()> {
    use lingo::mpc::video;
    let mp4 = is_mp4(path, fps)?;
    let picks = if mp4 {
        video::at_rate(traj, fps)
    } else {
        video::evenly_spaced(traj, frames)
    };
    let shot = video::render(robot, traj, &picks, video::VideoSettings::default())?;
    if mp4 {
        video::write_mp4(&shot, fps, path)?;
    } else {
        video::write_contact_sheet(&shot, 4, path)?;
    }
    super::output::note!(
        "wrote {} ({} frames from t = {:.2} s to {:.2} s)",
        path.display(),
        shot.pixels.len(),
        shot.times.first().copied().unwrap_or(0.0),
        shot.times.last().copied().unwrap_or(0.0)
    );
    Ok(())
}

trait Round {
    fn round_to(self, digits: i32) -> f64;
}

impl Round for f64 {
    fn round_to(self, digits: i32) -> f64 {
        let f = 10f64.powi(digits);
        (self * f).round() / f
    }
}
