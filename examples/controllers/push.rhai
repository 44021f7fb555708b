// PandaPush: go behind the cube (on the side away from the target), lower
// to cube height, then push through the cube towards the target.
fn controller(gripper_position, object_position, target_position) {
    let to_target = target_position - object_position;
    let flat = [to_target.x, to_target.y, 0.0];
    let dir = normalize(flat);
    let behind = object_position - dir * 0.06;
    let offset = behind - gripper_position;
    let lateral = norm([offset.x, offset.y, 0.0]);
    if norm(flat) < 0.01 {
        return zeros(3);                         // already there
    }
    if lateral > 0.015 {
        // travel above the table, then come down behind the cube
        let waypoint = [behind.x, behind.y, object_position.z + 0.06];
        return clip(waypoint - gripper_position, -0.05, 0.05);
    }
    if gripper_position.z > object_position.z + 0.01 {
        return clip(behind - gripper_position, -0.05, 0.05);
    }
    clip(dir * min(norm(flat), 0.05) + [0.0, 0.0, object_position.z - gripper_position.z], -0.05, 0.05)
}
