// close_jar, in the style of RLingua's GPT-4 controllers:
// Phase 1: the gripper moves above the lid, and opens its gripper.
// Phase 2: the gripper moves down to the lid.
// Phase 3: the gripper closes its gripper on the lid.
// Phase 4: the gripper moves up, lifting the lid.
// Phase 5: the gripper moves above the jar.
// Phase 6: the gripper moves down onto the jar.
// Phase 7: the gripper opens its gripper, leaving the lid on the jar.
fn controller(gripper_pose, gripper_open, lid_pose, jar_pose) {
    // The lid is round: rotation about z does not matter.
    let euler_mask = [1.0, 1.0, 0.0];
    let carry_height = 0.2;
    let gripper_pos = [gripper_pose[0], gripper_pose[1], gripper_pose[2]];
    let lid_pos = [lid_pose[0], lid_pose[1], lid_pose[2]];
    let turn = normalize_euler_angle([
        lid_pose[3] - gripper_pose[3],
        lid_pose[4] - gripper_pose[4],
        lid_pose[5] - gripper_pose[5],
    ], true);
    let aligned = norm([turn[0], turn[1], 0.0]) < 0.05;
    let over_lid = is_close([gripper_pose[0], gripper_pose[1], 0.0], [lid_pose[0], lid_pose[1], 0.0]);
    let over_target = is_close([gripper_pose[0], gripper_pose[1], 0.0], [jar_pose[0], jar_pose[1], 0.0]);
    let holding = !gripper_open && norm(gripper_pos - lid_pos) < 0.03;
    // The lid (2.4 cm tall) let go 5 mm above the jar's mouth.
    let place = [jar_pose[0], jar_pose[1], jar_pose[2] + 0.017, gripper_pose[3], gripper_pose[4], gripper_pose[5]];
    let target = lid_pose;
    let open = true;
    if holding {
        open = false;
        if over_target {
            if is_close(gripper_pos, [place[0], place[1], place[2]]) {
                // Phase 7: let go.
                target = place;
                open = true;
            } else {
                // Phase 6: down onto the jar.
                target = place;
            }
        } else if gripper_pose[2] < carry_height - 0.02 {
            // Phase 4: straight up, off the table.
            target = [gripper_pose[0], gripper_pose[1], carry_height, gripper_pose[3], gripper_pose[4], gripper_pose[5]];
        } else {
            // Phase 5: across to above the jar.
            target = [jar_pose[0], jar_pose[1], carry_height, gripper_pose[3], gripper_pose[4], gripper_pose[5]];
        }
    } else if is_close(gripper_pos, lid_pos) {
        // Phase 3: close on the lid.
        open = false;
    } else if over_lid && aligned && gripper_open {
        // Phase 2: down to the lid.
        target = lid_pose;
    } else {
        // Phase 1: 6 cm above the lid.
        target = [lid_pose[0], lid_pose[1], lid_pose[2] + 0.06, lid_pose[3], lid_pose[4], lid_pose[5]];
    }
    get_action(gripper_pose, target, open, 0.05, true, euler_mask)
}
