//! Command-line arguments: parsed and validated here, with no I/O; the
//! command modules build the working objects.

use std::path::PathBuf;

use clap::{Parser, Subcommand, ValueEnum};
use lingo::envs::mujoco::RewardProfile;
use lingo::envs::Robot;

/// lingo: check, compile and run LLM-written robot controllers and rewards.
#[derive(Parser, Debug)]
#[command(
    name = "lingo",
    version,
    about,
    long_about = None,
    propagate_version = true,
    after_help = "Examples:\n  lingo demo\n  lingo check answer.md --schema panda-pick-and-place\n  lingo explain E0204\n  lingo check answer.md --schema quadruped-reward --format json\n  lingo fix answer.md --schema manipulator-reward --write\n  lingo schema --list\n  lingo schema panda-push --format toml > my_robot.toml\n  lingo grammar --schema quadruped-reward --format gbnf\n  lingo generate controller --env PandaPickAndPlace\n  lingo generate reward --robot quadruped --instruction \"Sit down\"\n  lingo chat --robot manipulator\n\nExit status:\n  0    success\n  1    a program is rejected, or the task failed: a success check, an episode ended by a controller error, a chat turn without a valid program\n  2    usage: bad arguments, unknown names, unreadable input\n  3    the work failed: the simulation or the learner diverged, the model's server failed, a result could not be written\n  130  interrupted (Ctrl-C); run the same command again to resume"
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
    #[command(flatten)]
    pub global: Global,
}

impl Cli {
    /// Record which flags of `lingo train` were typed (not defaulted), for
    /// `--resume` to report.
    pub fn with_sources(mut self, matches: &clap::ArgMatches) -> Self {
        if let (Command::Train(t), Some(("train", m))) = (&mut self.command, matches.subcommand()) {
            t.given = m
                .ids()
                // Argument groups (a flattened struct's name) are not flags.
                .filter(|id| !id.as_str().starts_with(|c: char| c.is_uppercase()))
                .filter(|id| {
                    m.value_source(id.as_str()) == Some(clap::parser::ValueSource::CommandLine)
                })
                .map(|id| id.as_str().replace('_', "-"))
                .collect();
        }
        self
    }
}

/// Options every subcommand takes, before or after its name.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct Global {
    /// Print only results and errors: no notes, no progress bars.
    #[arg(long, short, global = true, conflicts_with = "verbose")]
    pub quiet: bool,
    /// Print more detail on stderr.
    #[arg(long, short, global = true)]
    pub verbose: bool,
    /// Colour diagnostics (auto: on a terminal, unless NO_COLOR is set).
    #[arg(long, value_enum, global = true, default_value_t = Color::Auto)]
    pub color: Color,
    /// In an answer with several complete programs, take its N-th fenced
    /// block (1-based) instead of refusing to choose.
    #[arg(long, global = true, value_name = "N")]
    pub block: Option<usize>,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Check a program or a raw LLM answer against a schema.
    ///
    /// Exit status 0 when the program is valid (warnings allowed), 1 when
    /// it has errors (the table in `lingo --help`). Given a directory, it
    /// checks every file in it, in name order, and exits 1 if any fails.
    Check {
        /// The program, or an LLM answer in Markdown with fenced blocks
        /// (`-` reads standard input), or a directory of them.
        file: PathBuf,
        /// A bundled schema name (see `lingo schema --list`) or a schema TOML file.
        #[arg(long, short)]
        schema: String,
        /// Output format. `snapshot` prints, for each answer, the stable
        /// text of `lingo::runtime::snapshot` (extraction, program,
        /// diagnostics, IR) that snapshot tests record.
        #[arg(long, value_enum, default_value_t = CheckFormat::Human)]
        format: CheckFormat,
        /// Also print the typed IR of a valid program.
        #[arg(long)]
        ir: bool,
    },
    /// Apply every machine-applicable fix and print the fixed program.
    ///
    /// What is left for a person is reported on stderr at the lines of the
    /// file as given; exit status 1 then.
    Fix {
        /// The program or LLM answer (`-` reads standard input).
        file: PathBuf,
        /// A bundled schema name or a schema TOML file.
        #[arg(long, short)]
        schema: String,
        /// Write the fixed program back into FILE (inside its code block for
        /// an answer) instead of printing it.
        #[arg(long)]
        write: bool,
    },
    /// Print a schema: as TOML (loadable with --schema FILE) or as the
    /// Markdown API listing prompts use.
    Schema {
        /// Schema name.
        #[arg(required_unless_present = "list")]
        name: Option<String>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = SchemaFormat::Md)]
        format: SchemaFormat,
        /// List the bundled schemas.
        #[arg(long)]
        list: bool,
    },
    /// Check, compile and run the bundled example programs on sample
    /// inputs, and print what they produce. Needs no network or API key.
    Demo,
    /// Run a controller (a lingo program or a raw LLM answer) on a Panda task.
    ///
    /// Prints the success rate, mean episode length and mean return. A
    /// controller error is reported with its step and the run goes on; the
    /// exit status is then 1. `--trace` writes one CSV row per step with a
    /// header naming every column.
    Run {
        /// The controller program or answer (`-` reads standard input).
        #[arg(required_unless_present = "list_envs")]
        controller: Option<PathBuf>,
        /// A panda_gym task (PandaReach, PandaPush, PandaSlide,
        /// PandaPickAndPlace, PandaStack) or an RLBench-style one
        /// (push_button, open_drawer, …; see --list-envs).
        #[arg(long, required_unless_present = "list_envs")]
        env: Option<String>,
        /// List the envs, with their schemas, step limits and success
        /// conditions, and exit.
        #[arg(long, conflicts_with_all = ["controller", "env"])]
        list_envs: bool,
        /// Episodes to run.
        #[arg(long, default_value_t = 100)]
        episodes: u64,
        /// Seed of the first episode; episode k uses seed + k.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Dense reward (−distance) instead of sparse.
        #[arg(long)]
        dense: bool,
        /// Write every step's state to this CSV file.
        #[arg(long, value_name = "FILE")]
        trace: Option<PathBuf>,
        /// Draw the gripper and object paths of the first 10 episodes (top
        /// and side views) into this PNG file.
        #[arg(long, value_name = "FILE")]
        plot: Option<PathBuf>,
        /// Output format of the result.
        #[arg(long, value_enum, default_value_t = Format::Human)]
        format: Format,
    },
    /// Train a policy on a Panda task (panda_gym's or RLBench-style) with TD3 or RLingua.
    ///
    /// Writes into `--out`: `checkpoint.ckpt` (every `--checkpoint-every`
    /// steps, at the end and on Ctrl-C, atomically), `metrics.csv` (one row
    /// per evaluation), `curve.png`, `run.toml` (the env, algorithm and the
    /// whole training configuration) and, for RLingua, `controller.rhai`, a
    /// copy of the controller. `--resume` continues the run in `--out`
    /// exactly, with its own settings: only `--steps` (to extend it),
    /// `--controller` and `--threads` apply, and it says which given flags
    /// it ignores.
    ///
    /// Exit status 0 when done, 1 when the controller does not check, 130
    /// when interrupted (the checkpoint is saved), 2 for usage and
    /// configuration errors (an existing run without --resume, ...).
    Train(TrainArgs),
    /// Evaluate a saved actor on its task (deterministic, fixed seeds).
    Eval {
        /// A checkpoint written by `lingo train`, or the run directory
        /// holding it.
        #[arg(long)]
        checkpoint: PathBuf,
        /// Episodes.
        #[arg(long, default_value_t = 50)]
        episodes: usize,
        /// Seed of the first episode (episode k uses seed + k); default:
        /// the evaluation seeds training reports on.
        #[arg(long)]
        seed: Option<u64>,
        /// The controller a residual policy (`lingo train --residual
        /// true`) corrects; needed for those, ignored otherwise.
        #[arg(long)]
        controller: Option<PathBuf>,
        /// Output format of the result.
        #[arg(long, value_enum, default_value_t = Format::Human)]
        format: Format,
    },
    /// Experiments that compare algorithms over seeds.
    #[command(subcommand)]
    Experiment(Experiment),
    /// Run reward programs on a MuJoCo robot with model-predictive control.
    ///
    /// The programs' plans run one after another on the same simulation.
    /// Prints the key metrics and, with `--task`, the task's success check
    /// (its threshold beside the measured value; exit status 1 when it
    /// fails); writes the trajectory (CSV) and plots (PNG) into `--out`.
    /// `--task` alone runs the task's bundled program on its robot. Ctrl-C
    /// stops the run and still writes what was simulated (exit status 130).
    Mpc {
        /// The robot (implied by --task).
        #[arg(long, value_enum)]
        robot: Option<RobotArg>,
        /// Reward programs (or raw LLM answers), applied in order; `-` reads
        /// standard input. With --task and no --reward, the task's bundled
        /// program.
        #[arg(long, num_args = 1..)]
        reward: Vec<PathBuf>,
        /// A Code-as-Policies baseline program (the `quadruped-baseline` or
        /// `manipulator-baseline` primitives) to run on --task instead of a
        /// reward: each primitive runs where the program calls it, carried
        /// out by joint servos, inverse kinematics or (walking) the planner.
        #[arg(long, value_name = "FILE", conflicts_with_all = ["reward", "realtime"], requires = "task")]
        baseline: Option<PathBuf>,
        /// Simulated seconds, more than 0 and at most 3600 (default: the
        /// plans' total duration; for --baseline, that of the task's
        /// bundled reward program).
        #[arg(long, value_parser = parse_seconds)]
        seconds: Option<f64>,
        /// Seed of the start state and the planner's noise.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Check the trajectory against this task's success criterion.
        #[arg(long)]
        task: Option<String>,
        /// The reward layer the programs' setter calls build.
        #[arg(long, value_enum, default_value = "lingo")]
        profile: ProfileArg,
        /// Planner settings (TOML; any subset of the fields).
        #[arg(long, value_name = "FILE")]
        planner: Option<PathBuf>,
        /// Simulate at wall-clock speed while the planner iterates in
        /// parallel on the latest state, as MuJoCo MPC's agent does. How
        /// many plans fit into a simulated second depends on the machine,
        /// so, unlike the default mode, the same seed does not give the
        /// same trajectory.
        #[arg(long)]
        realtime: bool,
        /// Directory for trajectory.csv and plot.png.
        #[arg(long, default_value = "runs/mpc")]
        out: PathBuf,
        /// Render the run offscreen: a .png path gets a contact sheet of
        /// frames evenly spread over the run, a .mp4 path a video (needs
        /// ffmpeg on PATH).
        #[arg(long, value_name = "FILE")]
        video: Option<PathBuf>,
        /// Frames on the contact sheet.
        #[arg(long, default_value_t = 12)]
        frames: usize,
        /// Frames per simulated second of an MP4.
        #[arg(long, default_value_t = 25.0)]
        fps: f64,
        /// List the tasks and exit.
        #[arg(long)]
        list_tasks: bool,
        /// Output format of the result.
        #[arg(long, value_enum, default_value_t = Format::Human)]
        format: Format,
    },
    /// Language to Rewards' evaluation protocol: every (task, program,
    /// seed) run under MPC and judged by the task's check, one JSON line
    /// each in `--out`. A rerun skips the units already there, so a killed
    /// sweep resumes; `--shard I/N` runs a deterministic slice (run N
    /// processes, one per core or per cluster job); `lingo sweep report`
    /// sums the lines up.
    ///
    /// Programs come from `--programs DIR`, one subdirectory per task
    /// (`DIR/face-sunrise/*.rhai`, raw LLM answers allowed), or else each
    /// task's bundled program. A program that does not check gets its
    /// machine fixes (up to 3 rounds); one that still does not check fails
    /// its units without running.
    Sweep(SweepArgs),
    /// Explain a diagnostic code, with a wrong and a right example (as
    /// `rustc --explain` does).
    Explain {
        /// The code, e.g. E0204.
        #[arg(required_unless_present = "list")]
        code: Option<String>,
        /// List every code and its title.
        #[arg(long)]
        list: bool,
    },
    /// Print the grammar of a schema's programs for constrained decoding.
    Grammar {
        /// A bundled schema name or a schema TOML file.
        #[arg(long, short)]
        schema: String,
        /// Lark (llguidance dialect) or GBNF (llama.cpp, xgrammar).
        #[arg(long, value_enum, default_value_t = GrammarFormat::Lark)]
        format: GrammarFormat,
        /// Print this many programs sampled from the grammar instead.
        #[arg(long, value_name = "N")]
        sample: Option<usize>,
    },
    /// Ask a language model for a program, check it and repair it.
    ///
    /// With no endpoint configured, answers are replayed from the bundled
    /// transcripts. Writes the program and a transcript beside it, and
    /// never replaces either without `--force`; a run that ends without a
    /// valid program writes its transcript as `NAME.failed.transcript.json`
    /// and leaves an earlier program and its transcript as they were.
    /// Exit status 0 for a valid program, 1 when it still has errors after
    /// the repair rounds, 2 for usage and configuration errors, 3 when the
    /// model's server fails.
    #[command(subcommand)]
    Generate(Generate),
    /// An interactive L2R session: one instruction per line on stdin; each
    /// turn's reward program is checked, repaired and compiled.
    Chat {
        /// The robot.
        #[arg(long, value_enum)]
        robot: RobotArg,
        /// Skip the Motion Descriptor (L2R's coder-only ablation).
        #[arg(long)]
        coder_only: bool,
        /// Where to write the transcript (after every turn).
        #[arg(long, value_name = "FILE")]
        transcript: Option<PathBuf>,
        /// Run each turn's plans on the robot under MPC in real time (as
        /// `lingo mpc --realtime`), each turn going on from where the last
        /// left the robot. Not reproducible from run to run: how many plans
        /// fit into a simulated second depends on the machine.
        #[arg(long)]
        simulate: bool,
        /// With --simulate: after each turn, draw its run as a contact
        /// sheet of 8 frames into DIR/turn-N.png (as the paper's drawer and
        /// moonwalk sessions show them).
        #[arg(long, value_name = "DIR", requires = "simulate")]
        contact_sheets: Option<PathBuf>,
        /// With --simulate: the reward layer the turns' setter calls build.
        #[arg(long, value_enum, default_value = "lingo", requires = "simulate")]
        profile: ProfileArg,
        #[command(flatten)]
        llm: LlmArgs,
    },
}

/// `lingo sweep`'s arguments.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SweepArgs {
    /// Report on a sweep's results instead of running one.
    #[command(subcommand)]
    pub report: Option<SweepCommand>,
    /// Tasks, comma-separated (default: every task with programs;
    /// `lingo mpc --list-tasks` names them).
    #[arg(long, value_delimiter = ',')]
    pub tasks: Vec<String>,
    /// Directory of programs: one subdirectory per task, named as the task,
    /// holding program files or raw answers (`.rhai`, `.md`, `.txt`).
    #[arg(long, value_name = "DIR")]
    pub programs: Option<PathBuf>,
    /// Ask a model for K independent programs per task first (L2R's Motion
    /// Descriptor and Reward Coder with the repair loop; sampling seeds
    /// `--seed` + 1 ..= K), into `--programs DIR` (default: beside `--out`),
    /// each with its transcript. Samples already there are kept, so a rerun
    /// asks only for the missing ones.
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub samples: Option<u32>,
    /// With --samples: skip the Motion Descriptor (L2R's coder-only arm).
    #[arg(long, requires = "samples")]
    pub coder_only: bool,
    /// The Code-as-Policies arm: programs over the baseline primitives
    /// (`lingo schema --name quadruped-baseline`), run where they call them
    /// by joint servos, inverse kinematics or the planner, and judged by
    /// the same checks. Programs come from --programs DIR, from --samples K
    /// (the baseline prompt), or else the bundled ones in
    /// examples/baselines/ (tasks without one are left out).
    #[arg(long, conflicts_with = "coder_only")]
    pub baseline: bool,
    /// The reward layer the programs' setter calls build (recorded in each
    /// line; a unit run under one profile is not done under the other).
    #[arg(long, value_enum, default_value = "lingo", conflicts_with = "baseline")]
    pub profile: ProfileArg,
    #[command(flatten)]
    pub llm: LlmArgs,
    /// Seeded runs per program (seeds 0 to N-1).
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub seeds: u64,
    /// Simulated seconds per run (default: each program's plans' total;
    /// with --baseline, that of the task's bundled reward program).
    #[arg(long, value_parser = parse_seconds)]
    pub seconds: Option<f64>,
    /// The results file (JSON lines; appended to).
    #[arg(long, default_value = "runs/sweep.jsonl")]
    pub out: PathBuf,
    /// Run only shard I of N (1-based): units k with k mod N = I-1.
    #[arg(long, value_name = "I/N", value_parser = lingo::mpc::sweep::Shard::parse)]
    pub shard: Option<lingo::mpc::sweep::Shard>,
    /// Write a job script for a cluster to stdout instead of running: a
    /// Slurm array of `--jobs` shards, each writing its own results file
    /// beside `--out`.
    #[arg(long, value_enum, value_name = "SCHEDULER")]
    pub emit: Option<Scheduler>,
    /// Print this shard's units as JSON lines (`unit`, `units`, `task`,
    /// `program`, `program_hash`, `seed`, `done`) instead of running them:
    /// what a driver on another engine (Ray's, in
    /// `bindings/python/lingo/sweep_ray.py`) schedules from. Unit `k`
    /// alone is `--shard k/units`.
    #[arg(long, conflicts_with = "emit")]
    pub list_units: bool,
    /// Shards of the emitted job script.
    #[arg(long, default_value_t = 8, requires = "emit", value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub jobs: u32,
}

/// Cluster schedulers `lingo sweep --emit` writes job scripts for.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scheduler {
    /// A Slurm array job (`sbatch`); `SLURM_ARRAY_TASK_ID` picks the shard.
    Slurm,
}

/// `lingo sweep`'s subcommands.
#[derive(Subcommand, Debug)]
pub enum SweepCommand {
    /// Per-task success (over runs, per program and overall), the pass-rate
    /// curve and the share of programs that would not have run without
    /// lingo's checker and fixes.
    Report {
        /// Results files (several: the shards of one sweep).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Draw the pass-rate curve (tasks solved against programs kept)
        /// into this PNG file.
        #[arg(long, value_name = "FILE")]
        plot: Option<PathBuf>,
        /// A task is solved when a kept program succeeds in at least this
        /// share of its runs.
        #[arg(long, default_value_t = 0.5, value_parser = parse_fraction)]
        solved_at: f64,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Human)]
        format: Format,
    },
}

fn parse_fraction(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if (0.0..=1.0).contains(&x) => Ok(x),
        _ => Err(format!("`{s}`: give a fraction from 0 to 1")),
    }
}

/// What `lingo generate` makes.
#[derive(Subcommand, Debug)]
pub enum Generate {
    /// A controller for a Panda task (RLingua's prompt: phase plan, then code).
    Controller {
        /// The env: PandaReach, PandaPush, PandaSlide, PandaPickAndPlace,
        /// PandaStack, or an RLBench-style task (`lingo run --list-envs`).
        #[arg(long)]
        env: String,
        /// Task description; the env's bundled description by default.
        #[arg(long)]
        task: Option<String>,
        /// Check against this schema instead of the env's (a bundled name or
        /// a TOML file), e.g. `rlbench-pose` for RLingua's code-template
        /// variant with host primitives; any env name is then allowed.
        #[arg(long)]
        schema: Option<String>,
        /// Human feedback for one revision turn after the first valid program.
        #[arg(long)]
        feedback: Option<String>,
        /// Show this env's bundled controller as a code template.
        #[arg(long, value_name = "ENV")]
        template_from: Option<String>,
        /// Where to write the program (default: a .rhai file named after the task).
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
        /// Replace an existing program and transcript at `--out`.
        #[arg(long)]
        force: bool,
        #[command(flatten)]
        llm: LlmArgs,
    },
    /// A reward program for an instruction (L2R: Motion Descriptor, then Reward Coder).
    Reward {
        /// The robot.
        #[arg(long, value_enum)]
        robot: RobotArg,
        /// What the robot should do, e.g. "Sit down".
        #[arg(long)]
        instruction: String,
        /// Skip the Motion Descriptor (L2R's ablation).
        #[arg(long, conflicts_with = "baseline")]
        coder_only: bool,
        /// Ask for a Code-as-Policies program over motion primitives instead.
        #[arg(long)]
        baseline: bool,
        /// Where to write the program (default: a .rhai file named after the instruction).
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
        /// Replace an existing program and transcript at `--out`.
        #[arg(long)]
        force: bool,
        #[command(flatten)]
        llm: LlmArgs,
    },
}

/// `lingo train`.
#[derive(clap::Args, Debug, Clone)]
pub struct TrainArgs {
    /// PandaReach, PandaPush, PandaSlide, PandaPickAndPlace, PandaStack or
    /// an RLBench-style task such as open_drawer (`lingo run --list-envs`;
    /// with --resume, the run's own).
    #[arg(long, required_unless_present = "resume")]
    pub env: Option<String>,
    /// td3, rlingua (the paper) or rlingua-plus (this project's changes).
    #[arg(long, value_enum, default_value_t = AlgoArg::Td3)]
    pub algo: AlgoArg,
    /// The controller RLingua learns from: a lingo program or raw LLM answer.
    #[arg(long, value_name = "FILE")]
    pub controller: Option<PathBuf>,
    /// An exploration shield: `fn shield(...)` over the task's inputs and
    /// `proposed_action` (checked against `lingo schema
    /// panda-TASK-shield`), returning the action to apply; the actor's
    /// training actions go through it, and metrics.csv counts the ones it
    /// changed. With --resume, give it again to keep it on.
    #[arg(long, value_name = "FILE")]
    pub shield: Option<PathBuf>,
    /// Environment steps.
    #[arg(long, default_value_t = 100_000)]
    pub steps: u64,
    /// Seed of the run.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The run's directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Continue the run in `--out` from its checkpoint (`--steps` may
    /// extend it).
    #[arg(long)]
    pub resume: bool,
    /// Dense reward (−distance) instead of sparse.
    #[arg(long)]
    pub dense: bool,
    /// A TOML file of training settings (any subset of `config.toml`'s
    /// fields, e.g. `[td3]\nbatch_size = 512`), applied after the flags.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    #[command(flatten)]
    pub knobs: TrainKnobs,
    /// The long names of the flags given on the command line (filled in
    /// after parsing), so `--resume` can say which it applies and which
    /// the run's own settings override.
    #[arg(skip)]
    pub given: Vec<String>,
}

/// Settings shared by `lingo train` and `lingo experiment`.
#[derive(clap::Args, Debug, Clone)]
pub struct TrainKnobs {
    /// Evaluate every this many steps.
    #[arg(long, default_value_t = 5000)]
    pub eval_every: u64,
    /// Deterministic episodes per evaluation.
    #[arg(long, default_value_t = 50)]
    pub eval_episodes: usize,
    /// Checkpoint every this many steps (0: only at the end).
    #[arg(long, default_value_t = 10_000)]
    pub checkpoint_every: u64,
    /// Hidden layer sizes of actor and critics.
    #[arg(long, value_delimiter = ',', default_value = "400,300")]
    pub hidden: Vec<usize>,
    /// Threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Hindsight relabelling (future, 4 goals); default: on for
    /// rlingua-plus only.
    #[arg(long)]
    pub her: Option<bool>,
    /// When the controller acts: step, episode or segment:K (default:
    /// step for rlingua, episode for rlingua-plus).
    #[arg(long, value_parser = parse_mixing)]
    pub mix: Option<lingo::rl::config::Mixing>,
    /// rlingua-plus: train the critics on the controller's transitions too.
    #[arg(long)]
    pub llm_critics: Option<bool>,
    /// rlingua-plus: divide −Q by the batch's mean |Q| (TD3+BC).
    #[arg(long)]
    pub normalize_q: Option<bool>,
    /// rlingua-plus: imitate only where the critic rates the controller's
    /// action above the actor's (Q-filter; default off).
    #[arg(long)]
    pub q_filter: Option<bool>,
    /// rlingua-plus: turn the Q-filter on at this environment step
    /// (implies --q-filter true).
    #[arg(long, value_name = "STEP")]
    pub q_filter_from: Option<u64>,
    /// rlingua-plus: clip the critics' targets to the returns the rewards
    /// allow ([−1/(1−γ), 0] for sparse rewards).
    #[arg(long)]
    pub clip_q: Option<bool>,
    /// rlingua-plus: scale λ_IM with p_LLM, so the pull toward the
    /// controller fades as p_LLM decays.
    #[arg(long)]
    pub imitation_decay: Option<bool>,
    /// rlingua-plus: controller episodes for the behaviour-cloning warm
    /// start (default 200; 0: none).
    #[arg(long)]
    pub warm_start: Option<usize>,
    /// rlingua-plus: actor updates of the warm start (default 20000).
    #[arg(long)]
    pub warm_start_updates: Option<usize>,
    /// rlingua-plus: DAgger rounds after the warm start's cloning: the
    /// clone plays a quarter of --warm-start's episodes, the controller
    /// labels the states it visits, and it is cloned again (default 2, 0 on
    /// PandaSlide, where they hurt; 0: none)
    #[arg(long)]
    pub dagger_rounds: Option<usize>,
    /// rlingua-plus: imitate only the controller's episodes that reach the
    /// goal; the failed ones train the critics only (default off).
    #[arg(long)]
    pub imitate_successes: Option<bool>,
    /// rlingua-plus: a residual policy, the controller's action plus the
    /// actor's correction (which starts at zero); the warm start keeps its
    /// demonstrations and critic warm-up and skips cloning (default off).
    #[arg(long)]
    pub residual: Option<bool>,
    /// rlingua-plus, with --residual: bound the actor's correction to
    /// ±SCALE per action component (default 1: only the action clip).
    #[arg(long, value_name = "SCALE")]
    pub residual_scale: Option<f32>,
    /// rlingua-plus, with --residual: the imitation term also pulls the
    /// correction toward zero on the actor's own states, which the
    /// controller labels (default: on for the RLBench-style tasks, off
    /// elsewhere).
    #[arg(long, value_name = "BOOL")]
    pub residual_anchor: Option<bool>,
    /// rlingua-plus: the actor is not updated before this environment
    /// step; until then only the critics learn, from the behaviour's own
    /// noisy actions (burn-in; default 0).
    #[arg(long, value_name = "STEP")]
    pub actor_from: Option<u64>,
    /// rlingua-plus: critic-only updates after the warm start's cloning
    /// (default 10000; 0: none).
    #[arg(long)]
    pub warm_start_critic_updates: Option<usize>,
    /// Initial probability of the controller acting.
    #[arg(long)]
    pub p_llm: Option<f64>,
    /// p_LLM's decay per step.
    #[arg(long)]
    pub anneal: Option<f64>,
    /// λ_IM, the imitation weight (default: 1 for rlingua, 10 for
    /// rlingua-plus).
    #[arg(long)]
    pub imitation: Option<f32>,
    /// Standard deviation of the Gaussian noise on the actor's actions
    /// (default 0.1).
    #[arg(long, value_name = "SIGMA", allow_negative_numbers = true)]
    pub exploration_noise: Option<f32>,
    /// Gradient updates per environment step (default 1, as
    /// stable-baselines3).
    #[arg(long, value_name = "N")]
    pub gradient_steps: Option<usize>,
    /// Discount (default 0.975, RLingua's on panda_gym, for every algorithm; 0.96 on
    /// the RLBench-style tasks).
    #[arg(long)]
    pub gamma: Option<f32>,
    /// Adam's learning rate for actor and critics (default 0.001).
    #[arg(long, value_name = "RATE")]
    pub learning_rate: Option<f32>,
    /// Transitions per gradient update (default 256).
    #[arg(long, value_name = "N")]
    pub batch_size: Option<usize>,
    /// Replay buffer capacity in transitions (default 1000000).
    #[arg(long, value_name = "N")]
    pub buffer_size: Option<usize>,
    /// Normalise network inputs with running statistics.
    #[arg(long)]
    pub normalize_obs: bool,
}

/// Most simulated time `lingo mpc --seconds` takes: an hour is far past
/// any task and, at MPC's speed on two cores, a day of wall time.
pub const MAX_SIM_SECONDS: f64 = 3600.0;

fn parse_seconds(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 && x <= MAX_SIM_SECONDS => Ok(x),
        Ok(x) => Err(format!(
            "{x} s: give a number of seconds greater than 0 and at most {MAX_SIM_SECONDS}"
        )),
        Err(_) => Err(format!("`{s}` is not a number of seconds")),
    }
}

fn parse_mixing(s: &str) -> Result<lingo::rl::config::Mixing, String> {
    use lingo::rl::config::Mixing;
    match s {
        "step" => Ok(Mixing::Step),
        "episode" => Ok(Mixing::Episode),
        _ => match s.strip_prefix("segment:").map(str::parse::<usize>) {
            Some(Ok(k)) if k > 0 => Ok(Mixing::Segment(k)),
            _ => Err(format!("`{s}`: use step, episode or segment:K (K ≥ 1)")),
        },
    }
}

/// `lingo experiment`.
#[derive(Subcommand, Debug, Clone)]
pub enum Experiment {
    /// TD3, RLingua, RLingua-plus and the controller alone over seeds: one
    /// plot of mean evaluation success against environment steps with a
    /// band over seeds, and a table.
    SampleEfficiency {
        /// The task (a panda_gym or an RLBench-style one).
        #[arg(long)]
        env: String,
        /// The controller RLingua learns from.
        #[arg(long, value_name = "FILE")]
        controller: PathBuf,
        /// Seeds per algorithm (0, 1, ...).
        #[arg(long, default_value_t = 3)]
        seeds: u64,
        /// Environment steps per run.
        #[arg(long, default_value_t = 100_000)]
        steps: u64,
        /// Algorithms to run.
        #[arg(
            long,
            value_enum,
            value_delimiter = ',',
            default_value = "td3,rlingua,rlingua-plus"
        )]
        algos: Vec<AlgoArg>,
        /// Where the runs, plot and table go.
        #[arg(long)]
        out: PathBuf,
        /// Train nothing: build the table and plot from the runs' own
        /// `metrics.csv` in --out. For runs made one at a time with `lingo
        /// train` (on other machines, or by another lingo version, whose
        /// checkpoints this one cannot resume); a missing run is an error.
        #[arg(long)]
        report: bool,
        #[command(flatten)]
        knobs: TrainKnobs,
    },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum AlgoArg {
    Td3,
    Rlingua,
    RlinguaPlus,
}

impl From<AlgoArg> for lingo::rl::config::Algo {
    fn from(a: AlgoArg) -> Self {
        match a {
            AlgoArg::Td3 => Self::Td3,
            AlgoArg::Rlingua => Self::Rlingua,
            AlgoArg::RlinguaPlus => Self::RlinguaPlus,
        }
    }
}

/// How to reach the model; shared by `generate` and `chat`.
#[derive(clap::Args, Debug, Clone)]
pub struct LlmArgs {
    /// Model name (overrides the config file).
    #[arg(long)]
    pub model: Option<String>,
    /// A TOML file with an `[llm]` table (base_url, model, api_key_env, ...).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Cache answers in DIR, keyed by a hash of the request.
    #[arg(long, value_name = "DIR")]
    pub cache: Option<PathBuf>,
    /// Also replay from these transcript files (offline mode).
    #[arg(long, value_name = "FILE")]
    pub replay: Vec<PathBuf>,
    /// Repair rounds after the first answer.
    #[arg(long, value_name = "K", default_value_t = lingo::llm::DEFAULT_REPAIR_ROUNDS)]
    pub repair_rounds: usize,
    /// Send the schema's grammar with program requests (the server must support it).
    #[arg(long)]
    pub constrain: bool,
    /// Sampling temperature.
    #[arg(long)]
    pub temperature: Option<f64>,
    /// Most tokens per answer.
    #[arg(long)]
    pub max_tokens: Option<u32>,
    /// Sampling seed, for servers that honour one.
    #[arg(long)]
    pub seed: Option<u64>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum GrammarFormat {
    Lark,
    Gbnf,
}

/// A MuJoCo robot on the command line: its values are
/// [`Robot::ALL`]'s names, so the robots are named in one place.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RobotArg(pub Robot);

impl ValueEnum for RobotArg {
    fn value_variants<'a>() -> &'a [Self] {
        static VARIANTS: std::sync::LazyLock<Vec<RobotArg>> =
            std::sync::LazyLock::new(|| Robot::ALL.map(RobotArg).to_vec());
        &VARIANTS
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.0.name()))
    }
}

/// A reward layer on the command line, named as
/// [`RewardProfile::name`] names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ProfileArg(pub RewardProfile);

impl ValueEnum for ProfileArg {
    fn value_variants<'a>() -> &'a [Self] {
        const VARIANTS: [ProfileArg; 2] = [
            ProfileArg(RewardProfile::ALL[0]),
            ProfileArg(RewardProfile::ALL[1]),
        ];
        &VARIANTS
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let help = match self.0 {
            RewardProfile::Lingo => "lingo's reward layer: decimetres, balance and posture regularisers, the sim-to-real terms always on",
            RewardProfile::L2r => "the paper's: its weights in metres, no extra terms, sim-to-real only on set_sim2real_regularization_reward()",
        };
        Some(clap::builder::PossibleValue::new(self.0.name()).help(help))
    }
}

impl RobotArg {
    /// The robot as the reward pipeline needs it: its prompt key is its
    /// name.
    pub fn reward_robot(self) -> lingo::llm::RewardRobot {
        lingo::llm::RewardRobot {
            key: self.0.name().into(),
            reward_schema: self.0.reward_schema(),
            baseline_schema: self.0.baseline_schema(),
        }
    }
}

/// `lingo check`'s output formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum CheckFormat {
    /// rustc-like text.
    Human,
    /// JSON, for tools and LLM repair loops.
    Json,
    /// The stable text snapshot tests record.
    Snapshot,
}

/// Result output formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// rustc-like text.
    Human,
    /// JSON, for tools and LLM repair loops.
    Json,
}

/// Schema output formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SchemaFormat {
    /// TOML.
    Toml,
    /// Markdown API listing.
    Md,
}

/// When to colour output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Default)]
pub enum Color {
    /// On a terminal, unless `NO_COLOR` is set.
    #[default]
    Auto,
    /// Always.
    Always,
    /// Never.
    Never,
}
