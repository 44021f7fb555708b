// Roll over: lie down, then turn the torso belly up.
reset_reward();
set_torso_targets(0.15, 0.0, 0.0, (), [0.0, 0.0], (), 0.0);
execute_plan(1);
set_torso_targets(0.15, 0.0, PI, (), [0.0, 0.0], (), 0.0);
execute_plan(3);
