// Sit down: lower the torso towards the ground, level (L2R's criterion:
// the body comes down and the torso stays flat), all four feet planted.
reset_reward();
set_torso_targets(0.15, 0.0, 0.0, [0.0, 0.0], (), 0.0, ());
set_feet_pos_parameters("front_left", 0.0, (), ());
set_feet_pos_parameters("front_right", 0.0, (), ());
set_feet_pos_parameters("back_left", 0.0, (), 0.0);
set_feet_pos_parameters("back_right", 0.0, (), 0.0);
execute_plan(3);
