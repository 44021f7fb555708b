// PandaPush: come down behind the cube (on the side away from the target),
// then keep pushing it towards the target, aiming each step at the point
// just behind the cube on the cube-target line, so the push corrects the
// cube's drift instead of running off the line.
fn controller(gripper_position, object_position, target_position) {
    let to_target = target_position - object_position;
    let flat = [to_target.x, to_target.y, 0.0];
    let distance = norm(flat);
    if distance < 0.01 {
        return zeros(3);                         // already there
    }
    let dir = normalize(flat);
    let contact = object_position - dir * 0.035; // cube half-width + pad + margin
    let rel = gripper_position - object_position;
    let along = dot([rel.x, rel.y, 0.0], dir);
    let side = norm([rel.x, rel.y, 0.0] - dir * along);
    let low = gripper_position.z < object_position.z + 0.03;
    if along < -0.025 && side < 0.02 && low {
        // pushing, slowly, so the cube moves with the pad instead of
        // being struck
        let aim = contact + dir * min(distance, 0.015);
        let move = [aim.x, aim.y, object_position.z] - gripper_position;
        return clip(move, -0.015, 0.015);
    }
    let approach = object_position - dir * 0.05;
    if low && along < -0.03 {
        // low and behind the cube but off the line: slide onto it
        return clip([approach.x, approach.y, object_position.z] - gripper_position, -0.03, 0.03);
    }
    if low && norm([rel.x, rel.y, 0.0]) < 0.07 {
        return [0.0, 0.0, 0.05];                 // rise clear of the cube first
    }
    // travel well above the cube (the arm overshoots when it stops), then
    // come straight down behind it
    let hover = [approach.x, approach.y, object_position.z + 0.08];
    let to_hover = hover - gripper_position;
    if norm([to_hover.x, to_hover.y, 0.0]) > 0.01 {
        return clip(to_hover, -0.05, 0.05);
    }
    clip([approach.x, approach.y, object_position.z] - gripper_position, -0.05, 0.05)
}
