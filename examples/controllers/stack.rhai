// PandaStack: pick-and-place twice. The first cube goes to target 1; once
// it is there, the second cube goes to target 2 on top of it.
fn carry(gripper_position, gripper_finger_distance, cube, target) {
    let out = zeros(4);
    let to_cube = cube - gripper_position;
    let horizontal = norm([to_cube.x, to_cube.y, 0.0]);
    let near = norm(to_cube) < 0.015;
    if near && gripper_finger_distance < 0.045 {
        let lift = if norm([target.x - cube.x, target.y - cube.y, 0.0]) > 0.02 { 0.1 } else { 0.0 };
        let goal = [target.x, target.y, max(target.z, lift)];
        out.xyz = clip(goal - cube, -0.05, 0.05);
        out[3] = -0.05;
    } else if near {
        out[3] = -0.05;
    } else if horizontal > 0.01 {
        out.xyz = clip(cube + [0.0, 0.0, 0.06] - gripper_position, -0.05, 0.05);
        out[3] = 0.05;
    } else {
        out.xyz = clip(to_cube, -0.05, 0.05);
        out[3] = 0.05;
    }
    out
}

fn controller(gripper_position, gripper_finger_distance, object1_position, object2_position, target1_position, target2_position) {
    if norm(object1_position - target1_position) > 0.02 {
        return carry(gripper_position, gripper_finger_distance, object1_position, target1_position);
    }
    if norm(object2_position - target2_position) > 0.02 {
        return carry(gripper_position, gripper_finger_distance, object2_position, target2_position);
    }
    [0.0, 0.0, 0.05, 0.05]      // done: open and back away
}
