// phone_on_base, in the style of RLingua's GPT-4 controllers:
// Phase 1: the gripper moves above the phone, turned to grasp it, and
//          opens its gripper.
// Phase 2: the gripper moves down to the phone.
// Phase 3: the gripper closes its gripper on the phone.
// Phase 4: the gripper moves up, lifting the phone.
// Phase 5: the gripper moves above the base, turned to lay the phone along it.
// Phase 6: the gripper moves down onto the base.
// Phase 7: the gripper opens its gripper, leaving the phone on the base.
fn controller(gripper_pose, gripper_open, phone_pose, base_pose) {
    let euler_mask = [1.0, 1.0, 1.0];
    let carry_height = 0.2;
    let gripper_pos = [gripper_pose[0], gripper_pose[1], gripper_pose[2]];
    let phone_pos = [phone_pose[0], phone_pose[1], phone_pose[2]];
    let turn = normalize_euler_angle([
        phone_pose[3] - gripper_pose[3],
        phone_pose[4] - gripper_pose[4],
        phone_pose[5] - gripper_pose[5],
    ], true);
    let aligned = norm(turn) < 0.05;
    let over_phone = is_close([gripper_pose[0], gripper_pose[1], 0.0], [phone_pose[0], phone_pose[1], 0.0]);
    let over_target = is_close([gripper_pose[0], gripper_pose[1], 0.0], [base_pose[0], base_pose[1], 0.0]);
    let holding = !gripper_open && norm(gripper_pos - phone_pos) < 0.03;
    // The phone (1.8 cm thick) let go 4 mm above the base, along it.
    let place = [base_pose[0], base_pose[1], base_pose[2] + 0.013, base_pose[3], base_pose[4], base_pose[5]];
    let target = phone_pose;
    let open = true;
    if holding {
        open = false;
        if over_target {
            let along = norm(normalize_euler_angle([
                base_pose[3] - gripper_pose[3],
                base_pose[4] - gripper_pose[4],
                base_pose[5] - gripper_pose[5],
            ], true)) < 0.05;
            if is_close(gripper_pos, [place[0], place[1], place[2]]) && along {
                // Phase 7: let go.
                target = place;
                open = true;
            } else {
                // Phase 6: down onto the base.
                target = place;
            }
        } else if gripper_pose[2] < carry_height - 0.02 {
            // Phase 4: straight up, off the table.
            target = [gripper_pose[0], gripper_pose[1], carry_height, gripper_pose[3], gripper_pose[4], gripper_pose[5]];
        } else {
            // Phase 5: across to above the base, turned to lay the phone along it.
            target = [base_pose[0], base_pose[1], carry_height, base_pose[3], base_pose[4], base_pose[5]];
        }
    } else if is_close(gripper_pos, phone_pos) {
        // Phase 3: close on the phone.
        open = false;
    } else if over_phone && aligned && gripper_open {
        // Phase 2: down to the phone.
        target = phone_pose;
    } else {
        // Phase 1: 6 cm above the phone, turned to grasp it.
        target = [phone_pose[0], phone_pose[1], phone_pose[2] + 0.06, phone_pose[3], phone_pose[4], phone_pose[5]];
    }
    get_action(gripper_pose, target, open, 0.05, true, euler_mask)
}
