// Spin with the front left and back right paws lifted, in the paper's
// style: one plan, turning fast on the other diagonal pair.
reset_reward();
set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], (), 3.0);
set_feet_pos_parameters("front_left", 0.1, (), ());
set_feet_pos_parameters("back_right", 0.1, (), ());
set_feet_pos_parameters("front_right", 0.0, (), ());
set_feet_pos_parameters("back_left", 0.0, (), ());
execute_plan(4);
