// Lift the front right paw, in the paper's style: one plan, the paw 0.12 m
// up, the other three on the ground.
reset_reward();
set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], (), 0.0);
set_feet_pos_parameters("front_right", 0.12, (), ());
set_feet_pos_parameters("front_left", 0.0, (), ());
set_feet_pos_parameters("back_left", 0.0, (), ());
set_feet_pos_parameters("back_right", 0.0, (), ());
execute_plan(4);
