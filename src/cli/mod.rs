//! The `lingo` command: ties the layers together. The only module that
//! prints or uses `anyhow`.

pub mod args;
mod chat;
mod check;
mod demo;
mod explain;
mod generate;
mod grammar;
mod interrupt;
mod mpc;
pub mod output;
mod plot;
mod run;
mod schema;
mod sweep;
mod train;
mod train_env;

use std::path::Path;
use std::process::ExitCode;

use anyhow::{bail, Context, Result};

use args::{Cli, Command};
use lingo::lang::schema::Schema;

/// Exit status when a program is rejected or a task's check fails.
pub const REJECTED: u8 = 1;
/// Exit status for usage errors: bad arguments, unknown names, unreadable
/// input.
pub const USAGE: u8 = 2;
/// Exit status when the work itself failed: a simulation or a learner
/// diverged, the model's server failed, a result could not be written.
pub const FAILED: u8 = 3;

/// A program that does not check, or a run whose episodes or task failed:
/// the error behind exit status [`REJECTED`], for every subcommand alike.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Rejected(pub String);

/// The exit status of an error: [`REJECTED`] for a rejected program or a
/// failed task, [`FAILED`] when a layer's work failed, [`USAGE`] otherwise
/// (the command could not start as given).
pub fn exit_status(e: &anyhow::Error) -> u8 {
    if e.chain().any(|c| c.is::<Rejected>()) {
        return REJECTED;
    }
    use lingo::envs::mujoco::MujocoError;
    use lingo::llm::LlmError;
    use lingo::mpc::MpcError;
    use lingo::rl::RlError;
    let failed = e.chain().any(|c| {
        c.is::<MpcError>()
            || c.is::<MujocoError>()
            || c.is::<RlError>()
            || c.downcast_ref::<LlmError>().is_some_and(|l| {
                // A request the configuration cannot serve is a usage error.
                !matches!(
                    l,
                    LlmError::Config(_)
                        | LlmError::Endpoint(_)
                        | LlmError::ConfigFile { .. }
                        | LlmError::NoRecording { .. }
                )
            })
            || c.downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() != std::io::ErrorKind::NotFound)
    });
    if failed {
        FAILED
    } else {
        USAGE
    }
}

/// An error and its causes on one line, each said once: lingo's errors
/// quote their cause in their own message (so a library user printing just
/// the error sees it), and printing the chain as well would repeat it
/// (`checkpoint run.ckpt: No such file: No such file`).
///
/// ```ignore
/// let e = anyhow::anyhow!("inner").context("outer: inner");
/// assert_eq!(render_error(&e), "outer: inner");
/// ```
pub fn render_error(e: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in e.chain() {
        let m = cause.to_string();
        if m.is_empty() || out.contains(&m) {
            continue;
        }
        if !out.is_empty() {
            out.push_str(": ");
        }
        out.push_str(&m);
    }
    out
}

/// Run a parsed command line.
pub fn run(cli: Cli) -> Result<ExitCode> {
    output::init(&cli.global);
    match cli.command {
        Command::Check {
            file,
            schema,
            format,
            ir,
        } => check::check(&file, &load_schema(&schema)?, format, ir),
        Command::Fix {
            file,
            schema,
            write,
        } => check::fix(&file, &load_schema(&schema)?, write),
        Command::Schema { name, format, list } => schema::print(name.as_deref(), format, list),
        Command::Demo => demo::run(),
        Command::Run {
            list_envs: true,
            format,
            ..
        } => run::list_envs(format),
        Command::Run {
            controller: Some(controller),
            env: Some(env),
            episodes,
            seed,
            dense,
            trace,
            plot,
            format,
            ..
        } => run::run(&run::Args {
            controller: &controller,
            env: &env,
            episodes,
            seed,
            dense,
            trace: trace.as_deref(),
            plot: plot.as_deref(),
            format,
        }),
        // clap requires both unless --list-envs is given.
        Command::Run { .. } => {
            anyhow::bail!("lingo run needs a controller and --env, or --list-envs")
        }
        Command::Train(a) => train::train(&a),
        Command::Eval {
            checkpoint,
            episodes,
            seed,
            controller,
            format,
        } => train::eval(&train::EvalArgs {
            checkpoint: &checkpoint,
            episodes,
            controller: controller.as_deref(),
            seed,
            format,
        }),
        Command::Experiment(args::Experiment::SampleEfficiency {
            env,
            controller,
            seeds,
            steps,
            algos,
            out,
            report,
            knobs,
        }) => train::sample_efficiency(&train::Experiment {
            env: &env,
            controller: &controller,
            seeds,
            steps,
            algos: &algos,
            out: &out,
            report,
            knobs: &knobs,
        }),
        Command::Mpc {
            robot,
            reward,
            baseline,
            profile,
            seconds,
            seed,
            task,
            planner,
            out,
            video,
            frames,
            fps,
            list_tasks,
            format,
            realtime,
        } => {
            if list_tasks {
                return mpc::list_tasks();
            }
            mpc::run(&mpc::Args {
                robot: robot.map(|args::RobotArg(r)| r),
                rewards: &reward,
                baseline: baseline.as_deref(),
                profile: profile.0,
                seconds,
                seed,
                task: task.as_deref(),
                planner: planner.as_deref(),
                out: &out,
                video: video.as_deref(),
                frames,
                fps,
                format,
                realtime,
            })
        }
        Command::Sweep(a) => sweep::run(&a),
        Command::Explain { code, list } => explain::print(code.as_deref(), list),
        Command::Grammar {
            schema,
            format,
            sample,
        } => grammar::print(&schema, format, sample),
        Command::Generate(what) => generate::run(what),
        Command::Chat {
            robot,
            coder_only,
            transcript,
            simulate,
            contact_sheets,
            profile,
            llm,
        } => chat::run(
            robot,
            coder_only,
            transcript,
            simulate.then_some(contact_sheets),
            profile.0,
            &llm,
        ),
    }
}

/// A bundled schema by name, or a TOML schema file by path.
pub fn load_schema(name: &str) -> Result<Schema> {
    if let Some(s) = lingo::envs::schema(name) {
        return Ok(s);
    }
    let path = Path::new(name);
    if name.ends_with(".toml") || path.exists() {
        let text = utf8(path, read_limited(path, MAX_SCHEMA_BYTES, "a schema file")?)?;
        return Schema::from_toml(&text)
            .with_context(|| format!("loading schema {}", path.display()));
    }
    bail!(
        "unknown schema `{name}`; bundled schemas: {}",
        lingo::envs::schema_names().collect::<Vec<_>>().join(", ")
    )
}

/// Largest schema file read: a bundled schema's TOML is a few kilobytes.
const MAX_SCHEMA_BYTES: u64 = 1 << 20;

/// Read at most `limit` bytes of `path`: one byte more says it is too
/// large, before anything larger is held (`lingo check /dev/zero` once read
/// until memory ran out).
fn read_limited(path: &Path, limit: u64, what: &str) -> Result<Vec<u8>> {
    use std::io::Read;
    let file = std::fs::File::open(path).with_context(|| format!("reading {}", path.display()))?;
    let mut bytes = Vec::new();
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .with_context(|| format!("reading {}", path.display()))?;
    if bytes.len() as u64 > limit {
        bail!(
            "{} is larger than {limit} bytes, the limit for {what}",
            path.display()
        );
    }
    Ok(bytes)
}

fn utf8(path: &Path, bytes: Vec<u8>) -> Result<String> {
    String::from_utf8(bytes).map_err(|e| {
        anyhow::anyhow!(
            "{} is not UTF-8 text (invalid byte at offset {})",
            path.display(),
            e.utf8_error().valid_up_to()
        )
    })
}

/// Read a program or answer file, at most [`lingo::runtime::MAX_ANSWER_BYTES`];
/// `-` reads standard input. Invalid UTF-8 is reported with its offset.
pub fn read_text(path: &Path) -> Result<String> {
    let limit = lingo::runtime::MAX_ANSWER_BYTES as u64;
    if is_stdin(path) {
        use std::io::Read;
        let mut bytes = Vec::new();
        std::io::stdin()
            .lock()
            .take(limit + 1)
            .read_to_end(&mut bytes)
            .context("reading standard input")?;
        if bytes.len() as u64 > limit {
            bail!(
                "standard input is larger than {limit} bytes, the limit for a program or an answer"
            );
        }
        return utf8(Path::new("<stdin>"), bytes);
    }
    utf8(path, read_limited(path, limit, "a program or an answer")?)
}

/// A program's name without its directories, for a plot's title:
/// `examples/controllers/push.rhai` is `push.rhai`, `<stdin>` stays.
pub fn short_name(name: &str) -> String {
    Path::new(name)
        .file_name()
        .map_or(name.to_string(), |f| f.to_string_lossy().into_owned())
}

/// Whether `path` is `-`, standard input.
pub fn is_stdin(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// How a program's source is named in messages: its path, or `<stdin>`.
pub fn source_name(path: &Path) -> String {
    if is_stdin(path) {
        "<stdin>".into()
    } else {
        path.display().to_string()
    }
}

/// Name the bundled schemas a program looks written for, on the check's
/// "written for another schema" diagnostic.
pub fn suggest_schemas(program: &str, diagnostics: &mut [lingo::lang::diagnostic::Diagnostic]) {
    use lingo::lang::diagnostic::Code;
    let Some(d) = diagnostics.iter_mut().find(|d| d.code == Code::WrongSchema) else {
        return;
    };
    let fits = lingo::envs::schemas_declaring(program);
    if !fits.is_empty() {
        d.help.insert(
            0,
            format!(
                "its calls are all in {}: try `--schema {}`",
                fits.iter()
                    .map(|s| format!("`{s}`"))
                    .collect::<Vec<_>>()
                    .join(", "),
                fits[0]
            ),
        );
    }
}

/// A program that checked, as typed IR: compiled without checking again.
pub struct CheckedProgram {
    /// The checked program.
    pub program: lingo::lang::ir::Program,
    /// Its text (extracted from a raw answer).
    pub source: String,
}

/// Read a program or raw answer and check it against `schema`; the
/// extracted program, or the diagnostics on stderr and an error.
pub fn checked_program(path: &Path, schema: &Schema) -> Result<CheckedProgram> {
    let text = read_text(path)?;
    checked_source(&source_name(path), &text, schema)
}

/// [`checked_program`] on text already read, named `name` in diagnostics.
pub fn checked_source(name: &str, text: &str, schema: &Schema) -> Result<CheckedProgram> {
    let mut checked = lingo::runtime::check_answer_from(text, schema, output::block());
    suggest_schemas(&checked.program, &mut checked.result.diagnostics);
    let Some(program) = checked.result.program.clone() else {
        lingo::lang::diagnostic::render_human(
            &mut std::io::stderr(),
            name,
            text,
            &checked.result.diagnostics,
            output::colored(false),
        )?;
        return Err(Rejected(format!("{name} does not check against {}", schema.name)).into());
    };
    Ok(CheckedProgram {
        program,
        source: checked.program,
    })
}
