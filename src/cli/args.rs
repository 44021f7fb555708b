//! Command-line arguments: parsed and validated here, with no I/O; the
//! command modules build the working objects.

use std::path::PathBuf;

use clap::{Parser, Subcommand, ValueEnum};

/// lingo: check, compile and run LLM-written robot controllers and rewards.
#[derive(Parser, Debug)]
#[command(
    name = "lingo",
    version,
    about,
    long_about = None,
    propagate_version = true,
    after_help = "Examples:\n  lingo demo\n  lingo check answer.md --schema panda-pick-and-place\n  lingo check answer.md --schema quadruped-reward --format json\n  lingo fix answer.md --schema manipulator-reward --write\n  lingo schema --list\n  lingo schema panda-push --format toml > my_robot.toml"
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Check a program or a raw LLM answer against a schema.
    ///
    /// Exit status: 0 when the program is valid (warnings allowed), 1 when
    /// it has errors, 2 for usage errors (bad flags, unreadable file,
    /// unknown schema).
    Check {
        /// The program, or an LLM answer in Markdown with fenced blocks.
        file: PathBuf,
        /// A bundled schema name (see `lingo schema --list`) or a schema TOML file.
        #[arg(long, short)]
        schema: String,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Human)]
        format: Format,
        /// Also print the typed IR of a valid program.
        #[arg(long)]
        ir: bool,
        /// Colour diagnostics.
        #[arg(long, value_enum, default_value_t = Color::Auto)]
        color: Color,
    },
    /// Apply every machine-applicable fix and print the fixed program.
    Fix {
        /// The program or LLM answer.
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
}

/// Diagnostic output formats.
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
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Color {
    /// When standard output is a terminal.
    Auto,
    /// Always.
    Always,
    /// Never.
    Never,
}
