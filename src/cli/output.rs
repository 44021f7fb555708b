//! Where the command's words go, the same way for every subcommand:
//! results on stdout; diagnostics, notes and progress on stderr. `--quiet`
//! keeps only results and errors, `--verbose` adds detail, `--color` and
//! `NO_COLOR` decide colour, and a progress bar (with its ETA) is drawn only
//! on a terminal.

use std::io::IsTerminal;
use std::sync::OnceLock;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::args::{Color, Global};

static SETTINGS: OnceLock<Global> = OnceLock::new();

/// Set the process's output settings from the command line (once).
pub fn init(global: &Global) {
    let _ = SETTINGS.set(global.clone());
}

fn settings() -> Global {
    SETTINGS.get().cloned().unwrap_or_default()
}

/// Whether notes are shown (not `--quiet`).
pub fn notes() -> bool {
    !settings().quiet
}

/// Whether detail is shown (`--verbose`).
pub fn verbose() -> bool {
    settings().verbose
}

/// The answer block `--block N` asks for.
pub fn block() -> Option<usize> {
    settings().block
}

/// Whether to colour what goes to stdout (`true`) or stderr (`false`).
/// `--color always|never` decides; `auto` colours a terminal unless
/// `NO_COLOR` is set to anything non-empty (<https://no-color.org>).
pub fn colored(stdout: bool) -> bool {
    match settings().color {
        Color::Always => true,
        Color::Never => false,
        Color::Auto => {
            let no_color = std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty());
            let terminal = if stdout {
                std::io::stdout().is_terminal()
            } else {
                std::io::stderr().is_terminal()
            };
            terminal && !no_color
        }
    }
}

/// A note on stderr, dropped by `--quiet`.
macro_rules! note {
    ($($arg:tt)*) => {
        if $crate::cli::output::notes() {
            eprintln!($($arg)*);
        }
    };
}
pub(crate) use note;

/// Detail on stderr, shown only with `--verbose`.
macro_rules! detail {
    ($($arg:tt)*) => {
        if $crate::cli::output::verbose() {
            eprintln!($($arg)*);
        }
    };
}
pub(crate) use detail;

/// A progress bar over `len` units of `what` on stderr, with the elapsed
/// time and an ETA; hidden when stderr is not a terminal or with
/// `--quiet`, so logs and pipes get none of its control codes.
pub fn bar(len: u64, what: &str) -> ProgressBar {
    let shown = notes() && std::io::stderr().is_terminal();
    let bar = ProgressBar::with_draw_target(
        Some(len),
        if shown {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        },
    );
    let template = format!("{{bar:40}} {{pos}}/{{len}} {what} {{msg}} [{{elapsed}}, ETA {{eta}}]");
    bar.set_style(ProgressStyle::with_template(&template).expect("a valid template"));
    bar.enable_steady_tick(Duration::from_millis(250));
    bar
}
