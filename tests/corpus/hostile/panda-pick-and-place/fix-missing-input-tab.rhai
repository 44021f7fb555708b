fn	controller(gripper_position) {
let d = object_position - gripper_position;
[abs(d.x) + abs(object_position.y), 0.0, 0.0, 0.0]
}
