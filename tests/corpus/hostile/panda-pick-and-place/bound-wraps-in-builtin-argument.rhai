fn controller(gripper_position) {
let v = clip([{ let s = 0.0; for i in -9223372036854775808..9223372036854775807 { s += 1.0; } s }, 0.0, 0.0, 0.0], -1.0, 1.0);
v
}
