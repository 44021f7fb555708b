//! Snapshot-testing recorded LLM answers from your own crate.
//!
//! A suite of answers a model gave (one file each) is reviewed as text:
//! [`lingo::runtime::snapshot`] renders what lingo makes of an answer — the
//! block it took, the program, every diagnostic and, when the program
//! checks, its typed IR — deterministically, so `insta` (or a plain diff)
//! shows exactly what changed when the model, the prompt or lingo does.
//!
//! Run the snapshot test with `cargo test --example snapshot_answers` and
//! review changes with `cargo insta review`. Run the example itself to
//! print the snapshots of a directory (the same text as
//! `lingo check DIR --schema panda-reach --format snapshot`):
//!
//! ```sh
//! cargo run --example snapshot_answers -- examples/recorded_answers panda-reach
//! ```

use std::path::Path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let dir = args
        .next()
        .unwrap_or_else(|| "examples/recorded_answers".into());
    let schema_name = args.next().unwrap_or_else(|| "panda-reach".into());
    let schema = lingo::envs::schema(&schema_name).ok_or("unknown bundled schema")?;
    let mut files: Vec<_> = std::fs::read_dir(&dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    files.sort();
    for path in files {
        let answer = std::fs::read_to_string(&path)?;
        println!(
            "{}",
            lingo::runtime::snapshot(&name(&path), &answer, &schema)
        );
    }
    Ok(())
}

fn name(path: &Path) -> String {
    path.file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
}

#[cfg(test)]
mod tests {
    /// One snapshot per recorded answer, in `examples/snapshots/`.
    #[test]
    fn recorded_answers() {
        let schema = lingo::envs::schema("panda-reach").unwrap();
        insta::glob!("recorded_answers/*.md", |path| {
            let answer = std::fs::read_to_string(path).unwrap();
            insta::assert_snapshot!(lingo::runtime::snapshot(
                &super::name(path),
                &answer,
                &schema
            ));
        });
    }
}
