// PandaPush written the way a language model writes it from RLingua's
// prompt: go behind the object on the line from the target through the
// object, come down, push toward the target. It pushes at full speed
// (5 cm per step), so the object is struck rather than carried and can
// overshoot or turn away, or circle between its first two branches:
// 0.805 of 200 episodes succeed (0.67 before commit 381a036 made blocked
// fingers part of the hand), the imperfect teacher RLingua is meant to
// improve on. The careful version is push.rhai.
fn controller(gripper_position, object_position, target_position) {
    let action = zeros(3);
    let to_target = target_position - object_position;
    let direction = to_target / max(norm(to_target), 0.0001);
    let behind = object_position - direction * 0.06;
    let to_behind = behind - gripper_position;

    if norm([to_behind.x, to_behind.y, 0.0]) > 0.02 && gripper_position.z < object_position.z + 0.03 {
        // lift before moving around the object
        action.z = 0.05;
    } else if norm([to_behind.x, to_behind.y, 0.0]) > 0.02 {
        // move above the point behind the object
        action.xyz = clip([to_behind.x, to_behind.y, object_position.z + 0.05 - gripper_position.z], -0.05, 0.05);
    } else if gripper_position.z > object_position.z + 0.005 {
        // go down behind the object
        action.xyz = clip([to_behind.x, to_behind.y, object_position.z - gripper_position.z], -0.05, 0.05);
    } else {
        // push toward the target
        action.xyz = clip(direction * 0.05, -0.05, 0.05);
    }
    action
}
