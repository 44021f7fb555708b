// PandaStack: pick-and-place twice. The first cube goes to target 1; once
// it is there, the second cube goes to target 2 on top of it. Cubes travel
// 10 cm up so they clear the other one. The fingers open to 5.5 cm, not
// all the way, so an open finger coming down beside one cube does not
// land on the other; the last moves (down onto a cube, the last 5 cm of a
// carry) are slow, so a lagging arm does not swing past them.
fn carry(gripper_position, gripper_finger_distance, cube, target) {
    let out = zeros(4);
    let open = 0.055 - gripper_finger_distance;
    let to_cube = cube - gripper_position;
    let horizontal = norm([to_cube.x, to_cube.y, 0.0]);
    let holding = gripper_finger_distance < 0.05 && gripper_finger_distance > 0.03 && norm(to_cube) < 0.04;
    if holding {
        let away = norm([target.x - cube.x, target.y - cube.y, 0.0]);
        let goal = if away > 0.015 { [target.x, target.y, max(target.z, 0.12)] } else { target };
        let step = if away > 0.05 { 0.05 } else { 0.02 };
        out.xyz = clip(goal - cube, -step, step);
        out[3] = -0.05;
    } else if horizontal > 0.02 && gripper_position.z < 0.065 {
        // let go of anything, then rise straight up before travelling
        // (rising with the fingers still closed would lift the cube just
        // placed; moving sideways this low would drag it along)
        let up = if gripper_finger_distance < 0.05 { 0.0 } else { 0.05 };
        out.xyz = [0.0, 0.0, up];
        out[3] = open;
    } else if horizontal > 0.02 {
        let hover = cube + [0.0, 0.0, 0.09];
        out.xyz = clip(hover - gripper_position, -0.05, 0.05);
        out[3] = open;
    } else if gripper_finger_distance < 0.05 && to_cube.z < -0.01 {
        out.xyz = clip([to_cube.x, to_cube.y, 0.0], -0.05, 0.05);
        out[3] = open;
    } else if to_cube.z < -0.004 {
        out.xyz = clip(to_cube, -0.02, 0.02);
        out[3] = open;
    } else {
        out[3] = -0.05;
    }
    out
}

fn controller(gripper_position, gripper_finger_distance, object1_position, object2_position, target1_position, target2_position) {
    if norm(object1_position - target1_position) > 0.02 {
        return carry(gripper_position, gripper_finger_distance, object1_position, target1_position);
    }
    carry(gripper_position, gripper_finger_distance, object2_position, target2_position)
}
