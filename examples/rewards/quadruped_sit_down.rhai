// Sit down: lower the hind quarters onto the ground, front legs straight,
// the torso pitched up a little and level side to side.
reset_reward();
set_torso_targets(0.15, deg2rad(15), 0.0, [0.0, 0.0], (), 0.0, ());
set_feet_pos_parameters("front_left", 0.0, (), ());
set_feet_pos_parameters("front_right", 0.0, (), ());
set_feet_pos_parameters("back_left", 0.0, (), 0.0);
set_feet_pos_parameters("back_right", 0.0, (), 0.0);
execute_plan(3);
