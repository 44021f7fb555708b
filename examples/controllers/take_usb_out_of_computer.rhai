// take_usb_out_of_computer, in the style of RLingua's GPT-4 controllers:
// Phase 1: the gripper moves above the USB stick, turned to grasp it
//          across its width, and opens its gripper.
// Phase 2: the gripper moves down to the stick.
// Phase 3: the gripper closes its gripper on the stick.
// Phase 4: the gripper moves straight back, pulling the stick out.
fn controller(gripper_pose, gripper_open, usb_pose, pulled_out_pose) {
    let euler_mask = [1.0, 1.0, 1.0];
    let gripper_pos = [gripper_pose[0], gripper_pose[1], gripper_pose[2]];
    let usb_pos = [usb_pose[0], usb_pose[1], usb_pose[2]];
    let turn = normalize_euler_angle([
        usb_pose[3] - gripper_pose[3],
        usb_pose[4] - gripper_pose[4],
        usb_pose[5] - gripper_pose[5],
    ], true);
    let aligned = norm(turn) < 0.05;
    let over_usb = is_close([gripper_pose[0], gripper_pose[1], 0.0], [usb_pose[0], usb_pose[1], 0.0]);
    let holding = !gripper_open && norm(gripper_pos - usb_pos) < 0.03;
    let target = usb_pose;
    let open = true;
    if holding {
        // Phase 4: along the port's axis to where the stick is out.
        target = pulled_out_pose;
        open = false;
    } else if is_close(gripper_pos, usb_pos) {
        // Phase 3: close on the stick.
        open = false;
    } else if over_usb && aligned && gripper_open {
        // Phase 2: down to the stick.
        target = usb_pose;
    } else {
        // Phase 1: 6 cm above the stick, turned to grasp it.
        target = [usb_pose[0], usb_pose[1], usb_pose[2] + 0.06, usb_pose[3], usb_pose[4], usb_pose[5]];
    }
    get_action(gripper_pose, target, open, 0.05, true, euler_mask)
}
