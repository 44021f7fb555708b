// slide_block_to_target, in the style of RLingua's GPT-4 controllers:
// Phase 1: the gripper moves above the side of the block away from the
//          target and closes its gripper.
// Phase 2: the gripper moves down beside the block.
// Phase 3: the gripper moves towards the target, pushing the block.
fn controller(gripper_pose, gripper_open, block_pose, target_pose) {
    // Keep the gripper's orientation: only the position is controlled.
    let euler_mask = [0.0, 0.0, 0.0];
    let gripper_pos = [gripper_pose[0], gripper_pose[1], gripper_pose[2]];
    let to_target = normalize([target_pose[0] - block_pose[0], target_pose[1] - block_pose[1], 0.0]);
    // 5 cm behind the block's centre, at its mid-height.
    let behind = [block_pose[0] - 0.05 * to_target[0], block_pose[1] - 0.05 * to_target[1], block_pose[2]];
    let above_behind = [behind[0], behind[1], behind[2] + 0.08];
    let near_behind = norm([gripper_pose[0] - behind[0], gripper_pose[1] - behind[1], 0.0]) < 0.025;
    let low = gripper_pose[2] < block_pose[2] + 0.02;
    let target = gripper_pos;
    let limit = 0.05;
    if near_behind && low {
        // Phase 3: push through the block's centre towards the target, slowly
        // so that the block does not overshoot.
        target = [block_pose[0] + 0.03 * to_target[0], block_pose[1] + 0.03 * to_target[1], block_pose[2]];
        limit = 0.01;
    } else if near_behind {
        // Phase 2: down beside the block.
        target = behind;
    } else if low {
        // Lift first, to go round the block rather than through it.
        target = [gripper_pose[0], gripper_pose[1], above_behind[2]];
    } else {
        // Phase 1: above the pushing point.
        target = above_behind;
    }
    get_action(gripper_pose, [target[0], target[1], target[2], gripper_pose[3], gripper_pose[4], gripper_pose[5]], false, limit, true, euler_mask)
}
