// Lift the front right paw higher (the turn after lifting it), in the
// paper's style: one plan, the paw 0.22 m up.
reset_reward();
set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], (), 0.0);
set_feet_pos_parameters("front_right", 0.22, (), ());
set_feet_pos_parameters("front_left", 0.0, (), ());
set_feet_pos_parameters("back_left", 0.0, (), ());
set_feet_pos_parameters("back_right", 0.0, (), ());
execute_plan(4);
