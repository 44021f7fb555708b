// PandaSlide: push the puck with a corner of the closed fingers until it
// moves fast enough to reach the target, then let it slide.
//
// A flat face sends a round puck along the face's normal, whatever the
// direction of the push; a vertical edge sends it along the line from the
// edge through its centre. So the fingers' leading corner is put on the
// line from the target through the puck, and kept there while pushing.
// The corner is where the closed fingers' back edge meets the puck's top
// rim: 1.1 cm ahead of the grasp point and 2.1 cm to the side (a Franka
// finger thickens toward the hand).
fn controller(gripper_position, object_position, object_speed, target_position) {
    let to_target = target_position - object_position;
    let flat = [to_target.x, to_target.y, 0.0];
    let distance = norm(flat);
    let dir = normalize(flat);
    // Friction stops the puck at about 0.2-0.23 m/s²; aim for 0.3, since
    // faster is fine: the episode ends as the puck passes over the target.
    let needed = min(sqrt(2.0 * 0.3 * distance) + 0.05, 0.9);
    let speed = norm(object_speed);
    if distance < 0.02 || speed >= needed {
        return zeros(3);                         // let it slide
    }
    let side = if dir.y >= 0.0 { 1.0 } else { -1.0 };
    let corner = [0.011, 0.021 * side, 0.0];
    let contact = object_position - dir * 0.031 - corner;
    let rel = contact - gripper_position;
    let rel_flat = [rel.x, rel.y, 0.0];
    let along = dot(rel_flat, dir);
    let lateral = rel_flat - dir * along;
    let height = object_position.z - gripper_position.z;
    let behind = along > -0.01 && along < 0.06 && norm(lateral) < 0.004 && height > -0.004;
    if speed > 0.02 && !behind {
        return zeros(3);                         // it got away: wait
    }
    if behind {
        let push = min(needed * 0.04 + along, 0.03);
        return dir * push + lateral + [0.0, 0.0, height];
    }
    // Line up 2 cm behind the contact point, above the puck, then go down.
    let start = contact - dir * 0.02;
    let offset = start - gripper_position;
    if norm([offset.x, offset.y, 0.0]) > 0.004 {
        let waypoint = [start.x, start.y, object_position.z + 0.06];
        return clip(waypoint - gripper_position, -0.05, 0.05);
    }
    [offset.x, offset.y, max(height, -0.02)]
}
