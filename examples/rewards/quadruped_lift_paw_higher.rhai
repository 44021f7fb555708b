// Lift the front right paw higher than before, leaning back a little.
reset_reward();
set_torso_targets(0.3, 0.1, 0.0, (), [0.0, 0.0], (), 0.0);
set_feet_pos_parameters("front_right", 0.22, (), ());
execute_plan(4);
