// open_drawer, in the style of RLingua's GPT-4 controllers:
// Phase 1: the gripper moves in front of the handle, turned to grasp it,
//          and opens its gripper.
// Phase 2: the gripper moves to the handle.
// Phase 3: the gripper closes its gripper on the handle.
// Phase 4: the gripper moves back, pulling the drawer open.
fn controller(gripper_pose, gripper_open, handle_pose) {
    // The gripper points sideways here, so a half turn about the world's z
    // is not the gripper's symmetry: symmetric_z is off.
    let euler_mask = [1.0, 1.0, 1.0];
    let gripper_pos = [gripper_pose[0], gripper_pose[1], gripper_pose[2]];
    let handle_pos = [handle_pose[0], handle_pose[1], handle_pose[2]];
    // The drawer opens towards the robot (-x); 15 cm in front of the handle,
    // clear of the drawer while the gripper turns.
    let in_front = [handle_pose[0] - 0.15, handle_pose[1], handle_pose[2]];
    let turn = normalize_euler_angle([
        handle_pose[3] - gripper_pose[3],
        handle_pose[4] - gripper_pose[4],
        handle_pose[5] - gripper_pose[5],
    ], false);
    let aligned = norm(turn) < 0.1;
    let lined_up = is_close([0.0, gripper_pose[1], gripper_pose[2]], [0.0, handle_pose[1], handle_pose[2]]) && aligned;
    let at_handle = is_close(gripper_pos, handle_pos);
    let holding = !gripper_open && norm(gripper_pos - handle_pos) < 0.03;
    let target = handle_pose;
    let open = true;
    if holding {
        // Phase 4: pull 25 cm back.
        target = [handle_pose[0] - 0.25, handle_pose[1], handle_pose[2], handle_pose[3], handle_pose[4], handle_pose[5]];
        open = false;
    } else if at_handle {
        // Phase 3: close on the handle.
        open = false;
    } else if lined_up && gripper_open {
        // Phase 2: straight in to the handle.
        target = handle_pose;
    } else {
        // Phase 1: in front of the handle, turned to grasp it.
        target = [in_front[0], in_front[1], in_front[2], handle_pose[3], handle_pose[4], handle_pose[5]];
    }
    get_action(gripper_pose, target, open, 0.05, false, euler_mask)
}
