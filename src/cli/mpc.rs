//! `lingo mpc`: reward programs on a MuJoCo robot under model-predictive
//! control (predictive sampling or iLQG), with a trajectory, plots and an
//! optional success check.

use std::path::Path;
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};

use lingo::envs::mujoco::{tasks, MujocoRobot, Trajectory};
use lingo::envs::Robot;
use lingo::mpc::{run_programs, PlannerSettings};
use lingo::runtime::{Plan, RewardProgram};

use super::plot::{draw_time_series, Panel};

pub struct Args<'a> {
    pub robot: Robot,
    pub rewards: &'a [std::path::PathBuf],
    pub seconds: Option<f64>,
    pub seed: u64,
    pub task: Option<&'a str>,
    pub planner: Option<&'a Path>,
    pub out: &'a Path,
    pub video: Option<&'a Path>,
    pub frames: usize,
    pub fps: f64,
}

pub fn list_tasks() -> Result<ExitCode> {
    for t in tasks::all() {
        let planner = if t.planner.is_empty() {
            String::new()
        } else {
            format!(" (planner: {})", t.planner.replace('\n', ", "))
        };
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
    let robot = a.robot.simulation();
    let task = match a.task {
        Some(name) => match tasks::task(name) {
            Some(t) if t.robot == a.robot => Some(t),
            Some(_) => bail!("task `{name}` is not a {} task", robot.name()),
            None => bail!("unknown task `{name}`; `lingo mpc --list-tasks` names them"),
        },
        None => None,
    };
    if let Some(path) = a.video {
        is_mp4(path, a.fps)?;
    }
    let schema = robot.schema();
    let mut plans: Vec<Plan> = Vec::new();
    for path in a.rewards {
        let name = path.display().to_string();
        let checked = super::checked_program(path, &schema)?;
        let spec = RewardProgram::from_program(checked.program, &schema)?.run()?;
        if spec.plans.is_empty() {
            bail!("{name} never calls execute_plan, so there is nothing to run");
        }
        plans.extend(spec.plans);
    }
    let mut settings = match task {
        Some(t) if !t.planner.is_empty() => {
            println!(
                "planner: the task's settings ({})",
                t.planner.replace('\n', ", ")
            );
            PlannerSettings::for_task(t)?
        }
        _ => PlannerSettings::for_robot(a.robot),
    };
    if let Some(p) = a.planner {
        let text =
            std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
        settings = settings
            .with_toml(&text)
            .with_context(|| format!("in {}", p.display()))?;
    }
    let total = a
        .seconds
        .unwrap_or_else(|| plans.iter().map(|p| p.duration).sum());
    let bar = ProgressBar::new((total * 1000.0).round() as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {msg} [{elapsed_precise}]")
            .expect("a valid template"),
    );
    let (traj, stats) = run_programs(robot, &plans, a.seconds, &settings, a.seed, |t| {
        bar.set_position((t * 1000.0) as u64);
        bar.set_message(format!("{t:.2} / {total:.2} s simulated"));
    })?;
    bar.finish_and_clear();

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
    draw_time_series(
        &png,
        &format!("lingo mpc: {}", robot.name()),
        "time (s)",
        &panels,
    )?;

    let last = traj.rows.last();
    println!(
        "{} s simulated in {:.1} s (real-time factor {:.2}), {} planning iterations ({:.1}/s), {:.0} rollout steps/s",
        stats.simulated.round_to(2),
        stats.wall.as_secs_f64(),
        stats.real_time_factor(),
        stats.iterations,
        stats.iterations as f64 / stats.wall.as_secs_f64().max(1e-9),
        stats.rollout_steps as f64 / stats.wall.as_secs_f64().max(1e-9),
    );
    if let Some(r) = last {
        let shown: Vec<String> = traj
            .metric_names
            .iter()
            .zip(&r.metrics)
            .map(|(n, v)| format!("{n} {v:.3}"))
            .collect();
        println!("final: {}", shown.join(", "));
    }
    println!("wrote {} and {}", csv.display(), png.display());
    if let Some(path) = a.video {
        write_video(robot, &traj, path, a.frames, a.fps)?;
    }
    if let Some(t) = task {
        let v = t.check(&traj)?;
        println!("task {}: {}", t.name, v.measured);
        println!("success: {}", if v.success { "yes" } else { "no" });
        if !v.success {
            return Ok(ExitCode::from(1));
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
fn write_video(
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
    println!(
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
