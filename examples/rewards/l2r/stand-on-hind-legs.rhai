// Stand up on the two back feet and keep balance, in the paper's style: one
// plan, the torso upright (pitch π/2) at 0.65 m, front feet up.
reset_reward();
set_torso_targets(0.65, 1.57, 0.0, (), [0.0, 0.0], (), 0.0);
set_feet_pos_parameters("front_left", 0.5, (), ());
set_feet_pos_parameters("front_right", 0.5, (), ());
set_feet_pos_parameters("back_left", 0.0, (), ());
set_feet_pos_parameters("back_right", 0.0, (), ());
execute_plan(5);
