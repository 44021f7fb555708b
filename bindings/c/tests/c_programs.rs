//! The C ABI from C: the error-path program in `tests/c` and the MuJoCo
//! example in `examples/c`, each compiled with the system's `cc` against
//! `include/lingo.h` and the static library of this crate, then run.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `liblingo_c.a`, built for these tests into a target directory of their
/// own. cargo builds a crate's staticlib only when the crate itself is
/// built, not for its tests, and names it without a hash, so the one in
/// the workspace's `target/` may be missing or be a build of other
/// features (`cargo build --workspace` gives lingo-c the crate's default
/// ones, MuJoCo and all); a separate directory is also outside the lock
/// the running `cargo test` holds.
fn static_lib() -> &'static Path {
    static LIB: OnceLock<PathBuf> = OnceLock::new();
    LIB.get_or_init(|| {
        let target = Path::new(env!("CARGO_TARGET_TMPDIR")).join("lingo-c");
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let done = Command::new(cargo)
            .args(["build", "--quiet", "-p", "lingo-c", "--lib", "--target-dir"])
            .arg(&target)
            .current_dir(repo())
            .output()
            .expect("running cargo build -p lingo-c");
        assert!(done.status.success(), "{}", text(&done));
        target.join("debug/liblingo_c.a")
    })
}

/// Compile C sources into an executable in the test's scratch directory.
fn cc(name: &str, sources: &[PathBuf], extra: &[String]) -> PathBuf {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let mut cmd = Command::new(std::env::var("CC").unwrap_or_else(|_| "cc".into()));
    cmd.args([
        "-std=c11",
        "-O1",
        "-Wall",
        "-Wextra",
        "-Werror",
        "-pedantic",
    ])
    .arg("-I")
    .arg(repo().join("bindings/c/include"))
    .args(sources)
    .args(extra)
    .arg(static_lib())
    .args(["-lpthread", "-ldl", "-lm", "-o"])
    .arg(&out);
    let done = cmd.output().expect("running cc");
    assert!(
        done.status.success(),
        "cc failed:\n{}",
        String::from_utf8_lossy(&done.stderr)
    );
    out
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

#[test]
fn every_misuse_is_a_status_with_a_message() {
    let exe = cc(
        "error_paths",
        &[repo().join("bindings/c/tests/c/error_paths.c")],
        &[],
    );
    let run = Command::new(exe).output().unwrap();
    let out = text(&run);
    assert!(run.status.success(), "{out}");
    assert!(!out.contains("FAILED"), "{out}");
    // Every CHECK ran (none skipped by an early exit).
    let source = std::fs::read_to_string(repo().join("bindings/c/tests/c/error_paths.c")).unwrap();
    let checks = source.matches("  CHECK(").count();
    let passed = out.lines().filter(|l| l.starts_with("ok: ")).count();
    assert_eq!(passed, checks, "{out}");
}

/// MuJoCo's headers and library, from the wheel `third_party/mujoco/fetch.py`
/// downloads (the one lingo's own build uses).
fn mujoco() -> PathBuf {
    let dir = repo().join("third_party/mujoco");
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
    let done = Command::new(python)
        .arg(dir.join("fetch.py"))
        .output()
        .expect("running third_party/mujoco/fetch.py");
    assert!(done.status.success(), "{}", text(&done));
    dir
}

/// Build the example (as `name`, so tests running at once do not write
/// one file) and run it on `controller`.
fn cartpole(name: &str, controller: &Path) -> Output {
    let mj = mujoco();
    let lib = mj.join("lib");
    let exe = cc(
        name,
        &[repo().join("examples/c/cartpole.c")],
        &[
            format!("-I{}", mj.join("include").display()),
            format!("-L{}", lib.display()),
            "-lmujoco".into(),
            format!("-Wl,-rpath,{}", lib.display()),
        ],
    );
    let example = repo().join("examples/c");
    Command::new(exe)
        .current_dir(&example)
        .args(["cartpole.xml", "cartpole.toml"])
        .arg(controller)
        .output()
        .unwrap()
}

#[test]
fn a_lingo_controller_balances_a_mujoco_cart_pole_from_c() {
    let run = cartpole("cartpole", &repo().join("examples/c/balance.rhai"));
    let out = text(&run);
    assert!(run.status.success(), "{out}");
    assert!(out.starts_with("success: after 10.0 s"), "{out}");
}

#[test]
fn the_c_example_reports_a_controller_that_fails_and_one_that_does_not_check() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let idle = dir.join("idle.rhai");
    std::fs::write(&idle, "fn controller(pole_angle) { 0.0 }\n").unwrap();
    let run = cartpole("cartpole_idle", &idle);
    assert_eq!(run.status.code(), Some(1), "{}", text(&run));
    assert!(text(&run).starts_with("failure:"), "{}", text(&run));

    let bad = dir.join("bad.rhai");
    std::fs::write(&bad, "fn controller(pole_angle) { pole_angle * None }\n").unwrap();
    let run = cartpole("cartpole_bad", &bad);
    assert_eq!(run.status.code(), Some(2), "{}", text(&run));
    assert!(text(&run).contains("LINGO_ERROR_CHECK"), "{}", text(&run));
    assert!(text(&run).contains("error[E0112]"), "{}", text(&run));
}
