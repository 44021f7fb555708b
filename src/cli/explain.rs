//! `lingo explain`: a diagnostic code's explanation, as `rustc --explain`.

use std::process::ExitCode;

use anyhow::{bail, Result};
use lingo::lang::explain;

pub fn print(code: Option<&str>, list: bool) -> Result<ExitCode> {
    if list {
        for e in explain::all() {
            println!("{}  {}", e.code, e.title);
        }
        return Ok(ExitCode::SUCCESS);
    }
    let code = code.unwrap_or_default();
    let Some(e) = explain::explain(code) else {
        bail!("no code `{code}`; `lingo explain --list` lists them");
    };
    println!("{}: {}\n", e.code, e.title);
    // The schema line is for the tests that check the examples.
    let body: Vec<&str> = e
        .text
        .lines()
        .filter(|l| !l.starts_with("schema: "))
        .collect();
    println!("{}", body.join("\n").trim());
    println!(
        "\n(The examples are written against the `{}` schema.)",
        e.schema
    );
    Ok(ExitCode::SUCCESS)
}

/// rustc's closing lines: which codes have explanations, and how to read
/// one.
pub fn footer(diagnostics: &[lingo::lang::diagnostic::Diagnostic]) -> Option<String> {
    let mut codes: Vec<&str> = diagnostics
        .iter()
        .filter(|d| d.severity == lingo::lang::diagnostic::Severity::Error)
        .map(|d| d.code.as_str())
        .filter(|c| explain::explain(c).is_some())
        .collect();
    codes.sort_unstable();
    codes.dedup();
    match codes.as_slice() {
        [] => None,
        [one] => Some(format!(
            "For more information about this error, try `lingo explain {one}`."
        )),
        [first, ..] => Some(format!(
            "Some errors have detailed explanations: {}.\nFor more information about an error, try `lingo explain {first}`.",
            codes.join(", ")
        )),
    }
}
