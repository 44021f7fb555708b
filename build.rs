//! With the `mujoco` feature on, makes MuJoCo's shared library available: fetched from the `mujoco`
//! wheel into `third_party/mujoco/lib` when it is not there yet, and put on
//! every binary's run-time search path (rpath), so `cargo run`, `cargo test`
//! and `target/*/lingo` work with no manual step and no system install.
//!
//! mujoco-rs's own build script only emits link flags (it finds them with
//! pkg-config, pointed at `third_party/mujoco/mujoco.pc` by
//! `.cargo/config.toml`); linking happens after this script has run.

use std::path::PathBuf;
use std::process::Command;

const VERSION: &str = "3.17.0";

fn main() {
    commit();
    // Only the MuJoCo robots link MuJoCo: the language alone needs nothing.
    if std::env::var_os("CARGO_FEATURE_MUJOCO").is_none() {
        return;
    }
    println!("cargo::rerun-if-changed=third_party/mujoco/fetch.py");
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    let lib_dir = match std::env::var("MUJOCO_DYNAMIC_LINK_DIR") {
        // The user's own MuJoCo: mujoco-rs links it; we only add the rpath.
        Ok(dir) => PathBuf::from(dir),
        Err(_) => {
            let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("set by cargo"));
            let dir = root.join("third_party/mujoco/lib");
            let lib = dir.join(format!("libmujoco.so.{VERSION}"));
            println!("cargo::rerun-if-changed={}", lib.display());
            if !lib.is_file() {
                fetch(&root);
            }
            dir
        }
    };
    println!("cargo::rustc-link-arg=-Wl,-rpath,{}", lib_dir.display());
}

/// The commit lingo is built from, as `LINGO_COMMIT` (what result rows are
/// named by); `unknown` outside a git checkout. Only files that exist are
/// watched: a missing one would rerun this script on every build.
fn commit() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let git = root.join(".git");
    let head = git.join("HEAD");
    let mut watched = vec![head.clone(), git.join("packed-refs")];
    if let Some(r) = std::fs::read_to_string(&head)
        .ok()
        .and_then(|t| t.strip_prefix("ref: ").map(|r| r.trim().to_string()))
    {
        watched.push(git.join(r));
    }
    for path in watched.iter().filter(|p| p.is_file()) {
        println!("cargo::rerun-if-changed={}", path.display());
    }
    println!("cargo::rerun-if-changed=build.rs");
    let commit = Command::new("git")
        .args(["rev-parse", "--short=7", "HEAD"])
        .current_dir(&root)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .filter(|c| !c.is_empty())
        .unwrap_or_else(|| "unknown".into());
    println!("cargo::rustc-env=LINGO_COMMIT={commit}");
}

fn fetch(root: &std::path::Path) {
    let script = root.join("third_party/mujoco/fetch.py");
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
    let status = Command::new(&python).arg(&script).status();
    match status {
        Ok(s) if s.success() => {}
        Ok(s) => panic!(
            "fetching MuJoCo {VERSION} failed ({s}): `{python} {}` could not download the \
             mujoco=={VERSION} wheel or extract libmujoco.so.{VERSION} from it (its output is \
             above). Either make PyPI reachable for pip, or put libmujoco.so.{VERSION} and a \
             libmujoco.so symlink into third_party/mujoco/lib, or set MUJOCO_DYNAMIC_LINK_DIR \
             to a directory holding them.",
            script.display()
        ),
        Err(e) => panic!(
            "fetching MuJoCo {VERSION} needs Python 3 with pip (`{python}`: {e}). Install \
             python3, set PYTHON to an interpreter, or put libmujoco.so.{VERSION} and a \
             libmujoco.so symlink into third_party/mujoco/lib yourself."
        ),
    }
}
