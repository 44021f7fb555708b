// take_umbrella_out_of_umbrella_stand, in the style of RLingua's GPT-4
// controllers:
// Phase 1: the gripper moves above the umbrella's handle and opens its
//          gripper.
// Phase 2: the gripper moves down to the handle.
// Phase 3: the gripper closes its gripper on the handle.
// Phase 4: the gripper moves up, lifting the umbrella out of the stand.
fn controller(gripper_pose, gripper_open, umbrella_handle_pose, stand_pose) {
    // The shaft is round: rotation about z does not matter.
    let euler_mask = [1.0, 1.0, 0.0];
    let gripper_pos = [gripper_pose[0], gripper_pose[1], gripper_pose[2]];
    let handle_pos = [umbrella_handle_pose[0], umbrella_handle_pose[1], umbrella_handle_pose[2]];
    let over_handle = is_close([gripper_pose[0], gripper_pose[1], 0.0], [umbrella_handle_pose[0], umbrella_handle_pose[1], 0.0]);
    let holding = !gripper_open && norm(gripper_pos - handle_pos) < 0.03;
    let target = umbrella_handle_pose;
    let open = true;
    if holding {
        // Phase 4: the handle 32 cm above the stand's rim; the umbrella is
        // 30 cm long and held 3 cm under its top, so its foot clears the rim.
        target = [stand_pose[0], stand_pose[1], stand_pose[2] + 0.32, umbrella_handle_pose[3], umbrella_handle_pose[4], umbrella_handle_pose[5]];
        open = false;
    } else if is_close(gripper_pos, handle_pos) {
        // Phase 3: close on the handle.
        open = false;
    } else if over_handle && gripper_open {
        // Phase 2: down to the handle.
        target = umbrella_handle_pose;
    } else {
        // Phase 1: 6 cm above the handle, open.
        target = [umbrella_handle_pose[0], umbrella_handle_pose[1], umbrella_handle_pose[2] + 0.06, umbrella_handle_pose[3], umbrella_handle_pose[4], umbrella_handle_pose[5]];
    }
    get_action(gripper_pose, target, open, 0.05, true, euler_mask)
}
