// PandaSlide: line up behind the puck, then strike it towards the target
// with a speed proportional to the distance it has to travel.
fn controller(gripper_position, object_position, object_speed, target_position) {
    let to_target = target_position - object_position;
    let flat = [to_target.x, to_target.y, 0.0];
    let distance = norm(flat);
    let dir = normalize(flat);
    let behind = object_position - dir * 0.05;
    let offset = behind - gripper_position;
    if norm(object_speed) > 0.02 || distance < 0.02 {
        return zeros(3);                         // let it slide
    }
    if norm([offset.x, offset.y, 0.0]) > 0.01 {
        let waypoint = [behind.x, behind.y, object_position.z + 0.04];
        return clip(waypoint - gripper_position, -0.05, 0.05);
    }
    if gripper_position.z > object_position.z + 0.005 {
        return [0.0, 0.0, -0.02];
    }
    let strike = clip(distance * 0.15, 0.01, 0.05);
    dir * strike
}
