fn controller(gripper_position) {
let s = 0.0;
for i in 0..3037000500 { for j in 0..3037000500 { for k in 0..3037000500 { s += 1.0; } } }
[s, 0.0, 0.0, 0.0]
}
