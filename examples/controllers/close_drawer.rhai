// close_drawer, in the style of RLingua's GPT-4 controllers:
// Phase 1: the gripper moves in front of the handle and closes its gripper.
// Phase 2: the gripper moves to where the closed drawer's handle is,
//          pushing the drawer in.
fn controller(gripper_pose, gripper_open, handle_pose, closed_handle_pose) {
    // Pushing needs no turn: the gripper keeps pointing down.
    let euler_mask = [0.0, 0.0, 0.0];
    // 6 cm in front of the handle (the drawer closes towards +x).
    let in_front = [handle_pose[0] - 0.06, handle_pose[1], handle_pose[2]];
    let lined_up = is_close([0.0, gripper_pose[1], gripper_pose[2]], [0.0, handle_pose[1], handle_pose[2]]);
    let before_handle = gripper_pose[0] < handle_pose[0];
    let target = in_front;
    if lined_up && before_handle && !gripper_open {
        // Phase 2: on through to 2 cm beyond the closed position, so that
        // the push does not stop short.
        target = [closed_handle_pose[0] + 0.02, closed_handle_pose[1], closed_handle_pose[2]];
    }
    get_action(gripper_pose, [target[0], target[1], target[2], gripper_pose[3], gripper_pose[4], gripper_pose[5]], false, 0.05, true, euler_mask)
}
