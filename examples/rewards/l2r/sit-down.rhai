// Sit down, in the paper's style: one plan that lowers the torso, level,
// with all four feet on the ground.
reset_reward();
set_torso_targets(0.15, 0.0, 0.0, (), [0.0, 0.0], (), 0.0);
set_feet_pos_parameters("front_left", 0.0, (), ());
set_feet_pos_parameters("front_right", 0.0, (), ());
set_feet_pos_parameters("back_left", 0.0, (), ());
set_feet_pos_parameters("back_right", 0.0, (), ());
execute_plan(3);
