//! The hand-written controllers on their rapier tasks, and `lingo run`.
//! Success rates over a few seeded episodes, with a margin below what
//! `lingo run` measures over 100 (BENCHMARKS.md).

use std::process::Command;

use lingo::envs::panda::binding::run_episode;
use lingo::envs::panda::env::{ControlMode, PandaEnv, RewardType};
use lingo::envs::panda::task::Task;
use lingo::runtime::Controller;

fn success_rate(task: Task, file: &str, episodes: u64) -> f64 {
    let src = std::fs::read_to_string(format!(
        "{}/examples/controllers/{file}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let schema = lingo::envs::schema(task.schema_name()).unwrap();
    let mut c = Controller::compile(&src, &schema).unwrap();
    let mut env = PandaEnv::new(task, RewardType::Sparse, ControlMode::EndEffector);
    let solved = (0..episodes)
        .filter(|&seed| {
            run_episode(&mut c, &mut env, seed, |_, _| {})
                .unwrap()
                .success
        })
        .count();
    solved as f64 / episodes as f64
}

#[test]
fn hand_written_controllers_solve_their_tasks() {
    for (task, file, at_least) in [
        (Task::Reach, "reach.rhai", 0.95),
        (Task::PickAndPlace, "pick_and_place.rhai", 0.9),
        (Task::Push, "push.rhai", 0.9),
        (Task::Stack, "stack.rhai", 0.8),
        (Task::Slide, "slide.rhai", 0.6),
    ] {
        let rate = success_rate(task, file, 20);
        eprintln!("{file}: {rate:.2}");
        assert!(rate >= at_least, "{file} on {task:?}: {rate} < {at_least}");
    }
}

#[test]
fn lingo_run_reports_rates_traces_and_controller_errors() {
    let dir = std::env::temp_dir().join(format!("lingo-run-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let trace = dir.join("trace.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_lingo"))
        .args([
            "run",
            "examples/controllers/reach.rhai",
            "--env",
            "PandaReach",
            "--episodes",
            "3",
            "--seed",
            "0",
            "--trace",
        ])
        .arg(&trace)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("success rate 1.000 over 3 episodes"),
        "{stdout}"
    );
    let png = dir.join("paths.png");
    let out2 = Command::new(env!("CARGO_BIN_EXE_lingo"))
        .args([
            "run",
            "examples/controllers/pick_and_place.rhai",
            "--env",
            "PandaPickAndPlace",
            "--episodes",
            "2",
            "--plot",
        ])
        .arg(&png)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        out2.status.success(),
        "{}",
        String::from_utf8_lossy(&out2.stderr)
    );
    assert!(String::from_utf8_lossy(&out2.stderr).contains("paths of 2 episode(s) drawn"));
    assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
    let csv = std::fs::read_to_string(&trace).unwrap();
    assert!(csv.lines().count() > 3);
    // Columns: episode, seed, step, ...
    assert!(csv.lines().nth(1).unwrap().starts_with("0,0,1,"));

    // A controller that produces NaN: each episode ends with the step and
    // the error, the run goes on, and its exit status says it failed.
    let bad = dir.join("nan.rhai");
    std::fs::write(&bad, "fn controller(gripper_position, target_position) {\n    let d = target_position - gripper_position;\n    d / (norm(d) - norm(d))\n}\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_lingo"))
        .args(["run"])
        .arg(&bad)
        .args(["--env", "PandaReach", "--episodes", "2"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("episode 0 (seed 0), step 0: controller error"),
        "{stderr}"
    );
    assert!(stderr.contains("episode 1 (seed 1), step 0"), "{stderr}");
    assert!(
        stdout.contains("2 episode(s) ended by an error"),
        "{stdout}"
    );

    // A program that does not check is refused with its diagnostics (status
    // 1, as `lingo check` gives it).
    std::fs::write(&bad, "fn controller(gripper_position) { None }\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_lingo"))
        .args(["run"])
        .arg(&bad)
        .args(["--env", "PandaReach"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("E0112"));
    let _ = std::fs::remove_dir_all(&dir);
}
