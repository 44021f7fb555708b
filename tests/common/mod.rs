//! Shared helpers for the integration tests.
#![allow(dead_code)]

use std::path::Path;

use lingo::lang::schema::Schema;

/// The schema a corpus file is written for: its parent directory's name.
pub fn schema_of(path: &Path) -> Schema {
    let name = path
        .parent()
        .and_then(|p| p.file_name())
        .and_then(|n| n.to_str())
        .expect("corpus layout");
    lingo::envs::schema(name).unwrap_or_else(|| panic!("no schema {name}"))
}

/// The program text of an answer, and its offset in the answer.
pub fn program_of<'a>(answer: &'a str, schema: &Schema) -> (&'a str, usize) {
    let (p, e) = lingo::runtime::extract_program(answer, schema).expect("extractable");
    (p, e.span.start)
}

/// Render diagnostics (shifted into answer coordinates) as plain text.
pub fn render(answer: &str, diags: &[lingo::lang::diagnostic::Diagnostic]) -> String {
    let mut out = Vec::new();
    lingo::lang::diagnostic::render_human(&mut out, "answer.md", answer, diags, false).unwrap();
    String::from_utf8(out).unwrap()
}

/// Every corpus file under `dir`, sorted.
pub fn corpus(dir: &str) -> Vec<std::path::PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/corpus")
        .join(dir);
    let mut files = Vec::new();
    for schema in std::fs::read_dir(&root).unwrap() {
        for f in std::fs::read_dir(schema.unwrap().path()).unwrap() {
            files.push(f.unwrap().path());
        }
    }
    files.sort();
    files
}

/// Run `src` compiled and on Rhai's evaluator with `inputs` set by name;
/// both must give the same action.
pub fn same_as_rhai(
    src: &str,
    schema: &lingo::lang::schema::Schema,
    inputs: &[(&str, &[f64])],
) -> Vec<f64> {
    let mut c =
        lingo::runtime::Controller::compile(src, schema).unwrap_or_else(|e| panic!("{src}: {e}"));
    let mut i = c.inputs();
    for (name, v) in inputs {
        if v.len() == 1 {
            i.set_scalar(name, v[0]).unwrap();
        } else {
            i.set(name, v).unwrap();
        }
    }
    let mut out = vec![0.0; c.output_width()];
    c.act(&i, &mut out).unwrap();
    let rhai = lingo::runtime::reference::ReferenceController::new(src, schema)
        .unwrap()
        .call(&i)
        .unwrap();
    assert_eq!(out, rhai, "{src}");
    out
}
