//! RLingua's RLBench-style primitives (`rlbench-pose`) as a program calls
//! them: per-axis clipping, masked and half-turn-symmetric Euler changes,
//! and the paper's defaults when trailing arguments are left out.

use lingo::runtime::reference::ReferenceController;
use lingo::runtime::{Controller, Inputs};

const PI: f64 = std::f64::consts::PI;

/// The action a one-line controller returns for these inputs, compiled
/// and on the reference evaluator (which must agree).
fn action(body: &str, gripper: [f64; 6], target: [f64; 6]) -> Vec<f64> {
    let schema = lingo::envs::schema("rlbench-pose").unwrap();
    let src =
        format!("fn controller(gripper_pose, gripper_open, object_pose, target_pose) {{ {body} }}");
    let mut inputs = Inputs::for_schema(&schema);
    inputs.set("gripper_pose", &gripper).unwrap();
    inputs.set("target_pose", &target).unwrap();
    inputs.set_bool("gripper_open", true).unwrap();
    let mut compiled = Controller::compile(&src, &schema).unwrap();
    let mut out = vec![0.0; 7];
    compiled.act(&inputs, &mut out).unwrap();
    let slow = ReferenceController::new(&src, &schema)
        .unwrap()
        .call(&inputs)
        .unwrap();
    for (a, b) in out.iter().zip(&slow) {
        assert!(
            (a - b).abs() < 1e-12,
            "compiled {out:?} vs reference {slow:?}"
        );
    }
    out
}

#[test]
fn get_action_clips_each_axis_on_its_own() {
    // 0.2 m in x and 0.01 m in y: x is clipped to the limit, y is not
    // scaled down with it (the old uniform scaling gave y 0.0025).
    let a = action(
        "get_action(gripper_pose, target_pose, true, 0.05, true, [1.0, 1.0, 1.0])",
        [0.0; 6],
        [0.2, 0.01, -0.3, 0.0, 0.0, 0.0],
    );
    assert_eq!(&a[..3], &[0.05, 0.01, -0.05]);
    assert_eq!(a[6], 1.0);
}

#[test]
fn euler_changes_are_masked_symmetric_and_clipped() {
    // Yaw 3.0 rad away is 0.14 rad from a half turn, which a parallel
    // gripper cannot tell apart; roll 1 rad is clipped to 4 × 0.05; pitch
    // is masked out.
    let a = action(
        "get_action(gripper_pose, target_pose, false, 0.05, true, [1.0, 0.0, 1.0])",
        [0.0; 6],
        [0.0, 0.0, 0.0, 1.0, 0.5, 3.0],
    );
    assert!((a[3] - 0.2).abs() < 1e-12, "{a:?}");
    assert_eq!(a[4], 0.0);
    assert!((a[5] - (3.0 - PI)).abs() < 1e-12, "{a:?}");
    assert_eq!(a[6], 0.0);
    // Without the symmetry the same yaw is a 3 rad turn, clipped.
    let a = action(
        "get_action(gripper_pose, target_pose, false, 0.05, false, [1.0, 1.0, 1.0])",
        [0.0; 6],
        [0.0, 0.0, 0.0, 0.0, 0.0, 3.0],
    );
    assert!((a[5] - 0.2).abs() < 1e-12, "{a:?}");
}

#[test]
fn omitted_arguments_take_the_papers_defaults() {
    let target = [0.3, 0.0, 0.0, 0.0, 0.4, 3.0];
    let short = action(
        "get_action(gripper_pose, target_pose, true)",
        [0.0; 6],
        target,
    );
    let long = action(
        "get_action(gripper_pose, target_pose, true, 0.05, true, [1.0, 1.0, 1.0])",
        [0.0; 6],
        target,
    );
    assert_eq!(short, long);
    // normalize_euler_angle is symmetric about z unless told otherwise.
    let n = action(
        "let e = normalize_euler_angle([7.0, 0.0, 3.0]); [e[0], e[1], e[2], 0.0, 0.0, 0.0, 0.0]",
        [0.0; 6],
        target,
    );
    assert!((n[0] - (7.0 - 2.0 * PI)).abs() < 1e-12 && (n[2] - (3.0 - PI)).abs() < 1e-12);
    let n = action(
        "let e = normalize_euler_angle([0.0, 0.0, 3.0], false); [e[0], e[1], e[2], 0.0, 0.0, 0.0, 0.0]",
        [0.0; 6],
        target,
    );
    assert_eq!(n[2], 3.0);
}

#[test]
fn is_close_compares_angles_too() {
    let a = action(
        "let c = is_close([0.0, 0.0, 0.005], [0.0, 0.0, 0.0]); let f = is_close([0.0, 0.02, 0.0], [0.0, 0.0, 0.0]); [if c { 1.0 } else { 0.0 }, if f { 1.0 } else { 0.0 }, 0.0, 0.0, 0.0, 0.0, 0.0]",
        [0.0; 6],
        [0.0; 6],
    );
    assert_eq!(&a[..2], &[1.0, 0.0]);
}

#[test]
fn buffer_actions_are_normalised() {
    let a = [0.05, -0.025, 0.0, 0.2, -0.1, 0.0, 1.0];
    let b = lingo::envs::rlbench::buffer_action(&a, 0.05);
    assert_eq!(b, [1.0, -0.5, 0.0, 1.0, -0.5, 0.0, 1.0]);
    assert_eq!(
        lingo::envs::rlbench::buffer_action(&[0.0; 7], 0.05)[6],
        -1.0
    );
}
