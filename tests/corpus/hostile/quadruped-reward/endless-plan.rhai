reset_reward();
set_torso_targets(0.3, 0.0, 0.0, (), [0.5, 0.0], 0.0, ());
execute_plan(1e300);
