// Stand up on the back feet: torso upright and high, front feet up,
// back feet on the ground.
reset_reward();
set_torso_targets(0.45, 0.8, 0.0, (), [0.0, 0.0], (), 0.0);
set_feet_pos_parameters("front_left", 0.3, (), ());
set_feet_pos_parameters("front_right", 0.3, (), ());
set_feet_pos_parameters("back_left", 0.0, (), ());
set_feet_pos_parameters("back_right", 0.0, (), ());
execute_plan(1.5);
set_torso_targets(0.58, 1.3, 0.0, (), [0.0, 0.0], (), 0.0);
execute_plan(3.5);
