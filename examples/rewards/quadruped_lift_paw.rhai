// Lift the front right paw, standing on the other three.
reset_reward();
set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], (), 0.0);
set_feet_pos_parameters("front_right", 0.12, (), ());
execute_plan(4);
