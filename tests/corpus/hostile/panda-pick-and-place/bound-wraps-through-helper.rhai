fn spin(x) { let s = x; for i in 0..9223372036854775807 { s += 1.0; } s }
fn controller(gripper_position) {
[abs(spin(1.0)) + 1.0, 0.0, 0.0, 0.0]
}
