//! `lingo check` and `lingo fix`.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use anyhow::{Context, Result};
use serde_json::json;

use super::args::CheckFormat;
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
    let mut c = lingo::runtime::check_answer_from(&text, schema, super::output::block());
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

pub fn check(path: &Path, schema: &Schema, format: CheckFormat, ir: bool) -> Result<ExitCode> {
    if !path.is_dir() {
        let ok = check_one(path, schema, format, ir)?;
        if format == CheckFormat::Json {
            writeln!(
                std::io::stdout().lock(),
                "{}",
                serde_json::to_string_pretty(&ok.1)?
            )?;
        }
        return Ok(exit(ok.0));
    }
    let mut files: Vec<std::path::PathBuf> = std::fs::read_dir(path)
        .with_context(|| format!("reading {}", path.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    if files.is_empty() {
        anyhow::bail!("{} holds no files to check", path.display());
    }
    let mut all_ok = true;
    let mut values = Vec::new();
    for (k, file) in files.iter().enumerate() {
        if k > 0 && format != CheckFormat::Json {
            println!();
        }
        let (ok, value) = check_one(file, schema, format, ir)?;
        all_ok &= ok;
        values.push(value);
    }
    if format == CheckFormat::Json {
        writeln!(
            std::io::stdout().lock(),
            "{}",
            serde_json::to_string_pretty(&values)?
        )?;
    }
    Ok(exit(all_ok))
}

fn exit(ok: bool) -> ExitCode {
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(super::REJECTED)
    }
}

/// Check one file and print its result (JSON is returned, for the caller
/// to print alone or in an array); whether it is valid.
fn check_one(
    path: &Path,
    schema: &Schema,
    format: CheckFormat,
    ir: bool,
) -> Result<(bool, serde_json::Value)> {
    let name = super::source_name(path);
    if format == CheckFormat::Snapshot {
        let text = super::read_text(path)?;
        print!("{}", lingo::runtime::snapshot(&name, &text, schema));
        let ok = lingo::runtime::check_answer(&text, schema).result.is_ok();
        return Ok((ok, serde_json::Value::Null));
    }
    let c = check_file(path, schema)?;
    let errors = c.result.diagnostics.iter().filter(|d| d.is_error()).count();
    let warnings = c.result.diagnostics.len() - errors;
    let mut out = std::io::stdout().lock();
    let value = json!({
        "file": name,
        "schema": schema.name,
        "ok": c.result.is_ok(),
        "extracted": { "offset": c.offset, "note": c.note },
        "op_bound": c.result.program.as_ref().map(|p| p.op_bound),
        "diagnostics": diagnostic::to_json(&c.text, &c.result.diagnostics),
    });
    if format == CheckFormat::Human {
        // The diagnostics go to stderr, as every subcommand's do; the
        // verdict (and the IR) is the result, on stdout.
        let mut err = std::io::stderr().lock();
        if let Some(note) = &c.note {
            super::output::note!("note: {note}");
        }
        let colored = super::output::colored(false);
        diagnostic::render_human(&mut err, &name, &c.text, &c.result.diagnostics, colored)?;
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
                    writeln!(err, "{footer}")?;
                }
            }
        }
    }
    Ok((c.result.is_ok(), value))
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
    if write && super::is_stdin(path) {
        anyhow::bail!(
            "--write needs a file to write back to; without it the fixed program goes to stdout"
        );
    }
    let c = check_file(path, schema)?;
    if c.program.is_empty() {
        let mut err = std::io::stderr().lock();
        diagnostic::render_human(
            &mut err,
            &super::source_name(path),
            &c.text,
            &c.result.diagnostics,
            super::output::colored(false),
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
        super::output::note!(
            "fixed {applied} problem{} in {}",
            if applied == 1 { "" } else { "s" },
            path.display()
        );
    } else {
        print!("{fixed}");
        if !fixed.ends_with('\n') {
            println!();
        }
        super::output::note!(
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
        &super::source_name(path),
        &c.text,
        &remaining,
        super::output::colored(false),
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
