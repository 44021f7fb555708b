// PandaPickAndPlace written the way a language model writes it from
// RLingua's prompt (gripper displacement at most 0.05 m per step; closed
// below 0.04 m, open above 0.06 m, "proximal" within 0.02 m): four phases
// and no recovery. It succeeds in about two thirds of the episodes (0.63 over 200), the
// imperfect teacher RLingua is meant to improve on. The careful version
// is pick_and_place.rhai.
fn controller(gripper_position, gripper_finger_distance, object_position, target_position) {
    let action = zeros(4);
    let to_object = object_position - gripper_position;
    let horizontal = norm([to_object.x, to_object.y, 0.0]);
    // Its one flaw: "grasped" asks for the object within 7 mm of the
    // grasp point, tighter than a grasp holds it, so some grasps are let go.
    let grasped = gripper_finger_distance < 0.06 && norm(to_object) < 0.007;

    if grasped {
        // phase 4: carry the object to the target, keep the gripper closed
        action.xyz = clip(target_position - object_position, -0.05, 0.05);
        action[3] = -0.05;
    } else if horizontal > 0.02 {
        // phase 1: move above the object with the gripper open
        let above = object_position + [0.0, 0.0, 0.05];
        action.xyz = clip(above - gripper_position, -0.05, 0.05);
        action[3] = 0.05;
    } else if to_object.z < -0.01 {
        // phase 2: go down to the object
        action.xyz = clip(to_object, -0.05, 0.05);
        action[3] = 0.05;
    } else {
        // phase 3: close the gripper
        action[3] = -0.05;
    }
    action
}
