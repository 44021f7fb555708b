//! The `lingo` command as a user runs it: exit codes, output, files.

use std::path::PathBuf;
use std::process::Command;

use super::support::{lingo, repo, scratch};

fn corpus(path: &str) -> String {
    repo(&format!("tests/corpus/{path}"))
}

#[test]
fn check_exit_codes() {
    let ok = lingo(&[
        "check",
        &corpus("valid/panda-reach/one_liner.md"),
        "--schema",
        "panda-reach",
    ]);
    assert_eq!(
        ok.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&ok.stdout)
    );
    let stdout = String::from_utf8_lossy(&ok.stdout);
    assert!(
        stdout.contains("valid controller") && stdout.contains("operation bound"),
        "{stdout}"
    );

    let bad = lingo(&[
        "check",
        &corpus("invalid/manipulator-reward/E0204-unknown-object.md"),
        "--schema",
        "manipulator-reward",
    ]);
    assert_eq!(bad.status.code(), Some(1));
    // Diagnostics on stderr, the verdict on stdout.
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(
        stderr.contains("error[E0204]") && stderr.contains("did you mean `\"apple\"`?"),
        "{stderr}"
    );
    assert!(String::from_utf8_lossy(&bad.stdout).starts_with("error: "));

    for usage in [
        vec!["check", "no-such-file.md", "--schema", "panda-reach"],
        vec![
            "check",
            &corpus("valid/panda-reach/one_liner.md"),
            "--schema",
            "no-such-schema",
        ],
        vec!["check"],
        vec!["frobnicate"],
    ] {
        assert_eq!(lingo(&usage).status.code(), Some(2), "{usage:?}");
    }
}

#[test]
fn check_json_for_repair_loops() {
    let out = lingo(&[
        "check",
        &corpus("invalid/quadruped-reward/E0112-none-for-unset.md"),
        "-s",
        "quadruped-reward",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["ok"], false);
    let first = &v["diagnostics"][0];
    assert_eq!(first["code"], "E0112");
    assert!(
        first["line"].as_u64().unwrap() > 1,
        "lines are answer lines"
    );
    assert_eq!(first["fixes"][0]["applicability"], "machine-applicable");
}

#[test]
fn fix_prints_and_writes() {
    let answer = "Here you go:\n\n```python\nreset_reward()\nset_l2_distance_reward('palm', 'apple')\nexecute_plan(True and 2)\n```\n";
    let path = scratch("fix.md", answer);
    let printed = lingo(&["fix", path.to_str().unwrap(), "-s", "manipulator-reward"]);
    // `True and 2` becomes `true && 2`, which still needs a person: exit 1.
    assert_eq!(printed.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&printed.stdout)
        .contains("set_l2_distance_reward(\"palm\", \"apple\");"));

    let fixable = scratch("fixable.md", "Sure:\n```\nreset_reward()\nset_obj_z_position_reward('apple', 0.5)\nexecute_plan(2)\n```\nDone.\n");
    let written = lingo(&[
        "fix",
        fixable.to_str().unwrap(),
        "-s",
        "manipulator-reward",
        "--write",
    ]);
    assert_eq!(
        written.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&written.stderr)
    );
    let text = std::fs::read_to_string(&fixable).unwrap();
    assert!(
        text.starts_with("Sure:\n```\n") && text.ends_with("```\nDone.\n"),
        "prose kept: {text}"
    );
    assert_eq!(
        lingo(&[
            "check",
            fixable.to_str().unwrap(),
            "-s",
            "manipulator-reward"
        ])
        .status
        .code(),
        Some(0)
    );
}

#[test]
fn schema_listing_and_toml_round_trip() {
    let list = lingo(&["schema", "--list"]);
    assert_eq!(list.status.code(), Some(0));
    let text = String::from_utf8_lossy(&list.stdout);
    for name in lingo::envs::schema_names() {
        assert!(text.contains(name), "{name} listed");
    }
    let toml = lingo(&["schema", "quadruped-reward", "--format", "toml"]);
    let path = scratch("quadruped.toml", &String::from_utf8_lossy(&toml.stdout));
    let ok = lingo(&[
        "check",
        &corpus("valid/quadruped-reward/sit_down.md"),
        "--schema",
        path.to_str().unwrap(),
    ]);
    assert_eq!(
        ok.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&ok.stdout)
    );
    let md = lingo(&["schema", "manipulator-reward", "--format", "md"]);
    assert!(String::from_utf8_lossy(&md.stdout)
        .contains("### `set_joint_fraction_reward(name_joint: joint, fraction: float)`"));
}

#[test]
fn demo_runs_offline() {
    let out = lingo(&["demo"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("agrees with Rhai") && !text.contains("DIFFERS"),
        "{text}"
    );
    for task in lingo::envs::rlbench::TASKS {
        let line = format!("{0}.rhai on {0} ", task.name());
        assert!(text.contains(&line), "{line}: {text}");
    }
}

#[test]
fn mpc_writes_its_results_and_a_contact_sheet_or_says_why_not() {
    let reward = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("examples/rewards/quadruped_face_sunset.rhai")
        .display()
        .to_string();
    let planner = scratch("quick-planner.toml", "samples = 8\n");
    let out = std::env::temp_dir().join(format!("lingo-cli-mpc-{}", std::process::id()));
    let out_s = out.display().to_string();
    let run = |video: &str, path: &str| {
        Command::new(env!("CARGO_BIN_EXE_lingo"))
            .args(["mpc", "--robot", "quadruped", "--reward", &reward])
            .args(["--seconds", "0.1", "--planner", planner.to_str().unwrap()])
            .args(["--out", &out_s, "--video", video, "--frames", "2"])
            .env("PATH", path)
            .output()
            .expect("runs")
    };
    let sheet = out.join("sheet.png");
    let ok = run(
        sheet.to_str().unwrap(),
        &std::env::var("PATH").unwrap_or_default(),
    );
    assert_eq!(
        ok.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    assert!(String::from_utf8_lossy(&ok.stderr).contains("2 frames"));
    let png = std::fs::read(&sheet).unwrap();
    assert_eq!(&png[1..4], b"PNG");

    // No ffmpeg on PATH: the run's own files are still written, and the
    // error says what is missing.
    std::fs::remove_dir_all(&out).unwrap();
    let no_ffmpeg = run(out.join("run.mp4").to_str().unwrap(), "/nonexistent");
    assert_eq!(no_ffmpeg.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&no_ffmpeg.stderr);
    assert!(stderr.contains("needs ffmpeg on PATH"), "{stderr}");
    assert!(out.join("trajectory.csv").is_file());
    std::fs::remove_dir_all(&out).unwrap();

    // A format it cannot write is refused before any planning.
    let gif = run(out.join("run.gif").to_str().unwrap(), "/nonexistent");
    assert_eq!(gif.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&gif.stderr).contains("give a .png"));
    assert!(!out.join("trajectory.csv").exists());
}

/// Hostile command lines end in a clear error at once: no endless read, no
/// wrapped seed range, no simulated time that is not a positive number.
#[test]
fn hostile_command_lines_are_refused() {
    let zero = lingo(&["check", "/dev/zero", "--schema", "panda-reach"]);
    assert_ne!(zero.status.code(), Some(0));
    assert!(
        String::from_utf8_lossy(&zero.stderr).contains("larger than"),
        "{}",
        String::from_utf8_lossy(&zero.stderr)
    );
    let schema = lingo(&[
        "check",
        &corpus("valid/panda-reach/one_liner.md"),
        "--schema",
        "/dev/zero",
    ]);
    assert!(
        String::from_utf8_lossy(&schema.stderr).contains("larger than"),
        "{}",
        String::from_utf8_lossy(&schema.stderr)
    );

    let seed = lingo(&[
        "run",
        &corpus("valid/panda-reach/one_liner.md"),
        "--env",
        "PandaReach",
        "--seed",
        "18446744073709551615",
    ]);
    assert_ne!(seed.status.code(), Some(0));
    assert!(
        String::from_utf8_lossy(&seed.stderr).contains("largest seed"),
        "{}",
        String::from_utf8_lossy(&seed.stderr)
    );

    for bad in ["inf", "1e308", "nan", "0", "-1"] {
        let out = lingo(&[
            "mpc",
            "--robot",
            "quadruped",
            "--reward",
            "examples/rewards/quadruped_sit_down.rhai",
            &format!("--seconds={bad}"),
        ]);
        assert_eq!(out.status.code(), Some(2), "--seconds {bad}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains("seconds"),
            "{bad}"
        );
    }
}

/// `fix --write` never saves a program that checks worse than it was.
#[test]
fn fix_write_never_makes_a_program_worse() {
    let src = "fn  controller(gripper_position) {\nlet d = object_position - gripper_position;\n[abs(d.x), 0.0, 0.0, 0.0]\n}\n";
    let path = scratch("two_spaces.rhai", src);
    let out = lingo(&[
        "fix",
        path.to_str().unwrap(),
        "--schema",
        "panda-pick-and-place",
        "--write",
    ]);
    let fixed = std::fs::read_to_string(&path).unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}\n{fixed}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        fixed.contains("controller(gripper_position, object_position)"),
        "{fixed}"
    );
    assert!(fixed.contains("[abs(d.x), 0.0, 0.0, 0.0]"), "{fixed}");
}

#[test]
fn explain_prints_a_code_and_check_points_to_it() {
    let out = lingo(&["explain", "e0204"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.starts_with("E0204: unknown entity name"), "{text}");
    assert!(text.contains("Wrong:") && text.contains("Right:"), "{text}");
    let list = lingo(&["explain", "--list"]);
    assert!(String::from_utf8_lossy(&list.stdout).lines().count() >= 50);
    let unknown = lingo(&["explain", "E9999"]);
    assert_eq!(unknown.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("lingo explain --list"));
    let bad = scratch(
        "explain-footer.rhai",
        "reset_reward();\nset_l2_distance_reward(\"palm\", \"aple\");\nexecute_plan(2);\n",
    );
    let out = lingo(&[
        "check",
        bad.to_str().unwrap(),
        "--schema",
        "manipulator-reward",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stderr);
    assert!(
        text.contains("For more information about this error, try `lingo explain E0204`."),
        "{text}"
    );
}

#[test]
fn fix_reports_what_is_left_at_the_answers_own_lines_and_never_renames_across_schemas() {
    let answer = scratch(
        "left.md",
        "Here is the controller:\n\n```python\nfn controller(gripper_position, target_position) {\n    \
         # head to the target\n    let d = target_position - gripper_position\n    \
         d * undefined_gain\n}\n```\n",
    );
    let out = lingo(&["fix", answer.to_str().unwrap(), "--schema", "panda-reach"]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    let at = format!("{}:7:9", answer.display());
    assert!(stderr.contains(&at), "{stderr}");
    assert!(!stderr.contains("<fixed>"), "{stderr}");

    let reward = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("examples/rewards/manipulator_lift_apple.rhai");
    let copy = scratch(
        "lift_apple.rhai",
        &std::fs::read_to_string(&reward).unwrap(),
    );
    let out = lingo(&[
        "fix",
        copy.to_str().unwrap(),
        "--schema",
        "quadruped-reward",
        "--write",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        std::fs::read_to_string(&copy).unwrap(),
        std::fs::read_to_string(&reward).unwrap()
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("error[E0243]") && stderr.contains("try `--schema manipulator-reward`"),
        "{stderr}"
    );
}

/// `mpc --baseline` runs a Code-as-Policies program and judges it; a
/// reward program given as one is refused with the checker's diagnostics.
#[test]
fn mpc_runs_a_baseline_program_and_refuses_a_reward_as_one() {
    let out_dir = std::env::temp_dir().join(format!("lingo-mpc-baseline-{}", std::process::id()));
    let out = lingo(&[
        "mpc",
        "--task",
        "touch-apple",
        "--baseline",
        "examples/baselines/manipulator_touch_apple.rhai",
        "--format",
        "json",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["task"]["success"], true);
    assert_eq!(v["simulated_s"].as_f64().map(|s| s.round()), Some(3.0));
    assert!(out_dir.join("trajectory.csv").is_file());

    let reward = lingo(&[
        "mpc",
        "--task",
        "touch-apple",
        "--baseline",
        "examples/rewards/manipulator_touch_apple.rhai",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(reward.status.code(), Some(1));
    let err = String::from_utf8_lossy(&reward.stderr);
    assert!(
        err.contains("does not check against manipulator-baseline"),
        "{err}"
    );
    // --baseline needs the task that judges it.
    let untasked = lingo(&[
        "mpc",
        "--robot",
        "manipulator",
        "--baseline",
        "examples/baselines/manipulator_touch_apple.rhai",
    ]);
    assert_eq!(untasked.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&out_dir);
}

/// Under the paper's reward layer the quadruped plans with that layer's
/// settings (`PROFILE_OVERLAYS`), and `mpc` says so; lingo's layer plans
/// with the robot's defaults.
#[test]
fn mpc_plans_with_the_reward_layers_planner_settings() {
    let out_dir = std::env::temp_dir().join(format!("lingo-mpc-profile-{}", std::process::id()));
    let run = |profile: &str| {
        lingo(&[
            "mpc",
            "--task",
            "face-sunrise",
            "--profile",
            profile,
            "--seconds",
            "0.1",
            "--format",
            "json",
            "--out",
            out_dir.to_str().unwrap(),
        ])
    };
    let iterations = |out: &std::process::Output| {
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        v["iterations_per_simulated_s"].as_f64().unwrap()
    };
    let paper = run("l2r");
    let err = String::from_utf8_lossy(&paper.stderr);
    assert!(
        err.contains("planner: the l2r layer's settings (noise = 0.02, control_interval = 0.005)"),
        "{err}"
    );
    let ours = run("lingo");
    assert!(!String::from_utf8_lossy(&ours.stderr).contains("layer's settings"));
    // A plan every 5 ms against every 20 ms.
    assert!(
        iterations(&paper) > 3.0 * iterations(&ours),
        "{} vs {}",
        iterations(&paper),
        iterations(&ours)
    );
    let _ = std::fs::remove_dir_all(&out_dir);
}

#[test]
fn run_lists_its_envs_and_runs_an_rlbench_task() {
    let list = lingo(&["run", "--list-envs"]);
    assert_eq!(list.status.code(), Some(0));
    let text = String::from_utf8_lossy(&list.stdout);
    for task in lingo::envs::rlbench::TASKS {
        assert!(text.contains(task.name()), "{text}");
        assert!(text.contains(task.success_condition()), "{text}");
    }
    assert!(text.contains("PandaPickAndPlace"), "{text}");

    let run = lingo(&[
        "run",
        &repo("examples/controllers/push_button.rhai"),
        "--env",
        "push_button",
        "--episodes",
        "3",
        "--format",
        "json",
    ]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert_eq!(run.status.code(), Some(0), "{stdout}");
    let summary: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(summary["env"], "push_button");
    assert_eq!(summary["success_rate"], 1.0);

    // A controller written for another task does not check against this
    // task's schema; a panda_gym-only option is refused by name.
    let wrong = lingo(&[
        "run",
        &repo("examples/controllers/push_button.rhai"),
        "--env",
        "open-drawer",
        "--episodes",
        "1",
    ]);
    assert_eq!(wrong.status.code(), Some(1));
    let traced = lingo(&[
        "run",
        &repo("examples/controllers/push_button.rhai"),
        "--env",
        "push_button",
        "--trace",
        "x.csv",
    ]);
    assert_eq!(traced.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&traced.stderr).contains("panda_gym tasks"));
    let unknown = lingo(&[
        "run",
        &repo("examples/controllers/push_button.rhai"),
        "--env",
        "PandaFly",
    ]);
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("--list-envs"));
}
