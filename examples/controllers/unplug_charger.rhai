// unplug_charger, in the style of RLingua's GPT-4 controllers:
// Phase 1: the gripper moves above the charger, turned to grasp it across
//          its width, and opens its gripper.
// Phase 2: the gripper moves down to the charger.
// Phase 3: the gripper closes its gripper on the charger.
// Phase 4: the gripper moves straight back, pulling the charger out of
//          the socket.
// Phase 5: the gripper moves down to the table.
// Phase 6: the gripper opens its gripper, leaving the charger there.
fn controller(gripper_pose, gripper_open, charger_pose, unplugged_pose) {
    let euler_mask = [1.0, 1.0, 1.0];
    let gripper_pos = [gripper_pose[0], gripper_pose[1], gripper_pose[2]];
    let charger_pos = [charger_pose[0], charger_pose[1], charger_pose[2]];
    let turn = normalize_euler_angle([
        charger_pose[3] - gripper_pose[3],
        charger_pose[4] - gripper_pose[4],
        charger_pose[5] - gripper_pose[5],
    ], true);
    let aligned = norm(turn) < 0.05;
    let over_charger = is_close([gripper_pose[0], gripper_pose[1], 0.0], [charger_pose[0], charger_pose[1], 0.0]);
    let unplugged = is_close([gripper_pose[0], gripper_pose[1], 0.0], [unplugged_pose[0], unplugged_pose[1], 0.0]);
    let holding = !gripper_open && norm(gripper_pos - charger_pos) < 0.03;
    // The charger is 6 cm tall and held 1 cm over its centre: set down with
    // its base 5 mm above the table.
    let on_table = [unplugged_pose[0], unplugged_pose[1], 0.045, unplugged_pose[3], unplugged_pose[4], unplugged_pose[5]];
    let target = charger_pose;
    let open = true;
    if holding {
        open = false;
        if !unplugged {
            // Phase 4: straight out of the socket.
            target = unplugged_pose;
        } else if is_close(gripper_pos, [on_table[0], on_table[1], on_table[2]]) {
            // Phase 6: let go.
            target = on_table;
            open = true;
        } else {
            // Phase 5: down to the table.
            target = on_table;
        }
    } else if is_close(gripper_pos, charger_pos) {
        // Phase 3: close on the charger.
        open = false;
    } else if over_charger && aligned && gripper_open {
        // Phase 2: down to the charger.
        target = charger_pose;
    } else {
        // Phase 1: 6 cm above the charger, turned to grasp it.
        target = [charger_pose[0], charger_pose[1], charger_pose[2] + 0.06, charger_pose[3], charger_pose[4], charger_pose[5]];
    }
    get_action(gripper_pose, target, open, 0.05, true, euler_mask)
}
