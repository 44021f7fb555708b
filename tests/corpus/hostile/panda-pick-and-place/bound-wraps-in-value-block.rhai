fn controller(gripper_position, gripper_finger_distance, object_position, target_position) {
[{ let s = 0.0; for i in 0..9223372036854775807 { s += 1.0; } s }, 0.0, 0.0, 0.0]
}
