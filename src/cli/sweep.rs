//! `lingo sweep` and `lingo sweep report`: Language to Rewards' evaluation
//! protocol over many programs and seeds (the units and their store are
//! `lingo::mpc::sweep`; this module finds the programs, drives the units
//! and writes the report).

use std::collections::hash_map::Entry;
use std::collections::HashMap;
use std::fmt::Write as _;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context, Result};

use super::args::{Format, Scheduler, SweepArgs, SweepCommand};
use super::plot::{draw_time_series, Panel, XAxis};
use lingo::envs::mujoco::tasks::{self, Task};
use lingo::envs::mujoco::RewardProfile;
use lingo::lang::{check_source, fix};
use lingo::mpc::sweep::{self, Checked, Program, Record, Shard, Store};
use lingo::mpc::PlannerSettings;
use lingo::runtime::RewardProgram;

/// Rounds of machine fixes a program gets before it counts as never
/// checking: each round applies every fix the last check offered; three
/// cover a fix that uncovers another (a translated Python block, then its
/// missing semicolons).
const FIX_ROUNDS: usize = 3;

pub fn run(a: &SweepArgs) -> Result<ExitCode> {
    if let Some(SweepCommand::Report {
        files,
        plot,
        solved_at,
        format,
    }) = &a.report
    {
        return report(files, plot.as_deref(), *solved_at, *format);
    }
    // Programs are asked for first, whatever follows: a job script or a
    // Ray driver then schedules only runs, from files every worker reads.
    if let Some(k) = a.samples {
        generate_samples(a, k)?;
    }
    let programs = programs(a)?;
    if programs.is_empty() {
        bail!("no programs to sweep: --programs DIR has no subdirectory named after a task");
    }
    if let Some(Scheduler::Slurm) = a.emit {
        print!("{}", slurm_script(a)?);
        return Ok(ExitCode::SUCCESS);
    }
    if let Some(dir) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let store = Store::new(&a.out);
    let loaded = store
        .load()
        .with_context(|| format!("reading {}", a.out.display()))?;
    if loaded.skipped > 0 {
        super::output::note!(
            "{}: skipped {} line(s) that are not results (cut short by a killed run?); their units run again",
            a.out.display(),
            loaded.skipped
        );
    }
    let done = loaded.done();
    let shard = a.shard.unwrap_or(Shard::ALL);
    let units = sweep::units(&programs, a.seeds);
    let mine: Vec<_> = units
        .iter()
        .enumerate()
        .filter(|(k, _)| shard.holds(*k))
        .map(|(_, u)| u)
        .collect();
    if a.list_units {
        let mut out = std::io::stdout().lock();
        for (k, u) in units.iter().enumerate().filter(|(k, _)| shard.holds(*k)) {
            let line = serde_json::json!({
                "unit": k + 1,
                "units": units.len(),
                "task": u.program.task.name,
                "program": u.program.source,
                "program_hash": u.program.hash,
                "seed": u.seed,
                "done": done.contains(&u.key()),
            });
            use std::io::Write;
            writeln!(out, "{line}")?;
        }
        return Ok(ExitCode::SUCCESS);
    }
    let todo: Vec<_> = mine.iter().filter(|u| !done.contains(&u.key())).collect();
    super::output::note!(
        "{} units ({} programs x {} seeds){}, {} already in {}, {} to run",
        units.len(),
        programs.len(),
        a.seeds,
        if shard == Shard::ALL {
            String::new()
        } else {
            format!(
                ", {} in shard {}/{}",
                mine.len(),
                shard.index + 1,
                shard.count
            )
        },
        mine.len() - todo.len(),
        a.out.display(),
        todo.len()
    );
    let mut settings: HashMap<(&str, RewardProfile), PlannerSettings> = HashMap::new();
    super::interrupt::install();
    let (mut ran, mut succeeded) = (0, 0);
    for (i, unit) in todo.iter().enumerate() {
        let task = unit.program.task;
        let key = (task.name, unit.program.profile);
        let planner = match settings.entry(key) {
            Entry::Occupied(e) => e.into_mut(),
            Entry::Vacant(e) => e.insert(PlannerSettings::for_task_with(task, key.1)?),
        };
        let stop = |_: f64| {
            if super::interrupt::requested() {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        };
        let Some(record) = sweep::run_unit(unit, planner, a.seconds, stop)? else {
            super::output::note!(
                "interrupted; {ran} unit(s) recorded in {}, run the same command to resume",
                a.out.display()
            );
            return Ok(ExitCode::from(super::interrupt::EXIT));
        };
        store
            .append(&record)
            .with_context(|| format!("appending to {}", a.out.display()))?;
        ran += 1;
        succeeded += usize::from(record.success);
        super::output::note!(
            "[{}/{}] {} {} seed {}: {} ({}), {:.1} s",
            i + 1,
            todo.len(),
            record.task,
            super::short_name(&record.program),
            record.seed,
            if record.success { "success" } else { "failure" },
            record.measured,
            record.wall_s
        );
        if super::interrupt::requested() {
            return Ok(ExitCode::from(super::interrupt::EXIT));
        }
    }
    println!(
        "ran {ran} unit(s), {succeeded} succeeded; {} holds {} result(s) of this sweep",
        a.out.display(),
        mine.len()
    );
    Ok(ExitCode::SUCCESS)
}

/// The tasks named (all by default), in the order given.
fn chosen_tasks(a: &SweepArgs) -> Result<Vec<&'static Task>> {
    if a.tasks.is_empty() {
        return Ok(tasks::all().collect());
    }
    a.tasks.iter().map(|t| super::mpc::find_task(t)).collect()
}

/// Where programs are read from: `--programs`, or with `--samples` and no
/// `--programs` a directory beside `--out`.
fn programs_dir(a: &SweepArgs) -> Option<PathBuf> {
    match (&a.programs, a.samples) {
        (Some(dir), _) => Some(dir.clone()),
        (None, Some(_)) => Some(a.out.with_extension("programs")),
        (None, None) => None,
    }
}

/// What a generated sample's sidecar (`sample-NN.json`) records.
#[derive(serde::Serialize, serde::Deserialize)]
struct Sample {
    checked: Checked,
    transcript: String,
}

/// Ask the model for `k` programs per task that the programs directory
/// does not hold yet. A sample is complete when its sidecar is written
/// (last, atomically); a killed run leaves at most one sample to ask again.
fn generate_samples(a: &SweepArgs, k: u32) -> Result<()> {
    use lingo::llm::{generate_reward, write_atomically, Prompts, RewardRequest, Run, Transcript};
    let dir = programs_dir(a).expect("--samples gives a directory");
    let prompts = Prompts::bundled()?;
    let mut connection = None;
    for task in chosen_tasks(a)? {
        let task_dir = dir.join(task.name);
        std::fs::create_dir_all(&task_dir)
            .with_context(|| format!("creating {}", task_dir.display()))?;
        for i in 1..=k {
            let stem = task_dir.join(format!("sample-{i:02}"));
            let sidecar = stem.with_extension("json");
            if sidecar.is_file() {
                continue;
            }
            if connection.is_none() {
                connection = Some(super::generate::provider(&a.llm)?);
            }
            let (provider, base) = connection.as_ref().expect("just made");
            let mut settings = base.clone();
            // One sampling seed per sample: independent answers, and the
            // same ones again from a server that honours seeds.
            settings.params.seed = Some(a.llm.seed.unwrap_or(0) + u64::from(i));
            let req = RewardRequest {
                robot: super::args::RobotArg(task.robot).reward_robot(),
                instruction: task.instruction.to_string(),
                coder_only: a.coder_only,
                baseline: a.baseline,
            };
            let mut transcript = Transcript::new("reward", req.to_json(), provider.describe());
            let result = generate_reward(
                &mut Run {
                    provider: provider.as_ref(),
                    settings: &settings,
                    prompts: &prompts,
                    transcript: &mut transcript,
                },
                &req,
            );
            let tpath = stem.with_extension("transcript.json");
            transcript.save(&tpath)?;
            let r = result?;
            write_atomically(&stem.with_extension("md"), r.program.as_bytes())?;
            let checked = match (r.ok, r.rounds) {
                (false, _) => Checked::Never,
                (true, 0) => Checked::First,
                (true, n) => Checked::Repaired(n),
            };
            let sample = Sample {
                checked,
                transcript: super::short_name(&tpath.display().to_string()),
            };
            write_atomically(&sidecar, serde_json::to_string_pretty(&sample)?.as_bytes())?;
            super::output::note!(
                "{} sample {i}/{k}: {}",
                task.name,
                match checked {
                    Checked::First => "checked as written".to_string(),
                    Checked::Repaired(n) => format!("checked after {n} repair round(s)"),
                    Checked::Never => format!("still rejected after {} repair round(s)", r.rounds),
                }
            );
        }
    }
    Ok(())
}

/// The sweep's programs, task by task in the task table's order (or the
/// order given), files in name order.
fn programs(a: &SweepArgs) -> Result<Vec<Program>> {
    let chosen = chosen_tasks(a)?;
    let dir = programs_dir(a);
    let mut programs = Vec::new();
    for task in chosen {
        if let (true, Some(previous)) = (a.baseline, task.after) {
            if a.tasks.is_empty() {
                // Every task by default: the follow-ups are not the arm's.
                continue;
            }
            bail!(
                "{} follows {previous}, a reward program's turn, which the baseline arm cannot play first; leave it out of --tasks",
                task.name
            );
        }
        let sources: Vec<(String, String)> = match &dir {
            None if a.baseline => match lingo::mpc::baseline::bundled(task.name) {
                Some((path, text)) => vec![(path, text.to_string())],
                None if !a.tasks.is_empty() => bail!(
                    "{} has no bundled baseline program; give --programs DIR",
                    task.name
                ),
                None => continue,
            },
            None => {
                let (path, text) = task.bundled(a.profile.0);
                vec![(path, text.to_string())]
            }
            Some(dir) => {
                let dir = dir.join(task.name);
                if !dir.is_dir() {
                    if !a.tasks.is_empty() {
                        bail!(
                            "{} does not exist: no programs for {}",
                            dir.display(),
                            task.name
                        );
                    }
                    continue;
                }
                files_in(&dir)?
                    .into_iter()
                    .map(|p| Ok((p.display().to_string(), super::read_text(&p)?)))
                    .collect::<Result<_>>()?
            }
        };
        for (source, text) in sources {
            // A generated sample says how the repair loop went.
            let sidecar = Path::new(&source).with_extension("json");
            let known = std::fs::read_to_string(&sidecar)
                .ok()
                .and_then(|t| serde_json::from_str::<Sample>(&t).ok())
                .map(|s| s.checked);
            programs.push(prepare(task, source, &text, known, a.baseline, a.profile.0));
        }
    }
    Ok(programs)
}

/// The program files of a task's directory: `.rhai`, `.md`, `.txt` or no
/// extension (transcripts and sidecars are `.json`), hidden ones left out.
fn files_in(dir: &Path) -> Result<Vec<PathBuf>> {
    let is_program = |p: &Path| {
        !p.file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with('.'))
            && p.extension()
                .is_none_or(|e| ["rhai", "md", "txt"].contains(&&*e.to_string_lossy()))
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && is_program(p))
        .collect();
    files.sort();
    Ok(files)
}

/// Check a program as the protocol does: as written, else after up to
/// [`FIX_ROUNDS`] rounds of machine fixes, else never. A generated sample
/// brings its own verdict (`known`): the repair loop already ran, and
/// one it gave up on stays given up.
fn prepare(
    task: &'static Task,
    source: String,
    text: &str,
    known: Option<Checked>,
    baseline: bool,
    profile: RewardProfile,
) -> Program {
    let schema = if baseline {
        task.robot.baseline_schema()
    } else {
        task.robot.simulation().schema()
    };
    let hash = lingo::llm::chat::sha256_hex(text.as_bytes())[..16].to_string();
    let first = lingo::runtime::check_answer(text, &schema);
    // How it checked, the program and the text that checked.
    let (checked, program, checked_text) = match first.result.program {
        _ if known == Some(Checked::Never) => (Checked::Never, None, None),
        Some(p) => (
            known.unwrap_or(Checked::First),
            Some(p),
            Some(first.program),
        ),
        None if first.program.is_empty() => (Checked::Never, None, None),
        None => {
            let mut text = first.program.clone();
            let mut found = (Checked::Never, None, None);
            for round in 1..=FIX_ROUNDS {
                let (fixed, applied) = fix::fix_all(&text, &schema, 1);
                if applied == 0 {
                    break;
                }
                text = fixed;
                if let Some(p) = check_source(&text, &schema).program {
                    found = (Checked::Repaired(round), Some(p), Some(text));
                    break;
                }
            }
            found
        }
    };
    if baseline {
        // Its primitives run where it calls them: nothing to collect first.
        let source_text = program.and(checked_text);
        return Program {
            task,
            source,
            hash,
            checked: if source_text.is_some() {
                checked
            } else {
                Checked::Never
            },
            plans: Vec::new(),
            baseline: source_text,
            profile,
        };
    }
    let own = program
        .and_then(|p| RewardProgram::from_program(p, &schema).ok())
        .and_then(|r| r.run().ok())
        .map(|spec| spec.plans)
        .unwrap_or_default();
    // A follow-up plays its previous turn first (a bundled program, which
    // always plans).
    let plans = match task.previous_plans(profile) {
        Ok(mut previous) if !own.is_empty() => {
            previous.extend(own);
            previous
        }
        _ => own,
    };
    Program {
        task,
        source,
        hash,
        // A program that checks but plans nothing (or over its limits)
        // cannot run either.
        checked: if plans.is_empty() {
            Checked::Never
        } else {
            checked
        },
        plans,
        baseline: None,
        profile,
    }
}

/// A Slurm array job running the same sweep as `a`, one shard per array
/// task, each into its own results file (appends from several nodes to
/// one file on a network file system could interleave).
fn slurm_script(a: &SweepArgs) -> Result<String> {
    let exe = std::env::current_exe().context("finding the lingo executable")?;
    let cwd = std::env::current_dir().context("finding the working directory")?;
    let jobs = a.jobs;
    let stem = a.out.with_extension("");
    let mut args = vec![quote(&exe.display().to_string()), "sweep".to_string()];
    if !a.tasks.is_empty() {
        args.push(format!("--tasks {}", quote(&a.tasks.join(","))));
    }
    if let Some(dir) = programs_dir(a) {
        args.push(format!("--programs {}", quote(&dir.display().to_string())));
    }
    args.push(format!("--seeds {}", a.seeds));
    if let Some(s) = a.seconds {
        args.push(format!("--seconds {s}"));
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "#!/bin/bash\n\
         # lingo sweep as a Slurm array job: `sbatch` this file. Array task I runs\n\
         # shard I/{jobs} of the sweep into its own results file, resuming if it\n\
         # is there; then: lingo sweep report {}.shard-*-of-{jobs}.jsonl\n\
         #SBATCH --job-name=lingo-sweep\n\
         #SBATCH --array=1-{jobs}\n\
         #SBATCH --cpus-per-task=2\n\
         #SBATCH --output=lingo-sweep-%a.log\n\
         set -euo pipefail\n\
         cd {}\n\
         exec {} \\\n  --shard \"${{SLURM_ARRAY_TASK_ID}}/{jobs}\" \\\n  --out {}\".shard-${{SLURM_ARRAY_TASK_ID}}-of-{jobs}.jsonl\"",
        stem.display(),
        quote(&cwd.display().to_string()),
        args.join(" "),
        quote(&stem.display().to_string()),
    );
    Ok(out)
}

/// A word quoted for a POSIX shell.
fn quote(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "/._-,=:+".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

fn report(
    files: &[PathBuf],
    plot: Option<&Path>,
    solved_at: f64,
    format: Format,
) -> Result<ExitCode> {
    let mut records: Vec<Record> = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for file in files {
        if !file.is_file() {
            bail!("{} does not exist", file.display());
        }
        let loaded = Store::new(file)
            .load()
            .with_context(|| format!("reading {}", file.display()))?;
        if loaded.skipped > 0 {
            super::output::note!(
                "{}: skipped {} line(s) that are not results",
                file.display(),
                loaded.skipped
            );
        }
        // A unit recorded twice (two shards' files overlapping) counts once.
        records.extend(loaded.records.into_iter().filter(|r| seen.insert(r.key())));
    }
    if records.is_empty() {
        return Err(super::Rejected("no results to report".into()).into());
    }
    let mut profiles: Vec<&str> = records.iter().map(|r| r.profile.name()).collect();
    profiles.sort_unstable();
    profiles.dedup();
    if profiles.len() > 1 {
        // One table per reward layer: a program's runs under two layers are
        // two experiments.
        return Err(super::Rejected(format!(
            "the files hold runs under several reward profiles ({}); report each profile's files on their own",
            profiles.join(", ")
        ))
        .into());
    }
    let tasks = sweep::summarise(&records);
    let curve = sweep::pass_rate_curve(&tasks, solved_at);
    let programs: Vec<Checked> = tasks
        .iter()
        .flat_map(|t| t.programs.iter().map(|p| p.checked))
        .collect();
    let repaired = programs
        .iter()
        .filter(|c| matches!(c, Checked::Repaired(_)))
        .count();
    let never = programs.iter().filter(|c| **c == Checked::Never).count();
    if let Some(path) = plot {
        let panels = [Panel {
            title: format!(
                "share of tasks solved (a kept program succeeds in >= {solved_at} of its runs)"
            ),
            series: vec![(
                "pass rate".into(),
                curve.iter().map(|&(n, r)| (n as f64, r)).collect(),
            )],
        }];
        let x = XAxis {
            desc: "programs kept per task (best of N)",
            integer: true,
        };
        draw_time_series(path, "lingo sweep: pass rate", &x, &panels)?;
        super::output::note!("wrote {}", path.display());
    }
    match format {
        Format::Json => {
            let value = serde_json::json!({
                "tasks": tasks.iter().map(|t| serde_json::json!({
                    "task": t.task,
                    "success": t.success_rate(),
                    "programs": t.programs.iter().map(|p| serde_json::json!({
                        "program": p.source, "hash": p.hash, "runs": p.runs, "successes": p.successes, "checked": p.checked,
                    })).collect::<Vec<_>>(),
                })).collect::<Vec<_>>(),
                "solved_at": solved_at,
                "pass_rate": curve.iter().map(|(n, r)| serde_json::json!({"programs": n, "tasks_solved": r})).collect::<Vec<_>>(),
                "programs": programs.len(),
                "programs_repaired": repaired,
                "programs_never_checked": never,
            });
            println!("{}", serde_json::to_string_pretty(&value)?);
        }
        Format::Human => {
            let width = tasks.iter().map(|t| t.task.len()).max().unwrap_or(4).max(4);
            println!(
                "{:width$}  {:>8}  {:>5}  {:>7}  per program",
                "task", "programs", "runs", "success"
            );
            for t in &tasks {
                let runs: usize = t.programs.iter().map(|p| p.runs).sum();
                let per: Vec<String> = t
                    .programs
                    .iter()
                    .map(|p| {
                        format!(
                            "{} {:.2}{}",
                            super::short_name(&p.source),
                            p.success_rate(),
                            match p.checked {
                                Checked::First => String::new(),
                                Checked::Repaired(n) => format!(" (fixed in {n})"),
                                Checked::Never => " (never checked)".into(),
                            }
                        )
                    })
                    .collect();
                println!(
                    "{:width$}  {:>8}  {:>5}  {:>7.2}  {}",
                    t.task,
                    t.programs.len(),
                    runs,
                    t.success_rate(),
                    per.join(", ")
                );
            }
            let curve_text: Vec<String> = curve
                .iter()
                .map(|(n, r)| format!("{n}: {:.0}%", r * 100.0))
                .collect();
            println!(
                "pass rate (tasks solved keeping the best of N programs; solved = a program succeeds in >= {solved_at} of its runs): {}",
                curve_text.join(", ")
            );
            println!(
                "programs that would not have run without lingo's checker: {} of {} ({:.0}%): {} ran after repair (machine fixes or the model's), {} never checked",
                repaired + never,
                programs.len(),
                100.0 * (repaired + never) as f64 / programs.len().max(1) as f64,
                repaired,
                never
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
