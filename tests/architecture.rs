//! The layering rule, and its only keeper: a layer imports only the layers
//! below it, never one above or a sibling.
//!
//! ```text
//!   cli
//!   ├── rl ──┐      llm
//!   ├── mpc ─┤       │
//!   │      envs      │
//!   │        │       │
//!   └──── runtime ◄──┘
//!            │
//!          lang
//! ```
//!
//! Every `crate::…` path in every file under `src/` (comments aside) is
//! checked against the table; `cli` is the binary on top and may use all.

use std::path::{Path, PathBuf};

/// What each layer may import (itself included).
const MAY_IMPORT: &[(&str, &[&str])] = &[
    ("lang", &["lang"]),
    ("runtime", &["lang", "runtime"]),
    ("envs", &["lang", "runtime", "envs"]),
    ("mpc", &["lang", "runtime", "envs", "mpc", "rng"]),
    ("rl", &["lang", "runtime", "envs", "rl", "rng"]),
    ("llm", &["lang", "runtime", "llm"]),
    ("rng.rs", &[]),
];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The layers a file names after `crate::`, with the line, in order;
/// `crate::{a, b::c}` names `a` and `b`.
fn imports(text: &str) -> Vec<(usize, String)> {
    let mut found = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(at) = rest.find("crate::") {
            rest = &rest[at + "crate::".len()..];
            let names: Vec<&str> = match rest.strip_prefix('{') {
                Some(group) => group
                    .split('}')
                    .next()
                    .unwrap_or("")
                    .split(',')
                    .map(|item| item.trim().split("::").next().unwrap_or(""))
                    .collect(),
                None => vec![rest
                    .split(|c: char| !c.is_alphanumeric() && c != '_')
                    .next()
                    .unwrap_or("")],
            };
            found.extend(
                names
                    .into_iter()
                    .filter(|name| !name.is_empty())
                    .map(|name| (n + 1, name.to_string())),
            );
        }
    }
    found
}

#[test]
fn layers_import_only_the_layers_below_them() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.sort();
    let mut broken = Vec::new();
    for file in &files {
        let relative = file.strip_prefix(&src).unwrap();
        let layer = relative
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        let Some((_, allowed)) = MAY_IMPORT.iter().find(|(l, _)| *l == layer) else {
            // lib.rs and main.rs assemble the layers; cli is on top.
            continue;
        };
        let text = std::fs::read_to_string(file).unwrap();
        for (line, imported) in imports(&text) {
            if !allowed.contains(&imported.as_str()) {
                broken.push(format!(
                    "src/{}:{line}: `{layer}` imports `crate::{imported}`, which is not below it",
                    relative.display()
                ));
            }
        }
    }
    assert!(broken.is_empty(), "layering broken:\n{}", broken.join("\n"));
}

#[test]
fn every_layer_of_the_table_exists_and_nothing_is_left_out() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut top: Vec<String> = std::fs::read_dir(&src)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    top.sort();
    for name in &top {
        let known = MAY_IMPORT.iter().any(|(l, _)| l == name)
            || ["cli", "lib.rs", "main.rs"].contains(&name.as_str());
        assert!(known, "src/{name} is in no layer of tests/architecture.rs");
    }
    assert_eq!(
        imports(
            "use crate::{lang::ir, runtime};\nlet x = crate::envs::schema(\"a\"); // crate::rl"
        ),
        [
            (1, "lang".to_string()),
            (1, "runtime".to_string()),
            (2, "envs".to_string())
        ]
    );
}
