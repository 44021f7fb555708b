//! `lingo train`, `lingo eval` and `lingo experiment` as a user runs
//! them: files written, resume, refusal to overwrite, Ctrl-C.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use super::support::{lingo, repo, text};

fn example(name: &str) -> String {
    repo(&format!("examples/controllers/{name}"))
}

fn run_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lingo-train-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

const SMALL: &[&str] = &[
    "--hidden",
    "32,32",
    "--eval-every",
    "100",
    "--eval-episodes",
    "2",
    "--threads",
    "1",
];

fn metrics_rows(dir: &Path) -> Vec<String> {
    std::fs::read_to_string(dir.join("metrics.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(String::from)
        .collect()
}

/// The command exited 0; its stderr otherwise.
fn assert_succeeded(run: &Output) {
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
}

/// Every one of `settings` (TOML lines) is in the run's `run.toml`.
fn assert_run_settings(dir: &Path, settings: &[&str]) {
    let meta = std::fs::read_to_string(dir.join("run.toml")).unwrap();
    for setting in settings {
        assert!(meta.contains(setting), "{setting} not in run.toml:\n{meta}");
    }
}

#[test]
fn train_writes_the_run_resumes_it_and_eval_reads_it() {
    let dir = run_dir("resume");
    let out = dir.display().to_string();
    let controller = example("reach.rhai");
    let mut args = vec![
        "train",
        "--env",
        "PandaReach",
        "--algo",
        "rlingua",
        "--controller",
        &controller,
        "--steps",
        "150",
        "--out",
        &out,
    ];
    args.extend(SMALL);
    let first = lingo(&args);
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    for f in [
        "checkpoint.ckpt",
        "metrics.csv",
        "curve.png",
        "run.toml",
        "controller.rhai",
    ] {
        assert!(dir.join(f).exists(), "{f} missing");
    }
    let stdout = String::from_utf8_lossy(&first.stdout);
    assert!(stdout.contains("rlingua PandaReach seed 0"), "{stdout}");
    assert!(stdout.contains("controller:"), "{stdout}");
    let rows = metrics_rows(&dir);
    assert_eq!(
        rows.len(),
        3,
        "evaluations at 0, ~100 and the end: {rows:?}"
    );

    // The same command again refuses to overwrite the run.
    let again = lingo(&args);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--resume"));

    // --resume continues it (the controller comes from the run's copy).
    let resume = lingo(&[
        "train",
        "--env",
        "PandaReach",
        "--algo",
        "rlingua",
        "--steps",
        "250",
        "--out",
        &out,
        "--resume",
    ]);
    assert!(
        resume.status.success(),
        "{}",
        String::from_utf8_lossy(&resume.stderr)
    );
    let resumed = metrics_rows(&dir);
    assert_eq!(&resumed[..2], &rows[..2], "earlier evaluations are kept");
    // The run stops at the end of the episode that reaches step 250
    // (Reach episodes last at most 50 steps).
    let last_step: u64 = resumed
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((250..300).contains(&last_step), "{resumed:?}");

    let ckpt = dir.join("checkpoint.ckpt").display().to_string();
    let eval = lingo(&["eval", "--checkpoint", &ckpt, "--episodes", "3"]);
    assert!(
        eval.status.success(),
        "{}",
        String::from_utf8_lossy(&eval.stderr)
    );
    assert!(String::from_utf8_lossy(&eval.stdout).contains("over 3 episodes"));
}

#[test]
fn rlingua_without_a_controller_and_a_bad_controller_are_refused() {
    let dir = run_dir("refuse");
    let out = dir.display().to_string();
    let none = lingo(&[
        "train",
        "--env",
        "PandaPush",
        "--algo",
        "rlingua",
        "--out",
        &out,
    ]);
    assert_eq!(none.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&none.stderr).contains("--controller"));
    let bad = dir.join("bad.rhai");
    std::fs::write(
        &bad,
        "fn controller(gripper_position) { gripper_position + speed }",
    )
    .unwrap();
    let bad = bad.display().to_string();
    let wrong = lingo(&[
        "train",
        "--env",
        "PandaPush",
        "--algo",
        "rlingua",
        "--controller",
        &bad,
        "--out",
        &out,
    ]);
    // A rejected program is status 1 in every subcommand, as in `check`.
    assert_eq!(wrong.status.code(), Some(1));
    let err = String::from_utf8_lossy(&wrong.stderr);
    assert!(err.contains("does not check against panda-push"), "{err}");
    // rlingua-plus's switches are not the paper's, and settings that make
    // no run are refused before anything is written.
    let reach = example("reach.rhai");
    for (args, says) in [
        (
            vec!["--algo", "rlingua", "--clip-q", "true"],
            "rlingua-plus switches",
        ),
        (
            vec!["--algo", "td3", "--exploration-noise", "-0.1"],
            "exploration noise must be finite and ≥ 0",
        ),
    ] {
        let mut all = vec!["train", "--env", "PandaReach", "--controller", &reach];
        all.extend(args);
        all.extend(["--out", &out]);
        let refused = lingo(&all);
        assert_eq!(refused.status.code(), Some(2));
        let err = String::from_utf8_lossy(&refused.stderr);
        assert!(err.contains(says), "{err}");
    }
    assert!(!dir.join("checkpoint.ckpt").exists());
}

#[cfg(unix)]
#[test]
fn ctrl_c_saves_a_checkpoint_that_resumes() {
    let dir = run_dir("interrupt");
    let out = dir.display().to_string();
    let mut args = vec![
        "train",
        "--env",
        "PandaReach",
        "--steps",
        "100000",
        "--out",
        &out,
    ];
    args.extend(SMALL);
    let child = Command::new(env!("CARGO_BIN_EXE_lingo"))
        .args(&args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the second evaluation, so training is under way.
    let start = Instant::now();
    while !dir.join("metrics.csv").exists() || metrics_rows(&dir).len() < 2 {
        assert!(start.elapsed() < Duration::from_secs(120), "no progress");
        std::thread::sleep(Duration::from_millis(100));
    }
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let output = child.wait_with_output().unwrap();
    assert_eq!(output.status.code(), Some(130));
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(stdout.contains("interrupted at step"), "{stdout}");
    assert!(stdout.contains("--resume"), "{stdout}");
    let ckpt = dir.join("checkpoint.ckpt").display().to_string();
    let eval = lingo(&["eval", "--checkpoint", &ckpt, "--episodes", "1"]);
    assert!(
        eval.status.success(),
        "{}",
        String::from_utf8_lossy(&eval.stderr)
    );
}

#[test]
fn resume_needs_only_the_run_and_says_which_flags_it_ignores() {
    let dir = run_dir("resume-notes");
    let out = dir.display().to_string();
    let overlay = dir.with_extension("overlay.toml");
    std::fs::write(&overlay, "[td3]\nbatch_size = 32\n").unwrap();
    let mut args = vec![
        "train",
        "--env",
        "PandaReach",
        "--steps",
        "200",
        "--learning-rate",
        "0.0005",
        "--buffer-size",
        "5000",
        "--config",
        overlay.to_str().unwrap(),
        "--out",
        &out,
    ];
    args.extend(SMALL);
    let first = lingo(&args);
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    assert_run_settings(
        &dir,
        &[
            "batch_size = 32",
            "learning_rate = 0.0005",
            "buffer_size = 5000",
        ],
    );

    let resumed = lingo(&[
        "train",
        "--out",
        &out,
        "--resume",
        "--steps",
        "300",
        "--seed",
        "9",
        "--eval-every",
        "50",
    ]);
    let stderr = String::from_utf8_lossy(&resumed.stderr);
    assert!(resumed.status.success(), "{stderr}");
    assert!(
        stderr.contains("resuming the td3 run on PandaReach") && stderr.contains("at step 200"),
        "{stderr}"
    );
    assert!(stderr.contains("applying --steps"), "{stderr}");
    assert!(stderr.contains("ignoring --seed, --eval-every"), "{stderr}");
    let other = lingo(&["train", "--out", &out, "--resume", "--env", "PandaPush"]);
    assert_eq!(other.status.code(), Some(2));

    // eval: the run directory, a seed, JSON.
    let a = lingo(&[
        "eval",
        "--checkpoint",
        &out,
        "--episodes",
        "2",
        "--seed",
        "5",
        "--format",
        "json",
    ]);
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    let v: serde_json::Value = serde_json::from_slice(&a.stdout).expect("JSON");
    assert_eq!(
        (v["first_seed"].as_u64(), v["env_steps"].as_u64()),
        (Some(5), Some(300))
    );
    let missing = lingo(&["eval", "--checkpoint", "/nonexistent/run.ckpt"]);
    let err = String::from_utf8_lossy(&missing.stderr);
    assert_eq!(err.matches("No such file").count(), 1, "said once: {err}");
    let _ = std::fs::remove_file(&overlay);
}

#[test]
fn train_takes_an_exploration_shield_and_refuses_one_that_does_not_check() {
    let dir = run_dir("shield");
    std::fs::create_dir_all(&dir).unwrap();
    let shield = dir.join("never_open.rhai");
    std::fs::write(
        &shield,
        "// Keep the fingers from opening.\nfn shield(proposed_action) {\n    let a = proposed_action;\n    a[3] = min(a[3], 0.0);\n    a\n}\n",
    )
    .unwrap();
    let out = dir.join("run").display().to_string();
    let shield_arg = shield.display().to_string();
    let mut args = vec![
        "train",
        "--env",
        "PandaPickAndPlace",
        "--algo",
        "td3",
        "--steps",
        "120",
        "--shield",
        &shield_arg,
        "--out",
        &out,
    ];
    args.extend(SMALL);
    let run = lingo(&args);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let stdout = String::from_utf8_lossy(&run.stdout);
    let changed: u64 = stdout
        .split("shield: changed ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{stdout}"));
    assert!(changed > 10, "{stdout}");
    let run_dir = dir.join("run");
    assert!(run_dir.join("shield.rhai").is_file());
    let header = std::fs::read_to_string(run_dir.join("metrics.csv")).unwrap();
    assert!(header
        .lines()
        .next()
        .unwrap()
        .ends_with(",shield_interventions"));

    // A controller is not a shield: it does not take proposed_action or
    // define `shield`.
    let wrong = example("pick_and_place.rhai");
    let out2 = dir.join("run2").display().to_string();
    let bad = lingo(&[
        "train",
        "--env",
        "PandaPickAndPlace",
        "--algo",
        "td3",
        "--steps",
        "10",
        "--shield",
        &wrong,
        "--out",
        &out2,
    ]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&bad.stderr).contains("panda-pick-and-place-shield"),
        "{}",
        String::from_utf8_lossy(&bad.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_rlbench_task_trains_with_its_controller_and_a_shield_and_evaluates() {
    let dir = run_dir("rlbench");
    let out = dir.to_str().unwrap();
    let shield = dir.with_extension("shield.rhai");
    // Keep the gripper closed: a button is pressed with closed fingers.
    std::fs::write(
        &shield,
        "fn shield(proposed_action) {\n    let a = proposed_action;\n    a[6] = 0.0;\n    a\n}\n",
    )
    .unwrap();
    let mut args = vec![
        "train",
        "--env",
        "push_button",
        "--algo",
        "rlingua",
        "--controller",
    ];
    let controller = example("push_button.rhai");
    args.push(&controller);
    let shield_path = shield.to_str().unwrap().to_string();
    args.extend(["--shield", &shield_path, "--steps", "200", "--out", out]);
    args.extend(SMALL);
    let run = lingo(&args);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{stdout}\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(stdout.contains("rlingua push_button seed 0"), "{stdout}");
    assert!(stdout.contains("shield: changed"), "{stdout}");
    let meta = std::fs::read_to_string(dir.join("run.toml")).unwrap();
    assert!(
        meta.contains("env = \"push_button\"") && meta.contains("gamma = 0.96"),
        "{meta}"
    );
    assert!(!metrics_rows(&dir).is_empty());

    let eval = lingo(&[
        "eval",
        "--checkpoint",
        out,
        "--episodes",
        "2",
        "--format",
        "json",
    ]);
    assert_eq!(eval.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&eval.stdout).unwrap();
    assert_eq!(v["env"], "push_button");

    // panda_gym's dense reward is not RLBench's.
    let dense = lingo(&[
        "train",
        "--env",
        "open_drawer",
        "--dense",
        "--steps",
        "10",
        "--out",
        &format!("{out}-dense"),
    ]);
    assert_eq!(dense.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&dense.stderr).contains("sparse"));
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(format!("{out}-dense"));
    let _ = std::fs::remove_file(&shield);
}

#[test]
fn rlingua_plus_on_an_rlbench_task_is_a_residual_policy_on_its_controller() {
    let dir = run_dir("rlbench-plus");
    let out = dir.to_str().unwrap();
    let controller = example("push_button.rhai");
    let mut args = vec!["train", "--env", "push_button", "--algo", "rlingua-plus"];
    args.extend(["--controller", &controller, "--warm-start", "4"]);
    args.extend(["--warm-start-critic-updates", "20", "--dagger-rounds", "0"]);
    args.extend(["--steps", "150", "--out", out]);
    args.extend(SMALL);
    let run = lingo(&args);
    assert_succeeded(&run);
    assert_run_settings(
        &dir,
        &[
            "residual = true",
            "residual_scale = 0.1",
            "actor_from = 2000",
            "residual_anchor = true",
        ],
    );
    // The policy starts as the controller, which presses the button.
    let first = &metrics_rows(&dir)[0];
    assert_eq!(
        first.split(',').nth(1),
        Some("1"),
        "step,success,…: {first}"
    );
    // A residual policy needs its base to act.
    let eval = lingo(&["eval", "--checkpoint", out, "--episodes", "1"]);
    assert_eq!(eval.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&eval.stderr).contains("--controller"));
    let eval = lingo(&[
        "eval",
        "--checkpoint",
        out,
        "--controller",
        &controller,
        "--episodes",
        "2",
    ]);
    assert_succeeded(&eval);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_sample_efficiency_report_reads_runs_trained_one_at_a_time() {
    let dir = run_dir("report");
    let run = dir.join("td3-seed0");
    let mut args = vec!["train", "--env", "push_button", "--algo", "td3"];
    args.extend(["--steps", "200", "--out", run.to_str().unwrap()]);
    args.extend(SMALL);
    let trained = lingo(&args);
    assert_succeeded(&trained);
    let controller = example("push_button.rhai");
    let report = |seeds: &str| {
        let mut args = vec!["experiment", "sample-efficiency", "--env", "push_button"];
        args.extend(["--controller", &controller, "--algos", "td3"]);
        args.extend(["--seeds", seeds, "--steps", "200", "--report"]);
        args.extend(["--out", dir.to_str().unwrap()]);
        args.extend(SMALL);
        lingo(&args)
    };
    let done = report("1");
    assert_succeeded(&done);
    let table = std::fs::read_to_string(dir.join("table.md")).unwrap();
    let evaluations = metrics_rows(&run).len();
    assert!(table.contains("td3"), "{table}");
    assert!(evaluations >= 2, "one row per evaluation: {evaluations}");
    assert!(dir.join("sample_efficiency.png").is_file());
    // Nothing was trained: the run is as `lingo train` left it.
    assert_eq!(metrics_rows(&run).len(), evaluations);
    assert!(!dir.join("td3-seed1").exists());

    // A seed with no run is named, not trained.
    let missing = report("2");
    assert_eq!(missing.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&missing.stderr);
    assert!(
        stderr.contains("td3-seed1") && stderr.contains("metrics.csv"),
        "{stderr}"
    );
    assert!(!dir.join("td3-seed1").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
