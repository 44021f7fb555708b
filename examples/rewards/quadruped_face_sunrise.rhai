// Face the sunrise: turn in place until the torso heads east.
reset_reward();
set_torso_targets(0.3, 0.0, 0.0, (), [0.0, 0.0], 0.0, ());
execute_plan(4);
