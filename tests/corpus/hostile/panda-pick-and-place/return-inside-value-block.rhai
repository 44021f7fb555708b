fn controller(gripper_position, gripper_finger_distance, object_position, target_position) {
let out = zeros(4);
let x = { for i in 0..3 { return [0.0, 0.0, 0.0, 0.0]; } 0.05 };
out[0] = x;
out
}
