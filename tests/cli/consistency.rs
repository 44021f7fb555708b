//! What every subcommand does alike: exit statuses from one table, results
//! on stdout and everything else on stderr, `--format json`, `-` for
//! standard input, `--quiet`, `--color` and `NO_COLOR`; and the files
//! people open afterwards (traces with named columns, snapshots).

use std::path::PathBuf;
use std::process::{Command, Stdio};

use super::support::{lingo, lingo_stdin, repo, scratch, text};

const INVALID_REACH: &str = "fn controller(gripper_position, target_position) {\n    target_position - gripper_positon\n}\n";

#[test]
fn a_rejected_program_is_status_1_in_every_subcommand() {
    let bad = scratch("bad_reach.rhai", INVALID_REACH);
    let bad = bad.to_str().unwrap();
    let check = lingo(&["check", bad, "--schema", "panda-reach"]);
    let run = lingo(&["run", bad, "--env", "PandaReach", "--episodes", "1"]);
    let reward = scratch(
        "bad_reward.rhai",
        "reset_reward();\nset_torso_targets(0.3);\n",
    );
    let mpc = lingo(&[
        "mpc",
        "--robot",
        "quadruped",
        "--reward",
        reward.to_str().unwrap(),
    ]);
    for (name, out) in [("check", &check), ("run", &run), ("mpc", &mpc)] {
        assert_eq!(out.status.code(), Some(1), "{name}: {}", text(&out.stderr));
        // The diagnostics are on stderr, never mixed into the result.
        assert!(
            text(&out.stderr).contains("error["),
            "{name}: {}",
            text(&out.stderr)
        );
        assert!(
            !text(&out.stdout).contains("error["),
            "{name}: {}",
            text(&out.stdout)
        );
    }
    // Usage is 2 everywhere.
    let usage = lingo(&["run", bad, "--env", "PandaFly"]);
    assert_eq!(usage.status.code(), Some(2));
}

#[test]
fn run_reports_episodes_ended_by_errors_and_exits_1() {
    let nan = scratch(
        "nan_reach.rhai",
        "fn controller(gripper_position, target_position) {\n    (target_position - gripper_position) / 0.0\n}\n",
    );
    let out = lingo(&[
        "run",
        nan.to_str().unwrap(),
        "--env",
        "PandaReach",
        "--episodes",
        "2",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    assert_eq!(v["errors"].as_array().unwrap().len(), 2, "{v}");
    assert_eq!(v["errors"][1]["seed"], 1);
    assert!(text(&out.stderr).contains("episode 0 (seed 0)"));
}

#[test]
fn a_program_can_come_from_standard_input() {
    let reach = std::fs::read_to_string(repo("examples/controllers/reach.rhai")).unwrap();
    let check = lingo_stdin(&["check", "-", "--schema", "panda-reach"], &reach);
    assert_eq!(check.status.code(), Some(0), "{}", text(&check.stderr));
    assert!(text(&check.stdout).contains("ok: <stdin> is a valid controller"));
    let run = lingo_stdin(
        &[
            "run",
            "-",
            "--env",
            "PandaReach",
            "--episodes",
            "3",
            "--format",
            "json",
        ],
        &reach,
    );
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let v: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(v["controller"], "<stdin>");
    assert!(v["success_rate"].as_f64().unwrap() > 0.5);
    let unfixable =
        "fn controller(gripper_position, target_position) {\n    target_position * undefined_gain\n}\n";
    let bad = lingo_stdin(&["fix", "-", "--schema", "panda-reach"], unfixable);
    assert_eq!(bad.status.code(), Some(1));
    assert!(
        text(&bad.stderr).contains("<stdin>:2:"),
        "{}",
        text(&bad.stderr)
    );
    let write = lingo_stdin(
        &["fix", "-", "--schema", "panda-reach", "--write"],
        INVALID_REACH,
    );
    assert_eq!(write.status.code(), Some(2));
}

#[test]
fn quiet_keeps_only_results_and_color_follows_the_flag_and_no_color() {
    let answer = scratch("habits.rhai", "fn controller(gripper_position, target_position) {\n    let d = target_position - gripper_position\n    d\n}\n");
    let answer = answer.to_str().unwrap();
    let loud = lingo(&["fix", answer, "--schema", "panda-reach"]);
    assert!(
        text(&loud.stderr).contains("applied 1 fix"),
        "{}",
        text(&loud.stderr)
    );
    let quiet = lingo(&["fix", answer, "--schema", "panda-reach", "--quiet"]);
    assert_eq!(text(&quiet.stderr), "");
    assert_eq!(quiet.stdout, loud.stdout);

    let bad = scratch("bad_for_colour.rhai", INVALID_REACH);
    let bad = bad.to_str().unwrap();
    let always = lingo(&["check", bad, "--schema", "panda-reach", "--color", "always"]);
    assert!(
        text(&always.stderr).contains("\u{1b}["),
        "colour was asked for"
    );
    let never = lingo(&["--color", "never", "check", bad, "--schema", "panda-reach"]);
    assert!(!text(&never.stderr).contains("\u{1b}["));
    // `auto` off a terminal, and NO_COLOR, give none.
    let auto = Command::new(env!("CARGO_BIN_EXE_lingo"))
        .args(["check", bad, "--schema", "panda-reach"])
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    assert!(!text(&auto.stderr).contains("\u{1b}["));
    // Progress bars are not drawn into a pipe.
    let run = lingo(&[
        "run",
        &repo("examples/controllers/reach.rhai"),
        "--env",
        "PandaReach",
        "--episodes",
        "5",
    ]);
    assert!(!text(&run.stderr).contains('\r'), "{:?}", text(&run.stderr));
}

#[test]
fn a_trace_names_every_column_and_a_plot_is_written() {
    let trace = std::env::temp_dir().join(format!("lingo-trace-{}.csv", std::process::id()));
    let plot = trace.with_extension("png");
    let out = lingo(&[
        "run",
        &repo("examples/controllers/pick_and_place.rhai"),
        "--env",
        "PandaPickAndPlace",
        "--episodes",
        "2",
        "--trace",
        trace.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let csv = std::fs::read_to_string(&trace).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        &header[..5],
        ["episode", "seed", "step", "reward", "success"]
    );
    for name in [
        "gripper_position_x",
        "gripper_finger_distance",
        "object_orientation_z",
        "target_position_z",
        "output_dx",
        "output_dfinger",
    ] {
        assert!(header.contains(&name), "{name} missing from {header:?}");
    }
    for row in lines {
        assert_eq!(row.split(',').count(), header.len(), "{row}");
    }
    assert_eq!(&std::fs::read(&plot).unwrap()[1..4], b"PNG");
    std::fs::remove_file(&trace).ok();
    std::fs::remove_file(&plot).ok();
}

#[test]
fn check_of_a_directory_prints_each_answers_snapshot_in_name_order() {
    let dir = repo("examples/recorded_answers");
    let out = lingo(&[
        "check",
        &dir,
        "--schema",
        "panda-reach",
        "--format",
        "snapshot",
    ]);
    // One of the recorded answers does not check.
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let mut names: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    names.sort();
    let schema = lingo::envs::schema("panda-reach").unwrap();
    let expected: Vec<String> = names
        .iter()
        .map(|p| {
            let answer = std::fs::read_to_string(p).unwrap();
            lingo::runtime::snapshot(&p.display().to_string(), &answer, &schema)
        })
        .collect();
    assert_eq!(text(&out.stdout), expected.join("\n"));
    // The same run twice is the same text.
    let again = lingo(&[
        "check",
        &dir,
        "--schema",
        "panda-reach",
        "--format",
        "snapshot",
    ]);
    assert_eq!(again.stdout, out.stdout);
}

#[test]
fn mpc_takes_a_task_alone_and_names_a_misspelt_one() {
    let unknown = lingo(&["mpc", "--task", "sit-dwon"]);
    assert_eq!(unknown.status.code(), Some(2));
    assert!(
        text(&unknown.stderr).contains("did you mean `sit-down`?"),
        "{}",
        text(&unknown.stderr)
    );
    let wrong_robot = lingo(&["mpc", "--task", "sit-down", "--robot", "manipulator"]);
    assert_eq!(wrong_robot.status.code(), Some(2));
    let planner = scratch("tiny-planner.toml", "samples = 4\n");
    let out_dir = std::env::temp_dir().join(format!("lingo-mpc-task-{}", std::process::id()));
    let out = lingo(&[
        "mpc",
        "--task",
        "sit-down",
        "--seconds",
        "0.1",
        "--planner",
        planner.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
        "--format",
        "json",
    ]);
    // A tenth of a second cannot sit the robot down: the check fails, and
    // says what it measured against what it needs.
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["robot"], "quadruped");
    assert_eq!(v["programs"][0], "examples/rewards/quadruped_sit_down.rhai");
    assert_eq!(v["task"]["success"], false);
    assert!(
        v["task"]["measured"].as_str().unwrap().contains("needs"),
        "{v}"
    );
    assert!(out_dir.join("trajectory.csv").is_file());
    std::fs::remove_dir_all(&out_dir).ok();
}

#[test]
fn block_chooses_one_of_two_complete_programs() {
    let two = repo("tests/corpus/invalid/panda-pick-and-place/E0002-two-versions.md");
    let refused = lingo(&["check", &two, "--schema", "panda-pick-and-place"]);
    assert_eq!(refused.status.code(), Some(1));
    assert!(text(&refused.stderr).contains("--block N"));
    let second = lingo(&[
        "check",
        &two,
        "--schema",
        "panda-pick-and-place",
        "--block",
        "2",
    ]);
    assert_eq!(second.status.code(), Some(0), "{}", text(&second.stderr));
    let run = lingo(&[
        "run",
        &two,
        "--env",
        "PandaPickAndPlace",
        "--episodes",
        "1",
        "--block",
        "1",
    ]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let none = lingo(&[
        "check",
        &two,
        "--schema",
        "panda-pick-and-place",
        "--block",
        "3",
    ]);
    assert_eq!(none.status.code(), Some(1));
    assert!(text(&none.stderr).contains("has 2 fenced blocks"));
}

#[test]
fn verbose_adds_each_episode_and_ctrl_c_in_mpc_writes_what_was_simulated() {
    let run = lingo(&[
        "run",
        &repo("examples/controllers/reach.rhai"),
        "--env",
        "PandaReach",
        "--episodes",
        "3",
        "--verbose",
    ]);
    assert!(
        text(&run.stderr).contains("episode 2 (seed 2): success"),
        "{}",
        text(&run.stderr)
    );

    let out_dir = std::env::temp_dir().join(format!("lingo-mpc-interrupt-{}", std::process::id()));
    let child = Command::new(env!("CARGO_BIN_EXE_lingo"))
        .args(["mpc", "--robot", "quadruped", "--reward"])
        .arg(repo("examples/rewards/quadruped_sit_down.rhai"))
        .args(["--seconds", "600", "--out", out_dir.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Planning is under way once the run has had a few seconds.
    std::thread::sleep(std::time::Duration::from_secs(4));
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("interrupted at"),
        "{}",
        text(&out.stderr)
    );
    let csv = std::fs::read_to_string(out_dir.join("trajectory.csv")).unwrap();
    assert!(csv.lines().count() > 2, "{csv}");
    std::fs::remove_dir_all(&out_dir).ok();
}

#[test]
fn a_plot_crosses_out_episodes_that_ended_in_an_error_and_train_help_names_its_files() {
    let nan = scratch(
        "nan_for_plot.rhai",
        "fn controller(gripper_position, target_position) {\n    (target_position - gripper_position) / 0.0\n}\n",
    );
    // Pure red (255, 0, 0) is the error cross's colour and no episode's.
    let red_pixels = |controller: &str, name: &str| -> usize {
        let png = std::env::temp_dir().join(format!("lingo-{name}-{}.png", std::process::id()));
        let _ = lingo(&[
            "run",
            controller,
            "--env",
            "PandaReach",
            "--episodes",
            "2",
            "--plot",
            png.to_str().unwrap(),
        ]);
        let image = image::open(&png).unwrap().to_rgb8();
        std::fs::remove_file(&png).ok();
        image.pixels().filter(|p| p.0 == [255, 0, 0]).count()
    };
    let failed = red_pixels(nan.to_str().unwrap(), "failed");
    let solved = red_pixels(&repo("examples/controllers/reach.rhai"), "solved");
    assert!(failed > 20, "{failed} cross pixels");
    assert_eq!(solved, 0);

    let help = lingo(&["train", "--help"]);
    let help = text(&help.stdout);
    for file in [
        "checkpoint.ckpt",
        "metrics.csv",
        "curve.png",
        "run.toml",
        "controller.rhai",
    ] {
        assert!(help.contains(file), "train --help does not name {file}");
    }
}
