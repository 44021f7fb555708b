//! Language to Rewards' evaluation protocol: many programs per task, many
//! seeded runs per program. A unit is one (task, program, seed); running it
//! plans under MPC, judges the trajectory with the task's check and yields
//! one [`Record`], stored as one JSON line. The store is append-only and a
//! rerun skips the units it already holds, so a sweep killed after hours
//! resumes where it stopped; `Shard` splits the units deterministically
//! across processes or machines.

use std::collections::{BTreeMap, HashSet};
use std::io::{BufRead, Write};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{baseline, run_programs, MpcError, PlannerSettings};
use crate::envs::mujoco::tasks::Task;
use crate::envs::mujoco::RewardProfile;
use crate::runtime::Plan;

/// How a program got past the checker.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "status", content = "rounds")]
pub enum Checked {
    /// As written.
    First,
    /// After this many rounds of repair (machine fixes, or the model's
    /// answers to the diagnostics).
    Repaired(usize),
    /// Never: its units fail without running.
    Never,
}

/// A program of a sweep: where it came from, its hash (what identifies it
/// across reruns) and, when it checked, its plans.
#[derive(Clone)]
pub struct Program {
    /// The task it was written for.
    pub task: &'static Task,
    /// Where it came from (a path, or a transcript's name).
    pub source: String,
    /// A hash of its text (hex).
    pub hash: String,
    /// How it got past the checker.
    pub checked: Checked,
    /// Its plans (empty when it never checked, or for a baseline program).
    pub plans: Vec<Plan>,
    /// A Code-as-Policies baseline program's checked text: run by
    /// [`baseline::run_baseline`] instead of planned.
    pub baseline: Option<String>,
    /// The reward layer its plans build.
    pub profile: RewardProfile,
}

/// One run of a sweep.
#[derive(Clone, Copy)]
pub struct Unit<'a> {
    /// The program (and its task).
    pub program: &'a Program,
    /// The seed of the start state and of the planner's noise.
    pub seed: u64,
}

/// What identifies a unit across runs: task, program (where it came
/// from, and its hash: two samples may be the same text, and an edited
/// file is another program), seed and reward layer.
pub type Key = (String, String, String, u64, RewardProfile);

impl Unit<'_> {
    /// The unit's key.
    pub fn key(&self) -> Key {
        (
            self.program.task.name.to_string(),
            self.program.source.clone(),
            self.program.hash.clone(),
            self.seed,
            self.program.profile,
        )
    }
}

/// One unit's result: a line of the store.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// The task.
    pub task: String,
    /// Where the program came from.
    pub program: String,
    /// The program's hash.
    pub program_hash: String,
    /// How the program got past the checker.
    pub checked: Checked,
    /// The seed.
    pub seed: u64,
    /// Whether the task's check passed (false when the program never
    /// checked).
    pub success: bool,
    /// What the check measured, e.g. "final heading 0.05 rad from east".
    pub measured: String,
    /// The robot's metrics at the end of the run.
    pub metrics: BTreeMap<String, f64>,
    /// Each reward term's mean weighted value over the instants it was in
    /// force.
    pub terms: BTreeMap<String, f64>,
    /// Simulated seconds.
    pub simulated_s: f64,
    /// Wall-clock seconds.
    pub wall_s: f64,
    /// lingo's version.
    pub lingo_version: String,
    /// The commit lingo was built from.
    pub commit: String,
    /// The reward layer the program's plans built (lines written before
    /// there was a choice are lingo's).
    #[serde(default)]
    pub profile: RewardProfile,
}

impl Record {
    /// The record's key (see [`Unit::key`]).
    pub fn key(&self) -> Key {
        (
            self.task.clone(),
            self.program.clone(),
            self.program_hash.clone(),
            self.seed,
            self.profile,
        )
    }
}

/// A deterministic slice of a sweep's units: unit `k` (in [`units`]'
/// order) belongs to shard `k % count`. Written `I/N` with `I` from 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 0-based index.
    pub index: usize,
    /// How many shards.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parse `I/N` (1-based, as Slurm's array indices are usually given).
    ///
    /// ```
    /// use lingo::mpc::sweep::Shard;
    /// assert_eq!(Shard::parse("2/3"), Ok(Shard { index: 1, count: 3 }));
    /// assert!(Shard::parse("0/3").is_err() && Shard::parse("4/3").is_err());
    /// ```
    pub fn parse(s: &str) -> Result<Shard, String> {
        let bad = || format!("`{s}`: give the shard as I/N with 1 <= I <= N, e.g. 2/4");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (i, n): (usize, usize) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if i == 0 || i > n {
            return Err(bad());
        }
        Ok(Shard {
            index: i - 1,
            count: n,
        })
    }

    /// Whether unit number `k` is this shard's.
    pub fn holds(&self, k: usize) -> bool {
        k % self.count == self.index
    }
}

/// Every unit of a sweep, in a fixed order: by program (in the order
/// given), then by seed.
pub fn units(programs: &[Program], seeds: u64) -> Vec<Unit<'_>> {
    programs
        .iter()
        .flat_map(|program| (0..seeds).map(move |seed| Unit { program, seed }))
        .collect()
}

/// Run one unit: plan under MPC for `seconds` (default: the plans' total
/// duration) and judge the trajectory with the task's check. `progress`
/// sees the simulated time and may stop the run: a stopped unit gives
/// `None` (it is not a result, and a rerun runs it again).
pub fn run_unit(
    unit: &Unit<'_>,
    settings: &PlannerSettings,
    seconds: Option<f64>,
    progress: impl FnMut(f64) -> ControlFlow<()>,
) -> Result<Option<Record>, MpcError> {
    let p = unit.program;
    let mut record = Record {
        task: p.task.name.to_string(),
        program: p.source.clone(),
        program_hash: p.hash.clone(),
        checked: p.checked,
        seed: unit.seed,
        success: false,
        measured: "the program never checked".into(),
        metrics: BTreeMap::new(),
        terms: BTreeMap::new(),
        simulated_s: 0.0,
        wall_s: 0.0,
        lingo_version: env!("CARGO_PKG_VERSION").into(),
        commit: env!("LINGO_COMMIT").into(),
        profile: p.profile,
    };
    if p.checked == Checked::Never || (p.plans.is_empty() && p.baseline.is_none()) {
        return Ok(Some(record));
    }
    let (traj, stats) = match &p.baseline {
        Some(source) => {
            let seconds = match seconds {
                Some(s) => s,
                None => baseline::episode_seconds(p.task)?,
            };
            let run = baseline::run_baseline(p.task, source, seconds, settings, unit.seed)?;
            (run.trajectory, run.stats)
        }
        None => {
            let robot = p.task.robot.simulation_with(p.profile);
            run_programs(robot, &p.plans, seconds, settings, unit.seed, progress)?
        }
    };
    if stats.stopped {
        return Ok(None);
    }
    let verdict = p.task.check(&traj)?;
    record.success = verdict.success;
    record.measured = verdict.measured;
    if let Some(last) = traj.rows.last() {
        record.metrics = traj
            .metric_names
            .iter()
            .cloned()
            .zip(last.metrics.iter().copied())
            .collect();
    }
    for (i, name) in traj.term_names.iter().enumerate() {
        let values: Vec<f64> = traj.rows.iter().filter_map(|r| r.terms[i]).collect();
        if !values.is_empty() {
            record.terms.insert(
                name.clone(),
                values.iter().sum::<f64>() / values.len() as f64,
            );
        }
    }
    record.simulated_s = stats.simulated;
    record.wall_s = stats.wall.as_secs_f64();
    Ok(Some(record))
}

/// A sweep's results file: one [`Record`] per line, appended.
#[derive(Clone, Debug)]
pub struct Store {
    path: PathBuf,
}

/// What [`Store::load`] read.
#[derive(Clone, Debug, Default)]
pub struct Loaded {
    /// The records, in file order.
    pub records: Vec<Record>,
    /// Lines that were not records (a line cut short when a run was
    /// killed mid-write): skipped, and their units run again.
    pub skipped: usize,
}

impl Loaded {
    /// The keys of the units already done.
    pub fn done(&self) -> HashSet<Key> {
        self.records.iter().map(Record::key).collect()
    }
}

impl Store {
    /// The store at `path` (created on the first append).
    pub fn new(path: impl Into<PathBuf>) -> Self {
        Store { path: path.into() }
    }

    /// Where it is.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Every record in the file (none when it does not exist yet).
    pub fn load(&self) -> std::io::Result<Loaded> {
        let file = match std::fs::File::open(&self.path) {
            Ok(f) => f,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Loaded::default()),
            Err(e) => return Err(e),
        };
        let mut loaded = Loaded::default();
        for line in std::io::BufReader::new(file).lines() {
            let line = line?;
            if line.trim().is_empty() {
                continue;
            }
            match serde_json::from_str::<Record>(&line) {
                Ok(r) => loaded.records.push(r),
                Err(_) => loaded.skipped += 1,
            }
        }
        Ok(loaded)
    }

    /// Append one record as one line, in a single `write` on a file opened
    /// for appending (so lines from several processes never interleave on
    /// a local file system), flushed to disk before returning. A line cut
    /// short by an earlier crash is first ended, so it spoils only itself.
    pub fn append(&self, record: &Record) -> std::io::Result<()> {
        let mut line = serde_json::to_string(record).map_err(std::io::Error::other)?;
        line.push('\n');
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .read(true)
            .open(&self.path)?;
        if ends_mid_line(&mut file)? {
            line.insert(0, '\n');
        }
        file.write_all(line.as_bytes())?;
        file.sync_data()
    }
}

fn ends_mid_line(file: &mut std::fs::File) -> std::io::Result<bool> {
    use std::io::{Read, Seek, SeekFrom};
    let len = file.metadata()?.len();
    if len == 0 {
        return Ok(false);
    }
    file.seek(SeekFrom::Start(len - 1))?;
    let mut last = [0u8];
    file.read_exact(&mut last)?;
    Ok(last[0] != b'\n')
}

/// One program's results in a report.
#[derive(Clone, Debug, PartialEq)]
pub struct ProgramSummary {
    /// Where it came from.
    pub source: String,
    /// Its hash: two versions of one file are two programs (and so are
    /// two files of the same text).
    pub hash: String,
    /// Units run.
    pub runs: usize,
    /// Units that succeeded.
    pub successes: usize,
    /// How it got past the checker.
    pub checked: Checked,
}

impl ProgramSummary {
    /// Successes over runs.
    pub fn success_rate(&self) -> f64 {
        self.successes as f64 / self.runs.max(1) as f64
    }
}

/// One task's results in a report.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskSummary {
    /// The task.
    pub task: String,
    /// Its programs, in first-seen order.
    pub programs: Vec<ProgramSummary>,
}

impl TaskSummary {
    /// Successes over runs, all programs together.
    pub fn success_rate(&self) -> f64 {
        let (runs, wins) = self
            .programs
            .iter()
            .fold((0, 0), |(r, w), p| (r + p.runs, w + p.successes));
        wins as f64 / runs.max(1) as f64
    }

    /// Whether the best of the first `n` programs succeeds in at least
    /// `solved_at` of its runs: the paper's pass-rate criterion with a
    /// stated threshold.
    pub fn solved_with(&self, n: usize, solved_at: f64) -> bool {
        self.programs
            .iter()
            .take(n)
            .any(|p| p.runs > 0 && p.success_rate() >= solved_at)
    }
}

/// Group records by task (in first-seen order) and program.
pub fn summarise(records: &[Record]) -> Vec<TaskSummary> {
    let mut tasks: Vec<TaskSummary> = Vec::new();
    for r in records {
        let t = match tasks.iter().position(|t| t.task == r.task) {
            Some(i) => &mut tasks[i],
            None => {
                tasks.push(TaskSummary {
                    task: r.task.clone(),
                    programs: Vec::new(),
                });
                tasks.last_mut().expect("just pushed")
            }
        };
        match t
            .programs
            .iter_mut()
            .find(|p| p.hash == r.program_hash && p.source == r.program)
        {
            Some(p) => {
                p.runs += 1;
                p.successes += usize::from(r.success);
            }
            None => t.programs.push(ProgramSummary {
                source: r.program.clone(),
                hash: r.program_hash.clone(),
                runs: 1,
                successes: usize::from(r.success),
                checked: r.checked,
            }),
        }
    }
    tasks
}

/// The pass-rate curve: for `n` = 1 ..= the most programs any task has,
/// the share of tasks solved when the best of their first `n` programs is
/// kept (see [`TaskSummary::solved_with`]).
pub fn pass_rate_curve(tasks: &[TaskSummary], solved_at: f64) -> Vec<(usize, f64)> {
    let most = tasks.iter().map(|t| t.programs.len()).max().unwrap_or(0);
    (1..=most)
        .map(|n| {
            let solved = tasks.iter().filter(|t| t.solved_with(n, solved_at)).count();
            (n, solved as f64 / tasks.len().max(1) as f64)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(task: &str, program: &str, seed: u64, success: bool) -> Record {
        Record {
            task: task.into(),
            program: program.into(),
            program_hash: format!("h-{program}"),
            checked: Checked::First,
            seed,
            success,
            measured: String::new(),
            metrics: BTreeMap::new(),
            terms: BTreeMap::new(),
            simulated_s: 1.0,
            wall_s: 1.0,
            lingo_version: "0".into(),
            commit: "c".into(),
            profile: RewardProfile::Lingo,
        }
    }

    #[test]
    fn a_torn_last_line_is_skipped_and_does_not_spoil_the_next() {
        let dir = std::env::temp_dir().join(format!("lingo-sweep-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let store = Store::new(dir.join("runs.jsonl"));
        let _ = std::fs::remove_file(store.path());
        store.append(&record("a", "p", 0, true)).unwrap();
        // A run killed mid-write leaves half a line.
        let mut f = std::fs::OpenOptions::new()
            .append(true)
            .open(store.path())
            .unwrap();
        f.write_all(b"{\"task\":\"a\",\"prog").unwrap();
        drop(f);
        store.append(&record("a", "p", 1, false)).unwrap();
        let loaded = store.load().unwrap();
        assert_eq!(loaded.skipped, 1);
        assert_eq!(
            loaded.records,
            vec![record("a", "p", 0, true), record("a", "p", 1, false)]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn shards_split_the_units_exactly() {
        let shards: Vec<Shard> = (1..=3)
            .map(|i| Shard::parse(&format!("{i}/3")).unwrap())
            .collect();
        for k in 0..30 {
            assert_eq!(shards.iter().filter(|s| s.holds(k)).count(), 1);
        }
    }

    #[test]
    fn the_pass_rate_keeps_the_best_of_n_programs() {
        let records = vec![
            record("a", "p1", 0, false),
            record("a", "p1", 1, false),
            record("a", "p2", 0, true),
            record("a", "p2", 1, true),
            record("b", "q1", 0, true),
            record("b", "q1", 1, false),
            record("b", "q2", 0, false),
        ];
        let tasks = summarise(&records);
        assert_eq!(tasks.len(), 2);
        assert_eq!(
            (tasks[0].programs[1].runs, tasks[0].programs[1].successes),
            (2, 2)
        );
        assert_eq!(tasks[0].success_rate(), 0.5);
        // a: only its second program solves it; b: its first, at one half.
        assert_eq!(pass_rate_curve(&tasks, 0.5), vec![(1, 0.5), (2, 1.0)]);
        assert_eq!(pass_rate_curve(&tasks, 0.9), vec![(1, 0.0), (2, 0.5)]);
    }
}
