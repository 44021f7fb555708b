//! The `lingo` binary.

mod cli;

use std::process::ExitCode;

use clap::{CommandFactory, FromArgMatches};

fn main() -> ExitCode {
    let parsed = match cli::args::Cli::command()
        .try_get_matches()
        .and_then(|m| cli::args::Cli::from_arg_matches(&m).map(|c| c.with_sources(&m)))
    {
        Ok(p) => p,
        Err(e) => {
            let usage = e.use_stderr();
            let _ = e.print();
            return if usage {
                ExitCode::from(cli::USAGE)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    match cli::run(parsed) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", cli::render_error(&e));
            ExitCode::from(cli::exit_status(&e))
        }
    }
}
