// Face the sunset, in the paper's style: one plan, standing still, heading
// west (π).
reset_reward();
set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], PI, ());
execute_plan(4);
