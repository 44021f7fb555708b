// Face the sunrise, in the paper's style: one plan, standing still, heading
// east (0 rad).
reset_reward();
set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], 0.0, ());
execute_plan(4);
