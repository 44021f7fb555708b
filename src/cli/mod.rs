//! The `lingo` command: ties the layers together. The only module that
//! prints or uses `anyhow`.

pub mod args;
mod chat;
mod check;
mod demo;
mod explain;
mod generate;
mod grammar;
mod mpc;
mod plot;
mod run;
mod schema;
mod train;

use std::path::Path;
use std::process::ExitCode;

use anyhow::{bail, Context, Result};

use args::{Cli, Command};
use lingo::lang::schema::Schema;

/// Exit status for usage errors: bad arguments, unknown names, unreadable
/// input.
pub const USAGE: u8 = 2;
/// Exit status when the work itself failed: a simulation or a learner
/// diverged, the model's server failed, a result could not be written.
pub const FAILED: u8 = 3;

/// The exit status of an error: [`FAILED`] when a layer's work failed,
/// [`USAGE`] otherwise (the command could not start as given).
pub fn exit_status(e: &anyhow::Error) -> u8 {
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

/// Run a parsed command line.
pub fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Check {
            file,
            schema,
            format,
            ir,
            color,
        } => check::check(&file, &load_schema(&schema)?, format, ir, color),
        Command::Fix {
            file,
            schema,
            write,
        } => check::fix(&file, &load_schema(&schema)?, write),
        Command::Schema { name, format, list } => schema::print(name.as_deref(), format, list),
        Command::Demo => demo::run(),
        Command::Run {
            controller,
            env,
            episodes,
            seed,
            dense,
            trace,
            plot,
        } => run::run(
            &controller,
            &env,
            episodes,
            seed,
            dense,
            trace.as_deref(),
            plot.as_deref(),
        ),
        Command::Train(a) => train::train(&a),
        Command::Eval {
            checkpoint,
            episodes,
            controller,
        } => train::eval(&checkpoint, episodes, controller.as_deref()),
        Command::Experiment(args::Experiment::SampleEfficiency {
            env,
            controller,
            seeds,
            steps,
            algos,
            out,
            knobs,
        }) => train::sample_efficiency(&train::Experiment {
            env: &env,
            controller: &controller,
            seeds,
            steps,
            algos: &algos,
            out: &out,
            knobs: &knobs,
        }),
        Command::Mpc {
            robot,
            reward,
            seconds,
            seed,
            task,
            planner,
            out,
            video,
            frames,
            fps,
            list_tasks,
        } => {
            if list_tasks {
                return mpc::list_tasks();
            }
            let Some(args::RobotArg(robot)) = robot else {
                anyhow::bail!("--robot is required unless --list-tasks is given");
            };
            mpc::run(&mpc::Args {
                robot,
                rewards: &reward,
                seconds,
                seed,
                task: task.as_deref(),
                planner: planner.as_deref(),
                out: &out,
                video: video.as_deref(),
                frames,
                fps,
            })
        }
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
            llm,
        } => chat::run(robot, coder_only, transcript, &llm),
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
/// invalid UTF-8 is reported with its offset.
pub fn read_text(path: &Path) -> Result<String> {
    let limit = lingo::runtime::MAX_ANSWER_BYTES as u64;
    utf8(path, read_limited(path, limit, "a program or an answer")?)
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
}

/// Read a program or raw answer and check it against `schema`; the
/// extracted program, or the diagnostics on stderr and an error.
pub fn checked_program(path: &Path, schema: &Schema) -> Result<CheckedProgram> {
    let text = read_text(path)?;
    let name = path.display().to_string();
    let mut checked = lingo::runtime::check_answer(&text, schema);
    suggest_schemas(&checked.program, &mut checked.result.diagnostics);
    let Some(program) = checked.result.program.clone() else {
        lingo::lang::diagnostic::render_human(
            &mut std::io::stderr(),
            &name,
            &text,
            &checked.result.diagnostics,
            false,
        )?;
        bail!("{name} does not check against {}", schema.name);
    };
    Ok(CheckedProgram { program })
}
