fn controller(gripper_position, gripper_finger_distance, object_position, target_position) {
let c = gripper_finger_distance > 0.04;
let x = if c { return [0.0, 0.0, 0.0, 0.05]; } else { 1.0 };
[x, 0.0, 0.0, 0.0]
}
