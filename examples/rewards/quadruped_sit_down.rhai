// Sit down: lower the torso with the front legs straight and the rear feet
// tucked forward, keeping the torso level enough not to tip.
reset_reward();
set_torso_targets(0.15, deg2rad(15), 0.0, [0.0, 0.0], (), 0.0, ());
set_feet_pos_parameters("front_left", 0.0, (), ());
set_feet_pos_parameters("front_right", 0.0, (), ());
set_feet_pos_parameters("back_left", 0.0, 0.1, ());
set_feet_pos_parameters("back_right", 0.0, 0.1, ());
execute_plan(3);
