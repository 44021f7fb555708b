// push_button, written the way RLingua's prompt has GPT-4 write it:
// Phase 1: the gripper moves above the button and closes its gripper.
// Phase 2: the gripper moves down onto the button and presses it.
fn controller(gripper_pose, gripper_open, button_pose) {
    // The button is round: rotation about z does not matter.
    let euler_mask = [1.0, 1.0, 0.0];
    let gripper_xy = [gripper_pose[0], gripper_pose[1], 0.0];
    let button_xy = [button_pose[0], button_pose[1], 0.0];
    let turn = normalize_euler_angle([
        (button_pose[3] - gripper_pose[3]) * euler_mask[0],
        (button_pose[4] - gripper_pose[4]) * euler_mask[1],
        (button_pose[5] - gripper_pose[5]) * euler_mask[2],
    ]);
    let aligned = is_close(turn, [0.0, 0.0, 0.0]);
    let above_button = is_close(gripper_xy, button_xy) && aligned;
    let target = button_pose;
    if above_button && !gripper_open {
        // Phase 2: press 1.5 cm below the button's top.
        target = [button_pose[0], button_pose[1], button_pose[2] - 0.015, button_pose[3], button_pose[4], button_pose[5]];
    } else {
        // Phase 1: 5 cm above the button.
        target = [button_pose[0], button_pose[1], button_pose[2] + 0.05, button_pose[3], button_pose[4], button_pose[5]];
    }
    get_action(gripper_pose, target, false, 0.05, true, euler_mask)
}
