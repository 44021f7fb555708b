// PandaPickAndPlace as a state machine read off the observation:
// open and hover over the cube, descend, close, then carry it to the target.
fn controller(gripper_position, gripper_finger_distance, object_position, target_position) {
    let out = zeros(4);
    let to_object = object_position - gripper_position;
    let horizontal = norm([to_object.x, to_object.y, 0.0]);
    let near = norm(to_object) < 0.015;
    let closed = gripper_finger_distance < 0.045;

    if near && closed {
        // holding the cube: carry it
        out.xyz = clip(target_position - object_position, -0.05, 0.05);
        out[3] = -0.05;
    } else if near {
        // at the cube with open fingers: close
        out[3] = -0.05;
    } else if horizontal > 0.01 {
        // hover above the cube with the fingers open
        let hover = object_position + [0.0, 0.0, 0.06];
        out.xyz = clip(hover - gripper_position, -0.05, 0.05);
        out[3] = 0.05;
    } else {
        // straight down onto the cube
        out.xyz = clip(to_object, -0.05, 0.05);
        out[3] = if gripper_finger_distance < 0.07 { 0.05 } else { 0.0 };
    }
    out
}
