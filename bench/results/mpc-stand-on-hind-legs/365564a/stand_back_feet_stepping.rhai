reset_reward();
set_torso_targets(0.45, 0.8, (), (), [0.0, 0.0], (), 0.0);
set_feet_pos_parameters("front_left", 0.3, (), ());
set_feet_pos_parameters("front_right", 0.3, (), ());
set_feet_stepping_parameters("back_left", 2.0, 0.45, 0.0, 0.04, 0.0, true);
set_feet_stepping_parameters("back_right", 2.0, 0.45, 0.5, 0.04, 0.0, true);
execute_plan(1.5);
set_torso_targets(0.65, 1.57, (), (), [0.0, 0.0], (), 0.0);
execute_plan(3.5);
