// meat_off_grill, in the style of RLingua's GPT-4 controllers:
// Phase 1: the gripper moves above the chicken, turned to grasp it, and
//          opens its gripper.
// Phase 2: the gripper moves down to the chicken.
// Phase 3: the gripper closes its gripper on the chicken.
// Phase 4: the gripper moves up, lifting the chicken off the grill.
// Phase 5: the gripper moves above the target.
// Phase 6: the gripper moves down to the table at the target.
// Phase 7: the gripper opens its gripper, leaving the chicken there.
fn controller(gripper_pose, gripper_open, meat_pose, target_pose) {
    let euler_mask = [1.0, 1.0, 1.0];
    let carry_height = 0.2;
    let gripper_pos = [gripper_pose[0], gripper_pose[1], gripper_pose[2]];
    let meat_pos = [meat_pose[0], meat_pose[1], meat_pose[2]];
    let turn = normalize_euler_angle([
        meat_pose[3] - gripper_pose[3],
        meat_pose[4] - gripper_pose[4],
        meat_pose[5] - gripper_pose[5],
    ], true);
    let aligned = norm(turn) < 0.05;
    let over_meat = is_close([gripper_pose[0], gripper_pose[1], 0.0], [meat_pose[0], meat_pose[1], 0.0]);
    let over_target = is_close([gripper_pose[0], gripper_pose[1], 0.0], [target_pose[0], target_pose[1], 0.0]);
    let holding = !gripper_open && norm(gripper_pos - meat_pos) < 0.03;
    // The chicken's centre 1.5 cm above the table, 5 mm to spare.
    let place = [target_pose[0], target_pose[1], target_pose[2] + 0.02, gripper_pose[3], gripper_pose[4], gripper_pose[5]];
    let target = meat_pose;
    let open = true;
    if holding {
        open = false;
        if over_target {
            if is_close(gripper_pos, [place[0], place[1], place[2]]) {
                // Phase 7: let go.
                target = place;
                open = true;
            } else {
                // Phase 6: down to the table.
                target = place;
            }
        } else if gripper_pose[2] < carry_height - 0.02 {
            // Phase 4: straight up, clear of the grill.
            target = [gripper_pose[0], gripper_pose[1], carry_height, gripper_pose[3], gripper_pose[4], gripper_pose[5]];
        } else {
            // Phase 5: across to above the target.
            target = [target_pose[0], target_pose[1], carry_height, gripper_pose[3], gripper_pose[4], gripper_pose[5]];
        }
    } else if is_close(gripper_pos, meat_pos) {
        // Phase 3: close on the chicken.
        open = false;
    } else if over_meat && aligned && gripper_open {
        // Phase 2: down to the chicken.
        target = meat_pose;
    } else {
        // Phase 1: 6 cm above the chicken, turned to grasp it.
        target = [meat_pose[0], meat_pose[1], meat_pose[2] + 0.06, meat_pose[3], meat_pose[4], meat_pose[5]];
    }
    get_action(gripper_pose, target, open, 0.05, true, euler_mask)
}
