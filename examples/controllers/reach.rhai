// PandaReach: move the grasp point straight at the target, at most 5 cm a step.
fn controller(gripper_position, target_position) {
    clip(target_position - gripper_position, -0.05, 0.05)
}
