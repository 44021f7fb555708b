// RLBench-style: move the gripper over the object, then to the target
// pose, closing the gripper once at the object.
fn controller(gripper_pose, gripper_open, object_pose, target_pose) {
    let at_object = is_close([gripper_pose[0], gripper_pose[1], gripper_pose[2]], [object_pose[0], object_pose[1], object_pose[2]]);
    let goal = if at_object || !gripper_open { target_pose } else { object_pose };
    let open = gripper_open && !at_object;
    get_action(gripper_pose, goal, open, 0.05, true, [0.0, 0.0, 1.0])
}
