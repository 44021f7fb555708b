// take_lid_off_saucepan, in the style of RLingua's GPT-4 controllers:
// Phase 1: the gripper moves above the lid's knob and opens its gripper.
// Phase 2: the gripper moves down to the knob.
// Phase 3: the gripper closes its gripper on the knob.
// Phase 4: the gripper moves up, lifting the lid off the saucepan.
fn controller(gripper_pose, gripper_open, lid_handle_pose, saucepan_pose) {
    let euler_mask = [1.0, 1.0, 0.0];
    let gripper_pos = [gripper_pose[0], gripper_pose[1], gripper_pose[2]];
    let knob_pos = [lid_handle_pose[0], lid_handle_pose[1], lid_handle_pose[2]];
    let above_knob = [lid_handle_pose[0], lid_handle_pose[1], lid_handle_pose[2] + 0.06];
    let at_knob = is_close(gripper_pos, knob_pos);
    let over_knob = is_close([gripper_pose[0], gripper_pose[1], 0.0], [lid_handle_pose[0], lid_handle_pose[1], 0.0]);
    let holding = !gripper_open && norm(gripper_pos - knob_pos) < 0.03;
    let target = lid_handle_pose;
    let open = true;
    if holding {
        // Phase 4: lift to 25 cm above the rim.
        target = [saucepan_pose[0], saucepan_pose[1], saucepan_pose[2] + 0.25, lid_handle_pose[3], lid_handle_pose[4], lid_handle_pose[5]];
        open = false;
    } else if at_knob {
        // Phase 3: close on the knob, staying where we are.
        target = lid_handle_pose;
        open = false;
    } else if over_knob && gripper_open {
        // Phase 2: down to the knob.
        target = lid_handle_pose;
    } else {
        // Phase 1: above the knob, open.
        target = [above_knob[0], above_knob[1], above_knob[2], lid_handle_pose[3], lid_handle_pose[4], lid_handle_pose[5]];
    }
    get_action(gripper_pose, target, open, 0.05, true, euler_mask)
}
