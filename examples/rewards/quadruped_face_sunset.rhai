// Face the sunset: turn in place until the torso heads west.
reset_reward();
set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], PI, ());
execute_plan(4);
