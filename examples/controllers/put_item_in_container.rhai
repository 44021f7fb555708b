// put_item_in_container, in the style of RLingua's GPT-4 controllers:
// Phase 1: the gripper moves above the item, turned to grasp it, and
//          opens its gripper.
// Phase 2: the gripper moves down to the item.
// Phase 3: the gripper closes its gripper on the item.
// Phase 4: the gripper moves up, lifting the item.
// Phase 5: the gripper moves above the container.
// Phase 6: the gripper moves down into the container.
// Phase 7: the gripper opens its gripper, dropping the item in.
fn controller(gripper_pose, gripper_open, item_pose, container_pose) {
    let euler_mask = [1.0, 1.0, 1.0];
    let carry_height = 0.2;
    let gripper_pos = [gripper_pose[0], gripper_pose[1], gripper_pose[2]];
    let item_pos = [item_pose[0], item_pose[1], item_pose[2]];
    let turn = normalize_euler_angle([
        item_pose[3] - gripper_pose[3],
        item_pose[4] - gripper_pose[4],
        item_pose[5] - gripper_pose[5],
    ], true);
    let aligned = norm(turn) < 0.05;
    let over_item = is_close([gripper_pose[0], gripper_pose[1], 0.0], [item_pose[0], item_pose[1], 0.0]);
    let over_target = is_close([gripper_pose[0], gripper_pose[1], 0.0], [container_pose[0], container_pose[1], 0.0]);
    let holding = !gripper_open && norm(gripper_pos - item_pos) < 0.03;
    // The item's bottom 2 cm above the 6 cm walls, dropped from there.
    let place = [container_pose[0], container_pose[1], container_pose[2] + 0.1, gripper_pose[3], gripper_pose[4], gripper_pose[5]];
    let target = item_pose;
    let open = true;
    if holding {
        open = false;
        if over_target {
            if is_close(gripper_pos, [place[0], place[1], place[2]]) {
                // Phase 7: let go.
                target = place;
                open = true;
            } else {
                // Phase 6: down over the container.
                target = place;
            }
        } else if gripper_pose[2] < carry_height - 0.02 {
            // Phase 4: straight up, off the table.
            target = [gripper_pose[0], gripper_pose[1], carry_height, gripper_pose[3], gripper_pose[4], gripper_pose[5]];
        } else {
            // Phase 5: across to above the container.
            target = [container_pose[0], container_pose[1], carry_height, gripper_pose[3], gripper_pose[4], gripper_pose[5]];
        }
    } else if is_close(gripper_pos, item_pos) {
        // Phase 3: close on the item.
        open = false;
    } else if over_item && aligned && gripper_open {
        // Phase 2: down to the item.
        target = item_pose;
    } else {
        // Phase 1: 6 cm above the item, turned to grasp it.
        target = [item_pose[0], item_pose[1], item_pose[2] + 0.06, item_pose[3], item_pose[4], item_pose[5]];
    }
    get_action(gripper_pose, target, open, 0.05, true, euler_mask)
}
