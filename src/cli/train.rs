//! `lingo train`, `lingo eval` and `lingo experiment sample-efficiency`.

use std::ops::ControlFlow;
use std::path::Path;
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};

use super::args::{AlgoArg, Format, TrainArgs, TrainKnobs};
use super::plot::{draw_bands, draw_time_series, Band, Panel, XAxis};
use super::train_env::{TrainEnv, TrainTask};
use lingo::rl::config::{Algo, TrainConfig};
use lingo::rl::experiment;
use lingo::rl::shield::Shield;
use lingo::rl::teacher::Teacher;
use lingo::rl::trainer::{evaluate_with, EvalPoint, Event, Stopped};
use lingo::rl::Trainer;

use lingo::rl::experiment::CHECKPOINT;
const META: &str = "run.toml";
const CONTROLLER_COPY: &str = "controller.rhai";
const SHIELD_COPY: &str = "shield.rhai";

/// What a run directory says about its env (the trainer holds the rest).
#[derive(Serialize, Deserialize)]
struct RunMeta {
    env: String,
    algo: String,
    dense: bool,
    /// For the reader; the checkpoint holds the configuration in force.
    config: Option<TrainConfig>,
}

fn set_threads(threads: Option<usize>) -> Result<()> {
    if let Some(n) = threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build_global()
            .context("setting the thread count")?;
    }
    Ok(())
}

/// The training configuration for `algo` on `task` with the command
/// line's changes.
fn config(
    task: TrainTask,
    algo: Algo,
    steps: u64,
    seed: u64,
    k: &TrainKnobs,
) -> Result<TrainConfig> {
    let mut cfg = TrainConfig::for_env(algo, task.name())?;
    cfg.steps = steps;
    cfg.seed = seed;
    cfg.eval_every = k.eval_every;
    cfg.eval_episodes = k.eval_episodes;
    cfg.checkpoint_every = k.checkpoint_every;
    cfg.td3.hidden = k.hidden.clone();
    cfg.normalize_obs = k.normalize_obs;
    if let Some(v) = k.her {
        cfg.her = v;
    }
    if let Some(v) = k.gamma {
        cfg.td3.gamma = v;
    }
    if let Some(v) = k.exploration_noise {
        cfg.exploration_noise = v;
    }
    if let Some(v) = k.gradient_steps {
        cfg.gradient_steps = v;
    }
    if let Some(v) = k.learning_rate {
        cfg.td3.learning_rate = v;
    }
    if let Some(v) = k.batch_size {
        cfg.td3.batch_size = v;
    }
    if let Some(v) = k.buffer_size {
        cfg.buffer_size = v;
    }
    let r = &mut cfg.rlingua;
    if let Some(v) = k.mix {
        r.mixing = v;
    }
    if let Some(v) = k.llm_critics {
        r.llm_for_critics = v;
    }
    if let Some(v) = k.normalize_q {
        r.normalize_q = v;
    }
    if let Some(v) = k.q_filter {
        r.q_filter = v;
    }
    if let Some(v) = k.q_filter_from {
        r.q_filter = true;
        r.q_filter_from = v;
    }
    if let Some(v) = k.clip_q {
        r.clip_q = v;
    }
    if let Some(v) = k.imitation_decay {
        r.imitation_decay = v;
    }
    if let Some(v) = k.warm_start {
        r.warm_start_episodes = v;
    }
    if let Some(v) = k.warm_start_updates {
        r.warm_start_updates = v;
    }
    if let Some(v) = k.dagger_rounds {
        r.dagger_rounds = v;
    }
    if let Some(v) = k.imitate_successes {
        r.imitate_successes = v;
    }
    if let Some(v) = k.residual {
        r.residual = v;
    }
    if let Some(v) = k.warm_start_critic_updates {
        r.warm_start_critic_updates = v;
    }
    if let Some(v) = k.residual_scale {
        r.residual_scale = v;
    }
    if let Some(v) = k.residual_anchor {
        r.residual_anchor = v;
    }
    if let Some(v) = k.actor_from {
        r.actor_from = v;
    }
    if let Some(v) = k.p_llm {
        r.p_llm = v;
    }
    if let Some(v) = k.anneal {
        r.anneal = v;
    }
    if let Some(v) = k.imitation {
        r.imitation = v;
    }
    if algo == Algo::Rlingua
        && (k.llm_critics.is_some()
            || k.normalize_q.is_some()
            || k.q_filter.is_some()
            || k.q_filter_from.is_some()
            || k.clip_q.is_some()
            || k.imitation_decay.is_some()
            || k.warm_start.is_some()
            || k.warm_start_updates.is_some()
            || k.dagger_rounds.is_some()
            || k.imitate_successes.is_some()
            || k.residual.is_some()
            || k.residual_scale.is_some()
            || k.residual_anchor.is_some()
            || k.actor_from.is_some()
            || k.warm_start_critic_updates.is_some())
    {
        bail!("--llm-critics, --normalize-q, --q-filter, --q-filter-from, --clip-q, --imitation-decay, --imitate-successes, --residual, --residual-scale, --residual-anchor, --actor-from and the --warm-start options (--warm-start, --warm-start-updates, --dagger-rounds, --warm-start-critic-updates) are rlingua-plus switches; rlingua is the paper's algorithm");
    }
    cfg.validate()
        .map_err(|e| anyhow::anyhow!("invalid training settings: {e}"))?;
    Ok(cfg)
}

/// Flags `--resume` applies; the run's own settings decide the rest.
const RESUME_APPLIES: [&str; 6] = ["steps", "controller", "shield", "threads", "out", "resume"];

pub fn train(a: &TrainArgs) -> Result<ExitCode> {
    set_threads(a.knobs.threads)?;
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let ckpt = a.out.join(CHECKPOINT);
    let (mut trainer, controller_file, task, dense) = if a.resume {
        let mut t = Trainer::load(&ckpt)
            .with_context(|| format!("resuming from {} (no run to resume?)", ckpt.display()))?;
        let task = TrainTask::parse(t.env_name())?;
        let algo = t.config().algo;
        let given_env = a.env.as_deref().map(TrainTask::parse).transpose()?;
        let given_algo = a
            .given
            .iter()
            .any(|g| g == "algo")
            .then(|| Algo::from(a.algo));
        if given_env.is_some_and(|e| e != task) || given_algo.is_some_and(|g| g != algo) {
            bail!(
                "{} holds a {} run on {}, not {} on {}",
                a.out.display(),
                algo.name(),
                task.name(),
                given_algo.unwrap_or(algo).name(),
                given_env.unwrap_or(task).name()
            );
        }
        let ignored: Vec<String> = a
            .given
            .iter()
            .filter(|g| {
                !RESUME_APPLIES.contains(&g.as_str()) && !matches!(g.as_str(), "env" | "algo")
            })
            .map(|g| format!("--{g}"))
            .collect();
        let applied: Vec<String> = a
            .given
            .iter()
            .filter(|g| RESUME_APPLIES[..3].contains(&g.as_str()))
            .map(|g| format!("--{g}"))
            .collect();
        super::output::note!(
            "resuming the {} run on {} in {} at step {}{}{}",
            algo.name(),
            task.name(),
            a.out.display(),
            t.env_steps(),
            if applied.is_empty() {
                String::new()
            } else {
                format!("; applying {}", applied.join(", "))
            },
            if ignored.is_empty() {
                String::new()
            } else {
                format!(
                    "; ignoring {} (the run keeps its own settings; start a new run to change them)",
                    ignored.join(", ")
                )
            }
        );
        if a.given.iter().any(|g| g == "steps") {
            t.set_steps(a.steps.max(t.env_steps()));
        }
        let dense = read_meta(&a.out).is_some_and(|m| m.dense);
        let copy = a.out.join(CONTROLLER_COPY);
        let file = a
            .controller
            .clone()
            .or_else(|| copy.exists().then_some(copy));
        (t, file, task, dense)
    } else {
        let task = TrainTask::parse(
            a.env
                .as_deref()
                .expect("clap requires --env without --resume"),
        )?;
        if ckpt.exists() {
            bail!(
                "{} already holds a run; pass --resume to continue it or choose another --out",
                a.out.display()
            );
        }
        let mut cfg = config(task, a.algo.into(), a.steps, a.seed, &a.knobs)?;
        if let Some(path) = &a.config {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading {}", path.display()))?;
            cfg = cfg
                .with_toml(&text)
                .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        }
        let env = task.make(a.dense)?;
        (
            Trainer::new(cfg, &env)?,
            a.controller.clone(),
            task,
            a.dense,
        )
    };
    let algo = trainer.config().algo;
    let mut env = task.make(dense)?;
    let mut teacher = match (algo.guided(), &controller_file) {
        (true, None) => bail!(
            "--algo {} learns from a controller; give --controller FILE",
            algo.name()
        ),
        (true, Some(f)) => Some(task.teacher(f)?),
        (false, Some(_)) => {
            super::output::note!("note: td3 does not use the controller; ignoring --controller");
            None
        }
        (false, None) => None,
    };
    if !a.resume {
        write_meta(&a.out, task, algo, dense, trainer.config())?;
        if let (Some(_), Some(f)) = (&teacher, &controller_file) {
            std::fs::copy(f, a.out.join(CONTROLLER_COPY))
                .with_context(|| format!("copying {} into the run", f.display()))?;
        }
    }
    let mut shield = a.shield.as_deref().map(|f| task.shield(f)).transpose()?;
    if let (false, Some(f)) = (a.resume, &a.shield) {
        std::fs::copy(f, a.out.join(SHIELD_COPY))
            .with_context(|| format!("copying {} into the run", f.display()))?;
    }
    let stopped = run_one(
        &mut trainer,
        &mut env,
        teacher.as_mut().map(|t| t.as_mut() as &mut dyn Teacher),
        shield.as_mut().map(|s| s.as_mut() as &mut dyn Shield),
        &a.out,
        true,
    )?;
    let last = trainer.history().last().cloned();
    if let Some(p) = last {
        println!(
            "{} {} seed {}: {} steps, eval success {:.2} (mean return {:.2}, length {:.1}), training success {:.2}",
            algo.name(),
            task.name(),
            trainer.config().seed,
            trainer.env_steps(),
            p.success,
            p.mean_return,
            p.mean_length,
            p.train_success
        );
        let c = trainer.counters();
        if algo.guided() {
            println!(
                "controller: {} steps, {} errors (fell back to the actor){}; p_llm now {:.4}",
                c.controller_steps,
                c.controller_errors,
                trainer
                    .last_controller_error()
                    .map(|e| format!(", last: {e}"))
                    .unwrap_or_default(),
                trainer.p_llm()
            );
        }
        if c.env_failures > 0 {
            println!(
                "{} episodes ended early: the physics diverged",
                c.env_failures
            );
        }
        if shield.is_some() {
            println!(
                "shield: changed {} exploration actions, failed on {}",
                c.shield_interventions, c.shield_errors
            );
        }
    }
    println!(
        "wrote {}/{{{CHECKPOINT}, metrics.csv, curve.png}}",
        a.out.display()
    );
    if stopped == Stopped::Interrupted {
        println!(
            "interrupted at step {}; continue with: lingo train --env {} --algo {} --out {} --steps {} --resume",
            trainer.env_steps(),
            task.name(),
            algo.name(),
            a.out.display(),
            trainer.config().steps
        );
        return Ok(ExitCode::from(super::interrupt::EXIT));
    }
    Ok(ExitCode::SUCCESS)
}

/// The run directory's `run.toml`, if it reads.
fn read_meta(dir: &Path) -> Option<RunMeta> {
    let text = std::fs::read_to_string(dir.join(META)).ok()?;
    toml::from_str(&text).ok()
}

fn write_meta(
    out: &Path,
    task: TrainTask,
    algo: Algo,
    dense: bool,
    cfg: &TrainConfig,
) -> Result<()> {
    let meta = RunMeta {
        env: task.name().into(),
        algo: algo.name().into(),
        dense,
        config: Some(cfg.clone()),
    };
    std::fs::write(out.join(META), toml::to_string(&meta)?).context("writing run.toml")?;
    Ok(())
}

/// Train `t` to its step budget with a progress bar, saving checkpoints,
/// metrics and the curve into `out`.
fn run_one(
    t: &mut Trainer,
    env: &mut TrainEnv,
    teacher: Option<&mut dyn Teacher>,
    shield: Option<&mut dyn Shield>,
    out: &Path,
    verbose: bool,
) -> Result<Stopped> {
    super::interrupt::install();
    let ckpt = out.join(CHECKPOINT);
    let bar = super::output::bar(t.config().steps, "steps");
    bar.set_position(t.env_steps());
    let mut failure = None;
    let mut reported_errors = t.counters().controller_errors;
    let mut eval_success = t.history().last().map_or(0.0, |p| p.success);
    let stopped = t.run_shielded(env, teacher, shield, &mut |t, event| {
        match event {
            Event::Episode => {
                bar.set_position(t.env_steps());
                let s = t.last_update();
                let c = t.counters();
                if c.controller_errors > reported_errors && reported_errors == 0 {
                    if let Some(e) = t.last_controller_error() {
                        bar.suspend(|| eprintln!("controller failed ({e}); the actor acts instead, failures are counted"));
                    }
                }
                reported_errors = c.controller_errors;
                bar.set_message(format!(
                    "eval {eval_success:.2} train {:.2} critic {:.3} Q {:.2} p_llm {:.3}",
                    t.recent_success(),
                    s.critic_loss,
                    s.mean_q,
                    t.p_llm()
                ));
            }
            Event::Eval(p) => {
                eval_success = p.success;
                if verbose {
                    bar.suspend(|| {
                        eprintln!(
                            "step {:>7}: eval success {:.2}, training {:.2}, Q {:.2}, imitation {:.4}",
                            p.step, p.success, p.train_success, p.mean_q, p.imitation_loss
                        )
                    });
                }
                if let Err(e) = write_metrics(out, t.history()) {
                    failure.get_or_insert(e);
                }
            }
            Event::Checkpoint => {
                if let Err(e) = t.save(&ckpt) {
                    failure.get_or_insert(e.into());
                    return ControlFlow::Break(());
                }
            }
        }
        if super::interrupt::requested() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    bar.finish_and_clear();
    if let Some(e) = failure {
        return Err(e);
    }
    let stopped = stopped?;
    t.save(&ckpt)?;
    write_metrics(out, t.history())?;
    draw_curve(&out.join("curve.png"), t)?;
    Ok(stopped)
}

const COLUMNS: &str = "step,success,mean_return,mean_length,train_success,p_llm,critic_loss,actor_loss,imitation_loss,mean_q,rl_transitions,llm_transitions,controller_steps,controller_errors,env_failures,updates,shield_interventions";

fn write_metrics(out: &Path, history: &[EvalPoint]) -> Result<()> {
    let mut text = String::from(COLUMNS);
    text.push('\n');
    for p in history {
        let c = p.counters;
        text.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            p.step,
            p.success,
            p.mean_return,
            p.mean_length,
            p.train_success,
            p.p_llm,
            p.critic_loss,
            p.actor_loss,
            p.imitation_loss,
            p.mean_q,
            p.rl_transitions,
            p.llm_transitions,
            c.controller_steps,
            c.controller_errors,
            c.env_failures,
            c.updates,
            c.shield_interventions
        ));
    }
    let path = out.join("metrics.csv");
    let tmp = path.with_extension("csv.tmp");
    std::fs::write(&tmp, text).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, &path).with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

fn draw_curve(path: &Path, t: &Trainer) -> Result<()> {
    let panels = curve_panels(t.history(), t.config().algo);
    let title = format!(
        "lingo train: {} on {}, seed {}",
        t.config().algo.name(),
        t.env_name(),
        t.config().seed
    );
    let x = XAxis {
        desc: "environment steps",
        integer: true,
    };
    draw_time_series(path, &title, &x, &panels)?;
    Ok(())
}

/// The learning curve's panels for a run of `algo`: TD3 has no
/// controller, so no p_LLM and no imitation loss are drawn for it.
fn curve_panels(h: &[EvalPoint], algo: Algo) -> Vec<Panel> {
    let series = |name: &str, f: fn(&EvalPoint) -> f64| {
        (
            name.to_string(),
            h.iter().map(|p| (p.step as f64, f(p))).collect::<Vec<_>>(),
        )
    };
    let mut success = vec![
        series("evaluation", |p| p.success),
        series("training (last 100 episodes)", |p| p.train_success),
    ];
    let mut losses = vec![series("critic", |p| p.critic_loss)];
    if algo != Algo::Td3 {
        success.push(series("p_llm", |p| p.p_llm));
        losses.push(series("imitation", |p| p.imitation_loss));
    }
    vec![
        Panel {
            title: "success".into(),
            series: success,
        },
        Panel {
            title: "mean Q1 on training batches".into(),
            series: vec![series("Q1", |p| p.mean_q)],
        },
        Panel {
            title: "losses".into(),
            series: losses,
        },
    ]
}

/// What `lingo eval` was asked for.
pub struct EvalArgs<'a> {
    /// A checkpoint, or the run directory holding it.
    pub checkpoint: &'a Path,
    pub episodes: usize,
    pub controller: Option<&'a Path>,
    /// First seed; the training's evaluation seeds when not given.
    pub seed: Option<u64>,
    pub format: Format,
}

pub fn eval(a: &EvalArgs) -> Result<ExitCode> {
    let checkpoint = if a.checkpoint.is_dir() {
        a.checkpoint.join(CHECKPOINT)
    } else {
        a.checkpoint.to_path_buf()
    };
    let checkpoint = checkpoint.as_path();
    let mut t = Trainer::load(checkpoint)?;
    let task = TrainTask::parse(t.env_name())?;
    let residual = t.config().rlingua.residual_on(t.config().algo);
    let mut base = match (residual, a.controller) {
        (true, None) => bail!(
            "{} holds a residual policy, which corrects a controller: pass the run's --controller FILE",
            checkpoint.display()
        ),
        (true, Some(path)) => Some(task.teacher(path)?),
        (false, _) => None,
    };
    let dense = checkpoint
        .parent()
        .and_then(read_meta)
        .is_some_and(|m| m.dense);
    let mut env = task.make(dense)?;
    let first_seed = a.seed.unwrap_or(lingo::rl::trainer::EVAL_SEED_BASE);
    let episodes = a.episodes;
    let r = t.evaluate_from(
        &mut env,
        episodes,
        first_seed,
        base.as_mut().map(|b| b.as_mut() as &mut dyn Teacher),
    );
    match a.format {
        Format::Json => {
            let value = serde_json::json!({
                "checkpoint": checkpoint.display().to_string(),
                "algo": t.config().algo.name(),
                "env": task.name(),
                "env_steps": t.env_steps(),
                "episodes": episodes,
                "first_seed": first_seed,
                "success_rate": r.success,
                "mean_return": r.mean_return,
                "mean_length": r.mean_length,
            });
            println!("{}", serde_json::to_string_pretty(&value)?);
        }
        Format::Human => println!(
            "{} actor ({} after {} steps) on {}: success {:.2} over {episodes} episodes (seeds from {first_seed}), mean return {:.2}, mean length {:.1}",
            t.config().algo.name(),
            checkpoint.display(),
            t.env_steps(),
            task.name(),
            r.success,
            r.mean_return,
            r.mean_length
        ),
    }
    Ok(ExitCode::SUCCESS)
}

/// `lingo experiment sample-efficiency`.
pub struct Experiment<'a> {
    pub env: &'a str,
    pub controller: &'a Path,
    pub seeds: u64,
    pub steps: u64,
    pub algos: &'a [AlgoArg],
    pub out: &'a Path,
    /// Read the runs' curves back instead of training.
    pub report: bool,
    pub knobs: &'a TrainKnobs,
}

pub fn sample_efficiency(x: &Experiment) -> Result<ExitCode> {
    set_threads(x.knobs.threads)?;
    let task = TrainTask::parse(x.env)?;
    std::fs::create_dir_all(x.out).with_context(|| format!("creating {}", x.out.display()))?;
    let mut env = task.make(false)?;
    let mut controller = task.teacher(x.controller)?;
    let controller_alone = evaluate_with(&mut env, x.knobs.eval_episodes * 2, controller.as_mut());
    eprintln!(
        "controller alone: success {:.2} over {} episodes",
        controller_alone.success,
        x.knobs.eval_episodes * 2
    );
    let algos: Vec<Algo> = x.algos.iter().map(|&a| a.into()).collect();
    let specs = experiment::runs(x.out, &algos, x.seeds);
    let curves = if x.report {
        Some(read_curves(&specs)?)
    } else {
        train_all(x, task, &specs, &mut env, controller.as_mut())?
    };
    let Some(curves) = curves else {
        println!("interrupted; run the same command again to continue");
        return Ok(ExitCode::from(super::interrupt::EXIT));
    };
    let table = experiment::summary_table(
        &experiment::Setup {
            env: x.env,
            seeds: x.seeds,
            eval_episodes: x.knobs.eval_episodes,
            eval_every: x.knobs.eval_every,
        },
        &curves,
        controller_alone.success,
    );
    std::fs::write(x.out.join("table.md"), &table)?;
    print!("{table}");
    // Runs read back from longer experiments may go past `--steps`.
    let last_step = curves
        .iter()
        .flat_map(|(_, runs)| runs.iter().flat_map(|r| r.last().map(|p| p.0)))
        .max()
        .unwrap_or(0)
        .max(x.steps) as f64;
    let bands: Vec<Band> = experiment::bands(&curves, x.knobs.eval_every)
        .into_iter()
        .chain(std::iter::once(experiment::Band {
            name: "controller alone".into(),
            points: [0.0, last_step]
                .iter()
                .map(|&s| {
                    let c = controller_alone.success;
                    (s, c, c, c)
                })
                .collect(),
        }))
        .map(|b| Band {
            name: b.name,
            points: b.points,
        })
        .collect();
    draw_bands(
        &x.out.join("sample_efficiency.png"),
        &format!(
            "{}: evaluation success, mean and range over {} seeds",
            task.name(),
            x.seeds
        ),
        "environment steps",
        &bands,
    )?;
    println!(
        "wrote {}/{{table.md, sample_efficiency.png}} and one directory per run",
        x.out.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// Train (or resume) every run of the experiment; None when interrupted.
fn train_all(
    x: &Experiment,
    task: TrainTask,
    specs: &[experiment::RunSpec],
    env: &mut TrainEnv,
    controller: &mut dyn Teacher,
) -> Result<Option<experiment::Curves>> {
    experiment::run_all(
        specs,
        x.steps,
        env,
        Some(controller),
        |spec| {
            let cfg = config(task, spec.algo, x.steps, spec.seed, x.knobs)?;
            write_meta(&spec.dir, task, spec.algo, false, &cfg)?;
            Ok(cfg)
        },
        |spec, t, env, teacher| {
            eprintln!(
                "{} seed {} → {}",
                spec.algo.name(),
                spec.seed,
                spec.dir.display()
            );
            run_one(t, env, teacher, None, &spec.dir, false)
        },
    )
}

/// Each run's (step, success) curve from its `metrics.csv`, grouped by
/// algorithm in run order as training would return them.
fn read_curves(specs: &[experiment::RunSpec]) -> Result<experiment::Curves> {
    let mut curves: experiment::Curves = Vec::new();
    for spec in specs {
        let path = spec.dir.join("metrics.csv");
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("--report reads every run's {}", path.display()))?;
        let curve = curve_of(&text).with_context(|| format!("reading {}", path.display()))?;
        experiment::add_curve(&mut curves, spec.algo, curve);
    }
    Ok(curves)
}

/// The step and success columns of a `metrics.csv` ([`COLUMNS`]).
fn curve_of(text: &str) -> Result<experiment::Curve> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let column = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| anyhow::anyhow!("no {name} column"))
    };
    let (step, success) = (column("step")?, column("success")?);
    lines
        .enumerate()
        .map(|(k, line)| {
            let cells: Vec<&str> = line.split(',').collect();
            let cell = |c: usize| cells.get(c).copied().unwrap_or_default();
            match (cell(step).parse(), cell(success).parse()) {
                (Ok(s), Ok(v)) => Ok((s, v)),
                _ => bail!("row {}: not a step and a success rate: {line}", k + 1),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::{config, curve_panels, Algo, TrainKnobs, TrainTask};
    use clap::Parser;
    use lingo::envs::panda::task::Task;

    #[derive(Parser)]
    struct Knobs {
        #[command(flatten)]
        k: TrainKnobs,
    }

    #[test]
    fn slide_runs_without_dagger_rounds_unless_asked() {
        let knobs = |args: &[&str]| {
            Knobs::parse_from(std::iter::once("lingo").chain(args.iter().copied())).k
        };
        let rounds = |task, args: &[&str]| {
            config(
                TrainTask::Panda(task),
                Algo::RlinguaPlus,
                1000,
                0,
                &knobs(args),
            )
            .unwrap()
            .rlingua
            .dagger_rounds
        };
        assert_eq!(rounds(Task::PickAndPlace, &[]), 2);
        assert_eq!(rounds(Task::Slide, &[]), 0);
        assert_eq!(rounds(Task::Slide, &["--dagger-rounds", "2"]), 2);
    }

    #[test]
    fn td3_curves_have_no_controller_series() {
        let names = |algo| -> Vec<String> {
            curve_panels(&[], algo)
                .iter()
                .flat_map(|p| p.series.iter().map(|(n, _)| n.clone()))
                .collect()
        };
        let td3 = names(Algo::Td3);
        assert!(
            !td3.iter().any(|n| n == "p_llm" || n == "imitation"),
            "{td3:?}"
        );
        let plus = names(Algo::RlinguaPlus);
        assert!(plus.iter().any(|n| n == "p_llm") && plus.iter().any(|n| n == "imitation"));
    }
}
