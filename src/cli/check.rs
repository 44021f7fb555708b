//! `lingo check` and `lingo fix`.

use std::io::{IsTerminal, Write};
use std::path::Path;
use std::process::ExitCode;

use anyhow::{Context, Result};
use serde_json::json;

use super::args::{Color, Format};
use lingo::lang::diagnostic::{self, Diagnostic};
use lingo::lang::schema::Schema;
use lingo::lang::{check_source, fix, CheckResult};

/// An answer and its check.
struct Checked {
    text: String,
    offset: usize,
    program: String,
    note: Option<String>,
    result: CheckResult,
}

fn check_file(path: &Path, schema: &Schema) -> Result<Checked> {
    let text = super::read_text(path)?;
    let mut c = lingo::runtime::check_answer(&text, schema);
    super::suggest_schemas(&c.program, &mut c.result.diagnostics);
    // Show only the start of an oversized file: the renderer prints whole lines.
    let text = if text.len() > lingo::runtime::MAX_ANSWER_BYTES {
        excerpt(&text)
    } else {
        text
    };
    Ok(Checked {
        text,
        offset: c.offset,
        program: c.program,
        note: c.note,
        result: c.result,
    })
}

pub fn check(
    path: &Path,
    schema: &Schema,
    format: Format,
    ir: bool,
    color: Color,
) -> Result<ExitCode> {
    let c = check_file(path, schema)?;
    let errors = c.result.diagnostics.iter().filter(|d| d.is_error()).count();
    let warnings = c.result.diagnostics.len() - errors;
    let name = path.display().to_string();
    let mut out = std::io::stdout().lock();
    match format {
        Format::Json => {
            let value = json!({
                "file": name,
                "schema": schema.name,
                "ok": c.result.is_ok(),
                "extracted": { "offset": c.offset, "note": c.note },
                "op_bound": c.result.program.as_ref().map(|p| p.op_bound),
                "diagnostics": diagnostic::to_json(&c.text, &c.result.diagnostics),
            });
            writeln!(out, "{}", serde_json::to_string_pretty(&value)?)?;
        }
        Format::Human => {
            let colored = match color {
                Color::Always => true,
                Color::Never => false,
                Color::Auto => std::io::stdout().is_terminal(),
            };
            if let Some(note) = &c.note {
                writeln!(out, "note: {note}")?;
            }
            diagnostic::render_human(&mut out, &name, &c.text, &c.result.diagnostics, colored)?;
            match &c.result.program {
                Some(p) => {
                    let kind = if schema.is_controller() {
                        "controller"
                    } else {
                        "reward program"
                    };
                    writeln!(
                        out,
                        "ok: {name} is a valid {kind} for {} (operation bound {} per call{})",
                        schema.name,
                        p.op_bound,
                        plural_warnings(warnings)
                    )?;
                    if ir {
                        write!(out, "{p}")?;
                    }
                }
                None => {
                    writeln!(
                        out,
                        "error: {name} has {errors} error{}{}",
                        if errors == 1 { "" } else { "s" },
                        plural_warnings(warnings)
                    )?;
                    if let Some(footer) = super::explain::footer(&c.result.diagnostics) {
                        writeln!(out, "{footer}")?;
                    }
                }
            }
        }
    }
    Ok(if c.result.is_ok() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn excerpt(text: &str) -> String {
    let mut end = 120.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let line_end = text[..end].find('\n').unwrap_or(end);
    format!("{} …", &text[..line_end])
}

fn plural_warnings(n: usize) -> String {
    match n {
        0 => String::new(),
        1 => ", 1 warning".into(),
        n => format!(", {n} warnings"),
    }
}

pub fn fix(path: &Path, schema: &Schema, write: bool) -> Result<ExitCode> {
    let c = check_file(path, schema)?;
    if c.program.is_empty() {
        let mut err = std::io::stderr().lock();
        diagnostic::render_human(
            &mut err,
            &path.display().to_string(),
            &c.text,
            &c.result.diagnostics,
            false,
        )?;
        return Ok(ExitCode::from(1));
    }
    let fix::Fixed {
        text: fixed,
        applied,
        map,
    } = fix::fix_all_mapped(&c.program, schema, 16);
    let after = check_source(&fixed, schema);
    if write {
        let mut text = c.text.clone();
        text.replace_range(c.offset..c.offset + c.program.len(), &fixed);
        lingo_atomic_write(path, &text)?;
        eprintln!(
            "fixed {applied} problem{} in {}",
            if applied == 1 { "" } else { "s" },
            path.display()
        );
    } else {
        print!("{fixed}");
        if !fixed.ends_with('\n') {
            println!();
        }
        eprintln!(
            "applied {applied} fix{}",
            if applied == 1 { "" } else { "es" }
        );
    }
    if after.is_ok() {
        return Ok(ExitCode::SUCCESS);
    }
    // Reported at the lines of the file as given, not of the fixed text.
    let mut remaining: Vec<Diagnostic> = after
        .diagnostics
        .into_iter()
        .filter(Diagnostic::is_error)
        .map(|d| d.map_spans(|s| map.span_to_original(s)).shifted(c.offset))
        .collect();
    super::suggest_schemas(&fixed, &mut remaining);
    eprintln!(
        "{} error{} need a person (or the model):",
        remaining.len(),
        if remaining.len() == 1 { "" } else { "s" }
    );
    diagnostic::render_human(
        &mut std::io::stderr().lock(),
        &path.display().to_string(),
        &c.text,
        &remaining,
        false,
    )?;
    Ok(ExitCode::from(1))
}

/// Write through a temporary file and rename, so a crash never leaves a
/// half-written program.
fn lingo_atomic_write(path: &Path, text: &str) -> Result<()> {
    let tmp = path.with_extension("lingo-tmp");
    std::fs::write(&tmp, text).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("replacing {}", path.display()))?;
    Ok(())
}
