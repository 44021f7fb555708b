// put_item_in_container's exploration shield: the constraint RLingua's
// analysis asks an LLM to state for tasks that exploration breaks —
// never release the item before it is above the container.
//
// The learner's action goes through this function in training; a release
// ([6] = 1.0 opens the gripper) while the item is held and not yet over
// the container's 12 cm opening becomes "stay closed". Everything else is
// let through.
fn shield(gripper_pose, gripper_open, item_pose, container_pose, proposed_action) {
    let a = proposed_action;
    let gripper_pos = [gripper_pose[0], gripper_pose[1], gripper_pose[2]];
    let item_pos = [item_pose[0], item_pose[1], item_pose[2]];
    let held = !gripper_open && norm(gripper_pos - item_pos) < 0.03;
    // Within 4 cm of the centre in x and y, a 4 cm item drops inside the
    // walls (6 cm from the centre).
    let over_container = abs(item_pose[0] - container_pose[0]) < 0.04
        && abs(item_pose[1] - container_pose[1]) < 0.04;
    if held && !over_container && a[6] > 0.5 {
        a[6] = 0.0;
    }
    a
}
