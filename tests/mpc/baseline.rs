//! The Code-as-Policies baseline's executor: primitives run where the
//! program calls them, queries read the state the last motion left, and
//! the episode bounds every program.

use lingo::envs::mujoco::tasks;
use lingo::mpc::baseline::{self, run_baseline, BaselineRun, EPISODE_OVER};
use lingo::mpc::{MpcError, PlannerSettings};

fn run(task: &str, source: &str, seconds: f64) -> Result<BaselineRun, MpcError> {
    let task = tasks::task(task).expect("a task");
    let settings = PlannerSettings::for_robot(task.robot);
    run_baseline(task, source, seconds, &settings, 0)
}

fn last(run: &BaselineRun, metric: &str) -> f64 {
    *run.trajectory.metric(metric).unwrap().last().unwrap()
}

#[test]
fn a_query_after_a_motion_reads_the_state_the_motion_left() {
    // Down 0.1 m from wherever the first move left the palm: only an
    // executor that ran the first move before the query ends near 0.4 m.
    let r = run(
        "touch-apple",
        r#"
        end_effector_to([0.45, 0.1, 0.5]);
        let p = get_object_position("palm");
        end_effector_to([p.x, p.y, p.z - 0.1]);
        "#,
        3.0,
    )
    .unwrap();
    assert_eq!(r.stopped, None);
    assert!(
        (last(&r, "palm_z") - 0.4).abs() < 0.015,
        "{}",
        last(&r, "palm_z")
    );
    assert!((last(&r, "palm_y") - 0.1).abs() < 0.015);
}

#[test]
fn the_bundled_manipulator_baselines_touch_the_apple_and_open_the_drawer() {
    for name in ["touch-apple", "open-drawer"] {
        let task = tasks::task(name).unwrap();
        let (path, source) = baseline::bundled(name).unwrap();
        let seconds = baseline::episode_seconds(task).unwrap();
        let r = run(name, source, seconds).unwrap();
        let verdict = task.check(&r.trajectory).unwrap();
        assert!(verdict.success, "{path}: {}", verdict.measured);
        assert!((r.stats.simulated - seconds).abs() < 0.03);
    }
}

#[test]
fn the_quadruped_holds_joint_targets_in_the_prompts_convention() {
    // The prompt's "sitting on the floor" pose lowers the torso.
    let task = tasks::task("sit-down").unwrap();
    let (_, source) = baseline::bundled("sit-down").unwrap();
    let r = run("sit-down", source, 3.0).unwrap();
    assert!(task.check(&r.trajectory).unwrap().success);
    // And the prompt's standing pose keeps it standing.
    let stand = r#"
        set_target_joint_angles("front_left", [0.0, 1.0, 1.5]);
        set_target_joint_angles("front_right", [0.0, 1.0, 1.5]);
        set_target_joint_angles("back_left", [0.0, 0.75, 1.5]);
        set_target_joint_angles("back_right", [0.0, 0.75, 1.5]);
        execute_plan(2);
    "#;
    let r = run("sit-down", stand, 2.0).unwrap();
    assert!(
        last(&r, "torso_height") > 0.22,
        "{}",
        last(&r, "torso_height")
    );
    assert!(last(&r, "up_z") > 0.95);
}

#[test]
fn the_episode_bounds_a_program_that_would_go_on() {
    // 64 moves of 0.3 m would take far longer than the episode's 2 s.
    let r = run(
        "touch-apple",
        r#"
        for k in 0..64 {
            if k % 2 == 0 { end_effector_to([0.5, 0.15, 0.5]); }
            else { end_effector_to([0.5, -0.15, 0.5]); }
        }
        "#,
        2.0,
    )
    .unwrap();
    assert_eq!(r.stopped.as_deref(), Some(EPISODE_OVER));
    assert!(
        (r.stats.simulated - 2.0).abs() < 0.03,
        "{}",
        r.stats.simulated
    );
}

#[test]
fn a_failing_primitive_stops_the_program_and_the_run_is_still_judged() {
    let r = run(
        "sit-down",
        r#"
        set_target_joint_angles("front_left", [0.0, 0.0, 0.0]);
        execute_plan(-1.0);
        "#,
        1.0,
    )
    .unwrap();
    let why = r.stopped.expect("stopped");
    assert!(why.contains("plan_duration must be positive"), "{why}");
    // The robot held its last command until the episode's end.
    assert!((r.stats.simulated - 1.0).abs() < 0.03);
}

#[test]
fn a_program_that_does_not_check_is_an_error_not_a_run() {
    // A reward program is not a baseline program.
    let err = run(
        "touch-apple",
        r#"set_l2_distance_reward("palm", "apple"); execute_plan(2);"#,
        2.0,
    )
    .unwrap_err();
    assert!(matches!(err, MpcError::Program(_)), "{err}");
    assert!(run("touch-apple", "reset();", f64::NAN).is_err());
}

#[test]
fn every_bundled_baseline_program_checks_against_its_robots_primitives() {
    for (task, file, text) in baseline::BUNDLED {
        let robot = tasks::task(task).unwrap().robot;
        let checked = lingo::lang::check_source(text, &robot.baseline_schema());
        assert!(
            checked.program.is_some(),
            "{file}: {:?}",
            checked.diagnostics
        );
    }
}

#[test]
fn walking_is_planned_and_the_same_seed_walks_the_same_way() {
    let source = "head_towards(PI); execute_plan(0.4);";
    let a = run("face-sunset", source, 0.4).unwrap();
    let b = run("face-sunset", source, 0.4).unwrap();
    assert!(a.stats.iterations >= 19, "{}", a.stats.iterations);
    assert_eq!(
        a.trajectory.metric("yaw").unwrap(),
        b.trajectory.metric("yaw").unwrap()
    );
}
