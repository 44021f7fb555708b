//! README's commands, run as written: every line of its `sh` blocks, with
//! the `lingo` binary on `PATH`, in a scratch directory that sees the
//! repository's `examples/` and `tests/` (so what the commands write stays
//! out of the checkout). A line may say `# exits N` when it is meant to
//! fail, or `# needs a network`, which is not run; `cargo` lines are the
//! set-up commands at the top.

use std::path::{Path, PathBuf};
use std::process::Command;

/// One command of README: its text (continuation lines joined) and the
/// exit status it says it has.
struct Example {
    line: usize,
    command: String,
    exits: i32,
}

fn examples(readme: &str) -> Vec<Example> {
    let mut out = Vec::new();
    let mut in_sh = false;
    let mut pending: Option<(usize, String)> = None;
    for (k, line) in readme.lines().enumerate() {
        let trimmed = line.trim_start();
        if trimmed.starts_with("```") {
            in_sh = trimmed == "```sh";
            continue;
        }
        if !in_sh {
            continue;
        }
        let (start, mut text) = match pending.take() {
            Some((start, head)) => (start, format!("{head} {}", line.trim())),
            None => (k + 1, line.trim().to_string()),
        };
        if let Some(head) = text.strip_suffix('\\') {
            pending = Some((start, head.trim_end().to_string()));
            continue;
        }
        if text.is_empty() || text.starts_with("cargo ") || text.contains("# needs a network") {
            continue;
        }
        let exits = text
            .split("# exits ")
            .nth(1)
            .and_then(|rest| rest.split(|c: char| !c.is_ascii_digit()).next())
            .and_then(|n| n.parse().ok())
            .unwrap_or(0);
        // Comments are for the reader; `#` appears in no command itself.
        if let Some(at) = text.find("   #").or_else(|| text.find("  #")) {
            text.truncate(at);
        }
        out.push(Example {
            line: start,
            command: text.trim().to_string(),
            exits,
        });
    }
    out
}

#[test]
fn every_readme_command_runs_as_written() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let all = examples(&readme);
    assert!(all.len() >= 20, "only {} commands found", all.len());
    let dir = std::env::temp_dir().join(format!("lingo-readme-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for shared in ["examples", "tests"] {
        std::os::unix::fs::symlink(root.join(shared), dir.join(shared)).unwrap();
    }
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_lingo"));
    let path = format!(
        "{}:{}",
        bin.parent().unwrap().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    for e in &all {
        let out = Command::new("sh")
            .args(["-c", &e.command])
            .current_dir(&dir)
            .env("PATH", &path)
            .env_remove("OPENAI_BASE_URL")
            .env_remove("OPENAI_API_KEY")
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(e.exits),
            "README.md:{}: `{}`\n{}",
            e.line,
            e.command,
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
